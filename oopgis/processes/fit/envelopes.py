"""Global envelope tests of L (spatstat ``mad.test`` / ``dclf.test``): CSR and fitted models."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from ... import _validate
from ...errors import InvalidParameterError
from ...summaries import N_R, k_isotropic, rmax_rule
from ...window import Window
from ..base import PointProcess, Uniform
from ._checks import _level, _pattern

__all__ = ["EnvelopeTest", "csr_test", "envelope_test"]


@dataclass(frozen=True)
class EnvelopeTest:
    """A global envelope test of ``L`` (spatstat ``mad.test`` / ``dclf.test``).

    Attributes
    ----------
    test : {"mad", "dclf"}
        Maximum absolute deviation, or the integrated squared deviation (Diggle–Cressie–
        Loosmore–Ford), of ``L̂(r)`` from the reference over ``[0, rmax]``.
    statistic : float
        Its value for the data.
    p_value : float
        ``(1 + #{simulated >= observed}) / (nsim + 1)``.
    nsim : int
        Simulated patterns.
    reference : str
        ``"theoretical"`` (``L = r`` under CSR) or ``"simulated mean"`` (a fitted model).
    model : str
        The null model simulated.
    envelope : pandas.DataFrame
        ``r``, ``obs``, ``ref``, ``lo``, ``hi``: the global band (for MAD, ``ref ± the
        (1 − alpha) quantile of the simulated maximum deviations``, spatstat's
        ``global = TRUE``), ``mean``, pointwise ``plo``/``phi`` (min and max of the
        simulations).
    """

    test: str
    statistic: float
    p_value: float
    nsim: int
    reference: str
    model: str
    rmax: float
    correction: str
    envelope: pd.DataFrame = field(repr=False)

    def to_dict(self) -> dict[str, Any]:
        """Plain values (for JSON), without the envelope table."""
        d = {k: v for k, v in asdict(self).items() if k != "envelope"}
        return d


def _l_values(xy: np.ndarray, window: Window, rr: np.ndarray) -> np.ndarray:
    if len(xy) < 2:
        return np.full(len(rr), np.nan)
    return np.sqrt(k_isotropic(xy, window, r=rr)["k"].to_numpy() / np.pi)


# mirrors spatstat mad.test / dclf.test (nsim, use.theory; rmax for its rinterval)
def envelope_test(
    points: Any,
    window: Window,
    null: PointProcess,
    rng: np.random.Generator,
    *,
    nsim: int = 99,
    test: str = "mad",
    rmax: float | None = None,
    use_theory: bool = False,
    alpha: float = 0.05,
    model: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> EnvelopeTest:
    """Global envelope test of a fitted model on ``L`` (spatstat's ``envelopeTest``).

    ``nsim`` patterns of ``null`` are drawn; the deviation of each curve ``L̂`` (isotropic K on a
    rectangle) from the reference (``r`` when ``use_theory``, else the mean of the simulated
    curves, as spatstat for a model without a known L) is summarised by its maximum absolute
    value (``"mad"``) or its integral of squares over ``[0, rmax]`` (``"dclf"``); the data's
    rank among them gives the p-value.

    Parameters
    ----------
    points : array_like or point geometries
        At least 3 points inside ``window``.
    window : Window
        The observation window.
    null : PointProcess
        The model to test (simulated in ``window``).
    rng : numpy.random.Generator
        The source of the simulations.
    nsim : int
        Simulated patterns (>= 1; 99 by default, spatstat's).
    test : {"mad", "dclf"}
        Test statistic.
    rmax : float, optional
        Largest distance (default spatstat's ``rmax.rule`` for the data).
    use_theory : bool
        Use ``L = r`` as the reference (only right for CSR).
    alpha : float
        Level of the global band drawn.
    model : str, optional
        Name of the null model in the result (default the process's name).
    progress : callable, optional
        ``progress(done, nsim)`` after each simulated pattern.

    Returns
    -------
    EnvelopeTest
    """
    xy = _pattern(points, window)
    rng = _validate.generator("rng", rng)
    nsim = _validate.count("nsim", nsim)
    if nsim < 1:
        msg = "nsim must be at least 1"
        raise InvalidParameterError(msg)
    if test not in ("mad", "dclf"):
        msg = f"unknown test {test!r}; choose 'mad' or 'dclf'"
        raise InvalidParameterError(msg)
    alpha = _level(alpha)
    hi = rmax_rule(window, len(xy)) if rmax is None else _validate.real("rmax", rmax, positive=True)
    rr = np.linspace(0.0, hi, N_R)
    obs = _l_values(xy, window, rr)
    curves = []
    for i in range(nsim):
        curves.append(_l_values(np.asarray(null.sample(window, rng)), window, rr))
        if progress is not None:
            progress(i + 1, nsim)
    sims = np.array(curves)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(sims, axis=0)
    ref = rr.copy() if use_theory else mean
    dr = hi / len(rr)  # spatstat: mean over the grid times the range

    def stat(curve: np.ndarray) -> float:
        dev = np.nan_to_num(curve - ref, nan=0.0)
        return float(np.max(np.abs(dev))) if test == "mad" else float(np.sum(dev**2) * dr)

    t_obs = stat(obs)
    t_sim = np.array([stat(s) for s in sims])
    pval = (1.0 + np.count_nonzero(t_sim >= t_obs)) / (nsim + 1.0)
    mad = np.array([float(np.max(np.abs(np.nan_to_num(s - ref)))) for s in sims])
    band = float(np.quantile(mad, 1.0 - alpha))
    env = pd.DataFrame(
        {
            "r": rr,
            "obs": obs,
            "ref": ref,
            "lo": ref - band,
            "hi": ref + band,
            "mean": mean,
            "plo": np.nanmin(sims, axis=0),
            "phi": np.nanmax(sims, axis=0),
        }
    )
    corr = "isotropic" if window.is_rectangle else "translation"
    return EnvelopeTest(
        test=test,
        statistic=t_obs,
        p_value=float(pval),
        nsim=nsim,
        reference="theoretical" if use_theory else "simulated mean",
        model=str(model or getattr(null, "name", type(null).__name__)),
        rmax=hi,
        correction=corr,
        envelope=env,
    )


def csr_test(
    points: Any,
    window: Window,
    rng: np.random.Generator,
    *,
    nsim: int = 99,
    test: str = "mad",
    rmax: float | None = None,
    alpha: float = 0.05,
    progress: Callable[[int, int], None] | None = None,
) -> EnvelopeTest:
    """Test complete spatial randomness with a global envelope test of ``L(r) − r``.

    spatstat's ``mad.test(X, Lest, nsim = 99, fix.n = TRUE)`` (or ``dclf.test``): the null
    patterns are binomial with the observed count (conditioning on ``n`` makes the test exact
    under the Poisson null too), the reference is ``L(r) = r``.

    Parameters
    ----------
    points : array_like or point geometries
        At least 3 points inside ``window``.
    window : Window
        The observation window.
    rng : numpy.random.Generator
        The source of the simulations.
    nsim : int
        Simulated patterns.
    test : {"mad", "dclf"}
        Test statistic.
    rmax : float, optional
        Largest distance (default spatstat's ``rmax.rule``).
    alpha : float
        Level of the global band.
    progress : callable, optional
        ``progress(done, nsim)`` after each simulated pattern.

    Returns
    -------
    EnvelopeTest
    """
    xy = _pattern(points, window)
    return envelope_test(
        xy,
        window,
        Uniform(len(xy)),
        rng,
        nsim=nsim,
        test=test,
        rmax=rmax,
        use_theory=True,
        alpha=alpha,
        model="csr",
        progress=progress,
    )
