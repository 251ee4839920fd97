"""Test helpers: the repository's data folder (failing loudly on a missing file), lattice runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import oopgis as og

#: The smallest sweep design worth running: a Strauss false-only cell on a 21 x 21 lattice.
TINY_DESIGN = """
name = "tiny"
pattern = "strauss"
composition = "false"
replications = 2
seed = 11
[grid]
n_false = [4]
d = [3.0]
gamma = [0.0]
[network]
kind = "lattice"
size = 21
source = [10.0, 20.0]
target = [10.0, 1.0]
window = [2.0, 2.0, 18.0, 18.0]
"""

#: The repository's ``data/`` folder (installed as the package ``oopgis.data``).
DATA = Path(__file__).resolve().parents[1] / "data"


def data_file(relative: str) -> Path:
    """Path of a file of ``data/``; a missing file fails the test (it is part of the repository)."""
    path = DATA / relative
    if not path.is_file():
        pytest.fail(f"data file {path} is missing from the repository")
    return path


def run_with_both_outcomes(crs=None):
    """Paper lattice and the first seed whose RD traversal senses a true and a false obstacle."""
    sc = og.paper_scenario(crs=crs)
    for seed in range(200):
        rng = np.random.default_rng(seed)
        field = og.sample_field(
            sc.window,
            og.Composition.mixed(50, 50),
            rng,
            radius=sc.radius,
            cost=sc.cost,
            sensor=sc.sensor,
        )
        trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
        if trav.event_true.any() and (~trav.event_true).any():
            return sc, field, trav
    pytest.fail("no seed in 0..199 gives a traversal with both disambiguation outcomes")


# -- executed notebooks ---------------------------------------------------------------------------
def code_cells(nb) -> dict:
    """The notebook's code cells by cell id."""
    return {c.get("id"): c for c in nb.cells if c.cell_type == "code"}


def png_count(cell) -> int:
    """How many ``image/png`` outputs a cell holds."""
    return sum("image/png" in o.get("data", {}) for o in cell.get("outputs", []))


def check_figures(nb, figure_cells: dict, name: str) -> None:
    """Fail unless each figure cell holds at least its count of PNGs and no cell errored."""
    cells = code_cells(nb)
    for cell_id, least in figure_cells.items():
        assert cell_id in cells, f"figure cell {cell_id!r} is missing from {name}"
        n = png_count(cells[cell_id])
        assert n >= least, f"cell {cell_id!r} shows {n} figure(s), expected at least {least}"
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.output_type == "error"]  # fmt: skip
    assert not errors, errors


# -- the one-line error contract -------------------------------------------------------------------
def snapshot(root: Path) -> dict[str, str]:
    """Every path under ``root``: a file's sha256, or ``dir`` (to prove nothing changed)."""
    import hashlib

    out = {}
    for p in sorted(root.rglob("*")):
        rel = str(p.relative_to(root))
        out[rel] = "dir" if p.is_dir() else hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def assert_refused(argv, root: Path, capsys, match: str = "") -> str:
    """Run ``oopgis argv`` in-process; require exit 2, one ``oopgis: error:`` line, no change.

    ``root`` is the folder whose every file must stay byte-identical (and gain nothing). Returns
    the error line.
    """
    import re

    from oopgis.cli import main

    before = snapshot(root)
    capsys.readouterr()
    code = main([str(a) for a in argv])
    _, err = capsys.readouterr()
    lines = err.splitlines()
    assert code == 2, err
    assert len(lines) == 1, err
    assert lines[0].startswith("oopgis: error:"), err
    assert "Traceback" not in err
    assert re.search(match, lines[0]), lines[0]
    assert snapshot(root) == before
    return lines[0]


# -- QGIS desktop under Xvfb -------------------------------------------------------------------
def desktop_env(home: Path, **extra: str) -> dict[str, str]:
    """The environment QGIS desktop runs in: a private HOME and runtime folder, system Python.

    The test's virtual environment is dropped (QGIS runs Debian's Python and its own
    packages); ``extra`` adds variables (``QGIS_PLUGINPATH``, ``OOPGIS_COMMAND``).
    """
    import os

    runtime = home / "xdg"
    runtime.mkdir(mode=0o700, exist_ok=True)
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}  # fmt: skip
    path = [p for p in env.get("PATH", "").split(os.pathsep) if ".venv" not in p]
    env.update(HOME=str(home), XDG_RUNTIME_DIR=str(runtime),
               PATH=os.pathsep.join(["/usr/bin", *path]), **extra)  # fmt: skip
    return env


def run_desktop(script: Path, env: dict[str, str], log_file: Path, *, timeout: float = 240) -> None:
    """Run ``qgis --code script`` under Xvfb, then end QGIS and Xvfb whatever they do.

    QGIS may hang or abort on exit after the script's work: the caller judges the run by what
    the script wrote, never by the exit code.
    """
    import contextlib
    import os
    import shutil
    import signal
    import subprocess

    qgis, xvfb = shutil.which("qgis"), shutil.which("xvfb-run")
    argv = [xvfb, "-a", "-s", "-screen 0 1600x1000x24", qgis, "--nologo", "--noversioncheck",
            "--code", str(script)]  # fmt: skip
    with log_file.open("w") as log:
        proc = subprocess.Popen(argv, env=env, stdout=log, stderr=subprocess.STDOUT,
                                start_new_session=True)  # fmt: skip
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            log.write(f"\ntimed out after {timeout:g} s\n")
        finally:  # QGIS and Xvfb, started here in their own session
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
