"""Fitting point processes (Strauss MPLE, cluster minimum contrast, CSR tests), sensor calibration
and the navigator's recommendation, against independent oracles and by recovery."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import scipy.stats as st
import statsmodels.api as sm

from oopgis.errors import InvalidParameterError, ObstacleError, WindowError
from oopgis.experiment.diagnose import STRATEGIES, Simulation, paper_region, recommend, regime_of
from oopgis.obstacles import ObstacleField, SensorModel
from oopgis.processes import MaternCluster, Strauss, Uniform
from oopgis.processes import fit as F
from oopgis.processes.fit import _quadrature as FQ
from oopgis.processes.fit import cluster as FC
from oopgis.scenarios import paper_scenario
from oopgis.sensor import calibrate_sensor, fit_beta
from oopgis.summaries import estimators as SE
from oopgis.window import Window

pytestmark = pytest.mark.statistical

W = Window.rectangle(10, 10, 90, 90)


def strauss_patterns(k, seed, gamma=0.5, d=7.0):
    ss = np.random.SeedSequence(seed).spawn(k)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return [np.asarray(Strauss(100, d, gamma).sample(W, np.random.default_rng(s))) for s in ss]


def matern_patterns(k, seed):
    proc = MaternCluster(r0=5.0, mu=100 / 6, parents=6)
    return [np.asarray(proc.sample(W, np.random.default_rng(s)))
            for s in np.random.SeedSequence(seed).spawn(k)]  # fmt: skip


# -- K with the isotropic correction --------------------------------------------------------------
def test_isotropic_weights_match_a_numerical_circle():
    rng = np.random.default_rng(0)
    x = rng.uniform(10, 90, 200)
    y = rng.uniform(10, 90, 200)
    d = rng.uniform(0.1, 25, 200)
    # include points near the corners, where two edges cut the circle
    x[:20], y[:20] = rng.uniform(10, 14, 20), rng.uniform(86, 90, 20)
    w = SE._iso_weights_rect(x, y, d, (10, 10, 90, 90))
    theta = np.linspace(0, 2 * np.pi, 40_001)[:-1]
    px = x[:, None] + d[:, None] * np.cos(theta)
    py = y[:, None] + d[:, None] * np.sin(theta)
    inside = ((px >= 10) & (px <= 90) & (py >= 10) & (py <= 90)).mean(axis=1)
    np.testing.assert_allclose(w, np.minimum(1 / inside, 100), rtol=5e-4)


def test_isotropic_k_is_unbiased_for_binomial_patterns():
    rr = np.array([2.0, 5.0, 10.0, 15.0])
    ks = [F.k_isotropic(Uniform(100).sample(W, np.random.default_rng(s)), W, r=rr)["k"]
          for s in range(300)]  # fmt: skip
    mean = np.mean(ks, axis=0)
    np.testing.assert_allclose(mean, np.pi * rr**2, rtol=0.05)


# -- Strauss pseudo-likelihood ---------------------------------------------------------------------
def test_strauss_mple_matches_a_statsmodels_poisson_glm():
    xy = strauss_patterns(1, 1)[0]
    r = 7.0
    fit = F.strauss_mple(xy, W, r)
    q = FQ._quadrature(xy, W, None)
    t = FQ._neighbour_counts(q, xy, np.array([r]))[:, 0]
    ok = q.bdist >= r
    # the oracle: a brute-force neighbour count and the Berman–Turner GLM in statsmodels
    d = np.hypot(*(q.points[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    brute = (d <= r).sum(axis=1) - np.r_[np.ones(len(xy)), np.zeros(len(q.points) - len(xy))]
    np.testing.assert_array_equal(t, brute)
    z = q.is_data[ok].astype(float)
    w = q.weights[ok]
    glm = sm.GLM(z / w, np.column_stack([np.ones(ok.sum()), t[ok]]),
                 family=sm.families.Poisson(), var_weights=w).fit(tol=1e-12)  # fmt: skip
    np.testing.assert_allclose([math.log(fit.beta), math.log(fit.gamma)], glm.params, rtol=1e-7)
    np.testing.assert_allclose(
        [fit.se_log_beta_hessian, fit.se_log_gamma_hessian], glm.bse, rtol=1e-5
    )
    lam = np.exp(glm.params[0] + glm.params[1] * t[ok])
    assert fit.logpl == pytest.approx(float(np.sum(z * np.log(lam)) - np.sum(w * lam)), rel=1e-9)
    # the quadrature: spatstat's 32 x 32 grid plus the corners, weights summing to the area
    assert fit.n_dummy == 32 * 32 + 4
    assert q.weights.sum() == pytest.approx(W.area)
    # the sandwich is wider than the Hessian alone for a repulsive pattern
    assert fit.se_log_gamma > fit.se_log_gamma_hessian


def test_strauss_recovery_and_wald_coverage_at_a_small_count():
    fits = [F.fit_strauss(xy, W).fit for xy in strauss_patterns(20, 2)]
    gam = np.array([f.gamma for f in fits])
    r = np.array([f.r for f in fits])
    cover = np.mean([f.gamma_ci[0] <= 0.5 <= f.gamma_ci[1] for f in fits])
    assert 0.3 < np.median(gam) < 0.75
    assert 6.0 <= np.median(r) <= 8.0
    assert cover >= 0.75  # nominal 0.95; 20 fits (the full table: 200 per setting)


def test_hard_core_is_estimated_at_the_smallest_distance():
    for xy in strauss_patterns(5, 3, gamma=0.0):
        prof = F.fit_strauss(xy, W)
        f = prof.fit
        assert f.hard_core and f.gamma == 0.0 and math.isnan(f.se_log_gamma)
        # the smallest distance from a point kept by the border correction to any other point
        bd = np.minimum(
            np.minimum(xy[:, 0] - 10, 90 - xy[:, 0]), np.minimum(xy[:, 1] - 10, 90 - xy[:, 1])
        )
        kept = np.flatnonzero(bd >= f.rbord)
        dmin = min(np.hypot(*(xy[i] - np.delete(xy, i, 0)).T).min() for i in kept)
        assert 7.0 <= f.r <= dmin and f.r == pytest.approx(dmin, rel=1e-8)
        assert f.r < 7.6
        assert f.process() == Strauss(100, f.r, 0.0)


def test_strauss_bootstrap_is_reproducible_and_brackets_the_estimate():
    xy = strauss_patterns(1, 4)[0]
    a = F.fit_strauss(xy, W, nboot=8, rng=np.random.default_rng(5))
    b = F.fit_strauss(xy, W, nboot=8, rng=np.random.default_rng(5))
    assert a.r_ci == b.r_ci and a.gamma_boot_ci == b.gamma_boot_ci and a.nboot == 8
    assert a.r_ci[0] <= a.r_ci[1] and a.gamma_boot_ci[0] <= a.gamma_boot_ci[1]
    d = a.to_dict()
    assert d["form"].startswith("Strauss pseudo-likelihood") and d["nboot"] == 8


# -- cluster models ------------------------------------------------------------------------------
def test_matern_minimum_contrast_recovers_kappa_and_r0():
    fits = [F.fit_cluster(xy, W) for xy in matern_patterns(20, 6)]
    parents = np.array([f.parents for f in fits])
    r0 = np.array([f.scale for f in fits])
    assert 3.0 < np.median(parents) < 12.0
    assert 3.5 < np.median(r0) < 6.5
    f = fits[0]
    assert f.parents == pytest.approx(f.kappa * W.area)
    assert f.mu == pytest.approx(f.n / W.area / f.kappa)
    assert f.correction == "isotropic" and f.rmax == pytest.approx(20.0)


def test_minimum_contrast_finds_the_minimum_of_its_objective():
    xy = matern_patterns(1, 7)[0]
    f = F.fit_cluster(xy, W, model="thomas")
    kdf = F.k_isotropic(xy, W)
    rr, kh = kdf["r"].to_numpy(), kdf["k"].to_numpy()

    def contrast(kappa, s):
        return np.mean(np.abs(FC._thomas_k(rr, kappa, s) ** 0.25 - kh**0.25) ** 2)

    assert f.contrast == pytest.approx(contrast(f.kappa, f.scale), rel=1e-9)
    for fk in (0.9, 1.1):
        for fs in (0.9, 1.1):
            assert contrast(f.kappa * fk, f.scale * fs) > f.contrast


def test_cluster_fit_of_a_regular_pattern_is_degenerate():
    f = F.fit_cluster(strauss_patterns(1, 8, gamma=0.0)[0], W)
    assert f.degenerate and f.to_dict()["degenerate"]
    with pytest.raises(InvalidParameterError, match="degenerate"):
        f.process()


def test_cluster_bootstrap_intervals():
    xy = matern_patterns(1, 9)[0]
    f = F.fit_cluster(xy, W, nboot=10, rng=np.random.default_rng(1))
    assert f.nboot == 10
    assert f.parents_ci[0] == pytest.approx(f.kappa_ci[0] * W.area)
    assert f.scale_ci[0] < f.scale_ci[1]


# -- tests of CSR ----------------------------------------------------------------------------------
def test_mad_statistic_by_hand():
    xy = strauss_patterns(1, 10)[0]
    t = F.csr_test(xy, W, np.random.default_rng(0), nsim=5)
    rr = np.linspace(0, 20, 513)
    lhat = np.sqrt(F.k_isotropic(xy, W, r=rr)["k"].to_numpy() / np.pi)
    assert t.statistic == pytest.approx(np.max(np.abs(lhat - rr)))
    d = F.csr_test(xy, W, np.random.default_rng(0), nsim=5, test="dclf")
    assert d.statistic == pytest.approx(np.mean((lhat - rr) ** 2) * 20.0)
    assert t.p_value in {k / 6 for k in range(1, 7)}


def test_csr_test_power_and_level_at_a_modest_count():
    rej = {}
    cases = {
        "strauss": strauss_patterns(20, 11, gamma=0.0),
        "matern": matern_patterns(20, 12),
        "uniform": [np.asarray(Uniform(100).sample(W, np.random.default_rng(s)))
                    for s in np.random.SeedSequence(13).spawn(60)],
    }  # fmt: skip
    for name, pats in cases.items():
        rng = np.random.default_rng(14)
        rej[name] = np.mean([F.csr_test(x, W, rng, nsim=39).p_value <= 0.05 for x in pats])
    assert rej["strauss"] >= 0.95 and rej["matern"] >= 0.95
    assert rej["uniform"] <= 0.15  # 60 patterns at 5 %: P(more than 9 rejections) < 0.002


def test_compare_models_picks_the_right_regime():
    rng = np.random.default_rng(15)
    reg = F.compare_models(strauss_patterns(1, 16, gamma=0.0)[0], W, rng, nsim=19)
    assert reg["verdict"] == "strauss" and reg["p_values"]["csr"] <= 0.05
    clu = F.compare_models(matern_patterns(1, 17)[0], W, rng, nsim=19)
    assert clu["verdict"] in ("matern", "thomas") and clu["runner_up"] != clu["verdict"]
    assert clu["aic"]["strauss"] < clu["aic"]["csr"]  # clustering is not CSR either


def test_bad_inputs_are_refused():
    with pytest.raises(InvalidParameterError, match="at least 3 points"):
        F.fit_strauss([[20, 20], [30, 30]], W)
    with pytest.raises(InvalidParameterError, match="outside the window"):
        F.fit_cluster([[20, 20], [30, 30], [95, 50]], W)
    with pytest.raises(WindowError):
        F.csr_test([[20, 20], [30, 30], [40, 40]], None, np.random.default_rng(0))
    with pytest.raises(InvalidParameterError, match="cluster model"):
        F.fit_cluster(matern_patterns(1, 1)[0], W, model="neyman")
    with pytest.raises(InvalidParameterError, match="strictly increasing"):
        F.fit_strauss(strauss_patterns(1, 1)[0], W, r=[3, 2])


# -- sensor calibration ----------------------------------------------------------------------------
def test_beta_mle_matches_scipy_and_covers():
    rng = np.random.default_rng(18)
    x = rng.beta(6, 2, 400)
    f = fit_beta(x)
    a, b, _, _ = st.beta.fit(x, floc=0, fscale=1)
    assert (f.a, f.b) == pytest.approx((a, b), rel=1e-6)
    cover = 0
    for s in range(100):
        g = fit_beta(np.random.default_rng(s).beta(2, 6, 100))
        cover += g.a_ci[0] <= 2 <= g.a_ci[1]
    assert cover >= 88


def test_calibrate_sensor_from_a_field():
    rng = np.random.default_rng(19)
    truth = np.arange(300) < 150
    p = SensorModel((6, 2), (2, 6)).sample(truth, rng)
    field = ObstacleField(np.zeros((300, 2)), 1.0, truth, p, 1.0)
    cal = calibrate_sensor(field)
    assert cal.true.n == 150 and cal.false.n == 150
    assert cal.true.a_ci[0] < 6 < cal.true.a_ci[1] or abs(cal.true.a - 6) < 2
    assert isinstance(cal.sensor(), SensorModel)
    with pytest.raises(ObstacleError, match="strictly between 0 and 1"):
        calibrate_sensor(np.r_[p[:-1], 1.0], truth=truth)


# -- recommendation --------------------------------------------------------------------------------
def test_recommendation_on_the_lattice():
    sc = paper_scenario()
    models = {"strauss": Strauss(50, 7.0, 0.0)}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rec = recommend(sc, models, "strauss", "csr", 50, simulation=Simulation(reps=4, seed=3),
                        params={"strauss": {"d": 7.0, "gamma": 0.0}})  # fmt: skip
    assert rec["regime"] == "regular" and rec["strategy"] == STRATEGIES["regular"]
    assert "inside the paper's worst-case Strauss region" in rec["paper_region"]
    assert rec["verdict"]["model"] == "strauss" and rec["uniform"]["model"] == "csr"
    assert rec["runner_up"] == rec["uniform"]  # the same model, simulated once
    assert rec["verdict"]["summary"]["reps"] == 4
    assert set(rec["differences"]) == {"verdict", "runner_up"}
    assert regime_of("matern") == "clustered"
    assert "outside" in paper_region("strauss", {"d": 12.0, "gamma": 0.5})


def test_polygon_windows_use_tile_areas_and_translation():
    import shapely

    win = Window(shapely.Point(50, 50).buffer(40, quad_segs=32))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        xy = np.asarray(Strauss(100, 6.0, 0.0).sample(win, np.random.default_rng(20)))
    q = FQ._quadrature(xy, win, None)
    assert q.weights.sum() == pytest.approx(win.area, rel=1e-9)
    assert win.contains(q.points).all()
    prof = F.fit_strauss(xy, win)
    assert prof.fit.hard_core and 6.0 <= prof.fit.r < 6.8
    k = F.k_isotropic(xy, win, r=np.array([5.0, 10.0]))
    assert k.attrs["correction"] == "translation"
    t = F.csr_test(xy, win, np.random.default_rng(21), nsim=19)
    assert t.correction == "translation" and t.p_value <= 0.05


def test_the_profile_over_r_matches_one_radius_at_a_time():
    """The vectorised Newton of the profile against the one-radius fit, at every grid radius."""
    grid = np.linspace(1.0, 10.0, 40)
    for xy in strauss_patterns(2, 21, gamma=0.3) + matern_patterns(1, 22):
        prof = F.fit_strauss(xy, W, r=grid)
        q = FQ._quadrature(xy, W, None)
        counts = FQ._neighbour_counts(q, xy, grid)
        ok = q.bdist >= grid[-1]
        for k in range(0, 40, 3):
            theta, logpl, hard = FQ._poisson_mpl(counts[:, k], q, ok)
            row = prof.table.iloc[k]
            assert row["logpl"] == pytest.approx(logpl, rel=1e-10)
            assert row["beta"] == pytest.approx(math.exp(theta[0]), rel=1e-8)
            assert row["gamma"] == (0.0 if hard else pytest.approx(math.exp(theta[1]), rel=1e-8))


def test_cluster_k_functions_match_the_summaries():
    from oopgis.summaries import k_matern_cluster, k_thomas

    rr = np.linspace(0.0, 40.0, 513)
    for scale in (0.3, 5.0, 25.0):
        mat = k_matern_cluster(rr, kappa=1e-3, r0=scale)
        np.testing.assert_allclose(FC._matclust_k(rr, 1e-3, scale), mat, rtol=1e-12)
        tho = k_thomas(rr, kappa=1e-3, sigma=scale)
        np.testing.assert_allclose(FC._thomas_k(rr, 1e-3, scale), tho, rtol=1e-12)
