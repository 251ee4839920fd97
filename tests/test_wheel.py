"""The built wheel: installed alone in a fresh venv, it carries its data and runs from anywhere.

The wheel is built from a copy of the checkout (so no ``build/`` folder is left in it), installed
with ``--no-deps`` in a venv without system site packages, and its dependencies are borrowed
from this interpreter's site-packages through a ``.pth`` file, which puts them *after* the
venv's own site-packages: ``oopgis`` itself is imported from the wheel (asserted), never from
the checkout or from the editable install.
"""

from __future__ import annotations

import importlib.metadata
import json
import os
import re
import shutil
import site
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
#: Largest accepted wheel (the data folder is about 1 MB).
MAX_WHEEL_BYTES = 2.5e6
#: The kinds of file of data/ (pyproject's package-data), and its __init__.py.
DATA_SUFFIXES = {".toml", ".md", ".bz2", ".pbf", ".tif", ".geojson", ".py"}
_NOT_SOURCES = shutil.ignore_patterns(
    ".git", ".venv", "build", "dist", "*.egg-info", "__pycache__", ".*_cache", ".hypothesis",
    "*.gpkg", "*.png", "*.parquet",
)  # fmt: skip


def _run(argv, **kwargs):
    done = subprocess.run(argv, capture_output=True, text=True, timeout=600, **kwargs)
    assert done.returncode == 0, f"{argv}\n{done.stdout}\n{done.stderr}"
    return done


def _has_build_requirements() -> bool:
    """Whether this environment already satisfies ``[build-system] requires``."""
    try:
        version = importlib.metadata.version("setuptools")
        importlib.metadata.version("wheel")
    except importlib.metadata.PackageNotFoundError:
        return False
    return int(version.split(".")[0]) >= 68


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel built from a copy of the checkout."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    shutil.copytree(ROOT, src, ignore=_NOT_SOURCES)
    argv = [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp / "dist")]
    if _has_build_requirements():
        argv.append("--no-build-isolation")  # else pip fetches setuptools from the index
    _run([*argv, str(src)])
    (path,) = (tmp / "dist").glob("oopgis-*.whl")
    return path


@pytest.fixture(scope="module")
def venv(tmp_path_factory, wheel) -> Path:
    """A fresh venv (no system site packages) with the wheel installed: its interpreter."""
    root = tmp_path_factory.mktemp("venv") / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(root)])
    python = root / "bin" / "python"
    _run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "-q",
          str(wheel)])  # fmt: skip
    purelib = _run([str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"])
    deps = [p for p in site.getsitepackages() if Path(p).is_dir()]
    Path(purelib.stdout.strip(), "_oopgis_test_dependencies.pth").write_text(
        "".join(f"{p}\n" for p in deps), encoding="utf-8"
    )
    return python


@pytest.fixture
def run_venv(venv, tmp_path):
    """Run the venv's interpreter in ``tmp_path`` (outside the checkout), checkout-free env."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "PYTHONSAFEPATH")}  # fmt: skip
    env["MPLBACKEND"] = "Agg"

    def run(*args: str):
        return _run([str(venv), *args], cwd=tmp_path, env=env)

    return run


def test_wheel_is_small_and_carries_data_and_types(wheel):
    assert wheel.stat().st_size < MAX_WHEEL_BYTES
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {"oopgis/data/osm/aguascalientes.osm.bz2", "oopgis/py.typed",
            "oopgis/datasets.py", "oopgis/data/__init__.py"} <= names  # fmt: skip
    data = {p.relative_to(ROOT).as_posix() for p in (ROOT / "data").rglob("*")
            if p.suffix in DATA_SUFFIXES and "__pycache__" not in p.parts}  # fmt: skip
    assert len(data) >= 23  # 10 designs, 3 scenarios, 7 samples, 2 READMEs, __init__.py
    assert {f"oopgis/{p}" for p in data} <= names  # every file of data/, as oopgis/data/...
    code = {p.relative_to(ROOT).as_posix() for p in (ROOT / "oopgis").rglob("*.py")
            if "__pycache__" not in p.parts}  # fmt: skip
    assert code <= names  # every module of every package
    assert not any(n.startswith(("data/", "tests/", "benchmarks/")) for n in names)
    # the kernels built ahead of time, and the wheel tagged for this platform
    assert any(n.startswith("oopgis/_kernels/_aot.") and n.endswith((".so", ".pyd")) for n in names)
    assert "oopgis/_kernels/signatures.json" in names
    assert not wheel.name.endswith("-none-any.whl")


def test_installed_package_and_data_come_from_the_wheel(run_venv, venv):
    script = """
import importlib.metadata, json
import oopgis, oopgis.datasets as ds
print(json.dumps({
    "file": oopgis.__file__,
    "data_dir": str(ds.data_dir()),
    "sample": str(ds.sample("aguascalientes")),
    "sample_exists": ds.sample("aguascalientes").is_file(),
    "designs": ds.designs(),
    "scenarios": ds.scenarios(),
    "samples": sorted(ds.samples()),
    "version": importlib.metadata.version("oopgis"),
}))
"""
    out = json.loads(run_venv("-c", script).stdout)
    prefix = str(venv.parent.parent) + os.sep
    for key in ("file", "data_dir", "sample"):
        assert out[key].startswith(prefix), (key, out[key])
    assert out["sample_exists"]
    assert len(out["designs"]) == 10 and "strauss-false" in out["designs"]
    assert {"aguascalientes", "auburn", "mobile_bay_minefield"} <= set(out["scenarios"])
    assert {"aguascalientes", "mobile-bay", "lee-county", "helsinki"} <= set(out["samples"])
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert out["version"] == project["version"]


def test_a_fresh_install_compiles_nothing(run_venv):
    """The first route of a fresh install runs the wheel's kernels: numba is not even imported."""
    script = (
        "import json, sys\n"
        "from oopgis._kernels import aot_status\n"
        "from oopgis.cli import main\n"
        "try:\n    main(['route', '--json'])\nexcept SystemExit:\n    pass\n"
        "print(json.dumps([aot_status(), 'numba' in sys.modules]), file=sys.stderr)\n"
    )
    done = run_venv("-c", script)
    assert json.loads(done.stderr.strip().splitlines()[-1]) == ["in use", False]
    assert json.loads(done.stdout)["cost"] > 99


def test_route_runs_a_packaged_scenario_by_name(run_venv):
    done = run_venv("-m", "oopgis", "route", "--scenario", "aguascalientes", "--placement",
                    "regular", "--seed", "5", "--json", "--progress", "none")  # fmt: skip
    summary = json.loads(done.stdout)
    assert summary["status"] == "reached" and summary["cost"] > 0


def test_sweep_dry_run_of_a_packaged_design_by_name(run_venv, tmp_path):
    out = tmp_path / "out"
    done = run_venv("-m", "oopgis", "sweep", "strauss-false", "--out", str(out), "--dry-run")
    assert "330000" in done.stdout.replace(",", "")  # the trial count of the design


#: What `pip install oopgis` installs: no optional feature's package (pyproject's extras).
CORE = {"numpy", "scipy", "numba", "shapely", "pyproj", "pyogrio", "geopandas", "pandas",
        "pyarrow", "networkx", "matplotlib", "tqdm", "tomli"}  # fmt: skip


def test_wheel_requires_only_the_core_and_names_every_extra(wheel):
    (meta,) = [n for n in zipfile.ZipFile(wheel).namelist() if n.endswith(".dist-info/METADATA")]
    lines = zipfile.ZipFile(wheel).read(meta).decode("utf-8").splitlines()
    requires = [
        line.split(":", 1)[1].strip() for line in lines if line.startswith("Requires-Dist:")
    ]
    core = {re.split(r"[<>=!~;\s\[]", r, maxsplit=1)[0] for r in requires if "extra ==" not in r}
    assert core == CORE
    extras = {line.split(":", 1)[1].strip() for line in lines if line.startswith("Provides-Extra:")}
    assert {"osm", "raster", "plot", "web", "optimize", "analysis", "dask", "all", "lint",
            "test"} <= extras  # fmt: skip
    assert 'osmnx<3,>=2.0; extra == "osm"' in requires


def test_the_package_list_is_pyproject_alone():
    # setup.py only builds the kernel module; packages and data are pyproject's
    setup_py = (ROOT / "setup.py").read_text(encoding="utf-8")
    assert "packages" not in setup_py and "package_dir" not in setup_py
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]
    listed = set(tool["setuptools"]["packages"])
    found = {p.parent.relative_to(ROOT).as_posix().replace("/", ".")
             for p in (ROOT / "oopgis").rglob("__init__.py")}  # fmt: skip
    data = {"oopgis.data", *(f"oopgis.data.{p.name}" for p in (ROOT / "data").iterdir()
                             if p.is_dir() and p.name != "__pycache__")}  # fmt: skip
    assert listed == found | data
    assert tool["setuptools"]["package-dir"] == {"oopgis": "oopgis", "oopgis.data": "data"}


def test_ci_installs_once_and_ends_with_the_readme_test_command():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    (command,) = [line for line in readme.splitlines()
                  if line.startswith("python3 -m venv") and ".[test]" in line]  # fmt: skip
    ci = [line for line in (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
          if line.strip() and not line.lstrip().startswith("#")]  # fmt: skip
    assert ci[-1] == command
    installs = [i for i, line in enumerate(ci) if "pip install" in line]
    assert len(installs) == 2 and installs[-1] == len(ci) - 1  # once, and the README's no-op
    gates = [i for i, line in enumerate(ci) if "ruff check" in line or "mypy" in line]
    assert installs[0] < min(gates) and max(gates) < installs[1]
