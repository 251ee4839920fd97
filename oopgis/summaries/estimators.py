"""Estimators of K, L and the pair correlation of a pattern in its window; close pairs."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd
import shapely
from scipy.spatial import cKDTree

from .. import _validate
from ..errors import InvalidParameterError, WindowError
from ..window import Window
from ._common import MAX_EDGE_WEIGHT, N_R, _r_values, as_points, rmax_rule

__all__ = ["close_pairs", "k_isotropic", "kest", "lest", "pcf"]

#: Coordinates handled per batch when translating a polygonal window for the edge weights.
_COORD_BATCH = 1_000_000

_CORRECTIONS = {
    "translation": "translation",
    "translate": "translation",
    "trans": "translation",
    "border": "border",
    "none": "none",
}


def _correction(correction: Any) -> str:
    key = correction.lower() if isinstance(correction, str) else None
    if key not in _CORRECTIONS:
        msg = f"unknown correction {correction!r}; choose one of 'translation', 'border', 'none'"
        raise InvalidParameterError(msg)
    return _CORRECTIONS[key]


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
    xy = as_points(points, window)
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
    xy = as_points(points, window)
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
    xy = as_points(points, None)
    d = _validate.real("d", d, minimum=0.0)
    if len(xy) < 2 or d == 0:
        return 0
    dist, _, _ = _pairs(xy, d)
    return int(np.count_nonzero(dist < d))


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
    xy = as_points(points, window)
    n = len(xy)
    if n < 2:
        msg = f"K needs at least 2 points, got {n}"
        raise InvalidParameterError(msg)
    rr = np.linspace(0.0, rmax_rule(window, n), N_R) if r is None else np.asarray(r, float)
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
