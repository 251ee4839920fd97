"""Acceptance criteria of the point-process issue: Matérn/Thomas, Strauss and its hard core.

What is checked, and against which oracle:

- Matérn cluster and Thomas: mean counts against ``parents · mu``; the two intensity conventions
  give identical patterns; the K function of the production samplers against the closed forms
  ``k_matern_cluster`` / ``k_thomas`` (simulation envelopes, and unbiasedness of the mean with a
  known intensity).
- Strauss: the exact law for a few points (the binomial distribution of the close-pair count,
  computed by a large numpy Monte Carlo and reweighted by γ^s); monotonicity in γ and the
  binomial value at γ = 1 (closed form for two uniform points in a square); the hard core where
  it is packable (hypothesis), and the documented behaviour where it is not (warning, strict
  error, residual counts of the same order as spatstat's); convergence of the default proposal
  budgets against ten times more proposals.
- Support (holes and several parts) with numpy point-in-shape tests written here, determinism
  per seed, the mixing trace, and parameter errors.
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import windows

import oopgis as og
from oopgis import summaries as S
from oopgis.errors import HardCoreError, HardCoreWarning, InvalidParameterError
from oopgis.processes import process_from_name

pytestmark = pytest.mark.statistical

#: The paper's insertion window [10, 90]² (area 6400).
PAPER = og.Window.rectangle(10, 10, 90, 90)
AREA = PAPER.area

SETTINGS = settings(max_examples=25, deadline=None, derandomize=True)


def _holed_paper() -> og.Window:
    """[10, 90]² minus the open square (40, 60)² (area 6000)."""
    outer, hole = shapely.box(10, 10, 90, 90), shapely.box(40, 40, 60, 60)
    return og.Window.from_geometry(shapely.Polygon(outer.exterior.coords, [hole.exterior.coords]))


HOLED = _holed_paper()


def _in_holed_paper(xy: np.ndarray) -> np.ndarray:
    x, y = xy[..., 0], xy[..., 1]
    box = (x >= 10) & (x <= 90) & (y >= 10) & (y <= 90)
    return box & ~((x > 40) & (x < 60) & (y > 40) & (y < 60))


def _rng(*key: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(20240611, spawn_key=key))


def _quiet_sample(proc, window, rng):
    """Sample with HardCoreWarnings silenced (for tests that are not about them)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HardCoreWarning)
        return proc.sample(window, rng)


def _z(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z-scores of the column means of two independent samples (rows are replicates).

    Where both samples are constant the difference must be exactly 0 (z = 0), else z = ±inf.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    diff = a.mean(0) - b.mean(0)
    se = np.sqrt(a.var(0, ddof=1) / len(a) + b.var(0, ddof=1) / len(b))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(se > 0, diff / se, np.where(diff == 0, 0.0, np.copysign(np.inf, diff)))


def _square_close_probability(t: float) -> float:
    """P(|U − V| < t a) for U, V uniform in a square of side a, 0 <= t <= 1 (closed form)."""
    return math.pi * t**2 - 8.0 * t**3 / 3.0 + t**4 / 2.0


# == Matérn cluster and Thomas ==================================================================
@pytest.mark.parametrize(("parents", "r0", "mu"), [(6, 10.0, 10.0), (2, 15.0, 10.0)])
def test_matern_mean_count_is_parents_times_mu(parents, r0, mu):
    rng = _rng(1, parents)
    draws = 2000
    for proc in (
        og.MaternCluster(r0=r0, mu=mu, parents=parents),
        og.MaternCluster(r0=r0, mu=mu, kappa=parents / AREA),
    ):
        counts = np.array([len(proc.sample(PAPER, rng)) for _ in range(draws)])
        se = counts.std(ddof=1) / math.sqrt(draws)
        assert abs(counts.mean() - parents * mu) < 3 * se, (counts.mean(), se)
        # clustered: the count is over-dispersed (var = λ|W| + λ² ∫∫ (g − 1) > λ|W|)
        assert counts.var(ddof=1) > 2 * parents * mu


def test_thomas_mean_count_is_parents_times_mu():
    rng = _rng(2)
    proc = og.Thomas(sigma=4.0, mu=10.0, parents=6)
    counts = np.array([len(proc.sample(PAPER, rng)) for _ in range(2000)])
    se = counts.std(ddof=1) / math.sqrt(len(counts))
    assert abs(counts.mean() - 60.0) < 3 * se, (counts.mean(), se)


@pytest.mark.parametrize("window", [PAPER, HOLED], ids=["paper", "holed"])
def test_both_intensity_conventions_give_identical_patterns(window):
    parents = 6.0
    pairs = [
        (og.MaternCluster(r0=10, mu=10, parents=parents),
         og.MaternCluster(r0=10, mu=10, kappa=parents / window.area)),
        (og.Thomas(sigma=4, mu=10, parents=parents),
         og.Thomas(sigma=4, mu=10, kappa=parents / window.area)),
    ]  # fmt: skip
    for paper_conv, spatstat_conv in pairs:
        assert paper_conv.intensity(window) == spatstat_conv.intensity(window)
        for seed in range(5):
            a = paper_conv.sample(window, np.random.default_rng(seed))
            b = spatstat_conv.sample(window, np.random.default_rng(seed))
            np.testing.assert_array_equal(a, b)
            assert a.info == b.info
            assert a.info["intensity"] == pytest.approx(parents / window.area, rel=1e-15)
            assert a.info["n"] == len(a)


def _check_cluster_k(proc, theory_fn, kappa, seed):
    """Theory inside the envelope of the production sampler (estimated and known intensity)."""
    r = np.linspace(0.0, 20.0, 81)
    theo = theory_fn(r)
    pos = r > 0
    # estimated intensity (spatstat's default): the band must hold the theory on (0, 20]. At
    # the smallest r most patterns have no pair at all (hi = 0) and the band is only one-sided.
    env = S.envelope(proc, PAPER, _rng(3, seed), nsim=99, r=r)
    lo, hi = env["lo"].to_numpy(), env["hi"].to_numpy()
    assert (lo[pos] <= theo[pos]).all(), r[pos][lo[pos] > theo[pos]]
    two_sided = pos & ((hi > 0) | (r >= 0.5))
    assert (theo[two_sided] <= hi[two_sided]).all(), r[two_sided][theo[two_sided] > hi[two_sided]]
    # CSR is clearly rejected (the envelope has power)
    mid = (r >= 1) & (r <= 10)
    assert (env["lo"].to_numpy()[mid] > np.pi * r[mid] ** 2).any()
    # known intensity: the translation estimator is unbiased, so the mean matches the theory
    lam = kappa * proc.mu
    envk = S.envelope(
        proc, PAPER, _rng(4, seed), nsim=99, r=r, intensity=lam, savefuns=True
    )  # fmt: skip
    lo, hi = envk["lo"].to_numpy(), envk["hi"].to_numpy()
    assert ((lo[pos] <= theo[pos]) & (theo[pos] <= hi[pos]) | (hi[pos] == 0)).all()
    sims = envk.attrs["simfuns"]
    at = [int(np.argmin(np.abs(r - x))) for x in (2.5, 5.0, 10.0, 15.0, 20.0)]
    z = [(sims[:, i].mean() - theo[i]) / (sims[:, i].std(ddof=1) / math.sqrt(99)) for i in at]
    assert max(abs(v) for v in z) < 3, z
    return sims, r, at


@pytest.mark.parametrize(("parents", "r0"), [(6, 10.0), (2, 15.0)])
def test_matern_k_matches_theory(parents, r0):
    kappa = parents / AREA
    proc = og.MaternCluster(r0=r0, mu=10.0, parents=parents)
    sims, r, at = _check_cluster_k(
        proc, lambda rr: S.k_matern_cluster(rr, kappa=kappa, r0=r0), kappa, parents
    )
    # the tempting wrong convention (parents per unit area of the *dilated* window) is rejected
    wrong_kappa = parents / PAPER.dilate(r0).area
    wrong = S.k_matern_cluster(r, kappa=wrong_kappa, r0=r0)
    i = at[2]  # r = 10
    z = (sims[:, i].mean() - wrong[i]) / (sims[:, i].std(ddof=1) / math.sqrt(len(sims)))
    assert abs(z) > 4, z


@pytest.mark.parametrize(("parents", "sigma"), [(6, 4.0), (3, 6.0)])
def test_thomas_k_matches_theory(parents, sigma):
    kappa = parents / AREA
    proc = og.Thomas(sigma=sigma, mu=10.0, parents=parents)
    _check_cluster_k(proc, lambda rr: S.k_thomas(rr, kappa=kappa, sigma=sigma), kappa, 10 + parents)


# == Strauss: the law it samples ================================================================
def _binomial_close_pair_law(inside, n: int, d: float, m: int, rng) -> np.ndarray:
    """Distribution of the close-pair count of ``n`` uniform points (``m`` numpy patterns)."""
    pats = np.empty((0, n, 2))
    while len(pats) < m:
        xy = rng.uniform(10, 90, (m, n, 2))
        pats = np.concatenate([pats, xy[inside(xy).all(-1)]])
    pats = pats[:m]
    i, j = np.triu_indices(n, 1)
    diff = pats[:, i, :] - pats[:, j, :]
    s = (np.hypot(diff[..., 0], diff[..., 1]) < d).sum(1)
    return np.bincount(s, minlength=len(i) + 1) / m


@pytest.mark.parametrize("window", [PAPER, HOLED], ids=["paper", "holed"])
def test_strauss_samples_the_strauss_law_for_a_few_points(window):
    """For n = 4 the law of s is known: P_γ(s = k) ∝ γ^k P_binomial(s = k)."""
    n, d, m_mh = 4, 20.0, 3000
    inside = _in_holed_paper if window is HOLED else (lambda xy: np.ones(xy.shape[:-1], bool))
    p_bin = _binomial_close_pair_law(inside, n, d, 1_000_000, _rng(5, window is HOLED))
    k = np.arange(len(p_bin))
    if window is PAPER:  # the Monte Carlo oracle itself: E s = C(4, 2) P(|U − V| < d)
        want = 6 * _square_close_probability(d / 80)
        assert (k * p_bin).sum() == pytest.approx(want, rel=5e-3)
    for gamma in (0.0, 0.25, 0.75):
        w = p_bin * gamma**k
        law = w / w.sum()
        rng = _rng(6, int(100 * gamma), window is HOLED)
        m = 300 if gamma == 0 else m_mh  # the hard core is checked pattern by pattern
        s = np.array([og.Strauss(n, d, gamma).sample(window, rng).info["close_pairs"]
                      for _ in range(m)])  # fmt: skip
        if gamma == 0:
            assert (s == 0).all()
            continue
        mean, se = s.mean(), s.std(ddof=1) / math.sqrt(m_mh)
        assert abs(mean - (k * law).sum()) < 4 * se, (gamma, mean, (k * law).sum(), se)
        p0 = np.mean(s == 0)
        assert abs(p0 - law[0]) < 4 * math.sqrt(law[0] * (1 - law[0]) / m_mh), (p0, law[0])
        # and the binomial law itself is rejected (power)
        assert abs(mean - (k * p_bin).sum()) > 6 * se


@pytest.mark.parametrize(("n", "d"), [(100, 7.0), (50, 9.0)])
def test_mean_close_pairs_increases_with_gamma_and_is_binomial_at_one(n, d):
    gammas = (0.0, 0.25, 0.5, 0.75, 1.0)
    m = 40
    counts = {}
    for g in gammas:
        rng = _rng(7, n, int(100 * g))
        counts[g] = np.array(
            [_quiet_sample(og.Strauss(n, d, g), PAPER, rng).info["close_pairs"] for _ in range(m)]
        )
    for lo, hi in zip(gammas[:-1], gammas[1:], strict=True):
        z = _z(counts[hi][:, None], counts[lo][:, None])[0]
        assert z > 3, (lo, hi, counts[lo].mean(), counts[hi].mean())
    # γ = 1: the binomial pattern, C(n, 2) P(|U − V| < d) in expectation
    want = math.comb(n, 2) * _square_close_probability(d / 80.0)
    # the closed form against a plain numpy Monte Carlo of two uniform points
    uv = _rng(8, n).uniform(10, 90, (2_000_000, 2, 2))
    p_mc = np.mean(np.hypot(*(uv[:, 0] - uv[:, 1]).T) < d)
    assert abs(p_mc - want / math.comb(n, 2)) < 4 * math.sqrt(p_mc * (1 - p_mc) / len(uv))
    rng = _rng(9, n)
    many = np.array([og.Strauss(n, d, 1.0).sample(PAPER, rng).info["close_pairs"]
                     for _ in range(400)])  # fmt: skip
    uni = np.array([S.close_pairs(og.Uniform(n).sample(PAPER, rng), d) for _ in range(400)])
    for sample in (many, uni, counts[1.0]):
        se = sample.std(ddof=1) / math.sqrt(len(sample))
        assert abs(sample.mean() - want) < 3 * se, (sample.mean(), want, se)
    assert abs(_z(many[:, None], uni[:, None])[0]) < 3


# == Strauss: the hard core =====================================================================
@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    st.sampled_from(["paper", "holed"]),
    st.integers(1, 400),
    st.floats(0.01, 0.25),
    st.integers(0, 2**32 - 1),
)
def test_packable_hard_core_is_reached(which, n, fraction, seed):
    window = PAPER if which == "paper" else HOLED
    # packing fraction n π (d/2)² / |W| = fraction
    d = math.sqrt(4 * fraction * window.area / (n * math.pi))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pts = og.Strauss(n, d, 0.0).sample(window, np.random.default_rng(seed))
    assert not [w for w in caught if issubclass(w.category, HardCoreWarning)]
    assert pts.shape == (n, 2)
    assert pts.info["hard_core_reached"] is True
    assert pts.info["close_pairs"] == 0
    assert S.close_pairs(pts, d) == 0
    assert window.contains(pts).all()
    if which == "holed":
        assert _in_holed_paper(np.asarray(pts)).all()


def test_unpackable_hard_core_returns_quickly_with_diagnostics():
    proc = og.Strauss(100, 15.0, 0.0)
    _quiet_sample(proc, PAPER, np.random.default_rng(0))  # compile outside the timing
    t0 = time.perf_counter()
    with pytest.warns(HardCoreWarning, match="hard core was not reached"):
        pts = proc.sample(PAPER, np.random.default_rng(1))
    assert time.perf_counter() - t0 < 10.0
    assert pts.shape == (100, 2) and PAPER.contains(pts).all()
    assert pts.info["hard_core_reached"] is False
    assert pts.info["close_pairs"] > 0
    assert pts.info["close_pairs"] == S.close_pairs(pts, 15.0)
    assert pts.info["proposals"] == proc.default_proposals(PAPER) == 100 * 1000
    t0 = time.perf_counter()
    with pytest.raises(HardCoreError, match="hard core"):
        og.Strauss(100, 15.0, 0.0, strict=True).sample(PAPER, np.random.default_rng(1))
    assert time.perf_counter() - t0 < 10.0
    # strict changes nothing where the hard core is reached
    ok = og.Strauss(50, 5.0, 0.0, strict=True).sample(PAPER, np.random.default_rng(2))
    assert ok.info["hard_core_reached"] and S.close_pairs(ok, 5.0) == 0


def test_residual_close_pairs_are_of_the_order_of_spatstat():
    """docs/specification.md §6 (spatstat 3.0-3, n = 100 in [10, 90]², γ = 0, 1e5 proposals):
    d = 7 → 0, d = 10 → 166, d = 15 → 407 close pairs left."""
    seeds = range(20)
    zero = [
        _quiet_sample(og.Strauss(100, 7.0, 0.0), PAPER, _rng(10, s)).info["close_pairs"] == 0
        for s in seeds
    ]
    assert sum(zero) >= 18, sum(zero)
    for d, spatstat in ((10.0, 166), (15.0, 407)):
        left = []
        for s in seeds:
            pts = _quiet_sample(og.Strauss(100, d, 0.0), PAPER, _rng(11, int(d), s))
            assert pts.info["close_pairs"] == S.close_pairs(pts, d)
            left.append(pts.info["close_pairs"])
        assert 0.75 * spatstat <= np.mean(left) <= 1.25 * spatstat, (d, np.mean(left))


# == Strauss: convergence of the default budgets ================================================
CELLS = [(100, 7.0, 0.0), (100, 7.0, 0.5), (50, 9.0, 0.0), (100, 4.5, 0.2)]
M_CONV = 150


def _pair_stats(proc, window, m, key) -> np.ndarray:
    """Close pairs and L at d/2, d, 1.5 d, 2 d for ``m`` patterns: an ``(m, 8)`` array."""
    d = proc.d
    r = np.array([0.5, 1.0, 1.5, 2.0]) * d
    out = np.empty((m, 8))
    for i in range(m):
        pts = _quiet_sample(proc, window, _rng(*key, i))
        out[i, :4] = [S.close_pairs(pts, rk) for rk in r]
        out[i, 4:] = S.lest(pts, window, r=r)["l"].to_numpy()
    return out


@pytest.mark.parametrize(("n", "d", "gamma"), CELLS, ids=[f"{n}-{d}-{g}" for n, d, g in CELLS])
def test_default_budget_agrees_with_ten_times_more(n, d, gamma):
    default = og.Strauss(n, d, gamma).default_proposals(PAPER)
    assert default == n * (og.processes.STRAUSS_SWEEPS_HARD_CORE if gamma == 0 else
                           og.processes.STRAUSS_SWEEPS)  # fmt: skip
    key = (12, n, int(10 * d), int(100 * gamma))
    base = _pair_stats(og.Strauss(n, d, gamma), PAPER, M_CONV, (*key, 1))
    long = _pair_stats(og.Strauss(n, d, gamma, proposals=10 * default), PAPER, M_CONV, (*key, 10))
    z = _z(base, long)
    assert np.all(np.abs(z) < 4), {"default": base.mean(0), "10x": long.mean(0), "z": z}


def test_convergence_check_detects_a_short_chain():
    """The comparison above has power: one sweep from the start is told apart from 10x."""
    n, d, gamma = 100, 7.0, 0.5
    default = og.Strauss(n, d, gamma).default_proposals(PAPER)
    short = _pair_stats(og.Strauss(n, d, gamma, proposals=n), PAPER, 30, (13, 1))
    long = _pair_stats(og.Strauss(n, d, gamma, proposals=10 * default), PAPER, 30, (13, 2))
    assert np.max(np.abs(_z(short, long))) > 4


# == support: holes and several parts ==========================================================


def _check_inside(win, inside, pts):
    xy = np.asarray(pts)
    assert xy.ndim == 2 and xy.shape[1] == 2 and np.isfinite(xy).all()
    assert win.contains(xy).all()
    assert inside(xy).all()
    # shapely's open-interior test: continuous draws never land on the boundary
    assert shapely.contains_xy(win.geometry, xy[:, 0], xy[:, 1]).all()


@SETTINGS
@given(
    windows(min_side=5.0),
    st.integers(2, 150),
    st.floats(0.05, 1.0),
    st.sampled_from([0.0, 0.3, 0.8]),
    st.sampled_from([None, 0, 500]),
    st.integers(0, 2**32 - 1),
)
def test_strauss_points_are_inside(win_inside, n, dfrac, gamma, proposals, seed):
    win, inside = win_inside
    d = dfrac * math.sqrt(win.area / n)
    pts = _quiet_sample(og.Strauss(n, d, gamma, proposals=proposals), win,
                        np.random.default_rng(seed))  # fmt: skip
    assert pts.shape == (n, 2)
    _check_inside(win, inside, pts)
    assert pts.info["close_pairs"] == S.close_pairs(pts, d)


@SETTINGS
@given(
    windows(min_side=5.0),
    st.floats(0.0, 15.0),
    st.floats(0.02, 0.5),
    st.floats(0.0, 15.0),
    st.integers(0, 2**32 - 1),
)
def test_cluster_points_are_inside(win_inside, parents, scale, mu, seed):
    win, inside = win_inside
    xmin, ymin, xmax, ymax = win.bounds
    size = max(xmax - xmin, ymax - ymin)
    for proc in (
        og.MaternCluster(r0=scale * size, mu=mu, parents=parents),
        og.Thomas(sigma=scale * size / 2, mu=mu, parents=parents),
    ):
        pts = proc.sample(win, np.random.default_rng(seed))
        _check_inside(win, inside, pts)
        assert pts.info["n"] == len(pts) <= pts.info["offspring"]


def test_strauss_cell_lists_respect_a_hole():
    """n > 256 takes the cell-list kernel; the hole (40, 60)² stays empty."""
    pts = og.Strauss(600, 2.0, 0.3).sample(HOLED, np.random.default_rng(3))
    assert pts.shape == (600, 2) and _in_holed_paper(np.asarray(pts)).all()
    assert pts.info["close_pairs"] == S.close_pairs(pts, 2.0)
    hc = og.Strauss(500, 2.5, 0.0).sample(HOLED, np.random.default_rng(4))
    assert _in_holed_paper(np.asarray(hc)).all() and S.close_pairs(hc, 2.5) == 0


# == determinism and the mixing trace ==========================================================
PROCESSES = [
    og.Uniform(40),
    og.Poisson.with_mean(40, PAPER),
    og.Strauss(80, 6.0, 0.0),
    og.Strauss(80, 6.0, 0.4),
    og.Strauss(300, 3.0, 0.4),  # cell lists
    og.MaternCluster(r0=10, mu=10, parents=6),
    og.Thomas(sigma=4, mu=10, parents=6),
]


@pytest.mark.parametrize("proc", PROCESSES, ids=lambda p: repr(p)[:40])
@pytest.mark.parametrize("window", [PAPER, HOLED], ids=["paper", "holed"])
def test_same_seed_same_pattern(proc, window):
    a = proc.sample(window, np.random.default_rng(123))
    np.random.seed(7)  # noqa: NPY002 -- global state must not matter
    b = proc.sample(window, np.random.default_rng(123))
    np.testing.assert_array_equal(a, b)
    assert a.info.keys() == b.info.keys()
    for k in a.info:
        np.testing.assert_array_equal(a.info[k], b.info[k])
    c = proc.sample(window, np.random.default_rng(124))
    assert a.shape != c.shape or not np.array_equal(a, c)
    # the generator is advanced: two draws from one stream differ
    rng = np.random.default_rng(5)
    assert not np.array_equal(proc.sample(window, rng), proc.sample(window, rng))


@pytest.mark.parametrize("gamma", [0.0, 0.3, 0.7])
def test_strauss_trace_is_a_per_sweep_close_pair_count(gamma):
    n, d = 100, 7.0
    pts = og.Strauss(n, d, gamma).sample(PAPER, np.random.default_rng(8))
    info = pts.info
    trace = np.asarray(info["trace"])
    assert info["proposals"] == og.Strauss(n, d, gamma).default_proposals(PAPER)
    assert len(trace) == info["proposals"] // n + 1
    assert trace.dtype.kind == "i" and (trace >= 0).all()
    assert trace[-1] == info["close_pairs"] == S.close_pairs(pts, d)
    assert 0 <= info["accepted"] <= info["proposals"]
    assert info["acceptance"] == pytest.approx(info["accepted"] / info["proposals"])
    if gamma == 0:
        # a hard-core move never creates a close pair: the count only falls
        assert (np.diff(trace) <= 0).all()
        assert info["hard_core_reached"] is True
    else:
        assert "hard_core_reached" not in info
        # at equilibrium the count fluctuates (the chain moves)
        assert len(np.unique(trace[len(trace) // 2 :])) > 5
    thin = _quiet_sample(og.Strauss(n, d, gamma, thin=7, proposals=7000), PAPER,
                         np.random.default_rng(8))  # fmt: skip
    assert len(thin.info["trace"]) == 7000 // 7 + 1
    assert thin.info["trace"][-1] == thin.info["close_pairs"]


def test_strauss_trace_ends_at_the_returned_pattern_for_any_budget():
    """The last trace value is the returned pattern's close-pair count even when the budget is
    not a whole number of sweeps (the issue: "its last value equals close_pairs")."""
    n, d = 100, 7.0
    for proposals in (30_050, 30_099, 150):
        pts = og.Strauss(n, d, 0.5, proposals=proposals).sample(PAPER, np.random.default_rng(1))
        trace = np.asarray(pts.info["trace"])
        assert len(trace) in (proposals // n + 1, proposals // n + 2)
        assert pts.info["close_pairs"] == S.close_pairs(pts, d)
        assert trace[-1] == pts.info["close_pairs"], (proposals, trace[-3:], pts.info)


def test_strauss_info_without_interaction():
    for proc in (og.Strauss(30, 5.0, 1.0), og.Strauss(30, 0.0, 0.0), og.Strauss(1, 5.0, 0.0)):
        pts = proc.sample(PAPER, np.random.default_rng(0))
        assert pts.shape == (proc.n, 2)
        assert pts.info["close_pairs"] == S.close_pairs(pts, proc.d)
    single = og.Strauss(1, 5.0, 0.0).sample(PAPER, np.random.default_rng(0))
    assert single.info["hard_core_reached"] is True


# == bad parameters ============================================================================
@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda: og.Strauss(10, 5.0, -0.1), "gamma"),
        (lambda: og.Strauss(10, 5.0, 1.1), "gamma"),
        (lambda: og.Strauss(10, 5.0, float("nan")), "gamma"),
        (lambda: og.Strauss(10, 5.0, "0.5"), "gamma"),
        (lambda: og.Strauss(10, 5.0, None), "gamma"),
        (lambda: og.Strauss(10, -1.0, 0.5), "d"),
        (lambda: og.Strauss(10, float("inf"), 0.5), "d"),
        (lambda: og.Strauss(-1, 5.0, 0.5), "n"),
        (lambda: og.Strauss(2.5, 5.0, 0.5), "n"),
        (lambda: og.Strauss(True, 5.0, 0.5), "n"),
        (lambda: og.Strauss(10, 5.0, 0.5, proposals=-1), "proposals"),
        (lambda: og.Strauss(10, 5.0, 0.5, proposals=10.5), "proposals"),
        (lambda: og.Strauss(10, 5.0, 0.5, thin=0), "thin"),
        (lambda: og.Strauss(10, 5.0, 0.5, thin=-2), "thin"),
        (lambda: og.MaternCluster(r0=5, mu=10), "exactly one"),
        (lambda: og.MaternCluster(r0=5, mu=10, kappa=0.001, parents=6), "exactly one"),
        (lambda: og.MaternCluster(r0=0, mu=10, parents=6), "r0"),
        (lambda: og.MaternCluster(r0=-3, mu=10, parents=6), "r0"),
        (lambda: og.MaternCluster(r0=float("nan"), mu=10, parents=6), "r0"),
        (lambda: og.MaternCluster(r0=5, mu=-1, parents=6), "mu"),
        (lambda: og.MaternCluster(r0=5, mu=10, parents=-6), "parents"),
        (lambda: og.MaternCluster(r0=5, mu=10, kappa=-0.1), "kappa"),
        (lambda: og.MaternCluster(r0=5, mu=10, kappa=float("inf")), "kappa"),
        (lambda: og.Thomas(sigma=0, mu=10, parents=6), "sigma"),
        (lambda: og.Thomas(sigma=-1, mu=10, parents=6), "sigma"),
        (lambda: og.Thomas(sigma=2, mu=10), "exactly one"),
        (lambda: og.Thomas(sigma=2, mu=10, kappa=0.01, parents=3), "exactly one"),
        (lambda: og.Thomas(sigma=2, mu=float("nan"), parents=3), "mu"),
        (lambda: process_from_name("nope"), "unknown pattern"),
        (lambda: process_from_name("strauss", n=10, d=5, gamma=2), "gamma"),
    ],
)
def test_bad_parameters(make, words):
    with pytest.raises(InvalidParameterError, match=words):
        make()


@pytest.mark.parametrize("rng", [np.random.RandomState(0), 0, None, "seed"])
@pytest.mark.parametrize(
    "proc",
    [og.Strauss(10, 5.0, 0.5), og.Strauss(10, 5.0, 1.0), og.Strauss(0, 5.0, 0.0),
     og.MaternCluster(r0=5, mu=3, parents=4), og.Thomas(sigma=2, mu=3, parents=4)],
    ids=["strauss", "strauss-g1", "strauss-n0", "matern", "thomas"],
)  # fmt: skip
def test_non_generator_rng_rejected(proc, rng):
    with pytest.raises(InvalidParameterError, match="Generator"):
        proc.sample(PAPER, rng)


def test_oversized_requests_are_refused_not_attempted():
    rng = np.random.default_rng(0)
    with pytest.raises(InvalidParameterError, match="proposals"):
        og.Strauss(10, 5.0, 0.5, proposals=2_000_000_000).sample(PAPER, rng)
    with pytest.raises(InvalidParameterError, match="parents"):
        og.MaternCluster(r0=1, mu=1, kappa=1e3).sample(PAPER, rng)
    with pytest.raises(InvalidParameterError, match="maximum"):
        og.Thomas(sigma=1, mu=5e4, parents=100).sample(PAPER, rng)
