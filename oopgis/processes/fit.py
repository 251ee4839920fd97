"""Fitting point processes to an observed pattern: Strauss MPLE, cluster minimum contrast, tests.

Three questions about one pattern in its window, each answered as spatstat does:

- **Is it random?** :func:`csr_test`: a global envelope test of ``L(r) − r`` (spatstat's
  ``mad.test`` / ``dclf.test`` with ``envelope(..., global=TRUE)``), patterns simulated with the
  observed count (the test is then exact under both the Poisson and the binomial null).
- **Regular?** :func:`fit_strauss`: the Strauss model by maximum pseudo-likelihood with the
  Berman–Turner quadrature and the border correction (``ppm(X ~ 1, Strauss(r))``), the
  interaction radius profiled over a grid (``profilepl``), standard errors by the
  Coeurjolly–Rubak sandwich (``vcov.ppm``), intervals for ``r`` and ``γ`` by parametric
  bootstrap (:func:`bootstrap_interval`, the construction per parameter in
  :data:`INTERVALS`).
- **Clustered?** :func:`fit_cluster`: Matérn cluster or Thomas by minimum contrast on ``K``
  (``kppm(X ~ 1, "MatClust", method = "mincon")``), κ reported both per unit area (spatstat)
  and as the expected number of parents in the window (the paper's κ).

:func:`compare_models` puts them side by side with goodness-of-fit envelope tests of each
fitted model.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import pandas as pd
import shapely
from scipy import optimize
from scipy.spatial import cKDTree

from .. import _validate
from .._crs import as_crs, same_crs
from ..errors import CRSError, InvalidParameterError, WindowError
from ..summaries import MAX_EDGE_WEIGHT, N_R, kest
from ..window import Window
from .base import PointProcess, Uniform
from .cluster import MaternCluster, Thomas
from .strauss import Strauss

__all__ = [
    "INTERVALS",
    "INTERVAL_METHODS",
    "MAX_R_GRID",
    "ClusterFit",
    "EnvelopeTest",
    "StraussFit",
    "StraussProfile",
    "bootstrap_interval",
    "hard_core_interval",
    "compare_models",
    "csr_test",
    "duplicated_points",
    "envelope_test",
    "fit_cluster",
    "fit_strauss",
    "k_isotropic",
    "strauss_mple",
]

#: spatstat's ``spatstat.options("ndummy.min")``: the least dummy-grid side of the quadrature.
NDUMMY_MIN = 32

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


# -- checks ---------------------------------------------------------------------------------------
def _coords(points: Any, window: Window) -> np.ndarray:
    """``points`` (coordinates or point geometries) as an ``(n, 2)`` array inside ``window``."""
    if hasattr(points, "geometry") and hasattr(points, "crs"):  # a GeoSeries or GeoDataFrame
        crs = as_crs(points.crs)
        if crs is not None and not crs.name.startswith("Undefined"):
            if window.crs is None or not same_crs(crs, window.crs):
                msg = "the points' CRS differs from the window's; bring them into it first"
                raise CRSError(msg)
        points = shapely.get_coordinates(np.asarray(points.geometry.values))
    elif isinstance(points, shapely.Geometry):
        points = shapely.get_coordinates(points)
    try:
        xy = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
        msg = f"points must be an (n, 2) array of coordinates, got {type(points).__name__}"
        raise InvalidParameterError(msg) from None
    if xy.size == 0:
        xy = xy.reshape(0, 2)
    if xy.ndim != 2 or xy.shape[1] != 2 or not np.isfinite(xy).all():
        msg = f"points must be an (n, 2) array of finite coordinates, got shape {xy.shape}"
        raise InvalidParameterError(msg)
    outside = int(np.count_nonzero(~window.contains(xy)))
    if outside:
        msg = f"{outside} of {len(xy)} points lie outside the window"
        raise InvalidParameterError(msg)
    return xy


def _pattern(points: Any, window: Window) -> np.ndarray:
    """Coordinates of at least 3 points, all inside ``window``, or raise."""
    if not isinstance(window, Window):
        msg = f"window must be an oopgis Window, got {type(window).__name__}"
        raise WindowError(msg)
    xy = _coords(points, window)
    if len(xy) < 3:
        msg = f"a pattern needs at least 3 points to be fitted, got {len(xy)}"
        raise InvalidParameterError(msg)
    repeated = duplicated_points(xy)
    if repeated:
        msg = (
            f"{repeated} of the {len(xy)} points repeat another point's coordinates; the models "
            "are fitted to simple patterns (no two points at one place): remove the duplicates "
            "(keep one point per location) and fit again"
        )
        raise InvalidParameterError(msg)
    return xy


def duplicated_points(xy: np.ndarray) -> int:
    """Count the points that repeat the coordinates of an earlier point (exactly).

    A Strauss fit is undefined on them: a pair at distance 0 is close at every radius, no
    process with ``γ < 1`` makes one, and the pseudo-likelihood's variance is singular.
    spatstat warns (``ppp``: "data contain duplicated points") and fits on; oopgis refuses.

    Parameters
    ----------
    xy : numpy.ndarray
        ``(n, 2)`` coordinates.

    Returns
    -------
    int
        ``n`` minus the number of distinct locations.
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    return len(xy) - len(np.unique(xy + 0.0, axis=0))  # + 0.0: -0.0 and 0.0 are one place


def _check_rng(rng: Any) -> np.random.Generator:
    if not isinstance(rng, np.random.Generator):
        msg = f"rng must be a numpy.random.Generator, got {type(rng).__name__}"
        raise InvalidParameterError(msg)
    return rng


def _level(level: float) -> float:
    level = _validate.real("level", level, positive=True)
    if not level < 1:
        msg = f"level must lie in (0, 1), got {level!r}"
        raise InvalidParameterError(msg)
    return level


def _rmax_rule(window: Window, n: int) -> float:
    """Spatstat's ``rmax.rule("K")``: a quarter of the shorter side, capped for dense patterns."""
    xmin, ymin, xmax, ymax = window.bounds
    return min(min(xmax - xmin, ymax - ymin) / 4.0, math.sqrt(1000.0 / (math.pi * n / window.area)))


# -- K with Ripley's isotropic correction ----------------------------------------------------------
def _iso_weights_rect(
    x: np.ndarray, y: np.ndarray, d: np.ndarray, bounds: tuple[float, float, float, float]
) -> np.ndarray:
    """``1 / (share of the circle of radius d around (x, y) inside the rectangle)``, clipped."""
    xmin, ymin, xmax, ymax = bounds
    edges = (x - xmin, y - ymin, xmax - x, ymax - y)  # left, down, right, up (cyclic order)
    with np.errstate(divide="ignore", invalid="ignore"):
        ang = [np.where(d > e, np.arccos(np.clip(e / d, -1.0, 1.0)), 0.0) for e in edges]
    outside = 2.0 * sum(ang)
    for k in range(4):  # the arcs beyond two adjacent edges overlap past their shared corner
        outside = outside - np.maximum(ang[k] + ang[(k + 1) % 4] - np.pi / 2.0, 0.0)
    with np.errstate(divide="ignore"):
        w = 1.0 / (1.0 - outside / (2.0 * np.pi))
    return np.minimum(w, MAX_EDGE_WEIGHT)


def k_isotropic(points: Any, window: Window, *, r: np.ndarray | None = None) -> pd.DataFrame:
    """Ripley's K with the isotropic edge correction on a rectangle (spatstat ``Kest`` "iso").

    ``K(r) = |W| / (n (n − 1)) Σ_{i≠j} e_ij 1(d_ij <= r)`` with ``e_ij`` the inverse of the share
    of the circle centred at ``x_i`` through ``x_j`` that lies in ``W`` (clipped at
    :data:`~oopgis.summaries.MAX_EDGE_WEIGHT`). This is the estimate spatstat's ``kppm`` and
    ``Lest`` use by default (``correction = "best"``) on a rectangle. On any other window the
    translation correction of :func:`oopgis.summaries.kest` is used instead (``attrs
    ["correction"]`` says which).

    Parameters
    ----------
    points : array_like or point geometries
        ``(n, 2)`` coordinates inside ``window`` (n >= 2).
    window : Window
        The observation window.
    r : array_like, optional
        Increasing distances; default 513 values from 0 to spatstat's ``rmax.rule``.

    Returns
    -------
    pandas.DataFrame
        Columns ``r``, ``theo`` (``π r²``) and ``k``.
    """
    if not isinstance(window, Window):
        msg = f"window must be an oopgis Window, got {type(window).__name__}"
        raise WindowError(msg)
    xy = _coords(points, window)
    n = len(xy)
    if n < 2:
        msg = f"K needs at least 2 points, got {n}"
        raise InvalidParameterError(msg)
    rr = np.linspace(0.0, _rmax_rule(window, n), N_R) if r is None else np.asarray(r, float)
    if not window.is_rectangle:
        k = kest(xy, window, r=rr, correction="translation")["k"].to_numpy()
        out = pd.DataFrame({"r": rr, "theo": np.pi * rr**2, "k": k})
        out.attrs["correction"] = "translation"
        return out
    tree = cKDTree(xy)
    ij = tree.query_pairs(rr[-1] * (1 + 1e-9) + 1e-300, output_type="ndarray")
    i = np.concatenate([ij[:, 0], ij[:, 1]])
    j = np.concatenate([ij[:, 1], ij[:, 0]])
    d = np.hypot(xy[i, 0] - xy[j, 0], xy[i, 1] - xy[j, 1])
    w = _iso_weights_rect(xy[i, 0], xy[i, 1], d, window.bounds)
    order = np.argsort(d, kind="stable")
    csum = np.concatenate([[0.0], np.cumsum(w[order])])
    k = csum[np.searchsorted(d[order], rr, side="right")] * window.area / (n * (n - 1.0))
    out = pd.DataFrame({"r": rr, "theo": np.pi * rr**2, "k": k})
    out.attrs["correction"] = "isotropic"
    return out


# -- parametric-bootstrap intervals ----------------------------------------------------------------
#: The bootstrap interval constructions :func:`bootstrap_interval` knows.
INTERVAL_METHODS = ("percentile", "basic", "basic-log", "bc")

#: The construction used for each parameter (see :func:`bootstrap_interval`; the coverage of
#: every construction is measured by ``scripts/fit_coverage.py``, ``results/fit-coverage.json``):
#:
#: - the radius of a hard-core fit is the smallest distance from a kept point to another, never
#:   below the true ``r``, and every replicate lies above the estimate in turn: a percentile
#:   interval then misses the truth almost always, and the basic one, built on the excess
#:   ``r* − r̂``, still covered only 85 % at 40 patterns (the excess shrinks as the packing
#:   tightens, so replicates at ``r̂ > r`` understate it). The hard-core ``r`` is therefore
#:   bounded by inverting a Monte Carlo test (:func:`hard_core_interval`): exact up to
#:   simulation error, with ``r̂`` itself as the upper end;
#: - the minimum-contrast κ is biased upward (by about 15–20 % in the median for 6–10 parents
#:   in the window) and its error is multiplicative: the basic interval on the log scale
#:   corrects both, and ``μ = λ̂ / κ`` follows it;
#: - the profiled ``r`` of a soft core, the MPLE ``γ`` and the cluster scale are close to
#:   median-unbiased: percentile intervals.
INTERVALS = {
    "strauss_r": "percentile",
    "strauss_r_hard_core": "inversion",
    "strauss_gamma": "percentile",
    "cluster_kappa": "basic-log",
    "cluster_scale": "percentile",
    "cluster_mu": "basic-log",
}


def bootstrap_interval(
    estimate: float, boot: Any, *, level: float = 0.95, method: str = "basic-log"
) -> tuple[float, float]:
    """Return a parametric-bootstrap interval from an estimate and its bootstrap replicates.

    With ``Q`` the quantiles of the replicates ``θ*`` (refits of patterns simulated from the
    fitted model) and ``a = (1 − level) / 2``:

    - ``"percentile"``: ``[Q(a), Q(1 − a)]``; right only for an unbiased, symmetric
      estimator (up to a transformation), and wrong for the biased minimum-contrast κ;
    - ``"basic"``: ``[2θ̂ − Q(1 − a), 2θ̂ − Q(a)]``, the quantiles of ``θ* − θ̂`` standing
      in for those of ``θ̂ − θ``; it corrects a bias that does not depend on ``θ``;
    - ``"basic-log"``: the same on ``log θ`` (``θ̂² / Q(1 − a)``, ``θ̂² / Q(a)``) for a
      positive parameter whose error is multiplicative (its spread grows with ``θ``);
    - ``"bc"``: Efron's bias-corrected percentile, ``Q(Φ(2 z0 ± z))`` with ``z0`` =
      ``Φ⁻¹(share of θ* below θ̂, ties counted half)``.

    Parameters
    ----------
    estimate : float
        The fitted value ``θ̂``.
    boot : array_like
        Bootstrap replicates (NaN dropped; at least 2).
    level : float
        Interval level.
    method : {"percentile", "basic", "basic-log", "bc"}
        Construction.

    Returns
    -------
    tuple of float
        ``(lo, hi)``. ``"basic-log"`` at ``θ̂ = 0`` (a hard core: every replicate of a
        hard-core fit is one too) gives ``(0, Q(1 − a))``; a replicate at 0 makes its upper end
        infinite.
    """
    if method not in INTERVAL_METHODS:
        msg = f"unknown interval method {method!r}; choose one of {', '.join(INTERVAL_METHODS)}"
        raise InvalidParameterError(msg)
    level = _level(level)
    v = np.asarray(boot, dtype=np.float64).reshape(-1)
    v = v[~np.isnan(v)]
    if len(v) < 2:
        msg = f"a bootstrap interval needs at least 2 replicates, got {len(v)}"
        raise InvalidParameterError(msg)
    a = (1.0 - level) / 2.0
    est = float(estimate)
    if method == "percentile":
        lo, hi = np.quantile(v, [a, 1.0 - a])
        return float(lo), float(hi)
    if method == "basic":
        lo, hi = np.quantile(v, [a, 1.0 - a])
        return float(2.0 * est - hi), float(2.0 * est - lo)
    if method == "basic-log":
        if est < 0 or (v < 0).any():
            msg = "a log-scale interval needs a non-negative estimate and replicates"
            raise InvalidParameterError(msg)
        if est == 0.0:
            return 0.0, float(np.quantile(v, 1.0 - a))
        with np.errstate(divide="ignore"):
            lv = np.log(v)
        # replicates at 0 (hard cores) are −∞ here: quantiles without interpolation then
        if np.isfinite(lv).all():
            qlo, qhi = np.quantile(lv, [a, 1.0 - a])
        else:
            qlo, qhi = np.quantile(lv, [a, 1.0 - a], method="inverted_cdf")
        le = math.log(est)
        with np.errstate(over="ignore"):
            return float(np.exp(2.0 * le - qhi)), float(np.exp(2.0 * le - qlo))
    from scipy.stats import norm

    share = (np.count_nonzero(v < est) + 0.5 * np.count_nonzero(v == est)) / len(v)
    share = min(max(share, 0.5 / len(v)), 1.0 - 0.5 / len(v))
    z0 = float(norm.ppf(share))
    z = float(norm.ppf(1.0 - a))
    lo, hi = np.quantile(v, [float(norm.cdf(2 * z0 - z)), float(norm.cdf(2 * z0 + z))])
    return float(lo), float(hi)


# -- Strauss: Berman–Turner quadrature -------------------------------------------------------------
@dataclass(frozen=True)
class _Quadrature:
    """Data then dummy points with counting weights, their boundary distances."""

    points: np.ndarray
    weights: np.ndarray
    is_data: np.ndarray
    bdist: np.ndarray
    n_dummy: int


def _quadrature(xy: np.ndarray, window: Window, nd: int | None) -> _Quadrature:
    """Build spatstat's default ``quadscheme`` for a pattern.

    An ``nd × nd`` grid of cell middles (with the corners of a rectangle) and counting weights
    on ``nd × nd`` tiles, a point on a tile edge counted in the tile below it
    (:func:`_tile_of`). The middles and the tile areas are computed with spatstat's own
    arithmetic (``gridcentres``, ``area / nd²``). On any other polygon the middles inside it are
    kept, each tile's area is its exact intersection with the window, and a tile the window
    clips without holding a middle gets one dummy point inside the clipped piece (spatstat uses
    a pixel mask there).
    """
    n = len(xy)
    if nd is None:
        nd = max(NDUMMY_MIN, 10 * math.ceil(2.0 * math.sqrt(n) / 10.0))
    nd = _validate.count("nd", nd)
    if nd < 2:
        msg = f"nd must be at least 2, got {nd}"
        raise InvalidParameterError(msg)
    xmin, ymin, xmax, ymax = window.bounds
    sx, sy = (xmax - xmin) / nd, (ymax - ymin) / nd
    # gridcentres: seq(xmin, xmax, length.out = 2 nd + 1)[2 k], i.e. xmin + (2k − 1) · half-step
    gx = xmin + (2.0 * np.arange(nd) + 1.0) * ((xmax - xmin) / (2 * nd))
    gy = ymin + (2.0 * np.arange(nd) + 1.0) * ((ymax - ymin) / (2 * nd))
    dummy = np.column_stack([np.tile(gx, nd), np.repeat(gy, nd)])
    corners = np.array([[xmin, ymin], [xmax, ymin], [xmin, ymax], [xmax, ymax]])
    if window.is_rectangle:
        dummy = np.vstack([dummy, corners])
        tile_area = np.full(nd * nd, (xmax - xmin) * (ymax - ymin) / (nd * nd))
    else:
        col, row = np.arange(nd * nd) % nd, np.arange(nd * nd) // nd
        cells = shapely.box(
            xmin + sx * col, ymin + sy * row, xmin + sx * (col + 1), ymin + sy * (row + 1)
        )
        pieces = shapely.intersection(cells, window.geometry)
        tile_area = shapely.area(pieces)
        dummy = dummy[window.contains(dummy)]
        # a tile the window only clips (its middle outside) gets a dummy point inside it,
        # so the weights still add up to the window's area
        have = np.zeros(nd * nd, dtype=bool)
        have[_tile_of(dummy, window.bounds, nd)] = True
        empty = np.flatnonzero((tile_area > 0) & ~have)
        if len(empty):
            extra = shapely.get_coordinates(shapely.point_on_surface(pieces[empty]))
            dummy = np.vstack([dummy, extra])
    pts = np.vstack([xy, dummy])
    tile = _tile_of(pts, window.bounds, nd)
    counts = np.bincount(tile, minlength=nd * nd)
    weights = tile_area[tile] / counts[tile]
    is_data = np.zeros(len(pts), dtype=bool)
    is_data[:n] = True
    if window.is_rectangle:  # the same distances, without a geometry per point
        bdist = np.minimum(
            np.minimum(pts[:, 0] - xmin, xmax - pts[:, 0]),
            np.minimum(pts[:, 1] - ymin, ymax - pts[:, 1]),
        )
    else:
        bdist = shapely.distance(window.geometry.boundary, shapely.points(pts))
    return _Quadrature(pts, weights, is_data, np.asarray(bdist), len(dummy))


def _grid1index(x: np.ndarray, lo: float, hi: float, nd: int) -> np.ndarray:
    """Return the 0-based tile of each coordinate along one axis, as spatstat numbers it.

    spatstat's ``grid1index``: ``i = ceiling(nd · (x − lo) / (hi − lo))`` clamped to
    ``1 … nd`` (here minus one). A coordinate on an inner tile edge belongs to the tile below
    it, the window's lower edge to the first tile and its upper edge to the last. The
    expression is evaluated in spatstat's order, so a point exactly on an edge (integer
    coordinates on an integer grid, say) lands in the same tile as in spatstat.
    """
    i = np.ceil(nd * (x - lo) / (hi - lo)).astype(np.int64)
    return np.clip(i, 1, nd) - 1


def _tile_of(pts: np.ndarray, bounds: tuple[float, float, float, float], nd: int) -> np.ndarray:
    """Return the index (row-major, ``x`` fastest) of the ``nd × nd`` tile holding each point.

    spatstat's ``gridindex``; see :func:`_grid1index` for the rule on tile edges.
    """
    xmin, ymin, xmax, ymax = bounds
    ix = _grid1index(pts[:, 0], xmin, xmax, nd)
    iy = _grid1index(pts[:, 1], ymin, ymax, nd)
    return iy * nd + ix


def _neighbour_counts(q: _Quadrature, xy: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Count the data points within each radius of the grid around each quadrature point.

    Returns the ``(n_quad, len(grid))`` counts (closed disk, spatstat's ``d <= r``); a data
    point does not count itself.
    """
    tq, td = cKDTree(q.points), cKDTree(xy)
    sdm = tq.sparse_distance_matrix(td, grid[-1] * (1 + 1e-12), output_type="ndarray")
    i, j, v = sdm["i"], sdm["j"], sdm["v"]
    keep = ~((i < len(xy)) & (i == j))
    i, v = i[keep], v[keep]
    v = np.hypot(q.points[i, 0] - xy[j[keep], 0], q.points[i, 1] - xy[j[keep], 1])
    k = np.searchsorted(grid, v, side="left")  # first grid value >= v
    inside = k < len(grid)
    counts = np.zeros((len(q.points), len(grid) + 1))
    np.add.at(counts, (i[inside], k[inside]), 1.0)
    return np.cumsum(counts[:, :-1], axis=1)


def _poisson_mpl(t: np.ndarray, q: _Quadrature, ok: np.ndarray) -> tuple[np.ndarray, float, bool]:
    """Maximise ``Σ_data θ·m − Σ w exp(θ·m)`` over ``ok`` quadrature points (Newton).

    Returns ``(θ, log PL, hard)``; ``hard`` when no kept data point has a neighbour, so that
    ``log γ = −∞`` (a hard core): then ``β`` is fitted on the points with ``t = 0``.
    """
    z = q.is_data[ok]
    w = q.weights[ok]
    tt = t[ok]
    nz = float(z.sum())
    if nz == 0:
        msg = "no data point lies farther than the border distance from the window's boundary"
        raise InvalidParameterError(msg)
    if not (tt[z] > 0).any():
        free = tt == 0
        beta = nz / float(w[free].sum())
        logpl = nz * math.log(beta) - beta * float(w[free].sum())
        return np.array([math.log(beta), -np.inf]), logpl, True
    m = np.column_stack([np.ones(len(tt)), tt])
    s_data = m[z].sum(axis=0)
    theta = np.array([math.log(nz / float(w.sum())), 0.0])

    def loglik(th: np.ndarray) -> float:
        return float(s_data @ th - np.sum(w * np.exp(m @ th)))

    cur = loglik(theta)
    for _ in range(100):
        lam = w * np.exp(m @ theta)
        grad = s_data - m.T @ lam
        hess = (m * lam[:, None]).T @ m
        try:
            step = np.linalg.solve(hess, grad)
        except np.linalg.LinAlgError:
            msg = "the Strauss pseudo-likelihood is singular here (every point has the same count)"
            raise InvalidParameterError(msg) from None
        a = 1.0
        while a > 1e-10:
            new = theta + a * step
            val = loglik(new)
            if val >= cur - 1e-12:
                break
            a /= 2.0
        theta, done = new, abs(val - cur) < 1e-12 * (1 + abs(cur))
        cur = val
        if done and float(np.abs(step).max()) < 1e-9:
            break
    return theta, cur, False


def _poisson_mpl_grid(
    counts: np.ndarray, q: _Quadrature, ok: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_poisson_mpl` at every column of ``counts`` at once (the profile over ``r``).

    The same Newton iteration with step halving, run on all radii together (one radius's
    step is halved only while its own pseudo-likelihood would fall): the same optimum as one
    radius at a time, in one array pass per iteration.

    Returns
    -------
    tuple of numpy.ndarray
        ``log β``, ``log γ`` (``−∞`` for a hard core) and the log PL, per column.
    """
    z = q.is_data[ok]
    w = q.weights[ok]
    tt = counts[ok]  # (n_ok, k)
    nz = float(z.sum())
    if nz == 0:
        msg = "no data point lies farther than the border distance from the window's boundary"
        raise InvalidParameterError(msg)
    k = tt.shape[1]
    hard = ~(tt[z] > 0).any(axis=0)
    sum_t = tt[z].sum(axis=0)
    a = np.full(k, math.log(nz / float(w.sum())))
    b = np.zeros(k)
    # a hard core: log γ = −∞, β fitted on the points with t = 0
    free_w = (w[:, None] * (tt == 0)).sum(axis=0)
    soft = np.flatnonzero(~hard)
    if len(soft):
        ts = tt[:, soft]

        def loglik(aa: np.ndarray, bb: np.ndarray) -> np.ndarray:
            with np.errstate(over="ignore"):
                lam = w[:, None] * np.exp(aa + ts * bb)
            return nz * aa + sum_t[soft] * bb - lam.sum(axis=0)

        aa, bb = a[soft], b[soft]
        cur = loglik(aa, bb)
        active = np.ones(len(soft), dtype=bool)
        for _ in range(100):
            lam = w[:, None] * np.exp(aa + ts * bb)
            g0 = nz - lam.sum(axis=0)
            g1 = sum_t[soft] - (ts * lam).sum(axis=0)
            h00 = lam.sum(axis=0)
            h01 = (ts * lam).sum(axis=0)
            h11 = (ts * ts * lam).sum(axis=0)
            det = h00 * h11 - h01 * h01
            if (det[active] <= 0).any():
                msg = (
                    "the Strauss pseudo-likelihood is singular here (every point has the same "
                    "count)"
                )
                raise InvalidParameterError(msg)
            with np.errstate(divide="ignore", invalid="ignore"):
                s0 = np.where(active, (h11 * g0 - h01 * g1) / det, 0.0)
                s1 = np.where(active, (h00 * g1 - h01 * g0) / det, 0.0)
            step = np.ones(len(soft))
            new = loglik(aa + s0, bb + s1)
            for _ in range(34):  # halve until no radius's value falls (2^-34 < 1e-10)
                worse = new < cur - 1e-12
                if not worse.any():
                    break
                step = np.where(worse, step / 2.0, step)
                new = np.where(worse, loglik(aa + step * s0, bb + step * s1), new)
            aa, bb = aa + step * s0, bb + step * s1
            done = (np.abs(new - cur) < 1e-12 * (1 + np.abs(cur))) & (
                np.maximum(np.abs(s0), np.abs(s1)) < 1e-9
            )
            cur = new
            active &= ~done
            if not active.any():
                break
        a[soft], b[soft] = aa, bb
        logpl = np.empty(k)
        logpl[soft] = cur
    else:
        logpl = np.empty(k)
    hk = np.flatnonzero(hard)
    if len(hk):
        beta = nz / free_w[hk]
        a[hk] = np.log(beta)
        b[hk] = -np.inf
        logpl[hk] = nz * np.log(beta) - beta * free_w[hk]
    return a, b, logpl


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
    rng = _check_rng(rng)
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
    rng = _check_rng(rng)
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


# -- cluster models by minimum contrast ------------------------------------------------------------
def _matclust_h(u: np.ndarray) -> np.ndarray:
    """Return ``κ (K(r) − π r²)`` of the Matérn cluster process at ``u = r / r0`` (any shape).

    The distribution function of the distance between two offspring of one parent (spatstat's
    ``Hfun``), as :func:`oopgis.summaries.k_matern_cluster` has it, without its checks (the
    contrast is evaluated hundreds of times per fit).
    """
    z = np.minimum(np.asarray(u, dtype=np.float64) / 2.0, 1.0)
    s = np.sqrt(1.0 - z * z)
    return 2.0 + ((8.0 * z * z - 4.0) * np.arccos(z) - 2.0 * np.arcsin(z) + (4.0 * z * s) * (s * s)
                  - 6.0 * z * s) / np.pi  # fmt: skip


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
    rng = _check_rng(rng)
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


# -- global envelope tests -------------------------------------------------------------------------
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
    rng = _check_rng(rng)
    nsim = _validate.count("nsim", nsim)
    if nsim < 1:
        msg = "nsim must be at least 1"
        raise InvalidParameterError(msg)
    if test not in ("mad", "dclf"):
        msg = f"unknown test {test!r}; choose 'mad' or 'dclf'"
        raise InvalidParameterError(msg)
    alpha = _level(alpha)
    hi = (
        _rmax_rule(window, len(xy)) if rmax is None else _validate.real("rmax", rmax, positive=True)
    )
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


# -- model comparison ------------------------------------------------------------------------------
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
    rng = _check_rng(rng)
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
