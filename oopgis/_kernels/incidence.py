"""Disk–edge incidence kernels (numba): the lattice, the straight-edge grid scan, polylines."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _assemble(n_edges, n_obstacles, edge, obstacle):
    """Stable counting sort of obstacle-ordered pairs by edge (ids stay ascending per edge)."""
    edge_ptr = np.zeros(n_edges + 1, np.int64)
    for e in edge:
        edge_ptr[e + 1] += 1
    for i in range(n_edges):
        edge_ptr[i + 1] += edge_ptr[i]
    fill = edge_ptr[:-1].copy()
    out = np.empty(len(edge), np.int64)
    for q in range(len(edge)):
        e = edge[q]
        out[fill[e]] = obstacle[q]
        fill[e] += 1
    obs_ptr = np.zeros(n_obstacles + 1, np.int64)
    for o in obstacle:
        obs_ptr[o + 1] += 1
    for i in range(n_obstacles):
        obs_ptr[i + 1] += obs_ptr[i]
    return edge_ptr, out, obs_ptr


@njit(cache=True, inline="always")
def _seg_meets(ax, ay, dx, dy, ll, cx, cy, r2):
    """Tell whether the closed disk (centre ``c``, squared radius ``r2``) meets a segment.

    The segment is ``a + t·d``, t ∈ [0, 1].

    Either end inside decides at once; otherwise the squared distance from ``c`` to the
    segment's closest point ``a + clamp((c−a)·d / |d|², 0, 1)·d`` is compared with ``r2``.
    """
    px = cx - ax
    py = cy - ay
    if px * px + py * py <= r2:
        return True
    qx = px - dx
    qy = py - dy
    if qx * qx + qy * qy <= r2:
        return True
    if ll <= 0.0:
        return False
    tt = (px * dx + py * dy) / ll
    if tt <= 0.0 or tt >= 1.0:
        return False
    qx = tt * dx - px
    qy = tt * dy - py
    return qx * qx + qy * qy <= r2


@njit(cache=True)
def entry_distance(coords, offsets, e, reverse, cx, cy, r2):
    """Return the distance along edge ``e`` to the first point of the closed disk.

    Measured on its polyline from its start, or from its end when ``reverse``; ``inf`` when
    they do not meet.
    """
    s0 = offsets[e]
    s1 = offsets[e + 1]
    run = 0.0
    nseg = s1 - s0 - 1
    for k in range(nseg):
        if reverse:
            ax = coords[s1 - 1 - k, 0]
            ay = coords[s1 - 1 - k, 1]
            bx = coords[s1 - 2 - k, 0]
            by = coords[s1 - 2 - k, 1]
        else:
            ax = coords[s0 + k, 0]
            ay = coords[s0 + k, 1]
            bx = coords[s0 + k + 1, 0]
            by = coords[s0 + k + 1, 1]
        dx = bx - ax
        dy = by - ay
        ll = dx * dx + dy * dy
        seg = np.sqrt(ll)
        if _seg_meets(ax, ay, dx, dy, ll, cx, cy, r2):
            px = cx - ax
            py = cy - ay
            da2 = px * px + py * py
            if da2 <= r2 or seg == 0.0:
                return run
            proj = (px * dx + py * dy) / seg
            half = r2 - (da2 - proj * proj)
            half = np.sqrt(half) if half > 0.0 else 0.0
            ent = proj - half
            if ent < 0.0:
                ent = 0.0
            elif ent > seg:
                ent = seg
            return run + ent
        run += seg
    return np.inf


@njit(cache=True)
def grid_incidence(
    ax, ay, dx, dy, ll, mx, my, half, cell_ptr, cell_edges, x0, y0, h, ncx, ncy, hm, centers, radius
):
    """Straight-edge fast path: scan the grid cells of each disk's bounding box.

    Per-edge arrays are stored in cell order (position ``q`` holds edge ``cell_edges[q]``) so
    that a row of cells is one sequential run of memory.
    """
    k = len(centers)
    bbox = np.empty((k, 4), np.int64)
    cap = 0
    for o in range(k):
        reach = radius[o] + hm
        i0 = max(_fl((centers[o, 0] - reach - x0) / h, -1, ncx), 0)
        i1 = min(_fl((centers[o, 0] + reach - x0) / h, -1, ncx), ncx - 1)
        j0 = max(_fl((centers[o, 1] - reach - y0) / h, -1, ncy), 0)
        j1 = min(_fl((centers[o, 1] + reach - y0) / h, -1, ncy), ncy - 1)
        bbox[o, 0] = i0
        bbox[o, 1] = i1
        bbox[o, 2] = j0
        bbox[o, 3] = j1
        if i1 >= i0:
            for j in range(j0, j1 + 1):
                cap += cell_ptr[j * ncx + i1 + 1] - cell_ptr[j * ncx + i0]
    out_e = np.empty(cap, np.int64)
    out_o = np.empty(cap, np.int64)
    m = 0
    for o in range(k):
        cx = centers[o, 0]
        cy = centers[o, 1]
        r = radius[o]
        r2 = r * r
        if bbox[o, 1] < bbox[o, 0]:
            continue
        for j in range(bbox[o, 2], bbox[o, 3] + 1):
            q0 = cell_ptr[j * ncx + bbox[o, 0]]
            q1 = cell_ptr[j * ncx + bbox[o, 1] + 1]
            for q in range(q0, q1):
                ex = mx[q] - cx
                ey = my[q] - cy
                lim = r + half[q]
                if ex * ex + ey * ey > lim * lim * (1.0 + 1e-9):
                    continue
                if _seg_meets(ax[q], ay[q], dx[q], dy[q], ll[q], cx, cy, r2):
                    out_e[m] = cell_edges[q]
                    out_o[m] = o
                    m += 1
    return out_e[:m], out_o[:m]


@njit(cache=True, inline="always")
def _fl(v, lo, hi):
    """``floor(v)`` as an int, clamped to ``[lo, hi]`` before conversion (no overflow)."""
    if v < lo:
        return lo
    if v > hi:
        return hi
    return int(np.floor(v))


@njit(cache=True, inline="always")
def _edge_meets(xy, a, b, cx, cy, r2):
    """:func:`_seg_meets` for the straight edge from node ``a`` to node ``b``."""
    dx = xy[b, 0] - xy[a, 0]
    dy = xy[b, 1] - xy[a, 1]
    return _seg_meets(xy[a, 0], xy[a, 1], dx, dy, dx * dx + dy * dy, cx, cy, r2)


@njit(cache=True, inline="always")
def _line(xy, cx, cy, r2, o, lo, hi, mid, in2, out2, a0, da, db, eb, de, out_e, out_o, m):
    """Write the candidates ``v = lo..hi`` of one grid line that meet the disk, ascending.

    Candidate ``v`` is the edge from node ``a0 + v·da`` to that node ``+ db`` (edge id
    ``eb + v·de``); on the line it spans ``[v, v + 1]``, and its second end is candidate
    ``v + 1``'s first end. The point at ``t`` on the line lies at squared distance
    ``k (t − mid)² + c`` from the centre (spacing units; ``k`` = 1 on rows and columns, 2 on
    diagonals), so ``in2``/``out2`` are the squared half-chords ``(r² ∓ margin − c) / k`` of
    :func:`lattice_pairs`: an end within ``√in2`` of ``mid`` is surely inside (a hit), a
    candidate wholly beyond ``√out2`` surely outside (a miss).
    Only the candidates in neither band get the exact test; the output is the same.
    """
    if out2 < 0.0:
        return m  # the line passes outside the disk by more than the margin
    ho = np.sqrt(out2)
    first = max(lo, -_fl(ho - mid, -hi - 3, -lo + 3) - 1)  # ceil(mid − ho) − 1: v + 1 < mid − ho
    last = min(hi, _fl(mid + ho, lo - 3, hi + 3))  # beyond: v > mid + ho
    s0 = last + 1  # the sure hits s0..s1 (none unless an end is surely inside)
    s1 = last
    if in2 > 0.0:
        h = np.sqrt(in2)
        a = -_fl(h - mid, -hi - 3, -lo + 3)  # ceil(mid − h): the first surely inside end
        b = _fl(mid + h, lo - 3, hi + 3)
        if a <= b:
            s0 = max(a - 1, first)  # a − 1 ends at end a
            s1 = min(b, last)
    for v in range(first, min(s0, last + 1)):
        p = a0 + v * da
        if _edge_meets(xy, p, p + db, cx, cy, r2):
            out_e[m] = eb + v * de
            out_o[m] = o
            m += 1
    for v in range(s0, s1 + 1):
        out_e[m] = eb + v * de
        out_o[m] = o
        m += 1
    for v in range(max(s1 + 1, s0, first), last + 1):
        p = a0 + v * da
        if _edge_meets(xy, p, p + db, cx, cy, r2):
            out_e[m] = eb + v * de
            out_o[m] = o
            m += 1
    return m


@njit(cache=True)
def lattice_capacity(nx, ny, diagonal, spacing, radius):
    """Return an upper bound on the pairs :func:`lattice_incidence` can find for ``radius``."""
    e2 = (ny - 1) * (nx - 1)
    ne = ny * (nx - 1) + (ny - 1) * nx + (2 * e2 if diagonal else 0)
    cap = 0
    for o in range(len(radius)):
        span = min(2.0 * radius[o] / spacing + 6.0, float(nx + ny + 6))
        cap += min(int((4.0 if diagonal else 2.0) * span * span), ne)
    return cap


@njit(cache=True)
def lattice_incidence(xy, nx, ny, diagonal, spacing, centers, radius):
    """Find the disk–edge pairs of a lattice analytically (see :func:`lattice_pairs`).

    Returns ``(edge, obstacle)`` arrays in ascending obstacle id.
    """
    cap = lattice_capacity(nx, ny, diagonal, spacing, radius)
    out_e = np.empty(cap, np.int64)
    out_o = np.empty(cap, np.int64)
    m = lattice_pairs(xy, nx, ny, diagonal, spacing, centers, radius, out_e, out_o)
    return out_e[:m], out_o[:m]


# One compiled loop on purpose: rows, columns and both diagonals share the chord arithmetic
# inline; it is the lattice hot path of every realization.
@njit(cache=True)
def lattice_pairs(xy, nx, ny, diagonal, spacing, centers, radius, out_e, out_o):
    """Write the disk–edge pairs of a lattice into ``out_e``/``out_o``; return their count.

    Each disk's chord on every grid row, column and diagonal line gives the few candidate
    edges analytically (widened by one edge at each end). A candidate with an end inside the
    disk by a margin (``1e-9`` of ``r²`` plus ``1e-6`` spacing², far above any rounding of the
    node coordinates) is a hit, one wholly outside by the margin a miss, without the test: its
    branches would say so. The rest (a boundary within the margin of a node) get the same exact
    test as every other path, so results are identical (:func:`_line`).
    The buffers need :func:`lattice_capacity` entries (the RD kernel reuses its own).

    Edge ids follow :func:`oopgis.sources.lattice`: east, north, north-east, north-west blocks.
    """
    k = len(centers)
    e0 = ny * (nx - 1)
    e1 = (ny - 1) * nx
    e2 = (ny - 1) * (nx - 1)
    x0 = xy[0, 0]
    y0 = xy[0, 1]
    m = 0
    root2 = np.sqrt(2.0)
    for o in range(k):
        cx = centers[o, 0]
        cy = centers[o, 1]
        r2 = radius[o] * radius[o]
        fx = (cx - x0) / spacing
        fy = (cy - y0) / spacing
        rr = radius[o] / spacing
        in2 = rr * rr * (1.0 - 1e-9) - 1e-6  # squared radius (spacing units), margin in
        out2 = rr * rr * (1.0 + 1e-9) + 1e-6  # and out
        # east edges (i, j) -> (i + 1, j), row by row
        for j in range(max(_fl(fy - rr, -2, ny) - 1, 0), min(_fl(fy + rr, -2, ny) + 2, ny)):
            d = j - fy
            w = rr * rr - d * d
            w = np.sqrt(w) if w > 0.0 else 0.0
            lo = max(_fl(fx - w, -2, nx) - 1, 0)
            hi = min(_fl(fx + w, -2, nx) + 1, nx - 2)
            m = _line(xy, cx, cy, r2, o, lo, hi, fx, in2 - d * d, out2 - d * d,
                      j * nx, 1, 1, j * (nx - 1), 1, out_e, out_o, m)  # fmt: skip
        # north edges (i, j) -> (i, j + 1), column by column
        for i in range(max(_fl(fx - rr, -2, nx) - 1, 0), min(_fl(fx + rr, -2, nx) + 2, nx)):
            d = i - fx
            w = rr * rr - d * d
            w = np.sqrt(w) if w > 0.0 else 0.0
            lo = max(_fl(fy - w, -2, ny) - 1, 0)
            hi = min(_fl(fy + w, -2, ny) + 1, ny - 2)
            m = _line(xy, cx, cy, r2, o, lo, hi, fy, in2 - d * d, out2 - d * d,
                      i, nx, nx, e0 + i, nx, out_e, out_o, m)  # fmt: skip
        if not diagonal:
            continue
        reach = rr * root2
        # north-east edges (i, j) -> (i + 1, j + 1) on the lines i - j = q, by j; the point
        # (t + q, t) lies at squared distance 2 (t − mc)² + perp² / 2
        big = nx + ny + 4
        q0 = max(_fl(fx - fy - reach, -big, big) - 1, -(ny - 1))
        q1 = min(_fl(fx - fy + reach, -big, big) + 2, nx - 1)
        for q in range(q0, q1):
            mc = 0.5 * (fx + fy - q)
            perp = fx - fy - q
            w = 0.5 * (rr * rr - 0.5 * perp * perp)
            w = np.sqrt(w) if w > 0.0 else 0.0
            lo = max(_fl(mc - w, -big, big) - 1, 0, -q)
            hi = min(_fl(mc + w, -big, big) + 1, ny - 2, nx - 2 - q)
            c = 0.5 * perp * perp
            m = _line(xy, cx, cy, r2, o, lo, hi, mc, 0.5 * (in2 - c), 0.5 * (out2 - c),
                      q, nx + 1, nx + 1, e0 + e1 + q, nx, out_e, out_o, m)  # fmt: skip
        # north-west edges (i + 1, j) -> (i, j + 1) on the lines (i + 1) + j = q, by j; the
        # point (q − t, t) lies at squared distance 2 (t − mc)² + perp² / 2
        q0 = max(_fl(fx + fy - reach, -big, 2 * big) - 1, 1)
        q1 = min(_fl(fx + fy + reach, -big, 2 * big) + 2, nx + ny - 1)
        for q in range(q0, q1):
            mc = 0.5 * (q - fx + fy)
            perp = q - fx - fy
            w = 0.5 * (rr * rr - 0.5 * perp * perp)
            w = np.sqrt(w) if w > 0.0 else 0.0
            lo = max(_fl(mc - w, -big, 2 * big) - 1, 0, q - nx + 1)
            hi = min(_fl(mc + w, -big, 2 * big) + 1, ny - 2, q - 1)
            c = 0.5 * perp * perp
            m = _line(xy, cx, cy, r2, o, lo, hi, mc, 0.5 * (in2 - c), 0.5 * (out2 - c),
                      q, nx - 1, nx - 1, e0 + e1 + e2 + q - 1, nx - 2, out_e, out_o, m)  # fmt: skip
    return m


@njit(cache=True)
def _polyline_hits(coords, offsets, cand_e, cand_o, centers, radius):
    """Exact closed disk vs polyline for candidate pairs."""
    n = len(cand_e)
    hit = np.zeros(n, np.bool_)
    for q in range(n):
        e = cand_e[q]
        o = cand_o[q]
        cx = centers[o, 0]
        cy = centers[o, 1]
        r2 = radius[o] * radius[o]
        for v in range(offsets[e], offsets[e + 1] - 1):
            ax = coords[v, 0]
            ay = coords[v, 1]
            dx = coords[v + 1, 0] - ax
            dy = coords[v + 1, 1] - ay
            if _seg_meets(ax, ay, dx, dy, dx * dx + dy * dy, cx, cy, r2):
                hit[q] = True
                break
    return hit
