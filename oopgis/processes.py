"""Spatial point processes as small frozen models with ``.sample(window, rng) -> (k, 2)``."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numba import njit

from . import _validate
from .errors import HardCoreError, HardCoreWarning, InvalidParameterError
from .window import LineSupport, Window, measure

#: Largest number of points one pattern may hold (guards against typos such as n=1e9).
MAX_POINTS = 1_000_000


class Pattern(np.ndarray):
    """A ``(k, 2)`` float array of points that also carries ``info`` (sampler diagnostics)."""

    info: dict

    def __new__(cls, xy: np.ndarray, info: dict | None = None) -> Pattern:
        obj = np.asarray(xy, dtype=np.float64).reshape(-1, 2).view(cls)
        obj.info = dict(info or {})
        return obj

    def __array_finalize__(self, obj) -> None:
        self.info = getattr(obj, "info", {})


class PointProcess:
    """Base class: a point process in a window's projected coordinates."""

    name: str = "process"

    def sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        """Draw one pattern in ``window`` using ``rng`` only."""
        raise NotImplementedError

    def params(self) -> dict:
        """Parameters as a flat dict (for output tables)."""
        return {k: v for k, v in self.__dict__.items() if not k.startswith("_")}


def _check_rng(rng: np.random.Generator) -> None:
    if not isinstance(rng, np.random.Generator):
        msg = f"rng must be a numpy.random.Generator, got {type(rng).__name__}"
        raise InvalidParameterError(msg)


def _check_count(name: str, n: int) -> int:
    n = _validate.count(name, n)
    if n > MAX_POINTS:
        msg = f"{name} = {n} exceeds the maximum of {MAX_POINTS} points per pattern"
        raise InvalidParameterError(msg)
    return n


def uniform_points(window: Window, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` independent uniform points in ``window``.

    An axis-aligned rectangle is sampled directly; any other window by rejection from its
    bounding box; a :class:`~oopgis.window.LineSupport` uniformly by length on its lines.
    Batches are sized from the window's fill ratio so the loop runs a handful of times; the
    points are the first ``n`` accepted draws in draw order, so the result depends only on
    ``rng``'s state.
    """
    n = _check_count("n", n)
    _check_rng(rng)
    if n == 0:
        return np.zeros((0, 2))
    if isinstance(window, LineSupport):
        # on the network: uniform by length on the window's lines
        return window.sample_uniform(n, rng)
    xmin, ymin, xmax, ymax = window.bounds
    if window.is_rectangle:
        # axis-aligned rectangle (the paper's window): direct draws, nothing rejected
        return rng.uniform((xmin, ymin), (xmax, ymax), size=(n, 2))
    fill = window.area / ((xmax - xmin) * (ymax - ymin))
    if fill < 1e-6:
        msg = "window fills under 1e-6 of its bounding box; uniform sampling is not practical"
        raise InvalidParameterError(msg)
    out = np.empty((n, 2))
    have = 0
    while have < n:
        m = int(np.ceil((n - have) / fill * 1.1)) + 8
        xy = rng.uniform((xmin, ymin), (xmax, ymax), size=(m, 2))
        xy = xy[window.contains(xy)]
        take = min(len(xy), n - have)
        out[have : have + take] = xy[:take]
        have += take
    return out


@dataclass(frozen=True)
class Uniform(PointProcess):
    """Binomial process: exactly ``n`` independent uniform points in the window.

    Parameters
    ----------
    n : int
        Number of points.
    """

    n: int
    name = "uniform"

    def __post_init__(self) -> None:
        object.__setattr__(self, "n", _check_count("n", self.n))

    def sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        return Pattern(uniform_points(window, self.n, rng), {"n": self.n})


@dataclass(frozen=True)
class Poisson(PointProcess):
    """Homogeneous Poisson process with ``intensity`` points per unit area.

    On a :class:`~oopgis.window.LineSupport` (centres on the network) the intensity is per unit
    *length* of the lines and the points are uniform by length on them.

    Parameters
    ----------
    intensity : float
        Points per unit area (CRS units²), or per unit length on a line support. Use
        :meth:`with_mean` to give the expected count.
    """

    intensity: float
    name = "poisson"

    def __post_init__(self) -> None:
        lam = _validate.real("intensity", self.intensity, minimum=0.0)
        object.__setattr__(self, "intensity", lam)

    @classmethod
    def with_mean(cls, mean: float, window: Window) -> Poisson:
        """Poisson process with ``mean`` expected points in ``window``."""
        mean = _validate.real("expected count", mean, minimum=0.0)
        return cls(mean / measure(window))

    def sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        _check_rng(rng)
        mean = self.intensity * measure(window)
        if mean > MAX_POINTS:
            msg = f"expected count {mean:g} exceeds the maximum of {MAX_POINTS} points"
            raise InvalidParameterError(msg)
        n = int(rng.poisson(mean))
        return Pattern(uniform_points(window, n, rng), {"n": n, "mean": mean})


# -- Strauss (regular) ----------------------------------------------------------------------------
#: Up to this many points, neighbour counts scan all points (vectorised, branch-free); above it,
#: cell lists.
_BRUTE_MAX = 256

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
    """The MH shift loop, neighbours counted by scanning every point (small n)."""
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
    """The MH shift loop, neighbours counted from cell lists (large n)."""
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
    """Move point ``i`` to ``v`` if no other point is closer than √d2 to it; return the close
    pairs it leaves (-1: not moved)."""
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
    """The MH shift loop for the hard core (γ = 0): a move is accepted iff its spot is free.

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
def _strauss_kernel(n, d, gamma, n_prop, tries, repair, seed, x0, y0, sx, sy, rect, coords,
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


#: Default Metropolis–Hastings proposals per point, for γ > 0 and for the hard core (γ = 0),
#: whose uniform shifts are rarely accepted when dense. Checked in the tests: close-pair counts
#: at d/2, d, 1.5d and 2d agree with ten times more proposals (spatstat's rmh needed 1e5
#: proposals, 1000 per point, to clear n = 100, d = 7 in [10, 90]²).
STRAUSS_SWEEPS = 300
STRAUSS_SWEEPS_HARD_CORE = 1000


@dataclass(frozen=True)
class Strauss(PointProcess):
    """Strauss process conditioned on ``n`` points: density ∝ γ^s(x), s = pairs closer than d.

    Sampled by Metropolis–Hastings with shift proposals, as spatstat's
    ``rmh(model, start=list(n.start=n), control=rmhcontrol(p=1))``: a uniformly chosen point
    moves to a uniform new spot of the window, accepted with probability
    ``min(1, γ^(t_new − t_old))`` (t: that point's close neighbours); with γ = 0 iff the new spot
    has no close neighbour, so γ = 0 is a hard core whenever one is reachable. The chain starts
    from random sequential adsorption (a hard-core start where one is quickly found; points
    that find no free spot start uniform), or from a uniform pattern when γ = 1.

    On a :class:`~oopgis.window.LineSupport` (centres on the network) the same chain runs with
    spots drawn uniformly by length on the lines (start, repair and proposals alike); distances
    stay Euclidean, so the law is ∝ γ^s(x) with respect to length measure on the lines.

    Where the window cannot be packed (e.g. n = 100, d = 15, γ = 0 in [10, 90]²) the sampler
    still returns after its proposal budget, as spatstat does: the pattern's ``info`` reports
    the residual close pairs and a :class:`~oopgis.errors.HardCoreWarning` is issued
    (``strict=True`` raises :class:`~oopgis.errors.HardCoreError` instead). It never hangs.

    Parameters
    ----------
    n : int
        Number of points.
    d : float
        Interaction distance (pairs strictly closer than ``d`` interact).
    gamma : float
        Interaction parameter in [0, 1]: 1 is a binomial (CSR) pattern, 0 a hard core.
    proposals : int, optional
        MH proposals (the burn-in: the pattern is the chain's last state). Default
        ``STRAUSS_SWEEPS · n`` = 300 n, or ``STRAUSS_SWEEPS_HARD_CORE · n`` = 1000 n for γ = 0;
        the tests check these against ten times more proposals (close-pair counts and the
        L function).
    strict : bool
        Raise instead of warning when a hard core (γ = 0) is not reached.
    thin : int, optional
        Record the close-pair count every ``thin`` proposals (default ``n``: once per sweep)
        in ``info["trace"]``, the mixing diagnostic.

    Notes
    -----
    ``info`` of the returned :class:`Pattern`: ``proposals``, ``accepted``, ``acceptance``,
    ``close_pairs``, ``hard_core_reached`` (γ = 0 only), ``start`` ("rsa" or "uniform"),
    ``start_failures`` and ``trace`` (close pairs at the start, after every ``thin`` proposals
    and at the end). Without interaction (γ = 1, d = 0 or n < 2) the binomial pattern is
    drawn directly: ``proposals`` is then 0 and ``trace`` empty.
    """

    n: int
    d: float
    gamma: float
    proposals: int | None = None
    strict: bool = False
    thin: int | None = None
    name = "strauss"

    def __post_init__(self) -> None:
        object.__setattr__(self, "n", _check_count("n", self.n))
        object.__setattr__(self, "d", _validate.real("d", self.d, minimum=0.0))
        g = _validate.real("gamma", self.gamma, minimum=0.0)
        if g > 1:
            msg = f"gamma must lie in [0, 1], got {self.gamma!r}"
            raise InvalidParameterError(msg)
        object.__setattr__(self, "gamma", g)
        if self.proposals is not None:
            object.__setattr__(self, "proposals", _validate.count("proposals", self.proposals))
        if self.thin is not None:
            thin = _validate.count("thin", self.thin)
            if thin < 1:
                msg = f"thin must be >= 1, got {self.thin!r}"
                raise InvalidParameterError(msg)
            object.__setattr__(self, "thin", thin)

    def default_proposals(self, window: Window) -> int:
        """The default proposal budget: ``STRAUSS_SWEEPS · n`` (``STRAUSS_SWEEPS_HARD_CORE · n``
        when γ = 0); proposals always land inside the window, whatever its shape."""
        sweeps = STRAUSS_SWEEPS_HARD_CORE if self.gamma == 0.0 else STRAUSS_SWEEPS
        return sweeps * self.n

    def sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        _check_rng(rng)
        n, d, gamma = self.n, self.d, self.gamma
        n_prop = self.proposals if self.proposals is not None else self.default_proposals(window)
        if n_prop > 1_000_000_000:
            msg = f"proposals = {n_prop} is too many (at most 1e9)"
            raise InvalidParameterError(msg)
        xmin, ymin, xmax, ymax = window.bounds
        sx, sy = xmax - xmin, ymax - ymin
        if gamma == 1.0 or d == 0.0 or n < 2:
            # no interaction: the chain's stationary law is the binomial pattern itself
            xy = uniform_points(window, n, rng)
            info = {"n": n, "proposals": 0, "accepted": 0, "acceptance": 0.0,
                    "close_pairs": _pairs_closer(xy, d), "start": "uniform",
                    "start_failures": 0, "trace": np.zeros(0, np.int64)}  # fmt: skip
            if gamma == 0.0:
                info["hard_core_reached"] = info["close_pairs"] == 0
            return Pattern(xy, info)
        lines = isinstance(window, LineSupport)
        if not lines and _fill(window) < 1e-6:
            msg = "window fills under 1e-6 of its bounding box; uniform sampling is not practical"
            raise InvalidParameterError(msg)
        # cells at least d wide (neighbours lie in the 3 x 3 block), at most 64 per side
        h = max(d, sx / 64, sy / 64)
        ncx = int(sx / h) + 1
        ncy = int(sy / h) + 1
        seed = int(rng.integers(0, 2**63 - 1))  # the chain's only draw from rng
        # the hard-core raster pays when most spots are blocked (disks cover the window about
        # once or more); sparse patterns accept most moves and are cheaper without it
        raster = gamma == 0.0 and n * np.pi * d * d > window.area
        thin = self.thin or n
        if lines:
            # on the network: proposals are uniform spots on the lines (a symmetric proposal,
            # so the chain targets γ^s with respect to length measure); distances Euclidean
            xy, s, accepted, failed, trace = _strauss_lines_kernel(
                n, d, gamma, n_prop, 20, 20 * n, seed, window._cum, window._a, window._d,
                window._seglen, xmin, ymin, h, ncx, ncy, thin, n <= _BRUTE_MAX,
            )  # fmt: skip
        else:
            coords, ring_ptr = _rings(window)
            xy, s, accepted, failed, trace = _strauss_kernel(
                n, d, gamma, n_prop, 20, 20 * n, seed, xmin, ymin, sx, sy, window.is_rectangle,
                coords, ring_ptr, h, ncx, ncy, thin, n <= _BRUTE_MAX, raster,
            )  # fmt: skip
        info = {
            "n": n,
            "proposals": int(n_prop),
            "accepted": int(accepted),
            "acceptance": float(accepted / n_prop) if n_prop else 0.0,
            "close_pairs": int(s),
            "start": "rsa",
            "start_failures": int(failed),
            "trace": trace,
        }
        if gamma == 0.0:
            info["hard_core_reached"] = bool(s == 0)
            if s:
                msg = (
                    f"Strauss(n={n}, d={d:g}, gamma=0): the hard core was not reached in "
                    f"{n_prop} proposals; {s} pairs remain closer than d (the window cannot be "
                    "packed, or not quickly): the pattern is returned as spatstat's rmh would"
                )
                if self.strict:
                    raise HardCoreError(msg)
                warnings.warn(msg, HardCoreWarning, stacklevel=2)
        return Pattern(xy, info)


@njit(cache=True, inline="always")
def _line_spot(st, cum, a, dv, seglen):
    """A uniform spot (by length) on the pieces ``a + t·dv``, ``t ∈ [0, 1]``."""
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


@njit(cache=True)
def _strauss_lines_kernel(n, d, gamma, n_prop, tries, repair, seed, cum, a, dv, seglen, x0, y0,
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


def _rings(window: Window) -> tuple[np.ndarray, np.ndarray]:
    """Every ring (exteriors and holes) of the window, flattened for :func:`_pip` (cached)."""
    cached = window.__dict__.get("_rings")
    if cached is None:
        import shapely

        rings = shapely.get_rings(shapely.get_parts(window.geometry))
        coords, index = shapely.get_coordinates(rings, return_index=True)
        ring_ptr = np.zeros(len(rings) + 1, dtype=np.int64)
        np.cumsum(np.bincount(index, minlength=len(rings)), out=ring_ptr[1:])
        cached = (np.ascontiguousarray(coords, dtype=np.float64), ring_ptr)
        object.__setattr__(window, "_rings", cached)
    return cached


def _pairs_closer(xy: np.ndarray, d: float) -> int:
    """Unordered pairs strictly closer than ``d``."""
    return close_pairs(xy, d)


def _fill(window: Window) -> float:
    xmin, ymin, xmax, ymax = window.bounds
    return 1.0 if window.is_rectangle else window.area / ((xmax - xmin) * (ymax - ymin))


# -- cluster processes ----------------------------------------------------------------------------
def _kappa(kappa: float | None, parents: float | None, window: Window) -> float:
    """Parent intensity per unit area from either convention (exactly one must be given)."""
    if (kappa is None) == (parents is None):
        msg = "give exactly one of kappa (parents per unit area) and parents (expected in window)"
        raise InvalidParameterError(msg)
    if kappa is not None:
        return _validate.real("kappa", kappa, minimum=0.0)
    return _validate.real("parents", parents, minimum=0.0) / measure(window)


@dataclass(frozen=True)
class MaternCluster(PointProcess):
    """Matérn cluster process (spatstat ``rMatClust``; ``scale`` = cluster radius ``r0``).

    Parents form a Poisson process on the window dilated by ``r0`` (edge correction); each has
    Poisson(``mu``) offspring uniform in the disk of radius ``r0`` around it; offspring outside
    the window are dropped, parents discarded. Give the parent intensity in exactly one
    convention:

    - ``kappa``: parents per unit area (spatstat's ``kappa``);
    - ``parents``: expected number of parents *in the window* (the paper's κ ∈ {2, …, 12});
      the intensity is ``parents / window.area``.

    The expected number of points in the window is ``kappa · mu · area`` (= ``parents · mu``).

    On a :class:`~oopgis.window.LineSupport` (centres on the network): parents are a Poisson
    process uniform by length on the lines of the window dilated by ``r0`` (``kappa`` per unit
    length; ``parents`` per window: ``parents / length``); each parent has Poisson(``mu``)
    offspring uniform by length on the lines within Euclidean distance ``r0`` of it; offspring
    outside the window are dropped.

    Parameters
    ----------
    r0 : float
        Cluster radius (> 0).
    mu : float
        Mean offspring per parent.
    kappa, parents : float, optional
        Parent intensity (see above).
    """

    r0: float
    mu: float
    kappa: float | None = None
    parents: float | None = None
    name = "matern"

    def __post_init__(self) -> None:
        object.__setattr__(self, "r0", _validate.real("r0", self.r0, positive=True))
        _check_cluster(self)

    def intensity(self, window: Window) -> float:
        """Parent intensity per unit area in ``window``."""
        return _kappa(self.kappa, self.parents, window)

    def sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        _check_rng(rng)
        kappa = self.intensity(window)
        if isinstance(window, LineSupport):
            return _cluster_on_lines(window, kappa, self.r0, self.mu, None, rng)
        par, counts, total = _parents(window, kappa, self.r0, self.mu, rng)
        rad = self.r0 * np.sqrt(rng.random(total))
        ang = 2.0 * np.pi * rng.random(total)
        offset = np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
        return _clustered(window, par, counts, offset, kappa)


@dataclass(frozen=True)
class Thomas(PointProcess):
    """Thomas cluster process (spatstat ``rThomas``): isotropic Gaussian offspring.

    Like :class:`MaternCluster` with offspring displaced by N(0, σ²) in each coordinate; parents
    on the window dilated by ``4σ`` (spatstat's default expansion).

    On a :class:`~oopgis.window.LineSupport`: parents uniform by length on the lines of the
    window dilated by ``4σ``; each has Poisson(``mu``) offspring on the lines with density
    ∝ exp(−|x − parent|² / 2σ²) per unit length, truncated at 4σ (drawn by rejection from
    uniform spots on the lines within 4σ); offspring outside the window are dropped.

    Parameters
    ----------
    sigma : float
        Offspring displacement standard deviation (> 0).
    mu : float
        Mean offspring per parent.
    kappa, parents : float, optional
        Parents per unit area, or expected parents in the window (exactly one).
    """

    sigma: float
    mu: float
    kappa: float | None = None
    parents: float | None = None
    name = "thomas"

    def __post_init__(self) -> None:
        object.__setattr__(self, "sigma", _validate.real("sigma", self.sigma, positive=True))
        _check_cluster(self)

    def intensity(self, window: Window) -> float:
        """Parent intensity per unit area in ``window``."""
        return _kappa(self.kappa, self.parents, window)

    def sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        _check_rng(rng)
        kappa = self.intensity(window)
        if isinstance(window, LineSupport):
            return _cluster_on_lines(window, kappa, 4.0 * self.sigma, self.mu, self.sigma, rng)
        par, counts, total = _parents(window, kappa, 4.0 * self.sigma, self.mu, rng)
        offset = rng.normal(0.0, self.sigma, size=(total, 2))
        return _clustered(window, par, counts, offset, kappa)


def _cluster_on_lines(
    support: LineSupport,
    kappa: float,
    reach: float,
    mu: float,
    sigma: float | None,
    rng: np.random.Generator,
) -> Pattern:
    """Cluster process on a line support (Matérn when ``sigma`` is None, else Thomas)."""
    big = support.dilate(reach)
    n_par = _poisson_count(kappa * big.length, rng, "parents")
    par = big.sample_uniform(n_par, rng)
    counts = rng.poisson(mu, size=n_par)
    total = int(counts.sum())
    if total > MAX_POINTS:
        msg = f"the pattern would hold {total} points, over the maximum of {MAX_POINTS}"
        raise InvalidParameterError(msg)
    out = []
    for j in range(n_par):
        c = int(counts[j])
        if c == 0:
            continue
        start, vec, ll = big.pieces_in_disk(par[j], reach)
        if not len(ll) or not ll.sum() > 0:
            continue
        cum = np.cumsum(ll)

        def spots(m, start=start, vec=vec, ll=ll, cum=cum):
            s = rng.random(m) * cum[-1]
            k = np.minimum(np.searchsorted(cum, s, side="right"), len(cum) - 1)
            f = np.clip((s - (cum[k] - ll[k])) / ll[k], 0.0, 1.0)
            return start[k] + f[:, None] * vec[k]

        if sigma is None:
            out.append(spots(c))
            continue
        got, need = [], c
        while need > 0:  # rejection: Gaussian weight on uniform spots within 4σ
            xy = spots(2 * need + 4)
            r2 = ((xy - par[j]) ** 2).sum(axis=1)
            xy = xy[rng.random(len(xy)) < np.exp(-0.5 * r2 / (sigma * sigma))][:need]
            got.append(xy)
            need -= len(xy)
        out.append(np.concatenate(got))
    xy = np.concatenate(out) if out else np.zeros((0, 2))
    keep = Window.contains(support, xy)
    info = {"parents": n_par, "offspring": total, "n": int(keep.sum()), "intensity": kappa,
            "support": "lines"}  # fmt: skip
    return Pattern(xy[keep], info)


def _check_cluster(proc) -> None:
    """Shared validation of the cluster processes' ``mu`` and parent intensity."""
    object.__setattr__(proc, "mu", _validate.real("mu", proc.mu, minimum=0.0))
    if (proc.kappa is None) == (proc.parents is None):
        msg = "give exactly one of kappa (parents per unit area) and parents (in the window)"
        raise InvalidParameterError(msg)
    for name in ("kappa", "parents"):
        v = getattr(proc, name)
        if v is not None:
            object.__setattr__(proc, name, _validate.real(name, v, minimum=0.0))


def _parents(window: Window, kappa: float, reach: float, mu: float, rng: np.random.Generator):
    """Poisson parents on the window dilated by ``reach`` and their Poisson(mu) offspring counts
    (draw order: parent count, parent positions, offspring counts)."""
    big = window.dilate(reach)
    n_par = _poisson_count(kappa * big.area, rng, "parents")
    par = uniform_points(big, n_par, rng)
    counts = rng.poisson(mu, size=n_par)
    total = int(counts.sum())
    if total > MAX_POINTS:
        msg = f"the pattern would hold {total} points, over the maximum of {MAX_POINTS}"
        raise InvalidParameterError(msg)
    return par, counts, total


def _clustered(window: Window, par: np.ndarray, counts: np.ndarray, offset: np.ndarray,
               kappa: float) -> Pattern:  # fmt: skip
    """Offspring = parents repeated by their counts + offsets, those in the window kept."""
    xy = np.repeat(par, counts, axis=0) + offset
    keep = window.contains(xy)
    info = {"parents": len(par), "offspring": len(xy), "n": int(keep.sum()), "intensity": kappa}
    return Pattern(xy[keep], info)


def _poisson_count(mean: float, rng: np.random.Generator, what: str) -> int:
    if mean > MAX_POINTS:
        msg = f"expected {what} {mean:g} exceed the maximum of {MAX_POINTS}"
        raise InvalidParameterError(msg)
    return int(rng.poisson(mean))


def process_from_name(name: str, **params) -> PointProcess:
    """Build a process from its name and parameters (``uniform``, ``poisson``, ``strauss``,
    ``matern``, ``thomas``)."""
    table = {
        "uniform": Uniform,
        "binomial": Uniform,
        "poisson": Poisson,
        "strauss": Strauss,
        "matern": MaternCluster,
        "thomas": Thomas,
    }
    try:
        cls = table[name.lower()]
    except KeyError:
        msg = f"unknown pattern {name!r}; choose one of {sorted(table)}"
        raise InvalidParameterError(msg) from None
    return cls(**params)


# second-order summaries live beside the processes they diagnose
from .summaries import close_pairs as close_pairs  # noqa: E402
from .summaries import envelope as envelope  # noqa: E402
from .summaries import k_matern_cluster as k_matern_cluster  # noqa: E402
from .summaries import k_poisson as k_poisson  # noqa: E402
from .summaries import k_thomas as k_thomas  # noqa: E402
from .summaries import kest as kest  # noqa: E402
from .summaries import lest as lest  # noqa: E402
from .summaries import pcf as pcf  # noqa: E402
