"""The plugin's algorithms with every optional parameter given empty, as dialogs and scripts do.

A Processing dialog sends every parameter, the ones the user left alone included, and
``qgis_process ... PARAM=`` sends an empty one as a NULL value; scripts pass ``None``, ``''`` or
NaN. Each algorithm runs on shipped data with its required inputs only, then with every
optional parameter (enumerated from ``parameterDefinitions()``: those flagged optional, so a
parameter added later is covered) given empty in each of those ways, and must succeed with the
result of the run that left them out: the same outputs, the same oopgis command line, the same
output layer. Without QGIS the tests skip, or fail when ``CI`` is set.
"""

from __future__ import annotations

import json
import re
import subprocess

import pyogrio
import pytest
from helpers import QGIS_PROCESS, data_file
from test_qgis_plugin import END, START, _point

# starts QGIS (its own interpreter, and qgis_process)
pytestmark = [pytest.mark.slow, pytest.mark.qgis]

PBF_LINES = f"{data_file('osm/aguascalientes.osm.pbf')}|layername=lines"
ENDS = {"START_POINT": _point(START), "END_POINT": _point(END)}
#: the required inputs of each case (the endpoints are optional: one rd_route case leaves them)
LEE = str(data_file("boundaries/lee_county_al.geojson"))
CASES = {
    "sample_obstacles": ("sample_obstacles", {"INPUT": LEE}),
    "rd_route": ("rd_route", {"INPUT": PBF_LINES, **ENDS, "RADIUS": 40, "COST": 60}),
    "rd_route default endpoints": ("rd_route", {"INPUT": PBF_LINES, "RADIUS": 40, "COST": 60}),
    "what_if": ("what_if", {"INPUT": PBF_LINES, **ENDS, "RADIUS": 40, "COST": 60, "REPS": 5}),
    # the paper's lattice: the baseline against the default uniform placement
    "compare_placements": ("compare_placements", {"REPS": 2}),
}
#: the ways a parameter is left empty in QGIS's own interpreter
EMPTY = ("none", "blank", "nan")

SCRIPT = r"""
import json, math, sys
from qgis.core import (QgsApplication, QgsProcessingFeedback,
                       QgsProcessingParameterDefinition)
app = QgsApplication([], False)
app.initQgis()
sys.path[:0] = ["/usr/share/qgis/python/plugins", sys.argv[1]]
from processing.core.Processing import Processing
Processing.initialize()
import processing
from oopgis_qgis.provider import OopgisProvider
PROVIDER = OopgisProvider()
QgsApplication.processingRegistry().addProvider(PROVIDER)
config = json.load(open(sys.argv[2]))
registry = QgsApplication.processingRegistry()
OPTIONAL = QgsProcessingParameterDefinition.FlagOptional
EMPTY = {"none": lambda p: None, "blank": lambda p: "",
         "nan": lambda p: math.nan if p.type() in ("number", "distance") else None}


class Feedback(QgsProcessingFeedback):
    def __init__(self):
        super().__init__()
        self.commands, self.log = [], []
    def pushCommandInfo(self, text):
        self.commands.append(text)
    def pushInfo(self, text):
        self.log.append(text)
    def reportError(self, text, fatalError=False):
        self.log.append("ERROR " + text)


def run(alg_id, params):
    feedback = Feedback()
    try:
        res = processing.run(alg_id, params, feedback=feedback)
    except Exception as exc:
        return {"error": str(exc), "commands": feedback.commands, "log": feedback.log}
    out = {k: v for k, v in res.items()
           if isinstance(v, (int, float, str)) and not k.startswith("OUTPUT")}
    return {"results": out, "commands": feedback.commands, "log": feedback.log}


out = {"optional": {}, "runs": {}}
for case, (name, given) in config["cases"].items():
    alg_id = "oopgis:" + name
    alg = registry.algorithmById(alg_id)
    optional = [p for p in alg.parameterDefinitions()
                if p.flags() & OPTIONAL and p.name() not in given]
    out["optional"][case] = [p.name() for p in optional]
    runs = {"omitted": {}}
    runs.update({way: {p.name(): empty(p) for p in optional} for way, empty in EMPTY.items()})
    for way, empties in runs.items():
        params = dict(given, **empties, OUTPUT=config["outputs"][case][way])
        out["runs"][f"{case} {way}"] = run(alg_id, params)
print("RESULT " + json.dumps(out, default=str))
"""


def _outputs(folder, case, ways):
    return {way: str(folder / f"{case.replace(' ', '_')}-{way}.gpkg") for way in ways}


@pytest.fixture(scope="module")
def empty_runs(qgis, tmp_path_factory, plugin_path):
    """Run :data:`SCRIPT` once: the optional parameters of each case and every run."""
    folder = tmp_path_factory.mktemp("empty_options")
    cases = {case: [name, given] for case, (name, given) in CASES.items()}
    outputs = {case: _outputs(folder, case, ("omitted", *EMPTY)) for case in CASES}
    config = folder / "config.json"
    config.write_text(json.dumps({"cases": cases, "outputs": outputs}))
    script = folder / "empty_options.py"
    script.write_text(SCRIPT)
    done = subprocess.run(["/usr/bin/python3", str(script), str(plugin_path), str(config)],
                          env=qgis, capture_output=True, text=True, timeout=900)  # fmt: skip
    lines = [line for line in done.stdout.splitlines() if line.startswith("RESULT ")]
    assert lines, done.stdout[-3000:] + done.stderr[-3000:]
    result = json.loads(lines[-1][len("RESULT ") :])
    result["outputs"] = outputs
    return result


#: options whose value is a file the run writes or keeps (a temporary path, or the cache)
_PATHS = re.compile(r"^--(lines|out|table|window-file|obstacles)=.*$")


def _command(run):
    """The oopgis command line of a run, its temporary paths and the cache left out."""
    (command,) = [c for c in run["commands"] if "oopgis" in c.split(" ")[0]]
    words = command.split(" ")[1:]
    words = [_PATHS.sub(r"--\1=PATH", w) for w in words if not w.startswith("--cache=")]
    return words


def _features(path):
    """Every feature of the output layer: attributes and geometry (WKB), in order."""
    layer = next(n for n, _ in pyogrio.list_layers(path) if n != "layer_styles")
    df = pyogrio.read_dataframe(path, layer=layer)
    geometry = list(df.geometry.to_wkb()) if "geometry" in df.columns else []
    rows = df.drop(columns="geometry", errors="ignore").to_dict("records")
    # NaN (no value) compares unequal to itself: None stands for it
    rows = [{k: None if v != v else v for k, v in row.items()} for row in rows]
    return rows, geometry


def _check(runs, case, way, reference_output, output):
    ref, run = runs[f"{case} omitted"], runs[f"{case} {way}"]
    assert "error" not in ref, ref
    assert "error" not in run, f"{case}, optional parameters {way}: {run['error']}"
    assert not [line for line in run["log"] if line.startswith("ERROR")], run["log"]
    assert run["results"] == ref["results"], way
    assert _command(run) == _command(ref), way
    assert _features(output) == _features(reference_output), way


@pytest.mark.parametrize("case", list(CASES))
def test_optional_parameters_come_from_the_definitions(empty_runs, case):
    """The enumeration is the definitions' (so it grows with them), not a hand list."""
    optional = empty_runs["optional"][case]
    given = CASES[case][1]
    assert optional and not set(optional) & set(given)
    if case == "compare_placements":  # no pattern parameters: its placements are texts
        expected = {"SCENARIO", "PLACEMENTS", "PATTERNS", "RADIUS", "COST", "TRUE_BETA",
                    "SENSOR", "SEED", "CACHE", "OUTPUT_GPKG", "OUTPUT_HTML",
                    "OUTPUT_RUNS"}  # fmt: skip
        assert expected <= set(optional), expected - set(optional)
        return
    expected = {"N", "TRUE_SHARE", "D", "GAMMA", "TRUE_BETA"}
    expected.add("OUTPUT_HTML" if case == "what_if" else "OUTPUT_GPKG")
    if case != "sample_obstacles":
        expected |= {"COST_FIELD", "DIRECTION_FIELD", "SPEED_FIELD", "RASTER", "WINDOW",
                     "OBSTACLES", "MAX_SNAP", "KEEP_CLEAR", "TOLERANCE", "PENALTY_FACTOR",
                     "CACHE", "PASSABLE", "VALUE_FORWARD"}  # fmt: skip
    if case == "rd_route default endpoints":
        expected |= {"START_POINT", "END_POINT"}
    assert expected <= set(optional), expected - set(optional)


@pytest.mark.parametrize("way", EMPTY)
@pytest.mark.parametrize("case", list(CASES))
def test_empty_optional_parameters_are_unset(empty_runs, case, way):
    """None, '' and NaN for every optional parameter: the run of the parameters left out."""
    outputs = empty_runs["outputs"][case]
    _check(empty_runs["runs"], case, way, outputs["omitted"], outputs[way])


@pytest.mark.parametrize("case", list(CASES))
def test_empty_optional_parameters_on_the_command_line(qgis, empty_runs, case, tmp_path):
    """``qgis_process run ... PARAM=`` (a NULL value) for every optional parameter."""
    name, given = CASES[case]
    output = tmp_path / "empty.gpkg"
    argv = [QGIS_PROCESS, "--json", "run", f"oopgis:{name}", "--"]
    argv += [f"{k}={v}" for k, v in given.items()]
    argv += [f"{k}=" for k in empty_runs["optional"][case]]
    argv.append(f"OUTPUT={output}")
    done = subprocess.run(argv, env=qgis, capture_output=True, text=True, timeout=300)
    text = done.stdout + done.stderr
    assert done.returncode == 0, text
    results = json.loads(done.stdout)["results"]
    ref = empty_runs["runs"][f"{case} omitted"]
    assert "error" not in ref, ref
    expected = ref["results"]
    assert {k: results.get(k) for k in expected} == expected
    assert _features(output) == _features(empty_runs["outputs"][case]["omitted"])
    assert not re.search(r" --[\w-]+=(\s|$)", text), text  # no empty option was passed on
