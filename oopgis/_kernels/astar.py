"""The compiled A* of the policies: an indexed binary heap under the documented tie-break."""

from __future__ import annotations

import numpy as np
from numba import njit

_INF = np.inf
_SQRT2M1 = np.sqrt(2.0) - 1.0


@njit(cache=True, inline="always")
def _before(ka, na, kb, nb):
    """Heap order: (key, node index) lexicographic — the documented tie-break."""
    return ka < kb or (ka == kb and na < nb)


@njit(cache=True)
def _sift_up(hk, hn, pos, i):
    key = hk[i]
    node = hn[i]
    while i > 0:
        parent = (i - 1) >> 1
        if _before(key, node, hk[parent], hn[parent]):
            hk[i] = hk[parent]
            hn[i] = hn[parent]
            pos[hn[i]] = i
            i = parent
        else:
            break
    hk[i] = key
    hn[i] = node
    pos[node] = i


@njit(cache=True)
def _sift_down(hk, hn, pos, i, size):
    key = hk[i]
    node = hn[i]
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        right = child + 1
        if right < size and _before(hk[right], hn[right], hk[child], hn[child]):
            child = right
        if _before(hk[child], hn[child], key, node):
            hk[i] = hk[child]
            hn[i] = hn[child]
            pos[hn[i]] = i
            i = child
        else:
            break
    hk[i] = key
    hn[i] = node
    pos[node] = i


@njit(cache=True, inline="always")
def _h(xy, v, t, heur):
    if heur == 0:
        return 0.0
    dx = abs(xy[v, 0] - xy[t, 0])
    dy = abs(xy[v, 1] - xy[t, 1])
    if heur == 2:
        if dx > dy:
            return dx + _SQRT2M1 * dy
        return dy + _SQRT2M1 * dx
    return np.sqrt(dx * dx + dy * dy)


@njit(cache=True)
def _astar(indptr, indices, adj_edge, hv, w, s, t, g, pred, pred_e, stamp, qid, hk, hn, pos):
    """Least-weight s→t path under ``w`` (inf = unusable) into ``g``/``pred``/``pred_e``.

    ``hv[v]`` is the heuristic (a lower bound of the v→t distance) of every node.
    Indexed binary heap (decrease-key, at most one entry per node); ``pos`` must be all -1 on
    entry and is left so. ``stamp[v] == qid`` marks the nodes this query has reached; a
    workspace never reuses a ``qid``, so ``stamp`` needs no reset between queries.
    """
    g[s] = 0.0
    pred[s] = -1
    pred_e[s] = -1
    stamp[s] = qid
    hk[0] = hv[s]
    hn[0] = s
    pos[s] = 0
    size = 1
    found = False
    while size > 0:
        u = hn[0]
        pos[u] = -1
        size -= 1
        if size > 0:
            hk[0] = hk[size]
            hn[0] = hn[size]
            _sift_down(hk, hn, pos, 0, size)
        if u == t:
            found = True
            break
        gu = g[u]
        for k in range(indptr[u], indptr[u + 1]):
            we = w[adj_edge[k]]
            if we == _INF:
                continue
            v = indices[k]
            ng = gu + we
            if stamp[v] != qid or ng < g[v]:
                stamp[v] = qid
                g[v] = ng
                pred[v] = u
                pred_e[v] = adj_edge[k]
                # a (rounding-)inconsistent heuristic may have settled v early: a strict
                # decrease reopens it (pushed again below)
                f = ng + hv[v]
                i = pos[v]
                if i < 0:
                    hk[size] = f
                    hn[size] = v
                    size += 1
                    _sift_up(hk, hn, pos, size - 1)
                else:
                    hk[i] = f
                    _sift_up(hk, hn, pos, i)
    for i in range(size):
        pos[hn[i]] = -1
    return found
