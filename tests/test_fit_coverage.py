"""The bootstrap intervals of the fits: their constructions by hand, the documented choice per
parameter, and their coverage at a small count (the full table: scripts/fit_coverage.py)."""

from __future__ import annotations

import importlib.util
import math
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import norm

from oopgis.errors import InvalidParameterError
from oopgis.processes import MaternCluster, Strauss
from oopgis.processes import fit as F
from oopgis.window import Window

W = Window.rectangle(10, 10, 90, 90)
SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "fit_coverage.py"

#: The constructions the docs state (fit.py's INTERVALS comment, README "oopgis fit").
DOCUMENTED = {
    "strauss_r": "percentile",
    "strauss_r_hard_core": "inversion",
    "strauss_gamma": "percentile",
    "cluster_kappa": "basic-log",
    "cluster_scale": "percentile",
    "cluster_mu": "basic-log",
}


def _script():
    spec = importlib.util.spec_from_file_location("fit_coverage", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["fit_coverage"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_constructions_by_hand():
    v = np.array([1.0, 2.0, 2.5, 3.0, 4.0, 8.0, 9.5, 10.0, 12.0, 20.0])

    # np.quantile's default (linear) at 2.5 % and 97.5 % of 10 sorted values
    def q(p):
        h = (len(v) - 1) * p
        lo = math.floor(h)
        return v[lo] + (h - lo) * (v[lo + 1] - v[lo])

    qa, qb = q(0.025), q(0.975)
    assert F.bootstrap_interval(5.0, v, method="percentile") == pytest.approx((qa, qb))
    assert F.bootstrap_interval(5.0, v, method="basic") == pytest.approx((10 - qb, 10 - qa))
    lv = np.sort(np.log(v))
    ha, hb = 9 * 0.025, 9 * 0.975
    la = lv[0] + ha * (lv[1] - lv[0])
    lb = lv[8] + (hb - 8) * (lv[9] - lv[8])
    assert F.bootstrap_interval(5.0, v, method="basic-log") == pytest.approx(
        (25 * math.exp(-lb), 25 * math.exp(-la))
    )
    # bc: 4 of 10 below 3.5 -> z0 = Φ⁻¹(0.4); the percentile levels move down
    z0, z = norm.ppf(0.4), norm.ppf(0.975)
    lo, hi = np.quantile(v, [norm.cdf(2 * z0 - z), norm.cdf(2 * z0 + z)])
    assert F.bootstrap_interval(3.5, v, method="bc") == pytest.approx((lo, hi))
    # ties count half: 3 below 3.0 and 1 at it -> share 0.35
    z0 = norm.ppf(0.35)
    lo, hi = np.quantile(v, [norm.cdf(2 * z0 - z), norm.cdf(2 * z0 + z)])
    assert F.bootstrap_interval(3.0, v, method="bc") == pytest.approx((lo, hi))
    # an estimate at the replicates' median: bc is the percentile interval
    assert F.bootstrap_interval(np.median(v) + 1e-9, v, method="bc") == pytest.approx(
        F.bootstrap_interval(5.0, v, method="percentile"), rel=1e-6
    )
    # a hard core (γ̂ = 0): [0, Q(1 − a)]; a replicate at 0 opens the upper end
    assert F.bootstrap_interval(0.0, np.zeros(9), method="basic-log") == (0.0, 0.0)
    assert F.bootstrap_interval(0.5, np.r_[np.zeros(3), v], method="basic-log")[1] == math.inf
    with pytest.raises(InvalidParameterError, match="unknown interval method"):
        F.bootstrap_interval(1.0, v, method="studentised")
    with pytest.raises(InvalidParameterError, match="at least 2 replicates"):
        F.bootstrap_interval(1.0, [1.0, np.nan], method="basic")
    with pytest.raises(InvalidParameterError, match="non-negative"):
        F.bootstrap_interval(1.0, [-1.0, 2.0], method="basic-log")


def test_the_fits_use_the_documented_constructions():
    assert F.INTERVALS == DOCUMENTED
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hard = np.asarray(Strauss(100, 7.0, 0.0).sample(W, np.random.default_rng(40)))
        soft = np.asarray(Strauss(100, 7.0, 0.5).sample(W, np.random.default_rng(41)))
    clus = np.asarray(MaternCluster(r0=5.0, mu=100 / 6, parents=6).sample(W,
                      np.random.default_rng(42)))  # fmt: skip
    h = F.fit_strauss(hard, W, nboot=19, rng=np.random.default_rng(1))
    assert h.fit.hard_core
    assert h.to_dict()["intervals"] == {"r": "inversion", "gamma": "percentile"}
    lo, hi = h.r_ci
    assert hi == pytest.approx(h.fit.r, rel=1e-8) and 5.0 < lo < hi  # r <= r̂ always
    s = F.fit_strauss(soft, W, nboot=9, rng=np.random.default_rng(2))
    assert not s.fit.hard_core and s.to_dict()["intervals"]["r"] == "percentile"
    assert s.r_ci == pytest.approx(np.quantile(s.boot["r"], [0.025, 0.975]))
    assert s.gamma_boot_ci == pytest.approx(np.quantile(s.boot["gamma"], [0.025, 0.975]))
    c = F.fit_cluster(clus, W, nboot=9, rng=np.random.default_rng(3))
    assert c.kappa_ci == pytest.approx(
        F.bootstrap_interval(c.kappa, c.boot["kappa"], method="basic-log")
    )
    assert c.parents_ci == pytest.approx(np.array(c.kappa_ci) * W.area)
    assert c.scale_ci == pytest.approx(np.quantile(c.boot["scale"], [0.025, 0.975]))
    assert c.mu_ci == pytest.approx(F.bootstrap_interval(c.mu, c.boot["mu"], method="basic-log"))
    assert c.to_dict()["intervals"] == {"kappa": "basic-log", "scale": "percentile",
                                        "mu": "basic-log"}  # fmt: skip
    assert "boot" not in c.to_dict()


def test_hard_core_interval_inverts_the_monte_carlo_test():
    """The test, recomputed with the same streams, rejects the lower end and keeps r̂."""
    from scipy.spatial import cKDTree

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        xy = np.asarray(Strauss(60, 6.0, 0.0).sample(W, np.random.default_rng(7)))
    rbord = 8.0
    lo, hi = F.hard_core_interval(xy, W, rbord=rbord, nsim=19, rng=np.random.default_rng(3))
    kept = [i for i, (x, y) in enumerate(xy) if min(x - 10, 90 - x, y - 10, 90 - y) >= rbord]
    t_obs = min(cKDTree(xy).query(xy[kept], k=2)[0][:, 1])
    assert hi == t_obs and 0 < lo < hi
    seeds = np.random.default_rng(3).integers(0, 2**63 - 1, size=19)  # the same streams

    def p_value(r):
        hits = 0
        for seed in seeds:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                sim = np.asarray(Strauss(60, r, 0.0).sample(W, np.random.default_rng(int(seed))))
            k = [i for i, (x, y) in enumerate(sim) if min(x - 10, 90 - x, y - 10, 90 - y) >= rbord]
            hits += min(cKDTree(sim).query(sim[k], k=2)[0][:, 1]) >= t_obs
        return (1 + hits) / 20

    # the lower end is a rejected radius (just below the smallest kept); r̂ itself is kept
    assert p_value(lo) <= 0.05 and p_value(hi) > 0.05
    assert p_value(0.5 * (lo + hi)) > 0.05 or p_value(0.75 * lo + 0.25 * hi) > 0.05
    with pytest.raises(InvalidParameterError, match="no point lies 50 or more inside"):
        F.hard_core_interval(xy, W, rbord=50.0, rng=np.random.default_rng(0))


def test_hard_core_radius_coverage_at_a_small_count():
    """Strauss(100, 7, 0): r̂ >= 7 always, so a percentile interval (above r̂) misses 7."""
    # 39 replicates per fit, as the Matérn test below: the inversion is a Monte Carlo test,
    # exact at any number of simulations (fewer coarsen its p-values, not its level), and the
    # coverage is counted over the same 40 patterns (99 replicates took over twice as long)
    row = _script().run_setting("strauss(100, 7, 0)", sims=40, boot=39, seed=5)
    r = row["parameters"]["r"]
    assert r["method"] == {"inversion": 40} or set(r["method"]) <= {"inversion", "percentile"}
    # nominal 0.95 over 40 patterns: 8 misses or more have probability 0.1 %. This seed draws
    # 5 (the basic interval misses 8; with 99 replicates the seed drew 6 and 6). Over 200
    # patterns of another seed the interval covers 99 % (results/fit-coverage.json)
    assert r["coverage"] >= 0.825
    assert r["missed_below"] == 0  # the upper end is r̂ itself, never below the truth
    assert r["coverage_by_method"]["percentile"] <= 0.5  # what the basic interval fixes
    assert row["parameters"]["gamma"]["coverage"] >= 0.875


def test_matern_kappa_coverage_at_a_small_count():
    """κ as expected parents in the window; a wrong convention (per unit area) would cover 0."""
    row = _script().run_setting("matern(kappa 6, r0 5, mu 100/6)", sims=40, boot=39, seed=6)
    p = row["parameters"]
    assert p["kappa"]["method"] == {"basic-log": 40} and p["r0"]["method"] == {"percentile": 40}
    assert p["kappa"]["coverage"] >= 0.85 and p["r0"]["coverage"] >= 0.85
    assert p["kappa"]["median_log_ratio"] > 0  # the minimum-contrast κ is biased upward
