"""Second-order summary functions (K, L, pair correlation) and simulation envelopes."""

from __future__ import annotations

import math
import numbers
import sys
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd
import shapely
from scipy.spatial import cKDTree

from . import _validate
from ._crs import as_crs, crs_name
from .errors import CRSError, InvalidParameterError
from .window import Window

__all__ = [
    "MAX_EDGE_WEIGHT",
    "N_R",
    "close_pairs",
    "envelope",
    "k_matern_cluster",
    "k_poisson",
    "k_thomas",
    "kest",
    "lest",
    "pcf",
]


#: Number of distance values in the default ``r`` grid (spatstat's default).
N_R = 513

#: Largest translation edge-correction weight; larger weights are clipped (spatstat's
#: ``spatstat.options("maxedgewt")`` default).
MAX_EDGE_WEIGHT = 100.0

#: Coordinates handled per batch when translating a polygonal window for the edge weights.
_COORD_BATCH = 1_000_000

_CORRECTIONS = {
    "translation": "translation",
    "translate": "translation",
    "trans": "translation",
    "border": "border",
    "none": "none",
}


# -- theoretical K functions ------------------------------------------------------------------
def k_poisson(r: float | np.ndarray) -> float | np.ndarray:
    """K function of the homogeneous Poisson process, ``K(r) = π r²``.

    Parameters
    ----------
    r : float or array_like
        Distances (>= 0).

    Returns
    -------
    float or numpy.ndarray
        ``π r²``, a float for scalar ``r``.
    """
    rr = _distances("r", r)
    return _scalar_or_array(np.pi * rr**2)


def _matern_h(z: np.ndarray) -> np.ndarray:
    """Distribution function of the distance between two uniform points in a disk of radius 1/2.

    ``h(z) = P(|U - V| <= 2 R z)`` for ``U, V`` uniform in a disk of radius ``R``; it rises from
    ``h(0) = 0`` to ``h(1) = 1`` and stays 1 beyond (spatstat's ``Hfun`` of the Matérn cluster
    model).
    """
    z = np.asarray(z, dtype=np.float64)
    h = np.ones_like(z)
    inside = z < 1
    zi = z[inside]
    s = np.sqrt(1.0 - zi**2)
    h[inside] = (
        2.0
        + (
            (8.0 * zi**2 - 4.0) * np.arccos(zi)
            - 2.0 * np.arcsin(zi)
            + 4.0 * zi * s**3
            - 6.0 * zi * s
        )
        / np.pi
    )
    return h


def k_matern_cluster(r: float | np.ndarray, *, kappa: float, r0: float) -> float | np.ndarray:
    """K function of the Matérn cluster process.

    ``K(r) = π r² + h(r / (2 r0)) / κ`` with, for ``z < 1``,
    ``h(z) = 2 + [(8z² − 4) arccos z − 2 arcsin z + 4z √((1 − z²)³) − 6z √(1 − z²)] / π``
    and ``h(z) = 1`` for ``z >= 1``: ``h`` is the distribution function of the distance between
    two offspring of one parent, so ``K(r) → π r² + 1/κ`` once ``r >= 2 r0``. This is spatstat's
    ``MatClust`` K function (``Hfun`` in ``clusterinfo.R``); the number of offspring per cluster
    does not enter.

    Parameters
    ----------
    r : float or array_like
        Distances (>= 0).
    kappa : float
        Intensity of the parents, per unit area (spatstat's ``kappa``; not the expected number
        of parents in the window).
    r0 : float
        Cluster radius (spatstat's ``scale``): offspring are uniform in a disk of this radius.

    Returns
    -------
    float or numpy.ndarray
        ``K(r)``, a float for scalar ``r``.
    """
    kappa = _validate.real("kappa", kappa, positive=True)
    r0 = _validate.real("r0", r0, positive=True)
    rr = _distances("r", r)
    return _scalar_or_array(np.pi * rr**2 + _matern_h(rr / (2.0 * r0)) / kappa)


def k_thomas(r: float | np.ndarray, *, kappa: float, sigma: float) -> float | np.ndarray:
    """K function of the (modified) Thomas process.

    ``K(r) = π r² + (1 − exp(−r² / (4 σ²))) / κ`` (spatstat's ``Thomas`` K function): offspring
    are isotropic Gaussian with standard deviation ``σ`` per coordinate around the parents.

    Parameters
    ----------
    r : float or array_like
        Distances (>= 0).
    kappa : float
        Intensity of the parents, per unit area.
    sigma : float
        Standard deviation of the offspring displacement in each coordinate (spatstat's
        ``scale``).

    Returns
    -------
    float or numpy.ndarray
        ``K(r)``, a float for scalar ``r``.
    """
    kappa = _validate.real("kappa", kappa, positive=True)
    sigma = _validate.real("sigma", sigma, positive=True)
    rr = _distances("r", r)
    return _scalar_or_array(np.pi * rr**2 - np.expm1(-(rr**2) / (4.0 * sigma**2)) / kappa)


# -- estimators -------------------------------------------------------------------------------
def kest(
    points: Any,
    window: Window,
    *,
    r: np.ndarray | None = None,
    correction: str = "translation",
    intensity: float | None = None,
) -> pd.DataFrame:
    """Ripley's K function of a point pattern in any polygonal window (spatstat ``Kest``).

    With ``n`` points, pair distances ``d_ij`` and ``|W|`` the window's area:

    - ``"translation"`` (Ohser–Stoyan):
      ``K(r) = Σ_{i≠j} e_ij 1(d_ij <= r) / (λ² |W|)`` with
      ``e_ij = |W| / |W ∩ (W + x_i − x_j)|`` (closed form ``ab / ((a − |dx|)(b − |dy|))`` on an
      axis-aligned rectangle, exact shapely intersections on any other window, holes and several
      parts included; weights above :data:`MAX_EDGE_WEIGHT` are clipped as in spatstat) and
      ``λ² = n(n − 1) / |W|²``. On a rectangle ``K`` is NaN for ``r`` at or beyond the shorter
      side, where the correction is undefined (spatstat does the same).
    - ``"border"`` (reduced sample): with ``b_i`` the distance from ``x_i`` to the window's
      boundary (outer and hole rings),
      ``K(r) = Σ_i 1(b_i >= r) #{j ≠ i: d_ij <= r} / (λ #{i: b_i >= r})`` with ``λ = n / |W|``;
      NaN where no point lies at least ``r`` from the boundary. As spatstat's, it is biased
      low by about ``|W| ā / (n |E|)`` (``E`` the window eroded by ``r``, ``ā`` the mean area
      of ``D(x, r) ∩ E`` over ``x`` in ``E``): 1–2 % for 100 points in the paper's window.
    - ``"none"``: ``Σ_{i≠j} 1(d_ij <= r) / (λ² |W|)``, biased downwards by edge effects.

    Parameters
    ----------
    points : array_like, geopandas.GeoSeries, geopandas.GeoDataFrame or shapely geometry
        ``(n, 2)`` coordinates, all inside ``window`` (the closed polygon); or point
        geometries (a GeoSeries or GeoDataFrame of Points/MultiPoints whose CRS must be the
        window's, a shapely Point or MultiPoint).
    window : Window
        The observation window the pattern was sampled in.
    r : array_like, optional
        Increasing distances >= 0. Default: 513 values from 0 to spatstat's rule of thumb,
        a quarter of the shorter side of the window's bounding box (capped at
        ``sqrt(1000 / (π λ))``, the distance holding about 1000 neighbours, for dense patterns).
    correction : {"translation", "border", "none"}
        Edge correction (``"translate"`` and ``"trans"`` are accepted as in spatstat).
    intensity : float, optional
        Known intensity ``λ`` (points per unit area) of the model, used instead of the
        estimates above (``λ²`` becomes ``intensity²``). With it the translation estimator is
        unbiased for any stationary process; without it, it is ratio-unbiased (exactly unbiased
        for a binomial pattern).

    Returns
    -------
    pandas.DataFrame
        Columns ``r``, ``theo`` (``π r²``) and ``k``.

    Notes
    -----
    With fewer than two points (and no ``intensity``) there is no pair to count and ``K`` is not
    estimable: the ``k`` column is then all NaN rather than an error, so patterns of a random
    size (Poisson) can be summarised in bulk; :func:`envelope` ignores such curves.
    """
    xy = _points(points, window)
    corr = _correction(correction)
    lam = None if intensity is None else _validate.real("intensity", intensity, positive=True)
    rr = _r_values(r, window, len(xy))
    out = pd.DataFrame({"r": rr, "theo": np.pi * rr**2})
    out["k"] = _k_values(xy, window, rr, corr, lam)
    return out


def lest(points: Any, window: Window, **kw: Any) -> pd.DataFrame:
    """Besag's L function ``L(r) = sqrt(K(r) / π)`` (spatstat ``Lest``).

    Parameters
    ----------
    points : array_like, geopandas.GeoSeries, geopandas.GeoDataFrame or shapely geometry
        ``(n, 2)`` coordinates inside ``window``, or point geometries as in :func:`kest`.
    window : Window
        The observation window.
    **kw
        Passed to :func:`kest` (``r``, ``correction``, ``intensity``).

    Returns
    -------
    pandas.DataFrame
        Columns ``r``, ``theo`` (``= r``, the Poisson value) and ``l``; NaN where ``K`` is.
    """
    k = kest(points, window, **kw)
    return pd.DataFrame({"r": k["r"], "theo": k["r"].copy(), "l": np.sqrt(k["k"] / np.pi)})


def pcf(
    points: Any,
    window: Window,
    *,
    r: np.ndarray | None = None,
    bandwidth: float | None = None,
    intensity: float | None = None,
) -> pd.DataFrame:
    """Pair correlation function with an Epanechnikov kernel and translation correction.

    ``g(r) = Σ_{i≠j} κ_h(r − d_ij) e_ij / (2π r λ² |W|)`` with the translation weights and
    ``λ² = n(n − 1) / |W|²`` of :func:`kest` and ``κ_h`` the Epanechnikov kernel of standard
    deviation ``bandwidth`` (half-width ``h = √5 · bandwidth``). This is spatstat's classic
    ``pcf.ppp`` estimator (``divisor = "r"``, no correction near ``r = 0``), so ``g`` is biased
    downwards for ``r < h`` and NaN at ``r = 0``.

    Parameters
    ----------
    points : array_like, geopandas.GeoSeries, geopandas.GeoDataFrame or shapely geometry
        ``(n, 2)`` coordinates inside ``window``, or point geometries as in :func:`kest`.
    window : Window
        The observation window.
    r : array_like, optional
        Increasing distances >= 0; default as in :func:`kest`.
    bandwidth : float, optional
        Kernel standard deviation. Default: Stoyan's rule (spatstat ``bw.stoyan``),
        ``0.15 / sqrt(5 λ)`` with ``λ = n / |W|``.
    intensity : float, optional
        Known intensity used instead of the estimate, as in :func:`kest`.

    Returns
    -------
    pandas.DataFrame
        Columns ``r``, ``theo`` (1, the Poisson value) and ``g``; ``g`` is all NaN with fewer
        than two points.
    """
    xy = _points(points, window)
    n = len(xy)
    lam = None if intensity is None else _validate.real("intensity", intensity, positive=True)
    rr = _r_values(r, window, n)
    out = pd.DataFrame({"r": rr, "theo": np.ones_like(rr)})
    if bandwidth is None:
        bw = 0.15 / math.sqrt(5.0 * max(n, 1) / window.area)
    else:
        bw = _validate.real("bandwidth", bandwidth, positive=True)
    half = math.sqrt(5.0) * bw
    g = np.full(len(rr), np.nan)
    if n >= 2:
        d, dx, dy = _pairs(xy, rr[-1] + half)
        w = _translation_weights(dx, dy, window)
        order = np.argsort(d, kind="stable")
        d, w = d[order], w[order]
        # prefix sums of w, w d, w d² give Σ w (1 − (r − d)² / h²) over |r − d| < h in O(log p)
        c0 = np.concatenate([[0.0], np.cumsum(w)])
        c1 = np.concatenate([[0.0], np.cumsum(w * d)])
        c2 = np.concatenate([[0.0], np.cumsum(w * d * d)])
        lo = np.searchsorted(d, rr - half, side="right")
        hi = np.searchsorted(d, rr + half, side="left")
        s0, s1, s2 = c0[hi] - c0[lo], c1[hi] - c1[lo], c2[hi] - c2[lo]
        ksum = 0.75 / half * (s0 - (rr * rr * s0 - 2.0 * rr * s1 + s2) / half**2)
        ksum = np.maximum(ksum, 0.0)  # rounding in the prefix sums
        scale = _pair_scale(n, window, lam)
        with np.errstate(divide="ignore", invalid="ignore"):
            # each unordered pair stands for the two ordered pairs (i, j), (j, i)
            g = np.where(rr > 0, 2.0 * ksum * scale / (2.0 * np.pi * rr), np.nan)
    out["g"] = g
    return out


def close_pairs(points: Any, d: float) -> int:
    """Count the unordered pairs strictly closer than ``d`` (the Strauss interaction count).

    Points exactly ``d`` apart (by ``numpy.hypot`` of the coordinate differences) are not close.

    Parameters
    ----------
    points : array_like, geopandas.GeoSeries, geopandas.GeoDataFrame or shapely geometry
        ``(n, 2)`` coordinates, or point geometries as in :func:`kest`.
    d : float
        Interaction distance (>= 0).

    Returns
    -------
    int
        ``#{i < j : |x_i − x_j| < d}``.
    """
    xy = _points(points, None)
    d = _validate.real("d", d, minimum=0.0)
    if len(xy) < 2 or d == 0:
        return 0
    dist, _, _ = _pairs(xy, d)
    return int(np.count_nonzero(dist < d))


def envelope(
    sampler: Any,
    window: Window,
    rng: np.random.Generator,
    *,
    nsim: int = 99,
    fun: Callable[..., pd.DataFrame] = kest,
    r: np.ndarray | None = None,
    alpha: float = 0.05,
    observed: Any = None,
    savefuns: bool = False,
    **kw: Any,
) -> pd.DataFrame:
    """Pointwise simulation envelope of a summary function (spatstat ``envelope``).

    Draws ``nsim`` patterns ``sampler.sample(window, rng)``, evaluates ``fun`` on each at the
    same distances and reports, at each ``r``, the mean and the ``alpha / 2`` and
    ``1 − alpha / 2`` quantiles (numpy's linear interpolation) of the simulated values.

    Parameters
    ----------
    sampler : object
        Anything with ``.sample(window, rng) -> (k, 2) array``, e.g. :class:`~oopgis.Poisson`.
    window : Window
        Window the patterns are drawn in and summarised on.
    rng : numpy.random.Generator
        The only source of randomness; a fixed seed reproduces the envelope.
    nsim : int
        Number of simulated patterns (>= 1).
    fun : callable
        ``fun(points, window, r=..., **kw) -> DataFrame`` with columns ``r``, ``theo`` and one
        estimate column: :func:`kest` (default), :func:`lest` or :func:`pcf`.
    r : array_like, optional
        Distances. Default: :func:`kest`'s grid for ``observed`` when given, else 513 values
        from 0 to a quarter of the shorter side of the window's bounding box.
    alpha : float
        Pointwise level in (0, 1): the band holds the central ``1 − alpha`` of the simulated
        values at each ``r``. spatstat's default (``nrank = 1``: simulated minimum and maximum)
        corresponds to ``alpha = 2 / (nsim + 1)`` up to the quantile interpolation.
    observed : array_like, geopandas.GeoSeries, geopandas.GeoDataFrame or shapely geometry
        A data pattern in ``window`` (coordinates or point geometries as in :func:`kest`);
        its summary is added as column ``obs``.
    savefuns : bool
        Also keep the ``(nsim, len(r))`` simulated values in ``result.attrs["simfuns"]``.
    **kw
        Passed to ``fun`` (e.g. ``correction="border"``).

    Returns
    -------
    pandas.DataFrame
        Columns ``r``, ``obs`` (only with ``observed``), ``theo``, ``mean``, ``lo``, ``hi``.
        Simulated values that are NaN (e.g. patterns with fewer than two points) are left out
        of the mean and quantiles at that ``r``; where every one is NaN the row is NaN.
    """
    if not isinstance(rng, np.random.Generator):
        msg = f"rng must be a numpy.random.Generator, got {type(rng).__name__}"
        raise InvalidParameterError(msg)
    if not callable(getattr(sampler, "sample", None)):
        msg = f"sampler must have a .sample(window, rng) method, got {type(sampler).__name__}"
        raise InvalidParameterError(msg)
    if not callable(fun):
        msg = f"fun must be a summary function such as kest, got {fun!r}"
        raise InvalidParameterError(msg)
    nsim = _validate.count("nsim", nsim)
    if nsim < 1:
        msg = "nsim must be at least 1"
        raise InvalidParameterError(msg)
    alpha = _validate.real("alpha", alpha, positive=True)
    if not alpha < 1:
        msg = f"alpha must lie in (0, 1), got {alpha!r}"
        raise InvalidParameterError(msg)
    obs_xy = None if observed is None else _points(observed, window)
    rr = _r_values(r, window, None if obs_xy is None else len(obs_xy))

    obs = None
    if obs_xy is not None:
        df = fun(obs_xy, window, r=rr, **kw)
        obs = _estimate_column(df, fun)
    sims = np.empty((nsim, len(rr)))
    theo = None
    for i in range(nsim):
        df = fun(sampler.sample(window, rng), window, r=rr, **kw)
        sims[i] = _estimate_column(df, fun)
        if theo is None:
            theo = df["theo"].to_numpy(dtype=np.float64)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns give NaN, silently
        mean = np.nanmean(sims, axis=0)
        lo, hi = np.nanquantile(sims, [alpha / 2.0, 1.0 - alpha / 2.0], axis=0)
    out = pd.DataFrame({"r": rr})
    if obs is not None:
        out["obs"] = obs
    out["theo"] = theo
    out["mean"] = mean
    out["lo"] = lo
    out["hi"] = hi
    out.attrs["nsim"] = nsim
    out.attrs["alpha"] = alpha
    if savefuns:
        out.attrs["simfuns"] = sims
    return out


# -- helpers ------------------------------------------------------------------------------------
def _scalar_or_array(values: np.ndarray) -> float | np.ndarray:
    return float(values) if values.ndim == 0 else values


def _distances(name: str, values: Any) -> np.ndarray:
    """``values`` as a float array of finite distances >= 0, or raise."""
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        msg = f"{name} must be a number or an array of numbers, got {values!r}"
        raise InvalidParameterError(msg) from None
    if not np.isfinite(arr).all() or (arr < 0).any():
        msg = f"{name} must hold finite distances >= 0"
        raise InvalidParameterError(msg)
    return arr


def _geometry_points(points: Any, window: Window | None) -> np.ndarray | None:
    """Coordinates of point geometries (geopandas or shapely), ``None`` for anything else.

    A GeoSeries or GeoDataFrame with a CRS must be in the window's CRS.
    """
    if "geopandas" in sys.modules:
        import geopandas as gpd

        if isinstance(points, (gpd.GeoSeries, gpd.GeoDataFrame)):
            crs = as_crs(points.crs)
            if crs is not None and crs.name.startswith("Undefined"):  # GeoPackage's local SRS
                crs = None
            wcrs = getattr(window, "crs", None)
            if window is not None and crs is not None and not _same(crs, wcrs):
                msg = (
                    f"the points' CRS ({crs_name(crs)}) differs from the window's CRS "
                    f"({crs_name(wcrs)}); bring the points into the window's CRS first"
                )
                raise CRSError(msg)
            points = points.geometry.to_numpy()
            if len(points) and shapely.is_missing(points).any():
                msg = "the points GeoSeries has missing (None) geometries"
                raise InvalidParameterError(msg)
    if isinstance(points, shapely.Geometry):
        points = np.array([points], dtype=object)
    if not (isinstance(points, np.ndarray) and points.dtype == object and points.size):
        return None
    if not all(isinstance(g, shapely.Geometry) for g in points.flat):
        return None
    geoms = points.reshape(-1)
    kinds = shapely.get_type_id(geoms)
    if shapely.is_empty(geoms).any() or not np.isin(kinds, (0, 4)).all():
        msg = "point geometries must be non-empty Points or MultiPoints"
        raise InvalidParameterError(msg)
    return shapely.get_coordinates(geoms).reshape(-1, 2)


def _same(a: Any, b: Any) -> bool:
    return b is not None and bool(a.equals(b))


def _points(points: Any, window: Window | None) -> np.ndarray:
    """``points`` as an ``(n, 2)`` float array (inside ``window`` when given), or raise."""
    geo = _geometry_points(points, window)
    if geo is not None:
        points = geo
    try:
        xy = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
        msg = f"points must be an (n, 2) array of coordinates, got {type(points).__name__}"
        raise InvalidParameterError(msg) from None
    if xy.size == 0:
        xy = xy.reshape(0, 2)
    if xy.ndim != 2 or xy.shape[1] != 2:
        msg = f"points must be an (n, 2) array of coordinates, got shape {xy.shape}"
        raise InvalidParameterError(msg)
    if not np.isfinite(xy).all():
        msg = "points must have finite coordinates"
        raise InvalidParameterError(msg)
    if window is not None:
        if not isinstance(window, Window):
            msg = f"window must be an oopgis Window, got {type(window).__name__}"
            raise InvalidParameterError(msg)
        outside = int(np.count_nonzero(~window.contains(xy)))
        if outside:
            msg = f"{outside} of {len(xy)} points lie outside the window"
            raise InvalidParameterError(msg)
    return xy


def _correction(correction: Any) -> str:
    key = correction.lower() if isinstance(correction, str) else None
    if key not in _CORRECTIONS:
        msg = f"unknown correction {correction!r}; choose one of 'translation', 'border', 'none'"
        raise InvalidParameterError(msg)
    return _CORRECTIONS[key]


def _r_values(r: Any, window: Window, n: int | None) -> np.ndarray:
    """Return the given distances (validated) or the default grid for ``window`` and ``n``."""
    if r is None:
        xmin, ymin, xmax, ymax = window.bounds
        rmax = min(xmax - xmin, ymax - ymin) / 4.0
        if n:
            rmax = min(rmax, math.sqrt(1000.0 / (math.pi * n / window.area)))
        return np.linspace(0.0, rmax, N_R)
    if isinstance(r, numbers.Real):
        r = [r]
    rr = _distances("r", r)
    if rr.ndim != 1 or rr.size == 0:
        msg = f"r must be a non-empty 1-D array of distances, got shape {rr.shape}"
        raise InvalidParameterError(msg)
    if (np.diff(rr) <= 0).any():
        msg = "r must be strictly increasing"
        raise InvalidParameterError(msg)
    return rr


def _pair_index(xy: np.ndarray, rmax: float) -> np.ndarray:
    """``(p, 2)`` indices ``i < j`` of the pairs at most about ``rmax`` apart.

    The tree search is widened by a relative 1e-9 so no pair is lost to its rounding; callers
    compare ``numpy.hypot`` distances with their thresholds themselves.
    """
    if len(xy) < 2:
        return np.zeros((0, 2), dtype=np.intp)
    tree = cKDTree(xy)
    return tree.query_pairs(rmax * (1.0 + 1e-9) + 1e-300, output_type="ndarray")


def _pairs(xy: np.ndarray, rmax: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distances and differences ``x_i - x_j`` of the unordered pairs up to about ``rmax``."""
    ij = _pair_index(xy, rmax)
    dx = xy[ij[:, 0], 0] - xy[ij[:, 1], 0]
    dy = xy[ij[:, 0], 1] - xy[ij[:, 1], 1]
    return np.hypot(dx, dy), dx, dy


def _translation_weights(dx: np.ndarray, dy: np.ndarray, window: Window) -> np.ndarray:
    """Return translation weights ``|W| / |W ∩ (W + (dx, dy))|``, clipped at the maximum."""
    if window.is_rectangle:
        xmin, ymin, xmax, ymax = window.bounds
        return _translation_weights_rect(dx, dy, xmax - xmin, ymax - ymin)
    return _translation_weights_poly(dx, dy, window.geometry)


def _translation_weights_rect(dx: np.ndarray, dy: np.ndarray, a: float, b: float) -> np.ndarray:
    """Return the closed form ``ab / ((a − |dx|)(b − |dy|))`` on an ``a × b`` rectangle."""
    overlap = np.clip(a - np.abs(dx), 0.0, None) * np.clip(b - np.abs(dy), 0.0, None)
    with np.errstate(divide="ignore"):
        w = a * b / overlap
    return np.minimum(w, MAX_EDGE_WEIGHT)


def _translation_weights_poly(dx: np.ndarray, dy: np.ndarray, geometry: Any) -> np.ndarray:
    """``|W| / |W ∩ (W + v)|`` by shapely intersections, for any (Multi)Polygon ``W``."""
    dx = np.asarray(dx, dtype=np.float64)
    dy = np.asarray(dy, dtype=np.float64)
    out = np.empty(len(dx))
    m = int(shapely.get_num_coordinates(geometry))
    batch = max(1, _COORD_BATCH // max(m, 1))
    area = geometry.area
    for start in range(0, len(dx), batch):
        shift = np.column_stack([dx[start : start + batch], dy[start : start + batch]])
        copies = np.full(len(shift), geometry, dtype=object)
        # shapely.transform sees the copies' coordinates concatenated, m per copy, in order
        moved = shapely.transform(copies, lambda c, s=shift: c + np.repeat(s, m, axis=0))
        overlap = shapely.area(shapely.intersection(geometry, moved))
        with np.errstate(divide="ignore"):
            out[start : start + batch] = area / overlap
    return np.minimum(out, MAX_EDGE_WEIGHT)


def _pair_scale(n: int, window: Window, lam: float | None) -> float:
    """``1 / (λ² |W|)``: ``|W| / (n (n − 1))``, or ``1 / (intensity² |W|)`` when known."""
    if lam is not None:
        return 1.0 / (lam * lam * window.area)
    return window.area / (n * (n - 1))


def _k_values(
    xy: np.ndarray, window: Window, rr: np.ndarray, corr: str, lam: float | None
) -> np.ndarray:
    n = len(xy)
    if corr == "border":
        return _k_border(xy, window, rr, lam)
    if n < 2 and lam is None:
        return np.full(len(rr), np.nan)
    d, dx, dy = _pairs(xy, rr[-1])
    w = _translation_weights(dx, dy, window) if corr == "translation" else np.ones(len(d))
    order = np.argsort(d, kind="stable")
    csum = np.concatenate([[0.0], np.cumsum(w[order])])
    # each unordered pair stands for the two ordered pairs (i, j), (j, i)
    k = 2.0 * csum[np.searchsorted(d[order], rr, side="right")] * _pair_scale(n, window, lam)
    if corr == "translation" and window.is_rectangle:
        xmin, ymin, xmax, ymax = window.bounds
        k[rr >= min(xmax - xmin, ymax - ymin)] = np.nan
    return k


def _k_border(xy: np.ndarray, window: Window, rr: np.ndarray, lam: float | None) -> np.ndarray:
    n = len(xy)
    if n < 2 and lam is None:
        return np.full(len(rr), np.nan)
    b = shapely.distance(window.geometry.boundary, shapely.points(xy))
    ij = _pair_index(xy, rr[-1])
    # ordered pairs (i, j) and (j, i); pair (i, j) counts for r in [d_ij, b_i]
    i = np.concatenate([ij[:, 0], ij[:, 1]])
    j = np.concatenate([ij[:, 1], ij[:, 0]])
    d = np.hypot(xy[i, 0] - xy[j, 0], xy[i, 1] - xy[j, 1])
    keep = d <= b[i]
    d_sorted = np.sort(d[keep])
    bi_sorted = np.sort(b[i][keep])
    numer = np.searchsorted(d_sorted, rr, side="right") - np.searchsorted(
        bi_sorted, rr, side="left"
    )
    denom = n - np.searchsorted(np.sort(b), rr, side="left")  # #{i: b_i >= r}
    lam_hat = lam if lam is not None else n / window.area
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(denom > 0, numer / (lam_hat * denom), np.nan)
    return k


def _estimate_column(df: pd.DataFrame, fun: Any) -> np.ndarray:
    """Return the one column of a summary table that is neither ``r`` nor ``theo``."""
    cols = [c for c in df.columns if c not in ("r", "theo")]
    if len(cols) != 1:
        name = getattr(fun, "__name__", repr(fun))
        msg = f"{name} must return columns r, theo and one estimate, got {list(df.columns)}"
        raise InvalidParameterError(msg)
    return df[cols[0]].to_numpy(dtype=np.float64)
