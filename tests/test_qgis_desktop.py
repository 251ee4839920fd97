"""The plugin in the QGIS desktop: started under Xvfb, ``rd_route`` run from a startup script.

QGIS (Debian ``qgis``) starts with ``--code SCRIPT`` in a throw-away profile where
``qgis_process plugins enable`` turned the built plugin on. The script waits for the desktop,
loads the street network of the kept GeoPackage (styled by its own ``layer_styles``), runs
``oopgis:rd_route`` through ``processing.runAndLoadResults``, records the layers the project
then holds and their renderers, and saves the map canvas as a PNG. QGIS may abort on exit
after the script's work, so the test judges what the script wrote, not QGIS's exit code.
Without QGIS or Xvfb the test skips, or fails when ``CI`` is set.
"""

from __future__ import annotations

import json

import pytest
from helpers import data_file, desktop_profile, oopgis_json, run_desktop

pytestmark = [pytest.mark.slow, pytest.mark.qgis]  # starts the QGIS desktop (about half a minute)

# endpoints on the Aguascalientes streets (those of tests/test_qgis_plugin.py)
START = (-102.2790, 21.8740)
END = (-102.2645, 21.8640)

SCRIPT = r"""
import json, os, traceback
from pathlib import Path
from qgis.core import QgsProject, QgsRectangle, QgsRenderContext, QgsVectorLayer
from qgis.PyQt.QtCore import QTimer
from qgis.utils import iface, plugins

CONFIG = json.loads(Path(@CONFIG@).read_text())  # QGIS exec()s the script: no __file__
OUT = Path(CONFIG["out"])
report = {"stage": "started"}


def save():
    (OUT / "report.json").write_text(json.dumps(report, default=str))


def finish():
    try:
        iface.mapCanvas().saveAsImage(str(OUT / "canvas.png"))
        iface.mainWindow().grab().save(str(OUT / "window.png"))
        report["stage"] = "done"
    except Exception:
        report["error"] = traceback.format_exc()
    save()
    os._exit(0)  # no "save the project?" dialog, no exit-time crash: the work is written


def work():
    try:
        import processing

        report["plugin_loaded"] = "oopgis_qgis" in plugins
        report["stage"] = "running rd_route"
        save()
        params = dict(CONFIG["params"])
        params.update(OUTPUT="TEMPORARY_OUTPUT", OUTPUT_LEGS="TEMPORARY_OUTPUT",
                      OUTPUT_OBSTACLES="TEMPORARY_OUTPUT",
                      OUTPUT_DISAMBIGUATIONS="TEMPORARY_OUTPUT",
                      OUTPUT_ENDPOINTS="TEMPORARY_OUTPUT", OUTPUT_GPKG=CONFIG["gpkg"])
        result = processing.runAndLoadResults("oopgis:rd_route", params)
        report["travel_cost"] = result["TRAVEL_COST"]
        # the kept GeoPackage opened as by drag-and-drop: its default style applies by itself
        streets = QgsVectorLayer(CONFIG["gpkg"] + "|layername=network_edges", "streets", "ogr")
        project = QgsProject.instance()
        project.addMapLayer(streets, False)
        project.layerTreeRoot().insertLayer(-1, streets)  # at the bottom, under the outputs
        order = [layer.name() for layer in project.layerTreeRoot().layerOrder()]
        report["order"] = order
        report["layers"] = {}
        for layer in project.mapLayers().values():
            renderer = layer.renderer()
            symbols = [sl.color().name() for s in renderer.symbols(QgsRenderContext())
                       for sl in s.symbolLayers()] if renderer else []
            report["layers"][layer.name()] = {
                "renderer": renderer.type() if renderer else None,
                "features": layer.featureCount(), "symbol_colors": symbols,
                "style": layer.styleManager().currentStyle(),
            }
        route = project.mapLayersByName("Route")[0]
        extent = QgsRectangle(route.extent())
        extent.grow(max(extent.width(), extent.height()) * 0.15)
        iface.mapCanvas().setExtent(extent)
        iface.mapCanvas().refreshAllLayers()
        report["stage"] = "ran"
    except Exception:
        report["error"] = traceback.format_exc()
    save()
    QTimer.singleShot(4000, finish)  # let the canvas render


save()
QTimer.singleShot(3000, work)
"""


@pytest.fixture(scope="module")
def desktop(tmp_path_factory):
    """Run QGIS desktop under Xvfb with the startup script; return its output folder."""
    out, env = desktop_profile(tmp_path_factory.mktemp("qgis_desktop"))
    params = {
        "INPUT": f"{data_file('osm/aguascalientes.osm.pbf')}|layername=lines",
        "START_POINT": f"{START[0]!r},{START[1]!r} [EPSG:4326]",
        "END_POINT": f"{END[0]!r},{END[1]!r} [EPSG:4326]",
        "RADIUS": 40, "COST": 60, "N_TRUE": 15, "N_FALSE": 15, "ON_NETWORK": True, "SEED": 2,
    }  # fmt: skip
    gpkg = out / "route.gpkg"
    (out / "config.json").write_text(json.dumps({"out": str(out), "params": params,
                                                 "gpkg": str(gpkg)}))  # fmt: skip
    script = out / "startup.py"
    script.write_text(SCRIPT.replace("@CONFIG@", repr(str(out / "config.json"))))
    run_desktop(script, env, out / "qgis.log")
    return out, params


def test_rd_route_in_the_desktop_loads_styled_layers(desktop):
    out, params = desktop
    report_file = out / "report.json"
    assert report_file.is_file(), (out / "qgis.log").read_text()[-3000:]
    report = json.loads(report_file.read_text())
    assert "error" not in report, report["error"]
    assert report["stage"] == "done" and report["plugin_loaded"]
    layers = report["layers"]
    assert {"Route", "Route legs", "Obstacles", "Disambiguations", "Start and end points",
            "streets"} <= set(layers)  # fmt: skip
    # styled: oopgis's renderers, not QGIS's random single symbols
    assert layers["Obstacles"]["renderer"] == "RuleRenderer"
    assert layers["Disambiguations"]["renderer"] == "categorizedSymbol"
    assert layers["Start and end points"]["renderer"] == "categorizedSymbol"
    assert "#1f78b4" in layers["Route"]["symbol_colors"]  # the blue route line
    assert "#e66100" in layers["Route legs"]["symbol_colors"]  # the legs, the PNG's palette
    assert layers["streets"]["symbol_colors"] == ["#969696"]  # grey, from the GeoPackage
    # drawn in oopgis's order, top first, whatever order Processing loaded them in; the
    # streets below everything
    assert report["order"] == ["Start and end points", "Disambiguations", "Route legs", "Route",
                               "Obstacles", "streets"]  # fmt: skip
    # the same cost as the command line on the same data and seed
    ref = oopgis_json("route", "--lines", data_file("osm/aguascalientes.osm.pbf"),
                      "--lines-layer", "lines", f"--from={START[0]},{START[1]}",
                      f"--to={END[0]},{END[1]}", "--radius", 40, "--cost", 60, "--n-true", 15,
                      "--n-false", 15, "--on-network", "--seed", 2)  # fmt: skip
    assert report["travel_cost"] == pytest.approx(ref["cost"], rel=1e-12)
    canvas = out / "canvas.png"
    assert canvas.is_file() and canvas.stat().st_size > 20_000  # a drawn map, not a blank
