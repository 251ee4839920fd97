"""Optional dependencies: each one missing is one line naming the extra that installs it.

A package is made missing by ``sys.modules[name] = None`` for it and its loaded submodules
(``import name`` then raises ImportError, as when it is not installed). The CLI commands that
need it exit 2 with one ``oopgis: error: ... pip install 'oopgis[EXTRA]'`` line and write
nothing; the Python API raises :class:`oopgis.errors.MissingDependencyError`. The extras of
``pyproject.toml`` are checked against :data:`oopgis._optional.EXTRAS`, and every import of an
optional package in ``oopgis/`` against a :func:`~oopgis._optional.require` before it.
"""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path

import networkx as nx
import numpy as np
import pandas as pd
import pytest
from helpers import TINY_DESIGN, assert_refused, data_file

from oopgis import _optional
from oopgis._optional import EXTRAS, require, require_installed
from oopgis.cli import main
from oopgis.errors import MissingDependencyError, OopgisError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
OAKLAND = data_file("osm/west-oakland.osm.bz2")
BAY = data_file("rasters/mobile_bay_landmask.tif")
OPTIMIZE = ["optimize", "--pattern", "strauss", "--n-true", "0", "--n-false", "10",
            "--composition", "independent", "--search", "d=0.5:15", "gamma=0:1",
            "--size", "21", "--from", "10,20", "--to", "10,1", "--window", "2,2,18,18",
            "--trials", "4", "--batch", "2", "--min-reps", "2",
            "--max-reps", "2", "--startup", "2", "--top", "1", "--certify-reps", "2"]  # fmt: skip
#: a lattice sweep small enough to analyse: two predictors that vary
ANALYSABLE = TINY_DESIGN.replace("replications = 2", "replications = 4").replace(
    "n_false = [4]\nd = [3.0]", "n_false = [4, 8]\nd = [3.0, 5.0]"
)


def _missing(monkeypatch, *names: str) -> None:
    """Make ``names`` (and every submodule already loaded) unimportable."""
    for name in names:
        for loaded in [m for m in sys.modules if m == name or m.startswith(f"{name}.")]:
            monkeypatch.setitem(sys.modules, loaded, None)
        monkeypatch.setitem(sys.modules, name, None)


def _line(module: str) -> str:
    """The pattern of the one line naming ``module``'s distribution and extra."""
    extra, package = EXTRAS[module]
    return rf" needs {re.escape(package)}: pip install 'oopgis\[{extra}\]'$"


# -- the CLI ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    from oopgis.experiment import Execution, run_sweep

    base = tmp_path_factory.mktemp("optional")
    design = base / "tiny.toml"
    design.write_text(ANALYSABLE, encoding="utf-8")
    run_sweep(design, base / "sweep", execution=Execution(backend="serial"))
    return base / "sweep"


CLI = {
    "folium": ["route", "--html", "{out}/map.html"],
    "osmium": ["route", "--osm-file", OAKLAND, "--radius", "50", "--cost", "100",
               "--out", "{out}/r.gpkg"],
    "osmnx": ["route", "--osm-file", OAKLAND, "--osm-engine", "osmnx", "--radius", "50",
              "--cost", "100", "--out", "{out}/r.gpkg"],
    "rasterio": ["route", "--raster", BAY, "--passable", "0", "--radius", "1500", "--cost",
                 "3000", "--out", "{out}/r.gpkg"],
    "matplotlib_scalebar": ["route", "--scenario", "aguascalientes", "--png", "{out}/map.png"],
    "optuna": [*OPTIMIZE, "--out", "{out}/best.gpkg"],
    "cmaes": [*OPTIMIZE, "--sampler", "cmaes"],
    "statsmodels": ["analyze", "{sweep}", "--out", "{out}/report"],
    "sklearn": ["analyze", "{sweep}", "--out", "{out}/report"],
}  # fmt: skip


@pytest.mark.parametrize("module", sorted(CLI))
def test_a_command_needing_a_missing_package_says_the_extra_in_one_line(
    module, monkeypatch, tmp_path, capsys, request
):
    sweep = request.getfixturevalue("sweep_dir") if module in ("statsmodels", "sklearn") else ""
    argv = [str(a).format(out=tmp_path, sweep=sweep) for a in CLI[module]]
    _missing(monkeypatch, module)
    if module == "matplotlib_scalebar":  # found when the map is drawn, after the snap notes
        code = main([*argv, "--progress", "none"])
        err = capsys.readouterr().err
        assert code == 2 and "Traceback" not in err
        errors = [line for line in err.splitlines() if line.startswith("oopgis: error:")]
        assert len(errors) == 1 and re.search(_line(module), errors[0]), err
        assert err.splitlines()[-1] == errors[0] and not list(tmp_path.iterdir())
        return
    assert_refused([*argv, "--progress", "none"], tmp_path, capsys, match=_line(module))


def test_the_dask_backend_says_the_extra_in_one_line(monkeypatch, tmp_path, capsys):
    design = tmp_path / "tiny.toml"
    design.write_text(TINY_DESIGN, encoding="utf-8")
    _missing(monkeypatch, "distributed")
    argv = ["sweep", design, "--out", tmp_path / "s", "--backend", "dask", "--progress", "none"]
    assert_refused(argv, tmp_path, capsys, match=_line("distributed"))


def test_the_lattice_quick_start_needs_no_optional_package(monkeypatch, tmp_path, capsys):
    _missing(monkeypatch, *EXTRAS)
    code = main(["route", "--out", str(tmp_path / "r.gpkg"), "--png", str(tmp_path / "r.png"),
                 "--progress", "none"])  # fmt: skip
    assert code == 0, capsys.readouterr().err
    assert (tmp_path / "r.gpkg").is_file() and (tmp_path / "r.png").is_file()


# -- the Python API --------------------------------------------------------------------------
def _raises(module: str):
    return pytest.raises(MissingDependencyError, match=_line(module))


def test_the_api_raises_missing_dependency_errors(monkeypatch, tmp_path):
    from oopgis.analysis import random_forest, robust_regression, zinb
    from oopgis.experiment import Execution, realize, run_sweep, trial_rng
    from oopgis.experiment.compare import parse_placement
    from oopgis.network import Network
    from oopgis.scenarios import paper_scenario
    from oopgis.sources.options import RasterOptions
    from oopgis.sources.osm import network_from_osm_file
    from oopgis.sources.raster import network_from_raster
    from oopgis.webmap import route_map

    _missing(monkeypatch, *EXTRAS)
    scen = paper_scenario()
    real = realize(scen, parse_placement("uniform n_true=2 n_false=2", scen.window).composition,
                   trial_rng(1, 0))  # fmt: skip
    with _raises("folium"):
        route_map(scen.network, real.field, real.traversal)
    with _raises("osmium"):
        network_from_osm_file(OAKLAND)
    with _raises("osmnx"):
        network_from_osm_file(OAKLAND, engine="osmnx")
    G = nx.MultiDiGraph(crs="EPSG:4326")
    G.add_node(1, x=-85.48, y=32.60)
    G.add_node(2, x=-85.47, y=32.60)
    G.add_edge(1, 2, length=940.0)
    with _raises("osmnx"):
        Network.from_osmnx(G)
    with _raises("rasterio"):
        network_from_raster(BAY, options=RasterOptions(passable=0))
    rng = np.random.default_rng(0)
    frame = pd.DataFrame({"a": rng.uniform(size=40), "b": rng.uniform(size=40)})
    frame["cost"] = frame["a"] + rng.uniform(size=40)
    frame["n_disambiguations"] = rng.integers(0, 3, 40)
    with _raises("statsmodels"):
        robust_regression(frame, ["a", "b"])
    with _raises("statsmodels"):
        zinb(frame, ["a"], ["b"])
    with _raises("sklearn"):
        random_forest(frame, ["a", "b"])
    design = tmp_path / "tiny.toml"
    design.write_text(TINY_DESIGN, encoding="utf-8")
    with _raises("distributed"):
        run_sweep(design, tmp_path / "s", execution=Execution(backend="dask"))
    assert not (tmp_path / "s").exists()


def test_the_error_is_an_import_error_and_an_oopgis_error(monkeypatch):
    _missing(monkeypatch, "folium")
    with pytest.raises(ImportError) as info:
        require("folium", extra="web", feature="an HTML map (--html)")
    err = info.value
    assert isinstance(err, OopgisError) and isinstance(err, MissingDependencyError)
    assert str(err) == "an HTML map (--html) needs folium: pip install 'oopgis[web]'"
    assert (err.package, err.extra, err.name) == ("folium", "web", "folium")
    with pytest.raises(MissingDependencyError, match=r"needs dask\[distributed\]: .*\[dask\]"):
        _missing(monkeypatch, "distributed")
        require_installed("distributed", extra="dask", feature="the dask backend")


def test_a_package_whose_own_dependency_is_missing_says_which(monkeypatch, tmp_path):
    """An installed package that fails to import names the module it lacks, not itself."""
    pkg = tmp_path / "folium"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("import oopgis_no_such_module_xyz\n", encoding="utf-8")
    for loaded in [m for m in sys.modules if m == "folium" or m.startswith("folium.")]:
        monkeypatch.delitem(sys.modules, loaded)
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(MissingDependencyError) as info:
        require("folium", extra="web", feature="an HTML map (--html)")
    assert str(info.value) == (
        "an HTML map (--html) needs folium, which cannot be imported (no module "
        "'oopgis_no_such_module_xyz'): pip install 'oopgis[web]'"
    )


# -- the extras and the import sites ---------------------------------------------------------
def _requirement_name(spec: str) -> str:
    return re.split(r"[<>=!~;\s]", spec, maxsplit=1)[0]


def test_the_extras_of_pyproject_install_every_optional_package():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    extras = project["optional-dependencies"]
    core = {_requirement_name(d) for d in project["dependencies"]}
    for module, (extra, package) in EXTRAS.items():
        assert package in {_requirement_name(d) for d in extras[extra]}, (module, extra)
        assert package.partition("[")[0] not in core, package  # optional, not core
    (everything,) = extras["all"]
    assert set(everything.removeprefix("oopgis[").removesuffix("]").split(",")) == {
        extra for extra, _ in EXTRAS.values()
    }
    assert _requirement_name(extras["test"][0]) == "oopgis[all,lint,docs]"
    assert all(re.fullmatch(r"[a-z-]+==[0-9.]+", d) for d in extras["lint"]), extras["lint"]
    assert {_requirement_name(d) for d in extras["lint"]} == {"ruff", "import-linter", "mypy"}
    assert "osmnx>=2.0,<3" in extras["osm"]


def _optional_top(node: ast.Import | ast.ImportFrom) -> str | None:
    names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""]
    if isinstance(node, ast.ImportFrom) and node.level:
        return None
    tops = {n.partition(".")[0] for n in names} & set(EXTRAS)
    return next(iter(tops), None)


def _required_before(func: ast.AST, top: str, line: int) -> bool:
    for node in ast.walk(func):
        if (isinstance(node, ast.Call) and getattr(node.func, "id", None) in
                ("require", "require_installed") and node.args
                and isinstance(node.args[0], ast.Constant)
                and str(node.args[0].value).partition(".")[0] == top
                and node.lineno <= line):  # fmt: skip
            return True
    return False


def test_every_import_of_an_optional_package_goes_through_require():
    """In oopgis/: in a function after ``require(...)`` of it, or under ``TYPE_CHECKING``."""
    bad = []
    for path in sorted((ROOT / "oopgis").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        guarded = {id(n) for node in ast.walk(tree) if isinstance(node, ast.If)
                   and getattr(node.test, "id", None) == "TYPE_CHECKING"
                   for n in ast.walk(node)}  # fmt: skip
        # the innermost function of each node (ast.walk reaches outer functions first)
        enclosing = {id(n): f for f in ast.walk(tree) if isinstance(f, ast.FunctionDef)
                     for n in ast.walk(f)}  # fmt: skip
        for node in ast.walk(tree):
            if not isinstance(node, ast.Import | ast.ImportFrom) or id(node) in guarded:
                continue
            top = _optional_top(node)
            func = enclosing.get(id(node))
            if top is not None and (func is None or not _required_before(func, top, node.lineno)):
                bad.append(f"{path.relative_to(ROOT)}:{node.lineno} {top}")
    assert not bad, bad
    assert _optional.__all__ == ["EXTRAS", "require", "require_installed"]
