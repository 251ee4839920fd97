"""Obstacle fields, sensor marks and compositions.

Oracles: closed-form Beta moments and scipy.stats KS tests (fixed seeds), exact counts, and
hand-written validation expectations.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

import oopgis as og
from oopgis.errors import InvalidParameterError, ObstacleError

WIN = og.Window.rectangle(10, 10, 90, 90)


def _field(**kw):
    base = {
        "centers": [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]],
        "radius": 1.0,
        "truth": [True, False, True],
        "p": [0.9, 0.1, 0.5],
        "cost": 5.0,
    }
    base.update(kw)
    return og.ObstacleField(**base)


# -- ObstacleField --------------------------------------------------------------------------------
def test_field_broadcasts_scalars():
    f = _field()
    assert len(f) == 3
    assert f.radius.tolist() == [1.0, 1.0, 1.0]
    assert f.cost.tolist() == [5.0, 5.0, 5.0]
    assert f.truth.dtype == bool and f.truth.tolist() == [True, False, True]
    assert f.n_true == 2 and f.n_false == 1
    assert f.marks is f.p
    g = _field(truth=False, p=0.25)
    assert g.truth.tolist() == [False] * 3 and g.p.tolist() == [0.25] * 3


def test_field_keeps_per_obstacle_values():
    f = _field(radius=[1.0, 2.0, 3.5], cost=[0.0, 1.5, 7.0], truth=[1, 0, 0])
    assert f.radius.tolist() == [1.0, 2.0, 3.5]
    assert f.cost.tolist() == [0.0, 1.5, 7.0]
    assert f.truth.tolist() == [True, False, False]


def test_field_copies_and_freezes_its_arrays():
    r = np.array([1.0, 2.0, 3.0])
    f = _field(radius=r)
    r[0] = 99.0
    assert f.radius[0] == 1.0
    for name in ("centers", "radius", "truth", "p", "cost"):
        with pytest.raises(ValueError):
            getattr(f, name)[0] = 0


def test_empty_field():
    f = og.ObstacleField.empty()
    assert len(f) == 0 and f.centers.shape == (0, 2)
    assert f.n_true == 0 and f.n_false == 0
    g = og.ObstacleField(np.zeros((0, 2)), 1.0, True, 0.5, 5.0)  # scalars broadcast to 0
    assert len(g) == 0 and g.radius.shape == (0,)


def test_field_frame_and_disks():
    f = _field(radius=[1.0, 2.0, 0.5])
    df = f.to_frame()
    assert df["id"].tolist() == [0, 1, 2]
    assert df["truth"].tolist() == [True, False, True]
    disks = f.disks(quad_segs=64)
    np.testing.assert_allclose([d.area for d in disks], np.pi * f.radius**2, rtol=1e-3)


@pytest.mark.parametrize(
    "kw, words",
    [
        ({"radius": -1.0}, "radius"),
        ({"radius": 0.0}, "radius"),
        ({"radius": [1.0, np.nan, 1.0]}, "radius"),
        ({"radius": np.inf}, "radius"),
        ({"p": [0.5, 1.5, 0.5]}, r"\[0, 1\]"),
        ({"p": -0.01}, r"\[0, 1\]"),
        ({"p": [0.5, np.nan, 0.5]}, r"\[0, 1\]"),
        ({"cost": -1.0}, "cost"),
        ({"cost": [1.0, np.inf, 1.0]}, "cost"),
        ({"radius": [1.0, 2.0]}, "radius has 2 values for 3"),
        ({"p": [0.5] * 4}, "p has 4 values for 3"),
        ({"cost": [1.0]}, "cost has 1 values for 3"),
        ({"truth": [True, False]}, "truth has 2 values"),
        ({"truth": [0, 1, 2]}, "truth must be boolean"),
        ({"truth": [0.5, 0, 1]}, "truth must be boolean"),
        ({"centers": [[0.0, np.nan], [1.0, 1.0], [2.0, 2.0]]}, "finite"),
        ({"centers": [[0.0, np.inf], [1.0, 1.0], [2.0, 2.0]]}, "finite"),
        ({"centers": [[0.0, 1.0, 2.0]] * 3}, r"shape \(k, 2\)"),
        ({"centers": [1.0, 2.0, 3.0]}, r"shape \(k, 2\)"),
    ],
)
def test_field_validation(kw, words):
    with pytest.raises(ObstacleError, match=words):
        _field(**kw)


def test_field_accepts_p_bounds_and_zero_cost():
    f = _field(p=[0.0, 1.0, 0.5], cost=0.0)
    assert f.p.tolist() == [0.0, 1.0, 0.5]
    assert f.cost.tolist() == [0.0, 0.0, 0.0]


# -- sensor ---------------------------------------------------------------------------------------
def _beta_se(a: float, b: float, n: int) -> float:
    var = a * b / ((a + b) ** 2 * (a + b + 1))
    return math.sqrt(var / n)


@pytest.mark.statistical
def test_sensor_marks_follow_the_paper_betas():
    n = 4000
    f = og.sample_field(
        WIN, og.Composition.independent(n, n), np.random.default_rng(11), radius=4.5, cost=5.0
    )
    p_true, p_false = f.p[f.truth], f.p[~f.truth]
    assert len(p_true) == len(p_false) == n
    assert abs(p_true.mean() - 0.75) < 3 * _beta_se(6, 2, n)
    assert abs(p_false.mean() - 0.25) < 3 * _beta_se(2, 6, n)
    assert stats.kstest(p_true, stats.beta(6, 2).cdf).pvalue > 1e-3
    assert stats.kstest(p_false, stats.beta(2, 6).cdf).pvalue > 1e-3
    # the KS test has power: the true marks are not Beta(2, 6)
    assert stats.kstest(p_true, stats.beta(2, 6).cdf).pvalue < 1e-6
    assert ((f.p > 0) & (f.p < 1)).all()


@pytest.mark.statistical
def test_custom_sensor_betas():
    sensor = og.SensorModel(true_beta=(3, 3), false_beta=(1, 9))
    truth = np.array([True] * 3000 + [False] * 3000)
    p = sensor.sample(truth, np.random.default_rng(12))
    assert abs(p[truth].mean() - 0.5) < 3 * _beta_se(3, 3, 3000)
    assert abs(p[~truth].mean() - 0.1) < 3 * _beta_se(1, 9, 3000)
    assert stats.kstest(p[truth], stats.beta(3, 3).cdf).pvalue > 1e-3
    assert stats.kstest(p[~truth], stats.beta(1, 9).cdf).pvalue > 1e-3
    assert sensor.sample(np.zeros(0, bool), np.random.default_rng(0)).shape == (0,)


def test_sensor_defaults_and_coercion():
    s = og.SensorModel()
    assert s.true_beta == (6.0, 2.0) and s.false_beta == (2.0, 6.0)
    s = og.SensorModel(true_beta=[5, np.float32(2)])
    assert s.true_beta == (5.0, 2.0)


@pytest.mark.parametrize(
    "pair",
    [(1,), (1, 2, 3), ("a", 1), None, 5, "ab", (0, 1), (1, 0), (-1, 2), (np.nan, 1), (np.inf, 1)],
)
@pytest.mark.parametrize("which", ["true_beta", "false_beta"])
def test_sensor_rejects_malformed_pairs(which, pair):
    with pytest.raises(InvalidParameterError, match=which):
        og.SensorModel(**{which: pair})


# -- compositions ---------------------------------------------------------------------------------
def test_false_only_and_true_only():
    rng = np.random.default_rng(13)
    f = og.sample_field(WIN, og.Composition.false_only(25), rng)
    assert len(f) == 25 and f.n_true == 0
    t = og.sample_field(WIN, og.Composition.true_only(og.Uniform(17)), rng)
    assert len(t) == 17 and t.n_false == 0
    for fld in (f, t):
        assert WIN.contains(fld.centers).all()
        assert (fld.radius == 4.5).all() and (fld.cost == 5.0).all()
        assert fld.crs == WIN.crs


@pytest.mark.parametrize("n_t, n_f", [(0, 0), (0, 7), (7, 0), (30, 70), (1, 1)])
def test_mixed_independent_exact_counts_true_first(n_t, n_f):
    f = og.sample_field(WIN, og.Composition.independent(n_t, n_f), np.random.default_rng(14))
    assert (f.n_true, f.n_false) == (n_t, n_f)
    assert f.truth.tolist() == [True] * n_t + [False] * n_f  # ids list the true disks first


def test_mixed_single_exact_true_count():
    comp = og.Composition.mixed_single(og.Uniform(40), n_true=13)
    counts = set()
    first_true = set()
    for seed in range(20):
        f = og.sample_field(WIN, comp, np.random.default_rng(seed))
        assert len(f) == 40
        counts.add(f.n_true)
        first_true.add(int(np.flatnonzero(f.truth)[0]))
    assert counts == {13}
    assert len(first_true) > 1  # the true subset is random, not the first 13 ids


@pytest.mark.statistical
def test_mixed_single_true_subset_is_uniform():
    """Each point is true with probability n_true / n (binomial 4-SE check per id)."""
    comp = og.Composition.mixed_single(10, n_true=3)
    reps = 1500
    hits = np.zeros(10)
    rng = np.random.default_rng(15)
    for _ in range(reps):
        hits += og.sample_field(WIN, comp, rng).truth
    se = math.sqrt(0.3 * 0.7 / reps)
    assert np.all(np.abs(hits / reps - 0.3) < 4 * se)


@pytest.mark.parametrize(
    "n, fraction, expected",
    [(10, 0.33, 3), (10, 0.37, 4), (10, 0.0, 0), (10, 1.0, 10), (7, 0.5, 4), (40, 0.5, 20)],
)
def test_mixed_single_true_fraction_rounds_to_nearest(n, fraction, expected):
    # 7 · 0.5 = 3.5 lies halfway: Python's round() gives 4 (even); the others are unambiguous
    comp = og.Composition.mixed_single(og.Uniform(n), true_fraction=fraction)
    f = og.sample_field(WIN, comp, np.random.default_rng(16))
    assert (len(f), f.n_true) == (n, expected)


@pytest.mark.statistical
def test_mixed_single_true_fraction_with_random_counts():
    comp = og.Composition.mixed_single(og.Poisson.with_mean(30, WIN), true_fraction=0.25)
    for seed in range(10):
        f = og.sample_field(WIN, comp, np.random.default_rng(seed))
        assert f.n_true == int(np.floor(0.25 * len(f) + 0.5))  # documented: half up


def test_mixed_single_n_true_larger_than_pattern():
    comp = og.Composition.mixed_single(5, n_true=6)
    with pytest.raises(InvalidParameterError, match="n_true = 6 exceeds the 5 points"):
        og.sample_field(WIN, comp, np.random.default_rng(0))
    # the whole pattern may be true
    f = og.sample_field(WIN, og.Composition.mixed_single(5, n_true=5), np.random.default_rng(0))
    assert f.n_true == 5


@pytest.mark.parametrize(
    "kw, words",
    [
        ({}, "exactly one"),
        ({"n_true": 1, "true_fraction": 0.5}, "exactly one"),
        ({"n_true": -1}, "n_true"),
        ({"n_true": 2.5}, "n_true"),
        ({"true_fraction": 1.5}, "true_fraction"),
        ({"true_fraction": -0.1}, "true_fraction"),
        ({"true_fraction": np.nan}, "true_fraction"),
    ],
)
def test_mixed_single_rejects_bad_arguments(kw, words):
    with pytest.raises(InvalidParameterError, match=words):
        og.Composition.mixed_single(10, **kw)


@pytest.mark.parametrize("process", [-1, 2.5, True, "10", None])
def test_compositions_reject_bad_processes(process):
    with pytest.raises(InvalidParameterError):
        og.Composition.false_only(process)
    with pytest.raises(InvalidParameterError):
        og.Composition.independent(process, 3)


def test_sample_field_per_obstacle_radius_and_cost():
    radius = np.linspace(1, 5, 12)
    cost = np.arange(12.0)
    f = og.sample_field(
        WIN, og.Composition.independent(4, 8), np.random.default_rng(17), radius=radius, cost=cost
    )
    np.testing.assert_array_equal(f.radius, radius)
    np.testing.assert_array_equal(f.cost, cost)
    with pytest.raises(ObstacleError, match="radius has 3 values for 12"):
        og.sample_field(
            WIN, og.Composition.independent(4, 8), np.random.default_rng(17), radius=[1, 2, 3]
        )


def test_sample_field_custom_sensor_and_rng_check():
    sensor = og.SensorModel(true_beta=(50, 1), false_beta=(1, 50))
    f = og.sample_field(
        WIN, og.Composition.independent(200, 200), np.random.default_rng(18), sensor=sensor
    )
    assert f.p[f.truth].mean() > 0.95 and f.p[~f.truth].mean() < 0.05
    with pytest.raises(InvalidParameterError, match="Generator"):
        og.sample_field(WIN, og.Composition.independent(2, 2), np.random.RandomState(0))
    with pytest.raises(InvalidParameterError, match="Generator"):
        og.sample_field(WIN, og.Composition.independent(2, 2), 42)


def test_sample_field_draw_order_is_centres_then_marks():
    """Documented draw order: centres (true pattern, then false), then one Beta per id."""
    seed = 19
    f = og.sample_field(WIN, og.Composition.independent(3, 4), np.random.default_rng(seed))
    rng = np.random.default_rng(seed)
    t = og.Uniform(3).sample(WIN, rng)
    fa = og.Uniform(4).sample(WIN, rng)
    truth = np.array([True] * 3 + [False] * 4)
    p = og.SensorModel().sample(truth, rng)
    np.testing.assert_array_equal(f.centers, np.vstack([t, fa]))
    np.testing.assert_array_equal(f.p, p)


def test_mixed_single_rejects_nan_n_true():
    with pytest.raises(InvalidParameterError):
        og.Composition.mixed_single(10, n_true=float("nan"))


def test_mixed_is_a_deprecated_name_of_independent():
    """``Composition.mixed`` read as the paper's mixed case; it warns and builds independent."""
    with pytest.warns(DeprecationWarning, match="Composition.independent"):
        old = og.Composition.mixed(3, 4)
    assert old == og.Composition.independent(3, 4)
    assert old.mode == "independent"
