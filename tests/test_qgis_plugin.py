"""The QGIS Processing plugin (qgis_plugin/oopgis_qgis), run headless through ``qgis_process``.

Every algorithm runs as ``qgis_process.bin run oopgis:... -- PARAM=value`` in a throw-away
profile (HOME, XDG_RUNTIME_DIR), with ``QGIS_PLUGINPATH`` pointing at the plugin folder that
``qgis_plugin/build_zip.py --dir`` builds for the session (``metadata.txt`` is generated there)
and the oopgis command passed through ``OOPGIS_COMMAND`` (this interpreter's ``oopgis`` script
unless set). Without QGIS the tests skip, or fail when ``CI`` is set.
"""

from __future__ import annotations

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
from helpers import data_file

#: every test here starts QGIS (qgis_process) at least once
pytestmark = pytest.mark.slow

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
#: The plugin's sources (``oopgis_qgis/`` with ``metadata.txt.in``) and ``build_zip.py``.
PLUGIN_SOURCE = ROOT / "qgis_plugin"
BUILD = PLUGIN_SOURCE / "build_zip.py"
VERSION = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["version"]
QGIS_PROCESS = (
    os.environ.get("QGIS_PROCESS")
    or shutil.which("qgis_process.bin")
    or ("/usr/bin/qgis_process.bin" if Path("/usr/bin/qgis_process.bin").exists() else None)
)
OOPGIS = os.environ.get("OOPGIS_COMMAND") or str(Path(sys.executable).parent / "oopgis")
# endpoints on the Aguascalientes streets (lon, lat; those of data/scenarios/aguascalientes.toml,
# 43 m and 79 m from their nodes, within the default 250 m snap limit)
START = (-102.2790, 21.8740)
END = (-102.2645, 21.8640)


@pytest.fixture(scope="session")
def plugin_path(tmp_path_factory):
    """A ``QGIS_PLUGINPATH`` folder holding the built plugin (``build_zip.py --dir``)."""
    root = tmp_path_factory.mktemp("qgis_plugins")
    done = subprocess.run([sys.executable, str(BUILD), "--dir", str(root)],
                          capture_output=True, text=True, timeout=60)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert (root / "oopgis_qgis" / "metadata.txt").is_file()
    return root


@pytest.fixture(scope="module")
def qgis(tmp_path_factory, plugin_path):
    """Environment of a private QGIS profile with the plugin enabled."""
    if QGIS_PROCESS is None:
        msg = "qgis_process.bin not found (apt-get install qgis python3-qgis)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    home = tmp_path_factory.mktemp("qgis_home")
    runtime = home / "xdg"
    runtime.mkdir(mode=0o700)
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}  # fmt: skip
    env.update(HOME=str(home), XDG_RUNTIME_DIR=str(runtime), QT_QPA_PLATFORM="offscreen",
               QGIS_PLUGINPATH=str(plugin_path), OOPGIS_COMMAND=OOPGIS)  # fmt: skip
    done = subprocess.run([QGIS_PROCESS, "plugins", "enable", "oopgis_qgis"], env=env,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    return env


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
    """``oopgis ARGS --json``: the JSON summary."""
    done = subprocess.run([OOPGIS, *map(str, args), "--json", "--progress=none"],
                          capture_output=True, text=True, timeout=300)  # fmt: skip
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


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
    info = pyogrio.read_info(path)
    return info, pyogrio.read_dataframe(path)


OBSTACLE_FIELDS = {"x", "y", "radius", "truth", "p", "cost"}


def test_provider_lists_the_three_algorithms(qgis):
    done = subprocess.run([QGIS_PROCESS, "list"], env=qgis, capture_output=True, text=True,
                          timeout=120)  # fmt: skip
    for alg in ("sample_obstacles", "rd_route", "what_if"):
        assert f"oopgis:{alg}" in done.stdout


def test_sample_obstacles_in_a_county_matches_the_cli(qgis, tmp_path):
    lee = data_file("boundaries/lee_county_al.geojson")
    out = tmp_path / "lee_obstacles.gpkg"
    _, res, _ = qgis_run(qgis, "sample_obstacles", WINDOW=lee, PATTERN=2, N_TRUE=20,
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
    done = subprocess.run([OOPGIS, "sample", "--window-file", str(lee), "--pattern", "strauss",
                           "--n-true", "20", "--n-false", "20", "--d", "2000", "--gamma", "0",
                           "--radius", "500", "--cost", "900", "--seed", "4", "--out",
                           str(ref)], capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 0, done.stderr
    expected = pyogrio.read_dataframe(ref, layer="obstacles")
    assert list(df["x"]) == list(expected["x"]) and list(df["p"]) == list(expected["p"])
    assert json.loads(res["results"]["JSON"])["n"] == 40


def test_a_cluster_pattern_matches_the_cli(qgis, tmp_path):
    """matern (kind ``cluster`` in patterns.json): random counts, so no --n-true/--n-false."""
    from oopgis.processes.registry import PATTERNS

    lee = data_file("boundaries/lee_county_al.geojson")
    out = tmp_path / "lee_matern.gpkg"
    _, res, _ = qgis_run(qgis, "sample_obstacles", WINDOW=lee,
                         PATTERN=list(PATTERNS).index("matern"), KAPPA=6, R0=3000, MU=4,
                         TRUE_SHARE=0.25, RADIUS=300, COST=60, SEED=7, OUTPUT=out)  # fmt: skip
    ref = tmp_path / "ref.gpkg"
    done = subprocess.run([OOPGIS, "sample", "--window-file", str(lee), "--pattern", "matern",
                           "--kappa", "6", "--r0", "3000", "--mu", "4", "--true-share", "0.25",
                           "--radius", "300", "--cost", "60", "--seed", "7", "--out", str(ref),
                           "--json"],
                          capture_output=True, text=True, timeout=300)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert json.loads(res["results"]["JSON"]) == json.loads(done.stdout)
    df = pyogrio.read_dataframe(out)
    expected = pyogrio.read_dataframe(ref, layer="obstacles")
    assert res["results"]["COUNT"] == len(expected) > 0
    assert list(df["x"]) == list(expected["x"]) and list(df["truth"]) == list(expected["truth"])


def test_rd_route_matches_oopgis_route(qgis, tmp_path, streets):
    outs = {k: tmp_path / f"{k.lower()}.gpkg"
            for k in ("ROUTE", "LEGS", "OBSTACLES_OUT", "DISAMBIGUATIONS")}  # fmt: skip
    _, res, _ = qgis_run(qgis, "rd_route", NETWORK=streets, START=_point(START),
                         END=_point(END), RADIUS=40, COST=60, N_TRUE=15, N_FALSE=15,
                         ON_NETWORK="true", SEED=2, **outs)  # fmt: skip
    ref = cli("route", "--lines", streets, f"--from={START[0]},{START[1]}",
              f"--to={END[0]},{END[1]}", "--radius", 40, "--cost", 60, "--n-true", 15,
              "--n-false", 15, "--on-network", "--seed", 2)  # fmt: skip
    results = res["results"]
    assert results["COST"] == pytest.approx(ref["cost"], rel=1e-12)
    assert results["N_DISAMBIGUATIONS"] == ref["n_disambiguations"] > 0
    assert results["STATUS"] == ref["status"]
    assert json.loads(results["JSON"]) == ref
    assert any("oopgis summary" in line for line in res["log"]["info"])
    counts = {}
    for key, path in outs.items():
        info, df = _layer(path)
        assert info["crs"] == "EPSG:32613", key  # Aguascalientes: UTM 13N
        counts[key] = info["features"]
    assert counts["ROUTE"] == 1 and counts["LEGS"] >= 1
    assert counts["OBSTACLES_OUT"] == 30
    assert counts["DISAMBIGUATIONS"] == ref["n_disambiguations"]
    obstacles = pyogrio.read_dataframe(outs["OBSTACLES_OUT"])
    assert OBSTACLE_FIELDS | {"disambiguated", "outcome"} <= set(obstacles.columns)
    route = pyogrio.read_dataframe(outs["ROUTE"])
    assert route.geometry.iloc[0].geom_type in ("LineString", "MultiLineString")


def test_sampled_obstacle_layer_feeds_rd_route(qgis, tmp_path, streets, agu_window):
    obstacles = tmp_path / "agu_obstacles.gpkg"
    qgis_run(qgis, "sample_obstacles", WINDOW=agu_window, PATTERN=0, N_TRUE=12, N_FALSE=12,
             RADIUS=60, COST=80, SEED=5, OUTPUT=obstacles)  # fmt: skip
    info, df = _layer(obstacles)
    assert info["features"] == 24 and info["crs"] == "EPSG:32613"
    outs = {k: tmp_path / f"{k.lower()}.gpkg"
            for k in ("ROUTE", "LEGS", "OBSTACLES_OUT", "DISAMBIGUATIONS")}  # fmt: skip
    _, res, _ = qgis_run(qgis, "rd_route", NETWORK=streets, START=_point(START),
                         END=_point(END), OBSTACLES=obstacles, SEED=1, **outs)  # fmt: skip
    ref = cli("route", "--lines", streets, f"--from={START[0]},{START[1]}",
              f"--to={END[0]},{END[1]}", "--obstacles", obstacles, "--obstacles-layer",
              pyogrio.list_layers(obstacles)[0][0], "--radius", 25, "--cost", 60,
              "--seed", 1)  # fmt: skip
    assert res["results"]["COST"] == pytest.approx(ref["cost"], rel=1e-12)
    assert pyogrio.read_info(outs["OBSTACLES_OUT"])["features"] == 24
    routed = pyogrio.read_dataframe(outs["OBSTACLES_OUT"])
    assert sorted(routed["x"]) == sorted(df["x"])  # the given field, not a sampled one


def test_rd_route_on_a_raster(qgis, tmp_path):
    bay = tmp_path / "mobile_bay_landmask.tif"  # a copy: QGIS writes a .aux.xml beside it
    shutil.copy(data_file("rasters/mobile_bay_landmask.tif"), bay)
    outs = {k: tmp_path / f"{k.lower()}.gpkg"
            for k in ("ROUTE", "LEGS", "OBSTACLES_OUT", "DISAMBIGUATIONS")}  # fmt: skip
    _, res, _ = qgis_run(qgis, "rd_route", RASTER=bay, PASSABLE="0", RADIUS=1500, COST=3000,
                         N_TRUE=8, N_FALSE=8, ON_NETWORK="true", SEED=1, **outs)  # fmt: skip
    ref = cli("route", "--raster", bay, "--passable", 0, "--radius", 1500, "--cost", 3000,
              "--n-true", 8, "--n-false", 8, "--on-network", "--seed", 1)  # fmt: skip
    assert res["results"]["COST"] == pytest.approx(ref["cost"], rel=1e-12)
    assert pyogrio.read_info(outs["OBSTACLES_OUT"])["features"] == 16
    crs = pyogrio.read_info(outs["ROUTE"])["crs"]
    assert crs == pyogrio.read_info(outs["OBSTACLES_OUT"])["crs"] and crs.startswith("EPSG:326")


def test_what_if_table_and_statistics(qgis, tmp_path, streets):
    table = tmp_path / "what_if.gpkg"
    _, res, _ = qgis_run(qgis, "what_if", NETWORK=streets, START=_point(START),
                         END=_point(END), RADIUS=40, COST=60, N_TRUE=15, N_FALSE=15,
                         ON_NETWORK="true", SEED=2, REPS=25, OUTPUT=table)  # fmt: skip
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


def test_missing_oopgis_is_a_clear_error(qgis, tmp_path, streets):
    env = dict(qgis, OOPGIS_COMMAND=str(tmp_path / "no" / "oopgis"))
    code, _, text = qgis_run(env, "rd_route", check=False, NETWORK=streets,
                             ROUTE=tmp_path / "r.gpkg")  # fmt: skip
    assert code != 0
    assert "was not found" in text and "OOPGIS_COMMAND" in text
    assert "Traceback" not in text


def test_failing_oopgis_reports_its_error_line(qgis, tmp_path, streets):
    code, _, text = qgis_run(
        qgis, "rd_route", check=False, NETWORK=streets, PATTERN=2, ROUTE=tmp_path / "r.gpkg"
    )  # strauss without d / gamma
    assert code != 0 and "oopgis failed:" in text and "Traceback" not in text
    assert not (tmp_path / "r.gpkg").exists()


CANCEL_SCRIPT = r"""
import os, sys, time
from pathlib import Path
from qgis.core import QgsApplication, QgsProcessingException, QgsProcessingFeedback
app = QgsApplication([], False)
app.initQgis()
sys.path[:0] = ["/usr/share/qgis/python/plugins", sys.argv[1]]
from processing.core.Processing import Processing
Processing.initialize()
import processing
from oopgis_qgis.provider import OopgisProvider
PROVIDER = OopgisProvider()
QgsApplication.processingRegistry().addProvider(PROVIDER)

class Cancel(QgsProcessingFeedback):
    def __init__(self):
        super().__init__()
        self.progressChanged.connect(self.on_progress)
    def on_progress(self, value):
        if value > 0 and not self.isCanceled():
            self.cancel()

def alive():
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            if b"--reps=200000" in Path(f"/proc/{pid}/cmdline").read_bytes():
                found.append(pid)
        except OSError:
            pass
    return found

start = time.time()
try:
    processing.run("oopgis:what_if", {
        "NETWORK": sys.argv[2], "RADIUS": 40, "COST": 60, "N_TRUE": 15, "N_FALSE": 15,
        "ON_NETWORK": True, "SEED": 2, "REPS": 200000, "OUTPUT": sys.argv[3]}, feedback=Cancel())
    print("RESULT finished")
except QgsProcessingException as exc:
    print("RESULT", exc)
print("ELAPSED", time.time() - start)
print("ALIVE", alive())
"""


def test_cancelling_what_if_kills_the_process(qgis, tmp_path, streets, plugin_path):
    """In QGIS's own interpreter: cancel at the first progress report of a long what-if."""
    python = "/usr/bin/python3"
    probe = subprocess.run([python, "-c", "import qgis.core"], env=qgis, capture_output=True)
    if probe.returncode != 0:
        msg = "python3-qgis is not importable by /usr/bin/python3"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    script = tmp_path / "cancel.py"
    script.write_text(CANCEL_SCRIPT)
    out = tmp_path / "cancelled.gpkg"
    done = subprocess.run([python, str(script), str(plugin_path), str(streets), str(out)],
                          env=qgis, capture_output=True, text=True, timeout=120)  # fmt: skip
    lines = dict(line.split(" ", 1) for line in done.stdout.splitlines() if " " in line)
    assert lines.get("RESULT", "").startswith("Cancelled"), done.stdout + done.stderr
    assert float(lines["ELAPSED"]) < 30  # 200000 realizations take far longer
    assert lines["ALIVE"] == "[]"
    assert not out.exists()


def _check_metadata(meta: str) -> None:
    assert "hasProcessingProvider=yes" in meta and "qgisMinimumVersion=3.22" in meta
    assert "qgisMaximumVersion=4.99" in meta
    assert f"\nversion={VERSION}\n" in meta and "@" not in meta  # pyproject's version


def test_build_zip(tmp_path):
    out = tmp_path / "oopgis_qgis.zip"
    done = subprocess.run([sys.executable, str(BUILD), "--out", str(out)],
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 0, done.stderr
    names = zipfile.ZipFile(out).namelist()
    assert {"oopgis_qgis/metadata.txt", "oopgis_qgis/__init__.py",
            "oopgis_qgis/provider.py"} <= set(names)  # fmt: skip
    assert not any("__pycache__" in n for n in names)
    assert "oopgis_qgis/metadata.txt.in" not in names
    _check_metadata(zipfile.ZipFile(out).read("oopgis_qgis/metadata.txt").decode())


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
    args = dict(NETWORK=streets, RADIUS=40, COST=60, REPS=2, OUTPUT=tmp_path / "t.gpkg")
    code, _, text = qgis_run(env, "what_if", check=False, **args)
    assert code != 0 and "not found on PATH" in text
    ini = home / ".local/share/QGIS/QGIS3/profiles/default/QGIS/QGIS3.ini"
    with ini.open("a") as fh:
        fh.write(f"\n[Processing]\nConfiguration\\OOPGIS_COMMAND={OOPGIS}\n")
    _, res, _ = qgis_run(env, "what_if", **args)
    assert res["results"]["REPS_DONE"] == 2
    assert pyogrio.read_info(tmp_path / "t.gpkg")["features"] == 2
