"""The Strauss model by maximum pseudo-likelihood (spatstat ``ppm(X ~ 1, Strauss(r))``)."""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import pandas as pd
import shapely
from scipy.spatial import cKDTree

from ... import _validate
from ...errors import InvalidParameterError
from ...window import Window
from ..strauss import Strauss
from ._checks import _level, _pattern
from ._quadrature import (
    _neighbour_counts,
    _poisson_mpl,
    _poisson_mpl_grid,
    _Quadrature,
    _quadrature,
)
from .bootstrap import INTERVALS, bootstrap_interval

__all__ = [
    "MAX_R_GRID",
    "STRAUSS_FORM",
    "StraussFit",
    "StraussProfile",
    "fit_strauss",
    "hard_core_interval",
    "strauss_mple",
]

#: Most radii of a Strauss profile grid: each is a column of neighbour counts over every
#: quadrature point (spatstat's ``profilepl`` examples use tens; the default grid has 40).
MAX_R_GRID = 1000


#: Where the statement of the fitted Strauss model's conditional form is kept (for outputs).
STRAUSS_FORM = (
    "Strauss pseudo-likelihood: conditional intensity lambda(u; X) = beta * gamma^t(u, X), "
    "t = number of points of X within r of u (spatstat's ppm(X ~ 1, Strauss(r))). The samplers "
    "use the fixed-n form, density proportional to gamma^s(X) given n points, whose "
    "conditional intensity has the same gamma; beta is then only the scale that matches n."
)


@dataclass(frozen=True)
class StraussFit:
    """A fitted Strauss model (maximum pseudo-likelihood at one interaction radius ``r``).

    Attributes
    ----------
    r : float
        Interaction radius (profiled over a grid by :func:`fit_strauss`).
    beta, gamma : float
        Fitted ``β`` (per unit area) and ``γ`` (``0`` when the kept points have no close pair:
        a hard core at ``r``; values above 1 are returned as fitted, though no Strauss process
        has them).
    se_log_beta, se_log_gamma : float
        Standard errors of ``log β`` and ``log γ``: Coeurjolly–Rubak sandwich (spatstat's
        ``vcov.ppm``); NaN for a hard core.
    se_log_beta_hessian, se_log_gamma_hessian : float
        From the inverse pseudo-likelihood Hessian alone (``vcov(fit, hessian = TRUE)``).
    gamma_ci : tuple of float
        Wald interval of ``γ`` at ``level``, from ``log γ ± z · se_log_gamma`` (``r`` held
        fixed).
    logpl : float
        Maximised log pseudo-likelihood (spatstat's ``logLik``).
    rbord : float
        Border distance: only points at least this far from the boundary enter the sums.
    n, n_used, n_dummy : int
        Points, points kept by the border correction, dummy points.
    level : float
        Level of the intervals.
    """

    r: float
    beta: float
    gamma: float
    se_log_beta: float
    se_log_gamma: float
    se_log_beta_hessian: float
    se_log_gamma_hessian: float
    gamma_ci: tuple[float, float]
    logpl: float
    rbord: float
    n: int
    n_used: int
    n_dummy: int
    level: float = 0.95

    @property
    def hard_core(self) -> bool:
        """Whether the fit is a hard core (``γ = 0``)."""
        return self.gamma == 0.0

    def process(self) -> Strauss:
        """Return the fixed-n Strauss process the fit describes (γ clipped to [0, 1])."""
        return Strauss(self.n, self.r, float(min(max(self.gamma, 0.0), 1.0)))

    def to_dict(self) -> dict[str, Any]:
        """Plain values (for JSON)."""
        out = asdict(self)
        out["gamma_ci"] = list(self.gamma_ci)
        out["hard_core"] = self.hard_core
        return out


def _sandwich(
    t: np.ndarray, q: _Quadrature, ok: np.ndarray, theta: np.ndarray, xy: np.ndarray, r: float
) -> tuple[np.ndarray, np.ndarray]:
    """Return the Coeurjolly–Rubak and the Hessian covariance of ``(log β, log γ)``.

    As spatstat's ``vcalcGibbs`` (``fine = FALSE``): ``A1 = Σ m_i m_iᵀ`` over kept data points,
    ``A2 = Σ_{i≠j close} (1/γ − 1) m_i^{(−j)} m_j^{(−i)ᵀ}``, ``A3 = Σ_{i≠j close} Δ Δᵀ`` with
    ``Δ = (0, 1)``; ``V = A1⁻¹ (A1 + A2 + A3) A1⁻¹``. The Hessian form is
    ``(Σ_quad w λ m mᵀ)⁻¹``.
    """
    n = len(xy)
    m_all = np.column_stack([np.ones(len(t)), t])
    lam = q.weights[ok] * np.exp(m_all[ok] @ theta)
    fisher = (m_all[ok] * lam[:, None]).T @ m_all[ok]
    v_hess = _inverse_or_nan(fisher)
    okd = ok[:n]
    m = m_all[:n]
    a1 = m[okd].T @ m[okd]
    ij = cKDTree(xy).query_pairs(r * (1 + 1e-9), output_type="ndarray")
    if len(ij):
        dd = np.hypot(*(xy[ij[:, 0]] - xy[ij[:, 1]]).T)
        ij = ij[dd <= r]
    i = np.concatenate([ij[:, 0], ij[:, 1]])
    j = np.concatenate([ij[:, 1], ij[:, 0]])
    both = okd[i] & okd[j]
    i, j = i[both], j[both]
    delta = np.array([0.0, 1.0])
    mi = m[i] - delta  # statistic at x_i without x_j
    mj = m[j] - delta
    pw = math.expm1(-theta[1])  # 1/γ − 1
    a2 = pw * (mi.T @ mj)
    a3 = len(i) * np.outer(delta, delta)
    u = _inverse_or_nan(a1)  # singular when every kept point has the same count
    return u @ (a1 + a2 + a3) @ u, v_hess


def _inverse_or_nan(a: np.ndarray) -> np.ndarray:
    """Return the inverse of ``a``, or NaNs when it is singular (no standard errors: NA)."""
    try:
        return np.linalg.inv(a)
    except np.linalg.LinAlgError:
        return np.full_like(a, np.nan)


def _fit_at(
    xy: np.ndarray,
    q: _Quadrature,
    t: np.ndarray,
    r: float,
    rbord: float,
    level: float,
) -> StraussFit:
    ok = q.bdist >= rbord
    theta, logpl, hard = _poisson_mpl(t, q, ok)
    z = float(_normal_quantile(level))
    if hard:
        se = (math.nan, math.nan)
        seh = (math.nan, math.nan)
        gamma, ci = 0.0, (0.0, 0.0)
    else:
        v, vh = _sandwich(t, q, ok, theta, xy, r)
        # an attractive fit (γ > 1) can make the sandwich indefinite: NaN, as spatstat
        se = (_sqrt_or_nan(v[0, 0]), _sqrt_or_nan(v[1, 1]))
        seh = (_sqrt_or_nan(vh[0, 0]), _sqrt_or_nan(vh[1, 1]))
        gamma = math.exp(theta[1])
        ci = (math.exp(theta[1] - z * se[1]), math.exp(theta[1] + z * se[1]))
    return StraussFit(
        r=float(r),
        beta=math.exp(theta[0]),
        gamma=gamma,
        se_log_beta=se[0],
        se_log_gamma=se[1],
        se_log_beta_hessian=seh[0],
        se_log_gamma_hessian=seh[1],
        gamma_ci=ci,
        logpl=float(logpl),
        rbord=float(rbord),
        n=len(xy),
        n_used=int(np.count_nonzero(ok[: len(xy)])),
        n_dummy=q.n_dummy,
        level=level,
    )


def _sqrt_or_nan(x: float) -> float:
    return math.sqrt(x) if x > 0 else math.nan


def _normal_quantile(level: float) -> float:
    from scipy.stats import norm

    return float(norm.ppf(0.5 + level / 2.0))


def strauss_mple(
    points: Any,
    window: Window,
    r: float,
    *,
    rbord: float | None = None,
    nd: int | None = None,
    level: float = 0.95,
) -> StraussFit:
    """Fit a Strauss model at a given interaction radius by maximum pseudo-likelihood.

    The Berman–Turner device as in spatstat's ``ppm(X ~ 1, Strauss(r))``: quadrature points
    = the data and an ``nd × nd`` grid of cell middles (plus the window's corners on a
    rectangle), counting weights on ``nd × nd`` tiles (``nd`` = max(32, 10 ⌈2√n / 10⌉) by
    default, spatstat's rule); the weighted Poisson log-likelihood
    ``Σ_data log λ(x_i) − Σ_quad w λ(u)`` with ``log λ(u) = log β + t(u) log γ`` is maximised
    over the points at least ``rbord`` from the boundary (the border correction).

    Parameters
    ----------
    points : array_like or point geometries
        At least 3 points inside ``window``.
    window : Window
        The observation window.
    r : float
        Interaction radius (> 0).
    rbord : float, optional
        Border distance; default ``r`` (spatstat's ``reach``).
    nd : int, optional
        Dummy grid side.
    level : float
        Level of the Wald interval of γ.

    Returns
    -------
    StraussFit
    """
    xy = _pattern(points, window)
    r = _validate.real("r", r, positive=True)
    rb = r if rbord is None else _validate.real("rbord", rbord, minimum=0.0)
    level = _level(level)
    q = _quadrature(xy, window, nd)
    t = _neighbour_counts(q, xy, np.array([r]))[:, 0]
    return _fit_at(xy, q, t, r, rb, level)


def _default_r_grid(window: Window) -> np.ndarray:
    """Candidate radii: 40 values from 1/80 to 1/8 of the window's shorter side."""
    xmin, ymin, xmax, ymax = window.bounds
    side = min(xmax - xmin, ymax - ymin)
    return np.linspace(side / 80.0, side / 8.0, 40)


def _profile(
    xy: np.ndarray, window: Window, grid: np.ndarray, nd: int | None, level: float
) -> tuple[pd.DataFrame, StraussFit]:
    """Profile pseudo-likelihood over ``grid`` (``rbord`` = the largest r, as ``profilepl``)."""
    q = _quadrature(xy, window, nd)
    counts = _neighbour_counts(q, xy, grid)
    rbord = float(grid[-1])
    ok = q.bdist >= rbord
    log_beta, log_gamma, logpl = _poisson_mpl_grid(counts, q, ok)
    table = pd.DataFrame(
        {
            "r": grid.astype(float),
            "logpl": logpl,
            "beta": np.exp(log_beta),
            "gamma": np.exp(log_gamma),  # exp(−∞) = 0: a hard core
        }
    )
    best = int(np.argmax(table["logpl"].to_numpy()))
    r_best = float(grid[best])
    t_best = counts[:, best]
    if table["gamma"].iloc[best] == 0.0:
        # a hard core: the pseudo-likelihood keeps rising with r up to the smallest distance
        # from a kept point to another point, which is then the estimate (as a hard core's)
        kept = np.flatnonzero(ok[: len(xy)])
        dist, _ = cKDTree(xy).query(xy[kept], k=2)
        r_sup = float(dist[:, 1].min()) * (1.0 - 1e-9)
        if r_sup > r_best:
            r_best = r_sup
            t_best = _neighbour_counts(q, xy, np.array([r_sup]))[:, 0]
    fit = _fit_at(xy, q, t_best, r_best, rbord, level)
    return table, fit


def _grid(r: Any, window: Window) -> np.ndarray:
    if r is None:
        return _default_r_grid(window)
    grid = np.atleast_1d(np.asarray(r, dtype=np.float64))
    if grid.ndim != 1 or not len(grid) or not np.isfinite(grid).all() or (grid <= 0).any():
        msg = "the r grid must be a non-empty list of finite radii > 0"
        raise InvalidParameterError(msg)
    if len(grid) > MAX_R_GRID:
        msg = f"the r grid has {len(grid):,} radii; at most {MAX_R_GRID:,} are profiled"
        raise InvalidParameterError(msg)
    if (np.diff(grid) <= 0).any():
        msg = "the r grid must be strictly increasing"
        raise InvalidParameterError(msg)
    return grid


@dataclass(frozen=True)
class StraussProfile:
    """Strauss fit with ``r`` profiled over a grid (spatstat ``profilepl``).

    Attributes
    ----------
    fit : StraussFit
        The fit at the radius of largest pseudo-likelihood (``rbord`` = the grid's largest r).
    table : pandas.DataFrame
        ``r``, ``logpl``, ``beta``, ``gamma`` at every grid radius.
    r_ci, gamma_boot_ci : tuple of float or None
        Parametric-bootstrap intervals of ``r`` and ``γ`` (None without bootstrap), built as
        :data:`INTERVALS` says (``r``: basic for a hard core, else percentile; ``γ``:
        percentile).
    nboot : int
        Bootstrap patterns (simulated from the fitted fixed-n Strauss and refitted).
    boot : pandas.DataFrame or None
        The refitted ``r`` and ``gamma`` of each bootstrap pattern.
    """

    fit: StraussFit
    table: pd.DataFrame
    r_ci: tuple[float, float] | None = None
    gamma_boot_ci: tuple[float, float] | None = None
    nboot: int = 0
    boot: pd.DataFrame | None = field(default=None, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """Plain values (for JSON)."""
        return {
            **self.fit.to_dict(),
            "r_grid": [
                float(self.table["r"].min()),
                float(self.table["r"].max()),
                len(self.table),
            ],
            "r_ci": None if self.r_ci is None else list(self.r_ci),
            "gamma_boot_ci": None if self.gamma_boot_ci is None else list(self.gamma_boot_ci),
            "nboot": self.nboot,
            "intervals": {
                "r": INTERVALS["strauss_r_hard_core" if self.fit.hard_core else "strauss_r"],
                "gamma": INTERVALS["strauss_gamma"],
            },
            "form": STRAUSS_FORM,
        }


def _kept_min_distance(xy: np.ndarray, window: Window, rbord: float) -> float:
    """Return the hard-core statistic: the smallest distance from a kept point to another.

    Kept points lie at least ``rbord`` inside the window; ``inf`` when there is none.
    """
    if len(xy) < 2:
        return math.inf
    if window.is_rectangle:
        xmin, ymin, xmax, ymax = window.bounds
        bd = np.minimum(np.minimum(xy[:, 0] - xmin, xmax - xy[:, 0]),
                        np.minimum(xy[:, 1] - ymin, ymax - xy[:, 1]))  # fmt: skip
    else:
        bd = shapely.distance(window.geometry.boundary, shapely.points(xy))
    kept = np.flatnonzero(bd >= rbord)
    if not len(kept):
        return math.inf
    dist, _ = cKDTree(xy).query(xy[kept], k=2)
    return float(dist[:, 1].min())


def hard_core_interval(
    points: Any,
    window: Window,
    *,
    rbord: float,
    nsim: int = 99,
    rng: np.random.Generator | None = None,
    level: float = 0.95,
    rtol: float = 1e-3,
) -> tuple[float, float]:
    """Return the interval of a hard-core radius by inverting a Monte Carlo test.

    The statistic is the hard-core estimate ``T``, the smallest distance from a point at least
    ``rbord`` inside the window to another point; under a hard core ``r``, ``T ≥ r``. A radius
    ``r ≤ T_obs`` is kept when the Monte Carlo p-value ``(1 + #{T* ≥ T_obs}) / (nsim + 1)`` of
    ``nsim`` fixed-n patterns ``Strauss(n, r, 0)`` exceeds ``1 − level``. The same ``nsim``
    random streams serve every radius (common random numbers). Radii are tried downwards from
    ``T_obs`` on a grid (its step an eighth of the interval's scale, found first, and at least
    ``rtol · T_obs``); the lower end is the rejected radius just below the smallest one kept,
    the search stopping after three rejections in a row. The upper end is ``T_obs``. Taking
    the rejected radius makes the interval conservative by up to one grid step (99 % measured
    at level 0.95 for Strauss(100, 7, 0), ``results/fit-coverage.json``).

    Parameters
    ----------
    points : array_like or point geometries
        The observed pattern (at least 3 points inside ``window``).
    window : Window
        The observation window.
    rbord : float
        Border distance of the statistic (the fit's ``rbord``).
    nsim : int
        Simulated patterns per radius tried (99: the 5 % test is exact).
    rng : numpy.random.Generator
        Source of the simulation streams.
    level : float
        Interval level.
    rtol : float
        Smallest grid step, relative to ``T_obs``.

    Returns
    -------
    tuple of float
        ``(lo, T_obs)``; ``lo = 0`` when even a tiny hard core is not rejected.
    """
    xy = _pattern(points, window)
    rbord = _validate.real("rbord", rbord, minimum=0.0)
    nsim = _validate.count("nsim", nsim)
    if nsim < 1:
        msg = f"nsim must be >= 1, got {nsim}"
        raise InvalidParameterError(msg)
    level = _level(level)
    rng = _validate.generator("rng", rng)
    t_obs = _kept_min_distance(xy, window, rbord)
    if not math.isfinite(t_obs):
        msg = f"no point lies {rbord:g} or more inside the window: the statistic is undefined"
        raise InvalidParameterError(msg)
    n = len(xy)
    alpha = 1.0 - level
    seeds = rng.integers(0, 2**63 - 1, size=nsim)

    def kept(r: float) -> bool:
        proc = Strauss(n, r, 0.0)
        hits = 0
        for seed in seeds:
            sim = np.asarray(proc.sample(window, np.random.default_rng(int(seed))))
            hits += _kept_min_distance(sim, window, rbord) >= t_obs
        return (1 + hits) / (nsim + 1) > alpha

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an unpackable hard core is the sampler's report
        # The estimated p-value is noisy in r (patterns at two radii share streams but not
        # moves), so a bisection, which stops at its first rejection near the edge, undercovers
        # (92.9 % over 240 patterns). Instead: find the scale of the interval (steps doubling
        # down from T_obs until two radii in a row are rejected), then scan down on a grid an
        # eighth of that scale to the smallest radius not rejected, stopping after three
        # rejections in a row.
        step = rtol * t_obs
        miss, r = 0, t_obs
        while miss < 2:
            r = t_obs - step
            if r <= 0.0:
                return 0.0, t_obs
            miss = miss + 1 if not kept(r) else 0
            step *= 2.0
        delta = max((t_obs - r) / 8.0, rtol * t_obs)
        lo, miss, r = t_obs, 0, t_obs - delta
        while miss < 3 and r > 0.0:
            if kept(r):
                lo, miss = r, 0
            else:
                miss += 1
            r -= delta
        if r <= 0.0 and miss < 3:
            return 0.0, t_obs
    # the lower end is the rejected grid radius just below the smallest one kept: the truth
    # may lie anywhere between them, and p(r) is steep there (the interval is narrow)
    return float(max(lo - delta, 0.0)), t_obs


def fit_strauss(
    points: Any,
    window: Window,
    *,
    r: Any = None,
    nboot: int = 0,
    rng: np.random.Generator | None = None,
    level: float = 0.95,
    nd: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> StraussProfile:
    """Fit the Strauss model with its interaction radius profiled over a grid.

    For each radius of ``r`` the pseudo-likelihood is maximised (:func:`strauss_mple`, with
    ``rbord`` = the largest radius of the grid for every one, so the values are comparable, as
    spatstat's ``profilepl``); the radius of largest pseudo-likelihood is kept. When that fit
    is a hard core (``γ = 0``), the pseudo-likelihood rises with ``r`` up to the smallest distance
    from a kept point to another point, and that distance (not the grid value below it) is the
    estimate. With
    ``nboot > 0`` the fitted fixed-n Strauss process is simulated ``nboot`` times in the window
    and refitted the same way, giving intervals of ``r`` and ``γ`` (:data:`INTERVALS`; the Wald
    interval of γ in :class:`StraussFit` holds ``r`` fixed); not when ``γ̂ > 1`` (an attractive
    fit, which no Strauss process has: the pattern is not regular).

    Parameters
    ----------
    points : array_like or point geometries
        At least 3 points inside ``window``.
    window : Window
        The observation window.
    r : array_like, optional
        Increasing candidate radii; default 40 values from 1/80 to 1/8 of the window's shorter side
        (the border correction drops the points nearer the boundary than the largest).
    nboot : int
        Bootstrap patterns (0: none).
    rng : numpy.random.Generator, optional
        Needed when ``nboot > 0``.
    level : float
        Level of the intervals.
    nd : int, optional
        Dummy grid side (default spatstat's rule).
    progress : callable, optional
        ``progress(done, nboot)`` after each bootstrap pattern is simulated and profiled.

    Returns
    -------
    StraussProfile
    """
    xy = _pattern(points, window)
    grid = _grid(r, window)
    level = _level(level)
    nboot = _validate.count("nboot", nboot)
    table, fit = _profile(xy, window, grid, nd, level)
    if nboot == 0 or fit.gamma > 1:  # γ > 1 is no Strauss process: nothing to resample
        return StraussProfile(fit, table)
    rng = _validate.generator("rng", rng)
    proc = fit.process()
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an unreachable hard core is reported by the sampler
        for i in range(nboot):
            sim = np.asarray(proc.sample(window, rng))
            _, f = _profile(sim, window, grid, nd, level)
            rows.append({"r": f.r, "gamma": f.gamma})
            if progress is not None:
                progress(i + 1, nboot)
    boot = pd.DataFrame(rows)
    if fit.hard_core:
        r_ci = hard_core_interval(xy, window, rbord=fit.rbord, nsim=nboot, rng=rng, level=level)
    else:
        r_ci = bootstrap_interval(fit.r, boot["r"], level=level, method=INTERVALS["strauss_r"])
    g_ci = bootstrap_interval(
        fit.gamma, boot["gamma"], level=level, method=INTERVALS["strauss_gamma"]
    )
    # radii and γ are not negative: neither are the ends of their intervals
    r_ci = (max(r_ci[0], 0.0), r_ci[1])
    g_ci = (max(g_ci[0], 0.0), g_ci[1])
    return StraussProfile(fit, table, r_ci, g_ci, nboot, boot)
