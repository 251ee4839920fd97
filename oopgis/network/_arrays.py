"""The Network's array helpers: edge pairs, CSR adjacency, one-way flags, edge orientation."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from ..errors import NetworkError

__all__ = ["oneway_flags"]


# words of a one-way field meaning "one-way along the line" and "one-way against it"
_FORWARD = frozenset({"1", "yes", "true", "t", "y"})


_BACKWARD = frozenset({"-1", "reverse"})


def _missing(value: Any) -> bool:
    """Whether a scalar attribute value is absent (None or NaN); lists are present."""
    if value is None:
        return True
    return isinstance(value, float) and np.isnan(value)


def _edge_array(edges) -> np.ndarray:
    """``(E, 2)`` int64 node pairs; refuses other shapes and non-integer indices."""
    arr = np.asarray(edges)
    if arr.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        msg = f"edges must have shape (E, 2), got {arr.shape}"
        raise NetworkError(msg)
    if not np.issubdtype(arr.dtype, np.integer):
        if not (np.issubdtype(arr.dtype, np.floating) and np.isfinite(arr).all()):
            msg = f"edges must hold integer node indices, got dtype {arr.dtype}"
            raise NetworkError(msg)
        if not np.array_equal(arr, np.round(arr)):
            msg = "edges must hold integer node indices, got fractional values"
            raise NetworkError(msg)
    return arr.astype(np.int64)


def _orient(geom, start: np.ndarray, end: np.ndarray):
    """Return ``geom`` running from the end nearer ``start`` to the one nearer ``end``."""
    coords = np.asarray(geom.coords)
    forward = np.hypot(*(coords[0] - start)) + np.hypot(*(coords[-1] - end))
    backward = np.hypot(*(coords[0] - end)) + np.hypot(*(coords[-1] - start))
    return geom.reverse() if backward < forward else geom


def _csr(
    n: int, edges: np.ndarray, oneway: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR adjacency of the allowed arcs, neighbours sorted ascending (the documented scan order).

    Every edge gives its arc ``edges[e, 0] → edges[e, 1]``; the reverse arc too unless
    ``oneway[e]`` (``None``: undirected, every edge both arcs).
    """
    e = len(edges)
    back = np.arange(e) if oneway is None else np.flatnonzero(~oneway)
    src = np.concatenate([edges[:, 0], edges[back, 1]])
    dst = np.concatenate([edges[:, 1], edges[back, 0]])
    eid = np.concatenate([np.arange(e), back]).astype(np.int64)
    order = np.lexsort((eid, dst, src))
    src, dst, eid = src[order], dst[order], eid[order]
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.add.at(indptr, src + 1, 1)
    np.cumsum(indptr, out=indptr)
    for arr in (indptr, dst, eid):
        arr.setflags(write=False)
    return indptr, np.ascontiguousarray(dst), np.ascontiguousarray(eid)


def _oneway_array(oneway: Any, n_edges: int, *, name: str = "oneway") -> np.ndarray | None:
    """``(E,)`` read-only bool flags per edge (one-way, connector), or ``None`` (none)."""
    if oneway is None:
        return None
    arr = np.asarray(oneway)
    if arr.shape != (n_edges,):
        msg = f"{name} has shape {arr.shape} for {n_edges} edges"
        raise NetworkError(msg)
    if arr.dtype != np.bool_:
        if not (np.issubdtype(arr.dtype, np.integer) and np.isin(arr, (0, 1)).all()):
            msg = f"{name} must hold booleans, got dtype {arr.dtype}"
            raise NetworkError(msg)
    arr = np.ascontiguousarray(arr, dtype=np.bool_)
    arr.setflags(write=False)
    return arr


def oneway_flags(values: Any) -> np.ndarray:
    """Direction of one-way field values: 1 along the line, -1 against it, 0 two-way.

    ``yes``, ``true``, ``1``, ``t``, ``y`` (any case, booleans too) mean one-way along the
    digitised direction; ``-1`` and ``reverse`` against it; anything else (``no``, missing...)
    two-way.

    Parameters
    ----------
    values : array_like
        The field's values.

    Returns
    -------
    numpy.ndarray
        ``int8`` codes, one per value.
    """
    text = pd.Series(np.asarray(values, dtype=object)).map(_oneway_text)
    out = np.zeros(len(text), dtype=np.int8)
    out[text.isin(_FORWARD).to_numpy()] = 1
    out[text.isin(_BACKWARD).to_numpy()] = -1
    return out


def _oneway_text(value: Any) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (list, tuple)) or _missing(value):
        return ""
    if isinstance(value, (float, np.floating)) and float(value).is_integer():
        value = int(value)
    return str(value).strip().lower()
