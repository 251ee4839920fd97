"""Test helpers: the repository's data folder (failing loudly on a missing file), lattice runs."""

from __future__ import annotations

import difflib
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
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
            og.Composition.independent(50, 50),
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


#: What a fresh run may legitimately print differently, each replaced by a placeholder (in
#: this order): absolute paths (temporary folders, the checkout, site-packages), memory
#: addresses, dates and clock times, durations (a number with a unit of time), and
#: floating-point numbers, also in sizes such as ``1017.6x529.306`` (their last digits may
#: move with the numerical libraries). Integers (trials, rows, reached runs, nodes) are counts
#: a seeded run reproduces, and stay.
_VARYING = (
    (re.compile(r"(?<![\w.~-])/(?:[\w.@+~=-]+/)*[\w.@+~=-]*"), "<path>"),
    (re.compile(r"\b0x[0-9a-fA-F]+\b"), "<addr>"),
    (re.compile(r"\b\d{4}-\d\d-\d\d(?:[T ]\d\d:\d\d(?::\d\d(?:\.\d+)?)?)?\b"), "<date>"),
    (re.compile(r"\b\d+:\d\d(?::\d\d)?(?:\.\d+)?\b"), "<time>"),
    (re.compile(r"\b\d+(?:\.\d+)?\s*(?:ns|µs|us|ms|s|sec|secs|seconds?|min|minutes?|h)\b"),
     "<time>"),
    (re.compile(r"(?:(?<![\w.])|(?<=\dx))[-+]?(?:\d+\.\d*|\.\d+)(?:[eE][-+]?\d+)?"
                r"|\b\d+[eE][-+]?\d+\b"), "<num>"),
)  # fmt: skip


def normalise_text(text: str) -> list[str]:
    """The lines of ``text`` with the :data:`_VARYING` parts replaced, blanks collapsed.

    Runs of blanks become one space (column alignment follows the width of the numbers),
    lines are stripped, and empty lines dropped.
    """
    lines = []
    for line in text.splitlines():
        for pattern, placeholder in _VARYING:
            line = pattern.sub(placeholder, line)
        line = " ".join(line.split())
        if line:
            lines.append(line)
    return lines


class _Tables(HTMLParser):
    """The tables of an HTML output: each one's header rows (cell texts) and body row labels."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: list[dict] = []
        self._part: str | None = None  # "thead" or "tbody"
        self._row: list[str] | None = None
        self._cell: list[str] | None = None
        self._label: bool = False

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append({"header": [], "rows": []})
        elif tag in ("thead", "tbody"):
            self._part = tag
        elif tag == "tr" and self.tables:
            self._row = []
        elif tag in ("th", "td") and self._row is not None:
            self._cell, self._label = [], tag == "th"

    def handle_endtag(self, tag):
        if tag in ("th", "td") and self._cell is not None and self._row is not None:
            text = " ".join(normalise_text("".join(self._cell)))
            if self._part == "thead" or self._label:
                self._row.append(text)
            self._cell = None
        elif tag == "tr" and self._row is not None:
            key = "header" if self._part == "thead" else "rows"
            self.tables[-1][key].append(self._row)
            self._row = None
        elif tag in ("thead", "tbody"):
            self._part = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def _html_signature(html: str) -> tuple:
    """A table: its header rows and, per body row, its labels; other HTML: its text."""
    parser = _Tables()
    parser.feed(html)
    if not parser.tables:
        return ("html", tuple(normalise_text(re.sub(r"<[^>]+>", " ", html))))
    return tuple(
        ("table", tuple(map(tuple, t["header"])), f"{len(t['rows'])} rows",
         tuple(" | ".join(r) for r in t["rows"]))
        for t in parser.tables
    )  # fmt: skip


def _joined(value) -> str:
    return "".join(value) if isinstance(value, list) else str(value)


def _merged_streams(outputs) -> list[dict]:
    """The outputs with consecutive chunks of one stream joined into one output."""
    merged: list[dict] = []
    for out in outputs:
        last = merged[-1] if merged else {}
        if (out.get("output_type") == "stream" and last.get("output_type") == "stream"
                and last.get("name") == out.get("name")):  # fmt: skip
            last["text"] += _joined(out.get("text", ""))
        elif out.get("output_type") == "stream":
            merged.append({**out, "text": _joined(out.get("text", ""))})
        else:
            merged.append(out)
    return merged


def output_signature(cell) -> list[tuple]:
    """What a code cell's outputs show, without what legitimately varies between runs.

    In order, one entry per output: consecutive stream outputs of one stream are merged (the
    kernel splits a stream wherever it flushed) and give their normalised lines
    (:func:`normalise_text`); an error gives its exception name; a display or result gives its
    output type and MIME types, with ``image/png`` counted only (pixels follow the plotting
    libraries), ``text/html`` tables by header rows, row count and row labels (other HTML by
    its text), ``text/markdown`` by its text, and ``text/plain`` by its text only when it is
    the sole textual form (beside HTML it is the same table, wrapped to the console).
    """
    signature: list[tuple] = []
    for out in _merged_streams(cell.get("outputs", [])):
        kind = out.get("output_type")
        if kind == "stream":
            signature.append(("stream", out.get("name"), *normalise_text(out["text"])))
        elif kind == "error":
            signature.append(("error", out.get("ename", "")))
        else:
            data = out.get("data", {})
            entry: list = [kind, *sorted(data)]
            if "text/html" in data:
                entry.append(_html_signature(_joined(data["text/html"])))
            if "text/markdown" in data:
                entry.append(("markdown", *normalise_text(_joined(data["text/markdown"]))))
            if "text/plain" in data and "text/html" not in data:
                entry.append(("plain", *normalise_text(_joined(data["text/plain"]))))
            signature.append(tuple(entry))
    return signature


def _describe(signature: list[tuple]) -> str:
    """A cell's outputs counted by kind: ``1 stream, 12 image/png, 1 table (29 rows)``."""
    counts: dict[str, int] = {}
    for entry in signature:
        kinds = [entry[0]] if entry[0] in ("stream", "error") else []
        kinds += [m for m in entry[1:] if m == "image/png"]
        for part in entry[1:]:
            if isinstance(part, tuple) and part and isinstance(part[0], tuple):
                kinds += [f"table ({t[2]})" for t in part if t[0] == "table"]
        if not kinds:
            kinds = ["markdown"] if "text/markdown" in entry else [str(entry[0])]
        for k in kinds:
            counts[k] = counts.get(k, 0) + 1
    return ", ".join(f"{n} {k}" for k, n in counts.items()) or "no output"


def assert_outputs_match(committed, fresh, name: str) -> None:
    """Fail, naming each cell, where the committed outputs differ from a fresh run's.

    Code cells are matched by cell id (else by position) and compared by
    :func:`output_signature`; the message gives, per differing cell, both sides' counts by
    kind and the first lines that differ.
    """

    def by_id(nb) -> dict:
        cells = [c for c in nb.cells if c.cell_type == "code"]
        return {c.get("id") or f"#{i}": c for i, c in enumerate(cells)}

    old, new = by_id(committed), by_id(fresh)
    problems = []
    if list(old) != list(new):
        problems.append(f"code cells differ: committed {list(old)}, fresh run {list(new)}")
    for cell_id in (k for k in old if k in new):
        a, b = output_signature(old[cell_id]), output_signature(new[cell_id])
        if a != b:
            diff = difflib.unified_diff(
                [repr(e) for e in a], [repr(e) for e in b], "committed", "fresh run", n=0,
                lineterm="",
            )  # fmt: skip
            detail = "\n    ".join([line[:300] for line in diff][2:8])
            problems.append(
                f"cell {cell_id!r}: committed {_describe(a)}; fresh run {_describe(b)}\n    "
                + detail
            )
    assert not problems, (
        f"{name}: the committed outputs are stale (re-execute with notebooks/run.py):\n  "
        + "\n  ".join(problems)
    )


def execute_stripped(path: Path, cwd: Path, figure_cells: dict):
    """Execute a copy of the notebook ``path`` without its outputs, in a kernel working in ``cwd``.

    As a fresh checkout runs it; then fail unless its figure cells show their figures
    (:func:`check_figures`) and its outputs match the committed ones
    (:func:`assert_outputs_match`). Returns the executed notebook.
    """
    import nbclient
    import nbformat

    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    client = nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(cwd)}}
    )
    client.execute()
    check_figures(nb, figure_cells, path.name)
    assert_outputs_match(nbformat.read(path, as_version=4), nb, path.name)
    return nb


# -- GeoPackages ---------------------------------------------------------------------------------
def ogrinfo_layers(path: Path) -> list[str]:
    """The layer names ``ogrinfo -ro`` lists for ``path``, in its order (GDAL's own reading).

    Without ogrinfo the test skips, or fails when ``CI`` is set.
    """
    exe = shutil.which("ogrinfo")
    if exe is None:
        skip_or_fail("ogrinfo (GDAL command line tools) is not on PATH")
    out = subprocess.run(
        [exe, "-ro", str(path)], capture_output=True, text=True, check=True, timeout=60
    ).stdout
    return [m.group(1) for m in re.finditer(r"^\d+: (\w+)", out, flags=re.MULTILINE)]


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


# -- the oopgis command ----------------------------------------------------------------------------
#: The oopgis command the QGIS plugin runs: ``OOPGIS_COMMAND``, else this interpreter's script.
OOPGIS = os.environ.get("OOPGIS_COMMAND") or str(Path(sys.executable).parent / "oopgis")


def run_oopgis(*args, cwd: Path | None = None) -> tuple[int, str, str]:
    """``oopgis ARGS`` (in folder ``cwd``): its exit status, standard output and standard error.

    The reference runs of tests that compare against the command. Unless ``OOPGIS_COMMAND``
    names another command, they run in this process (``oopgis.cli.main``, what this
    interpreter's ``oopgis`` script calls), which saves each run a fresh interpreter's start-up
    and kernel load (about 2 s of the 2.5 s).
    """
    import contextlib
    import io

    argv = [str(a) for a in args]
    if os.environ.get("OOPGIS_COMMAND"):
        done = subprocess.run([OOPGIS, *argv], capture_output=True, text=True, timeout=300,
                              cwd=cwd)  # fmt: skip
        return done.returncode, done.stdout, done.stderr
    from oopgis.cli import main

    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
    finally:
        os.chdir(here)
    return code, out.getvalue(), err.getvalue()


def oopgis_json(*args, cwd: Path | None = None) -> dict:
    """``oopgis ARGS --json --progress=none`` (:func:`run_oopgis`), which must succeed: its JSON."""
    import json

    code, out, err = run_oopgis(*args, "--json", "--progress=none", cwd=cwd)
    assert code == 0, err[-2000:]
    return json.loads(out)


# -- QGIS: qgis_process, the built plugin, the desktop under Xvfb ----------------------------------
QGIS_PROCESS = (
    os.environ.get("QGIS_PROCESS")
    or shutil.which("qgis_process.bin")
    or ("/usr/bin/qgis_process.bin" if Path("/usr/bin/qgis_process.bin").exists() else None)
)
#: The plugin's ``build_zip.py``.
BUILD_PLUGIN = Path(__file__).resolve().parents[1] / "qgis_plugin" / "build_zip.py"


def skip_or_fail(msg: str) -> None:
    """Skip the test for want of ``msg``, or fail it when ``CI`` is set (CI has everything)."""
    if os.environ.get("CI"):
        pytest.fail(msg)
    pytest.skip(msg)


def build_plugin(folder: Path) -> Path:
    """Build the plugin into ``folder`` (``build_zip.py --dir``): its ``oopgis_qgis`` folder."""
    done = subprocess.run([sys.executable, str(BUILD_PLUGIN), "--dir", str(folder)],
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert (folder / "oopgis_qgis" / "metadata.txt").is_file()
    return folder / "oopgis_qgis"


def qgis_profile(home: Path, plugins: Path, *, offscreen: bool = True, **extra: str) -> dict:
    """The environment of a private QGIS profile in ``home`` with the plugin of ``plugins`` on.

    ``qgis_process plugins enable`` turns it on (headless); ``offscreen`` keeps
    ``QT_QPA_PLATFORM=offscreen`` in the environment returned (not for the desktop);
    ``extra`` adds variables (``OOPGIS_COMMAND``). Without qgis_process the test skips, or
    fails when ``CI`` is set.
    """
    if QGIS_PROCESS is None:
        skip_or_fail("qgis_process.bin not found (apt-get install qgis python3-qgis)")
    # the system Python first on PATH: qgis_process's embedded Python finds its prefix
    # through ``python3`` on PATH, and a venv's or pyenv's lacks QGIS's SIP and bindings
    env = desktop_env(home, QGIS_PLUGINPATH=str(plugins), **extra)
    headless = {**env, "QT_QPA_PLATFORM": "offscreen"}
    done = subprocess.run([QGIS_PROCESS, "plugins", "enable", "oopgis_qgis"], env=headless,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    return headless if offscreen else env


def desktop_profile(root: Path) -> tuple[Path, dict]:
    """A folder for the QGIS desktop's output and the environment of its profile.

    ``root`` gets ``plugins/`` (the built plugin), ``home/`` (the profile, plugin enabled) and
    ``out/`` (returned). Without the desktop, xvfb-run or qgis_process the test skips, or
    fails when ``CI`` is set.
    """
    if shutil.which("qgis") is None or shutil.which("xvfb-run") is None or QGIS_PROCESS is None:
        skip_or_fail("the QGIS desktop (qgis) and xvfb-run are needed")
    plugins, out, home = root / "plugins", root / "out", root / "home"
    for folder in (plugins, out, home):
        folder.mkdir()
    build_plugin(plugins)
    return out, qgis_profile(home, plugins, offscreen=False, OOPGIS_COMMAND=OOPGIS)


def desktop_env(home: Path, **extra: str) -> dict[str, str]:
    """The environment QGIS desktop runs in: a private HOME and runtime folder, system Python.

    The test's virtual environment is dropped (QGIS runs Debian's Python and its own
    packages); ``extra`` adds variables (``QGIS_PLUGINPATH``, ``OOPGIS_COMMAND``).
    """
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
    import signal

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


#: A QGIS script that runs one algorithm and presses Cancel (from another thread, as a user
#: would while QGIS waits) once it reports progress; it prints RESULT, ELAPSED and ALIVE (the
#: pids whose command line still holds ``{marker}``). ``{call}`` is the ``processing.run``
#: algorithm id and parameters, written with ``sys.argv[2:]`` for the paths given.
_CANCEL_SCRIPT = r"""
import os, sys, threading, time
from pathlib import Path
from qgis.core import QgsApplication, QgsProcessingException, QgsProcessingFeedback
app = QgsApplication([], False)
app.initQgis()
sys.path[:0] = ["/usr/share/qgis/python/plugins", sys.argv[1]]
from processing.core.Processing import Processing
Processing.initialize()
import processing
from oopgis_qgis.provider import OopgisProvider
PROVIDER = OopgisProvider()  # referenced: QGIS does not keep the Python object alive
QgsApplication.processingRegistry().addProvider(PROVIDER)

class Cancel(QgsProcessingFeedback):
    def __init__(self):
        super().__init__()
        threading.Thread(target=self.watch, daemon=True).start()
    def watch(self):
        while self.progress() <= 0:
            time.sleep(0.05)
        self.cancel()

def alive():
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            if MARKER in Path(f"/proc/{pid}/cmdline").read_bytes():
                found.append(pid)
        except OSError:
            pass
    return found

start = time.time()
try:
    processing.run(CALL, feedback=Cancel())
    print("RESULT finished")
except QgsProcessingException as exc:
    print("RESULT", exc)
print("ELAPSED", time.time() - start)
print("ALIVE", alive())
"""


def run_cancelled(env: dict, folder: Path, plugin: Path, marker: str, call: str,
                  *paths: Path) -> dict[str, str]:  # fmt: skip
    """Run :data:`_CANCEL_SCRIPT` in QGIS's Python; return its RESULT/ELAPSED/ALIVE lines.

    ``call`` is the source of ``processing.run``'s first arguments (``"'oopgis:x', {...}"``);
    ``paths`` become ``sys.argv[2:]``.
    """
    python = "/usr/bin/python3"
    probe = subprocess.run([python, "-c", "import qgis.core"], env=env, capture_output=True)
    if probe.returncode != 0:
        skip_or_fail("python3-qgis is not importable by /usr/bin/python3")
    script = folder / "cancel.py"
    text = _CANCEL_SCRIPT.replace("MARKER", repr(marker.encode())).replace("CALL", call)
    script.write_text(text)
    done = subprocess.run([python, str(script), str(plugin), *map(str, paths)], env=env,
                          capture_output=True, text=True, timeout=180)  # fmt: skip
    lines = dict(line.split(" ", 1) for line in done.stdout.splitlines() if " " in line)
    lines["output"] = done.stdout + done.stderr
    return lines
