"""The QGIS Processing plugin (qgis_plugin/oopgis_qgis), run headless through ``qgis_process``.

Every algorithm runs as ``qgis_process.bin run oopgis:... -- PARAM=value`` in a throw-away
profile (HOME, XDG_RUNTIME_DIR), with ``QGIS_PLUGINPATH`` pointing at the plugin folder that
``qgis_plugin/build_zip.py --dir`` builds for the session (``metadata.txt`` is generated there)
and the oopgis command passed through ``OOPGIS_COMMAND`` (this interpreter's ``oopgis`` script
unless set). Without QGIS the tests skip, or fail when ``CI`` is set.
"""

from __future__ import annotations

import importlib.metadata
import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pyogrio
import pytest
import shapely
from helpers import OOPGIS, QGIS_PROCESS, data_file, oopgis_json, run_cancelled, run_oopgis

#: every test here starts QGIS (qgis_process) at least once
pytestmark = [pytest.mark.slow, pytest.mark.qgis]

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
#: The plugin's sources (``oopgis_qgis/`` with ``metadata.txt.in``) and ``build_zip.py``.
PLUGIN_SOURCE = ROOT / "qgis_plugin"
BUILD = PLUGIN_SOURCE / "build_zip.py"
VERSION = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["version"]
# endpoints on the Aguascalientes streets (lon, lat; those of data/scenarios/aguascalientes.toml,
# 43 m and 79 m from their nodes, within the default 250 m snap limit)
START = (-102.2790, 21.8740)
END = (-102.2645, 21.8640)


def qgis_run(env, alg, check=True, **params):
    """``qgis_process.bin --json run oopgis:ALG -- K=V ...``: (returncode, parsed JSON, text)."""
    argv = [QGIS_PROCESS, "--json", "run", f"oopgis:{alg}", "--"]
    argv += [f"{k}={v}" for k, v in params.items()]
    done = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=300)
    text = done.stdout + done.stderr
    try:
        result = json.loads(done.stdout)
    except ValueError:
        result = None
    if check:
        assert done.returncode == 0 and result is not None, text
    return done.returncode, result, text


def cli(*args):
    """``oopgis ARGS --json``: the JSON summary (run in this process, see ``run_oopgis``)."""
    return oopgis_json(*args)


def _point(lonlat):
    return f"{lonlat[0]!r},{lonlat[1]!r} [EPSG:4326]"


@pytest.fixture(scope="module")
def streets(tmp_path_factory):
    """A street line layer (GeoPackage 1.3, UTM 13N) of the Aguascalientes OSM extract."""
    import geopandas as gpd

    from oopgis.sources import network_from_osm_file

    net = network_from_osm_file(data_file("osm/aguascalientes.osm.bz2"))
    df = gpd.GeoDataFrame({"length": net.length}, geometry=list(net.geometry), crs=net.crs)
    path = tmp_path_factory.mktemp("streets") / "aguascalientes_streets.gpkg"
    pyogrio.write_dataframe(df, path, layer="streets", dataset_options={"VERSION": "1.3"})
    return path


@pytest.fixture(scope="module")
def agu_window(tmp_path_factory, streets):
    """A window polygon (EPSG:4326 GeoPackage) in the middle of the street layer."""
    import geopandas as gpd

    xmin, ymin, xmax, ymax = pyogrio.read_info(streets)["total_bounds"]
    dx, dy = (xmax - xmin) / 4, (ymax - ymin) / 4
    box = shapely.box(xmin + dx, ymin + dy, xmax - dx, ymax - dy)
    df = gpd.GeoDataFrame({"name": ["centre"]}, geometry=[box], crs="EPSG:32613").to_crs(4326)
    path = tmp_path_factory.mktemp("window") / "window.gpkg"
    pyogrio.write_dataframe(df, path, layer="window", dataset_options={"VERSION": "1.3"})
    return path


def _layer(path):
    """``(info, frame)`` of an output GeoPackage's layer (beside its layer_styles table)."""
    names = [name for name, _ in pyogrio.list_layers(path) if name != "layer_styles"]
    assert len(names) == 1, names
    return pyogrio.read_info(path, layer=names[0]), pyogrio.read_dataframe(path, layer=names[0])


def _default_style(path):
    """The QML of the default style an output GeoPackage stores for its layer."""
    import sqlite3

    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
        rows = db.execute("SELECT f_table_name, styleQML FROM layer_styles "
                          "WHERE useAsDefault").fetchall()  # fmt: skip
    ((table, qml),) = rows
    return table, qml


OBSTACLE_FIELDS = {"x", "y", "radius", "truth", "p", "cost"}
#: the layer outputs of rd_route
OUTPUTS = ("OUTPUT", "OUTPUT_LEGS", "OUTPUT_OBSTACLES", "OUTPUT_DISAMBIGUATIONS",
           "OUTPUT_ENDPOINTS")  # fmt: skip


def test_provider_lists_its_algorithms(qgis):
    done = subprocess.run([QGIS_PROCESS, "list"], env=qgis, capture_output=True, text=True,
                          timeout=120)  # fmt: skip
    for alg in ("sample_obstacles", "rd_route", "what_if", "fit_obstacles", "compare_placements",
                "optimize_placement"):  # fmt: skip
        assert f"oopgis:{alg}" in done.stdout


def test_sample_obstacles_in_a_county_matches_the_cli(qgis, tmp_path):
    lee = data_file("boundaries/lee_county_al.geojson")
    out = tmp_path / "lee_obstacles.gpkg"
    _, res, _ = qgis_run(qgis, "sample_obstacles", INPUT=lee, PATTERN="strauss", N_TRUE=20,
                         N_FALSE=20, D=2000, GAMMA=0, RADIUS=500, COST=900, SEED=4,
                         OUTPUT=out)  # fmt: skip
    assert res["results"]["COUNT"] == 40
    info, df = _layer(out)
    assert info["features"] == 40 and info["geometry_type"] == "Polygon"
    assert info["crs"] == "EPSG:32616"  # Lee County, AL: UTM 16N
    assert OBSTACLE_FIELDS <= set(df.columns)
    assert df["truth"].astype(bool).sum() == 20 and (df["radius"] == 500).all()
    assert (df["cost"] == 900).all() and df["p"].between(0, 1).all()
    ref = tmp_path / "ref.gpkg"
    code, _, err = run_oopgis("sample", "--window-file", lee, "--pattern", "strauss",
                              "--n-true", 20, "--n-false", 20, "--d", 2000, "--gamma", 0,
                              "--radius", 500, "--cost", 900, "--seed", 4,
                              "--out", ref)  # fmt: skip
    assert code == 0, err
    expected = pyogrio.read_dataframe(ref, layer="obstacles")
    assert list(df["x"]) == list(expected["x"]) and list(df["p"]) == list(expected["p"])
    assert json.loads(res["results"]["JSON"])["n"] == 40


def test_a_cluster_pattern_matches_the_cli(qgis, tmp_path):
    """matern (kind ``cluster`` in patterns.json): random counts, so no --n-true/--n-false."""
    lee = data_file("boundaries/lee_county_al.geojson")
    out = tmp_path / "lee_matern.gpkg"
    _, res, _ = qgis_run(qgis, "sample_obstacles", INPUT=lee,
                         PATTERN="matern", KAPPA=6, R0=3000, MU=4,
                         TRUE_SHARE=0.25, RADIUS=300, COST=60, SEED=7, OUTPUT=out)  # fmt: skip
    ref = tmp_path / "ref.gpkg"
    code, summary, err = run_oopgis("sample", "--window-file", lee, "--pattern", "matern",
                                    "--kappa", 6, "--r0", 3000, "--mu", 4, "--true-share", 0.25,
                                    "--radius", 300, "--cost", 60, "--seed", 7, "--out", ref,
                                    "--json")  # fmt: skip
    assert code == 0, err
    assert json.loads(res["results"]["JSON"]) == json.loads(summary)
    df = _layer(out)[1]
    expected = pyogrio.read_dataframe(ref, layer="obstacles")
    assert res["results"]["COUNT"] == len(expected) > 0
    assert list(df["x"]) == list(expected["x"]) and list(df["truth"]) == list(expected["truth"])


def test_rd_route_matches_oopgis_route(qgis, tmp_path, streets):
    outs = {k: tmp_path / f"{k.lower()}.gpkg" for k in OUTPUTS}
    _, res, _ = qgis_run(qgis, "rd_route", INPUT=streets, START_POINT=_point(START),
                         END_POINT=_point(END), RADIUS=40, COST=60, N_TRUE=15, N_FALSE=15,
                         ON_NETWORK="true", SEED=2, **outs)  # fmt: skip
    ref = cli("route", "--lines", streets, f"--from={START[0]},{START[1]}",
              f"--to={END[0]},{END[1]}", "--radius", 40, "--cost", 60, "--n-true", 15,
              "--n-false", 15, "--on-network", "--seed", 2)  # fmt: skip
    results = res["results"]
    assert results["TRAVEL_COST"] == pytest.approx(ref["cost"], rel=1e-12)
    assert results["N_DISAMBIGUATIONS"] == ref["n_disambiguations"] > 0
    assert results["STATUS"] == ref["status"]
    assert json.loads(results["JSON"]) == ref
    assert any("oopgis summary" in line for line in res["log"]["info"])
    counts = {}
    for key, path in outs.items():
        info, df = _layer(path)
        assert info["crs"] == "EPSG:32613", key  # Aguascalientes: UTM 13N
        counts[key] = info["features"]
    assert counts["OUTPUT"] == 1 and counts["OUTPUT_LEGS"] >= 1
    assert counts["OUTPUT_OBSTACLES"] == 30
    assert counts["OUTPUT_DISAMBIGUATIONS"] == ref["n_disambiguations"]
    assert counts["OUTPUT_ENDPOINTS"] == 2
    obstacles = _layer(outs["OUTPUT_OBSTACLES"])[1]
    assert OBSTACLE_FIELDS | {"disambiguated", "outcome"} <= set(obstacles.columns)
    styles = {key: _default_style(path) for key, path in outs.items()}  # saved as defaults
    assert "RuleRenderer" in styles["OUTPUT_OBSTACLES"][1]
    assert {table for table, _ in styles.values()} == {_layer(p)[0]["layer_name"]
                                                       for p in outs.values()}  # fmt: skip
    route = _layer(outs["OUTPUT"])[1]
    assert route.geometry.iloc[0].geom_type in ("LineString", "MultiLineString")


def test_rd_route_reads_its_network_back_from_the_cache(qgis, tmp_path, streets):
    cache = tmp_path / "cache"
    params = dict(INPUT=streets, START_POINT=_point(START), END_POINT=_point(END), RADIUS=40,
                  COST=60, N_TRUE=5, N_FALSE=5, SEED=3, CACHE=cache)  # fmt: skip
    costs, stamps = [], []
    for i in range(2):
        _, res, _ = qgis_run(qgis, "rd_route", OUTPUT=tmp_path / f"r{i}.gpkg", **params)
        costs.append(res["results"]["TRAVEL_COST"])
        (entry,) = cache.glob("network-*.npz")  # the lines' network, built once
        (kept,) = cache.glob("inputs/*/*.gpkg")  # the lines, kept once under their digest
        stamps.append((entry.stat().st_mtime_ns, kept.stat().st_mtime_ns))
    assert stamps[0] == stamps[1]  # the second run wrote nothing: it read the network back
    assert costs[0] == costs[1]
    # no cache folder: nothing kept, the same route
    _, res, _ = qgis_run(qgis, "rd_route", OUTPUT=tmp_path / "plain.gpkg",
                         **{**params, "CACHE": ""})  # fmt: skip
    assert res["results"]["TRAVEL_COST"] == costs[0]
    assert len(list(cache.glob("network-*.npz"))) == 1


def test_sampled_obstacle_layer_feeds_rd_route(qgis, tmp_path, streets, agu_window):
    obstacles = tmp_path / "agu_obstacles.gpkg"
    qgis_run(qgis, "sample_obstacles", INPUT=agu_window, PATTERN="uniform", N_TRUE=12, N_FALSE=12,
             RADIUS=60, COST=80, SEED=5, OUTPUT=obstacles)  # fmt: skip
    info, df = _layer(obstacles)
    assert info["features"] == 24 and info["crs"] == "EPSG:32613"
    outs = {k: tmp_path / f"{k.lower()}.gpkg" for k in OUTPUTS}
    _, res, _ = qgis_run(qgis, "rd_route", INPUT=streets, START_POINT=_point(START),
                         END_POINT=_point(END), OBSTACLES=obstacles, SEED=1, **outs)  # fmt: skip
    ref = cli("route", "--lines", streets, f"--from={START[0]},{START[1]}",
              f"--to={END[0]},{END[1]}", "--obstacles", obstacles, "--obstacles-layer",
              pyogrio.list_layers(obstacles)[0][0], "--radius", 25, "--cost", 60,
              "--seed", 1)  # fmt: skip
    assert res["results"]["TRAVEL_COST"] == pytest.approx(ref["cost"], rel=1e-12)
    assert _layer(outs["OUTPUT_OBSTACLES"])[0]["features"] == 24
    routed = _layer(outs["OUTPUT_OBSTACLES"])[1]
    assert sorted(routed["x"]) == sorted(df["x"])  # the given field, not a sampled one


def test_rd_route_on_a_raster(qgis, tmp_path):
    bay = tmp_path / "mobile_bay_landmask.tif"  # a copy: QGIS writes a .aux.xml beside it
    shutil.copy(data_file("rasters/mobile_bay_landmask.tif"), bay)
    outs = {k: tmp_path / f"{k.lower()}.gpkg" for k in OUTPUTS}
    _, res, _ = qgis_run(qgis, "rd_route", RASTER=bay, PASSABLE="0", RADIUS=1500, COST=3000,
                         N_TRUE=8, N_FALSE=8, ON_NETWORK="true", SEED=1, **outs)  # fmt: skip
    ref = cli("route", "--raster", bay, "--passable", 0, "--radius", 1500, "--cost", 3000,
              "--n-true", 8, "--n-false", 8, "--on-network", "--seed", 1)  # fmt: skip
    assert res["results"]["TRAVEL_COST"] == pytest.approx(ref["cost"], rel=1e-12)
    assert _layer(outs["OUTPUT_OBSTACLES"])[0]["features"] == 16
    crs = _layer(outs["OUTPUT"])[0]["crs"]
    assert crs == _layer(outs["OUTPUT_OBSTACLES"])[0]["crs"] and crs.startswith("EPSG:326")


def test_what_if_table_and_statistics(qgis, tmp_path, streets):
    table = tmp_path / "what_if.gpkg"
    html = tmp_path / "what_if.html"
    _, res, _ = qgis_run(qgis, "what_if", INPUT=streets, START_POINT=_point(START),
                         END_POINT=_point(END), RADIUS=40, COST=60, N_TRUE=15, N_FALSE=15,
                         ON_NETWORK="true", SEED=2, REPS=25, OUTPUT=table,
                         OUTPUT_HTML=html)  # fmt: skip
    ref = cli("route", "--lines", streets, f"--from={START[0]},{START[1]}",
              f"--to={END[0]},{END[1]}", "--radius", 40, "--cost", 60, "--n-true", 15,
              "--n-false", 15, "--on-network", "--seed", 2, "--reps", 25)  # fmt: skip
    info, df = _layer(table)
    assert info["features"] == 25 and info["geometry_type"] is None
    assert {"rep", "cost", "length", "disambiguation_cost", "n_disambiguations", "replans",
            "status"} <= set(df.columns)  # fmt: skip
    assert df["cost"].dtype.kind == "f" and df["n_disambiguations"].dtype.kind == "i"
    results = res["results"]
    assert results["REPS_DONE"] == 25 and results["UNREACHABLE"] == ref["unreachable"]
    assert results["COST_MEAN"] == pytest.approx(ref["cost"]["mean"], rel=1e-12)
    assert results["COST_Q95"] == pytest.approx(ref["cost"]["q95"], rel=1e-12)
    reached = df["status"] == "reached"  # the statistics are over the reached runs
    assert df.loc[reached, "cost"].mean() == pytest.approx(ref["cost"]["mean"], rel=1e-9)
    assert (df["status"] == "unreachable").sum() == ref["unreachable"]
    assert any(line.startswith("cost: mean") for line in res["log"]["info"])
    # the reached share and its Wilson interval, as the CLI computes them
    assert results["REACHED"] == ref["reached"] == reached.sum()
    assert results["REACHED_SHARE"] == pytest.approx(ref["reached_share"], rel=1e-12)
    low, high = ref["reached_share_ci"]
    assert results["REACHED_SHARE_LOW"] == pytest.approx(low, rel=1e-12)
    assert results["REACHED_SHARE_HIGH"] == pytest.approx(high, rel=1e-12)
    assert results["REACHED_SHARE_LOW"] <= results["REACHED_SHARE"] <= high
    report = html.read_text()
    assert "<svg" in report and f"{100 * results['REACHED_SHARE']:.1f}%" in report
    assert report.count("<rect") == 20  # the histogram's bins


def _provider_version(env):
    """The provider's ``versionInfo()``, as ``qgis_process --json help`` reports it."""
    done = subprocess.run([QGIS_PROCESS, "--json", "help", "oopgis:rd_route"], env=env,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    return json.loads(done.stdout)["provider_details"]["version"]


def test_the_provider_reports_the_oopgis_version(qgis, tmp_path):
    """QGIS logs ``versionInfo()`` as "oopgis version: ...": the version, not the path."""
    assert _provider_version(qgis) == importlib.metadata.version("oopgis") == VERSION
    missing = tmp_path / "no" / "oopgis"
    assert _provider_version(dict(qgis, OOPGIS_COMMAND=str(missing))) == (
        f"unknown ({missing}, from the environment variable OOPGIS_COMMAND: not found)"
    )
    path = os.pathsep.join(p for p in qgis["PATH"].split(os.pathsep)
                           if not (Path(p) / "oopgis").exists())  # fmt: skip
    env = {k: v for k, v in qgis.items() if k != "OOPGIS_COMMAND"}
    assert _provider_version(dict(env, PATH=path)) == "unknown (oopgis on PATH: not found)"
    broken = tmp_path / "oopgis"  # a command that fails: its exit status, no version
    broken.write_text("#!/bin/sh\nexit 3\n")
    broken.chmod(0o755)
    assert _provider_version(dict(qgis, OOPGIS_COMMAND=str(broken))) == (
        f"unknown ({broken}: oopgis failed: exit status 3)"
    )


def test_the_run_log_shows_the_command_path(qgis, tmp_path):
    """The path of the oopgis command stays in the log: the command line starts with it."""
    lee = data_file("boundaries/lee_county_al.geojson")
    argv = [QGIS_PROCESS, "run", "oopgis:sample_obstacles", "--", f"INPUT={lee}",
            f"OUTPUT={tmp_path / 'o.gpkg'}"]  # fmt: skip
    done = subprocess.run(argv, env=qgis, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert [line for line in done.stdout.splitlines() if line.startswith(f"{OOPGIS} sample ")]


def test_missing_oopgis_is_a_clear_error(qgis, tmp_path, streets):
    env = dict(qgis, OOPGIS_COMMAND=str(tmp_path / "no" / "oopgis"))
    code, _, text = qgis_run(env, "rd_route", check=False, INPUT=streets,
                             OUTPUT=tmp_path / "r.gpkg")  # fmt: skip
    assert code != 0
    assert "was not found" in text and "OOPGIS_COMMAND" in text
    assert "Traceback" not in text


def test_incomplete_pattern_is_refused_before_running(qgis, tmp_path, streets):
    code, _, text = qgis_run(
        qgis, "rd_route", check=False, INPUT=streets, PATTERN="strauss", D=50,
        OUTPUT=tmp_path / "r.gpkg",
    )  # strauss without GAMMA  # fmt: skip
    assert code != 0 and "The strauss process needs GAMMA." in text
    assert text.count("needs GAMMA") == 1 and "Traceback" not in text
    assert "oopgis route" not in text  # checkParameterValues refused it: nothing ran
    assert not (tmp_path / "r.gpkg").exists()


def test_failing_oopgis_reports_its_error_line_once(qgis, tmp_path, streets):
    far = (START[0] - 0.05, START[1])  # about 5 km west of the streets
    code, _, text = qgis_run(
        qgis, "rd_route", check=False, INPUT=streets, START_POINT=_point(far),
        OUTPUT=tmp_path / "r.gpkg",
    )  # fmt: skip
    status, _, err = run_oopgis("route", "--lines", streets, f"--from={far[0]},{far[1]}",
                                "--radius=25.0", "--cost=60.0", "--progress=none")  # fmt: skip
    line = err.strip().splitlines()[-1]
    assert status == 2 and line.startswith("oopgis: error: ")
    detail = line[len("oopgis: error: ") :]
    assert code != 0 and f"oopgis failed: {detail}" in text
    # as often as qgis_process shows a native algorithm's error (the report and the failure):
    # the plugin logs no copy of its own
    argv = [QGIS_PROCESS, "--json", "run", "native:randomextract", "--", f"INPUT={streets}",
            "METHOD=0", "NUMBER=100000", f"OUTPUT={tmp_path / 'x.gpkg'}"]  # fmt: skip
    native = subprocess.run(argv, env=qgis, capture_output=True, text=True, timeout=120)
    native_text = native.stdout + native.stderr
    shown = native_text.count("Selected number is greater than feature count")
    assert native.returncode != 0 and shown >= 1
    assert text.count(detail) == shown and "Traceback" not in text
    assert not (tmp_path / "r.gpkg").exists()


def test_cancelling_what_if_kills_the_process(qgis, tmp_path, streets, plugin_path):
    """In QGIS's own interpreter: cancel at the first progress report of a long what-if."""
    out = tmp_path / "cancelled.gpkg"
    call = (
        "'oopgis:what_if', {'INPUT': sys.argv[2], 'RADIUS': 40, 'COST': 60, 'N_TRUE': 15, "
        "'N_FALSE': 15, 'ON_NETWORK': True, 'SEED': 2, 'REPS': 100000, 'OUTPUT': sys.argv[3]}"
    )
    lines = run_cancelled(qgis, tmp_path, plugin_path, "--reps=100000", call, streets, out)
    assert lines.get("RESULT", "").startswith("Cancelled"), lines["output"]
    assert float(lines["ELAPSED"]) < 30  # 100000 realizations take far longer
    assert lines["ALIVE"] == "[]"
    assert not out.exists()


def _check_metadata(meta: str) -> None:
    assert "hasProcessingProvider=yes" in meta and "qgisMinimumVersion=3.22" in meta
    assert "qgisMaximumVersion=4.99" in meta
    assert f"\nversion={VERSION}\n" in meta and "@VERSION@" not in meta  # pyproject's version
    import configparser

    general = configparser.ConfigParser()
    general.read_string(meta)
    general = general["general"]
    for key in (
        "name",
        "qgisMinimumVersion",
        "description",
        "about",
        "version",
        "author",
        "email",
        "tracker",
        "repository",
    ):  # what plugins.qgis.org requires
        assert general.get(key), key
    for key in ("homepage", "tracker", "repository"):
        assert general[key].startswith("https://"), key
    assert general["email"] != "oopgis@localhost" and "@" in general["email"]


def test_build_zip(tmp_path):
    out = tmp_path / "oopgis_qgis.zip"
    done = subprocess.run([sys.executable, str(BUILD), "--out", str(out)],
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 0, done.stderr
    names = zipfile.ZipFile(out).namelist()
    modules = ("__init__", "provider", "base", "route_inputs", "sample_obstacles", "rd_route",
               "what_if", "runner", "layers", "registry", "cache")  # fmt: skip
    assert {"oopgis_qgis/metadata.txt", *(f"oopgis_qgis/{m}.py" for m in modules)} <= set(names)
    assert "oopgis_qgis/algorithms.py" not in names  # one module per algorithm now
    assert not any("__pycache__" in n for n in names)
    assert "oopgis_qgis/metadata.txt.in" not in names
    _check_metadata(zipfile.ZipFile(out).read("oopgis_qgis/metadata.txt").decode())


def test_release_build_refuses_the_placeholders(tmp_path):
    done = subprocess.run([sys.executable, str(BUILD), "--release", "--out",
                           str(tmp_path / "x.zip")], capture_output=True, text=True)  # fmt: skip
    assert done.returncode != 0 and "example.org placeholders" in done.stderr
    assert not (tmp_path / "x.zip").exists()


def test_zip_ships_the_styles(tmp_path):
    out = tmp_path / "oopgis_qgis.zip"
    subprocess.run([sys.executable, str(BUILD), "--out", str(out)], check=True,
                   capture_output=True)  # fmt: skip
    with zipfile.ZipFile(out) as zf:
        names = set(zf.namelist())
        assert {
            f"oopgis_qgis/styles/{n}.qml"
            for n in ("route", "obstacles", "route_legs", "window", "endpoints")
        } <= names
        qml = zf.read("oopgis_qgis/styles/obstacles.qml").decode()
    assert qml == (ROOT / "oopgis" / "styles" / "obstacles.qml").read_text()


def test_build_dir_is_the_unpacked_zip(tmp_path, plugin_path):
    out = tmp_path / "oopgis_qgis.zip"
    subprocess.run([sys.executable, str(BUILD), "--out", str(out)], check=True,
                   capture_output=True)  # fmt: skip
    folder = plugin_path / "oopgis_qgis"
    files = {  # __pycache__: QGIS may have imported the plugin from there
        p.relative_to(plugin_path).as_posix(): p.read_bytes()
        for p in folder.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts
    }
    with zipfile.ZipFile(out) as zf:
        assert files == {name: zf.read(name) for name in zf.namelist()}
    _check_metadata(files["oopgis_qgis/metadata.txt"].decode())
    assert not (PLUGIN_SOURCE / "oopgis_qgis" / "metadata.txt").exists()  # generated only


def test_plugin_imports_only_qgis_and_the_standard_library():
    import ast

    allowed = set(sys.stdlib_module_names) | {"qgis", "processing"}
    for path in (PLUGIN_SOURCE / "oopgis_qgis").glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                roots = [a.name.split(".")[0] for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                roots = [node.module.split(".")[0]]
            else:
                continue
            assert set(roots) <= allowed, (path.name, roots)
        assert "PyQt5" not in path.read_text() and "PyQt6" not in path.read_text()


def test_processing_setting_names_the_command(tmp_path, streets, qgis):
    """Without OOPGIS_COMMAND and with oopgis off PATH, the profile's Processing setting."""
    home = tmp_path / "home"
    runtime = home / "xdg"
    runtime.mkdir(parents=True, mode=0o700)
    env = {k: v for k, v in qgis.items() if k != "OOPGIS_COMMAND"}
    env.update(HOME=str(home), XDG_RUNTIME_DIR=str(runtime),
               PATH=os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep)
                                    if not (Path(p) / "oopgis").exists()))  # fmt: skip
    subprocess.run([QGIS_PROCESS, "plugins", "enable", "oopgis_qgis"], env=env, check=True,
                   capture_output=True, timeout=120)  # fmt: skip
    args = dict(INPUT=streets, RADIUS=40, COST=60, REPS=2, OUTPUT=tmp_path / "t.gpkg")
    code, _, text = qgis_run(env, "what_if", check=False, **args)
    assert code != 0 and "not found on PATH" in text
    ini = home / ".local/share/QGIS/QGIS3/profiles/default/QGIS/QGIS3.ini"
    with ini.open("a") as fh:
        fh.write(f"\n[Processing]\nConfiguration\\OOPGIS_COMMAND={OOPGIS}\n")
    _, res, _ = qgis_run(env, "what_if", **args)
    assert res["results"]["REPS_DONE"] == 2
    assert _layer(tmp_path / "t.gpkg")[0]["features"] == 2


# -- in QGIS's own interpreter: parameter conventions, and every kind of source ------------------
INPROCESS_SCRIPT = r"""
import json, sys
from qgis.core import (QgsApplication, QgsFeature, QgsFeatureRequest, QgsProcessingContext,
                       QgsProcessingFeatureSourceDefinition, QgsProcessingFeedback, QgsProject,
                       QgsVectorLayer)
app = QgsApplication([], False)
app.initQgis()
sys.path[:0] = ["/usr/share/qgis/python/plugins", sys.argv[1]]
from processing.core.Processing import Processing
Processing.initialize()
import processing
from qgis.analysis import QgsNativeAlgorithms
QgsApplication.processingRegistry().addProvider(QgsNativeAlgorithms())
from oopgis_qgis.provider import OopgisProvider
PROVIDER = OopgisProvider()
QgsApplication.processingRegistry().addProvider(PROVIDER)
config = json.load(open(sys.argv[2]))
registry = QgsApplication.processingRegistry()
out = {"definitions": {}, "help": {}, "checks": {}, "runs": {}}

def describe(p):
    d = {"type": p.type(), "description": p.description(), "flags": int(p.flags()),
         "help": p.help(), "default": p.defaultValue()}
    for attr in ("options", "parentParameterName", "parentLayerParameterName", "dataTypes",
                 "usesStaticStrings"):
        if hasattr(p, attr):
            d[attr] = getattr(p, attr)()
    if hasattr(p, "defaultUnit"):
        d["defaultUnit"] = int(p.defaultUnit())
    return d

for alg_id in ("native:shortestpathpointtopoint", "oopgis:rd_route", "oopgis:what_if",
               "oopgis:sample_obstacles"):
    alg = registry.algorithmById(alg_id)
    out["definitions"][alg_id] = [[p.name(), describe(p)] for p in alg.parameterDefinitions()]
    out["definitions"][alg_id + " outputs"] = [o.name() for o in alg.outputDefinitions()]
    out["help"][alg_id] = alg.shortHelpString()

context = QgsProcessingContext()
alg = registry.createAlgorithmById("oopgis:rd_route")
for name, params in config["checks"].items():
    params = {k: (config["streets"] if v == "@streets" else v) for k, v in params.items()}
    out["checks"][name] = list(alg.checkParameterValues(params, context))

streets = QgsVectorLayer(config["streets"], "streets", "ogr")
memory = streets.materialize(QgsFeatureRequest())
selection = QgsVectorLayer(config["streets"], "selected streets", "ogr")
filtered = QgsVectorLayer(config["streets"], "filtered streets", "ogr")
filtered.setSubsetString('"fid" <= 100')  # the same 100 features, by a layer filter
holed = streets.materialize(QgsFeatureRequest())
holed.dataProvider().addFeatures([QgsFeature(holed.fields())])  # a row without geometry
QgsProject.instance().addMapLayers([memory, selection, filtered, holed])
selection.selectByIds(list(range(1, 101)))
sources = {
    "filter": filtered,
    "no geometry": holed,
    "pbf": config["pbf"] + "|layername=lines",
    "spatialite": config["spatialite"] + "|layername=streets",
    "memory": memory,
    "selection": QgsProcessingFeatureSourceDefinition(selection.id(), True),
}
for key, run in config["runs"].items():
    params = dict(run["params"], INPUT=sources[run["source"]])
    messages = []
    class Feedback(QgsProcessingFeedback):
        def pushInfo(self, text):
            messages.append(text)
        def pushWarning(self, text):
            messages.append("WARNING " + text)
    try:
        res = processing.run(run["alg"], params, feedback=Feedback())
    except Exception as exc:
        out["runs"][key] = {"error": str(exc), "log": messages}
        continue
    out["runs"][key] = {k: v for k, v in res.items() if isinstance(v, (int, float, str))}
    out["runs"][key]["log"] = messages
    out["runs"][key]["selection"] = selection.selectedFeatureCount()
print("RESULT " + json.dumps(out, default=str))
"""

NATIVE = "native:shortestpathpointtopoint"
ROUTE_PARAMS = dict(RADIUS=40, COST=60, N_TRUE=15, N_FALSE=15, ON_NETWORK=True, SEED=2)
ROUTE_ARGS = ("--radius", 40, "--cost", 60, "--n-true", 15, "--n-false", 15, "--on-network",
              "--seed", 2)  # fmt: skip
ENDS = dict(START_POINT=_point(START), END_POINT=_point(END))
ENDS_ARGS = (f"--from={START[0]},{START[1]}", f"--to={END[0]},{END[1]}")
WHAT_IF_REPS = 4


@pytest.fixture(scope="module")
def spatialite(tmp_path_factory, streets):
    """A SpatiaLite copy of the street layer (``ogr2ogr -f SQLite -dsco SPATIALITE=YES``)."""
    exe = shutil.which("ogr2ogr")
    if exe is None:
        pytest.fail("ogr2ogr (gdal-bin) is needed for the SpatiaLite copy")
    path = tmp_path_factory.mktemp("spatialite") / "streets.sqlite"
    subprocess.run([exe, "-f", "SQLite", "-dsco", "SPATIALITE=YES", "-nln", "streets",
                    str(path), str(streets)], check=True, capture_output=True)  # fmt: skip
    return path


@pytest.fixture(scope="module")
def selected_100(tmp_path_factory, streets):
    """The first 100 street features (the ones the script selects) as a file of their own."""
    df = pyogrio.read_dataframe(streets, layer="streets").iloc[:100]
    path = tmp_path_factory.mktemp("selection") / "selected.gpkg"
    pyogrio.write_dataframe(df, path, layer="selected")
    return path


@pytest.fixture(scope="module")
def inprocess(qgis, tmp_path_factory, plugin_path, streets, spatialite):
    """Run :data:`INPROCESS_SCRIPT` once: definitions, checks and the runs on every source."""
    runs = {}
    for source in ("pbf", "spatialite", "memory", "selection"):
        ends = {} if source == "selection" else ENDS  # the selection: default endpoints
        runs[f"rd_route {source}"] = {
            "alg": "oopgis:rd_route", "source": source,
            "params": {**ROUTE_PARAMS, **ends, "OUTPUT": "TEMPORARY_OUTPUT"}}  # fmt: skip
        runs[f"what_if {source}"] = {
            "alg": "oopgis:what_if", "source": source,
            "params": {**ROUTE_PARAMS, **ends, "REPS": WHAT_IF_REPS,
                       "OUTPUT": "TEMPORARY_OUTPUT"}}  # fmt: skip
    runs["rd_route filter"] = {
        "alg": "oopgis:rd_route",
        "source": "filter",
        "params": {**ROUTE_PARAMS, "OUTPUT": "TEMPORARY_OUTPUT"},
    }
    runs["rd_route no geometry"] = {
        "alg": "oopgis:rd_route",
        "source": "no geometry",
        "params": {**ROUTE_PARAMS, **ENDS, "OUTPUT": "TEMPORARY_OUTPUT"},
    }
    checks = {
        "strauss without GAMMA": {"INPUT": "@streets", "PATTERN": "strauss", "D": 50},
        "strauss complete": {"INPUT": "@streets", "PATTERN": "strauss", "D": 50, "GAMMA": 0},
        "no network": {"PATTERN": "uniform"},
        "direction values without a field": {"INPUT": "@streets", "VALUE_FORWARD": "yes"},
    }
    for params in checks.values():
        params["OUTPUT"] = "TEMPORARY_OUTPUT"
    folder = tmp_path_factory.mktemp("inprocess")
    config = folder / "config.json"
    config.write_text(json.dumps({
        "streets": str(streets), "pbf": str(data_file("osm/aguascalientes.osm.pbf")),
        "spatialite": str(spatialite), "runs": runs, "checks": checks}))  # fmt: skip
    script = folder / "inprocess.py"
    script.write_text(INPROCESS_SCRIPT)
    done = subprocess.run(["/usr/bin/python3", str(script), str(plugin_path), str(config)],
                          env=qgis, capture_output=True, text=True, timeout=600)  # fmt: skip
    lines = [line for line in done.stdout.splitlines() if line.startswith("RESULT ")]
    assert lines, done.stdout[-3000:] + done.stderr[-3000:]
    return json.loads(lines[-1][len("RESULT ") :])


def _definitions(inprocess, alg):
    return dict(inprocess["definitions"][alg])


def test_parameters_follow_the_native_shortest_path(inprocess):
    native = _definitions(inprocess, NATIVE)
    for alg in ("oopgis:rd_route", "oopgis:what_if"):
        ours = _definitions(inprocess, alg)
        shared = [name for name in native if name in ours]
        # every native parameter is there, same type, label and choices, in the same order
        assert shared == list(native), set(native) - set(ours)
        assert [n for n in ours if n in native] == list(native)
        for name in shared:
            mine, theirs = ours[name], native[name]
            assert mine["type"] == theirs["type"], name
            if name != "OUTPUT":  # "Route", not "Shortest path"
                assert mine["description"] == theirs["description"], name
            assert mine.get("options") == theirs.get("options"), name
            for parent in ("parentParameterName", "parentLayerParameterName"):
                assert mine.get(parent) == theirs.get(parent), name
        assert ours["INPUT"]["type"] == "source" and ours["INPUT"]["dataTypes"] == [1]  # lines
        for name in ("RADIUS", "KEEP_CLEAR", "MAX_SNAP", "TOLERANCE"):  # distances in INPUT's CRS
            assert ours[name]["type"] == "distance" and ours[name]["parentParameterName"] == "INPUT"
            assert ours[name]["defaultUnit"] == 0  # QgsUnitTypes.DistanceMeters
        for name in ("DIRECTION_FIELD", "SPEED_FIELD", "COST_FIELD"):
            assert ours[name]["type"] == "field"
            assert ours[name]["parentLayerParameterName"] == "INPUT"
        for name in ("WINDOW", "OBSTACLES"):
            assert ours[name]["type"] == "source"
        for name in ("PATTERN", "POLICY", "COMPOSITION"):  # enums that take their names
            assert (
                ours[name]["usesStaticStrings"] and ours[name]["default"] in ours[name]["options"]
            )
        for name, d in ours.items():  # help in QGIS's voice: no command-line options
            assert "--" not in d["help"] and "--" not in d["description"], name
            assert d["help"], name
    rd = inprocess["definitions"]["oopgis:rd_route outputs"]
    assert {"OUTPUT", "OUTPUT_LEGS", "OUTPUT_OBSTACLES", "TRAVEL_COST"} <= set(rd)
    assert "TRAVEL_COST" in inprocess["definitions"][f"{NATIVE} outputs"]
    sample = _definitions(inprocess, "oopgis:sample_obstacles")
    assert sample["INPUT"]["type"] == "source" and sample["RADIUS"]["type"] == "distance"
    for alg, text in inprocess["help"].items():
        if alg.startswith("oopgis:"):
            assert text.startswith("<p>This algorithm ") and "--" not in text, alg
            assert "<h3>Parameters</h3>" in text and "Example" in text, alg


def test_check_parameter_values_refuses_before_running(inprocess):
    checks = inprocess["checks"]
    assert checks["strauss without GAMMA"] == [False, "The strauss process needs GAMMA."]
    assert checks["strauss complete"] == [True, ""]
    assert checks["no network"][0] is False and "INPUT" in checks["no network"][1]
    assert checks["direction values without a field"][0] is False


def _cli_lines(source, streets, spatialite, selected_100):
    return {
        "pbf": ("--lines", data_file("osm/aguascalientes.osm.pbf"), "--lines-layer", "lines"),
        "spatialite": ("--lines", spatialite, "--lines-layer", "streets"),
        "memory": ("--lines", streets),
        "selection": ("--lines", selected_100),
    }[source]


@pytest.mark.parametrize("source", ["pbf", "spatialite", "memory", "selection"])
def test_every_source_gives_the_cost_of_oopgis_route(inprocess, source, streets, spatialite,
                                                     selected_100):  # fmt: skip
    lines = _cli_lines(source, streets, spatialite, selected_100)
    ends = () if source == "selection" else ENDS_ARGS
    route = inprocess["runs"][f"rd_route {source}"]
    assert "error" not in route, route
    ref = cli("route", *lines, *ends, *ROUTE_ARGS)
    assert route["TRAVEL_COST"] == pytest.approx(ref["cost"], rel=1e-12)
    assert route["N_DISAMBIGUATIONS"] == ref["n_disambiguations"]
    assert route["STATUS"] == ref["status"]
    count = {"selection": 100}.get(source)
    if count:
        assert route["selection"] == 100 and f"Network: {count} lines" in route["log"]
    what_if = inprocess["runs"][f"what_if {source}"]
    assert "error" not in what_if, what_if
    ref = cli("route", *lines, *ends, *ROUTE_ARGS, "--reps", WHAT_IF_REPS)
    assert what_if["REPS_DONE"] == WHAT_IF_REPS and what_if["REACHED"] == ref["reached"]
    if ref["reached"]:
        assert what_if["COST_MEAN"] == pytest.approx(ref["cost"]["mean"], rel=1e-12)
    assert what_if["REACHED_SHARE_LOW"] == pytest.approx(ref["reached_share_ci"][0], rel=1e-12)


def test_a_layer_filter_is_applied(inprocess, selected_100):
    route = inprocess["runs"]["rd_route filter"]
    assert "error" not in route, route
    assert "Network: 100 lines" in route["log"]
    ref = cli("route", "--lines", selected_100, *ROUTE_ARGS)
    assert route["TRAVEL_COST"] == pytest.approx(ref["cost"], rel=1e-12)


def test_direction_and_speed_fields_as_qgis_defines_them(qgis, tmp_path, streets):
    """QGIS's forward/backward/both values and default speed, against oopgis's own fields."""
    df = pyogrio.read_dataframe(streets, layer="streets")
    n = len(df)
    codes = ["F", "B", "2", None]  # forward, backward, both, no value (the default direction)
    df["dir"] = [codes[i % 4] for i in range(n)]
    df["speed"] = [None if i % 5 == 0 else float(20 + i % 40) for i in range(n)]
    given = tmp_path / "directed.gpkg"
    pyogrio.write_dataframe(df, given, layer="directed")
    # the reference: oopgis's one-way values (yes / -1 / no) and km/h, computed here
    ref_df = df.drop(columns=["dir", "speed"])
    ref_df["oneway"] = [{"F": "yes", "B": "-1", "2": "no"}.get(c, "-1") for c in df["dir"]]
    ref_df["kmh"] = [25.0 if s is None or s != s else s for s in df["speed"]]
    reference = tmp_path / "reference.gpkg"
    pyogrio.write_dataframe(ref_df, reference, layer="reference")
    _, res, _ = qgis_run(qgis, "rd_route", INPUT=given, STRATEGY=1, DIRECTION_FIELD="dir",
                         VALUE_FORWARD="F", VALUE_BACKWARD="B", VALUE_BOTH="2",
                         DEFAULT_DIRECTION=1, SPEED_FIELD="speed", DEFAULT_SPEED=25,
                         RADIUS=40, COST=30, N_TRUE=10, N_FALSE=10, ON_NETWORK="true", SEED=3,
                         OUTPUT=tmp_path / "route.gpkg")  # fmt: skip
    common = ("--weight", "travel_time", "--speed-field", "kmh", "--radius", 40, "--cost", 30,
              "--n-true", 10, "--n-false", 10, "--on-network", "--seed", 3)  # fmt: skip
    ref = cli("route", "--lines", reference, "--oneway-field", "oneway",
              "--directed", *common)  # fmt: skip
    assert res["results"]["TRAVEL_COST"] == pytest.approx(ref["cost"], rel=1e-12)
    undirected = cli("route", "--lines", reference, *common)
    assert undirected["cost"] != ref["cost"]  # the directions matter on this network


def test_features_without_geometry_are_reported(inprocess, streets):
    route = inprocess["runs"]["rd_route no geometry"]
    assert "error" not in route, route
    assert "WARNING INPUT: 1 features without a geometry were left out." in route["log"]
    assert route["TRAVEL_COST"] == inprocess["runs"]["rd_route memory"]["TRAVEL_COST"]
