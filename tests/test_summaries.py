"""Summary functions: K/L/pcf against brute-force oracles, CSR envelopes, cluster theory.

Oracles written here: O(n²) Python double loops of the same estimators, per-pair shapely
translations for the polygon edge weights, boundary distances from numpy inequalities, a
hand-rolled Matérn cluster sampler, and Monte Carlo distance distributions for the cluster
K functions.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import shapely
import shapely.affinity

import oopgis as og
from oopgis import summaries as S
from oopgis.errors import InvalidParameterError
from oopgis.summaries import _common as SC
from oopgis.summaries import estimators as SE
from oopgis.summaries import theory as ST

PAPER = og.Window.rectangle(10, 10, 90, 90)


def _holed_box() -> og.Window:
    """[10, 90]² minus the square (40, 60)² (area 6000)."""
    outer, hole = shapely.box(10, 10, 90, 90), shapely.box(40, 40, 60, 60)
    return og.Window.from_geometry(shapely.Polygon(outer.exterior.coords, [hole.exterior.coords]))


def _holed_box_bdist(xy: np.ndarray) -> np.ndarray:
    """Distance to the boundary of :func:`_holed_box`, by hand."""
    x, y = xy[:, 0], xy[:, 1]
    outer = np.minimum.reduce([x - 10, 90 - x, y - 10, 90 - y])
    gx = np.maximum.reduce([40 - x, np.zeros_like(x), x - 60])
    gy = np.maximum.reduce([40 - y, np.zeros_like(y), y - 60])
    return np.minimum(outer, np.hypot(gx, gy))


def _l_shape() -> og.Window:
    return og.Window.from_geometry(
        shapely.Polygon([(0, 0), (60, 0), (60, 25), (25, 25), (25, 50), (0, 50)])
    )


# -- brute-force oracles ----------------------------------------------------------------------
def _brute_translation_k(xy, area, weight, r):
    """Σ_{i≠j} e_ij 1(d_ij <= r) · |W| / (n (n − 1)), one pair at a time."""
    n = len(xy)
    pairs = []
    for i in range(n):
        for j in range(n):
            if i != j:
                dx, dy = xy[i, 0] - xy[j, 0], xy[i, 1] - xy[j, 1]
                pairs.append((math.hypot(dx, dy), min(weight(dx, dy), 100.0)))
    return np.array([sum(e for d, e in pairs if d <= rk) * area / (n * (n - 1)) for rk in r])


def _rect_weight(a, b):
    return lambda dx, dy: a * b / ((a - abs(dx)) * (b - abs(dy)))


def _shapely_weight(geom):
    return lambda dx, dy: (
        geom.area / geom.intersection(shapely.affinity.translate(geom, dx, dy)).area
    )


def _brute_border_k(xy, area, bdist, r):
    n = len(xy)
    out = []
    for rk in r:
        num, den = 0, 0
        for i in range(n):
            if bdist[i] >= rk:
                den += 1
                num += sum(1 for j in range(n) if j != i and math.hypot(*(xy[i] - xy[j])) <= rk)
        out.append(num / ((n / area) * den) if den else np.nan)
    return np.array(out)


def _brute_close_pairs(xy, d):
    n = len(xy)
    return sum(
        1
        for i in range(n)
        for j in range(i + 1, n)
        if math.hypot(xy[i, 0] - xy[j, 0], xy[i, 1] - xy[j, 1]) < d
    )


def _within(env: pd.DataFrame, values, rmin: float, rmax: float) -> bool:
    """Whether ``values`` lie in the envelope band for every r in [rmin, rmax]."""
    sel = (env["r"] >= rmin) & (env["r"] <= rmax)
    v = np.asarray(values)[sel.to_numpy()]
    return bool(((v >= env["lo"][sel]) & (v <= env["hi"][sel])).all())


def _mean_close(env: pd.DataFrame, theory, at) -> list[float]:
    """z-scores of the simulated mean against ``theory`` at the grid points nearest ``at``."""
    sims = env.attrs["simfuns"]
    out = []
    for rk in at:
        i = int(np.argmin(np.abs(env["r"].to_numpy() - rk)))
        se = sims[:, i].std(ddof=1) / math.sqrt(sims.shape[0])
        out.append((sims[:, i].mean() - theory[i]) / se)
    return out


# -- exactness of the estimators --------------------------------------------------------------
def test_translation_k_rectangle_equals_brute_force():
    rng = np.random.default_rng(11)
    win = og.Window.rectangle(10, 10, 90, 50)  # not square: a and b both matter
    xy = og.Uniform(60).sample(win, rng)
    r = np.linspace(0, 30, 41)
    got = S.kest(xy, win, r=r)
    want = _brute_translation_k(np.asarray(xy), win.area, _rect_weight(80, 40), r)
    np.testing.assert_allclose(got["k"], want, rtol=1e-12, atol=0)
    np.testing.assert_allclose(got["theo"], np.pi * r**2, rtol=1e-15)
    assert got["k"].iloc[-1] > 0


def test_translation_k_polygon_equals_brute_force():
    rng = np.random.default_rng(12)
    for win in (_l_shape(), _holed_box()):
        assert not win.is_rectangle
        xy = np.asarray(og.Uniform(40).sample(win, rng))
        r = np.linspace(0, 25, 26)
        got = S.kest(xy, win, r=r)
        want = _brute_translation_k(xy, win.area, _shapely_weight(win.geometry), r)
        np.testing.assert_allclose(got["k"], want, rtol=1e-10, atol=0)


def test_polygon_weights_equal_rectangle_closed_form():
    # a rectangle with an extra collinear vertex is still a rectangle to Window.is_rectangle, so
    # the shapely branch is called directly
    geom = shapely.Polygon([(10, 10), (50, 10), (90, 10), (90, 50), (10, 50)])
    assert og.Window.from_geometry(geom).is_rectangle
    rng = np.random.default_rng(13)
    dx, dy = rng.uniform(-79, 79, 500), rng.uniform(-39, 39, 500)
    poly = SE._translation_weights_poly(dx, dy, geom)
    rect = SE._translation_weights_rect(dx, dy, 80.0, 40.0)
    np.testing.assert_allclose(poly, rect, rtol=1e-10)
    assert (poly > 1).all()
    # and on a plain box
    np.testing.assert_allclose(
        SE._translation_weights_poly(dx, dy, shapely.box(10, 10, 90, 50)), rect, rtol=1e-10
    )


def test_polygon_weights_with_holes_and_parts_match_per_pair_translation():
    holed = _holed_box().geometry
    multi = shapely.MultiPolygon([shapely.box(0, 0, 30, 20), shapely.box(40, 0, 50, 50)])
    rng = np.random.default_rng(14)
    for geom in (holed, multi):
        dx, dy = rng.uniform(-15, 15, 60), rng.uniform(-15, 15, 60)
        got = SE._translation_weights_poly(dx, dy, geom)
        want = [min(_shapely_weight(geom)(a, b), 100.0) for a, b in zip(dx, dy, strict=True)]
        np.testing.assert_allclose(got, want, rtol=1e-12)


def test_border_k_equals_brute_force():
    rng = np.random.default_rng(15)
    r = np.linspace(0, 20, 33)
    # rectangle
    xy = np.asarray(og.Uniform(70).sample(PAPER, rng))
    b = np.minimum.reduce([xy[:, 0] - 10, 90 - xy[:, 0], xy[:, 1] - 10, 90 - xy[:, 1]])
    got = S.kest(xy, PAPER, r=r, correction="border")
    np.testing.assert_allclose(got["k"], _brute_border_k(xy, PAPER.area, b, r), rtol=1e-12)
    # window with a hole: the hole's edges are boundary too
    win = _holed_box()
    xy = np.asarray(og.Uniform(70).sample(win, rng))
    got = S.kest(xy, win, r=r, correction="border")
    want = _brute_border_k(xy, win.area, _holed_box_bdist(xy), r)
    np.testing.assert_allclose(got["k"], want, rtol=1e-12)
    assert np.isnan(got["k"]).any() == np.isnan(want).any()


def test_no_correction_and_intensity():
    rng = np.random.default_rng(16)
    xy = np.asarray(og.Uniform(50).sample(PAPER, rng))
    r = np.linspace(0, 20, 21)
    got = S.kest(xy, PAPER, r=r, correction="none")
    want = _brute_translation_k(xy, PAPER.area, lambda dx, dy: 1.0, r)
    np.testing.assert_allclose(got["k"], want, rtol=1e-12)
    # a known intensity replaces n (n - 1) / |W|² by λ²
    lam = 0.01
    k_est = S.kest(xy, PAPER, r=r)["k"]
    k_lam = S.kest(xy, PAPER, r=r, intensity=lam)["k"]
    np.testing.assert_allclose(k_lam, k_est * 50 * 49 / (lam * PAPER.area) ** 2, rtol=1e-12)
    # spatstat's aliases
    pd.testing.assert_frame_equal(
        S.kest(xy, PAPER, r=r, correction="translate"), S.kest(xy, PAPER, r=r)
    )


def test_translation_is_nan_beyond_the_short_side():
    xy = og.Uniform(30).sample(PAPER, np.random.default_rng(17))
    k = S.kest(xy, PAPER, r=[10.0, 79.9, 80.0, 100.0])["k"].to_numpy()
    assert np.isfinite(k[:2]).all() and np.isnan(k[2:]).all()


def test_lest():
    xy = og.Uniform(40).sample(PAPER, np.random.default_rng(18))
    k = S.kest(xy, PAPER, correction="border")
    l_ = S.lest(xy, PAPER, correction="border")
    assert list(l_.columns) == ["r", "theo", "l"]
    np.testing.assert_array_equal(l_["theo"], k["r"])
    np.testing.assert_allclose(l_["l"], np.sqrt(k["k"] / np.pi), rtol=1e-15)


def test_default_r_grid():
    xy = og.Uniform(30).sample(PAPER, np.random.default_rng(19))
    r = S.kest(xy, PAPER)["r"].to_numpy()
    assert len(r) == 513 and r[0] == 0 and r[-1] == pytest.approx(20.0, rel=1e-15)
    assert (np.diff(r) > 0).all()
    skinny = og.Window.rectangle(0, 0, 200, 12)
    assert S.kest(np.zeros((0, 2)), skinny)["r"].iloc[-1] == pytest.approx(3.0)
    # spatstat's cap for dense patterns: about 1000 neighbours per point
    rr = SC._r_values(None, og.Window.rectangle(0, 0, 100, 100), 20_000)
    assert rr[-1] == pytest.approx(math.sqrt(1000 / (math.pi * 2.0)))


@pytest.mark.parametrize("n", [0, 1])
def test_fewer_than_two_points_give_nan(n):
    xy = np.full((n, 2), 50.0)
    for corr in ("translation", "border", "none"):
        k = S.kest(xy, PAPER, correction=corr)
        assert len(k) == 513 and k["k"].isna().all()
    assert S.lest(xy, PAPER)["l"].isna().all()
    assert S.pcf(xy, PAPER)["g"].isna().all()
    assert S.close_pairs(xy, 10.0) == 0


# -- CSR: theory inside the envelope, unbiased means ------------------------------------------
@pytest.mark.parametrize(
    "sampler", [og.Uniform(100), og.Poisson.with_mean(100, PAPER)], ids=["uniform", "poisson"]
)
@pytest.mark.statistical
def test_csr_translation_k_envelope_contains_poisson_k(sampler):
    env = S.envelope(sampler, PAPER, np.random.default_rng(20), nsim=99, savefuns=True)
    assert list(env.columns) == ["r", "theo", "mean", "lo", "hi"]
    theo = np.pi * env["r"] ** 2
    np.testing.assert_allclose(env["theo"], theo)
    assert _within(env, theo, 1.0, 20.0)
    z = _mean_close(env, theo.to_numpy(), [5, 10, 15, 20])
    assert max(abs(v) for v in z) < 3, z
    # (at tiny r most patterns have no pair: the zero-inflated mean can exceed the 97.5 % point)
    assert _within(env, env["mean"], 1.0, 20.0)


def _border_k_expectation(win: og.Window, n: int, r: float, rng) -> float:
    """Exact mean of the border estimator for ``n`` uniform points (the eroded overlap by MC).

    With E the window eroded by r (p = |E|/|W|), m ~ Bin(n, p) points in E and
    ā = mean over x uniform in E of |D(x, r) ∩ E|, an eroded point has on average
    (m − 1) ā/|E| + (n − m)(π r² − ā)/(|W| − |E|) neighbours within r, so
    E[K] = (|W|/n) E[(m − 1) ā/|E| + (n − m)(π r² − ā)/(|W| − |E|) | m >= 1]
    ≈ π r² − |W| ā / (n |E|): the estimator (spatstat's too) is biased by O(1/n).
    """
    eroded = win.geometry.buffer(-r, quad_segs=64)
    e_area, w_area = eroded.area, win.area
    x = og.Uniform(3000).sample(og.Window.from_geometry(eroded), rng)
    disks = shapely.buffer(shapely.points(np.asarray(x)), r, quad_segs=64)
    a_bar = np.mean(shapely.area(shapely.intersection(eroded, disks)) / shapely.area(disks))
    a_bar *= math.pi * r**2
    p = e_area / w_area
    m_mean = n * p / (1 - (1 - p) ** n)  # E[m | m >= 1]
    inner = (m_mean - 1) * a_bar / e_area + (n - m_mean) * (math.pi * r**2 - a_bar) / (
        w_area - e_area
    )
    return w_area / n * inner


@pytest.mark.statistical
def test_csr_border_k_envelope_in_a_window_with_a_hole():
    win = _holed_box()
    env = S.envelope(
        og.Uniform(100),
        win,
        np.random.default_rng(21),
        nsim=99,
        r=np.linspace(0, 10, 81),
        correction="border",
        savefuns=True,
    )
    theo = np.pi * env["r"].to_numpy() ** 2
    assert _within(env, theo, 1.0, 10.0)
    # the border estimator's mean is the exact expectation above, 1-2 % below π r² here
    at = [2.5, 5.0, 7.5, 10.0]
    rng = np.random.default_rng(121)
    expect = np.full(len(theo), np.nan)
    for rk in at:
        i = int(np.argmin(np.abs(env["r"].to_numpy() - rk)))
        expect[i] = _border_k_expectation(win, 100, env["r"].iloc[i], rng)
    assert (expect[~np.isnan(expect)] < theo[~np.isnan(expect)]).all()
    z = _mean_close(env, expect, at)
    assert max(abs(v) for v in z) < 3, z


@pytest.mark.statistical
def test_binomial_translation_k_is_unbiased_in_a_window_with_a_hole():
    win = _holed_box()
    env = S.envelope(og.Uniform(100), win, np.random.default_rng(22), nsim=99, savefuns=True)
    theo = np.pi * env["r"].to_numpy() ** 2
    assert _within(env, theo, 1.0, 20.0)
    z = _mean_close(env, theo, [5, 10, 15, 20])
    assert max(abs(v) for v in z) < 3, z


@pytest.mark.statistical
def test_regular_and_clustered_patterns_leave_the_envelope():
    env = S.envelope(og.Uniform(100), PAPER, np.random.default_rng(23), nsim=99)
    theo = np.pi * env["r"].to_numpy() ** 2
    rng = np.random.default_rng(24)
    # jittered 10 x 10 grid with spacing 8: no two points closer than 6
    g = 14.0 + 8.0 * np.arange(10)
    grid = np.array([(x, y) for x in g for y in g]) + rng.uniform(-1, 1, (100, 2))
    k_reg = S.kest(grid, PAPER)["k"].to_numpy()
    small = (env["r"] > 0) & (env["r"] <= 5)
    assert (k_reg[small] < theo[small]).all()
    assert not _within(env, k_reg, 1.0, 20.0)
    assert (
        k_reg[(env["r"] >= 3) & (env["r"] <= 5)] < env["lo"][(env["r"] >= 3) & (env["r"] <= 5)]
    ).all()
    # 10 tight clusters of 10 points (radius 2)
    centres = rng.uniform(20, 80, (10, 2))
    rad, ang = 2 * np.sqrt(rng.uniform(size=100)), rng.uniform(0, 2 * np.pi, 100)
    clus = np.repeat(centres, 10, axis=0) + np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
    k_clu = S.kest(clus, PAPER)["k"].to_numpy()
    mid = (env["r"] >= 0.5) & (env["r"] <= 5)
    assert (k_clu[mid] > theo[mid]).all()
    assert not _within(env, k_clu, 1.0, 20.0)
    assert (
        k_clu[(env["r"] >= 1) & (env["r"] <= 5)] > env["hi"][(env["r"] >= 1) & (env["r"] <= 5)]
    ).all()


# -- close pairs --------------------------------------------------------------------------------
def test_close_pairs_matches_brute_force():
    rng = np.random.default_rng(25)
    xy = rng.uniform(0, 50, (120, 2))
    for d in (0.0, 0.5, 2.0, 5.0, 12.0, 80.0):
        assert S.close_pairs(xy, d) == _brute_close_pairs(xy, d)
    assert S.close_pairs(xy, 80.0) == 120 * 119 // 2


def test_close_pairs_ties_are_not_close():
    grid = np.array([(x, y) for x in range(6) for y in range(6)], dtype=float)
    assert S.close_pairs(grid, 1.0) == 0  # neighbours exactly 1 apart
    assert S.close_pairs(grid, 1.0 + 1e-12) == 60  # 2 · 5 · 6 axis neighbours
    assert S.close_pairs(grid, math.sqrt(2)) == 60  # diagonals exactly √2 apart
    assert S.close_pairs(grid, math.sqrt(2) * (1 + 1e-12)) == 60 + 50
    assert S.close_pairs(grid, 1.0) == _brute_close_pairs(grid, 1.0)
    tri = np.array([[0.0, 0.0], [3.0, 4.0], [30.0, 40.0], [33.0, 44.0]])
    assert S.close_pairs(tri, 5.0) == 0
    assert S.close_pairs(tri, np.nextafter(5.0, 6.0)) == 2
    dup = np.array([[1.0, 1.0], [1.0, 1.0]])
    assert S.close_pairs(dup, 0.0) == 0 and S.close_pairs(dup, 1e-9) == 1


# -- cluster-process theory ---------------------------------------------------------------------
def test_matern_h_limits_and_continuity():
    kappa, r0 = 0.002, 5.0
    assert S.k_matern_cluster(0.0, kappa=kappa, r0=r0) == 0.0
    h = ST.matern_h(np.array([0.0, 1.0 - 1e-12, 1.0, 1.5, 10.0]))
    np.testing.assert_allclose(h, [0.0, 1.0, 1.0, 1.0, 1.0], atol=1e-5)
    z = np.linspace(0, 1, 2001)
    assert (np.diff(ST.matern_h(z)) >= 0).all()
    # beyond 2 r0 every pair of siblings is counted: K = π r² + 1/κ (not + 2/κ)
    for r in (10.0, 12.0, 40.0):
        want = math.pi * r**2 + 1 / kappa
        assert S.k_matern_cluster(r, kappa=kappa, r0=r0) == pytest.approx(want, rel=1e-14)
    left = S.k_matern_cluster(10.0 - 1e-9, kappa=kappa, r0=r0)
    assert left == pytest.approx(math.pi * 100 + 1 / kappa, rel=1e-6)
    # small r: g(0) = 1 + 1/(π κ r0²), so (K − π r²)/r² → 1/(κ r0²)
    r = 1e-3
    excess = (S.k_matern_cluster(r, kappa=kappa, r0=r0) - math.pi * r**2) / r**2
    assert excess == pytest.approx(1 / (kappa * r0**2), rel=1e-3)
    out = S.k_matern_cluster(np.array([0.0, 5.0, 20.0]), kappa=kappa, r0=r0)
    assert isinstance(out, np.ndarray) and out.shape == (3,)


@pytest.mark.statistical
def test_matern_h_is_the_sibling_distance_distribution():
    """h(r / 2r0) = P(|U − V| <= r) for U, V uniform in a disk of radius r0 (Monte Carlo)."""
    rng = np.random.default_rng(26)
    m, r0 = 400_000, 3.0

    def disk(k):
        rad, ang = r0 * np.sqrt(rng.uniform(size=k)), rng.uniform(0, 2 * np.pi, k)
        return np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])

    d = np.linalg.norm(disk(m) - disk(m), axis=1)
    for r in (0.5, 1.5, 3.0, 4.5, 5.5, 6.0):
        p = ST.matern_h(np.array(r / (2 * r0)))
        se = math.sqrt(max(p * (1 - p), 1e-12) / m)
        assert abs(np.mean(d <= r) - p) < 4 * se + 1e-12


@pytest.mark.statistical
def test_thomas_limits_and_offspring_distance():
    kappa, sigma = 0.01, 2.0
    assert S.k_thomas(0.0, kappa=kappa, sigma=sigma) == 0.0
    big = S.k_thomas(200.0, kappa=kappa, sigma=sigma)
    assert big == pytest.approx(math.pi * 200**2 + 1 / kappa, rel=1e-15)
    r = 1e-3
    excess = (S.k_thomas(r, kappa=kappa, sigma=sigma) - math.pi * r**2) / r**2
    assert excess == pytest.approx(1 / (4 * sigma**2 * kappa), rel=1e-5)
    # (K − π r²) κ = P(|X − Y| <= r) for X, Y independent N(0, σ² I)
    rng = np.random.default_rng(27)
    d = np.linalg.norm(
        rng.normal(0, sigma, (200_000, 2)) - rng.normal(0, sigma, (200_000, 2)), axis=1
    )
    for rr in (1.0, 3.0, 6.0):
        p = (S.k_thomas(rr, kappa=kappa, sigma=sigma) - math.pi * rr**2) * kappa
        assert abs(np.mean(d <= rr) - p) < 4 * math.sqrt(p * (1 - p) / len(d))
    assert S.k_poisson(2.0) == pytest.approx(4 * math.pi)


class _HandMatern:
    """Matérn cluster sampler on a rectangle, written for this test only."""

    def __init__(self, kappa, r0, mu):
        self.kappa, self.r0, self.mu = kappa, r0, mu

    def sample(self, window, rng):
        xmin, ymin, xmax, ymax = window.bounds
        lo = np.array([xmin - self.r0, ymin - self.r0])
        hi = np.array([xmax + self.r0, ymax + self.r0])
        npar = rng.poisson(self.kappa * np.prod(hi - lo))
        parents = rng.uniform(lo, hi, (npar, 2))
        counts = rng.poisson(self.mu, npar)
        k = int(counts.sum())
        rad = self.r0 * np.sqrt(rng.uniform(size=k))
        ang = rng.uniform(0, 2 * np.pi, k)
        xy = np.repeat(parents, counts, axis=0) + np.column_stack(
            [rad * np.cos(ang), rad * np.sin(ang)]
        )
        keep = (xy[:, 0] >= xmin) & (xy[:, 0] <= xmax) & (xy[:, 1] >= ymin) & (xy[:, 1] <= ymax)
        return xy[keep]


@pytest.mark.statistical
def test_matern_k_matches_monte_carlo():
    win = og.Window.rectangle(0, 0, 100, 100)
    kappa, r0, mu = 0.003, 6.0, 6.0  # 30 parents, about 180 points
    proc = _HandMatern(kappa, r0, mu)
    r = np.linspace(0, 25, 101)
    theo = S.k_matern_cluster(r, kappa=kappa, r0=r0)
    # known intensity: the translation estimator is unbiased
    env = S.envelope(
        proc, win, np.random.default_rng(28), nsim=99, r=r, intensity=kappa * mu, savefuns=True
    )
    at = [3, 6, 9, 12, 18, 24]
    z = _mean_close(env, theo, at)
    assert max(abs(v) for v in z) < 3, z
    # the tempting h = 2 beyond z = 1 (K → π r² + 2/κ) is rejected
    wrong = np.pi * r**2 + np.where(r >= 2 * r0, 2.0, ST.matern_h(r / (2 * r0))) / kappa
    assert abs(_mean_close(env, wrong, [13])[0]) > 5
    # estimated intensity (the default): theory inside the envelope, CSR clearly outside
    env = S.envelope(proc, win, np.random.default_rng(29), nsim=99, r=r)
    assert _within(env, theo, 1.0, 25.0)
    assert not _within(env, np.pi * r**2, 1.0, 25.0)
    six = int(np.argmin(np.abs(r - 6)))
    assert env["lo"].iloc[six] > np.pi * 36


# -- pair correlation -------------------------------------------------------------------------
def test_pcf_equals_brute_force():
    rng = np.random.default_rng(30)
    xy = np.asarray(og.Uniform(40).sample(PAPER, rng))
    r = np.array([0.0, 0.5, 2.0, 5.0, 11.0, 19.5])
    weight = _rect_weight(80, 80)
    for bw in (0.8, 2.5):
        h = math.sqrt(5) * bw
        want = []
        for rk in r:
            tot = 0.0
            for i in range(40):
                for j in range(40):
                    if i != j:
                        t = rk - math.hypot(*(xy[i] - xy[j]))
                        if abs(t) < h:
                            tot += 0.75 / h * (1 - (t / h) ** 2) * weight(*(xy[i] - xy[j]))
            want.append(tot * PAPER.area / (40 * 39) / (2 * math.pi * rk) if rk > 0 else np.nan)
        got = S.pcf(xy, PAPER, r=r, bandwidth=bw)
        np.testing.assert_allclose(got["g"], want, rtol=1e-9, atol=1e-12)
    # Stoyan's rule is the default bandwidth
    bw0 = 0.15 / math.sqrt(5 * 40 / PAPER.area)
    pd.testing.assert_frame_equal(S.pcf(xy, PAPER, r=r), S.pcf(xy, PAPER, r=r, bandwidth=bw0))


@pytest.mark.statistical
def test_pcf_envelope_under_csr_and_a_clustered_pattern():
    env = S.envelope(
        og.Uniform(100),
        PAPER,
        np.random.default_rng(31),
        nsim=99,
        fun=S.pcf,
        r=np.linspace(0, 20, 81),
    )
    assert np.isnan(env["mean"].iloc[0]) and (env["theo"] == 1).all()
    assert _within(env, env["theo"], 3.0, 20.0)
    rng = np.random.default_rng(32)
    centres = rng.uniform(20, 80, (10, 2))
    clus = np.repeat(centres, 10, axis=0) + rng.uniform(-1.5, 1.5, (100, 2))
    g = S.pcf(clus, PAPER, r=env["r"])["g"].to_numpy()
    one = int(np.argmin(np.abs(env["r"].to_numpy() - 1.0)))
    assert g[one] > env["hi"].iloc[one]


# -- envelope mechanics -------------------------------------------------------------------------
def test_envelope_is_deterministic_for_a_seed():
    proc = og.Poisson.with_mean(60, PAPER)
    a = S.envelope(proc, PAPER, np.random.default_rng(33), nsim=19)
    np.random.seed(0)  # noqa: NPY002 -- global state must not matter
    b = S.envelope(proc, PAPER, np.random.default_rng(33), nsim=19)
    pd.testing.assert_frame_equal(a, b)
    c = S.envelope(proc, PAPER, np.random.default_rng(34), nsim=19)
    assert not np.allclose(a["mean"], c["mean"])


def test_envelope_options():
    rng = np.random.default_rng(35)
    obs = og.Uniform(50).sample(PAPER, rng)
    env = S.envelope(
        og.Uniform(50), PAPER, rng, nsim=39, observed=obs, fun=S.lest, alpha=0.1, savefuns=True
    )
    assert list(env.columns) == ["r", "obs", "theo", "mean", "lo", "hi"]
    np.testing.assert_allclose(env["obs"], S.lest(obs, PAPER)["l"])
    sims = env.attrs["simfuns"]
    assert sims.shape == (39, 513)
    np.testing.assert_allclose(env["lo"], np.quantile(sims, 0.05, axis=0))
    np.testing.assert_allclose(env["hi"], np.quantile(sims, 0.95, axis=0))
    # patterns with fewer than two points are left out, not fatal
    sparse = S.envelope(og.Poisson.with_mean(1.5, PAPER), PAPER, rng, nsim=30, r=[0.0, 10.0])
    assert len(sparse) == 2


def test_errors():
    xy = og.Uniform(10).sample(PAPER, np.random.default_rng(36))
    with pytest.raises(InvalidParameterError, match="correction"):
        S.kest(xy, PAPER, correction="isotropic")
    with pytest.raises(InvalidParameterError, match="increasing"):
        S.kest(xy, PAPER, r=[0.0, 5.0, 5.0])
    with pytest.raises(InvalidParameterError, match=">= 0"):
        S.kest(xy, PAPER, r=[-1.0, 5.0])
    with pytest.raises(InvalidParameterError, match="outside the window"):
        S.kest(np.array([[0.0, 0.0], [50.0, 50.0]]), PAPER)
    with pytest.raises(InvalidParameterError, match=r"\(n, 2\)"):
        S.kest(np.zeros((3, 3)), PAPER)
    with pytest.raises(InvalidParameterError, match="intensity"):
        S.kest(xy, PAPER, intensity=0.0)
    with pytest.raises(InvalidParameterError, match="bandwidth"):
        S.pcf(xy, PAPER, bandwidth=-1.0)
    with pytest.raises(InvalidParameterError, match="nsim"):
        S.envelope(og.Uniform(5), PAPER, np.random.default_rng(0), nsim=0)
    with pytest.raises(InvalidParameterError, match="alpha"):
        S.envelope(og.Uniform(5), PAPER, np.random.default_rng(0), alpha=1.0)
    with pytest.raises(InvalidParameterError, match="Generator"):
        S.envelope(og.Uniform(5), PAPER, 0)
    with pytest.raises(InvalidParameterError, match="sample"):
        S.envelope(object(), PAPER, np.random.default_rng(0))
    with pytest.raises(InvalidParameterError, match="kappa"):
        S.k_matern_cluster(1.0, kappa=0.0, r0=1.0)
    with pytest.raises(InvalidParameterError, match="sigma"):
        S.k_thomas(1.0, kappa=1.0, sigma=-1.0)
    with pytest.raises(InvalidParameterError, match="r must"):
        S.k_poisson(-1.0)
    with pytest.raises(InvalidParameterError, match="d must"):
        S.close_pairs(xy, -1.0)
