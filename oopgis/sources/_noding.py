"""Noding of line layers: lines split where they cross or touch, as their levels allow."""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely

#: Distance (metres) under which two vertices are one shared vertex (an OSM node).
_SAME = 1e-6


def _node(
    geoms: np.ndarray, level: np.ndarray, joints: str, tolerance: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """Split the lines where they cross or touch, as their levels allow.

    Returns the pieces, each piece's line and the number of crossings kept apart.
    """
    tree = shapely.STRtree(geoms)
    line, xy, kept_apart = _crossings(geoms, tree, level, joints, tolerance)
    near_line, near_xy = _near_ends(geoms, tree, level, tolerance)
    line = np.concatenate([line, near_line])
    xy = np.concatenate([xy, near_xy])
    order = np.argsort(line, kind="stable")
    line, xy = line[order], xy[order]
    starts = np.searchsorted(line, np.arange(len(geoms) + 1))
    pieces: list[Any] = []
    feature: list[int] = []
    for i, g in enumerate(geoms):
        cut = xy[starts[i] : starts[i + 1]]
        parts = _split(g, cut) if len(cut) else [g]
        pieces.extend(parts)
        feature.extend([i] * len(parts))
    return np.asarray(pieces, dtype=object), np.asarray(feature, dtype=np.int64), kept_apart


def _crossings(
    geoms: np.ndarray, tree: Any, level: np.ndarray, joints: str, tolerance: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """Return the cuts ``(line, xy)`` where lines meet and may join, and the points kept apart.

    Lines of one level are cut wherever they meet; of different levels only at the points
    ``joints`` allows (shared vertices, or shared end points: within ``tolerance``, as end
    points snap).
    """
    a, b = tree.query(geoms, predicate="intersects")
    keep = a < b
    a, b = a[keep], b[keep]
    xy, k = shapely.get_coordinates(shapely.intersection(geoms[a], geoms[b]), return_index=True)
    a, b = a[k], b[k]
    join = level[a] == level[b]
    apart = np.flatnonzero(~join)
    if len(apart):
        pts = shapely.points(xy[apart])
        join[apart] = _is_joint(geoms[a[apart]], pts, joints, tolerance) & _is_joint(
            geoms[b[apart]], pts, joints, tolerance
        )
    kept = xy[~join]
    n_kept = len(np.unique(np.round(kept, 3), axis=0)) if len(kept) else 0
    return np.concatenate([a[join], b[join]]), np.concatenate([xy[join], xy[join]]), n_kept


def _is_joint(lines: np.ndarray, pts: np.ndarray, joints: str, tolerance: float) -> np.ndarray:
    """Tell, for each point, whether it is a vertex (``joints="vertices"``) of its line.

    With ``joints="ends"``: whether it is within ``tolerance`` of an end point of its line.
    """
    if joints == "ends":
        marks = shapely.union(shapely.get_point(lines, 0), shapely.get_point(lines, -1))
        return np.asarray(shapely.distance(marks, pts) <= max(tolerance, _SAME))
    marks = shapely.extract_unique_points(lines)
    return np.asarray(shapely.distance(marks, pts) <= _SAME)


def _near_ends(
    geoms: np.ndarray, tree: Any, level: np.ndarray, tolerance: float
) -> tuple[np.ndarray, np.ndarray]:
    """Return the cuts ``(line, xy)`` joining end points within ``tolerance`` of a line.

    Only lines of the end point's level; the cut is the closest point of the line.
    """
    if tolerance <= 0:
        return np.zeros(0, dtype=np.int64), np.zeros((0, 2))
    m = len(geoms)
    ends = shapely.points(_end_points(geoms))
    owner = np.concatenate([np.arange(m), np.arange(m)])
    p, j = tree.query(ends, predicate="dwithin", distance=tolerance)
    keep = (owner[p] != j) & (level[owner[p]] == level[j])
    p, j = p[keep], j[keep]
    at = shapely.line_interpolate_point(geoms[j], shapely.line_locate_point(geoms[j], ends[p]))
    return j, shapely.get_coordinates(at).reshape(-1, 2)


def _split(line: Any, cut: np.ndarray) -> list[Any]:
    """Split a line at the points ``cut`` (on it), which become the pieces' exact end points."""
    coords = shapely.get_coordinates(line)
    along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(coords, axis=0).T))])
    total = along[-1]
    t = shapely.line_locate_point(line, shapely.points(cut))
    eps = 1e-7  # metres: a cut this close to a vertex or another cut is the same place
    inside = (t > eps) & (t < total - eps)
    t, cut = t[inside], cut[inside]
    if not len(t):
        return [line]
    order = np.argsort(t, kind="stable")
    t, cut = t[order], cut[order]
    distinct = np.concatenate([[True], np.diff(t) > eps])
    t = np.concatenate([[0.0], t[distinct], [total]])
    cut = np.concatenate([coords[:1], cut[distinct], coords[-1:]])
    pieces = []
    for k in range(len(t) - 1):
        inner = coords[(along > t[k] + eps) & (along < t[k + 1] - eps)]
        pieces.append(
            shapely.LineString(np.concatenate([cut[k : k + 1], inner, cut[k + 1 : k + 2]]))
        )
    return pieces


def _end_points(geoms: np.ndarray) -> np.ndarray:
    """Return the lines' first then last points as an ``(2 m, 2)`` array."""
    first = shapely.get_coordinates(shapely.get_point(geoms, 0))
    last = shapely.get_coordinates(shapely.get_point(geoms, -1))
    return np.concatenate([first, last])


def _clusters(points: np.ndarray, tolerance: float) -> np.ndarray:
    """Label the single-linkage clusters of points within ``tolerance``.

    Labels are ``0..k-1``, numbered by first appearance; exact duplicates always merge.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = len(points)
    pairs = cKDTree(points).query_pairs(max(tolerance, 0.0), output_type="ndarray")
    if not len(pairs):
        pairs = np.zeros((0, 2), dtype=np.int64)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, raw = connected_components(graph, directed=False)
    _, first = np.unique(raw, return_index=True)
    order = np.argsort(first)
    relabel = np.empty_like(order)
    relabel[order] = np.arange(len(order))
    return relabel[np.searchsorted(np.unique(raw), raw)]
