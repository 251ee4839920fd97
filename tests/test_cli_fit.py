"""The ``oopgis fit`` command: both input kinds, outputs, and one-line errors."""

from __future__ import annotations

import json
import warnings

import geopandas as gpd
import numpy as np
import pyogrio
import pytest
import shapely

from oopgis.cli import main
from oopgis.processes import Strauss
from oopgis.window import Window


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def sampled(tmp_path_factory):
    """An oopgis GeoPackage of a hard-core Strauss pattern (``oopgis sample``)."""
    path = tmp_path_factory.mktemp("fit") / "s.gpkg"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code = main(["sample", "--pattern", "strauss", "--n", "100", "--d", "7", "--gamma", "0",
                     "--seed", "4", "--out", str(path)])  # fmt: skip
    assert code == 0
    return path


def test_fit_on_an_oopgis_geopackage(capsys, sampled, tmp_path):
    out = tmp_path / "fit.gpkg"
    code, stdout, err = run(
        capsys, "fit", sampled, "--window", sampled, "--window-layer", "window", "--nsim", "19",
        "--out", out, "--png-l", tmp_path / "l.png", "--png-profile", tmp_path / "p.png",
        "--json", "--calibrate", "--scenario", "lattice", "--reps", "3",
    )  # fmt: skip
    assert code == 0, err
    s = json.loads(stdout, parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))
    assert s["n"] == 100 and s["input"]["layer"] == "obstacles"
    assert s["strauss"]["se_log_gamma"] is None  # a hard core has no standard error
    assert s["input"]["centres"] == "disk centroids"
    assert s["verdict"] == "strauss" and s["csr_test"]["p_value"] <= 0.05
    assert s["strauss"]["hard_core"] and 7.0 <= s["strauss"]["r"] < 7.6
    assert s["matern"]["kappa_convention"].startswith("parents per unit area")
    assert s["sensor"]["true"]["n"] == 50 and s["sensor"]["false"]["n"] == 50
    assert "clarity" in s and s["runner_up"] != s["verdict"]
    rec = s["recommendation"]
    assert rec["regime"] == "regular" and rec["strategy"].startswith("Strauss regularity")
    assert rec["verdict"]["model"] == "strauss" and rec["uniform"]["summary"]["reps"] == 3
    assert rec["verdict"]["cost_mean"] > 99.0  # the obstacle-free lattice costs exactly 99
    layers = set(pyogrio.list_layers(out)[:, 0])
    assert {
        "window",
        "observed_points",
        "envelopes",
        "layer_styles",
        "strauss_profile",
        "fit_summary",
    } <= layers
    env = pyogrio.read_dataframe(out, layer="envelopes")
    assert set(env["model"]) == {"csr", "strauss", "matern", "thomas"}
    assert len(pyogrio.read_dataframe(out, layer="observed_points")) == 100
    assert (tmp_path / "l.png").stat().st_size > 0 and (tmp_path / "p.png").stat().st_size > 0


def test_fit_on_a_geographic_point_layer(capsys, tmp_path):
    utm = "EPSG:32616"
    win = Window.rectangle(650_000, 3_600_000, 652_000, 3_602_000, crs=utm)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        xy = np.asarray(Strauss(80, 120.0, 0.0).sample(win, np.random.default_rng(2)))
    pts = gpd.GeoDataFrame(geometry=shapely.points(xy), crs=utm).to_crs("EPSG:4326")
    pts.to_file(tmp_path / "hazards.geojson", driver="GeoJSON")
    poly = gpd.GeoDataFrame(geometry=[win.geometry.buffer(1.0)], crs=utm).to_crs("EPSG:4326")
    poly.to_file(tmp_path / "area.geojson", driver="GeoJSON")
    code, stdout, err = run(capsys, "fit", tmp_path / "hazards.geojson", "--window",
                            tmp_path / "area.geojson", "--nsim", "19", "--json")  # fmt: skip
    assert code == 0, err
    s = json.loads(stdout)
    assert "UTM zone 16N" in s["input"]["projected"] and s["n"] == 80
    assert s["window_area"] == pytest.approx(2002.0**2, rel=1e-3)
    assert s["verdict"] == "strauss" and 110 < s["strauss"]["r"] < 140
    # the human summary names the projection
    code, stdout, _ = run(capsys, "fit", tmp_path / "hazards.geojson", "--window",
                          tmp_path / "area.geojson", "--nsim", "19")  # fmt: skip
    assert code == 0 and "projected" in stdout and "verdict strauss" in stdout


@pytest.mark.parametrize(
    ("opts", "how"), [(["--hull"], "convex hull"), (["--buffer", "2"], "buffered by 2")]
)
@pytest.mark.filterwarnings("default:the window is the points")
def test_estimated_window_warns(capsys, sampled, opts, how):
    """The CLI shows the warning as one ``oopgis: warning:`` line once the fit has succeeded."""
    code, stdout, err = run(capsys, "fit", sampled, *opts, "--nsim", "19", "--json")
    assert code == 0, err
    assert how in json.loads(stdout)["input"]["window"]
    (line,) = [x for x in err.splitlines() if x.startswith("oopgis: warning:")]
    assert "the window is the points' convex hull" in line and how in line


@pytest.mark.parametrize(
    ("make", "message"),
    [
        ("two", "at least 3 points"),
        ("nowindow", "no window"),
        ("outside", "outside the window"),
        ("missing", "does not exist"),
        ("nsim", "cannot reject at 5 %"),
        ("nocrs", "declare no CRS"),
    ],
)
def test_bad_inputs_are_one_line_errors(capsys, tmp_path, make, message):
    win = gpd.GeoDataFrame(geometry=[shapely.box(0, 0, 100, 100)], crs="EPSG:32616")
    win.to_file(tmp_path / "w.gpkg", layer="w")
    xy = {"two": [(10, 10), (20, 20)], "outside": [(10, 10), (20, 20), (150, 50)]}.get(
        make, [(10, 10), (20, 20), (30, 40)]
    )
    crs = None if make == "nocrs" else "EPSG:32616"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pyogrio: writing a layer without CRS
        gpd.GeoDataFrame(geometry=shapely.points(xy), crs=crs).to_file(tmp_path / "p.gpkg")
    args = ["fit", tmp_path / ("nope.gpkg" if make == "missing" else "p.gpkg")]
    if make != "nowindow":
        args += ["--window", tmp_path / "w.gpkg"]
    out = tmp_path / "out.gpkg"
    nsim = "9" if make == "nsim" else "19"
    code, stdout, err = run(capsys, *args, "--nsim", nsim, "--out", out)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oopgis: error:") and message in lines[0]
    assert not out.exists()


def test_human_output_of_a_clustered_pattern(capsys, tmp_path):
    """A clustered pattern's Strauss fit has gamma > 1 and no Wald interval: said, not a crash."""
    path = tmp_path / "matern.gpkg"
    code = main(["sample", "--pattern", "matern", "--kappa", "6", "--r0", "5", "--mu", "16",
                 "--seed", "2", "--out", str(path)])  # fmt: skip
    assert code == 0
    capsys.readouterr()
    code, stdout, err = run(capsys, "fit", path, "--window", path, "--window-layer", "window",
                            "--nsim", "19")  # fmt: skip
    assert code == 0, err
    assert "Strauss: r = " in stdout and "verdict" in stdout
    assert "no interval: the sandwich variance is not positive" in stdout  # gamma > 1 here


def test_progress_json_reports_every_stage(capsys, sampled):
    code, stdout, err = run(capsys, "fit", sampled, "--window", sampled, "--window-layer",
                            "window", "--nsim", "19", "--nboot", "4", "--scenario", "lattice",
                            "--reps", "2", "--json", "--progress", "json")  # fmt: skip
    assert code == 0, err
    lines = [json.loads(line) for line in err.splitlines() if line.startswith("{")]
    stages = {}
    for rec in lines:
        stages.setdefault(rec["stage"], []).append(rec)
    assert list(stages) == ["envelopes", "bootstrap", "recommendation"]
    # 4 tests of 19 patterns and the 3 fits; 3 models x 4 replicates; verdict strauss, runner-up
    # and uniform: reps x the distinct models
    s = json.loads(stdout)
    distinct = len({s["verdict"], s["runner_up"], "csr"})
    for name, total in (("envelopes", 4 * 19 + 3), ("bootstrap", 12),
                        ("recommendation", 2 * distinct)):  # fmt: skip
        recs = stages[name]
        assert {r["total"] for r in recs} == {total}
        done = [r["done"] for r in recs]
        assert done == sorted(done) and done[-1] == total and recs[-1]["progress"] == 1.0
    code, _, err = run(capsys, "fit", sampled, "--window", sampled, "--window-layer", "window",
                       "--nsim", "19", "--nboot", "2", "--progress", "none")  # fmt: skip
    assert code == 0 and err == ""
