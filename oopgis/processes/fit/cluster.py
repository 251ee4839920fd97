"""Matérn cluster and Thomas models by minimum contrast on K (spatstat ``kppm``)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from scipy import optimize

from ... import _validate
from ...errors import InvalidParameterError
from ...summaries import N_R, k_isotropic
from ...summaries.theory import matern_h
from ...window import Window
from ..cluster import MaternCluster, Thomas
from ._checks import _level, _pattern
from .bootstrap import INTERVALS, bootstrap_interval

__all__ = ["ClusterFit", "fit_cluster"]


def _matclust_h(u: np.ndarray) -> np.ndarray:
    """Return ``κ (K(r) − π r²)`` of the Matérn cluster process at ``u = r / r0`` (any shape).

    The distribution function of the distance between two offspring of one parent (spatstat's
    ``Hfun``, :func:`oopgis.summaries.theory.matern_h` at ``u / 2``).
    """
    return matern_h(np.asarray(u, dtype=np.float64) / 2.0)


def _thomas_h(u: np.ndarray) -> np.ndarray:
    """Return ``κ (K(r) − π r²)`` of the Thomas process at ``u = r / σ``."""
    return -np.expm1(-(np.asarray(u, dtype=np.float64) ** 2) / 4.0)


_CLUSTER_H = {"matern": _matclust_h, "thomas": _thomas_h}


def _matclust_k(r: np.ndarray, kappa: float, scale: float) -> np.ndarray:
    return np.pi * r**2 + _matclust_h(r / scale) / kappa


def _thomas_k(r: np.ndarray, kappa: float, scale: float) -> np.ndarray:
    return np.pi * r**2 + _thomas_h(r / scale) / kappa


_CLUSTER_K = {"matern": _matclust_k, "thomas": _thomas_k}


@dataclass(frozen=True)
class ClusterFit:
    """A cluster model fitted by minimum contrast on K.

    Attributes
    ----------
    model : {"matern", "thomas"}
        Matérn cluster (scale = cluster radius ``r0``) or Thomas (scale = ``σ``).
    kappa : float
        Parent intensity per unit area (spatstat's ``kappa``).
    parents : float
        Expected parents in the window, ``kappa · |W|`` (the paper's κ).
    scale : float
        ``r0`` (Matérn) or ``σ`` (Thomas).
    mu : float
        Mean offspring per parent, ``λ̂ / κ`` with ``λ̂ = n / |W|``.
    contrast : float
        Mean of ``|K̂(r)^q − K(r; κ, scale)^q|^p`` over the r grid in ``[rmin, rmax]`` at the
        optimum (spatstat's ``mincontrast`` value: the integral divided by ``rmax − rmin``).
    rmin, rmax, q, p : float
        The contrast's range and exponents (spatstat's defaults 0, ``rmax.rule``, 1/4, 2).
    correction : str
        Edge correction of K̂ (isotropic on a rectangle, else translation).
    kappa_ci, parents_ci, scale_ci, mu_ci : tuple of float or None
        Parametric-bootstrap intervals (:data:`INTERVALS`: basic on the log scale for κ and
        μ, percentile for the scale).
    boot : pandas.DataFrame or None
        The refitted ``kappa``, ``scale`` and ``mu`` of each bootstrap pattern.
    nboot : int
        Bootstrap patterns.
    level : float
        Interval level.
    diameter : float
        Diagonal of the window's bounding box (for :attr:`degenerate`).
    """

    model: str
    kappa: float
    parents: float
    scale: float
    mu: float
    contrast: float
    rmin: float
    rmax: float
    q: float
    p: float
    correction: str
    n: int
    kappa_ci: tuple[float, float] | None = None
    parents_ci: tuple[float, float] | None = None
    scale_ci: tuple[float, float] | None = None
    mu_ci: tuple[float, float] | None = None
    nboot: int = 0
    level: float = 0.95
    diameter: float = math.inf
    boot: pd.DataFrame | None = field(default=None, repr=False, compare=False)

    @property
    def degenerate(self) -> bool:
        """Whether the fit is a Poisson limit rather than a cluster process.

        True with more expected parents in the window than points (clusters of less than one
        point), or a scale beyond the window's diameter (one cluster covering the window):
        either way no clustering is identified at the window's scale.
        """
        return self.parents > self.n or self.scale > self.diameter

    @property
    def scale_name(self) -> str:
        """``"r0"`` for Matérn, ``"sigma"`` for Thomas."""
        return "r0" if self.model == "matern" else "sigma"

    def process(self) -> MaternCluster | Thomas:
        """Return the fitted process (parents per unit area, spatstat's convention)."""
        if self.degenerate:
            msg = (
                f"the {self.model} fit is degenerate ({self.parents:.3g} expected parents for "
                f"{self.n} points, {self.scale_name} {self.scale:.3g}): it is the Poisson "
                "limit, not a cluster process"
            )
            raise InvalidParameterError(msg)
        if self.model == "matern":
            return MaternCluster(r0=self.scale, mu=self.mu, kappa=self.kappa)
        return Thomas(sigma=self.scale, mu=self.mu, kappa=self.kappa)

    def to_dict(self) -> dict[str, Any]:
        """Plain values (for JSON), with both κ conventions named."""
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "boot"}
        out["intervals"] = {
            k.removeprefix("cluster_"): v for k, v in INTERVALS.items() if k.startswith("cluster")
        }
        out["scale_name"] = self.scale_name
        out["degenerate"] = self.degenerate
        out["kappa_convention"] = "parents per unit area (spatstat kappa)"
        out["parents_convention"] = "expected parents in the window (the paper's kappa)"
        for k, v in list(out.items()):
            if isinstance(v, tuple):
                out[k] = list(v)
        return out


def _contrast_setup(
    xy: np.ndarray, window: Window, rmin: float | None, rmax: float | None
) -> tuple[np.ndarray, np.ndarray, str, float, float]:
    kdf = k_isotropic(xy, window)
    rr = kdf["r"].to_numpy()
    lo = 0.0 if rmin is None else _validate.real("rmin", rmin, minimum=0.0)
    hi = float(rr[-1]) if rmax is None else _validate.real("rmax", rmax, positive=True)
    if not lo < hi:
        msg = f"rmin ({lo:g}) must be below rmax ({hi:g})"
        raise InvalidParameterError(msg)
    if hi > rr[-1]:
        kdf = k_isotropic(xy, window, r=np.linspace(0.0, hi, N_R))
        rr = kdf["r"].to_numpy()
    sub = (rr >= lo) & (rr <= hi)
    return rr[sub], kdf["k"].to_numpy()[sub], str(kdf.attrs["correction"]), lo, hi


def _power(x: np.ndarray, e: float) -> np.ndarray:
    """``x ** e``, by square roots and products for spatstat's default exponents (faster)."""
    if e == 0.25:
        return np.sqrt(np.sqrt(x))
    if e == 2.0:
        return x * x
    return x**e


def _mincon(
    rr: np.ndarray,
    khat: np.ndarray,
    model: str,
    n: int,
    area: float,
    q: float,
    p: float,
    *,
    polish: bool = True,
) -> tuple[float, float, float]:
    """Minimise the contrast over ``(log κ, log scale)`` (grid search, then Nelder–Mead).

    ``polish=False`` (bootstrap refits) stops at a relative tolerance of 1e-7 on κ and the
    scale, without the restart: far inside the spread of the replicates, at a third of the
    cost.
    """
    hfun = _CLUSTER_H[model]
    obsq = _power(khat, q)
    pir2 = np.pi * rr**2

    def objective(par: np.ndarray) -> float:
        kappa, scale = math.exp(min(par[0], 700.0)), math.exp(min(par[1], 700.0))
        if not (kappa > 0 and scale > 0):  # underflow far out of range
            return 1e300
        with np.errstate(over="ignore", invalid="ignore"):
            val = float(
                np.mean(_power(np.abs(_power(pir2 + hfun(rr / scale) / kappa, q) - obsq), p))
            )
        return val if math.isfinite(val) else 1e300

    # a coarse 12 x 12 grid over (log κ, log scale), evaluated at once, then Nelder–Mead
    lam = n / area
    lk = np.log(lam) + np.linspace(math.log(1e-3), math.log(2.0), 12)
    ls = np.log(max(rr[-1], 1e-9)) + np.linspace(math.log(1e-3), math.log(2.0), 12)
    hs = hfun(rr[None, :] / np.exp(ls)[:, None])  # (scale, r)
    with np.errstate(over="ignore", invalid="ignore"):
        model_k = pir2 + hs[None, :, :] / np.exp(lk)[:, None, None]  # (κ, scale, r)
        vals = np.mean(_power(np.abs(_power(model_k, q) - obsq), p), axis=2)
    vals = np.where(np.isfinite(vals), vals, 1e300)
    ik, js = np.unravel_index(int(np.argmin(vals)), vals.shape)  # the first minimum, row-major
    x0 = np.array([lk[ik], ls[js]])
    if not polish:
        fast = optimize.minimize(
            objective,
            x0,
            method="Nelder-Mead",
            options={"xatol": 1e-7, "fatol": 1e-12, "maxiter": 4000},
        )
        return math.exp(fast.x[0]), math.exp(fast.x[1]), float(fast.fun)
    best = optimize.minimize(
        objective,
        x0,
        method="Nelder-Mead",
        options={"xatol": 1e-9, "fatol": 1e-14, "maxiter": 4000},
    )
    best = optimize.minimize(
        objective,
        best.x,
        method="Nelder-Mead",
        options={"xatol": 1e-10, "fatol": 1e-15, "maxiter": 4000},
    )
    return math.exp(best.x[0]), math.exp(best.x[1]), float(best.fun)


# mirrors spatstat kppm with its minimum-contrast controls (q, p, rmin, rmax)
def fit_cluster(
    points: Any,
    window: Window,
    *,
    model: str = "matern",
    q: float = 0.25,
    p: float = 2.0,
    rmin: float | None = None,
    rmax: float | None = None,
    nboot: int = 0,
    rng: np.random.Generator | None = None,
    level: float = 0.95,
    progress: Callable[[int, int], None] | None = None,
) -> ClusterFit:
    """Fit a Matérn cluster or Thomas process by minimum contrast on K (spatstat ``kppm``).

    Minimises ``∫_{rmin}^{rmax} |K̂(r)^q − K(r; κ, s)^q|^p dr`` over ``κ`` and the scale ``s``
    (K̂ with the isotropic correction on a rectangle, as ``kppm``'s ``Kest``; the theoretical K
    of :func:`oopgis.summaries.k_matern_cluster` or :func:`~oopgis.summaries.k_thomas`), then
    ``μ = λ̂ / κ``. spatstat runs one Nelder–Mead from its self-start; here a 12 × 12 grid
    over ``(log κ, log s)`` picks the start of a Nelder–Mead that is then restarted once. With
    ``nboot > 0`` the fitted process is simulated and refitted ``nboot`` times (intervals as
    intervals).

    Parameters
    ----------
    points : array_like or point geometries
        At least 3 points inside ``window``.
    window : Window
        The observation window.
    model : {"matern", "thomas"}
        Cluster model.
    q, p : float
        Contrast exponents (spatstat's defaults 1/4 and 2).
    rmin, rmax : float, optional
        Contrast range (default 0 and spatstat's ``rmax.rule``).
    nboot : int
        Bootstrap patterns (0: none).
    rng : numpy.random.Generator, optional
        Needed when ``nboot > 0``.
    level : float
        Level of the intervals.
    progress : callable, optional
        ``progress(done, nboot)`` after each bootstrap pattern is refitted.

    Returns
    -------
    ClusterFit
    """
    if model not in _CLUSTER_K:
        msg = f"unknown cluster model {model!r}; choose 'matern' or 'thomas'"
        raise InvalidParameterError(msg)
    xy = _pattern(points, window)
    q = _validate.real("q", q, positive=True)
    p = _validate.real("p", p, positive=True)
    level = _level(level)
    nboot = _validate.count("nboot", nboot)
    rr, khat, corr, lo, hi = _contrast_setup(xy, window, rmin, rmax)
    n, area = len(xy), window.area
    kappa, scale, val = _mincon(rr, khat, model, n, area, q, p)
    fit = ClusterFit(
        model=model,
        kappa=kappa,
        parents=kappa * area,
        scale=scale,
        mu=n / area / kappa,
        contrast=val,
        rmin=lo,
        rmax=hi,
        q=q,
        p=p,
        correction=corr,
        n=n,
        level=level,
        diameter=float(np.hypot(*np.subtract(window.bounds[2:], window.bounds[:2]))),
    )
    if nboot == 0 or fit.degenerate:  # a degenerate fit is the Poisson limit: nothing to simulate
        return fit
    rng = _validate.generator("rng", rng)
    proc = fit.process()
    rows = []
    for i in range(nboot):
        sim = np.asarray(proc.sample(window, rng))
        if len(sim) >= 3:  # fewer points cannot be fitted: the replicate is dropped
            rs, ks, _, _, _ = _contrast_setup(sim, window, rmin, hi)
            kb, sb, _ = _mincon(rs, ks, model, len(sim), area, q, p, polish=False)
            rows.append((kb, sb, len(sim) / area / kb))
        if progress is not None:
            progress(i + 1, nboot)
    boot = pd.DataFrame(np.array(rows).reshape(-1, 3), columns=["kappa", "scale", "mu"])
    if len(boot) < 2:
        return dataclasses.replace(fit, nboot=len(boot), boot=boot)

    def ci(name: str, est: float) -> tuple[float, float]:
        return bootstrap_interval(est, boot[name], level=level, method=INTERVALS[f"cluster_{name}"])

    kappa_ci = ci("kappa", fit.kappa)
    return dataclasses.replace(
        fit,
        kappa_ci=kappa_ci,
        parents_ci=(kappa_ci[0] * area, kappa_ci[1] * area),
        scale_ci=ci("scale", fit.scale),
        mu_ci=ci("mu", fit.mu),
        nboot=len(boot),
        boot=boot,
    )
