"""oopgis.optimize: search ranges, common random numbers, objectives, search, certification."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from scipy import stats

from oopgis.errors import InvalidParameterError
from oopgis.experiment import Execution
from oopgis.optimize import (
    COLUMNS,
    FreeMoves,
    Problem,
    SearchSettings,
    bootstrap_interval,
    certify,
    certify_placement,
    navigator_regret,
    objective_value,
    optimize_free,
    parse_objective,
    parse_search,
    run_search,
)
from oopgis.optimize.evaluate import column, rep_streams
from oopgis.policies import clairvoyant, reset_disambiguation
from oopgis.scenarios import paper_scenario

FALSE_ONLY = {"n_true": 0, "mode": "independent"}


@pytest.fixture(scope="module")
def scenario():
    return paper_scenario()


def _problem(scenario, n=30, seed=0, objective="mean", pattern="strauss", **fixed):
    return Problem(scenario, pattern, {**FALSE_ONLY, "n_false": n, **fixed}, objective=objective,
                   seed=seed)  # fmt: skip


# -- search ranges ---------------------------------------------------------------------------------


def test_parse_search_ranges():
    sp = parse_search("strauss", ["d=0.5:15", "gamma=0:1"])
    assert sp.names == ("d", "gamma")
    assert (sp.ranges[0].low, sp.ranges[0].high) == (0.5, 15.0)
    sp = parse_search("matern", ["kappa=1:20", "r0=2.5:50:log"])
    assert sp.ranges[1].log and not sp.ranges[0].log
    sp = parse_search("uniform", ["n_true=0:100"])
    assert sp.ranges[0].integer


@pytest.mark.parametrize(
    ("pattern", "ranges", "match"),
    [
        ("strauss", ["gamma=0:2"], "gamma must be <= 1"),
        ("strauss", ["d=-1:3"], "d must be >= 0"),
        ("strauss", ["kappa=1:3"], "no searchable parameter 'kappa'"),
        ("strauss", ["proposals=10:100"], "sampler's budget"),
        ("strauss", ["d=3"], "NAME=LOW:HIGH"),
        ("strauss", ["d=5:3"], "low < high"),
        ("strauss", ["d=a:3"], "must be numbers"),
        ("strauss", ["d=1:3", "d=2:4"], "more than once"),
        ("matern", ["r0=0:50"], "r0 must be > 0"),
        ("matern", ["kappa=0:5:log"], "log scale needs low > 0"),
        ("uniform", ["n_true=0.5:4"], "integer bounds"),
        ("strauss", [], "at least one"),
    ],
)
def test_parse_search_refuses(pattern, ranges, match):
    with pytest.raises(InvalidParameterError, match=match):
        parse_search(pattern, ranges)


def test_objectives_parse_and_refuse():
    assert parse_objective("mean") == ("mean", None)
    assert parse_objective("q90") == ("quantile", 0.9)
    for bad in ("q0", "q100", "max", "q9x"):
        with pytest.raises(InvalidParameterError, match="unknown objective"):
            parse_objective(bad)


def test_objective_values_against_numpy():
    rng = np.random.default_rng(3)
    rows = np.full((50, len(COLUMNS)), np.nan)
    cost = rng.normal(150, 10, 50)
    reached = rng.random(50) < 0.8
    clair = cost - rng.uniform(0, 30, 50)
    rows[:, COLUMNS.index("cost")] = cost
    rows[:, COLUMNS.index("reached")] = reached
    rows[:, COLUMNS.index("clairvoyant")] = clair
    assert objective_value("mean", rows) == pytest.approx(cost[reached].mean())
    assert objective_value("q90", rows) == pytest.approx(np.quantile(cost[reached], 0.9))
    assert objective_value("regret", rows) == pytest.approx((cost - clair)[reached].mean())
    assert objective_value("unreachable", rows) == pytest.approx(1 - reached.mean())
    rows[:, COLUMNS.index("reached")] = 0
    assert np.isnan(objective_value("mean", rows))
    assert objective_value("unreachable", rows) == 1.0


# -- common random numbers -------------------------------------------------------------------------


def test_candidates_share_marks_and_strauss_chain(scenario):
    pb = _problem(scenario, n=40, seed=5)
    a, _ = pb.realize({"d": 3.0, "gamma": 0.0}, 0, 7)
    b, _ = pb.realize({"d": 9.0, "gamma": 0.5}, 0, 7)
    c, _ = pb.realize({"d": 3.0, "gamma": 0.0}, 0, 8)
    np.testing.assert_array_equal(a.p, b.p)  # same uniforms, same type: same marks
    assert not np.array_equal(a.p, c.p)  # another replication: other marks
    assert not np.array_equal(a.centers, b.centers)  # the placements differ
    # the marks are the inverse Beta CDF of stream 3's uniforms (scipy as the oracle)
    u = rep_streams(5, 0, 7)[3].random(40)
    np.testing.assert_allclose(a.p, stats.beta(2, 6).ppf(u), rtol=1e-10)
    # a binomial candidate's centres are stream 0's uniform draws in the window
    uni, _ = _problem(scenario, n=40, seed=5, pattern="uniform").realize({}, 0, 7)
    xy = rep_streams(5, 0, 7)[1].uniform((10, 10), (90, 90), size=(40, 2))
    np.testing.assert_allclose(uni.centers, xy)  # false pattern: stream 1 (independent mode)


def test_marks_follow_the_sensor_law(scenario):
    pb = Problem(scenario, "uniform", {"n": 20, "n_true": 10}, seed=2)
    fields = [pb.realize({}, 1, r)[0] for r in range(60)]
    p_true = np.concatenate([f.p[f.truth] for f in fields])
    p_false = np.concatenate([f.p[~f.truth] for f in fields])
    assert all(f.n_true == 10 for f in fields)
    assert stats.kstest(p_true, stats.beta(6, 2).cdf).pvalue > 1e-3
    assert stats.kstest(p_false, stats.beta(2, 6).cdf).pvalue > 1e-3
    assert stats.kstest(p_false, stats.beta(6, 2).cdf).pvalue < 1e-6


def test_rows_are_the_policies_costs(scenario):
    pb = _problem(scenario, n=30, seed=1, objective="regret")
    rows = pb.evaluate({"d": 6.0, "gamma": 0.2}, range(3, 6))
    for i, r in enumerate(range(3, 6)):
        f, _ = pb.realize({"d": 6.0, "gamma": 0.2}, 0, r)
        rd = reset_disambiguation(scenario.network, f, scenario.source, scenario.target)
        cv = clairvoyant(scenario.network, f, scenario.source, scenario.target)
        assert column(rows, "cost")[i] == pytest.approx(rd.cost)
        assert column(rows, "clairvoyant")[i] == pytest.approx(cv.cost)
        assert column(rows, "n_dis")[i] == rd.n_disambiguations
    assert np.isnan(column(rows, "optimistic")).all()  # not asked for


# -- intervals -------------------------------------------------------------------------------------


def test_bootstrap_interval_agrees_with_t_interval():
    x = np.random.default_rng(0).normal(10.0, 2.0, 400)
    lo, hi = bootstrap_interval(lambda idx: x[idx].mean(), len(x), seed=1)
    t_lo, t_hi = stats.t.interval(0.95, len(x) - 1, loc=x.mean(), scale=stats.sem(x))
    assert lo == pytest.approx(t_lo, abs=0.05) and hi == pytest.approx(t_hi, abs=0.05)


def test_certify_pairs_candidates_and_baseline(scenario):
    pb = _problem(scenario, n=60, seed=3)
    cands = [{"d": 7.0, "gamma": 0.0}, {"d": 7.0, "gamma": 0.0}, {"d": 2.0, "gamma": 1.0}]
    cert = certify(pb, cands, reps=40)
    # the same candidate twice: identical rows, a zero difference with a zero-width interval
    assert cert.vs_runner_up["value"] == 0.0 and cert.vs_runner_up["interval"] == [0.0, 0.0]
    assert cert.best["params"] == cands[0]
    assert cert.best["value"] == pytest.approx(column(cert.rows["best"], "cost").mean())
    lo, hi = cert.best["interval"]
    assert lo < cert.best["value"] < hi
    # a hard core of 60 points at d = 7 costs more than uniform placement, clearly
    uni = cert.vs_uniform
    assert uni["value"] == pytest.approx(cert.best["value"] - uni["uniform"]["value"])
    assert uni["interval"][0] > 0 and uni["excludes_zero"]
    with pytest.raises(InvalidParameterError, match="at least one candidate"):
        certify(pb, [], reps=10)


def test_navigator_regret_false_only_is_cost_minus_99(scenario):
    pb = _problem(scenario, n=40, seed=4)
    cert = certify(pb, [{"d": 6.0, "gamma": 0.0}], reps=20, baseline=False)
    nav = navigator_regret(pb, cert.rows["best"], params=cert.best["params"],
                           penalty_factors=(1.0,))  # fmt: skip
    # no true obstacle: the clairvoyant walks the straight 99
    assert nav["clairvoyant"]["value"] == pytest.approx(cert.best["value"] - 99.0)
    assert nav["clairvoyant"]["reps"] == 20
    assert set(nav) == {"rd_penalty_factor", "clairvoyant", "optimistic", "rd_factor_1"}


# -- the search ------------------------------------------------------------------------------------


def _search(pb, n_trials=24, **kw):
    sp = parse_search("strauss", ["d=0.5:15", "gamma=0:1"])
    return run_search(
        pb,
        sp,
        settings=SearchSettings(n_trials=n_trials, batch=8, min_reps=2, max_reps=8, startup=8),
        **kw,
    )


def test_search_trace_and_successive_halving(scenario):
    pb = _problem(scenario, n=30, seed=2)
    res = _search(pb)
    tr = res.trace
    assert res.evaluations == len(tr) == 24
    assert set(tr["state"]) <= {"COMPLETE", "PRUNED"}
    assert (tr.loc[tr["state"] == "COMPLETE", "reps"] == 8).all()
    assert set(tr.loc[tr["state"] == "PRUNED", "reps"]) <= {2, 6}
    assert (tr["state"] == "PRUNED").sum() >= 8  # halving does prune
    assert res.replications == tr["reps"].sum()
    # a complete trial's value is the objective over its replications 0..7 (phase 0)
    row = tr[tr["state"] == "COMPLETE"].iloc[0]
    rows = pb.evaluate({"d": row["d"], "gamma": row["gamma"]}, range(8))
    assert row["value"] == pytest.approx(objective_value("mean", rows))
    again = _search(pb)
    assert again.trace.equals(tr)  # same seed, same study
    other = _search(_problem(scenario, n=30, seed=3))
    assert not other.trace[["d", "gamma"]].equals(tr[["d", "gamma"]])


def test_search_finds_the_papers_optimum_with_a_small_budget(scenario):
    """False-only n_F = 100: d in [6, 8], gamma <= 0.1 (a small budget; the full run is 300)."""
    pb = Problem(scenario, "strauss", {**FALSE_ONLY, "n_false": 100}, seed=0)
    sp = parse_search("strauss", ["d=0.5:15", "gamma=0:1"])
    res = run_search(pb, sp, settings=SearchSettings(n_trials=64))
    cert = certify(pb, res.top(3), reps=40, baseline=False)
    best = cert.best["params"]
    assert 6.0 <= best["d"] <= 8.0 and best["gamma"] <= 0.1, best


def test_search_refuses_bad_settings(scenario):
    pb = _problem(scenario)
    sp = parse_search("strauss", ["d=1:5", "gamma=0:1"])
    with pytest.raises(InvalidParameterError, match="reduction_factor >= 2"):
        run_search(pb, sp, settings=SearchSettings(n_trials=4, reduction_factor=1))
    with pytest.raises(InvalidParameterError, match="unknown sampler"):
        run_search(pb, sp, settings=SearchSettings(n_trials=4, sampler="grid"))
    with pytest.raises(InvalidParameterError, match="for 'matern'"):
        run_search(pb, parse_search("matern", ["kappa=1:5"]), settings=SearchSettings(n_trials=4))
    with pytest.raises(InvalidParameterError, match="workers"):
        run_search(pb, sp, settings=SearchSettings(n_trials=4), execution=Execution(workers=0))


def test_storage_refuses_another_search(scenario, tmp_path):
    db = tmp_path / "s.db"
    _search(_problem(scenario, seed=1), n_trials=8, storage=db)
    with pytest.raises(InvalidParameterError, match="holds another search.*seed"):
        _search(_problem(scenario, seed=2), n_trials=8, storage=db)
    res = _search(_problem(scenario, seed=1), n_trials=16, storage=db)  # the same: continue
    assert res.evaluations == 16 and res.replications < res.trace["reps"].sum()


_KILLED = """
import sys
from oopgis.optimize import Problem, SearchSettings, parse_search, run_search
from oopgis.scenarios import paper_scenario
pb = Problem(paper_scenario(), "strauss", {"n_true": 0, "n_false": 30, "mode": "independent"},
             seed=6)
sp = parse_search("strauss", ["d=0.5:15", "gamma=0:1"])
settings = SearchSettings(n_trials=400, batch=8, min_reps=2, max_reps=8, startup=8)
run_search(pb, sp, settings=settings, storage=sys.argv[1],
           progress=lambda done, total: print(done, flush=True))
"""


def test_sigkilled_study_resumes_to_the_uninterrupted_result(scenario, tmp_path):
    db = tmp_path / "killed.db"
    proc = subprocess.Popen([sys.executable, "-c", textwrap.dedent(_KILLED), str(db)],
                            stdout=subprocess.PIPE, text=True)  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        for line in proc.stdout:
            if int(line) >= 16 or time.monotonic() > deadline:
                break
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
        proc.stdout.close()
    assert proc.returncode == -signal.SIGKILL
    pb = _problem(scenario, n=30, seed=6)
    resumed = _search(pb, n_trials=40, storage=db)
    fresh = _search(pb, n_trials=40)
    tr = resumed.trace
    # killed while a batch was evaluated (8 abandoned) or told (the rest recovered), or between
    assert resumed.abandoned in (0, 8) and (resumed.abandoned == 0 or resumed.recovered == 0)
    assert (tr["state"] == "FAIL").sum() == resumed.abandoned
    finished = tr[tr["state"] != "FAIL"].reset_index(drop=True)
    cols = ["state", "d", "gamma", "value", "reps"]
    assert len(finished) >= 40
    assert finished[cols].head(40).equals(fresh.trace[cols])


def test_one_and_two_workers_give_the_same_study(scenario):
    pb = _problem(scenario, n=30, seed=9)
    one, two = (
        _search(pb, n_trials=16, execution=Execution(workers=1)),
        _search(pb, n_trials=16, execution=Execution(workers=2)),
    )
    assert one.trace.equals(two.trace)
    c1 = certify(pb, one.top(2), execution=Execution(workers=1), reps=12)
    c2 = certify(pb, one.top(2), execution=Execution(workers=2), reps=12)
    np.testing.assert_array_equal(c1.rows["best"], c2.rows["best"])


# -- free placement --------------------------------------------------------------------------------


def test_free_placement_greedy_then_moves(scenario):
    pb = _problem(scenario, n=8, seed=1)
    res = optimize_free(pb, moves=FreeMoves(spots=20, sweeps=1, proposals=4), n=8, reps=4)
    assert res.centres.shape == (8, 2)
    assert scenario.window.contains(res.centres).all()
    greedy = res.trace[res.trace["stage"] == "greedy"]["value"].to_numpy()
    moves = res.trace[res.trace["stage"] == "move"]["value"].to_numpy()
    assert len(greedy) == 8
    assert (np.diff(np.concatenate([greedy[-1:], moves])) > 0).all()  # moves only improve
    rows = pb.evaluate_centres(res.centres, 0, range(4))
    assert objective_value("mean", rows) == pytest.approx(res.value)
    # the greedy placement beats a uniform one of 8 points on the same replications
    uni = pb.evaluate_centres(rep_streams(1, 0, 99)[0].uniform(10, 90, (8, 2)), 0, range(4))
    assert res.value > objective_value("mean", uni)
    again = optimize_free(pb, moves=FreeMoves(spots=20, sweeps=1, proposals=4), n=8, reps=4)
    np.testing.assert_array_equal(again.centres, res.centres)


def test_free_placement_from_a_start_and_certified(scenario):
    pb = _problem(scenario, n=10, seed=2)
    start = pb.realize({"d": 7.0, "gamma": 0.0}, 0, 0)[0].centers
    res = optimize_free(pb, moves=FreeMoves(sweeps=1, proposals=4), n=10, reps=4, start=start)
    assert res.value >= res.trace["value"].iloc[0]
    cert = certify(pb, [{"d": 7.0, "gamma": 0.0}], reps=20, baseline=False)
    out = certify_placement(pb, res.centres, 0, reps=20, against=cert.rows["best"])
    vs = out["vs"]
    assert vs["value"] == pytest.approx(out["placement"]["value"] - cert.best["value"])
    with pytest.raises(InvalidParameterError, match="not reps"):
        certify_placement(pb, res.centres, 0, reps=10, against=cert.rows["best"])
    with pytest.raises(InvalidParameterError, match="exceeds n"):
        optimize_free(pb, n=3, n_true=4)


def test_dask_backend_gives_the_same_study(scenario):
    pytest.importorskip("distributed")
    pb = _problem(scenario, n=30, seed=9)
    serial = _search(pb, n_trials=16)
    dask = _search(pb, n_trials=16, execution=Execution(backend="dask", workers=1))
    assert dask.trace.equals(serial.trace)
    with pytest.raises(InvalidParameterError, match="needs the dask backend"):
        _search(pb, n_trials=8, execution=Execution(scheduler="tcp://127.0.0.1:9"))
    with pytest.raises(InvalidParameterError, match="cannot connect"):
        _search(pb, n_trials=8, execution=Execution(backend="dask", scheduler="tcp://127.0.0.1:9"))


def test_candidates_that_never_reach_fail_with_a_reason_and_count():
    """A blocked corridor: cost objectives are undefined, the trial fails and is counted."""
    sc = paper_scenario(size=21, window=(0, 5, 20, 15), source=(10, 20), target=(10, 0))
    pb = Problem(sc, "uniform", {"n": 60}, seed=0)
    res = run_search(
        pb,
        parse_search("uniform", ["n_true=0:60"]),
        settings=SearchSettings(n_trials=8, min_reps=2, max_reps=6, startup=8),
    )
    tr = res.trace
    assert res.evaluations == len(tr) == 8  # the loop ends: failed candidates count
    failed = tr[tr["state"] == "FAIL"]
    assert len(failed) >= 1 and (failed["reached_share"] == 0).all()
    assert (failed["reason"] == "no replication reached the target").all()
    complete = sorted(int(n) for n in tr.loc[tr["state"] == "COMPLETE", "n_true"])
    assert sorted(c["n_true"] for c in res.top(8)) == complete  # failed ones never certified
    unreachable = Problem(sc, "uniform", {"n": 60}, objective="unreachable", seed=0)
    rows = unreachable.evaluate({"n_true": 60}, range(4))
    assert objective_value("unreachable", rows) == 1.0


@pytest.mark.parametrize("where", ["evaluating", "telling"])
def test_interrupted_batch_resumes_exactly(scenario, tmp_path, monkeypatch, where):
    """An interruption while a batch is evaluated (FAIL, asked again) or told (replayed)."""
    import oopgis.optimize.search as search

    pb = _problem(scenario, n=30, seed=8)
    db = tmp_path / f"{where}.db"
    _search(pb, n_trials=16, storage=db)
    calls = {"n": 0}
    real = search._tell if where == "telling" else search.Evaluator.map

    def interrupt(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    if where == "telling":
        monkeypatch.setattr(search, "_tell", interrupt)
    else:
        monkeypatch.setattr(search.Evaluator, "map", interrupt)
    with pytest.raises(KeyboardInterrupt):
        _search(pb, n_trials=32, storage=db)
    monkeypatch.undo()
    resumed = _search(pb, n_trials=32, storage=db)
    if where == "telling":
        assert (resumed.recovered, resumed.abandoned) == (6, 0)  # 2 of 8 were told
    else:
        assert resumed.recovered == 0 and resumed.abandoned == 8
    cols = ["state", "d", "gamma", "value", "reps"]
    finished = resumed.trace[resumed.trace["state"] != "FAIL"].reset_index(drop=True)
    assert finished[cols].equals(_search(pb, n_trials=32).trace[cols])
