"""The QGIS plugin's patterns come from the one registry, through the generated ``patterns.json``.

``qgis_plugin/build_zip.py`` writes ``patterns.json`` (``registry_json()``) into the built
plugin; the plugin (which never imports oopgis) reads its ``PATTERN`` choices and per-pattern
parameters from it, and its sources name no pattern or per-pattern parameter themselves.
"""

from __future__ import annotations

import ast
import importlib.util
import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from helpers import QGIS_PROCESS, qgis_profile

from oopgis.processes.registry import PATTERNS, registry_json

ROOT = Path(__file__).resolve().parents[1]
PLUGIN_SOURCE = ROOT / "qgis_plugin"
BUILD = PLUGIN_SOURCE / "build_zip.py"
#: the algorithms with a ``PATTERN`` parameter (fit and compare take none)
ALGORITHMS = ("sample_obstacles", "rd_route", "what_if", "optimize_placement")


def _build(*args):
    done = subprocess.run([sys.executable, str(BUILD), *map(str, args)],
                          capture_output=True, text=True, timeout=300)  # fmt: skip
    assert done.returncode == 0, done.stderr


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The plugin folder ``build_zip.py --dir`` builds."""
    root = tmp_path_factory.mktemp("plugin_registry")
    _build("--dir", root)
    return root / "oopgis_qgis"


def _registry_parameters():
    """Every parameter of the registry once, by name."""
    return {p["name"]: p for s in registry_json() for p in s["parameters"]}


def test_built_patterns_json_is_the_registry(built):
    assert json.loads((built / "patterns.json").read_text(encoding="utf-8")) == registry_json()
    assert [s["name"] for s in registry_json()] == list(PATTERNS)


def test_the_zip_holds_the_same_patterns_json(built, tmp_path):
    out = tmp_path / "oopgis_qgis.zip"
    _build("--out", out)
    with zipfile.ZipFile(out) as zf:
        assert zf.read("oopgis_qgis/patterns.json") == (built / "patterns.json").read_bytes()


def test_patterns_json_is_generated_not_kept_in_the_source_tree():
    assert not (PLUGIN_SOURCE / "oopgis_qgis" / "patterns.json").exists()


def test_the_plugin_registry_module_reads_the_mirror(built):
    """``oopgis_qgis/registry.py`` is standard library only: load it without QGIS."""
    spec = importlib.util.spec_from_file_location("_built_plugin_registry", built / "registry.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.names() == list(PATTERNS)
    assert module.names("cluster") == [k for k, s in PATTERNS.items() if s.kind == "cluster"]
    params = {p["name"]: p for p in module.parameters()}
    expected = _registry_parameters()
    assert list(params) == list(expected)
    for name, param in params.items():
        assert {k: v for k, v in param.items() if k != "patterns"} == expected[name]
        assert param["patterns"] == [k for k, s in PATTERNS.items() if name in s.parameter_names]
        assert module.option(name) == "--" + name.replace("_", "-")


def _string_constants(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            yield node.lineno, node.value


def test_the_plugin_writes_no_pattern_or_parameter_name_itself():
    """No literal pattern name (``"strauss"``, a list of them) or per-pattern parameter
    (``"D"``, ``"--gamma"``, ``"kappa"``) in the plugin's sources: they come from the JSON."""
    patterns = set(PATTERNS) | {"binomial"}
    params = set(_registry_parameters())
    forbidden = patterns | params | {p.upper() for p in params} | {f"--{p}" for p in params}
    sources = sorted((PLUGIN_SOURCE / "oopgis_qgis").glob("*.py"))
    assert {"base.py", "sample_obstacles.py", "rd_route.py", "what_if.py",
            "optimize_placement.py", "compare_placements.py", "fit_obstacles.py"} <= {
        p.name for p in sources
    }  # the pattern parameters (base) and the algorithms that pass them  # fmt: skip
    found = [
        f"{path.name}:{line}: {text!r}"
        for path in sources
        for line, text in _string_constants(path)
        if text.strip().lower() in forbidden or text.strip() in forbidden
    ]
    assert not found, found
    assert not [p.name for p in sources if "PATTERNS =" in p.read_text(encoding="utf-8")]


@pytest.fixture(scope="module")
def qgis_env(tmp_path_factory, built):
    """A private QGIS profile with the built plugin enabled."""
    return qgis_profile(tmp_path_factory.mktemp("qgis_home_registry"), built.parent)


@pytest.mark.parametrize("alg", ALGORITHMS)
@pytest.mark.qgis
def test_qgis_shows_the_registry_patterns_and_parameters(qgis_env, alg):
    done = subprocess.run([QGIS_PROCESS, "--json", "help", f"oopgis:{alg}"], env=qgis_env,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    params = json.loads(done.stdout)["parameters"]
    options = params["PATTERN"]["raw_definition"]["options"]
    assert options == list(PATTERNS)
    default = params["PATTERN"]["default_value"]  # enums take their names (PATTERN=strauss)
    assert (default if isinstance(default, str) else options[default]) == next(iter(PATTERNS))
    for name, spec in _registry_parameters().items():
        param = params[name.upper()]
        raw = param["raw_definition"]
        assert param["optional"], name
        assert raw["parameter_type"] == "number", name
        assert raw["data_type"] == (0 if spec["integer"] else 1), name  # Integer / Double
        if spec["minimum"] is not None:
            assert raw["min"] == spec["minimum"], name
        if spec["maximum"] is not None:
            assert raw["max"] == spec["maximum"], name
        # the registry's own help line, in QGIS's voice (no command-line flag)
        assert spec["help"] in param["help"] and "--" not in param["help"], name
