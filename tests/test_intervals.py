"""Intervals of what-if means stay inside each quantity's support; differences stay symmetric."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest
from scipy import stats

from oopgis.cli import main
from oopgis.errors import InvalidParameterError
from oopgis.experiment.intervals import (
    BOOTSTRAP_RESAMPLES,
    bootstrap_mean_interval,
    count_mean_interval,
    interval_rng,
    student_mean_interval,
)

pytestmark = pytest.mark.statistical

#: A compare whose Student-t intervals reached below zero: 3 disambiguations in 100 runs gave
#: ``disamb. cost 0.1 [-0.0, 0.3]`` and ``N_dis 0.03 [-0.00, 0.06]``.
RARE = ["compare", "--pattern", "none", "--pattern", "c:uniform n_false=20", "--reps", "100",
        "--seed", "1", "--progress", "none"]  # fmt: skip
NON_NEGATIVE = ("cost", "length", "disambiguation_cost", "n_disambiguations")


def _cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    assert code == 0, err
    return out


def test_compare_intervals_of_rare_disambiguations_stay_at_or_above_zero(capsys):
    first = json.loads(_cli(capsys, *RARE, "--json"))
    rows = {r["placement"]: r for r in first["table"]}
    c = rows["c"]
    assert c["n_disambiguations_mean"] == pytest.approx(0.03)  # the rare case itself
    for row in rows.values():
        for col in NON_NEGATIVE:
            lo, mean, hi = row[f"{col}_lo"], row[f"{col}_mean"], row[f"{col}_hi"]
            assert 0.0 <= lo <= mean <= hi, (row["placement"], col, lo, mean, hi)
    # exact Poisson for the count: 3 events in 100 reached runs, not over-dispersed
    assert c["n_disambiguations_lo"] == pytest.approx(stats.chi2.ppf(0.025, 6) / 200)
    assert c["n_disambiguations_hi"] == pytest.approx(stats.chi2.ppf(0.975, 8) / 200)
    # the paired difference may be negative: its interval stays symmetric
    assert c["diff_cost_hi"] - c["diff_cost_mean"] == pytest.approx(
        c["diff_cost_mean"] - c["diff_cost_lo"]
    )
    # the obstacle-free baseline runs alike every time: no width, not a Poisson bound
    base = rows["none"]
    assert base["n_disambiguations_lo"] == base["n_disambiguations_hi"] == 0.0
    methods = first["intervals"]["methods"]
    assert methods == {
        "reached_share": "wilson",
        "cost": "bootstrap-percentile",
        "length": "bootstrap-percentile",
        "disambiguation_cost": "bootstrap-percentile",
        "n_disambiguations": "poisson-exact-scaled",
        "diff_cost": "student-t",
    }
    assert first["intervals"]["bootstrap_resamples"] == BOOTSTRAP_RESAMPLES
    assert first["intervals"]["bootstrap_seed"] == 1 and first["intervals"]["no_width"] == ["none"]
    assert json.loads(_cli(capsys, *RARE, "--json")) == first  # same seed, same intervals
    text = _cli(capsys, *RARE)
    assert "95% intervals (*)" in text and "-0.0" not in text
    assert f"bootstrap percentile of the mean ({BOOTSTRAP_RESAMPLES} resamples" in text
    assert "N_dis exact Poisson" in text and "paired difference Student t" in text


def test_bootstrap_interval_matches_the_exact_bootstrap_distribution():
    x = np.array([13.0, 11.0, 14.0, 30.0])
    lo, hi = bootstrap_mean_interval(x, rng=interval_rng(7, "alt"))
    # all 4^4 equally likely resamples: the exact bootstrap distribution of the mean
    exact = np.array([x[list(i)].mean() for i in itertools.product(range(4), repeat=4)])
    assert np.quantile(exact, 0.01) <= lo[0] <= np.quantile(exact, 0.05)
    assert np.quantile(exact, 0.95) <= hi[0] <= np.quantile(exact, 0.99)
    again = bootstrap_mean_interval(x, rng=interval_rng(7, "alt"))
    assert (again[0] == lo).all() and (again[1] == hi).all()  # same seed, same interval


def test_bootstrap_interval_columns_constants_and_small_samples():
    rng = np.random.default_rng(0)
    zero_inflated = np.where(rng.random(200) < 0.02, 5.0, 0.0)
    cols = np.column_stack([99.0 + rng.gamma(2.0, 4.0, 200), zero_inflated, np.full(200, 99.0)])
    lo, hi = bootstrap_mean_interval(cols, rng=interval_rng(0, "p"))
    assert (lo >= cols.min(axis=0)).all() and (hi <= cols.max(axis=0)).all()
    assert lo[1] >= 0.0 and lo[2] == hi[2] == 99.0  # a constant column has no width
    lo1, hi1 = bootstrap_mean_interval(np.array([3.0]), rng=interval_rng(0))
    assert math.isnan(lo1[0]) and math.isnan(hi1[0])  # no interval from one value
    # blocks of resamples give the interval of one vectorised draw, whatever the size
    big = rng.gamma(2.0, 4.0, 3000)
    blo, bhi = bootstrap_mean_interval(big, rng=interval_rng(1), resamples=500)
    other = bootstrap_mean_interval(big, rng=interval_rng(2), resamples=500)
    assert other[0][0] != blo[0] and other[1][0] != bhi[0]  # another seed, other resamples
    se = big.std(ddof=1) / math.sqrt(len(big))
    assert blo[0] == pytest.approx(big.mean() - 1.96 * se, abs=0.3 * se)
    assert bhi[0] == pytest.approx(big.mean() + 1.96 * se, abs=0.3 * se)
    with pytest.raises(InvalidParameterError, match="level"):
        bootstrap_mean_interval(big, rng=interval_rng(1), level=1.5)
    with pytest.raises(InvalidParameterError, match="resamples"):
        bootstrap_mean_interval(big, rng=interval_rng(1), resamples=0)
    with pytest.raises(InvalidParameterError, match="seed"):
        interval_rng(-1)


def test_count_interval_is_garwood_scaled_by_over_dispersion():
    # Garwood's exact interval (chi-square form) when the counts are not over-dispersed
    x = np.array([0, 1, 0, 1, 0, 0, 1, 0, 0, 0])
    lo, hi = count_mean_interval(x)
    assert lo == pytest.approx(stats.chi2.ppf(0.025, 2 * 3) / (2 * 10))
    assert hi == pytest.approx(stats.chi2.ppf(0.975, 2 * 3 + 2) / (2 * 10))
    # no count at all: 0 and the exact upper bound -log(0.025) / n
    lo, hi = count_mean_interval(np.zeros(100))
    assert lo == 0.0 and hi == pytest.approx(-math.log(0.025) / 100)
    # over-dispersed: phi = var / mean scales the effective number of events
    y = np.array([0, 0, 0, 6, 0, 0, 3, 0, 0, 0, 0, 9], dtype=float)
    phi = y.var(ddof=1) / y.mean()
    assert phi > 1
    lo, hi = count_mean_interval(y)
    s, n = y.sum(), len(y)
    assert lo == pytest.approx(phi * stats.chi2.ppf(0.025, 2 * s / phi) / (2 * n))
    assert hi == pytest.approx(phi * stats.chi2.ppf(0.975, 2 * s / phi + 2) / (2 * n))
    assert lo > 0 and math.isnan(count_mean_interval(np.array([2]))[0])
    with pytest.raises(InvalidParameterError, match="non-negative"):
        count_mean_interval(np.array([1.0, -1.0]))


def test_count_interval_covers_rare_counts():
    """1 % of runs disambiguate once: the t interval covers about 64 % of the time at n = 100."""
    rng = np.random.default_rng(11)
    sims = rng.random((600, 100)) < 0.01
    cover = [lo <= 0.01 <= hi for lo, hi in (count_mean_interval(s) for s in sims)]
    assert np.mean(cover) >= 0.95
    t_cover = [lo <= 0.01 <= hi for _, lo, hi in (student_mean_interval(s) for s in sims)]
    assert np.mean(t_cover) < 0.8  # why counts do not get the t interval


def test_student_interval_of_a_difference_is_symmetric_and_may_be_negative():
    d = np.array([3.0, -1.0, -1.0])
    m, lo, hi = student_mean_interval(d)
    ref = stats.t.interval(0.95, 2, loc=d.mean(), scale=stats.sem(d))
    assert (lo, hi) == pytest.approx(ref) and lo < 0 < hi and m == pytest.approx(1 / 3)
    assert all(math.isnan(v) for v in student_mean_interval(np.array([])))
