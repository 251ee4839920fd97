"""Default QGIS styles in every GeoPackage oopgis writes (``layer_styles``, oopgis._styles).

The table is checked with SQLite and XML parsers, then QGIS itself (``/usr/bin/python3`` with
``python3-qgis``, headless) opens each layer of an ``oopgis route`` GeoPackage of the lattice
and of the Aguascalientes OSM sample and must find its default style with
``QgsVectorLayer.loadDefaultStyle()``; the styled symbols are read back per feature (true disks
red, false disks dashed grey and unfilled, ...). Without QGIS that part skips, or fails when
``CI`` is set.
"""

from __future__ import annotations

import json
import sqlite3
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pyogrio
import pytest
from helpers import data_file, desktop_env, oopgis_json, run_oopgis, skip_or_fail

from oopgis import _styles
from oopgis import io as ogio
from oopgis.errors import OutputError

QGIS_PYTHON = "/usr/bin/python3"
SPATIAL = {"network_edges", "window", "obstacles", "route", "route_legs", "disambiguations",
           "endpoints"}  # fmt: skip


def _oopgis(*args):
    return oopgis_json(*args)  # in this process, see helpers.run_oopgis


@pytest.fixture(scope="module")
def lattice_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("lattice") / "lattice.gpkg"
    summary = _oopgis("route", "--seed", 3, "--cost", 1, "--out", out)  # two false disks sensed
    assert summary["n_disambiguations"] > 0
    return out


@pytest.fixture(scope="module")
def osm_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("osm") / "aguascalientes.gpkg"
    _oopgis("route", "--osm-file", data_file("osm/aguascalientes.osm.pbf"), "--radius", 40,
            "--cost", 60, "--n-true", 15, "--n-false", 15, "--on-network", "--seed", 2,
            "--out", out)  # fmt: skip
    return out


@pytest.fixture(scope="module")
def fit_run(tmp_path_factory):
    """``oopgis fit`` on a sampled pattern: its own layers (observed points, window)."""
    base = tmp_path_factory.mktemp("fit")
    sample = base / "sample.gpkg"
    code, _, err = run_oopgis("sample", "--n", 40, "--seed", 1, "--out", sample)
    assert code == 0, err
    out = base / "fit.gpkg"
    code, _, err = run_oopgis("fit", sample, "--window", sample, "--window-layer", "window",
                              "--nsim", 19, "--out", out)  # fmt: skip
    assert code == 0, err
    return out


def _rows(path):
    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
        db.row_factory = sqlite3.Row
        return [dict(r) for r in db.execute("SELECT * FROM layer_styles ORDER BY fid")]


def _spatial_layers(path):
    return [str(name) for name, gtype in pyogrio.list_layers(path) if gtype is not None]


def test_every_spatial_layer_has_one_default_style(lattice_run, osm_run):
    for path, extra in ((lattice_run, set()), (osm_run, {"network_nodes"})):
        rows = _rows(path)
        assert set(_spatial_layers(path)) == SPATIAL | extra
        assert [r["f_table_name"] for r in rows] == _spatial_layers(path)
        for row in rows:
            assert row["useAsDefault"] == 1 and row["f_geometry_column"] == "geom"
            assert row["styleName"] == "oopgis" and row["description"].startswith("oopgis: ")
            qml = ET.fromstring(row["styleQML"].split("\n", 1)[1])  # past the DOCTYPE
            assert qml.tag == "qgis" and qml.find("renderer-v2") is not None
            sld = ET.fromstring(row["styleSLD"].encode())
            assert sld.tag.endswith("StyledLayerDescriptor")
            assert row["f_table_name"] in row["styleSLD"]  # the SLD's NamedLayer
        # the table is registered as QGIS registers it: an attribute table of the GeoPackage
        with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
            kind = db.execute("SELECT data_type FROM gpkg_contents "
                              "WHERE table_name = 'layer_styles'").fetchall()  # fmt: skip
        assert kind == [("attributes",)]


def test_obstacle_files_are_styled(tmp_path):
    out = tmp_path / "sample.gpkg"
    code, _, err = run_oopgis("sample", "--n-true", 5, "--n-false", 5, "--out", out)
    assert code == 0, err
    assert [r["f_table_name"] for r in _rows(out)] == ["points", "obstacles", "window"]


def test_styles_table_skips_unstyled_layers():
    table = _styles.styles_table(["run", "route", "reps", "obstacles"])
    assert list(table["f_table_name"]) == ["route", "obstacles"]
    assert table["useAsDefault"].dtype == bool and table["useAsDefault"].all()
    assert _styles.styles_table([]).empty
    for name in _styles.STYLED_LAYERS:  # every style file is shipped
        qml, sld = _styles.style_files(name)
        assert "<renderer-v2" in qml and "<se:Name>" in sld


def test_styles_are_written_inside_the_atomic_write(tmp_path, monkeypatch, lattice_run):
    """A failure while writing layer_styles leaves no file (and keeps an existing one)."""
    import oopgis as og

    dest = tmp_path / "run.gpkg"
    dest.write_bytes(b"old")
    real = pyogrio.write_dataframe

    def failing(df, path, *args, layer=None, **kwargs):
        if layer == "layer_styles":
            raise pyogrio.errors.DataLayerError("disk full")
        return real(df, path, *args, layer=layer, **kwargs)

    monkeypatch.setattr(pyogrio, "write_dataframe", failing)
    sc = og.paper_scenario(size=11, window=(2.0, 2.0, 8.0, 8.0), source=(5, 10), target=(5, 0))
    field = og.ObstacleField.empty()
    trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
    with pytest.raises(OutputError, match="disk full"):
        ogio.write_gpkg(dest, network=sc.network, field=field, traversal=trav)
    assert dest.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["run.gpkg"]


QGIS_SCRIPT = r"""
import json, sys
from qgis.core import (QgsApplication, QgsDataProvider, QgsExpressionContext,
                       QgsExpressionContextUtils, QgsRenderContext, QgsVectorLayer)
app = QgsApplication([], False)
app.initQgis()
out = {}
for path in sys.argv[1:]:
    probe = QgsVectorLayer(path, "probe", "ogr")
    sep = QgsDataProvider.sublayerSeparator()
    names = [s.split(sep)[1] for s in probe.dataProvider().subLayers()]
    for name in names:
        options = QgsVectorLayer.LayerOptions(False)  # no style yet: loadDefaultStyle below
        layer = QgsVectorLayer(f"{path}|layername={name}", name, "ogr", options)
        if not layer.isSpatial():
            continue
        message, ok = layer.loadDefaultStyle()
        renderer = layer.renderer()
        info = {"ok": ok, "message": message, "type": renderer.type(),
                "labels": layer.labelsEnabled(), "features": []}
        ctx = QgsRenderContext()  # with the layer's scope, as a map render has (expressions)
        scopes = QgsExpressionContextUtils.globalProjectLayerScopes(layer)
        ctx.setExpressionContext(QgsExpressionContext(scopes))
        renderer.startRender(ctx, layer.fields())
        for feature in layer.getFeatures():
            ctx.expressionContext().setFeature(feature)
            symbols = renderer.symbolsForFeature(feature, ctx)
            rec = {"attrs": {k: feature[k] for k in ("truth", "disambiguated", "outcome", "role")
                             if layer.fields().indexOf(k) >= 0}, "symbols": []}
            for symbol in symbols:
                for sl in symbol.symbolLayers():
                    props = sl.properties()
                    rec["symbols"].append({"class": sl.layerType(),
                        "color": sl.color().name(), "alpha": sl.color().alpha(),
                        "style": props.get("style", props.get("line_style", "")),
                        "outline_style": props.get("outline_style", ""),
                        "width": props.get("line_width", props.get("outline_width", ""))})
            info["features"].append(rec)
            if len(info["features"]) >= 200:
                break
        renderer.stopRender(ctx)
        for rec in info["features"]:
            for k, v in rec["attrs"].items():
                rec["attrs"][k] = None if v is None or str(v) == "NULL" else v
        out[f"{path}|{name}"] = info
print(json.dumps(out, default=str))
"""


@pytest.fixture(scope="module")
def qgis_env(tmp_path_factory):
    probe = subprocess.run([QGIS_PYTHON, "-c", "import qgis.core"], capture_output=True)
    if probe.returncode != 0:
        skip_or_fail("python3-qgis is not importable by /usr/bin/python3")
    return desktop_env(tmp_path_factory.mktemp("qgis_home"), QT_QPA_PLATFORM="offscreen")


@pytest.fixture(scope="module")
def qgis_styles(qgis_env, tmp_path_factory, lattice_run, osm_run, fit_run):
    script = tmp_path_factory.mktemp("script") / "styles.py"
    script.write_text(QGIS_SCRIPT)
    done = subprocess.run([QGIS_PYTHON, str(script), str(lattice_run), str(osm_run), str(fit_run)],
                          env=qgis_env, capture_output=True, text=True, timeout=180)  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.qgis
def test_qgis_finds_the_default_style_of_every_layer(qgis_styles, lattice_run, osm_run):
    for path in (lattice_run, osm_run):
        found = {
            key.split("|")[1]: v for key, v in qgis_styles.items() if key.startswith(str(path))
        }
        assert set(found) == set(_spatial_layers(path))
        for name, info in found.items():
            assert info["ok"] and info["message"] == "Loaded from Provider", name
        assert found["obstacles"]["type"] == "RuleRenderer"
        assert found["disambiguations"]["type"] == "categorizedSymbol"
        assert found["endpoints"]["type"] == "categorizedSymbol" and found["endpoints"]["labels"]


@pytest.mark.qgis
def test_fit_files_are_styled_too(qgis_styles, fit_run):
    found = {k.split("|")[1]: v for k, v in qgis_styles.items() if k.startswith(str(fit_run))}
    assert set(found) == {"window", "observed_points"} == set(_spatial_layers(fit_run))
    for name, info in found.items():
        assert info["ok"] and info["message"] == "Loaded from Provider", name
    dots = {s["color"] for rec in found["observed_points"]["features"] for s in rec["symbols"]}
    assert dots == {"#21409a"}  # every observed point drawn, in the one dark blue


def _fills(rec):
    return [s for s in rec["symbols"] if s["class"] == "SimpleFill"]


@pytest.mark.qgis
def test_true_disks_red_false_dashed_grey_disambiguated_marked(qgis_styles, lattice_run, osm_run):
    disks = qgis_styles[f"{lattice_run}|obstacles"]["features"]
    disks += qgis_styles[f"{osm_run}|obstacles"]["features"]
    sensed = {(bool(r["attrs"]["truth"]), bool(r["attrs"]["disambiguated"])) for r in disks}
    assert sensed == {(True, True), (True, False), (False, True), (False, False)}
    for rec in disks:
        assert len(_fills(rec)) == 1, rec  # exactly one rule matches every disk
        fill = _fills(rec)[0]
        crossed = any(s["class"] == "CentroidFill" for s in rec["symbols"])
        assert crossed == bool(rec["attrs"]["disambiguated"]), rec
        if rec["attrs"]["truth"]:
            assert fill["color"] == "#e31a1c" and fill["alpha"] > 0 and fill["style"] == "solid"
        else:
            assert fill["style"] == "no" and fill["outline_style"] == "dash"
            assert fill["color"] != "#e31a1c"


@pytest.mark.qgis
def test_route_and_legs_distinct_and_above_the_streets(qgis_styles, osm_run):
    def lines(name):
        (rec,) = qgis_styles[f"{osm_run}|{name}"]["features"][:1]
        return [s for s in rec["symbols"] if s["class"] == "SimpleLine"]

    streets = max(float(s["width"]) for s in lines("network_edges"))
    route = lines("route")
    legs = lines("route_legs")
    assert max(float(s["width"]) for s in route) > 3 * streets  # wide enough to read on top
    assert {s["color"] for s in route}.isdisjoint({s["color"] for s in legs})
    # one colour per leg (the PNG maps' palette), inside the route's wider casing
    assert legs[0]["color"] == "#1f5fd1" and route[-1]["style"] == "solid"
    assert max(float(s["width"]) for s in legs) < max(float(s["width"]) for s in route)
    ends = qgis_styles[f"{osm_run}|endpoints"]["features"]
    assert {r["attrs"]["role"] for r in ends} == {"source", "target"}
    assert len({tuple(s["color"] for s in r["symbols"]) for r in ends}) == 2
    window = qgis_styles[f"{osm_run}|window"]["features"]
    assert [_fills(r)[0]["style"] for r in window] == ["no"]  # outlined, not filled


def test_style_files_are_package_data():
    """The wheel ships oopgis/styles/*.qml and *.sld (pyproject package-data), one pair each."""
    import fnmatch

    try:
        import tomllib
    except ImportError:  # pragma: no cover (Python 3.10)
        import tomli as tomllib

    root = Path(__file__).resolve().parents[1]
    globs = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"
    ]["oopgis"]
    files = sorted(p.relative_to(root / "oopgis").as_posix()
                   for p in (root / "oopgis" / "styles").iterdir())  # fmt: skip
    assert files and all(any(fnmatch.fnmatch(f, g) for g in globs) for f in files)
    assert files == sorted(f"styles/{n}.{ext}" for n in _styles.STYLED_LAYERS
                           for ext in ("qml", "sld"))  # fmt: skip
