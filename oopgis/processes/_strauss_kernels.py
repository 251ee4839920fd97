"""Compiled Strauss Metropolis–Hastings kernels (numba): area windows and line supports.

Private to :mod:`oopgis.processes`; the pure-Python reference chains live in the tests.

The shift loops are specialised copies on purpose (scan / cell lists / hard-core raster, and
the line-support twin). One generic loop, with a spot helper for areas and lines and one
neighbour counter for both strategies, gave bit-identical patterns but was measured 3-5 times
slower (Strauss(100, 7, 0) 1.9 -> 9.4 ms, Strauss(100, 7, 0.5) 2.1 -> 7.5 ms, on lines
8.1 -> 10.9 ms), so the copies stay.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# -- Strauss (regular) ----------------------------------------------------------------------------
#: Up to this many points, neighbour counts scan all points (vectorised, branch-free); above it,
#: cell lists.
BRUTE_MAX = 256

# Uniform spots of the window are drawn inline in each loop (uniform in the bounding box,
# redrawn until inside): a helper taking the state array costs a reference-count round trip
# per call, several times the draw itself.
# xoshiro256** (Blackman & Vigna 2018), seeded through splitmix64 by one 63-bit draw of the
# caller's Generator: the MH chain draws ~3 numbers per proposal, and numpy's per-call cost
# (or a numpy Generator inside numba, ~17 ns a draw) would dominate it.
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)
_U5 = np.uint64(5)
_U9 = np.uint64(9)
_S7 = np.uint64(7)
_S57 = np.uint64(57)
_S17 = np.uint64(17)
_S45 = np.uint64(45)
_S19 = np.uint64(19)
_S11 = np.uint64(11)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)


@njit(cache=True)
def _seed_state(seed):
    st = np.empty(4, np.uint64)
    z = np.uint64(seed)
    for i in range(4):
        z = z + _GOLDEN
        x = z
        x = (x ^ (x >> _S30)) * _MIX1
        x = (x ^ (x >> _S27)) * _MIX2
        st[i] = x ^ (x >> _S31)
    return st


@njit(cache=True, inline="always")
def _next(st):
    x = st[1] * _U5
    result = ((x << _S7) | (x >> _S57)) * _U9
    t = st[1] << _S17
    st[2] ^= st[0]
    st[3] ^= st[1]
    st[1] ^= st[2]
    st[0] ^= st[3]
    st[2] ^= t
    st[3] = (st[3] << _S45) | (st[3] >> _S19)
    return result


@njit(cache=True, inline="always")
def _unif(st):
    """Uniform double in [0, 1) from the top 53 bits."""
    # via int64 (the value has 53 bits): the unsigned-to-double conversion is much slower
    return float(np.int64(_next(st) >> _S11)) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def _pip(px, py, coords, ring_ptr):
    """Even–odd point-in-polygon over every ring (valid polygons, holes, several parts)."""
    inside = False
    for r in range(len(ring_ptr) - 1):
        a0 = ring_ptr[r]
        a1 = ring_ptr[r + 1]
        j = a1 - 1
        for i in range(a0, a1):
            yi = coords[i, 1]
            yj = coords[j, 1]
            if (yi > py) != (yj > py):
                xi = coords[i, 0]
                if px < (coords[j, 0] - xi) * (py - yi) / (yj - yi) + xi:
                    inside = not inside
            j = i
    return inside


@njit(cache=True, inline="always")
def _cell(v, lo, h, nc):
    c = int((v - lo) / h)
    if c < 0:
        return 0
    if c >= nc:
        return nc - 1
    return c


@njit(cache=True, inline="always")
def _scan(xs, ys, m, vx, vy, d2):
    """Points among the first ``m`` strictly closer than √d2 to ``v`` (a vectorisable loop)."""
    t = 0
    for q in range(m):
        dx = xs[q] - vx
        dy = ys[q] - vy
        t += (dx * dx + dy * dy) < d2
    return t


@njit(cache=True, inline="always")
def _count_cells(xs, ys, head, nxt, vx, vy, skip, d2, x0, y0, h, ncx, ncy):
    """Points (other than ``skip``) strictly closer than √d2 to ``v``, from the 3 × 3 cells."""
    ci = _cell(vx, x0, h, ncx)
    cj = _cell(vy, y0, h, ncy)
    t = 0
    for j in range(max(cj - 1, 0), min(cj + 2, ncy)):
        for i in range(max(ci - 1, 0), min(ci + 2, ncx)):
            q = head[j * ncx + i]
            while q >= 0:
                if q != skip:
                    dx = xs[q] - vx
                    dy = ys[q] - vy
                    if dx * dx + dy * dy < d2:
                        t += 1
                q = nxt[q]
    return t


@njit(cache=True, inline="always")
def _count(xs, ys, m, head, nxt, vx, vy, skip, d2, x0, y0, h, ncx, ncy, brute):
    """Close neighbours of ``v`` among the first ``m`` points, ``skip`` excluded."""
    if brute:
        t = _scan(xs, ys, m, vx, vy, d2)
        if 0 <= skip < m:
            dx = xs[skip] - vx
            dy = ys[skip] - vy
            t -= (dx * dx + dy * dy) < d2
        return t
    return _count_cells(xs, ys, head, nxt, vx, vy, skip, d2, x0, y0, h, ncx, ncy)


@njit(cache=True, inline="always")
def _link(q, c, head, nxt, prv, cell):
    cell[q] = c
    prv[q] = -1
    nxt[q] = head[c]
    if head[c] >= 0:
        prv[head[c]] = q
    head[c] = q


@njit(cache=True, inline="always")
def _unlink(q, head, nxt, prv, cell):
    c = cell[q]
    if prv[q] >= 0:
        nxt[prv[q]] = nxt[q]
    else:
        head[c] = nxt[q]
    if nxt[q] >= 0:
        prv[nxt[q]] = prv[q]


@njit(cache=True)
def _mh_brute(st, xs, ys, n_prop, gamma, d2, s, thin, x0, y0, sx, sy, rect, coords, ring_ptr):
    """Run the MH shift loop, neighbours counted by scanning every point (small n)."""
    n = len(xs)
    trace = np.empty(n_prop // thin + 2, np.int64)
    trace[0] = s
    nt = 1
    since = 0
    accepted = 0
    for _ in range(n_prop):
        i = min(int(_unif(st) * n), n - 1)
        vx = x0 + sx * _unif(st)
        vy = y0 + sy * _unif(st)
        while not rect and not _pip(vx, vy, coords, ring_ptr):
            vx = x0 + sx * _unif(st)
            vy = y0 + sy * _unif(st)
        dx = xs[i] - vx
        dy = ys[i] - vy
        t_new = _scan(xs, ys, n, vx, vy, d2) - ((dx * dx + dy * dy) < d2)
        t_old = 0
        if gamma == 0.0:
            # the hard core: a move is accepted iff the new spot has no close neighbour
            accept = t_new == 0
            if accept:
                t_old = _scan(xs, ys, n, xs[i], ys[i], d2) - 1  # minus the point itself
        else:
            t_old = _scan(xs, ys, n, xs[i], ys[i], d2) - 1
            accept = t_new <= t_old
            if not accept:
                accept = _unif(st) < gamma ** (t_new - t_old)
        if accept:
            xs[i] = vx
            ys[i] = vy
            s += t_new - t_old
            accepted += 1
        since += 1
        if since == thin:
            since = 0
            trace[nt] = s
            nt += 1
    if since > 0:  # a last, partial sweep: the trace ends at the returned pattern
        trace[nt] = s
        nt += 1
    return accepted, s, trace[:nt]


@njit(cache=True)
def _mh_cells(st, xs, ys, head, nxt, prv, cell, n_prop, gamma, d2, s, thin, x0, y0, sx, sy,
              rect, coords, ring_ptr, h, ncx, ncy):  # fmt: skip
    """Run the MH shift loop, neighbours counted from cell lists (large n)."""
    n = len(xs)
    trace = np.empty(n_prop // thin + 2, np.int64)
    trace[0] = s
    nt = 1
    since = 0
    accepted = 0
    for _ in range(n_prop):
        i = min(int(_unif(st) * n), n - 1)
        vx = x0 + sx * _unif(st)
        vy = y0 + sy * _unif(st)
        while not rect and not _pip(vx, vy, coords, ring_ptr):
            vx = x0 + sx * _unif(st)
            vy = y0 + sy * _unif(st)
        t_new = _count_cells(xs, ys, head, nxt, vx, vy, i, d2, x0, y0, h, ncx, ncy)
        t_old = 0
        if gamma == 0.0:
            accept = t_new == 0
            if accept:
                t_old = _count_cells(xs, ys, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy)
        else:
            t_old = _count_cells(xs, ys, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy)
            accept = t_new <= t_old
            if not accept:
                accept = _unif(st) < gamma ** (t_new - t_old)
        if accept:
            _unlink(i, head, nxt, prv, cell)
            _link(i, _cell(vy, y0, h, ncy) * ncx + _cell(vx, x0, h, ncx), head, nxt, prv, cell)
            xs[i] = vx
            ys[i] = vy
            s += t_new - t_old
            accepted += 1
        since += 1
        if since == thin:
            since = 0
            trace[nt] = s
            nt += 1
    if since > 0:  # a last, partial sweep: the trace ends at the returned pattern
        trace[nt] = s
        nt += 1
    return accepted, s, trace[:nt]


@njit(cache=True)
def _cover(cov, px, py, d2, gx0, gy0, c, gx, gy, delta):
    """Add ``delta`` to every raster cell lying wholly inside the open disk of radius √d2."""
    r = np.sqrt(d2)
    i0 = max(int((px - r - gx0) / c), 0)
    i1 = min(int((px + r - gx0) / c), gx - 1)
    j0 = max(int((py - r - gy0) / c), 0)
    j1 = min(int((py + r - gy0) / c), gy - 1)
    for j in range(j0, j1 + 1):
        ya = gy0 + j * c - py
        yb = ya + c
        dy2 = max(ya * ya, yb * yb)
        for i in range(i0, i1 + 1):
            xa = gx0 + i * c - px
            xb = xa + c
            if max(xa * xa, xb * xb) + dy2 < d2:  # the farthest corner is inside
                cov[j * gx + i] += delta


@njit(cache=True)
def _hard_move(xs, ys, head, nxt, prv, cell, cov, i, vx, vy, d2, x0, y0, c, gx, gy, h, ncx, ncy,
               brute):  # fmt: skip
    """Move point ``i`` to ``v`` if no other point is closer than √d2 to it.

    Returns the close pairs it leaves (-1: not moved).
    """
    n = len(xs)
    if _count(xs, ys, n, head, nxt, vx, vy, i, d2, x0, y0, h, ncx, ncy, brute) != 0:
        return -1
    t_old = _count(xs, ys, n, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy, brute)
    _cover(cov, xs[i], ys[i], d2, x0, y0, c, gx, gy, -1)
    _cover(cov, vx, vy, d2, x0, y0, c, gx, gy, 1)
    if not brute:
        _unlink(i, head, nxt, prv, cell)
        _link(i, _cell(vy, y0, h, ncy) * ncx + _cell(vx, x0, h, ncx), head, nxt, prv, cell)
    xs[i] = vx
    ys[i] = vy
    return t_old


@njit(cache=True)
def _mh_hard(st, xs, ys, head, nxt, prv, cell, n_prop, d, s, thin, x0, y0, sx, sy, rect, coords,
             ring_ptr, h, ncx, ncy, brute):  # fmt: skip
    """Run the MH shift loop for the hard core (γ = 0): a move is accepted iff its spot is free.

    Most spots are rejected; a raster of cells wholly inside some point's disk settles those
    at once (a spot in a cell covered by another point has that point closer than d), and
    only the remaining spots are checked point by point. Decisions are exact either way.
    """
    n = len(xs)
    d2 = d * d
    c = max(d / 4.0, sx / 512.0, sy / 512.0)
    gx = int(sx / c) + 1
    gy = int(sy / c) + 1
    inv_c = 1.0 / c
    cov = np.zeros(gx * gy, np.int32)
    for q in range(n):
        _cover(cov, xs[q], ys[q], d2, x0, y0, c, gx, gy, 1)
    trace = np.empty(n_prop // thin + 2, np.int64)
    trace[0] = s
    nt = 1
    since = 0
    accepted = 0
    for _ in range(n_prop):
        i = min(int(_unif(st) * n), n - 1)
        vx = x0 + sx * _unif(st)
        vy = y0 + sy * _unif(st)
        while not rect and not _pip(vx, vy, coords, ring_ptr):
            vx = x0 + sx * _unif(st)
            vy = y0 + sy * _unif(st)
        ci = min(int((vx - x0) * inv_c), gx - 1)
        cj = min(int((vy - y0) * inv_c), gy - 1)
        k = cov[cj * gx + ci]
        if k > 0:
            # does the moving point itself cover this cell? (then one cover is its own)
            xa = x0 + ci * c - xs[i]
            xb = xa + c
            ya = y0 + cj * c - ys[i]
            yb = ya + c
            if max(xa * xa, xb * xb) + max(ya * ya, yb * yb) < d2:
                k -= 1
        if k == 0:
            # the rare spots the raster cannot settle: an exact check, out of the hot loop
            moved = _hard_move(xs, ys, head, nxt, prv, cell, cov, i, vx, vy, d2, x0, y0, c, gx,
                               gy, h, ncx, ncy, brute)  # fmt: skip
            if moved >= 0:
                s -= moved
                accepted += 1
        since += 1
        if since == thin:
            since = 0
            trace[nt] = s
            nt += 1
    if since > 0:  # a last, partial sweep: the trace ends at the returned pattern
        trace[nt] = s
        nt += 1
    return accepted, s, trace[:nt]


@njit(cache=True)
def strauss_kernel(n, d, gamma, n_prop, tries, repair, seed, x0, y0, sx, sy, rect, coords,
                    ring_ptr, h, ncx, ncy, thin, brute, raster):  # fmt: skip
    """Fixed-n Strauss by Metropolis–Hastings shifts (spatstat ``rmh`` with ``p = 1``).

    Start: random sequential adsorption — point ``i`` takes the first of up to ``tries``
    uniform spots with no close neighbour (else its last spot) — then a repair pass moves each
    still-conflicting point to a free uniform spot, ``repair`` spots in all. Each proposal then
    moves a uniformly chosen point to a uniform spot of the window, accepted with probability
    ``min(1, gamma ** (t_new - t_old))``; for ``gamma == 0`` iff the spot has no close neighbour.
    """
    st = _seed_state(seed)
    d2 = d * d
    xs = np.empty(n, np.float64)
    ys = np.empty(n, np.float64)
    head = np.full(ncx * ncy, -1, np.int64)
    nxt = np.empty(n, np.int64)
    prv = np.empty(n, np.int64)
    cell = np.empty(n, np.int64)
    for i in range(n):
        px = 0.0
        py = 0.0
        for _ in range(max(tries, 1)):
            px = x0 + sx * _unif(st)
            py = y0 + sy * _unif(st)
            while not rect and not _pip(px, py, coords, ring_ptr):
                px = x0 + sx * _unif(st)
                py = y0 + sy * _unif(st)
            if _count(xs, ys, i, head, nxt, px, py, -1, d2, x0, y0, h, ncx, ncy, brute) == 0:
                break
        xs[i] = px
        ys[i] = py
        _link(i, _cell(py, y0, h, ncy) * ncx + _cell(px, x0, h, ncx), head, nxt, prv, cell)
    failed = 0
    budget = repair  # shared by all conflicting points, so an unpackable window costs little
    for i in range(n):
        if _count(xs, ys, n, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy, brute) == 0:
            continue
        moved = False
        while budget > 0:
            budget -= 1
            vx = x0 + sx * _unif(st)
            vy = y0 + sy * _unif(st)
            while not rect and not _pip(vx, vy, coords, ring_ptr):
                vx = x0 + sx * _unif(st)
                vy = y0 + sy * _unif(st)
            if _count(xs, ys, n, head, nxt, vx, vy, i, d2, x0, y0, h, ncx, ncy, brute) == 0:
                _unlink(i, head, nxt, prv, cell)
                xs[i] = vx
                ys[i] = vy
                _link(i, _cell(vy, y0, h, ncy) * ncx + _cell(vx, x0, h, ncx), head, nxt, prv,
                      cell)  # fmt: skip
                moved = True
                break
        if not moved:
            failed += 1
    s = 0
    for i in range(n):
        s += _count(xs, ys, n, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy, brute)
    s //= 2
    if gamma == 0.0 and raster:
        accepted, s, trace = _mh_hard(st, xs, ys, head, nxt, prv, cell, n_prop, d, s, thin, x0,
                                      y0, sx, sy, rect, coords, ring_ptr, h, ncx, ncy,
                                      brute)  # fmt: skip
    elif brute:
        accepted, s, trace = _mh_brute(st, xs, ys, n_prop, gamma, d2, s, thin, x0, y0, sx, sy,
                                       rect, coords, ring_ptr)  # fmt: skip
    else:
        accepted, s, trace = _mh_cells(st, xs, ys, head, nxt, prv, cell, n_prop, gamma, d2, s,
                                       thin, x0, y0, sx, sy, rect, coords, ring_ptr, h, ncx,
                                       ncy)  # fmt: skip
    out = np.empty((n, 2), np.float64)
    out[:, 0] = xs
    out[:, 1] = ys
    return out, s, accepted, failed, trace


@njit(cache=True, inline="always")
def _line_spot(st, cum, a, dv, seglen):
    """Draw a uniform spot (by length) on the pieces ``a + t·dv``, ``t ∈ [0, 1]``."""
    m = len(cum)
    u = _unif(st) * cum[m - 1]
    lo = 0
    hi = m - 1
    while lo < hi:  # first piece whose cumulative end exceeds u
        mid = (lo + hi) >> 1
        if cum[mid] > u:
            hi = mid
        else:
            lo = mid + 1
    f = (u - (cum[lo] - seglen[lo])) / seglen[lo]
    f = min(max(f, 0.0), 1.0)
    return a[lo, 0] + f * dv[lo, 0], a[lo, 1] + f * dv[lo, 1]


# One compiled loop on purpose (complexity 18): start, repair and MH chain share the cell
# lists; helpers that take the state arrays cost a reference-count round trip per proposal.
@njit(cache=True)
def strauss_lines_kernel(  # noqa: C901
    n, d, gamma, n_prop, tries, repair, seed, cum, a, dv, seglen, x0, y0,
    h, ncx, ncy, thin, brute):  # fmt: skip
    """Fixed-n Strauss MH with every spot uniform on line pieces (centres on the network).

    The same start (random sequential adsorption, then a repair pass), proposal and acceptance
    rules as :func:`_strauss_kernel`; only the spot generator differs.
    """
    st = _seed_state(seed)
    d2 = d * d
    xs = np.empty(n, np.float64)
    ys = np.empty(n, np.float64)
    head = np.full(ncx * ncy, -1, np.int64)
    nxt = np.empty(n, np.int64)
    prv = np.empty(n, np.int64)
    cell = np.empty(n, np.int64)
    for i in range(n):
        px = 0.0
        py = 0.0
        for _ in range(max(tries, 1)):
            px, py = _line_spot(st, cum, a, dv, seglen)
            if _count(xs, ys, i, head, nxt, px, py, -1, d2, x0, y0, h, ncx, ncy, brute) == 0:
                break
        xs[i] = px
        ys[i] = py
        _link(i, _cell(py, y0, h, ncy) * ncx + _cell(px, x0, h, ncx), head, nxt, prv, cell)
    failed = 0
    budget = repair
    for i in range(n):
        if _count(xs, ys, n, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy, brute) == 0:
            continue
        moved = False
        while budget > 0:
            budget -= 1
            vx, vy = _line_spot(st, cum, a, dv, seglen)
            if _count(xs, ys, n, head, nxt, vx, vy, i, d2, x0, y0, h, ncx, ncy, brute) == 0:
                _unlink(i, head, nxt, prv, cell)
                xs[i] = vx
                ys[i] = vy
                _link(i, _cell(vy, y0, h, ncy) * ncx + _cell(vx, x0, h, ncx), head, nxt, prv,
                      cell)  # fmt: skip
                moved = True
                break
        if not moved:
            failed += 1
    s = 0
    for i in range(n):
        s += _count(xs, ys, n, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy, brute)
    s //= 2
    trace = np.empty(n_prop // thin + 2, np.int64)
    trace[0] = s
    nt = 1
    since = 0
    accepted = 0
    for _ in range(n_prop):
        i = min(int(_unif(st) * n), n - 1)
        vx, vy = _line_spot(st, cum, a, dv, seglen)
        t_new = _count(xs, ys, n, head, nxt, vx, vy, i, d2, x0, y0, h, ncx, ncy, brute)
        t_old = 0
        if gamma == 0.0:
            accept = t_new == 0
            if accept:
                t_old = _count(xs, ys, n, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy,
                               brute)  # fmt: skip
        else:
            t_old = _count(xs, ys, n, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy, brute)
            accept = t_new <= t_old
            if not accept:
                accept = _unif(st) < gamma ** (t_new - t_old)
        if accept:
            if not brute:
                _unlink(i, head, nxt, prv, cell)
                _link(i, _cell(vy, y0, h, ncy) * ncx + _cell(vx, x0, h, ncx), head, nxt, prv,
                      cell)  # fmt: skip
            xs[i] = vx
            ys[i] = vy
            s += t_new - t_old
            accepted += 1
        since += 1
        if since == thin:
            since = 0
            trace[nt] = s
            nt += 1
    if since > 0:
        trace[nt] = s
        nt += 1
    out = np.empty((n, 2), np.float64)
    out[:, 0] = xs
    out[:, 1] = ys
    return out, s, accepted, failed, trace[:nt]
