"""The RD kernel (numba) and its lattice/grid front ends; the tie rule is in oopgis.policies.rd."""

from __future__ import annotations

import numpy as np
from numba import njit

from .astar import _astar, _h
from .incidence import entry_distance, grid_incidence, lattice_pairs

_INF = np.inf


@njit(cache=True, inline="always")
def _weight(e, length, head, nxt, pair_o, state, pen, factor, mode, pair_m):
    """Eq. (2.1): ℓ(e) + factor·Σ c/(1−p) over unresolved disks (ascending id); inf if blocked.

    ``pen[x] = c(x)/(1−p(x))``, ``inf`` for ``p = 1`` (blocked without sensing). The disks of
    ``e`` are the linked list ``head[e] → nxt[...]`` over the pairs, in ascending id. With
    ``mode == 1`` (crossing) each term is multiplied by ``pair_m[q]``, the number of the
    edge's ends outside the disk.
    """
    acc = 0.0
    q = head[e]
    while q >= 0:
        x = pair_o[q]
        st = state[x]
        if st == 1:
            return _INF
        if st == 0:
            if pen[x] == _INF:
                return _INF
            if mode == 0:
                acc += pen[x]
            else:
                acc += pair_m[q] * pen[x]
        q = nxt[q]
    return length[e] + factor * acc


@njit(cache=True)
def _ends_outside(coords, offsets, pair_e, pair_o, centers, radius):
    """Per pair: how many of the edge's two ends lie strictly outside the closed disk (0–2)."""
    out = np.empty(len(pair_e), np.float64)
    for q in range(len(pair_e)):
        e = pair_e[q]
        x = pair_o[q]
        r2 = radius[x] * radius[x]
        k = 0.0
        for i in (offsets[e], offsets[e + 1] - 1):
            dx = coords[i, 0] - centers[x, 0]
            dy = coords[i, 1] - centers[x, 1]
            if dx * dx + dy * dy > r2:
                k += 1.0
        out[q] = k
    return out


@njit(cache=True)
def _grow(a, n):
    b = np.empty(max(2 * len(a), n), a.dtype)
    b[: len(a)] = a
    return b


@njit(cache=True)
def _rd_lattice(nx, ny, diagonal, spacing, indptr, indices, adj_edge, xy, length, eu, coords,
                offsets, centers, radius, p, cost, truth, s, t, factor, heur, sense, mode,
                contact, ws, buf_e, buf_o):  # fmt: skip
    """Lattice fast path in one compiled call: analytic incidence, then the RD walk.

    The pairs go to the network's buffers ``buf_e``/``buf_o`` (:func:`_pair_buffers`, at
    least :func:`~oopgis.incidence.lattice_capacity` long): a fresh bound-sized array per
    call cost page faults on every realization.
    """
    m = lattice_pairs(xy, nx, ny, diagonal, spacing, centers, radius, buf_e, buf_o)
    pair_e = buf_e[:m]
    pair_o = buf_o[:m]
    return _rd_kernel(indptr, indices, adj_edge, xy, length, eu, coords, offsets, pair_e, pair_o,
                      centers, radius, p, cost, truth, s, t, factor, heur, sense, mode, contact,
                      ws)  # fmt: skip


@njit(cache=True)
def _rd_lattice_summary(nx, ny, diagonal, spacing, indptr, indices, adj_edge, xy, length, eu,
                        coords, offsets, centers, radius, p, cost, truth, s, t, factor, heur,
                        sense, mode, contact, ws, buf_e, buf_o):  # fmt: skip
    """:func:`_rd_lattice` returning only (reached, L, disambiguation cost, N_dis, queries).

    The walk and events stay in compiled code: boxing their eight arrays is a measurable share
    of a small realization (``benchmarks/RESULTS.md``, "RD kernel").
    """
    out = _rd_lattice(nx, ny, diagonal, spacing, indptr, indices, adj_edge, xy, length, eu,
                      coords, offsets, centers, radius, p, cost, truth, s, t, factor, heur,
                      sense, mode, contact, ws, buf_e, buf_o)  # fmt: skip
    return out[0], out[1], out[2], len(out[7]), out[11]


@njit(cache=True)
def _rd_grid(gax, gay, gdx, gdy, gll, gmx, gmy, ghalf, cell_ptr, cell_edges, x0, y0, h, ncx, ncy,
             hm, indptr, indices, adj_edge, xy, length, eu, coords, offsets, centers, radius, p,
             cost, truth, s, t, factor, heur, sense, mode, contact, ws):  # fmt: skip
    """Straight-edge fast path in one compiled call: grid incidence, then the RD walk."""
    grid = (gax, gay, gdx, gdy, gll, gmx, gmy, ghalf, cell_ptr, cell_edges, x0, y0, h, ncx, ncy,
            hm)  # fmt: skip
    pair_e, pair_o = grid_incidence(*grid, centers, radius)
    return _rd_kernel(indptr, indices, adj_edge, xy, length, eu, coords, offsets, pair_e, pair_o,
                      centers, radius, p, cost, truth, s, t, factor, heur, sense, mode, contact,
                      ws)  # fmt: skip


# One compiled loop on purpose (complexity 30): the walk, the A* search and the sensing share
# their state arrays; split into calls, numba pays a reference-count round trip per call.
@njit(cache=True)
def _rd_kernel(  # noqa: C901
    indptr, indices, adj_edge, xy, length, eu, coords, offsets, pair_e, pair_o,
    centers, radius, p, cost, truth, s, t, factor, heur, sense, mode, contact,
    ws):  # fmt: skip
    """RD walk over the (edge, disk) pairs ``pair_e``/``pair_o`` (ascending disk id).

    ``sense=False`` gives the clairvoyant lower bound (true disks known, nothing sensed).
    ``mode`` is a :data:`PENALTY_MODES` code; ``contact`` senses at the disk's first point on
    the edge (a true disk adds the walk there and back to ``L``).
    ``ws`` is the network's workspace (:func:`_workspace`): its arrays are reset here, so no
    call allocates network-sized memory (``acc`` and ``pos`` are left all 0 and -1 for the
    next call). ``meta`` is ``[next query id, hv's target, hv's
    heuristic]``: query ids keep growing over the calls (``stamp`` is reset once), and ``hv`` is
    recomputed only for a new target. The edge arrays are swept each call on purpose:
    restoring only the touched edges was slower (the pairs are nearly as many as the edges, and
    random writes lose to a sequential sweep; ``benchmarks/RESULTS.md``).
    """
    acc, unres, w, head, hv, g, pred, pred_e, stamp, hk, hn, pos, meta = ws
    n = len(xy)
    k = len(p)
    npairs = len(pair_e)
    state = np.zeros(k, np.int8)  # 0 unresolved, 1 known true, 2 known false
    pen = np.empty(k, np.float64)
    for x in range(k):
        pen[x] = _INF if p[x] >= 1.0 else cost[x] / (1.0 - p[x])
        if not sense:
            state[x] = 1 if truth[x] else 2
    # initial weights accumulated over the pairs, which come in ascending disk id: the same
    # additions in the same order as _weight, so the same floats
    ne = len(length)
    unres[:] = 0  # unresolved disks meeting each edge; ``acc`` is all 0 between calls
    obs_ptr = np.zeros(k + 1, np.int64)
    if mode == 1:
        pair_m = _ends_outside(coords, offsets, pair_e, pair_o, centers, radius)
    else:
        pair_m = np.empty(0, np.float64)
    for q in range(npairs):
        e = pair_e[q]
        x = pair_o[q]
        obs_ptr[x + 1] += 1
        if state[x] == 1:
            acc[e] = _INF
        elif state[x] == 0:
            if mode == 0:
                acc[e] += pen[x]
            elif pen[x] == _INF:
                acc[e] = _INF  # 0·inf would be nan: a p = 1 disk blocks whatever k is
            else:
                acc[e] += pair_m[q] * pen[x]
            unres[e] += 1
    for x in range(k):
        obs_ptr[x + 1] += obs_ptr[x]
    for e in range(ne):
        ae = acc[e]
        w[e] = _INF if ae == _INF else length[e] + factor * ae
        acc[e] = 0.0  # ready for the next call (one sweep instead of two)
    # per-edge linked lists (ascending id), built only once a disambiguation needs them
    have_head = False
    nxt = np.empty(0, np.int64)
    if meta[1] != t or meta[2] != heur:
        for v in range(n):
            hv[v] = _h(xy, v, t, heur)
        meta[1] = t
        meta[2] = heur
    if meta[0] == 0:  # a new workspace: every search leaves ``pos`` all -1 after it
        stamp[:] = -1
        pos[:] = -1
    qid0 = meta[0]
    path_n = np.empty(64, np.int64)
    path_e = np.empty(64, np.int64)
    walk = np.empty(256, np.int64)
    walk[0] = s
    nw = 1
    legs = np.empty(16, np.int64)
    nl = 0
    ev_step = np.empty(k, np.int64)
    ev_vertex = np.empty(k, np.int64)
    ev_obs = np.empty(k, np.int64)
    ev_true = np.empty(k, np.bool_)
    ev_cost = np.empty(k, np.float64)
    ev_cum = np.empty(k, np.float64)
    nev = 0
    length_walked = 0.0
    dis_cost = 0.0
    queries = 0
    reached = True
    u = s
    while u != t:
        found = _astar(indptr, indices, adj_edge, hv, w, u, t, g, pred, pred_e, stamp,
                       qid0 + queries, hk, hn, pos)  # fmt: skip
        queries += 1
        if not found:
            reached = False
            break
        # path u -> t from the predecessor chain
        m = 0
        v = t
        while v != u:
            if m + 1 >= len(path_n):
                path_n = _grow(path_n, m + 2)
                path_e = _grow(path_e, m + 2)
            path_n[m] = v
            path_e[m] = pred_e[v]
            m += 1
            v = pred[v]
        path_n[m] = u
        if nl == 0 or legs[nl - 1] != nw - 1:
            if nl == len(legs):
                legs = _grow(legs, nl + 1)
            legs[nl] = nw - 1
            nl += 1
        reset = False
        for i in range(m, 0, -1):
            a = path_n[i]
            e = path_e[i - 1]
            b = path_n[i - 1]
            best = -1
            bestd = _INF
            if unres[e] > 0:
                if not have_head:
                    have_head = True
                    head[:] = -1
                    nxt = np.empty(npairs, np.int64)
                    for q in range(npairs - 1, -1, -1):
                        nxt[q] = head[pair_e[q]]
                        head[pair_e[q]] = q
                rev = a != eu[e]
                j = head[e]
                while j >= 0:
                    x = pair_o[j]
                    j = nxt[j]
                    if state[x] != 0:
                        continue
                    d = entry_distance(
                        coords, offsets, e, rev, centers[x, 0], centers[x, 1], radius[x] * radius[x]
                    )
                    if best < 0 or d < bestd:  # ids ascend: ties keep the smaller id
                        best = x
                        bestd = d
            if best >= 0:
                dis_cost += cost[best]
                state[best] = 1 if truth[best] else 2
                if contact and truth[best]:
                    length_walked += 2.0 * bestd  # to the disk's edge and back to a
                ev_step[nev] = nw - 1
                ev_vertex[nev] = a
                ev_obs[nev] = best
                ev_true[nev] = truth[best]
                ev_cost[nev] = cost[best]
                ev_cum[nev] = length_walked + dis_cost
                nev += 1
                for j in range(obs_ptr[best], obs_ptr[best + 1]):
                    e2 = pair_e[j]
                    unres[e2] -= 1
                    w[e2] = _weight(e2, length, head, nxt, pair_o, state, pen, factor, mode,
                                    pair_m)  # fmt: skip
                u = a
                reset = True
                break
            length_walked += length[e]
            if nw == len(walk):
                walk = _grow(walk, nw + 1)
            walk[nw] = b
            nw += 1
        if not reset:
            u = t
    meta[0] = qid0 + queries
    return (
        reached,
        length_walked,
        dis_cost,
        walk[:nw].copy(),
        legs[:nl].copy(),
        ev_step[:nev].copy(),
        ev_vertex[:nev].copy(),
        ev_obs[:nev].copy(),
        ev_true[:nev].copy(),
        ev_cost[:nev].copy(),
        ev_cum[:nev].copy(),
        queries,
    )
