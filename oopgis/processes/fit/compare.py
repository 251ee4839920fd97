"""CSR, Strauss, Matérn cluster and Thomas fitted and tested side by side."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ... import _validate
from ...window import Window
from ._checks import _pattern
from ._quadrature import _quadrature
from .cluster import fit_cluster
from .envelopes import EnvelopeTest, csr_test, envelope_test
from .strauss import StraussFit, fit_strauss

__all__ = ["compare_models"]


def _poisson_logl_on(fit: StraussFit, xy: np.ndarray, window: Window, nd: int | None) -> float:
    """Poisson log-likelihood on the same border-reduced quadrature as a Strauss fit."""
    q = _quadrature(xy, window, nd)
    ok = q.bdist >= fit.rbord
    nz = float(np.count_nonzero(ok & q.is_data))
    wsum = float(q.weights[ok].sum())
    lam = nz / wsum
    return nz * math.log(lam) - lam * wsum


def compare_models(
    points: Any,
    window: Window,
    rng: np.random.Generator,
    *,
    nsim: int = 99,
    test: str = "dclf",
    r: Any = None,
    alpha: float = 0.05,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """Fit CSR, Strauss, Matérn cluster and Thomas and test the fit of each by envelopes.

    Every fitted model is simulated ``nsim`` times and tested on ``L`` (:func:`envelope_test`,
    CSR against ``L = r``, the fitted models against their simulated mean; a Strauss fit with
    ``γ > 1``, which no Strauss process has, is simulated at ``γ = 1``). A pseudo-AIC
    (``−2 log PL + 2 k``) compares CSR (``k = 1``) and Strauss (``k = 3``: β, γ, r) on the same
    border-reduced quadrature; the minimum-contrast cluster fits have no likelihood, hence no
    criterion; a degenerate cluster fit (:attr:`ClusterFit.degenerate`, the Poisson limit) is
    tested as CSR. The verdict: CSR when its test is not rejected at ``alpha``; else the model with
    the largest goodness-of-fit p-value, the runner-up beside it.

    Parameters
    ----------
    points : array_like or point geometries
        At least 3 points inside ``window``.
    window : Window
        The observation window.
    rng : numpy.random.Generator
        The source of the simulations.
    nsim : int
        Simulations per test.
    test : {"dclf", "mad"}
        Test statistic.
    r : array_like, optional
        Strauss radius grid.
    alpha : float
        Level of the tests.
    progress : callable, optional
        ``progress(done, 4 nsim + 3)``: one unit per simulated pattern of the four tests and
        per model fitted (the Strauss profile over ``r``, the two cluster fits).

    Returns
    -------
    dict
        ``csr`` (test), ``strauss`` / ``matern`` / ``thomas`` (fits), ``tests`` (every
        model's), ``verdict``, ``runner_up``, ``clarity`` (one sentence), ``p_values``,
        ``aic``.
    """
    xy = _pattern(points, window)
    rng = _validate.generator("rng", rng)
    nsim = _validate.count("nsim", nsim)
    total = 4 * nsim + 3
    done = [0]

    def step(offset: int) -> Callable[[int, int], None] | None:
        """Report a stage's ``k`` units after the ``offset`` done before it."""
        if progress is None:
            return None

        def report(k: int, _: int) -> None:
            done[0] = offset + k
            progress(done[0], total)

        return report

    def tick() -> None:
        if progress is not None:
            done[0] += 1
            progress(done[0], total)

    csr = csr_test(xy, window, rng, nsim=nsim, test=test, alpha=alpha, progress=step(0))
    strauss = fit_strauss(xy, window, r=r)
    tick()
    g = strauss.fit.gamma
    # γ > 1 is no Strauss process: the model simulated is its γ = 1 limit (CSR), said so
    label = "strauss" if g <= 1 else f"strauss (gamma {g:.3g} > 1, simulated at 1: CSR)"
    st_test = envelope_test(
        xy, window, strauss.fit.process(), rng, nsim=nsim, test=test, alpha=alpha, model=label,
        progress=step(done[0]),
    )  # fmt: skip
    fits: dict[str, Any] = {"strauss": strauss}
    tests: dict[str, EnvelopeTest] = {"csr": csr, "strauss": st_test}
    for name in ("matern", "thomas"):
        cf = fit_cluster(xy, window, model=name)
        fits[name] = cf
        tick()
        if cf.degenerate:  # the Poisson limit: its test is the CSR test
            tests[name] = dataclasses.replace(csr, model=f"{name} (degenerate: the CSR limit)")
            if progress is not None:  # nothing to simulate: its units are done at once
                done[0] += nsim
                progress(done[0], total)
            continue
        tests[name] = envelope_test(
            xy, window, cf.process(), rng, nsim=nsim, test=test, alpha=alpha, model=name,
            progress=step(done[0]),
        )  # fmt: skip
    pvals = {k: v.p_value for k, v in tests.items()}
    if pvals["csr"] > alpha:
        verdict = "csr"
        alive = [
            k for k in ("strauss", "matern", "thomas") if not getattr(fits[k], "degenerate", 0)
        ]
        runner = max(alive, key=lambda k: pvals[k])
    else:
        alive = [
            k for k in ("strauss", "matern", "thomas") if not getattr(fits[k], "degenerate", 0)
        ]
        ranked = sorted(alive, key=lambda k: -pvals[k]) + ["csr"]
        verdict, runner = ranked[0], ranked[1]
    # how clearly: the runner-up rejected at alpha, or not (then the data do not separate them)
    if verdict == "csr":
        clarity = f"CSR not rejected (p = {pvals['csr']:.3g} > {alpha:g})"
    elif pvals[runner] <= alpha:
        clarity = f"{verdict} fits (p = {pvals[verdict]:.3g}); {runner} rejected"
    else:
        clarity = (
            f"{verdict} (p = {pvals[verdict]:.3g}) and {runner} (p = {pvals[runner]:.3g}) both "
            f"fit at {alpha:g}: the data do not separate them"
        )
    if verdict != "csr" and pvals[verdict] <= alpha:
        clarity += "; but every model is rejected at this level"
    logl_csr = _poisson_logl_on(strauss.fit, xy, window, None)
    aic = {
        "csr": -2.0 * logl_csr + 2.0,
        "strauss": -2.0 * strauss.fit.logpl + 6.0,
        "over": "pseudo-likelihood on the border-reduced quadrature (rbord = "
        f"{strauss.fit.rbord:g}); none for the minimum-contrast cluster fits",
    }
    return {
        "csr": csr,
        **fits,
        "tests": tests,
        "p_values": pvals,
        "verdict": verdict,
        "runner_up": runner,
        "clarity": clarity,
        "aic": aic,
        "alpha": alpha,
    }
