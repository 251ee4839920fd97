"""What-if statistics with unreachable runs, the one-pattern default, ``sample`` on real windows.

The scenario with a known unreachable share: an 11 × 11 lattice (s = (5, 10), t = (5, 0))
whose disks have radius 30, so each one covers every edge. RD then disambiguates the disks one
at a time (each costs 5) before its first step; with independent patterns the true ones have
the smallest ids and come first. So a run reaches t iff it has no true disk, with cost exactly
``10 + 5 n_F``, and every other run stops after one disambiguation with partial cost 5. With
``Poisson`` true disks of mean 1 the reached share is e⁻¹.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pyogrio
import pytest
from statsmodels.stats.proportion import proportion_confint

import oopgis as og
from oopgis import io
from oopgis.analysis import load_study
from oopgis.cli import main
from oopgis.errors import AnalysisError, InvalidParameterError
from oopgis.experiment import (
    Design,
    Execution,
    read_sweep,
    run_sweep,
    summarize,
    sweep_summary,
    trial_rng,
    wilson_interval,
)
from oopgis.obstacles import Counts, build_composition

WALL = ["--size", "11", "--source", "5,10", "--target", "5,0", "--window", "1,1,9,9",
        "--radius", "30", "--cost", "5"]  # fmt: skip
POISSON = ["--pattern", "poisson", "--n-true", "1", "--n-false", "2", "--composition",
           "independent"]  # fmt: skip
STATS = ("cost", "length", "disambiguation_cost", "n_disambiguations")


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _stats(x) -> dict:
    x = np.asarray(x, dtype=float)
    return {"mean": x.mean(), "sd": x.std(ddof=1), "median": np.median(x),
            "q05": np.quantile(x, 0.05), "q95": np.quantile(x, 0.95)}  # fmt: skip


# -- the Wilson interval --------------------------------------------------------------------
def test_wilson_interval_hand_value_and_statsmodels():
    # by hand, 3 of 10 at 95 %: z = 1.959964, z² = 3.841459, p̂ = 0.3;
    # centre = (0.3 + z²/20) / (1 + z²/10) = 0.492073 / 1.384146 = 0.355507;
    # half = z √(0.021 + z²/400) / 1.384146 = 1.959964 × 0.174940 / 1.384146 = 0.247716
    lo, hi = wilson_interval(3, 10)
    assert lo == pytest.approx(0.355507 - 0.247716, abs=2e-6)
    assert hi == pytest.approx(0.355507 + 0.247716, abs=2e-6)
    for k, n in [(0, 1), (1, 1), (0, 10), (3, 10), (10, 10), (7, 20), (156, 400), (1, 1000)]:
        want = proportion_confint(k, n, alpha=0.05, method="wilson")
        assert wilson_interval(k, n) == pytest.approx(want, abs=1e-12), (k, n)
    want = proportion_confint(7, 20, alpha=0.1, method="wilson")
    assert wilson_interval(7, 20, level=0.9) == pytest.approx(want, abs=1e-12)
    assert wilson_interval(0, 10)[0] == 0.0 and wilson_interval(10, 10)[1] == 1.0


BAD_COUNTS = [(3, 2, 0.95), (-1, 5, 0.95), (1, 0, 0.95), (1.5, 5, 0.95), (True, 5, 0.95),
              (1, 5, 1.0)]  # fmt: skip


@pytest.mark.parametrize(("k", "n", "level"), BAD_COUNTS)
def test_wilson_interval_refuses_bad_input(k, n, level):
    with pytest.raises(InvalidParameterError):
        wilson_interval(k, n, level=level)


# -- summarize ------------------------------------------------------------------------------
def _table(costs, statuses) -> pd.DataFrame:
    costs = np.asarray(costs, dtype=float)
    return pd.DataFrame({"cost": costs, "length": costs - 1.0, "disambiguation_cost": 1.0,
                         "n_disambiguations": 1, "status": statuses})  # fmt: skip


def test_summarize_is_over_reached_runs_only():
    table = _table([10, 20, 30, 4, 6], ["reached"] * 3 + ["unreachable"] * 2)
    res = summarize(table)
    assert res["reps"] == 5 and res["reached"] == 3 and res["unreachable"] == 2
    assert res["reached_share"] == 0.6 and res["over"] == "reached runs"
    assert res["reached_share_ci"] == pytest.approx(proportion_confint(3, 5, method="wilson"))
    assert res["cost"] == pytest.approx(_stats([10, 20, 30]))  # not the all-run mean 14
    assert res["length"] == pytest.approx(_stats([9, 19, 29]))
    assert res["unreachable_cost"] == pytest.approx(_stats([4, 6]))
    json.dumps(res)  # plain data


def test_summarize_without_reached_or_unreachable_runs():
    none = summarize(_table([4, 6], ["unreachable"] * 2))
    assert none["reached"] == 0 and none["reached_share"] == 0.0
    assert all(none[k] is None for k in STATS)
    assert none["reached_share_ci"][0] == 0.0 and none["unreachable_cost"]["mean"] == 5.0
    all_ = summarize(_table([10], ["reached"]))
    assert all_["cost"]["sd"] == 0.0 and all_["unreachable_cost"] is None
    with pytest.raises(InvalidParameterError, match="empty"):
        summarize(_table([], []))


# -- oopgis route --reps with a known unreachable share ----------------------------------------
def test_route_reps_reached_share_and_means_over_reached_runs(capsys, tmp_path):
    table = tmp_path / "reps.csv"
    code, out, _ = run(capsys, "route", *WALL, *POISSON, "--reps", "400", "--seed", "1",
                       "--json", "--table", table, "--progress", "none")  # fmt: skip
    assert code == 0
    res = json.loads(out)
    df = pd.read_csv(table)
    reached = df["status"] == "reached"
    # the construction: reached iff no true disk; cost 10 + 5 n_F, else a partial cost of 5
    assert (reached == (df["n_true"] == 0)).all()
    assert (df.loc[reached, "cost"] == 10 + 5 * df.loc[reached, "n_false"]).all()
    assert (df.loc[~reached, "cost"] == 5).all()
    k, n = int(reached.sum()), len(df)
    assert 0 < k < n and res["reps"] == n == 400
    assert res["reached"] == k and res["unreachable"] == n - k
    assert res["reached_share"] == k / n
    lo, hi = res["reached_share_ci"]
    assert (lo, hi) == pytest.approx(proportion_confint(k, n, method="wilson"), abs=1e-12)
    assert lo < math.exp(-1) < hi  # P(no true disk) for Poisson(1) true disks
    assert res["over"] == "reached runs" and res["composition"] == "independent"
    for key in STATS:  # by hand from the per-rep table: the reached rows only
        assert res[key] == pytest.approx(_stats(df.loc[reached, key]), rel=1e-12)
    assert res["cost"]["mean"] == pytest.approx(10 + 5 * df.loc[reached, "n_false"].mean())
    assert res["cost"]["mean"] != pytest.approx(df["cost"].mean())  # the all-run mean differs
    assert res["unreachable_cost"] == pytest.approx(_stats(df.loc[~reached, "cost"]))


def test_route_reps_human_output_and_run_table(capsys, tmp_path):
    gpkg = tmp_path / "w.gpkg"
    code, out, _ = run(capsys, "route", *WALL, *POISSON, "--reps", "40", "--seed", "1",
                       "--out", gpkg, "--progress", "none")  # fmt: skip
    assert code == 0
    code, js, _ = run(capsys, "route", *WALL, *POISSON, "--reps", "40", "--seed", "1", "--json",
                      "--progress", "none")  # fmt: skip
    res = json.loads(js)
    k = res["reached"]
    lines = out.splitlines()
    assert lines[0].startswith(f"40 realizations: {k} reached the target")
    assert "Wilson 95%" in lines[0] and f"{res['unreachable']} unreachable" in lines[0]
    assert lines[1].startswith(f"over {k} reached runs of 40: cost mean {res['cost']['mean']:.3f}")
    assert lines[2].startswith(f"apart, {res['unreachable']} unreachable runs: partial cost mean")
    assert "composition: independent" in lines
    row = pyogrio.read_dataframe(gpkg, layer="run").iloc[0]
    assert row["composition"] == "independent" and row["stats_over"] == "reached runs"
    assert row["reached"] == k and row["unreachable"] == res["unreachable"]
    assert row["reached_share_lo"] == pytest.approx(res["reached_share_ci"][0])
    assert row["cost_mean"] == pytest.approx(res["cost"]["mean"])
    assert row["unreachable_cost_mean"] == pytest.approx(res["unreachable_cost"]["mean"])


def test_route_reps_where_no_run_reaches(capsys):
    argv = ["route", *WALL, "--n-true", "1", "--n-false", "1", "--reps", "6", "--progress", "none"]
    code, out, _ = run(capsys, *argv, "--json")
    res = json.loads(out)
    assert code == 0 and res["reached"] == 0 and res["unreachable"] == 6
    assert all(res[k] is None for k in STATS) and res["reached_share_ci"][0] == 0.0
    assert res["unreachable_cost"]["q05"] >= 5.0  # one or two disambiguations before the true one
    code, out, _ = run(capsys, *argv)
    assert "over 0 reached runs of 6: no cost statistics" in out


# -- sweeps and the analysis ------------------------------------------------------------------
WALL_DESIGN = {
    "name": "wall", "pattern": "poisson", "composition": "mixed", "mode": "independent",
    "replications": 40, "seed": 4,
    "grid": {"n_true": [1, 2], "n_false": [2, 4]},
    "obstacles": {"radius": 30.0, "cost": 5.0},
    "network": {"size": 11, "source": [5, 10], "target": [5, 0], "window": [1, 1, 9, 9]},
}  # fmt: skip


@pytest.fixture(scope="module")
def wall_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("wall-sweep") / "s"
    run_sweep(Design.from_dict(WALL_DESIGN), out, execution=Execution(backend="serial"))
    return out


def test_sweep_summary_over_reached_rows(wall_sweep):
    rows = read_sweep(wall_sweep)
    reached = rows["status"] == "reached"
    k, n = int(reached.sum()), len(rows)
    assert 0 < k < n == 160
    res = sweep_summary(wall_sweep)
    assert res["rows"] == n and res["reached"] == k and res["unreachable"] == n - k
    assert res["over"] == "reached runs" and res["reached_share"] == k / n
    assert res["reached_share_ci"] == pytest.approx(proportion_confint(k, n, method="wilson"))
    for key in ("cost", "n_disambiguations"):
        x = rows.loc[reached, key].to_numpy(dtype=float)
        assert res[key]["mean"] == pytest.approx(x.mean(), rel=1e-12)
        assert res[key]["sd"] == pytest.approx(x.std(ddof=1), rel=1e-9)
    assert res["unreachable_cost"]["mean"] == pytest.approx(rows.loc[~reached, "cost"].mean())


WALL_TOML = """
name = "wall"
pattern = "poisson"
composition = "mixed"
mode = "independent"
replications = 40
seed = 4
[grid]
n_true = [1, 2]
n_false = [2, 4]
[obstacles]
radius = 30.0
cost = 5.0
[network]
size = 11
source = [5, 10]
target = [5, 0]
window = [1, 1, 9, 9]
"""


def test_sweep_cli_reports_reached_and_unreachable_apart(wall_sweep, capsys, tmp_path):
    design = tmp_path / "wall.toml"
    design.write_text(WALL_TOML)
    argv = ["sweep", design, "--backend", "serial", "--progress", "none"]
    code, out, _ = run(capsys, *argv, "--out", tmp_path / "o", "--json")
    assert code == 0
    res = json.loads(out)
    want = sweep_summary(wall_sweep)  # the same design through the API
    want.pop("runtime")
    assert {k: res[k] for k in want} == want
    code, out, _ = run(capsys, *argv, "--out", tmp_path / "o")  # resumed: nothing to compute
    lines = out.splitlines()
    k, u = want["reached"], want["unreachable"]
    assert f"{k} reached, {u} unreachable" in lines[0]
    assert lines[1].startswith(
        f"over {k} reached runs of 160: cost mean {want['cost']['mean']:.3f}"
    )
    assert lines[2].startswith(f"apart, {u} unreachable runs: partial cost mean")


def test_analysis_sets_unreachable_trials_aside(wall_sweep):
    study = load_study(wall_sweep)
    rows = read_sweep(wall_sweep)
    n_unreachable = int((rows["status"] == "unreachable").sum())
    assert study.unreachable == n_unreachable > 0
    assert len(study.rows) == len(rows) - n_unreachable
    assert (study.rows["status"] == "reached").all()
    assert study.rows["cost"].mean() == pytest.approx(
        rows.loc[rows.status == "reached", "cost"].mean()
    )
    (note,) = study.notes
    assert f"{n_unreachable} of {len(rows)} trials ended unreachable" in note
    assert f"over the {len(study.rows)} reached trials" in note


def test_analysis_report_says_how_many_trials_were_set_aside(wall_sweep, tmp_path, capsys):
    code, out, _ = run(capsys, "analyze", wall_sweep, "--out", tmp_path / "r", "--max-rows",
                       "2000", "--progress", "none")  # fmt: skip
    assert code == 0
    meta = json.loads((tmp_path / "r" / "report.json").read_text(encoding="utf-8"))
    study = load_study(wall_sweep)
    assert meta["unreachable"] == {"wall": study.unreachable}
    assert meta["notes"] == study.notes
    (overview,) = meta["studies"]
    assert overview["rows"] == len(study.rows) and overview["unreachable"] == study.unreachable
    assert overview["over"] == "reached runs"
    assert overview["mean_cost"] == pytest.approx(study.rows["cost"].mean())
    assert study.notes[0] in (tmp_path / "r" / "report.html").read_text(encoding="utf-8")
    assert f"note: {study.notes[0]}" in out
    models = pd.read_csv(tmp_path / "r" / "tables" / "wall_models.csv")
    assert (models["n_total"] == len(study.rows)).all()  # fitted on the reached trials only


def test_analysis_refuses_a_sweep_where_nothing_reached(tmp_path):
    design = dict(WALL_DESIGN, pattern="uniform", grid={"n_true": [1, 2], "n_false": [1]},
                  replications=2)  # fmt: skip
    run_sweep(Design.from_dict(design), tmp_path / "s", execution=Execution(backend="serial"))
    with pytest.raises(AnalysisError, match="ended unreachable"):
        load_study(tmp_path / "s")


# -- the one-pattern default ------------------------------------------------------------------
def test_build_composition_default_is_one_pattern():
    win = og.Window.rectangle(10, 10, 90, 90)
    strauss = {"d": 7.0, "gamma": 0.0}
    comp = build_composition("strauss", win, counts=Counts(n_true=50, n_false=50), params=strauss)
    assert comp.mode == "single" and comp.n_true == 50 and comp.process.n == 100
    ind = build_composition("strauss", win, counts=Counts(n_true=50, n_false=50,
                            mode="independent"), params=strauss)  # fmt: skip
    assert ind.mode == "independent" and ind.true_process.n == ind.false_process.n == 50


def test_route_default_is_one_pattern_and_says_so(capsys, tmp_path):
    argv = ["route", "--pattern", "strauss", "--d", "7", "--gamma", "0", "--n-true", "50",
            "--n-false", "50", "--seed", "2", "--json"]  # fmt: skip
    outs = {}
    for mode in ("single", "independent", None):
        extra = [] if mode is None else ["--composition", mode]
        gpkg = tmp_path / f"{mode}.gpkg"
        code, out, _ = run(capsys, *argv, *extra, "--out", gpkg)
        assert code == 0
        outs[mode] = json.loads(out)
        assert pyogrio.read_dataframe(gpkg, layer="run")["composition"][0] == (mode or "single")
    assert outs[None] == outs["single"] and outs[None]["composition"] == "single"
    assert outs["independent"]["composition"] == "independent"
    # the same through the API: one Strauss(100, 7, 0) pattern, 50 of its points true
    sc = og.paper_scenario()
    comp = og.Composition.mixed_single(og.Strauss(100, 7.0, 0.0), n_true=50)
    field = og.sample_field(sc.window, comp, trial_rng(2, 0))
    assert og.reset_disambiguation(sc.network, field, sc.source, sc.target).summary() == {
        k: v for k, v in outs[None].items() if k != "composition"
    }
    assert outs["independent"]["cost"] != outs["single"]["cost"]


def test_lattice_uniform_default_draws_other_truths_than_0_1_0(capsys, tmp_path):
    """``route --seed 3`` (pinned): the same uniform centres, but the truths are a subset."""
    fields = {}
    for mode in ("single", "independent"):
        gpkg = tmp_path / f"{mode}.gpkg"
        assert run(capsys, "route", "--seed", "3", "--composition", mode, "--out", gpkg)[0] == 0
        fields[mode] = io.read_obstacles(gpkg)
    a, b = fields["single"], fields["independent"]
    np.testing.assert_array_equal(a.centers, b.centers)  # binomial draws in the same order
    assert a.n_true == b.n_true == 25 and not np.array_equal(a.truth, b.truth)


# -- oopgis sample on a real window -----------------------------------------------------------
@pytest.mark.parametrize(("given", "missing"), [([], "--radius and --cost"),
                                                (["--radius", "500"], "--cost"),
                                                (["--cost", "900"], "--radius")])  # fmt: skip
def test_sample_real_window_requires_radius_and_cost(capsys, tmp_path, lee_county, given, missing):
    out = tmp_path / "lee.gpkg"
    code, stdout, err = run(capsys, "sample", "--window-file", lee_county, "--n", "10", *given,
                            "--out", out)  # fmt: skip
    assert code == 2 and stdout == "" and not out.exists()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oopgis: error:")
    assert f"give {missing} in metres" in lines[0] and "UTM zone 16N" in lines[0]


def test_sample_png_map(capsys, tmp_path, lee_county):
    out, png = tmp_path / "lee.gpkg", tmp_path / "lee.png"
    code, stdout, err = run(capsys, "sample", "--window-file", lee_county, "--pattern", "strauss",
                            "--n", "40", "--d", "2000", "--gamma", "0", "--radius", "500",
                            "--cost", "1000", "--out", out, "--png", png)  # fmt: skip
    assert code == 0, err
    assert stdout.strip().splitlines()[-1] == f"wrote {png}"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    field = io.read_obstacles(out)
    assert (field.radius == 500).all() and (field.cost == 1000).all()
    # the lattice keeps its defaults; a bad --png is refused before any work
    code, _, err = run(capsys, "sample", "--n", "5", "--out", tmp_path / "l.gpkg", "--png",
                       tmp_path / "l.jpg")  # fmt: skip
    assert code == 2 and ".png" in err and not (tmp_path / "l.gpkg").exists()


def test_plot_obstacles_draws_disks_to_scale(tmp_path):
    from matplotlib.collections import PatchCollection

    from oopgis.plot import plot_obstacles, save_png

    win = og.Window.rectangle(10, 10, 90, 90)
    comp = og.Composition.mixed_single(og.Uniform(12), n_true=5)
    field = og.sample_field(win, comp, trial_rng(0, 0), radius=4.5)
    fig = plot_obstacles(field, win, title="t")
    ax = fig.axes[0]
    assert ax.get_aspect() == 1.0
    cols = [c for c in ax.collections if isinstance(c, PatchCollection)]
    assert sum(len(c.get_paths()) for c in cols) == 12
    filled = [c for c in cols if len(c.get_facecolor()) and c.get_facecolor()[0][3] > 0]
    dashed = [c for c in cols if c not in filled]
    assert sum(len(c.get_paths()) for c in filled) == 5  # true: filled red
    assert sum(len(c.get_paths()) for c in dashed) == 7  # false: outlines only, dashed
    assert all(c.get_linestyle()[0][1] is not None for c in dashed)
    assert "12 obstacles (5 true, 7 false), radius 4.5" in ax.get_title()
    xmin, xmax = ax.get_xlim()
    assert xmin <= 10 and xmax >= 90
    assert save_png(fig, tmp_path / "f.png").stat().st_size > 10_000
    empty = plot_obstacles(og.ObstacleField.empty(), win)
    assert "0 obstacles" in empty.axes[0].get_title()
