"""oopgis compare: common random numbers, the compare table, compare files, the CLI and GPKG."""

from __future__ import annotations

import itertools
import json
import math
import sys

import numpy as np
import pandas as pd
import pyogrio
import pytest
from scipy import stats
from statsmodels.stats.proportion import proportion_confint

from oopgis import datasets, io
from oopgis.cli import main
from oopgis.errors import InputFileError, InvalidParameterError
from oopgis.experiment import trial_rng
from oopgis.experiment.compare import (
    Placement,
    compare_placements,
    compare_table,
    load_compare,
    parse_placement,
    sample_crn_field,
    unique_labels,
)
from oopgis.obstacles import SensorModel
from oopgis.scenarios import paper_scenario

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


@pytest.fixture(scope="module")
def lattice():
    return paper_scenario()


@pytest.fixture(scope="module")
def aguascalientes():
    return load_compare("aguascalientes-compare")


def _cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


# -- placements --------------------------------------------------------------------------------


def test_parse_placement_label_pattern_and_values(lattice):
    p = parse_placement("regular:strauss n=12 n-true=6 d=7 gamma=0", lattice.window)
    assert p.label == "regular"
    assert p.spec == {"pattern": "strauss", "n": 12, "n_true": 6, "d": 7.0, "gamma": 0.0}
    assert p.composition is not None and p.composition.mode == "single"
    assert p.description == "strauss n=12 n_true=6 d=7 gamma=0"
    base = parse_placement("none", lattice.window)
    assert base.label == "none" and base.composition is None


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("", "must name a pattern"),
        ("strauss n=abc d=5", "n must be an integer"),
        ("strauss n=10 d", "'d' is not key=value"),
        ("strauss n=10 d=5 colour=3", "colour"),
        ("nosuch n=3", "nosuch"),
        ("none n=3", "takes no parameters"),
        ("2bad:uniform n=4", "identifier"),
    ],
)
def test_bad_placement_specs_are_refused(lattice, text, words):
    with pytest.raises(InvalidParameterError, match=words):
        parse_placement(text, lattice.window)


def test_unique_labels_number_repeats():
    a = Placement("uniform", None, {})
    labels = [p.label for p in unique_labels([a, a, Placement("uniform_2", None, {}), a])]
    assert labels == ["uniform", "uniform_3", "uniform_2", "uniform_4"]
    assert len(set(labels)) == 4


# -- common random numbers ---------------------------------------------------------------------


def test_marks_are_shared_by_rank_within_type_across_processes(lattice):
    uni = parse_placement("uniform n_true=8 n_false=12", lattice.window).composition
    reg = parse_placement("strauss n_true=8 n_false=12 d=6 gamma=0", lattice.window).composition
    fa = sample_crn_field(lattice, uni, 11, 4)
    fb = sample_crn_field(lattice, reg, 11, 4)
    assert not np.allclose(fa.centers, fb.centers)  # different patterns ...
    for truth in (True, False):  # ... the same marks, by rank within each type
        np.testing.assert_array_equal(fa.p[fa.truth == truth], fb.p[fb.truth == truth])
    # oracle: the inverse Beta CDF (scipy.stats) of the documented streams' uniforms
    u_true = trial_rng(11, 4, 1).random(8)
    u_false = trial_rng(11, 4, 2).random(12)
    np.testing.assert_allclose(fa.p[fa.truth], stats.beta(6, 2).ppf(u_true), rtol=1e-10)
    np.testing.assert_allclose(fa.p[~fa.truth], stats.beta(2, 6).ppf(u_false), rtol=1e-10)


def test_same_placement_gets_the_same_field_and_another_rep_does_not(lattice):
    comp = parse_placement("uniform n_true=5 n_false=5", lattice.window).composition
    a, b = (sample_crn_field(lattice, comp, 3, 2) for _ in range(2))
    np.testing.assert_array_equal(a.centers, b.centers)
    np.testing.assert_array_equal(a.truth, b.truth)
    np.testing.assert_array_equal(a.p, b.p)
    c = sample_crn_field(lattice, comp, 3, 1)
    assert not np.allclose(a.centers, c.centers)


@pytest.mark.statistical
def test_crn_marks_follow_the_sensor_beta_laws(lattice):
    comp = parse_placement("uniform n_true=40 n_false=40", lattice.window).composition
    sensor = SensorModel((3.0, 5.0), (2.0, 2.0))
    scen = paper_scenario(sensor=sensor)
    fields = [sample_crn_field(scen, comp, 8, r) for r in range(40)]
    p_true = np.concatenate([f.p[f.truth] for f in fields])
    p_false = np.concatenate([f.p[~f.truth] for f in fields])
    assert len(p_true) == len(p_false) == 1600
    assert stats.kstest(p_true, stats.beta(3, 5).cdf).pvalue > 1e-3
    assert stats.kstest(p_false, stats.beta(2, 2).cdf).pvalue > 1e-3


def test_identical_placements_pair_to_zero_and_baseline_is_the_free_path(lattice):
    spec = "uniform n_true=10 n_false=10"
    placements = [
        parse_placement("none", lattice.window),
        parse_placement(f"a:{spec}", lattice.window),
        parse_placement(f"b:{spec}", lattice.window),
    ]
    res = compare_placements(lattice, placements, reps=6, seed=4)
    runs = res.runs
    base = runs[runs.placement == "none"]
    assert (base.cost == 99.0).all() and (base.n_true == 0).all()  # the lattice's s-t distance
    a = runs[runs.placement == "a"].reset_index(drop=True)
    b = runs[runs.placement == "b"].reset_index(drop=True)
    pd.testing.assert_frame_equal(a.drop(columns="placement"), b.drop(columns="placement"))
    t = res.table.set_index("placement")
    assert t.loc["none", "diff_cost_mean"] == 0.0 and t.loc["none", "diff_cost_hi"] == 0.0
    assert t.loc["a", "diff_cost_mean"] == pytest.approx(t.loc["a", "cost_mean"] - 99.0)
    assert t.loc["a", "cost_mean"] == t.loc["b", "cost_mean"]
    assert list(res.first) == ["none", "a", "b"]
    assert res.first["a"].traversal.cost == a.cost.iloc[0]


def test_compare_is_reproducible_and_seed_sensitive(lattice):
    placements = [
        parse_placement("uniform n_true=10 n_false=10", lattice.window),
        parse_placement("strauss n_true=10 n_false=10 d=8 gamma=0", lattice.window),
    ]
    one = compare_placements(lattice, placements, reps=4, seed=9)
    two = compare_placements(lattice, placements, reps=4, seed=9)
    pd.testing.assert_frame_equal(one.runs, two.runs)
    pd.testing.assert_frame_equal(one.table, two.table)
    other = compare_placements(lattice, placements, reps=4, seed=10)
    assert not np.array_equal(one.runs.cost.to_numpy(), other.runs.cost.to_numpy())


def test_compare_placements_refuses_bad_input(lattice):
    p = parse_placement("none", lattice.window)
    with pytest.raises(InvalidParameterError, match="at least one"):
        compare_placements(lattice, [])
    with pytest.raises(InvalidParameterError, match="unique"):
        compare_placements(lattice, [p, p])
    with pytest.raises(InvalidParameterError, match="reps"):
        compare_placements(lattice, [p], reps=0)
    with pytest.raises(InvalidParameterError, match="policy"):
        compare_placements(lattice, [p], policy="nosuch")
    with pytest.raises(InvalidParameterError, match="seed"):
        compare_placements(lattice, [p], seed=-1)


# -- the compare table (against independent computations) -------------------------------------


def _runs():
    rows = []
    ref = [10.0, 12.0, 11.0, 15.0, 9.0]
    alt = [13.0, 11.0, 20.0, 14.0, 30.0]
    alt_status = ["reached", "reached", "unreachable", "reached", "reached"]
    ref_status = ["reached", "reached", "reached", "reached", "unreachable"]
    for rep in range(5):
        for label, cost, status in (("ref", ref, ref_status), ("alt", alt, alt_status)):
            rows.append({"placement": label, "rep": rep, "cost": cost[rep], "length": cost[rep] - 1,
                         "disambiguation_cost": 1.0, "n_disambiguations": rep % 2,
                         "status": status[rep]})  # fmt: skip
    return pd.DataFrame(rows)


def test_compare_table_matches_scipy_and_statsmodels():
    t = compare_table(_runs(), ["ref", "alt"]).set_index("placement")
    alt = np.array([13.0, 11.0, 14.0, 30.0])  # reached runs of alt
    assert t.loc["alt", "cost_mean"] == pytest.approx(alt.mean())
    # bootstrap percentile: between the quantiles of the exact bootstrap distribution (4^4
    # equally likely resamples) on either side of 2.5 % and 97.5 %
    exact = np.array([alt[list(i)].mean() for i in itertools.product(range(4), repeat=4)])
    assert np.quantile(exact, 0.01) <= t.loc["alt", "cost_lo"] <= np.quantile(exact, 0.05)
    assert np.quantile(exact, 0.95) <= t.loc["alt", "cost_hi"] <= np.quantile(exact, 0.99)
    # N_dis 0, 1, 1, 0 (not over-dispersed): Garwood's exact Poisson interval
    assert t.loc["alt", "n_disambiguations_lo"] == pytest.approx(stats.chi2.ppf(0.025, 4) / 8)
    assert t.loc["alt", "n_disambiguations_hi"] == pytest.approx(stats.chi2.ppf(0.975, 6) / 8)
    again = compare_table(_runs(), ["ref", "alt"], seed=0).set_index("placement")
    assert again.equals(t)  # the runs carry no seed: 0, the same resamples
    wlo, whi = proportion_confint(4, 5, method="wilson")
    assert t.loc["alt", "reached"] == 4 and t.loc["alt", "reached_share"] == 0.8
    assert (t.loc["alt", "reached_share_lo"], t.loc["alt", "reached_share_hi"]) == pytest.approx(
        (wlo, whi)
    )
    # paired over reps 0, 1, 3: reached under both (rep 2: alt unreachable, rep 4: ref)
    d = np.array([13.0 - 10.0, 11.0 - 12.0, 14.0 - 15.0])
    dlo, dhi = stats.t.interval(0.95, 2, loc=d.mean(), scale=stats.sem(d))
    assert t.loc["alt", "paired"] == 3
    assert t.loc["alt", "diff_cost_mean"] == pytest.approx(d.mean())
    assert (t.loc["alt", "diff_cost_lo"], t.loc["alt", "diff_cost_hi"]) == pytest.approx((dlo, dhi))
    # unreachable runs apart, never averaged in
    assert t.loc["alt", "unreachable"] == 1 and t.loc["alt", "unreachable_cost_mean"] == 20.0
    assert t.loc["ref", "paired"] == 4 and t.loc["ref", "diff_cost_mean"] == 0.0
    assert (t["over"] == "reached runs").all()


def test_compare_table_single_runs_have_no_interval():
    runs = _runs()
    t = compare_table(runs[runs.rep == 0]).set_index("placement")
    assert t.loc["alt", "cost_mean"] == 13.0
    assert math.isnan(t.loc["alt", "cost_lo"]) and math.isnan(t.loc["alt", "diff_cost_hi"])
    with pytest.raises(InvalidParameterError, match="no runs"):
        compare_table(runs, ["ref", "nosuch"])
    with pytest.raises(InvalidParameterError, match="empty"):
        compare_table(runs.iloc[:0])


# -- compare files -----------------------------------------------------------------------------


def test_shipped_compare_files_are_listed_and_reproduce_the_paper_figure():
    names = datasets.scenarios()
    for name in ("aguascalientes-compare", "auburn-compare", "mobile_bay_minefield-compare"):
        assert name in names
        spec = tomllib.loads(datasets.scenario_file(name).read_text(encoding="utf-8"))
        assert spec["compare"]["placements"] == ["baseline", "clustered", "regular"]
        assert set(spec["compare"]["placements"]) <= set(spec["placements"])
        assert spec["placements"]["baseline"]["pattern"] == "none"
        assert spec["placements"]["clustered"]["pattern"] == "matern"
        assert spec["placements"]["regular"]["pattern"] == "strauss"
        assert spec["compare"]["reps"] == 200
    auburn = tomllib.loads(datasets.scenario_file("auburn-compare").read_text(encoding="utf-8"))
    assert auburn["reference"]["regular_cost"] == 2480.0  # the paper's figure, kept with it


def test_load_compare_of_a_shipped_file(aguascalientes):
    spec = aguascalientes
    assert [p.label for p in spec.placements] == ["baseline", "clustered", "regular"]
    assert spec.reps == 200 and spec.seed == 20250604
    assert spec.placements[0].composition is None


def test_bad_compare_tables_are_refused(tmp_path):
    text = datasets.scenario_file("aguascalientes-compare").read_text(encoding="utf-8")
    cases = [
        ('placements = ["baseline", "clustered", "regular"]', 'placements = ["baseline", "x"]',
         "not in the file's placements"),
        ("reps = 200", "reps = 0", "reps must be a positive integer"),
        ("reps = 200", "reps = 200\ncolour = 1", "unknown \\[compare\\] key"),
    ]  # fmt: skip
    for i, (old, new, words) in enumerate(cases):
        path = tmp_path / f"bad{i}.toml"
        path.write_text(text.replace(old, new), encoding="utf-8")
        with pytest.raises(InputFileError, match=words):
            load_compare(path)


# -- the command -------------------------------------------------------------------------------


def test_cli_compare_aguascalientes_paired_intervals_same_seed_same_table(capsys, tmp_path):
    argv = ["compare", "--scenario", "aguascalientes-compare", "--reps", "25", "--seed", "5",
            "--progress", "none"]  # fmt: skip
    code, out, err = _cli(capsys, *argv, "--json")
    assert code == 0, err
    assert "oopgis: source: node " in err and "snapped onto edge" in err  # where they landed
    first = json.loads(out)
    code, out, _ = _cli(capsys, *argv, "--json")
    assert json.loads(out) == first  # same seed, same table
    rows = {r["placement"]: r for r in first["table"]}
    assert list(rows) == ["baseline", "clustered", "regular"] and first["reps"] == 25
    for label in ("clustered", "regular"):
        r = rows[label]
        assert r["paired"] >= 20
        assert r["diff_cost_lo"] < r["diff_cost_mean"] < r["diff_cost_hi"]
        assert r["cost_lo"] < r["cost_mean"] < r["cost_hi"]
        assert 0 <= r["reached_share_lo"] <= r["reached_share"] <= r["reached_share_hi"] <= 1
    code, out, _ = _cli(capsys, *argv)
    assert code == 0 and "cost - baseline (paired)" in out
    assert "regular" in out and "95% intervals (*)" in out and "bootstrap percentile" in out
    code, out, _ = _cli(capsys, *argv[:-4], "--seed", "6", "--progress", "none", "--json")
    assert json.loads(out)["table"] != first["table"]


def test_cli_compare_writes_gpkg_tables_and_html(capsys, tmp_path):
    out_gpkg, csv, js, html = (tmp_path / n for n in ("c.gpkg", "c.csv", "c.json", "c.html"))
    runs = tmp_path / "runs.parquet"
    code, out, err = _cli(
        capsys, "compare", "--pattern", "none", "--pattern", "uniform n_true=6 n_false=6",
        "--pattern", "regular:strauss n_true=6 n_false=6 d=9 gamma=0", "--reps", "3",
        "--seed", "2", "--out", out_gpkg, "--table", csv, "--runs", runs, "--html", html,
        "--progress", "none",
    )  # fmt: skip
    assert code == 0, err
    layers = io.read_layers(out_gpkg)
    for label in ("none", "uniform", "regular"):
        for base in ("obstacles", "route", "route_legs", "disambiguations"):
            assert f"{label}_{base}" in layers
    assert {"network_edges", "window", "endpoints", "run", "compare", "compare_runs"} <= set(layers)
    table = pd.read_csv(csv)
    stored = pyogrio.read_dataframe(out_gpkg, layer="compare", read_geometry=False)
    assert list(stored.placement) == list(table.placement) == ["none", "uniform", "regular"]
    np.testing.assert_allclose(stored.cost_mean, table.cost_mean)
    assert (table.cost_mean[table.placement == "none"] == 99.0).all()
    route = pyogrio.read_dataframe(out_gpkg, layer="regular_route", read_geometry=False)
    per_run = pd.read_parquet(runs)
    rep0 = per_run[(per_run.placement == "regular") & (per_run.rep == 0)]
    assert route.cost.iloc[0] == pytest.approx(rep0.cost.iloc[0])  # layers hold replicate 0
    styles = pyogrio.read_dataframe(out_gpkg, layer="layer_styles", read_geometry=False)
    assert {"regular_obstacles", "none_route", "network_edges"} <= set(styles.f_table_name)
    assert html.stat().st_size > 100_000 and "<script src" not in html.read_text("utf-8")
    code, _, err = _cli(capsys, "compare", "--pattern", "none", "--pattern", "uniform n=4",
                        "--table", js, "--progress", "none")  # fmt: skip
    assert code == 0, err
    records = json.loads(js.read_text(encoding="utf-8"))
    assert [r["placement"] for r in records] == ["none", "uniform"]
    assert records[1]["cost_lo"] is None  # one replicate: no interval (null, not NaN)


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--pattern", "none"], "at least two placements"),
        (["--pattern", "none", "--pattern", "strauss n=x d=3"], "n must be an integer"),
        (["--placements", "a,b", "--pattern", "none"], "give --scenario"),
        (["--scenario", "aguascalientes-compare", "--placements", "baseline,nosuch"],
         "'nosuch' is not in"),
        (["--pattern", "none", "--pattern", "uniform n=3", "--out", "x.txt"], ".gpkg"),
        (["--pattern", "none", "--pattern", "uniform n=3", "--tiles", "OpenStreetMap"],
         "--tiles is an option of --html"),
        (["--pattern", "none", "--pattern", "uniform n=3", "--reps", "0"], "--reps"),
        (["--pattern", "none", "--pattern", "uniform n=3", "--radius", "-1"], "--radius"),
    ],
)  # fmt: skip
def test_cli_compare_errors_are_one_line_exit_2(capsys, tmp_path, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)
    code, out, err = _cli(capsys, "compare", "--progress", "none", *argv)
    assert code == 2
    errors = [line for line in err.splitlines() if line.startswith("oopgis: error: ")]
    assert len(errors) == 1 and words in errors[0] and err.endswith(errors[0] + "\n")
    assert all(line.startswith("oopgis: ") for line in err.splitlines())  # no traceback
    assert list(tmp_path.iterdir()) == []  # nothing written


# -- the GeoPackage writer ---------------------------------------------------------------------


def test_write_compare_gpkg_refuses_bad_labels_and_mixed_endpoints(lattice, tmp_path):
    placements = [parse_placement(t, lattice.window) for t in ("none", "uniform n=3")]
    res = compare_placements(lattice, placements, reps=1, seed=0)
    runs = {k: (r.field, r.traversal) for k, r in res.first.items()}
    dest = tmp_path / "c.gpkg"
    with pytest.raises(InvalidParameterError, match="identifiers"):
        io.write_compare_gpkg(dest, network=lattice.network, runs={"2x": runs["none"]})
    other = paper_scenario(target=(50.0, 2.0))
    res2 = compare_placements(other, placements[:1], reps=1, seed=0)
    mixed = {"a": runs["none"], "b": (res2.first["none"].field, res2.first["none"].traversal)}
    with pytest.raises(InvalidParameterError, match="different endpoints"):
        io.write_compare_gpkg(dest, network=lattice.network, runs=mixed)
    with pytest.raises(InvalidParameterError, match="at least one"):
        io.write_compare_gpkg(dest, network=lattice.network, runs={})
    assert not dest.exists()


def test_cli_compare_shows_the_file_reference_figures_as_given(capsys, tmp_path):
    text = datasets.scenario_file("aguascalientes-compare").read_text(encoding="utf-8")
    path = tmp_path / "ref.toml"
    path.write_text(text + "\n[reference]\nbaseline_cost = 2067.0\n", encoding="utf-8")
    argv = ["compare", "--scenario", path, "--reps", "1", "--progress", "none"]
    code, out, err = _cli(capsys, *argv, "--json")
    assert code == 0, err
    assert json.loads(out)["reference_figures"] == {"baseline_cost": 2067.0}
    code, out, _ = _cli(capsys, *argv)
    assert "reference figures of the file (to compare with, not computed): baseline_cost 2067" in (
        out
    )
