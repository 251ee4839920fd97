"""``oopgis sample`` and the pattern options of ``oopgis route`` (Strauss, Matérn, Thomas).

Oracles: the same fields and traversals computed through the Python API (``build_composition``,
``sample_field``, ``trial_rng``, ``traverse``/``realize``), GeoPackage contents read back with
pyogrio, and close pairs / point-in-window recomputed from the written layers.
"""

from __future__ import annotations

import json
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pyogrio
import pyproj
import pytest
import shapely

import oopgis as og
from oopgis import io
from oopgis import summaries as S
from oopgis.cli import main
from oopgis.errors import HardCoreWarning
from oopgis.experiment import realize, summarize, traverse, trial_rng
from oopgis.obstacles import build_composition, composition_from_mapping

SINGLE_KEYS = {"cost", "length", "disambiguation_cost", "n_disambiguations", "replans", "status",
               "composition"}  # fmt: skip
TRAVERSAL_KEYS = SINGLE_KEYS - {"composition"}
STAT_KEYS = {"mean", "sd", "median", "q05", "q95"}
STRAUSS_DIAG = {"proposals", "accepted", "acceptance", "close_pairs", "start", "start_failures"}
SAMPLE_LAYERS = {"points", "obstacles", "window", "run"}
STRAUSS_60 = ["--pattern", "strauss", "--n", "60", "--d", "9", "--gamma", "0"]


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _features(path: Path) -> dict[str, int]:
    return {name: pyogrio.read_info(path, layer=name)["features"] for name, _ in
            pyogrio.list_layers(path)}  # fmt: skip


def _api_field(window, seed, pattern_kw, **field_kw):
    kw = dict(pattern_kw)
    comp = composition_from_mapping(kw.pop("pattern"), window, kw)
    return og.sample_field(window, comp, trial_rng(seed, 0), **field_kw)


# == oopgis sample ==============================================================================
def test_sample_strauss_writes_the_layers_and_the_diagnostics(capsys, tmp_path):
    out = tmp_path / "s.gpkg"
    code, stdout, err = run(capsys, "sample", *STRAUSS_60, "--seed", 4, "--out", out, "--json")
    assert code == 0, err
    res = json.loads(stdout)
    assert {"n", "n_true", "n_false", *STRAUSS_DIAG, "hard_core_reached"} <= set(res)
    assert not any(k.endswith("trace") for k in res)
    assert res["n"] == 60 and res["n_true"] == 30 and res["n_false"] == 30
    assert res["proposals"] == 60 * 1000  # the hard-core default budget
    assert res["close_pairs"] == 0 and res["hard_core_reached"] is True
    assert 0 < res["accepted"] <= res["proposals"]
    # the layers and their feature counts
    assert {name for name, _ in pyogrio.list_layers(out)} == SAMPLE_LAYERS | {"layer_styles"}
    counts = _features(out)
    assert counts == {"points": 60, "obstacles": 60, "window": 1, "run": 1, "layer_styles": 3}
    pts = pyogrio.read_dataframe(out, layer="points")
    xy = shapely.get_coordinates(pts.geometry.values)
    assert S.close_pairs(xy, 9.0) == 0
    assert int(pts["truth"].sum()) == res["n_true"]
    assert ((xy >= 10) & (xy <= 90)).all()
    win = pyogrio.read_dataframe(out, layer="window").geometry.iloc[0]
    assert win.equals(shapely.box(10, 10, 90, 90))
    table = pyogrio.read_dataframe(out, layer="run")
    assert table["pattern"][0] == "strauss" and int(table["seed"][0]) == 4
    assert int(table["diag_close_pairs"][0]) == 0 and int(table["diag_proposals"][0]) == 60_000
    # the same field as the Python API's
    field = _api_field(og.Window.rectangle(10, 10, 90, 90), 4,
                       {"pattern": "strauss", "n": 60, "d": 9.0, "gamma": 0.0})  # fmt: skip
    back = io.read_obstacles(out)
    np.testing.assert_array_equal(back.centers, field.centers)
    np.testing.assert_array_equal(back.truth, field.truth)
    np.testing.assert_array_equal(back.p, field.p)
    assert back.crs is None  # the local frame of the lattice


def test_sample_human_output(capsys, tmp_path):
    out = tmp_path / "h.gpkg"
    code, stdout, _ = run(capsys, "sample", *STRAUSS_60, "--out", out)
    assert code == 0
    lines = stdout.strip().splitlines()
    assert lines[0].startswith("60 obstacles (30 true)") and "close_pairs 0" in lines[0]
    assert lines[-1] == f"wrote {out}"


@pytest.mark.parametrize(
    ("argv", "pattern_kw"),
    [
        (["--pattern", "matern", "--kappa", "6", "--r0", "10", "--mu", "10", "--true-share", "0.3"],
         {"pattern": "matern", "kappa": 6.0, "r0": 10.0, "mu": 10.0, "true_share": 0.3}),
        (["--pattern", "thomas", "--kappa", "4", "--sigma", "3"],
         {"pattern": "thomas", "kappa": 4.0, "sigma": 3.0}),
        (["--pattern", "strauss", "--n-true", "20", "--n-false", "30", "--d", "6", "--gamma",
          "0.4", "--composition", "independent"],
         {"pattern": "strauss", "n_true": 20, "n_false": 30, "d": 6.0, "gamma": 0.4,
          "mode": "independent"}),
        (["--pattern", "strauss", "--n-true", "20", "--n-false", "30", "--d", "6", "--gamma",
          "0.4"],
         {"pattern": "strauss", "n_true": 20, "n_false": 30, "d": 6.0, "gamma": 0.4,
          "mode": "single"}),
    ],
    ids=["matern", "thomas", "strauss-independent", "strauss-single-default"],
)  # fmt: skip
def test_sample_other_patterns(capsys, tmp_path, argv, pattern_kw):
    out = tmp_path / "c.gpkg"
    code, stdout, err = run(capsys, "sample", *argv, "--seed", 9, "--out", out, "--json")
    assert code == 0, err
    res = json.loads(stdout)
    field = _api_field(og.Window.rectangle(10, 10, 90, 90), 9, pattern_kw)
    assert res["n"] == len(field) and res["n_true"] == field.n_true
    assert res["n_true"] + res["n_false"] == res["n"]
    counts = _features(out)
    assert counts["points"] == counts["obstacles"] == res["n"]
    np.testing.assert_array_equal(io.read_obstacles(out).centers, field.centers)
    if pattern_kw["pattern"] == "matern":
        # round half up of the share; the cluster diagnostics are reported
        assert res["n_true"] == int(np.floor(0.3 * res["n"] + 0.5))
        assert {"parents", "offspring"} <= set(res) and res["offspring"] >= res["n"]
    if pattern_kw.get("mode") == "independent":  # independent patterns: diagnostics per type
        assert res["n_true"] == 20 and res["n_false"] == 30
        assert {"true_close_pairs", "false_close_pairs", "true_proposals"} <= set(res)
    if pattern_kw.get("mode") == "single":  # the default: one pattern of 50, 20 of them true
        assert res["n_true"] == 20 and res["n_false"] == 30
        assert "close_pairs" in res and "true_close_pairs" not in res


def test_sample_window_file_is_projected_to_utm(capsys, tmp_path, lee_county):
    # lee_county (conftest): data/boundaries/lee_county_al.geojson; missing, the test fails
    src = lee_county
    out = tmp_path / "lee.gpkg"
    argv = ["sample", "--window-file", src, "--pattern", "strauss", "--n", "40", "--d", "2000",
            "--gamma", "0", "--radius", "300", "--cost", "600", "--seed", 2, "--out", out,
            "--json"]  # fmt: skip
    code, stdout, err = run(capsys, *argv)
    assert code == 0, err
    res = json.loads(stdout)
    assert res["n"] == 40 and res["close_pairs"] == 0 and res["hard_core_reached"] is True
    for layer in ("points", "obstacles", "window"):
        crs = pyproj.CRS.from_user_input(pyogrio.read_info(out, layer=layer)["crs"])
        assert crs.to_epsg() == 32616, (layer, crs.name)
    assert "UTM zone 16N" in pyogrio.read_dataframe(out, layer="run")["crs"][0]
    counts = _features(out)
    assert counts["points"] == counts["obstacles"] == 40
    # the points lie in the county (metres: 1,600 km², hundreds of km from the origin)
    win = pyogrio.read_dataframe(out, layer="window").geometry.iloc[0]
    assert 1.4e9 < win.area < 1.8e9
    xy = shapely.get_coordinates(pyogrio.read_dataframe(out, layer="points").geometry.values)
    assert shapely.contains_xy(win, xy[:, 0], xy[:, 1]).all()
    assert S.close_pairs(xy, 2000.0) == 0
    assert io.read_obstacles(out).crs.to_epsg() == 32616
    # route runs on the paper's lattice (a local frame): a UTM field is refused, in one line
    code, stdout, err = run(capsys, "route", "--obstacles", out, "--json")
    assert code == 2 and stdout == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oopgis: error:"), err
    assert "UTM zone 16N" in lines[0] and "local" in lines[0]


def test_sample_round_trips_through_route(capsys, tmp_path):
    out = tmp_path / "rt.gpkg"
    assert run(capsys, "sample", *STRAUSS_60, "--seed", 3, "--out", out)[0] == 0
    code, stdout, err = run(capsys, "route", "--obstacles", out, "--json")
    assert code == 0, err
    from_file = json.loads(stdout)
    assert set(from_file) == SINGLE_KEYS and from_file["status"] == "reached"
    assert from_file.pop("composition") is None  # obstacles from a file: nothing sampled
    # route samples the same field for the same seed (rep 0 of trial_rng(seed)) ...
    code, stdout, _ = run(capsys, "route", *STRAUSS_60, "--seed", 3, "--json")
    sampled = json.loads(stdout)
    assert code == 0 and sampled.pop("composition") == "single" and sampled == from_file
    # ... and the Python API traverses it to the same result
    sc = og.paper_scenario()
    field = _api_field(sc.window, 3, {"pattern": "strauss", "n": 60, "d": 9.0, "gamma": 0.0})
    assert traverse(sc, field).summary() == from_file


# == oopgis route with patterns ================================================================
def test_route_strauss_json_is_deterministic(capsys):
    outs = []
    for seed in (5, 5, 6, 7):
        code, stdout, err = run(capsys, "route", *STRAUSS_60, "--seed", seed, "--json")
        assert code == 0, err
        outs.append(json.loads(stdout))
    assert outs[0] == outs[1]
    assert set(outs[0]) == SINGLE_KEYS and outs[0]["cost"] >= 99.0
    assert outs[0]["cost"] == pytest.approx(
        outs[0]["length"] + outs[0]["disambiguation_cost"], abs=1e-9
    )
    assert len({o["cost"] for o in outs[1:]}) > 1  # other seeds, other fields


def test_route_matern_reps_contract(capsys):
    argv = ["route", "--pattern", "matern", "--kappa", "6", "--r0", "10", "--mu", "10",
            "--reps", "5", "--seed", "12", "--json", "--progress", "none"]  # fmt: skip
    code, stdout, err = run(capsys, *argv)
    assert code == 0, err
    res = json.loads(stdout)
    assert res["reps"] == 5 and isinstance(res["unreachable"], int) and res["unreachable"] >= 0
    for key in ("cost", "n_disambiguations"):
        assert set(res[key]) >= STAT_KEYS
        assert res[key]["q05"] <= res[key]["median"] <= res[key]["q95"]
    assert res["cost"]["q05"] >= 99.0 - 1e-9
    # the same realizations through the API: rep i seeded by trial_rng(seed, i)
    sc = og.paper_scenario()
    comp = build_composition("matern", sc.window, params={"kappa": 6.0, "r0": 10.0, "mu": 10.0})
    rows = [realize(sc, comp, trial_rng(12, i)).traversal.summary() for i in range(5)]
    import pandas as pd

    want = summarize(pd.DataFrame(rows))
    assert res["cost"] == pytest.approx(want["cost"])
    assert res["n_disambiguations"] == pytest.approx(want["n_disambiguations"])
    assert res["unreachable"] == want["unreachable"]
    code, again, _ = run(capsys, *argv)
    assert again == stdout


def test_route_thomas_runs(capsys):
    code, stdout, err = run(capsys, "route", "--pattern", "thomas", "--kappa", "6", "--sigma", "4",
                            "--true-share", "0.8", "--json", "--seed", "1")  # fmt: skip
    assert code == 0, err
    assert set(json.loads(stdout)) == SINGLE_KEYS


def test_route_unpackable_hard_core_warns_in_process(capsys):
    argv = ["route", "--pattern", "strauss", "--n", "100", "--d", "15", "--gamma", "0", "--json"]
    # the CLI shows a warning as one note line (held until the inputs are checked)
    with warnings.catch_warnings():
        warnings.simplefilter("always", HardCoreWarning)  # the suite makes warnings errors
        code, stdout, err = run(capsys, *argv)
    assert code == 0 and set(json.loads(stdout)) == SINGLE_KEYS
    warned = [line for line in err.splitlines() if line.startswith("oopgis: warning:")]
    assert len(warned) == 1 and "hard core was not reached" in warned[0], err


# == bad pattern parameters ====================================================================
BAD = [
    (["--pattern", "strauss", "--n", "10", "--d", "5", "--gamma", "1.5"], "gamma"),
    (["--pattern", "strauss", "--n", "10", "--d", "5", "--gamma", "-0.2"], "gamma"),
    (["--pattern", "strauss", "--n", "10", "--d", "-5", "--gamma", "0.5"], "d must"),
    (["--pattern", "strauss", "--n", "10", "--gamma", "0.5"], "needs d"),
    (["--pattern", "strauss", "--n", "10", "--d", "5"], "needs d"),
    (["--pattern", "strauss", "--n", "10", "--d", "5", "--gamma", "0", "--proposals", "-1"],
     "proposals"),
    (["--pattern", "strauss", "--n", "-4", "--d", "5", "--gamma", "0"], "n must"),
    (["--pattern", "strauss", "--n", "10", "--d", "5", "--gamma", "0", "--r0", "3"],
     "do not apply"),
    (["--pattern", "matern", "--kappa", "6", "--r0", "0"], "r0"),
    (["--pattern", "matern", "--kappa", "6", "--r0", "-2"], "r0"),
    (["--pattern", "matern", "--kappa", "-6", "--r0", "10"], "kappa"),
    (["--pattern", "matern", "--kappa", "6", "--r0", "10", "--mu", "-1"], "mu"),
    (["--pattern", "matern", "--r0", "10"], "needs kappa"),
    (["--pattern", "matern", "--kappa", "6"], "needs r0"),
    (["--pattern", "matern", "--kappa", "6", "--r0", "10", "--n", "20"], "random counts"),
    (["--pattern", "matern", "--kappa", "6", "--r0", "10", "--true-share", "1.5"], "true_share"),
    (["--pattern", "matern", "--kappa", "6", "--r0", "10", "--gamma", "0.5"], "do not apply"),
    (["--pattern", "thomas", "--kappa", "6"], "needs sigma"),
    (["--pattern", "thomas", "--kappa", "6", "--sigma", "0"], "sigma"),
    (["--pattern", "thomas", "--kappa", "6", "--sigma", "2", "--r0", "5"], "do not apply"),
    (["--pattern", "uniform", "--d", "5"], "do not apply"),
    (["--pattern", "strauss", "--n", "10", "--d", "5", "--gamma", "abc"], "--gamma"),
    (["--pattern", "voronoi"], "invalid choice"),
]  # fmt: skip


@pytest.mark.parametrize("command", ["sample", "route"])
@pytest.mark.parametrize(("argv", "words"), BAD, ids=[" ".join(a[1:]) for a, _ in BAD])
def test_bad_pattern_parameters_one_line_exit_2_no_file(capsys, tmp_path, command, argv, words):
    out = tmp_path / "out.gpkg"
    code, stdout, err = run(capsys, command, "--out", out, *argv)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oopgis: error:"), err
    assert words in lines[0], lines[0]
    assert stdout == ""
    assert list(tmp_path.iterdir()) == []  # no output, no temporary file


def test_sample_window_file_missing(capsys, tmp_path):
    out = tmp_path / "out.gpkg"
    code, _, err = run(capsys, "sample", "--window-file", tmp_path / "nope.geojson", "--out", out)
    assert code == 2 and err.count("\n") == 1 and err.startswith("oopgis: error:")
    assert "does not exist" in err and not out.exists()


# == the real command ==========================================================================
def _real(*argv, cwd):
    return subprocess.run(
        [sys.executable, "-m", "oopgis", *map(str, argv)],
        capture_output=True, text=True, timeout=300, cwd=cwd,
    )  # fmt: skip


def test_real_command_sample_exit_codes(tmp_path):
    ok = tmp_path / "ok.gpkg"
    proc = _real("sample", *STRAUSS_60, "--seed", "4", "--out", ok, "--json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert json.loads(proc.stdout)["n"] == 60 and ok.exists()
    bad = tmp_path / "bad.gpkg"
    proc = _real("sample", "--pattern", "matern", "--kappa", "6", "--r0", "-1", "--out", bad,
                 cwd=tmp_path)  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr.startswith("oopgis: error:") and proc.stderr.count("\n") == 1
    assert "Traceback" not in proc.stderr and proc.stdout == "" and not bad.exists()


def test_real_command_hard_core_warning_is_one_line(tmp_path):
    proc = _real("route", "--pattern", "strauss", "--n", "100", "--d", "15", "--gamma", "0",
                 "--json", cwd=tmp_path)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("oopgis: warning:") and "hard core" in lines[0]
    assert set(json.loads(proc.stdout)) == SINGLE_KEYS
