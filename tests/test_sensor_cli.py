"""A calibrated sensor end to end: ``oopgis fit --calibrate --sensor-out``, then ``route`` and
``compare --sensor``: the marks follow the fitted Beta laws, exactly as if given by hand."""

from __future__ import annotations

import json
import warnings

import geopandas as gpd
import numpy as np
import pyogrio
import pytest
import scipy.stats as st
import shapely

from oopgis.cli import main
from oopgis.errors import InputFileError
from oopgis.obstacles import SensorModel
from oopgis.sensor import read_sensor


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    """A layer of 400 obstacles with known truth, marks Beta(5, 3) / Beta(1.5, 4), calibrated."""
    tmp = tmp_path_factory.mktemp("sensor")
    rng = np.random.default_rng(31)
    n = 400
    truth = np.arange(n) < 200
    p = np.where(truth, rng.beta(5.0, 3.0, n), rng.beta(1.5, 4.0, n))
    xy = rng.uniform(12, 88, (n, 2))
    gpd.GeoDataFrame({"truth": truth, "p": p}, geometry=shapely.points(xy),
                     crs="EPSG:32616").to_file(tmp / "obs.gpkg", layer="obstacles")  # fmt: skip
    gpd.GeoDataFrame(geometry=[shapely.box(10, 10, 90, 90)], crs="EPSG:32616").to_file(
        tmp / "w.gpkg"
    )
    argv = ["fit", tmp / "obs.gpkg", "--window", tmp / "w.gpkg", "--nsim", "19", "--calibrate",
            "--sensor-out", tmp / "sensor.json", "--progress", "none"]  # fmt: skip
    code = main([str(a) for a in argv])
    assert code == 0
    return tmp, truth, p


def test_fit_writes_the_maximum_likelihood_beta_laws(calibrated, capsys):
    tmp, truth, p = calibrated
    capsys.readouterr()
    data = json.loads((tmp / "sensor.json").read_text())
    # the oracle: scipy's Beta maximum likelihood on each type's marks
    for key, sel in (("true_beta", truth), ("false_beta", ~truth)):
        a, b, _, _ = st.beta.fit(p[sel], floc=0, fscale=1)
        assert data[key] == pytest.approx([a, b], rel=1e-5)
    assert data["true"]["n"] == 200 and data["from"]["layer"] == "obstacles"
    sensor = read_sensor(tmp / "sensor.json")
    assert sensor == SensorModel(tuple(data["true_beta"]), tuple(data["false_beta"]))


def test_route_with_the_sensor_file_is_route_with_its_numbers(calibrated, capsys, tmp_path):
    tmp, _, _ = calibrated
    data = json.loads((tmp / "sensor.json").read_text())
    tb, fb = (",".join(repr(v) for v in data[k]) for k in ("true_beta", "false_beta"))
    common = ["route", "--n", "60", "--seed", "8", "--progress", "none"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code, a, err = run(capsys, *common, "--sensor", tmp / "sensor.json", "--json",
                           "--out", tmp_path / "a.gpkg")  # fmt: skip
        assert code == 0, err
        code, b, err = run(capsys, *common, "--true-beta", tb, "--false-beta", fb, "--json",
                           "--out", tmp_path / "b.gpkg")  # fmt: skip
        assert code == 0, err
        code, d, _ = run(capsys, *common, "--json")  # the paper's default sensor
    ra, rb = json.loads(a), json.loads(b)
    assert ra.pop("sensor") == {"file": str(tmp / "sensor.json"), "true_beta": data["true_beta"],
                                "false_beta": data["false_beta"]}  # fmt: skip
    assert ra == rb and "sensor" not in json.loads(d)
    oa = pyogrio.read_dataframe(tmp_path / "a.gpkg", layer="obstacles")
    ob = pyogrio.read_dataframe(tmp_path / "b.gpkg", layer="obstacles")
    np.testing.assert_array_equal(oa["p"].to_numpy(), ob["p"].to_numpy())
    run_a = pyogrio.read_dataframe(tmp_path / "a.gpkg", layer="run")
    text = " ".join(str(v) for v in run_a.to_numpy().ravel())
    assert str(tmp / "sensor.json") in text and repr(data["true_beta"][0])[:10] in text


def test_route_marks_follow_the_fitted_laws(calibrated, capsys, tmp_path):
    """Over many sampled obstacles, the marks are Beta(fitted) for each type (KS test)."""
    tmp, _, _ = calibrated
    data = json.loads((tmp / "sensor.json").read_text())
    out = tmp_path / "many.gpkg"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code, _, err = run(capsys, "route", "--n", "400", "--radius", "0.5", "--seed", "3",
                           "--sensor", tmp / "sensor.json", "--out", out)  # fmt: skip
    assert code == 0, err
    obs = pyogrio.read_dataframe(out, layer="obstacles")
    truth = obs["truth"].to_numpy().astype(bool)
    for key, sel in (("true_beta", truth), ("false_beta", ~truth)):
        a, b = data[key]
        assert st.kstest(obs["p"].to_numpy()[sel], st.beta(a, b).cdf).pvalue > 0.01
    # and not the paper's default laws, which differ from the fitted ones
    assert st.kstest(obs["p"].to_numpy()[truth], st.beta(6, 2).cdf).pvalue < 1e-6


def test_compare_with_the_sensor_file(calibrated, capsys, tmp_path):
    tmp, _, _ = calibrated
    data = json.loads((tmp / "sensor.json").read_text())
    tb, fb = (",".join(repr(v) for v in data[k]) for k in ("true_beta", "false_beta"))
    common = ["compare", "--pattern", "uniform n=30", "--pattern", "strauss n=30 d=6 gamma=0",
              "--reps", "3", "--json", "--progress", "none"]  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code, a, err = run(capsys, *common, "--sensor", tmp / "sensor.json",
                           "--out", tmp_path / "c.gpkg")  # fmt: skip
        assert code == 0, err
        code, b, err = run(capsys, *common, "--true-beta", tb, "--false-beta", fb)
        assert code == 0, err
    ja, jb = json.loads(a), json.loads(b)
    assert ja["sensor"]["file"] == str(tmp / "sensor.json") and jb["sensor"]["file"] is None
    assert ja["sensor"]["true_beta"] == data["true_beta"] == jb["sensor"]["true_beta"]
    assert ja["table"] == jb["table"]
    run_c = pyogrio.read_dataframe(tmp_path / "c.gpkg", layer="run")
    assert str(tmp / "sensor.json") in " ".join(str(v) for v in run_c.to_numpy().ravel())


def test_the_whole_fit_summary_is_a_sensor_file(calibrated, capsys, tmp_path):
    tmp, _, _ = calibrated
    code, out, err = run(capsys, "fit", tmp / "obs.gpkg", "--window", tmp / "w.gpkg", "--nsim",
                         "19", "--calibrate", "--json")  # fmt: skip
    assert code == 0, err
    (tmp_path / "summary.json").write_text(out)
    assert read_sensor(tmp_path / "summary.json") == read_sensor(tmp / "sensor.json")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("{", "is not JSON"),
        ('"6,2"', "must hold a JSON object"),
        ('{"false_beta": [2, 6]}', "has no 'true_beta'"),
        ('{"true_beta": [6, 2], "false_beta": [2]}', "false_beta must be two finite numbers"),
        ('{"true_beta": [6, 2], "false_beta": [2, 0]}', "false_beta must be two finite numbers"),
        ('{"true_beta": [true, 2], "false_beta": [2, 6]}', "true_beta must be two"),
        ('{"true_beta": ["6", 2], "false_beta": [2, 6]}', "true_beta must be two"),
    ],
)
def test_malformed_sensor_files_name_the_file_and_the_fault(tmp_path, text, message):
    path = tmp_path / "s.json"
    path.write_text(text)
    with pytest.raises(InputFileError, match=message) as err:
        read_sensor(path)
    assert str(path) in str(err.value) and "\n" not in str(err.value)
