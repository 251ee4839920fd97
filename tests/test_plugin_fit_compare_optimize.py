"""The plugin's fit, compare and optimize algorithms against ``oopgis fit/compare/optimize``.

Each algorithm runs headless through ``qgis_process`` (the ``qgis`` fixture's profile, as in
``test_qgis_plugin.py``) on small inputs, and its outputs are compared with the same command
run directly (``helpers.oopgis_json``): the same JSON numbers, the same table and layers.
"""

from __future__ import annotations

import csv
import json
import subprocess

import pyogrio
import pytest
from helpers import QGIS_PROCESS, data_file, oopgis_json, run_cancelled, run_oopgis
from test_qgis_plugin import END, START, _point, qgis_run, streets  # noqa: F401 (fixture)

#: every test here starts QGIS (qgis_process)
pytestmark = [pytest.mark.slow, pytest.mark.qgis]

#: a small search on the paper's lattice: six candidates, eight certifying replications
SEARCH = {"PATTERN": "strauss", "N": 10, "SEARCH": "d=1:15 gamma=0:1", "TRIALS": 6,
          "BATCH": 3, "MIN_REPS": 2, "MAX_REPS": 4, "STARTUP": 3, "TOP": 2,
          "CERTIFY_REPS": 8, "SEED": 1}  # fmt: skip
SEARCH_CLI = ("optimize", "--pattern", "strauss", "--n", 10, "--search", "d=1:15", "gamma=0:1",
              "--trials", 6, "--batch", 3, "--min-reps", 2, "--max-reps", 4, "--startup", 3,
              "--top", 2, "--certify-reps", 8, "--seed", 1)  # fmt: skip


@pytest.fixture(scope="module")
def observed(tmp_path_factory):
    """Sampled obstacles in Lee County (``oopgis sample``), marks under other field names.

    Returns the GeoPackage oopgis wrote (layers points and window) and a copy of its points
    whose truth and mark fields are called ``blocks`` (yes/no text) and ``prob``.
    """
    folder = tmp_path_factory.mktemp("observed")
    code, _, err = run_oopgis(
        "sample", "--window-file", data_file("boundaries/lee_county_al.geojson"),
        "--n-true", 20, "--n-false", 20, "--radius", 300, "--cost", 100, "--seed", 3,
        "--out", "sample.gpkg", cwd=folder,
    )  # fmt: skip
    assert code == 0, err
    gpkg = folder / "sample.gpkg"
    points = pyogrio.read_dataframe(gpkg, layer="points")
    blocks = ["yes" if truth else "no" for truth in points["truth"]]
    renamed = points.assign(blocks=blocks, prob=points["p"])
    renamed = renamed.drop(columns=["truth", "p"])
    marks = folder / "marks.gpkg"
    pyogrio.write_dataframe(renamed, marks, layer="observed")
    return gpkg, marks


def _summary(result):
    """The oopgis JSON summary an algorithm returned."""
    return json.loads(result["results"]["JSON"])


def test_fit_obstacles_matches_oopgis_fit(qgis, tmp_path, observed):
    gpkg, marks = observed
    png, sensor = tmp_path / "l.png", tmp_path / "sensor.json"
    _, result, _ = qgis_run(
        qgis, "fit_obstacles", INPUT=f"{marks}|layername=observed",
        WINDOW=f"{gpkg}|layername=window", NSIM=19, SEED=1, CALIBRATE="true",
        TRUTH_FIELD="blocks", P_FIELD="prob", OUTPUT_PNG=png, OUTPUT_SENSOR=sensor,
    )  # fmt: skip
    ref_sensor = tmp_path / "ref_sensor.json"
    ref = oopgis_json("fit", gpkg, "--layer", "points", "--window", gpkg, "--window-layer",
                      "window", "--nsim", 19, "--seed", 1, "--calibrate", "--sensor-out",
                      ref_sensor)  # fmt: skip
    got = _summary(result)
    assert got.pop("input")["features"] == ref.pop("input")["features"] == 40
    assert got == ref  # the same tests, fits, verdict and calibration
    out = result["results"]
    assert out["VERDICT"] == ref["verdict"] and out["RUNNER_UP"] == ref["runner_up"]
    assert out["CSR_P_VALUE"] == ref["csr_test"]["p_value"] and out["N"] == 40
    assert json.loads(out["P_VALUES"]) == ref["p_values"]
    params = json.loads(out["PARAMETERS"])
    assert params["strauss"]["gamma"] == ref["strauss"]["gamma"]
    assert params["matern"]["parents"] == ref["matern"]["parents"]
    best = json.loads(out["BEST_PARAMETERS"])
    assert best == params[ref["verdict"]] and best
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    written, expected = json.loads(sensor.read_text()), json.loads(ref_sensor.read_text())
    assert written["true"] == expected["true"] and written["false"] == expected["false"]


@pytest.mark.filterwarnings("ignore:the window is the points' convex hull")  # the reference's
def test_fit_without_a_window_uses_the_convex_hull(qgis, observed):
    gpkg, _ = observed
    _, result, _ = qgis_run(qgis, "fit_obstacles", INPUT=f"{gpkg}|layername=points", NSIM=19,
                            SEED=2, OUTPUT_PNG="")  # fmt: skip
    ref = oopgis_json("fit", gpkg, "--layer", "points", "--hull", "--nsim", 19, "--seed", 2)
    assert any("convex hull" in line for line in result["log"]["info"]), result["log"]
    got = _summary(result)
    assert got["input"]["window"] == ref["input"]["window"] == "convex hull"
    assert got["window_area"] == ref["window_area"] and got["p_values"] == ref["p_values"]
    assert "OUTPUT_PNG" not in result["results"]  # left empty: no figure


def test_compare_placements_matches_oopgis_compare(qgis, tmp_path):
    table = tmp_path / "compare.csv"
    patterns = "none\nregular:strauss n=10 d=10 gamma=0"
    _, result, _ = qgis_run(qgis, "compare_placements", PATTERNS=patterns, REPS=3, SEED=2,
                            OUTPUT=table)  # fmt: skip
    ref = oopgis_json("compare", "--pattern", "none", "--pattern",
                      "regular:strauss n=10 d=10 gamma=0", "--reps", 3, "--seed", 2)  # fmt: skip
    assert _summary(result) == ref
    out = result["results"]
    assert out["REFERENCE"] == "none" and out["PLACEMENTS_DONE"] == "none,regular"
    assert out["REPS_DONE"] == 3 and out["SEED_USED"] == 2
    means = {r["placement"]: r["cost_mean"] for r in ref["table"]}
    assert json.loads(out["COST_MEANS"]) == means
    with table.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["placement"] for r in rows] == ["none", "regular"]
    for row, expected in zip(rows, ref["table"], strict=True):
        for key in ("cost_mean", "cost_lo", "cost_hi", "diff_cost_mean", "reached_share_lo"):
            assert float(row[key]) == pytest.approx(expected[key], rel=1e-12), key
        assert int(row["reached"]) == expected["reached"]


def test_compare_placements_defaults_run(qgis):
    """The defaults (as a dialog opens): the baseline against 20 uniform disks."""
    _, result, _ = qgis_run(qgis, "compare_placements", REPS=2, OUTPUT="TEMPORARY_OUTPUT")
    ref = oopgis_json("compare", "--pattern", "none", "--pattern", "uniform n=20", "--reps", 2)
    assert _summary(result)["table"] == ref["table"]


def test_optimize_placement_matches_oopgis_optimize(qgis, tmp_path):
    obstacles, trace = tmp_path / "obstacles.gpkg", tmp_path / "trace.csv"
    _, result, _ = qgis_run(qgis, "optimize_placement", **SEARCH, OUTPUT_OBSTACLES=obstacles,
                            OUTPUT_ROUTE=tmp_path / "route.gpkg", OUTPUT_TRACE=trace)  # fmt: skip
    ref_gpkg = tmp_path / "ref.gpkg"
    ref = oopgis_json(*SEARCH_CLI, "--out", ref_gpkg)
    got = _summary(result)
    for key in ("problem", "certificate", "navigator"):
        assert got[key] == ref[key], key
    assert got["worst_case"]["cost"] == ref["worst_case"]["cost"]
    assert got["search"]["evaluations"] == ref["search"]["evaluations"] == 6
    out = result["results"]
    best = ref["certificate"]["best"]
    assert json.loads(out["BEST_PARAMETERS"]) == best["params"]
    assert out["BEST_D"] == best["params"]["d"] and out["BEST_GAMMA"] == best["params"]["gamma"]
    assert (out["BEST_VALUE"], [out["BEST_LOW"], out["BEST_HIGH"]]) == (
        best["value"],
        best["interval"],
    )
    assert out["VS_UNIFORM"] == ref["certificate"]["vs_uniform"]["value"]
    assert out["WORST_COST"] == ref["worst_case"]["cost"]
    names = [n for n, _ in pyogrio.list_layers(obstacles) if n != "layer_styles"]
    mine = pyogrio.read_dataframe(obstacles, layer=names[0])
    theirs = pyogrio.read_dataframe(ref_gpkg, layer="obstacles")
    assert len(mine) == len(theirs) == 10
    assert sorted(mine["x"]) == sorted(theirs["x"]) and sorted(mine["truth"]) == sorted(
        theirs["truth"]
    )
    assert trace.read_text().count("\n") >= 7  # a header and the six candidates


def test_optimize_placement_on_a_street_layer_matches_oopgis_optimize(qgis, streets):  # noqa: F811
    """The network of RD route (a line layer, endpoints in EPSG:4326), distances in metres."""
    _, result, _ = qgis_run(
        qgis, "optimize_placement", INPUT=streets, START_POINT=_point(START),
        END_POINT=_point(END), RADIUS=40, COST=60, ON_NETWORK="true", PATTERN="strauss", N=8,
        SEARCH="d=50:400 gamma=0:1", TRIALS=4, BATCH=2, MIN_REPS=2, MAX_REPS=2, STARTUP=2,
        TOP=2, CERTIFY_REPS=6, SEED=3, OUTPUT_OBSTACLES="TEMPORARY_OUTPUT",
    )  # fmt: skip
    ref = oopgis_json(
        "optimize", "--lines", streets, f"--from={START[0]},{START[1]}",
        f"--to={END[0]},{END[1]}", "--radius", 40, "--cost", 60, "--on-network", "--pattern",
        "strauss", "--n", 8, "--search", "d=50:400", "gamma=0:1", "--trials", 4, "--batch", 2,
        "--min-reps", 2, "--max-reps", 2, "--startup", 2, "--top", 2, "--certify-reps", 6,
        "--seed", 3,
    )  # fmt: skip
    got = _summary(result)
    for key in ("certificate", "navigator"):
        assert got[key] == ref[key], key
    assert got["problem"]["radius"] == 40 and got["problem"]["source"] == ref["problem"]["source"]
    assert result["results"]["BEST_VALUE"] == ref["certificate"]["best"]["value"]


@pytest.mark.parametrize(
    ("alg", "params", "message"),
    [
        ("optimize_placement", {"PATTERN": "strauss", "N": 10, "SEARCH": "d=1:15"}, "GAMMA"),
        ("optimize_placement",
         {"PATTERN": "strauss", "N": 10, "D": 3, "GAMMA": 0.5, "SEARCH": "d=1:15"},
         "both searched and fixed"),
        ("compare_placements", {"PLACEMENTS": "baseline", "OUTPUT": "TEMPORARY_OUTPUT"},
         "SCENARIO"),
    ],
)  # fmt: skip
def test_bad_parameters_are_refused_before_running(qgis, alg, params, message):
    code, _, text = qgis_run(qgis, alg, check=False, **params)
    assert code != 0 and message in text, text
    assert "oopgis optimize" not in text and "oopgis compare" not in text  # never ran


def test_cancelling_optimize_stops_the_search(qgis, tmp_path, plugin_path):
    """Cancel at the first progress line of a search of 100000 candidates: the child ends."""
    out = tmp_path / "cancelled.gpkg"
    call = (
        "'oopgis:optimize_placement', {'PATTERN': 'strauss', 'N': 10, 'SEARCH': "
        "'d=1:15 gamma=0:1', 'TRIALS': 100000, 'BATCH': 2, 'OUTPUT_OBSTACLES': sys.argv[2]}"
    )
    lines = run_cancelled(qgis, tmp_path, plugin_path, "--trials=100000", call, out)
    assert lines.get("RESULT", "").startswith("Cancelled"), lines["output"]
    assert float(lines["ELAPSED"]) < 60  # 100000 candidates take far longer
    assert lines["ALIVE"] == "[]"
    assert not out.exists()


def test_fit_help_describes_its_outputs(qgis):
    done = subprocess.run([QGIS_PROCESS, "--json", "help", "oopgis:fit_obstacles"], env=qgis,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    info = json.loads(done.stdout)
    params = info["parameters"]
    assert params["INPUT"]["raw_definition"]["parameter_type"] == "source"
    assert params["TRUTH_FIELD"]["raw_definition"]["parameter_type"] == "field"
    assert params["OUTPUT_PNG"]["raw_definition"]["parameter_type"] == "fileDestination"
    assert {"VERDICT", "BEST_PARAMETERS", "JSON"} <= set(info["outputs"])
