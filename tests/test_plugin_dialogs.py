"""The plugin's algorithms run from their own dialogs in the QGIS desktop, as a user runs them.

QGIS (Debian ``qgis``) starts under Xvfb with ``--code SCRIPT`` in a throw-away profile where
``qgis_process plugins enable`` turned the built plugin on. The script opens each algorithm's
dialog (``processing.createAlgorithmDialog``), fills only its required inputs (the layer, the
endpoints, the disk radius and cost), leaves every optional parameter at its widget's default,
presses Run and waits for the run to finish. It records what the dialog sent, the dialog's log,
the message bars and the layers the run loaded into the project with their renderers, and saves
the dialog and the map canvas as PNGs. Modal message boxes are recorded instead of shown. QGIS
may abort on exit after the script's work, so the test judges what the script wrote, not
QGIS's exit code. Without QGIS or Xvfb the tests skip, or fail when ``CI`` is set.
"""

from __future__ import annotations

import importlib.metadata
import json
from pathlib import Path

import pytest
from helpers import OOPGIS, data_file, desktop_profile, oopgis_json, run_desktop, run_oopgis

# starts the QGIS desktop and runs every algorithm
pytestmark = [pytest.mark.slow, pytest.mark.qgis]

# endpoints on the Aguascalientes streets (those of tests/test_qgis_plugin.py)
START = (-102.2790, 21.8740)
END = (-102.2645, 21.8640)
PBF = data_file("osm/aguascalientes.osm.pbf")
LEE = data_file("boundaries/lee_county_al.geojson")

SCRIPT = r"""
import json, os, time, traceback
from pathlib import Path
from qgis.core import QgsProject, QgsRectangle, QgsRenderContext, QgsVectorLayer
from qgis.PyQt.QtCore import QTimer
from qgis.PyQt.QtGui import QColor
from qgis.PyQt.QtWidgets import QMessageBox
from qgis.utils import iface, plugins

CONFIG = json.loads(Path(@CONFIG@).read_text())  # QGIS exec()s the script: no __file__
OUT = Path(CONFIG["out"])
report = {"stage": "started", "dialogs": {}, "boxes": [], "message_bar": []}


def save():
    (OUT / "report.json").write_text(json.dumps(report, default=repr))


def box(kind):
    # a modal box would wait for a click that never comes: record it, answer yes
    def record(*args, **kwargs):
        report["boxes"].append([kind] + [str(a) for a in args[1:3]])
        return QMessageBox.Yes
    return staticmethod(record)


for kind in ("warning", "critical", "question", "information"):
    setattr(QMessageBox, kind, box(kind))


def on_message(item, where):
    report["message_bar"].append({"where": where, "level": int(item.level()),
                                  "title": item.title(), "text": item.text()})


iface.messageBar().widgetAdded.connect(lambda item: on_message(item, "main window"))
STEPS = list(CONFIG["dialogs"])
state = {}


def describe(layer):
    renderer = layer.renderer() if hasattr(layer, "renderer") else None
    symbols = [sl.color().name() for s in renderer.symbols(QgsRenderContext())
               for sl in s.symbolLayers()] if renderer else []
    return {"renderer": renderer.type() if renderer else None,
            "features": layer.featureCount(), "symbol_colors": symbols,
            "source": layer.source()}


def open_next():
    try:
        if not STEPS:
            return finish_all()
        import processing
        from processing.core.ProcessingConfig import ProcessingConfig

        ProcessingConfig.setSettingValue(ProcessingConfig.KEEP_DIALOG_OPEN, True)
        name = STEPS.pop(0)
        params = dict(CONFIG["dialogs"][name])
        if "INPUT" in params:  # the layer by its key (compare_placements has none)
            params["INPUT"] = state["layers"][params["INPUT"]]
        report["stage"] = "dialog " + name
        save()
        dialog = processing.createAlgorithmDialog("oopgis:" + name, params)
        dialog.messageBar().widgetAdded.connect(lambda item: on_message(item, name))
        dialog.resize(1100, 760)
        dialog.show()
        entry = report["dialogs"][name] = {"finished": None}
        # what the dialog sends for the parameters left at their widgets' defaults
        sent = dialog.createProcessingParameters()
        alg = dialog.algorithm()
        entry["sent"] = {k: [type(v).__name__, repr(v)] for k, v in sent.items()}
        entry["optional"] = [p.name() for p in alg.parameterDefinitions()
                             if p.flags() & p.FlagOptional and not p.isDestination()]
        entry["run_button"] = dialog.runButton().text()
        state.update(dialog=dialog, name=name, before=set(QgsProject.instance().mapLayers()),
                     started=time.time())

        def finished(ok, results):
            entry["finished"] = bool(ok)
            entry["results"] = {k: v for k, v in results.items()
                                if isinstance(v, (int, float, str))}

        dialog.algorithmFinished.connect(finished)
        dialog.runButton().click()  # as the user presses Run
        QTimer.singleShot(500, wait)
    except Exception:
        report["error"] = traceback.format_exc()
        save()
        os._exit(0)


def wait():
    name, dialog = state["name"], state["dialog"]
    entry = report["dialogs"][name]
    if entry["finished"] is None and time.time() - state["started"] < CONFIG["timeout"]:
        QTimer.singleShot(500, wait)
        return
    QTimer.singleShot(1500, lambda: record(name, dialog))  # let the layers load and style


def record(name, dialog):
    try:
        entry = report["dialogs"][name]
        dialog.showLog()
        log = OUT / f"{name}_log.txt"
        dialog.saveLogToFile(str(log))
        entry["log"] = log.read_text(errors="replace")
        project = QgsProject.instance()
        added = [project.mapLayer(i) for i in project.mapLayers() if i not in state["before"]]
        entry["layers"] = {layer.name(): describe(layer) for layer in added}
        entry["order"] = [layer.name() for layer in project.layerTreeRoot().layerOrder()
                          if layer in added]
        dialog.repaint()
        dialog.grab().save(str(OUT / f"{name}_dialog.png"))
        if name == "rd_route":
            state["route"] = next(l for l in added if l.name() == "Route")
        dialog.close()
    except Exception:
        report["error"] = traceback.format_exc()
    save()
    QTimer.singleShot(500, open_next)


def finish_all():
    try:
        project = QgsProject.instance()
        for layer in project.mapLayers().values():  # the Alabama obstacles: not on this map
            if "lee" in layer.name().lower() or layer.id() in state["sample"]:
                project.layerTreeRoot().findLayer(layer.id()).setItemVisibilityChecked(False)
        route = state["route"]
        extent = QgsRectangle(route.extent())
        extent.grow(max(extent.width(), extent.height()) * 0.15)
        iface.mapCanvas().setDestinationCrs(route.crs())
        iface.mapCanvas().setExtent(extent)
        iface.mapCanvas().refreshAllLayers()
        report["stage"] = "ran"
    except Exception:
        report["error"] = traceback.format_exc()
    save()
    QTimer.singleShot(4000, shoot)  # let the canvas render


def shoot():
    try:
        iface.mapCanvas().saveAsImage(str(OUT / "canvas.png"))
        iface.mainWindow().grab().save(str(OUT / "window.png"))
        report["stage"] = "done"
    except Exception:
        report["error"] = traceback.format_exc()
    save()
    os._exit(0)  # no "save the project?" dialog, no exit-time crash: the work is written


def start():
    try:
        report["plugin_loaded"] = "oopgis_qgis" in plugins
        project = QgsProject.instance()
        state["layers"] = {}
        for key, (uri, name) in CONFIG["layers"].items():
            layer = QgsVectorLayer(uri, name, "ogr")
            assert layer.isValid(), uri
            if hasattr(layer.renderer(), "symbol"):  # not the styled observed obstacles
                layer.renderer().symbol().setColor(QColor("#969696"))  # the user's grey streets
            project.addMapLayer(layer)
            state["layers"][key] = layer
        state["sample"] = set()
        before = set(project.mapLayers())

        def remember():  # the layers sample_obstacles adds
            if state.get("name") == "sample_obstacles":
                state["sample"].update(set(project.mapLayers()) - before)
        project.layersAdded.connect(lambda layers: remember())
    except Exception:
        report["error"] = traceback.format_exc()
        save()
        os._exit(0)
    save()
    open_next()


save()
QTimer.singleShot(3000, start)
"""

#: the required inputs each dialog gets, as the user fills them; the rest stays as it opens
DIALOGS = {
    "sample_obstacles": {"INPUT": "window"},
    "rd_route": {
        "INPUT": "lines",
        "START_POINT": f"{START[0]!r},{START[1]!r} [EPSG:4326]",
        "END_POINT": f"{END[0]!r},{END[1]!r} [EPSG:4326]",
        "RADIUS": 40,
        "COST": 60,
    },
}
# the endpoints left empty too: the network's default corner nodes
DIALOGS["what_if"] = {"INPUT": "lines", "RADIUS": 40, "COST": 60}
# sampled points in Lee County, no window (the convex hull, with the command's warning)
DIALOGS["fit_obstacles"] = {"INPUT": "points"}
# no input at all: the baseline against 20 uniform disks on the paper's lattice
DIALOGS["compare_placements"] = {}
# the search's size small (its defaults are a long study), the rest as the dialog opens
DIALOGS["optimize_placement"] = {
    "INPUT": "lines", "RADIUS": 40, "COST": 60, "PATTERN": "strauss", "N": 8,
    "SEARCH": "d=50:400 gamma=0:1", "TRIALS": 4, "BATCH": 2, "MIN_REPS": 2, "MAX_REPS": 2,
    "STARTUP": 2, "TOP": 2, "CERTIFY_REPS": 6,
}  # fmt: skip
#: the dialogs without network fields (COST_FIELD)
NO_NETWORK = ("sample_obstacles", "fit_obstacles", "compare_placements")
#: what the dialogs' defaults are on the command line (oopgis route)
DEFAULTS = ("--pattern", "uniform", "--n-true", 10, "--n-false", 10, "--seed", 0)


@pytest.fixture(scope="module")
def dialogs(tmp_path_factory):
    """Run QGIS desktop under Xvfb with the startup script; return ``(report, folder)``."""
    out, env = desktop_profile(tmp_path_factory.mktemp("qgis_dialogs"))
    code, _, err = run_oopgis("sample", "--window-file", LEE, "--n-true", 15, "--n-false", 15,
                              "--radius", 300, "--cost", 100, "--seed", 1, "--out",
                              out / "observed.gpkg")  # fmt: skip
    assert code == 0, err
    config = {
        "out": str(out), "dialogs": DIALOGS, "timeout": 180,
        "layers": {"lines": [f"{PBF}|layername=lines", "aguascalientes lines"],
                   "window": [str(LEE), "lee county"],
                   "points": [f"{out / 'observed.gpkg'}|layername=points",
                              "lee observed obstacles"]},
    }  # fmt: skip
    (out / "config.json").write_text(json.dumps(config))
    script = out / "startup.py"
    script.write_text(SCRIPT.replace("@CONFIG@", repr(str(out / "config.json"))))
    run_desktop(script, env, out / "qgis.log", timeout=600)
    report_file = out / "report.json"
    assert report_file.is_file(), (out / "qgis.log").read_text()[-3000:]
    for png in sorted(out.glob("*.png")):
        print(f"screenshot: {png}")
    return json.loads(report_file.read_text()), out


def _cli(*args):
    return oopgis_json("route", "--lines", PBF, "--lines-layer", "lines", "--radius", 40,
                       "--cost", 60, *DEFAULTS, *args)  # fmt: skip


def test_the_script_ran_every_dialog(dialogs):
    report, out = dialogs
    assert "error" not in report, report["error"]
    assert report["stage"] == "done" and report["plugin_loaded"]
    assert set(report["dialogs"]) == set(DIALOGS)
    assert report["boxes"] == []  # no "unable to execute" or CRS question box
    for png in ("rd_route_dialog.png", "canvas.png"):
        assert (out / png).stat().st_size > 20_000, png  # drawn, not blank


@pytest.mark.parametrize("name", list(DIALOGS))
def test_a_dialog_with_its_defaults_runs(dialogs, name):
    """Required inputs only: the optional widgets' defaults run, with no error anywhere."""
    report, _ = dialogs
    entry = report["dialogs"][name]
    assert entry["run_button"] == "Run"
    sent, log = entry["sent"], entry["log"]
    left = [p for p in entry["optional"] if p not in DIALOGS[name]]
    assert left and set(left) <= set(sent)  # the dialog sends the optional ones too
    assert entry["finished"] is True, log[-3000:]
    assert "Execution completed in" in log and "Execution failed" not in log, log[-3000:]
    assert "oopgis failed" not in log and "Traceback" not in log, log[-3000:]
    # no empty option was passed on to oopgis
    (command,) = [line for line in log.splitlines() if line.strip().startswith(f"{OOPGIS} ")]
    assert not [w for w in command.split() if w.startswith("--") and w.endswith("=")], command
    # the provider's version in QGIS's run header, the command's path in its command line
    assert f"oopgis version: {importlib.metadata.version('oopgis')}\n" in log, log[:2000]
    assert command.strip().startswith(f"{OOPGIS} "), command
    if name not in NO_NETWORK:  # an empty field widget sends NULL: no --cost-field
        assert sent["COST_FIELD"] == ["QVariant", "NULL"], sent["COST_FIELD"]
        assert "--cost-field" not in command
    if name == "what_if":  # empty point widgets: the default endpoints
        assert sent["START_POINT"][1] in ("None", "''", "NULL"), sent["START_POINT"]
        assert "--from" not in command and "--to" not in command
    bad = [m for m in report["message_bar"] if m["level"] in (1, 2)]  # warning, critical
    assert bad == [], bad


def test_sample_obstacles_dialog_loads_styled_disks(dialogs):
    entry = dialogs[0]["dialogs"]["sample_obstacles"]
    layers = entry["layers"]
    assert set(layers) == {"Obstacles"}
    assert layers["Obstacles"]["renderer"] == "RuleRenderer"  # true red, false dashed
    assert layers["Obstacles"]["features"] == entry["results"]["COUNT"] == 20  # 10 + 10


def test_rd_route_dialog_loads_styled_layers(dialogs):
    entry = dialogs[0]["dialogs"]["rd_route"]
    layers = entry["layers"]
    assert set(layers) == {"Route", "Route legs", "Obstacles", "Disambiguations",
                           "Start and end points"}  # fmt: skip
    assert layers["Obstacles"]["renderer"] == "RuleRenderer"
    assert layers["Disambiguations"]["renderer"] == "categorizedSymbol"
    assert layers["Start and end points"]["renderer"] == "categorizedSymbol"
    assert "#1f78b4" in layers["Route"]["symbol_colors"]  # the blue route line
    assert "#e66100" in layers["Route legs"]["symbol_colors"]
    assert entry["order"] == ["Start and end points", "Disambiguations", "Route legs", "Route",
                              "Obstacles"]  # fmt: skip
    assert layers["Obstacles"]["features"] == 20 and layers["Route"]["features"] == 1
    ref = _cli(f"--from={START[0]},{START[1]}", f"--to={END[0]},{END[1]}")
    assert entry["results"]["TRAVEL_COST"] == pytest.approx(ref["cost"], rel=1e-12)
    assert entry["results"]["STATUS"] == ref["status"]


def test_what_if_dialog_loads_its_table_and_report(dialogs):
    entry = dialogs[0]["dialogs"]["what_if"]
    results = entry["results"]
    layers = entry["layers"]
    assert set(layers) == {"What-if table"}
    assert layers["What-if table"]["features"] == results["REPS_DONE"] == 100  # the default
    ref = _cli("--reps", 100)  # no endpoints: the default ones
    assert results["REACHED"] == ref["reached"]
    assert results["COST_MEAN"] == pytest.approx(ref["cost"]["mean"], rel=1e-12)
    html = Path(results["OUTPUT_HTML"])  # created by default, a temporary file
    assert html.is_file() and "<svg" in html.read_text()


def test_fit_obstacles_dialog_gives_its_diagnosis_and_figure(dialogs):
    results = dialogs[0]["dialogs"]["fit_obstacles"]["results"]
    assert results["N"] == 30 and results["VERDICT"] in json.loads(results["P_VALUES"])
    assert json.loads(results["BEST_PARAMETERS"])  # the verdict's fitted parameters
    png = Path(results["OUTPUT_PNG"])  # created by default, a temporary file
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_compare_placements_dialog_loads_its_table(dialogs):
    entry = dialogs[0]["dialogs"]["compare_placements"]
    assert entry["layers"]["Compare table"]["features"] == 2  # the baseline and uniform
    assert entry["results"]["REFERENCE"] == "none" and entry["results"]["REPS_DONE"] == 10


def test_optimize_placement_dialog_loads_the_styled_worst_case(dialogs):
    entry = dialogs[0]["dialogs"]["optimize_placement"]
    layers = entry["layers"]
    assert layers["Obstacles of the worst case"]["renderer"] == "RuleRenderer"
    assert layers["Obstacles of the worst case"]["features"] == 8
    assert "#1f78b4" in layers["Route of the worst case"]["symbol_colors"]
    assert entry["order"] == ["Route of the worst case", "Obstacles of the worst case"]
    assert set(json.loads(entry["results"]["BEST_PARAMETERS"])) == {"d", "gamma"}
