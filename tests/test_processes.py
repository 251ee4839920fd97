"""Point processes: exact counts, support (holes respected), uniformity, Poisson counts, errors.

Oracles: point-in-shape tests written here with numpy inequalities (not shapely), closed-form
means/variances, and scipy.stats goodness-of-fit tests with fixed seeds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats
from strategies import windows

import oopgis as og
from oopgis.errors import InvalidParameterError

SETTINGS = settings(max_examples=30, deadline=None, derandomize=True)


@SETTINGS
@given(windows(), st.integers(0, 300), st.integers(0, 2**32 - 1))
def test_uniform_gives_exactly_n_points_inside(win_inside, n, seed):
    win, inside = win_inside
    pts = og.Uniform(n).sample(win, np.random.default_rng(seed))
    assert pts.shape == (n, 2)
    assert pts.dtype == np.float64
    assert np.isfinite(pts).all()
    assert inside(np.asarray(pts)).all()
    assert win.contains(pts).all()
    assert pts.info["n"] == n


@SETTINGS
@given(windows(), st.floats(0.0, 200.0), st.integers(0, 2**32 - 1))
def test_poisson_points_are_inside(win_inside, mean, seed):
    win, inside = win_inside
    pts = og.Poisson.with_mean(mean, win).sample(win, np.random.default_rng(seed))
    assert pts.ndim == 2 and pts.shape[1] == 2
    assert inside(np.asarray(pts)).all()
    assert pts.info["n"] == len(pts)
    assert pts.info["mean"] == pytest.approx(mean, rel=1e-9, abs=1e-12)


def test_hole_receives_no_points_and_parts_get_area_shares():
    # 10 x 10 square with a 6 x 6 hole: the frame has area 64
    outer = shapely.box(0, 0, 10, 10)
    hole = shapely.box(2, 2, 8, 8)
    win = og.Window.from_geometry(shapely.Polygon(outer.exterior.coords, [hole.exterior.coords]))
    pts = og.Uniform(20_000).sample(win, np.random.default_rng(1))
    x, y = pts[:, 0], pts[:, 1]
    assert not ((x > 2) & (x < 8) & (y > 2) & (y < 8)).any()
    # the bottom strip [0,10]x[0,2] holds 20/64 of the area: binomial 3-SE check
    share = 20 / 64
    got = np.mean(y < 2)
    se = math.sqrt(share * (1 - share) / len(pts))
    assert abs(got - share) < 3 * se


def test_multipolygon_parts_get_area_shares():
    a, b = shapely.box(0, 0, 1, 1), shapely.box(10, 0, 13, 1)  # areas 1 and 3
    win = og.Window.from_geometry(shapely.MultiPolygon([a, b]))
    n = 10_000
    pts = og.Uniform(n).sample(win, np.random.default_rng(2))
    got = np.mean(pts[:, 0] < 5)
    se = math.sqrt(0.25 * 0.75 / n)
    assert abs(got - 0.25) < 3 * se


@pytest.mark.statistical
def test_uniform_is_uniform_on_a_rectangle():
    win = og.Window.rectangle(10, 10, 90, 50)
    n = 20_000
    pts = og.Uniform(n).sample(win, np.random.default_rng(3))
    # marginal KS tests
    assert stats.kstest(pts[:, 0], stats.uniform(10, 80).cdf).pvalue > 1e-3
    assert stats.kstest(pts[:, 1], stats.uniform(10, 40).cdf).pvalue > 1e-3
    # joint chi-square on an 8 x 5 grid of equal cells
    counts, _, _ = np.histogram2d(pts[:, 0], pts[:, 1], bins=[8, 5], range=[[10, 90], [10, 50]])
    assert counts.sum() == n
    assert stats.chisquare(counts.ravel()).pvalue > 1e-3
    # and independence of x and y
    assert abs(stats.pearsonr(pts[:, 0], pts[:, 1]).statistic) < 4 / math.sqrt(n)


@pytest.mark.statistical
def test_uniform_rejects_points_from_a_skewed_sampler():
    """The chi-square check above has power: a pattern crowded to one side fails it."""
    rng = np.random.default_rng(4)
    xy = np.column_stack([10 + 80 * rng.beta(1.2, 1.0, 20_000), rng.uniform(10, 50, 20_000)])
    counts, _, _ = np.histogram2d(xy[:, 0], xy[:, 1], bins=[8, 5], range=[[10, 90], [10, 50]])
    assert stats.chisquare(counts.ravel()).pvalue < 1e-3


@pytest.mark.statistical
def test_poisson_counts():
    win = og.Window.rectangle(10, 10, 90, 90)
    proc = og.Poisson(30 / 6400)
    rng = np.random.default_rng(5)
    draws = 2000
    counts = np.array([len(proc.sample(win, rng)) for _ in range(draws)])
    mean = proc.intensity * win.area
    assert mean == pytest.approx(30.0, rel=1e-12)
    se = math.sqrt(mean / draws)
    assert abs(counts.mean() - mean) < 3 * se
    # Poisson dispersion: variance ≈ mean (SE of the sample variance ≈ sqrt(2/draws)·mean)
    assert abs(counts.var(ddof=1) - mean) < 4 * math.sqrt(2 / draws) * mean + mean / draws
    # and the count distribution itself
    hist = np.bincount(counts, minlength=80)[:80]
    expected = stats.poisson(mean).pmf(np.arange(80)) * draws
    keep = expected > 5
    obs = np.append(hist[keep], draws - hist[keep].sum())
    exp = np.append(expected[keep], draws - expected[keep].sum())
    assert stats.chisquare(obs, exp).pvalue > 1e-3


@pytest.mark.statistical
def test_poisson_with_mean():
    win = og.Window.annulus((0, 0), 1, 3)
    proc = og.Poisson.with_mean(12.0, win)
    assert proc.intensity == pytest.approx(12.0 / win.area, rel=1e-15)
    assert og.Poisson.with_mean(0.0, win).intensity == 0.0
    assert len(og.Poisson(0.0).sample(win, np.random.default_rng(0))) == 0
    with pytest.raises(InvalidParameterError, match="expected count"):
        og.Poisson.with_mean(-1.0, win)
    with pytest.raises(InvalidParameterError, match="expected count"):
        og.Poisson.with_mean(np.inf, win)


def test_zero_points():
    win = og.Window.rectangle(0, 0, 1, 1)
    pts = og.Uniform(0).sample(win, np.random.default_rng(0))
    assert pts.shape == (0, 2)


def test_uniform_uses_only_the_given_rng():
    win = og.Window.rectangle(0, 0, 5, 5)
    a = og.Uniform(50).sample(win, np.random.default_rng(9))
    np.random.seed(0)  # noqa: NPY002 -- global state must not matter
    b = og.Uniform(50).sample(win, np.random.default_rng(9))
    np.testing.assert_array_equal(a, b)
    c = og.Uniform(50).sample(win, np.random.default_rng(10))
    assert not np.array_equal(a, c)


# -- bad input ------------------------------------------------------------------------------------
@pytest.mark.parametrize("n", [-1, 2.5, "3", 1_000_001, 10**9, True])
def test_uniform_rejects_bad_counts(n):
    with pytest.raises(InvalidParameterError, match="n"):
        og.Uniform(n)


def test_uniform_accepts_integral_values():
    assert og.Uniform(3.0).n == 3
    assert og.Uniform(np.int64(4)).n == 4
    assert og.Uniform(1_000_000).n == 1_000_000


@pytest.mark.parametrize("intensity", [-1.0, np.inf, np.nan])
def test_poisson_rejects_bad_intensity(intensity):
    with pytest.raises(InvalidParameterError, match="intensity"):
        og.Poisson(intensity)


def test_poisson_rejects_huge_expected_count():
    win = og.Window.rectangle(0, 0, 100, 100)
    with pytest.raises(InvalidParameterError, match="exceeds"):
        og.Poisson(1e3).sample(win, np.random.default_rng(0))


@pytest.mark.parametrize("rng", [np.random.RandomState(0), 0, None, "seed"])
def test_non_generator_rng_rejected(rng):
    win = og.Window.rectangle(0, 0, 1, 1)
    for proc in (og.Uniform(3), og.Uniform(0), og.Poisson(1.0)):
        with pytest.raises(InvalidParameterError, match="Generator"):
            proc.sample(win, rng)


@pytest.mark.parametrize("n", [float("nan"), float("inf"), None])
def test_uniform_rejects_non_numbers(n):
    with pytest.raises(InvalidParameterError):
        og.Uniform(n)
