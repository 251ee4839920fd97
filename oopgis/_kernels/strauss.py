"""Compiled Strauss Metropolis–Hastings kernels (numba): area windows and line supports.

Private to :mod:`oopgis.processes`; the pure-Python reference chains live in the tests
(``tests/test_strauss_kernels.py`` replays the same draws and compares patterns bit for bit).

The shift loops are specialised copies on purpose (scan / cell lists / hard-core raster, and
the line-support twin). One generic loop, with a spot helper for areas and lines and one
neighbour counter for both strategies, gave bit-identical patterns but was several times
slower, so the copies stay. The same holds inside a loop: a helper that takes the state arrays
and branches (a "spot is free" test, the rare accepted move as a call) was slower than the same
code written out, so hot paths are written out. The measurements, and where the hard-core
chain's time goes, are in ``benchmarks/RESULTS.md`` ("Strauss kernels").
"""

from __future__ import annotations

import numpy as np
from numba import njit

# -- Strauss (regular) ----------------------------------------------------------------------------
#: The scans' arrays are padded to a multiple of this many entries (two 4-double vectors, the
#: compiled loop's step), so no scalar remainder runs (faster, the same patterns:
#: ``benchmarks/RESULTS.md``).
_PAD = 8

# Uniform spots of the window are drawn inline in each loop (uniform in the bounding box,
# redrawn until inside): a helper taking the state array costs a reference-count round trip
# per call, several times the draw itself.
# xoshiro256** (Blackman & Vigna 2018), seeded through splitmix64 by one 63-bit draw of the
# caller's Generator: the MH chain draws ~3 numbers per proposal, and numpy's per-call cost
# (or a numpy Generator inside numba) would dominate it.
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
def _scan2(xs, ys, m, vx, vy, ox, oy, d2):
    """:func:`_scan` at ``v`` and at ``o`` in one pass (the soft-core chain needs both)."""
    t = 0
    u = 0
    for q in range(m):
        x = xs[q]
        y = ys[q]
        dx = x - vx
        dy = y - vy
        t += (dx * dx + dy * dy) < d2
        ex = x - ox
        ey = y - oy
        u += (ex * ex + ey * ey) < d2
    return t, u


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
def _mh_brute(st, xs, ys, n, n_prop, gamma, d2, s, thin, x0, y0, sx, sy, rect, coords,
              ring_ptr):  # fmt: skip
    """Run the MH shift loop, neighbours counted by scanning every point (small n).

    ``xs``/``ys`` hold the ``n`` points then NaN up to a multiple of :data:`_PAD` entries: a
    NaN is never close, so each scan runs whole vector blocks without a scalar remainder.
    """
    m = len(xs)
    trace = np.empty(n_prop // thin + 2, np.int64)
    trace[0] = s
    nt = 1
    since = 0
    accepted = 0
    # gamma ** k for every possible rise k (the same expression, so the same bits): a table
    # load instead of a pow call on each uphill proposal
    rise = np.empty(n, np.float64)
    for k in range(n):
        rise[k] = gamma**k
    for _ in range(n_prop):
        i = min(int(_unif(st) * n), n - 1)
        vx = x0 + sx * _unif(st)
        vy = y0 + sy * _unif(st)
        while not rect and not _pip(vx, vy, coords, ring_ptr):
            vx = x0 + sx * _unif(st)
            vy = y0 + sy * _unif(st)
        dx = xs[i] - vx
        dy = ys[i] - vy
        t_old = 0
        if gamma == 0.0:
            t_new = _scan(xs, ys, m, vx, vy, d2) - ((dx * dx + dy * dy) < d2)
            # the hard core: a move is accepted iff the new spot has no close neighbour; with
            # no close pair left (s == 0) the old spot has none either
            accept = t_new == 0
            if accept and s > 0:
                t_old = _scan(xs, ys, m, xs[i], ys[i], d2) - 1  # minus the point itself
        else:
            # both counts in one pass over the points (one load of each coordinate)
            t_new, t_old = _scan2(xs, ys, m, vx, vy, xs[i], ys[i], d2)
            t_new -= (dx * dx + dy * dy) < d2
            t_old -= 1  # the point itself
            accept = t_new <= t_old
            if not accept:
                accept = _unif(st) < rise[t_new - t_old]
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
            if accept and s > 0:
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


# -- the hard-core raster (γ = 0) -----------------------------------------------------------------
# Cells lying wholly inside some point's disk settle most spots of a dense hard core with one
# load. A cell holds the number of points covering it (high 32 bits) and the XOR of their ids
# (low 32 bits): ``0`` is uncovered, ``_ONE | i`` covered by point ``i`` alone, anything else
# covered by some point other than ``i``, so the moving point's own cover costs no arithmetic.
_ONE = np.int64(1 << 32)
#: 2⁻⁵³, the weight of the last bit of :func:`_unif`.
_ULP = 1.0 / 9007199254740992.0


@njit(cache=True)
def _raster_geometry(d, x0, y0, sx, sy):
    """Cell side, cells per row and per column, and the covering radius of the raster.

    A cell counts as covered when it lies wholly within ``d − margin`` of a point, the margin
    being 1e-9 of the coordinates' magnitude (some 10⁷ rounding errors): a spot in a covered
    cell is then closer than ``d`` in floating point too, so the raster only settles spots the
    exact check would reject, and every decision is the exact check's.
    """
    c = max(d / 4.0, sx / 512.0, sy / 512.0)
    mag = max(abs(x0), abs(y0), abs(x0 + sx), abs(y0 + sy)) + d
    return c, int(sx / c) + 1, int(sy / c) + 1, d - 1e-9 * mag


@njit(cache=True, inline="always")
def _cover(cov, px, py, q, add, r, x0, y0, c, gx, gy):
    """Add ``add`` (± one cover) for point ``q`` to every cell wholly within ``r`` of ``p``."""
    inv_c = 1.0 / c
    j0 = max(int((py - r - y0) * inv_c), 0)
    j1 = min(int((py + r - y0) * inv_c), gy - 1)
    for j in range(j0, j1 + 1):
        ya = y0 + j * c - py
        dy = max(-ya, ya + c)  # the row's farthest extent from p
        w2 = r * r - dy * dy
        if w2 <= 0.0:
            continue
        w = np.sqrt(w2)
        # the cells [x0 + i c, x0 + (i + 1) c] inside (px − w, px + w), px >= x0
        lo = (px - w - x0) * inv_c
        i0 = int(lo) + 1 if lo >= 0.0 else 0
        i1 = min(int((px + w - x0) * inv_c) - 1, gx - 1)
        # unsigned indices: no negative-index wraparound, so the row update vectorises
        for k in range(np.uint64(j * gx + i0), np.uint64(j * gx + i1 + 1)):
            cov[k] = (cov[k] + add) ^ q


@njit(cache=True, inline="always")
def _covered(cov, vx, vy, skip, x0, y0, c, gx, gy):
    """Whether a point other than ``skip`` covers the raster cell of ``v`` (closer than d)."""
    k = cov[np.uint64(min(int((vy - y0) / c), gy - 1) * gx + min(int((vx - x0) / c), gx - 1))]
    return k != 0 and k != (_ONE | skip)


@njit(cache=True, inline="always")
def _raw(st):
    """Return the next 53-bit draw as an integer-valued double (:func:`_unif` times 2⁵³)."""
    return float(np.int64(_next(st) >> _S11))


@njit(cache=True)
def _mh_hard(st, xs, ys, head, nxt, prv, cell, cov, n_prop, d2, s, thin, x0, y0, sx, sy, rect,
             coords, ring_ptr, h, ncx, ncy, brute, c, gx, gy, r):  # fmt: skip
    """Run the MH shift loop for the hard core (γ = 0): a move is accepted iff its spot is free.

    Most spots are rejected by one raster load (a cell covered by a point other than the moving
    one); only the rest are checked point by point. Decisions are exact either way. Once no
    close pair is left (``s == 0``) a move cannot remove any, so the old spot is not counted.
    """
    n = len(xs)
    # k · (a · 2⁻⁵³) rounds to the same double as (k · 2⁻⁵³) · a, scaling by 2⁻⁵³ being exact:
    # index and spot are those of ``_unif``; the raster cell is read off the draws, the spot
    # itself is only formed when the raster cannot settle it
    sn = n * _ULP
    ax = sx * _ULP
    ay = sy * _ULP
    cx = ax / c
    cy = ay / c
    trace = np.empty(n_prop // thin + 2, np.int64)
    trace[0] = s
    nt = 1
    since = 0
    accepted = 0
    for _ in range(n_prop):
        i = min(int(_raw(st) * sn), n - 1)
        kx = _raw(st)
        ky = _raw(st)
        while not rect and not _pip(x0 + kx * ax, y0 + ky * ay, coords, ring_ptr):
            kx = _raw(st)
            ky = _raw(st)
        k = cov[np.uint64(min(int(ky * cy), gy - 1) * gx + min(int(kx * cx), gx - 1))]
        if k == 0 or k == (_ONE | i):
            vx = x0 + kx * ax
            vy = y0 + ky * ay
            if brute:
                dx = xs[i] - vx
                dy = ys[i] - vy
                free = _scan(xs, ys, n, vx, vy, d2) - ((dx * dx + dy * dy) < d2) == 0
            else:
                free = _count_cells(xs, ys, head, nxt, vx, vy, i, d2, x0, y0, h, ncx, ncy) == 0
            if free:
                px = xs[i]
                py = ys[i]
                if s > 0:
                    s -= _count(xs, ys, n, head, nxt, px, py, i, d2, x0, y0, h, ncx, ncy, brute)
                _cover(cov, px, py, i, -_ONE, r, x0, y0, c, gx, gy)
                _cover(cov, vx, vy, i, _ONE, r, x0, y0, c, gx, gy)
                if not brute:
                    _unlink(i, head, nxt, prv, cell)
                    _link(i, _cell(vy, y0, h, ncy) * ncx + _cell(vx, x0, h, ncx), head, nxt, prv,
                          cell)  # fmt: skip
                xs[i] = vx
                ys[i] = vy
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
def _rsa(st, xs, ys, head, nxt, prv, cell, cov, tries, d2, x0, y0, sx, sy, rect, coords,
         ring_ptr, h, ncx, ncy, brute, raster, c, gx, gy, r):  # fmt: skip
    """Place the points by random sequential adsorption, linking cells (and the raster).

    Point ``i`` takes the first of up to ``tries`` uniform spots with no close neighbour among
    the points before it, else its last spot.
    """
    for i in range(len(xs)):
        px = 0.0
        py = 0.0
        for _ in range(max(tries, 1)):
            px = x0 + sx * _unif(st)
            py = y0 + sy * _unif(st)
            while not rect and not _pip(px, py, coords, ring_ptr):
                px = x0 + sx * _unif(st)
                py = y0 + sy * _unif(st)
            if raster and _covered(cov, px, py, -1, x0, y0, c, gx, gy):
                continue
            if _count(xs, ys, i, head, nxt, px, py, -1, d2, x0, y0, h, ncx, ncy, brute) == 0:
                break
        xs[i] = px
        ys[i] = py
        _link(i, _cell(py, y0, h, ncy) * ncx + _cell(px, x0, h, ncx), head, nxt, prv, cell)
        if raster:
            _cover(cov, px, py, i, _ONE, r, x0, y0, c, gx, gy)


@njit(cache=True)
def _repair(st, xs, ys, head, nxt, prv, cell, cov, budget, d2, x0, y0, sx, sy, rect, coords,
            ring_ptr, h, ncx, ncy, brute, raster, c, gx, gy, r):  # fmt: skip
    """Move each point with a close neighbour to a free uniform spot; return how many failed.

    The ``budget`` of spots is shared by all conflicting points, so an unpackable window costs
    little.
    """
    n = len(xs)
    failed = 0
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
            if raster and _covered(cov, vx, vy, i, x0, y0, c, gx, gy):
                continue
            if _count(xs, ys, n, head, nxt, vx, vy, i, d2, x0, y0, h, ncx, ncy, brute) == 0:
                if raster:
                    _cover(cov, xs[i], ys[i], i, -_ONE, r, x0, y0, c, gx, gy)
                    _cover(cov, vx, vy, i, _ONE, r, x0, y0, c, gx, gy)
                _unlink(i, head, nxt, prv, cell)
                xs[i] = vx
                ys[i] = vy
                _link(i, _cell(vy, y0, h, ncy) * ncx + _cell(vx, x0, h, ncx), head, nxt, prv,
                      cell)  # fmt: skip
                moved = True
                break
        if not moved:
            failed += 1
    return failed


@njit(cache=True)
def strauss_kernel(n, d, gamma, n_prop, tries, repair, seed, x0, y0, sx, sy, rect, coords,
                    ring_ptr, h, ncx, ncy, thin, brute, raster):  # fmt: skip
    """Fixed-n Strauss by Metropolis–Hastings shifts (spatstat ``rmh`` with ``p = 1``).

    Start: random sequential adsorption — point ``i`` takes the first of up to ``tries``
    uniform spots with no close neighbour (else its last spot) — then a repair pass moves each
    still-conflicting point to a free uniform spot, ``repair`` spots in all. Each proposal then
    moves a uniformly chosen point to a uniform spot of the window, accepted with probability
    ``min(1, gamma ** (t_new - t_old))``; for ``gamma == 0`` iff the spot has no close neighbour.
    With ``raster`` (γ = 0 only) start and chain settle most spots on the hard-core raster.
    """
    st = _seed_state(seed)
    d2 = d * d
    raster = raster and gamma == 0.0
    # padded with NaN for the scans of _mh_brute; every other step sees the n points (views)
    pad = np.full(n + (-n) % _PAD if brute else n, np.nan)
    pady = np.full(len(pad), np.nan)
    xs = pad[:n]
    ys = pady[:n]
    head = np.full(ncx * ncy, -1, np.int64)
    nxt = np.empty(n, np.int64)
    prv = np.empty(n, np.int64)
    cell = np.empty(n, np.int64)
    c, gx, gy, r = _raster_geometry(d, x0, y0, sx, sy)
    cov = np.zeros(gx * gy if raster else 1, np.int64)
    _rsa(st, xs, ys, head, nxt, prv, cell, cov, tries, d2, x0, y0, sx, sy, rect, coords, ring_ptr,
         h, ncx, ncy, brute, raster, c, gx, gy, r)  # fmt: skip
    failed = _repair(st, xs, ys, head, nxt, prv, cell, cov, repair, d2, x0, y0, sx, sy, rect,
                     coords, ring_ptr, h, ncx, ncy, brute, raster, c, gx, gy, r)  # fmt: skip
    s = 0
    for i in range(n):
        s += _count(xs, ys, n, head, nxt, xs[i], ys[i], i, d2, x0, y0, h, ncx, ncy, brute)
    s //= 2
    if raster:
        accepted, s, trace = _mh_hard(st, xs, ys, head, nxt, prv, cell, cov, n_prop, d2, s, thin,
                                      x0, y0, sx, sy, rect, coords, ring_ptr, h, ncx, ncy, brute,
                                      c, gx, gy, r)  # fmt: skip
    elif brute:
        accepted, s, trace = _mh_brute(st, pad, pady, n, n_prop, gamma, d2, s, thin, x0, y0, sx,
                                       sy, rect, coords, ring_ptr)  # fmt: skip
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
            if accept and s > 0:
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
