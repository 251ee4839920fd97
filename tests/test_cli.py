"""The ``oopgis route`` command: JSON contract, outputs, what-if reps and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pandas as pd
import pyogrio
import pytest

import oopgis as og
from oopgis.cli import main
from oopgis.experiment import trial_rng

SINGLE_KEYS = {"cost", "length", "disambiguation_cost", "n_disambiguations", "replans", "status",
               "composition"}  # fmt: skip
STAT_KEYS = {"mean", "sd", "median", "q05", "q95"}


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_single_json_matches_the_api(capsys):
    code, out, err = run(capsys, "route", "--json", "--seed", "11")
    assert code == 0
    res = json.loads(out)
    assert set(res) == SINGLE_KEYS and res.pop("composition") == "single"
    # the same realization through the Python API: rep 0 of seed 11, one pattern of 50 with
    # 25 chosen true (the paper's mixed case, the default)
    sc = og.paper_scenario()
    comp = og.Composition.mixed_single(og.Uniform(50), n_true=25)
    field = og.sample_field(sc.window, comp, trial_rng(11, 0))
    trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
    assert res == trav.summary()
    # --composition independent is the explicit alternative: independent 25 + 25
    code, out, err = run(capsys, "route", "--json", "--seed", "11", "--composition", "independent")
    res = json.loads(out)
    assert res.pop("composition") == "independent"
    comp = og.Composition.independent(og.Uniform(25), og.Uniform(25))
    field = og.sample_field(sc.window, comp, trial_rng(11, 0))
    assert res == og.reset_disambiguation(sc.network, field, sc.source, sc.target).summary()
    assert res["cost"] == pytest.approx(res["length"] + res["disambiguation_cost"], abs=1e-12)


def test_no_obstacles_costs_99(capsys):
    code, out, _ = run(capsys, "route", "--n-true", "0", "--n-false", "0", "--json")
    assert code == 0
    res = json.loads(out)
    assert res["cost"] == 99.0 and res["status"] == "reached" and res["n_disambiguations"] == 0


def test_reps_json_contract_and_table(capsys, tmp_path):
    table = tmp_path / "reps.csv"
    code, out, _ = run(
        capsys, "route", "--reps", "12", "--seed", "3", "--json", "--table", str(table),
        "--n-true", "40", "--n-false", "40", "--progress", "none",
    )  # fmt: skip
    assert code == 0
    res = json.loads(out)
    assert res["reps"] == 12 and isinstance(res["unreachable"], int)
    for key in ("cost", "n_disambiguations"):
        assert set(res[key]) == STAT_KEYS
    df = pd.read_csv(table)
    assert len(df) == 12 and list(df["rep"]) == list(range(12))
    assert res["cost"]["mean"] == pytest.approx(df["cost"].mean())
    assert res["cost"]["sd"] == pytest.approx(df["cost"].std(ddof=1))
    assert res["cost"]["median"] == pytest.approx(df["cost"].median())
    assert res["cost"]["q05"] == pytest.approx(df["cost"].quantile(0.05))
    assert res["n_disambiguations"]["mean"] == pytest.approx(df["n_disambiguations"].mean())
    # rep 0 of the what-if is the single run with the same seed
    code, out, _ = run(
        capsys, "route", "--seed", "3", "--json", "--n-true", "40", "--n-false", "40"
    )
    assert json.loads(out)["cost"] == pytest.approx(df["cost"][0], rel=1e-15)


def test_parquet_table_and_progress_json(capsys, tmp_path):
    table = tmp_path / "reps.parquet"
    code, out, err = run(
        capsys, "route", "--reps", "3", "--table", str(table), "--progress", "json", "--json"
    )
    assert code == 0
    lines = [json.loads(line) for line in err.strip().splitlines()]
    assert [line["done"] for line in lines] == [1, 2, 3] and lines[-1]["progress"] == 1.0
    assert len(pd.read_parquet(table)) == 3


def test_outputs_gpkg_and_png(capsys, tmp_path):
    gpkg, png = tmp_path / "r.gpkg", tmp_path / "r.png"
    code, out, _ = run(capsys, "route", "--out", str(gpkg), "--png", str(png), "--seed", "5")
    assert code == 0 and "wrote" in out
    layers = {name for name, _ in pyogrio.list_layers(gpkg)}
    assert {"network_edges", "window", "obstacles", "route", "route_legs", "disambiguations",
            "endpoints", "run"} <= layers  # fmt: skip
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000


def test_obstacles_from_file_reproduce_the_run(capsys, tmp_path):
    gpkg = tmp_path / "r.gpkg"
    code, out, _ = run(
        capsys, "route", "--out", str(gpkg), "--seed", "8", "--json", "--composition", "single",
        "--n-true", "60", "--n-false", "40",
    )  # fmt: skip
    first = json.loads(out)
    assert first.pop("composition") == "single"
    code, out, _ = run(capsys, "route", "--obstacles", str(gpkg), "--json")
    assert code == 0
    again = json.loads(out)
    assert again.pop("composition") is None and again == first


def test_policies_are_ordered(capsys):
    args = ["route", "--json", "--seed", "2", "--n-true", "50", "--n-false", "50"]
    costs = {}
    for policy in ("rd", "clairvoyant", "optimistic"):
        code, out, _ = run(capsys, *args, "--policy", policy)
        assert code == 0
        costs[policy] = json.loads(out)["cost"]
    assert costs["clairvoyant"] <= costs["rd"] + 1e-9
    assert costs["clairvoyant"] <= costs["optimistic"] + 1e-9


def test_same_seed_same_output(capsys):
    outs = [run(capsys, "route", "--json", "--seed", "21", "--reps", "4")[1] for _ in range(2)]
    assert outs[0] == outs[1]


def _bad_p_file(tmp_path):
    src = tmp_path / "good.gpkg"
    assert main(["route", "--out", str(src)]) == 0
    df = pyogrio.read_dataframe(src, layer="obstacles")
    df.loc[0, "p"] = 1.5
    bad = tmp_path / "badp.gpkg"
    with warnings.catch_warnings():  # the lattice's local frame: no CRS, on purpose
        warnings.filterwarnings("ignore", "'crs' was not provided", UserWarning)
        pyogrio.write_dataframe(df, bad, layer="obstacles")
    return bad


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--radius", "-1"], "radius"),
        (["--cost", "-2"], "cost"),
        (["--n-true", "2000000"], "exceeds the maximum"),
        (["--n-false", "-3"], "n_false"),
        (["--pattern", "strauss", "--n", "10"], "needs d"),
        (["--pattern", "strauss", "--n", "10", "--d", "5", "--gamma", "1.5"], "gamma"),
        (["--pattern", "matern", "--r0", "5"], "needs kappa"),
        (["--pattern", "matern", "--kappa", "5", "--r0", "5", "--n", "7"], "random counts"),
        (["--d", "5"], "do not apply"),
        (["--n", "10", "--n-true", "11"], "do not add up"),
        (["--true-beta", "6"], "--true-beta"),
        (["--false-beta", "a,b"], "--false-beta"),
        (["--true-beta", "0,2"], "true_beta"),
        (["--window", "10,10,5,90"], "xmin < xmax"),
        (["--window", "10,10,90"], "--window"),
        (["--source", "50.5,100"], "not a lattice point"),
        (["--reps", "0"], "--reps"),
        (["--penalty-factor", "-1"], "penalty_factor"),
        (["--pattern", "nope"], "invalid choice"),
        (["--bogus"], "unrecognized"),
        (["--table", "x.csv"], "--table needs --reps"),
    ],
)
def test_bad_input_one_line_exit_2_no_file(capsys, tmp_path, argv, words):
    out_file = tmp_path / "out.gpkg"
    code = main(["route", "--out", str(out_file), *argv])
    _, err = capsys.readouterr()
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oopgis: error:") and words in lines[0]
    assert list(tmp_path.iterdir()) == []  # no partial or temporary file


def test_p_outside_unit_interval_in_obstacle_file(capsys, tmp_path):
    bad = _bad_p_file(tmp_path)
    capsys.readouterr()
    out_file = tmp_path / "out.gpkg"
    code, _, err = run(capsys, "route", "--obstacles", str(bad), "--out", str(out_file))
    assert code == 2 and err.count("\n") == 1 and "[0, 1]" in err
    assert not out_file.exists()


@pytest.mark.parametrize("target", ["missing_dir/out.gpkg", ".", "out.txt"])
def test_unwritable_out(capsys, tmp_path, target):
    path = tmp_path / target
    code, _, err = run(capsys, "route", "--out", str(path))
    assert code == 2 and err.startswith("oopgis: error:") and err.count("\n") == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_real_command_exit_code_and_no_traceback(tmp_path):
    out_file = tmp_path / "x.gpkg"
    proc = subprocess.run(
        [sys.executable, "-m", "oopgis", "route", "--radius", "-1", "--out", str(out_file)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "Traceback" not in proc.stderr
    assert not out_file.exists()


def test_real_command_runs_the_default(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "oopgis", "route", "--json", "--seed", "4"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    res = json.loads(proc.stdout)
    assert set(res) == SINGLE_KEYS and np.isfinite(res["cost"]) and res["cost"] >= 99.0


@pytest.mark.parametrize(
    "argv",
    [
        ["route", "--source", "nan,nan"],
        ["route", "--target", "50,inf"],
        ["route", "--window", "10,10,nan,90"],
    ],
)
def test_non_finite_coordinates_are_refused_in_one_line(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "must be finite numbers" in err[0]
