"""House rules that import-linter cannot see: private names, ``__all__``, plugin isolation.

The layer contracts themselves are checked by ``lint-imports`` (``[tool.importlinter]`` in
``pyproject.toml``); these tests check the rest of CONTRIBUTING.md's layer rules on the source text.
"""

from __future__ import annotations

import ast
import importlib
import re
import sys
from pathlib import Path

import pytest

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "oopgis"
SOURCES = sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _resolve(path: Path, node: ast.ImportFrom) -> str:
    """Absolute module name of a ``from ... import`` in ``path``."""
    if node.level == 0:
        return node.module or ""
    pkg = _module_name(path).split(".")
    if path.name != "__init__.py":
        pkg = pkg[:-1]
    base = pkg[: len(pkg) - (node.level - 1)]
    return ".".join([*base, node.module] if node.module else base)


def _package_of(module: str, is_package: bool) -> str:
    return module if is_package else module.rpartition(".")[0]


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_names_imported_across_packages(path):
    """A ``_private`` name is used only inside its own package (shared helpers are public)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    here = _package_of(_module_name(path), path.name == "__init__.py")
    bad = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.ImportFrom):
            continue
        target = _resolve(path, node)
        if not target.startswith("oopgis"):
            continue
        target_pkg = (
            target if (ROOT / Path(*target.split("."))).is_dir() else (target.rpartition(".")[0])
        )
        for alias in node.names:
            name = alias.name
            if not name.startswith("_") or name.startswith("__") or target_pkg == here:
                continue
            # oopgis's own private modules (_crs, _files, _validate, _version) are the shared
            # helpers of every layer; a subpackage's private module or name stays inside it
            if target == "oopgis" and (PACKAGE / f"{name}.py").is_file():
                continue
            bad.append(f"line {node.lineno}: {name} from {target}")
    assert not bad, bad


def test_the_qgis_plugin_never_imports_oopgis():
    """The plugin runs the oopgis command out of process (CONTRIBUTING.md): no import of oopgis."""
    plugin = sorted((ROOT / "qgis_plugin").rglob("*.py"))
    assert plugin
    for path in plugin:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module or ""]
            assert not any(n == "oopgis" or n.startswith("oopgis.") for n in names), path


PUBLIC = [
    _module_name(p)
    for p in SOURCES
    if not any(part.startswith("_") and part != "__init__.py" for part in p.relative_to(ROOT).parts)
    and p.name != "__main__.py"
]


@pytest.mark.parametrize("name", PUBLIC)
def test_every_public_module_has_a_correct_all(name):
    module = importlib.import_module(name)
    assert hasattr(module, "__all__"), f"{name} has no __all__"
    names = list(module.__all__)
    assert len(names) == len(set(names)), f"{name}.__all__ lists a name twice"
    missing = [n for n in names if not hasattr(module, n)]
    assert not missing, f"{name}.__all__ names what it does not define: {missing}"


def test_the_reference_rd_shares_no_code_with_oopgis():
    """``oopgis.testing`` is the tests' independent oracle: it imports nothing else of oopgis."""
    tree = ast.parse((PACKAGE / "testing.py").read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            assert node.level == 0 and not (node.module or "").startswith("oopgis"), node.lineno
        elif isinstance(node, ast.Import):
            assert not any(a.name.startswith("oopgis") for a in node.names), node.lineno


def test_benchmarks_never_import_the_tests():
    for path in sorted((ROOT / "benchmarks").glob("*.py")):
        text = path.read_text(encoding="utf-8")
        assert '"tests"' not in text and "from tests" not in text and "conftest" not in text, path


def test_the_analysis_knows_every_registered_pattern_parameter():
    """A parameter added to the registry must be a predictor the analysis models can use."""
    from oopgis.analysis.data import SHAPE_PARAMETERS
    from oopgis.processes.registry import PARAMETERS

    # proposals is a sampler budget, not a shape of the pattern
    assert set(PARAMETERS) - {"proposals"} <= set(SHAPE_PARAMETERS)


def _contract_layers() -> list[set[str]]:
    """The import-linter layers of ``pyproject.toml``, lowest first, without ``oopgis.``."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    (contract,) = [c for c in config["tool"]["importlinter"]["contracts"] if c["type"] == "layers"]
    return [
        {m.strip().removeprefix("oopgis.") for m in layer.split("|")}
        for layer in reversed(contract["layers"])
    ]


def _contributing_layers() -> list[set[str]]:
    """CONTRIBUTING.md's layer list, lowest first: ``; `` between layers, ``, `` within one."""
    text = (ROOT / "CONTRIBUTING.md").read_text(encoding="utf-8")
    # the sentence after the colon, up to its full stop (no layer name holds a full stop)
    match = re.search(r"The layers, lowest first[^:]*:(.*?)\.\s", text, flags=re.S)
    assert match, "CONTRIBUTING.md has no sentence 'The layers, lowest first ...: ...'"
    return [set(re.findall(r"`([^`]+)`", layer)) for layer in match.group(1).split(";")]


def test_contributing_lists_the_import_linter_layers():
    """CONTRIBUTING.md lists the ``[tool.importlinter]`` layers contract, layer by layer."""
    contract, written = _contract_layers(), _contributing_layers()
    assert all(written), f"CONTRIBUTING.md lists an empty layer: {written}"
    assert written == contract, (
        f"CONTRIBUTING.md's layers (lowest first) {written} are not pyproject.toml's {contract}"
    )
