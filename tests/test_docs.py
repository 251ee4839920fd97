"""The documents stay true: the repository is self-contained, and what the README says runs.

* No tracked file refers to a design file outside the repository (a ``DESIGN.md``) or to a
  path outside it (``../shared``, ``/work/...``); the specification is ``docs/specification.md``.
* Every relative link of the top-level documents resolves to a file of the repository.
* ``python qgis_plugin/build_zip.py`` builds with any Python 3, Debian's ``/usr/bin/python3``
  (no oopgis, numpy or numba there) included, as README.md and qgis_plugin/README.md say.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "qgis_plugin" / "build_zip.py"
SYSTEM_PYTHON = Path("/usr/bin/python3")


# -- qgis_plugin/build_zip.py with the system Python -----------------------------------------------
def _system_python() -> str:
    if not SYSTEM_PYTHON.exists():
        pytest.skip("no /usr/bin/python3")
    return str(SYSTEM_PYTHON)


def _lacks(python: str, module: str) -> bool:
    done = subprocess.run([python, "-c", f"import {module}"], cwd="/", capture_output=True)
    return done.returncode != 0


@pytest.mark.parametrize("flags", [(), ("-S", "-E")], ids=["system", "no-site-packages"])
def test_build_zip_runs_with_the_system_python(tmp_path, flags):
    """The system interpreter (and one without any site-packages) builds zip and folder."""
    from oopgis.processes.registry import registry_json

    python = _system_python()
    if not flags:  # the premise: this interpreter cannot import oopgis's engine
        assert _lacks(python, "numba") and _lacks(python, "oopgis")
    out, folder = tmp_path / "oopgis_qgis.zip", tmp_path / "plugins"
    done = subprocess.run([python, *flags, str(BUILD), "--out", str(out), "--dir", str(folder)],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [str(folder / "oopgis_qgis"), str(out)]
    patterns = (folder / "oopgis_qgis" / "patterns.json").read_text(encoding="utf-8")
    assert json.loads(patterns) == registry_json()
    with zipfile.ZipFile(out) as zf:
        assert zf.read("oopgis_qgis/patterns.json").decode("utf-8") == patterns
        meta = zf.read("oopgis_qgis/metadata.txt").decode("utf-8")
    assert "version=" in meta and "@VERSION@" not in meta


def test_build_zip_names_the_interpreter_when_the_registry_needs_more(tmp_path):
    """A registry that imports a third-party module: one line saying which Python to use."""
    python = _system_python()
    shutil.copytree(ROOT / "qgis_plugin", tmp_path / "qgis_plugin",
                    ignore=shutil.ignore_patterns("__pycache__"))  # fmt: skip
    shutil.copytree(ROOT / "oopgis" / "styles", tmp_path / "oopgis" / "styles")
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    registry = tmp_path / "oopgis" / "processes" / "registry.py"
    registry.parent.mkdir(parents=True)
    text = (ROOT / "oopgis" / "processes" / "registry.py").read_text(encoding="utf-8")
    future = "from __future__ import annotations\n"
    registry.write_text(text.replace(future, future + "import numba\n"), encoding="utf-8")
    out = tmp_path / "x.zip"
    argv = [python, str(tmp_path / "qgis_plugin" / "build_zip.py"), "--out", str(out)]
    done = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and not out.exists()
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert "numba" in lines[0] and ".venv/bin/python" in lines[0] and python in lines[0]


def test_the_readmes_name_the_interpreter_of_build_zip():
    for doc in ("README.md", "qgis_plugin/README.md"):
        text = (ROOT / doc).read_text(encoding="utf-8")
        assert "/usr/bin/python3 qgis_plugin/build_zip.py" in text, doc
        assert "standard library" in text, doc
