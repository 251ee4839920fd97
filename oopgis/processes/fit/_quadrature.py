"""The Berman–Turner quadrature of a Strauss fit and the Poisson pseudo-likelihood on it."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.spatial import cKDTree

from ... import _validate
from ...errors import InvalidParameterError
from ...window import Window

__all__ = []

#: spatstat's ``spatstat.options("ndummy.min")``: the least dummy-grid side of the quadrature.
NDUMMY_MIN = 32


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
