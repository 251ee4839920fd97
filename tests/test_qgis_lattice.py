"""oopgis's GeoPackages opened in the QGIS desktop (Xvfb): no error, styled legs and endpoints.

QGIS (Debian ``qgis``) starts with ``--code SCRIPT`` in a throw-away profile. For each file the
script starts a new project (whose CRS is whatever QGIS picks from the first layer), loads
every layer of the file as a drag-and-drop would (``iface.addVectorLayer``, default styles
from ``layer_styles``), waits for the canvas, and records what the message bar holds, every
QgsMessageLog message, each layer's CRS and renderer, and saves the canvas as a PNG:

- the quick start's lattice run (``oopgis route --out route.gpkg --png route.png``): a
  network without CRS, which QGIS 3.22 met with "No transform available between Undefined
  Cartesian SRS and Custom CRS" while it was written as GeoPackage's ``srs_id = -1``;
- a lattice run whose route has two legs (a replan), whose ``route_legs`` are drawn one
  colour per leg, in the PNG maps' palette.

QGIS may abort on exit after the script's work, so the tests judge what the script wrote.
Without QGIS or Xvfb they skip, or fail when ``CI`` is set.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pyogrio
import pytest
from helpers import desktop_env, run_desktop, run_oopgis, skip_or_fail

pytestmark = [pytest.mark.slow, pytest.mark.qgis]  # starts the QGIS desktop (about 20 s)

#: The PNG maps' leg colours (oopgis.plot), which route_legs.qml repeats.
LEG_COLORS = ["#1f5fd1", "#e66100", "#7b2cbf", "#008a7a", "#c2185b", "#8c6d1f"]
#: A lattice seed whose RD route replans once after a true disk: two legs.
TWO_LEG_SEED = 5

SCRIPT = r"""
import json, os, traceback
from pathlib import Path
from qgis.core import Qgis, QgsApplication, QgsProject, QgsRectangle, QgsRenderContext
from qgis.PyQt.QtCore import QTimer
from qgis.utils import iface

CONFIG = json.loads(Path(@CONFIG@).read_text())  # QGIS exec()s the script: no __file__
OUT = Path(CONFIG["out"])
report = {"stage": "started", "scenes": {}}
log = []


def on_log(message, tag, level):
    log.append([tag, int(level), message])


QgsApplication.messageLog().messageReceived.connect(on_log)


def save():
    (OUT / "report.json").write_text(json.dumps(report, default=str, indent=1))


def fail():
    report["error"] = traceback.format_exc()
    save()
    os._exit(0)


def start(i):
    if i == len(CONFIG["scenes"]):
        report["stage"] = "done"
        save()
        os._exit(0)  # no "save the project?" dialog, no exit-time crash: the work is written
    try:
        scene = CONFIG["scenes"][i]
        project = QgsProject.instance()
        project.clear()
        iface.messageBar().clearWidgets()
        entry = {"log_start": len(log), "layers": {}}
        report["scenes"][scene["name"]] = entry
        for name in scene["layers"]:  # bottom first: each new layer goes on top
            layer = iface.addVectorLayer(scene["gpkg"] + "|layername=" + name, name, "ogr")
            if layer is None:
                entry["layers"][name] = None
                continue
            renderer = layer.renderer() if layer.isSpatial() else None
            info = {"valid": layer.isValid(), "crs_valid": layer.crs().isValid(),
                    "crs": layer.crs().description(), "features": layer.featureCount(),
                    "renderer": renderer.type() if renderer else None}
            if renderer is not None and renderer.type() == "categorizedSymbol":
                info["attribute"] = renderer.classAttribute()
                info["categories"] = [[str(c.value()), c.label(), c.symbol().color().name()]
                                      for c in renderer.categories()]
                info["shapes"] = [[sl.layerType(), sl.properties().get("name", "")]
                                  for c in renderer.categories()
                                  for sl in c.symbol().symbolLayers()]
            entry["layers"][name] = info
        focus = project.mapLayersByName(scene["zoom"])[0]
        extent = QgsRectangle(focus.extent())
        extent.grow(max(extent.width(), extent.height()) * 0.08)
        iface.mapCanvas().setExtent(extent)
        iface.mapCanvas().refreshAllLayers()
        save()
    except Exception:
        fail()
    QTimer.singleShot(3500, lambda: finish(i))


def finish(i):
    try:
        scene = CONFIG["scenes"][i]
        entry = report["scenes"][scene["name"]]
        entry["bar"] = [[w.title(), w.text(), int(w.level())]
                        for w in iface.messageBar().items()]
        entry["log"] = log[entry.pop("log_start"):]
        entry["project_crs"] = QgsProject.instance().crs().description()
        entry["project_crs_valid"] = QgsProject.instance().crs().isValid()
        iface.mapCanvas().saveAsImage(str(OUT / (scene["name"] + ".png")))
        save()
    except Exception:
        fail()
    QTimer.singleShot(500, lambda: start(i + 1))


save()
QTimer.singleShot(3000, lambda: start(0))
"""


def _route(cwd: Path, *args: str) -> None:
    code, _, err = run_oopgis("route", *args, "--progress=none", cwd=cwd)  # in this process
    assert code == 0, err


@pytest.fixture(scope="module")
def desktop(tmp_path_factory):
    """Run QGIS desktop under Xvfb over the two files; return its output folder and report."""
    qgis, xvfb = shutil.which("qgis"), shutil.which("xvfb-run")
    if qgis is None or xvfb is None:
        skip_or_fail("the QGIS desktop (qgis) and xvfb-run are needed")
    root = tmp_path_factory.mktemp("qgis_lattice")
    out, home = root / "out", root / "home"
    for folder in (out, home):
        folder.mkdir()
    _route(out, "--out", "route.gpkg", "--png", "route.png")  # the quick start
    _route(out, "--seed", str(TWO_LEG_SEED), "--out", "legs.gpkg", "--png", "legs.png")
    scenes = []
    for name, zoom in (("route", "network_edges"), ("legs", "route")):
        gpkg = out / f"{name}.gpkg"
        layers = [str(n) for n in pyogrio.list_layers(gpkg)[:, 0]]
        scenes.append({"name": f"qgis_{name}", "gpkg": str(gpkg), "layers": layers, "zoom": zoom})
    (out / "config.json").write_text(json.dumps({"out": str(out), "scenes": scenes}))
    script = out / "startup.py"
    script.write_text(SCRIPT.replace("@CONFIG@", repr(str(out / "config.json"))))
    run_desktop(script, desktop_env(home), out / "qgis.log")
    report_file = out / "report.json"
    assert report_file.is_file(), (out / "qgis.log").read_text()[-3000:]
    report = json.loads(report_file.read_text())
    assert "error" not in report, report["error"]
    assert report["stage"] == "done", report
    return out, report


def _colour_pixels(png: Path, colour: str, tol: int = 40) -> int:
    from PIL import Image

    img = np.asarray(Image.open(png).convert("RGB"), dtype=np.int32)
    rgb = np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)], dtype=np.int32)
    return int((np.abs(img - rgb).max(axis=2) <= tol).sum())


@pytest.mark.parametrize("scene", ["qgis_route", "qgis_legs"])
def test_lattice_layers_open_without_any_message(desktop, scene):
    _, report = desktop
    entry = report["scenes"][scene]
    assert entry["bar"] == []  # QGIS 3.22 said "No transform available between ..." here
    warnings = [m for m in entry["log"] if m[1] >= 1]  # Qgis.Warning and above
    assert warnings == []
    layers = entry["layers"]
    spatial = ("network_edges", "window", "obstacles", "route", "route_legs",
               "disambiguations", "endpoints")  # fmt: skip
    for name in spatial:
        info = layers[name]
        assert info["valid"] and info["features"] >= 0, (name, info)
        # a local frame, as QGIS calls it: no CRS (the layers are drawn as they are)
        assert not info["crs_valid"], (name, info)


def test_lattice_canvas_is_drawn(desktop):
    out, report = desktop
    png = out / "qgis_route.png"
    assert png.is_file() and png.stat().st_size > 20_000
    assert _colour_pixels(png, "#1f78b4") > 500  # the route's blue line is drawn
    assert _colour_pixels(png, "#2ca02c", tol=30) > 20  # the source's green triangle


def test_route_legs_are_categorized_in_the_png_palette(desktop):
    out, report = desktop
    legs = report["scenes"]["qgis_legs"]["layers"]["route_legs"]
    assert legs["features"] == 2
    assert legs["renderer"] == "categorizedSymbol"
    assert legs["attribute"] == 'to_string("leg" % 6)'
    assert [c[0] for c in legs["categories"]] == [str(i) for i in range(6)]
    assert [c[2] for c in legs["categories"]] == LEG_COLORS
    png = out / "qgis_legs.png"
    # both legs' colours are drawn on the canvas
    assert _colour_pixels(png, LEG_COLORS[0], tol=25) > 200
    assert _colour_pixels(png, LEG_COLORS[1], tol=25) > 200


def test_endpoints_are_the_png_and_html_symbols(desktop):
    _, report = desktop
    ends = report["scenes"]["qgis_legs"]["layers"]["endpoints"]
    assert [c[0] for c in ends["categories"]] == ["source", "target"]
    assert [c[2] for c in ends["categories"]] == ["#2ca02c", "#6a3d9a"]
    assert [shape for _, shape in ends["shapes"]] == ["triangle", "star"]
