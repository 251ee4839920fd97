"""The compiled Strauss chains against a plain reference chain that replays the same draws.

The kernels (:mod:`oopgis._kernels.strauss`) draw from their own xoshiro256**
generator, seeded through splitmix64 by one 63-bit draw of the caller's Generator. The
reference below is that generator on Python integers and the same Metropolis–Hastings chain
(random sequential adsorption, a repair pass with a shared budget, then uniform shifts), written
as plainly as possible: every neighbour count scans all points with numpy, the old spot is
always counted, and window membership is shapely's. The hard-core raster, the cell lists, the
skipped old-spot count once no close pair is left and the other shortcuts of the kernels may
change neither a draw nor a decision: patterns, close-pair counts, acceptances, start failures
and traces must agree bit for bit, whatever strategy the kernel uses.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import shapely

import oopgis as og
from oopgis._kernels import strauss as K
from oopgis.errors import HardCoreWarning
from oopgis.processes import strauss as strauss_module

PAPER = og.Window.rectangle(10, 10, 90, 90)
HOLED = og.Window.from_geometry(
    shapely.Polygon(
        shapely.box(10, 10, 90, 90).exterior.coords, [shapely.box(40, 40, 60, 60).exterior.coords]
    )
)
#: Projected coordinates of realistic magnitude (UTM-like): rounding is 1e6 times coarser.
FAR = og.Window.rectangle(500_010, 5_000_010, 500_090, 5_000_090)

_MASK = (1 << 64) - 1


class _Xoshiro:
    """xoshiro256** (Blackman & Vigna 2018) seeded by splitmix64, on Python integers."""

    def __init__(self, seed: int) -> None:
        z = seed
        self.s = []
        for _ in range(4):
            z = (z + 0x9E3779B97F4A7C15) & _MASK
            x = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
            x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & _MASK
            self.s.append(x ^ (x >> 31))

    def uniform(self) -> float:
        """A double in [0, 1) from the top 53 bits of the next output."""
        s0, s1, s2, s3 = self.s
        x = (s1 * 5) & _MASK
        out = ((((x << 7) | (x >> 57)) & _MASK) * 9) & _MASK
        t = (s1 << 17) & _MASK
        s2 ^= s0
        s3 ^= s1
        s1 ^= s2
        s0 ^= s3
        s2 ^= t
        s3 = ((s3 << 45) | (s3 >> 19)) & _MASK
        self.s = [s0, s1, s2, s3]
        return (out >> 11) * 2.0**-53


class _Reference:
    """The fixed-n Strauss chain of the kernels, step by step, on plain numpy arrays."""

    def __init__(self, window, n: int, d: float, gamma: float, seed: int) -> None:
        self.g = _Xoshiro(seed)
        self.window, self.n, self.d2, self.gamma = window, n, d * d, gamma
        x0, y0, x1, y1 = window.bounds
        self.box = (x0, y0, x1 - x0, y1 - y0)
        self.xs, self.ys = np.zeros(n), np.zeros(n)

    def spot(self) -> tuple[float, float]:
        """A uniform spot: uniform in the bounding box until inside the window."""
        x0, y0, sx, sy = self.box
        while True:
            x = x0 + sx * self.g.uniform()
            y = y0 + sy * self.g.uniform()
            if self.window.is_rectangle or shapely.contains_xy(self.window.geometry, x, y):
                return x, y

    def close(self, x: float, y: float, m: int, skip: int) -> int:
        """Points among the first ``m`` (``skip`` excluded) strictly closer than d to (x, y)."""
        dx, dy = self.xs[:m] - x, self.ys[:m] - y
        hit = dx * dx + dy * dy < self.d2
        if 0 <= skip < m:
            hit[skip] = False
        return int(hit.sum())

    def start(self, tries: int = 20) -> int:
        """Place by sequential adsorption, then repair; return how many points stay in conflict."""
        n, xs, ys = self.n, self.xs, self.ys
        for i in range(n):  # the first free spot of `tries`, else the last one
            for _ in range(tries):
                x, y = self.spot()
                if self.close(x, y, i, -1) == 0:
                    break
            xs[i], ys[i] = x, y
        budget, failed = 20 * n, 0  # one budget of spots shared by all conflicting points
        for i in range(n):
            if self.close(xs[i], ys[i], n, i) == 0:
                continue
            moved = False
            while budget > 0 and not moved:
                budget -= 1
                x, y = self.spot()
                if self.close(x, y, n, i) == 0:
                    xs[i], ys[i], moved = x, y, True
            failed += not moved
        return failed

    def step(self) -> int:
        """One shift proposal; return the change of the close-pair count (0 if rejected)."""
        i = min(int(self.g.uniform() * self.n), self.n - 1)
        x, y = self.spot()
        t_new = self.close(x, y, self.n, i)
        t_old = self.close(self.xs[i], self.ys[i], self.n, i)
        if self.gamma == 0:
            accept = t_new == 0
        else:  # a fourth draw only when the move adds close pairs
            accept = t_new <= t_old or self.g.uniform() < self.gamma ** (t_new - t_old)
        if not accept:
            return 0
        self.xs[i], self.ys[i] = x, y
        self.accepted += 1
        return t_new - t_old

    def run(self, n_prop: int, thin: int):
        """The whole chain: ``(xy, close pairs, accepted, start failures, trace)``."""
        failed = self.start()
        s = sum(self.close(self.xs[i], self.ys[i], self.n, i) for i in range(self.n)) // 2
        trace, self.accepted = [s], 0
        for p in range(1, n_prop + 1):
            s += self.step()
            if p % thin == 0:
                trace.append(s)
        if n_prop % thin:
            trace.append(s)
        return np.column_stack([self.xs, self.ys]), s, self.accepted, failed, np.array(trace)


def _reference(window, n, d, gamma, n_prop, seed, thin):
    return _Reference(window, n, d, gamma, seed).run(n_prop, thin)


def _seed_of(rng_seed: int) -> int:
    """The chain's seed, as ``Strauss.sample`` draws it from ``default_rng(rng_seed)``."""
    return int(np.random.default_rng(rng_seed).integers(0, 2**63 - 1))


def _assert_same(got, want):
    xy, s, accepted, failed, trace = got
    assert np.array_equal(np.asarray(xy), want[0])
    assert (s, accepted, failed) == want[1:4]
    assert np.array_equal(trace, want[4])


# window, n, d, gamma, proposals, thin: hard cores dense (raster) and sparse, packable and not
# (d = 15), 0 < γ < 1, small and large n (cell lists above BRUTE_MAX), holes, far coordinates
CASES = [
    (PAPER, 100, 7.0, 0.0, 3000, 100),
    (PAPER, 100, 15.0, 0.0, 2000, 100),
    (PAPER, 100, 7.0, 0.5, 2000, 100),
    (PAPER, 100, 4.5, 0.2, 2000, 37),
    (PAPER, 20, 12.0, 0.0, 2000, 20),
    (PAPER, 30, 5.0, 0.0, 2000, 30),
    (PAPER, 4, 20.0, 0.25, 500, 4),
    (PAPER, 300, 5.0, 0.0, 2000, 300),
    (PAPER, 300, 3.0, 0.4, 1500, 300),
    (HOLED, 100, 7.0, 0.0, 3000, 100),
    (HOLED, 100, 7.0, 0.5, 1500, 100),
    (FAR, 100, 7.0, 0.0, 3000, 100),
]
IDS = ["paper", "holed", "far"]


@pytest.mark.parametrize(
    ("window", "n", "d", "gamma", "proposals", "thin"),
    CASES,
    ids=[f"{IDS[[PAPER, HOLED, FAR].index(c[0])]}-{c[1]}-{c[2]:g}-{c[3]:g}" for c in CASES],
)
@pytest.mark.parametrize("seed", [0, 1])
def test_sample_replays_the_reference_chain(window, n, d, gamma, proposals, thin, seed):
    proc = og.Strauss(n, d, gamma, proposals=proposals, thin=thin)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HardCoreWarning)
        pts = proc.sample(window, np.random.default_rng(seed))
    info = pts.info
    got = (pts, info["close_pairs"], info["accepted"], info["start_failures"], info["trace"])
    want = _reference(window, n, d, gamma, proposals, _seed_of(seed), thin)
    _assert_same(got, want)
    assert info["close_pairs"] == og.summaries.close_pairs(pts, d)


def _kernel(window, n, d, gamma, n_prop, seed, thin, *, brute, raster, h):
    """Call the area kernel directly with a chosen strategy and cell side ``h >= d``."""
    x0, y0, x1, y1 = window.bounds
    sx, sy = x1 - x0, y1 - y0
    coords, ring_ptr = strauss_module._rings(window)
    return K.strauss_kernel(
        n, d, gamma, n_prop, 20, 20 * n, seed, x0, y0, sx, sy, window.is_rectangle, coords,
        ring_ptr, h, int(sx / h) + 1, int(sy / h) + 1, thin, brute, raster,
    )  # fmt: skip


@pytest.mark.parametrize(
    ("window", "n", "d", "gamma"),
    [(PAPER, 100, 7.0, 0.0), (PAPER, 100, 15.0, 0.0), (HOLED, 60, 8.0, 0.0), (PAPER, 60, 7.0, 1.0)],
    ids=["hard-core", "unpackable", "holed", "gamma-1"],
)
@pytest.mark.parametrize("brute", [True, False], ids=["scan", "cells"])
@pytest.mark.parametrize("raster", [True, False], ids=["raster", "no-raster"])
def test_every_strategy_runs_the_same_chain(window, n, d, gamma, brute, raster):
    """Scans, cell lists (two cell sides), raster or not: one chain, the reference's."""
    seed = _seed_of(7)
    want = _reference(window, n, d, gamma, 2000, seed, 50)
    for h in (d, 1.7 * d):
        got = _kernel(window, n, d, gamma, 2000, seed, 50, brute=brute, raster=raster, h=h)
        _assert_same(got, want)


@pytest.mark.parametrize("window", [PAPER, FAR], ids=["paper", "far"])
@pytest.mark.parametrize("d", [0.7, 7.0, 15.0])
def test_raster_cells_are_wholly_closer_than_d(window, d):
    """A spot in a cell the raster counts as covered by q is closer than d to q, in floats too.

    Points and spots are drawn at random, spots concentrated near the disks' edges where
    rounding would matter; the raster must also cover most of each disk (else it is useless).
    """
    x0, y0, x1, y1 = window.bounds
    sx, sy = x1 - x0, y1 - y0
    c, gx, gy, r = K._raster_geometry(d, x0, y0, sx, sy)
    rng = np.random.default_rng(3)
    for q, (px, py) in enumerate(rng.uniform((x0, y0), (x1, y1), (40, 2))):
        cov = np.zeros(gx * gy, np.int64)
        K._cover(cov, px, py, q, K._ONE, r, x0, y0, c, gx, gy)
        assert set(np.unique(cov)) <= {0, K._ONE | q}
        inside = np.count_nonzero(cov) * c * c
        if px - d > x0 and px + d < x1 and py - d > y0 and py + d < y1:
            assert inside > 0.3 * np.pi * d * d, (inside, np.pi * d * d)
        rad = d * (1 + rng.uniform(-0.05, 0.02, 4000))
        ang = rng.uniform(0, 2 * np.pi, 4000)
        vx = np.clip(px + rad * np.cos(ang), x0, x1)
        vy = np.clip(py + rad * np.sin(ang), y0, y1)
        for x, y in zip(vx, vy, strict=True):
            if K._covered(cov, x, y, -1, x0, y0, c, gx, gy):
                assert (px - x) * (px - x) + (py - y) * (py - y) < d * d
        K._cover(cov, px, py, q, -K._ONE, r, x0, y0, c, gx, gy)
        assert not cov.any()


def test_raster_tells_the_moving_point_from_the_others():
    """One load separates 'covered by i alone' (checked exactly) from 'covered by another'."""
    x0, y0, sx, sy, d = 0.0, 0.0, 50.0, 50.0, 6.0
    c, gx, gy, r = K._raster_geometry(d, x0, y0, sx, sy)
    cov = np.zeros(gx * gy, np.int64)
    for q, (px, py) in enumerate([(20.0, 20.0), (22.0, 20.0), (40.0, 40.0)]):
        K._cover(cov, px, py, q, K._ONE, r, x0, y0, c, gx, gy)
    assert K._covered(cov, 20.0, 20.0, 0, x0, y0, c, gx, gy)  # point 1 covers it too
    assert not K._covered(cov, 40.0, 40.0, 2, x0, y0, c, gx, gy)  # its own cover only
    assert K._covered(cov, 40.0, 40.0, 0, x0, y0, c, gx, gy)
    assert not K._covered(cov, 5.0, 45.0, 0, x0, y0, c, gx, gy)  # nobody's
