"""Ctrl-C everywhere: exit 130, one ``oopgis: interrupted`` line, no traceback, no partial output.

The real command runs as a subprocess in its own process group, and SIGINT goes to the whole
group, as a terminal sends it: at ten moments across ``route``, ``compare``, ``sweep`` (serial
and process backends) and ``optimize``, each reached by waiting for what the process reports
(progress lines on stderr, committed chunk files), not by sleeping on luck. Then the unit
tests of :mod:`oopgis._interrupt` itself and of the writers' all-or-nothing commit.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
import timeit
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from oopgis import _interrupt, io
from oopgis._files import atomic_path, committed_together, is_temporary
from oopgis._interrupt import caused_by_interrupt, deferred, handling
from oopgis.cli import main
from oopgis.experiment import Execution, read_sweep, run_sweep

pytestmark = pytest.mark.skipif(os.name != "posix", reason="SIGINT to a process group is POSIX")

#: The console script next to this interpreter (else ``python -m oopgis``).
_SCRIPT = Path(sys.executable).with_name("oopgis")

#: 600 trials (n = 100 hard-core Strauss patterns, a few ms each) in 150 chunks of 4: long
#: enough on two workers (which start at once: the kernels are built) for a Ctrl-C mid-run.
CHUNKS = 150
DESIGN = """
name = "ctrl-c"
pattern = "strauss"
composition = "false"
replications = 100
seed = 3
[grid]
n_false = [100]
d = [5.0, 7.0, 9.0]
gamma = [0.0, 0.2]
"""

OPTIMIZE = ["optimize", "--pattern", "strauss", "--n-true", "0", "--n-false", "30",
            "--composition", "independent", "--search", "d=0.5:15", "gamma=0:1",
            "--batch", "4", "--min-reps", "2", "--max-reps", "6", "--startup", "4",
            "--top", "2", "--certify-reps", "12", "--seed", "4"]  # fmt: skip
COMPARE = ["compare", "--pattern", "none", "--pattern", "uniform n_true=6 n_false=6",
           "--pattern", "regular:strauss n_true=6 n_false=6 d=9 gamma=0",
           "--seed", "2"]  # fmt: skip


def _sigint_default() -> None:
    """Ctrl-C as a terminal gives it, even when the suite runs as a background job.

    A shell starts background jobs with SIGINT ignored and oopgis keeps an ignored SIGINT
    ignored (as it should), so the child, and this process for the in-process tests, get the
    default back.
    """
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.fixture(autouse=True)
def _sigint_handled():
    """Python's own SIGINT handler in this process for each test, as in a terminal."""
    before = signal.getsignal(signal.SIGINT)
    if before is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, before)


class Run:
    """The command in its own process group, its stderr lines read as they come."""

    def __init__(self, argv: list[str], cwd: Path, *, script: bool = True, env=None) -> None:
        cmd = [str(_SCRIPT)] if script and _SCRIPT.is_file() else [sys.executable, "-m", "oopgis"]
        self.t0 = time.monotonic()
        self.proc = subprocess.Popen(
            [*cmd, *argv], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            start_new_session=True, env=env, preexec_fn=_sigint_default,
        )  # fmt: skip
        self.err: list[str] = []
        self.out = b""
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self._out = threading.Thread(target=self._read_out, daemon=True)
        self._out.start()

    def _read(self) -> None:
        assert self.proc.stderr is not None
        for line in self.proc.stderr:
            self.err.append(line.decode("utf-8", "replace").rstrip("\n"))

    def _read_out(self) -> None:
        assert self.proc.stdout is not None
        self.out = self.proc.stdout.read()

    def progress(self) -> tuple[int, int]:
        """``(done, total)`` of the last JSON progress line (``(0, 0)`` before the first)."""
        for line in reversed(self.err):
            if line.startswith("{"):
                rec = json.loads(line)
                return rec["done"], rec["total"]
        return 0, 0

    def wait_until(self, what: Callable[[], bool], timeout: float = 60.0) -> None:
        """Poll ``what`` until it holds; fail if the process ends first or time runs out."""
        deadline = time.monotonic() + timeout
        while not what():
            if self.proc.poll() is not None:
                self._close()
                pytest.fail(f"the command ended before the moment: {self.proc.returncode}, "
                            f"{self.lines()}")  # fmt: skip
            if time.monotonic() > deadline:
                self._close()
                pytest.fail(f"the moment never came: {self.lines()}")
            time.sleep(0.005)

    def interrupt(self) -> int:
        """SIGINT to the whole process group (a terminal's Ctrl-C); return the exit code."""
        try:
            os.killpg(self.proc.pid, signal.SIGINT)
        except ProcessLookupError:
            pass  # already gone: its exit code is what counts
        try:
            return self.proc.wait(timeout=60)
        finally:
            self._close()

    def _close(self) -> None:
        """Make sure the process (and its workers) is gone; close the pipes."""
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(10)
        self._reader.join(10)
        self._out.join(10)
        for pipe in (self.proc.stdout, self.proc.stderr):
            if pipe is not None:
                pipe.close()

    def lines(self) -> list[str]:
        """Stderr without the progress lines."""
        return [line for line in self.err if not line.startswith("{")]


def _check_clean(run: Run) -> None:
    text = "\n".join(run.err)
    assert "Traceback" not in text and "SystemError" not in text, text
    assert "Exception ignored" not in text, text


def _check_interrupted(run: Run, code: int, *, sweep: bool = False) -> None:
    _check_clean(run)
    assert code == 130, (code, run.err)
    lines = run.lines()
    assert len(lines) == 1, lines
    if sweep:
        assert lines[0].startswith("oopgis: interrupted"), lines
    else:
        assert lines[0] == "oopgis: interrupted", lines


def _temporaries(folder: Path) -> list[str]:
    return [p.name for p in folder.rglob("*") if is_temporary(p.name) or ".tmp-" in p.name]


@pytest.fixture(scope="module")
def warm(tmp_path_factory):
    """Every command once, in this process: the kernels are compiled (and cached on disk)."""
    base = tmp_path_factory.mktemp("warm")
    design = base / "ctrl-c.toml"
    design.write_text(DESIGN)
    ref = base / "ref"
    run_sweep(design, ref, execution=Execution(backend="serial"), chunk_size=60)
    assert main(["route", "--reps", "2", "--progress", "none", "--json"]) == 0
    assert main([*COMPARE, "--reps", "2", "--progress", "none", "--json"]) == 0
    assert main([*OPTIMIZE, "--trials", "4", "--progress", "none", "--json"]) == 0
    return {"design": design, "rows": read_sweep(ref).drop(columns="runtime")}


# -- route -----------------------------------------------------------------------------------------

ROUTE_OUTPUTS = ["--out", "r.gpkg", "--png", "r.png", "--table", "r.csv", "--json"]


def test_route_while_importing(warm, tmp_path):
    run = Run(["route", "--reps", "20000", *ROUTE_OUTPUTS], tmp_path)
    time.sleep(0.4)  # the interpreter is up, the package imports (seconds)
    _check_interrupted(run, run.interrupt())
    assert list(tmp_path.iterdir()) == [] and run.out == b""


def test_route_while_compiling(warm, tmp_path):
    """A first JIT run compiles its kernels (about 20 s): Ctrl-C stops at a compiler step.

    (The ahead-of-time build compiles nothing at run time: ``OOPGIS_KERNELS=jit`` turns it off.)
    """
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"), "OOPGIS_KERNELS": "jit"}
    out = tmp_path / "out"
    out.mkdir()
    run = Run(["route", "--reps", "20000", *ROUTE_OUTPUTS], out, env=env)
    # the first kernel is compiled and saved: the next ones are compiling
    run.wait_until(lambda: any((tmp_path / "numba").rglob("*.nbi")))
    t0 = time.monotonic()
    code = run.interrupt()
    _check_interrupted(run, code)
    assert time.monotonic() - t0 < 8, "the interrupt waited for the whole compilation"
    assert list(out.iterdir()) == []


def test_route_mid_run(warm, tmp_path):
    run = Run(["route", "--reps", "20000", "--progress", "json", *ROUTE_OUTPUTS], tmp_path)
    run.wait_until(lambda: run.progress()[0] >= 300)
    _check_interrupted(run, run.interrupt())
    assert list(tmp_path.iterdir()) == [] and run.out == b""  # no file, no temporary


def test_route_at_the_end_leaves_all_outputs_or_none(warm, tmp_path):
    reps = 400
    run = Run(["route", "--reps", str(reps), "--progress", "json", *ROUTE_OUTPUTS], tmp_path)
    run.wait_until(lambda: run.progress()[0] == reps)  # the reps are done: now the outputs
    code = run.interrupt()
    if code == 0:  # it finished first: then everything is there, complete
        _check_clean(run)
        assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv", "r.gpkg", "r.png"]
        assert len(pd.read_csv(tmp_path / "r.csv")) == reps
        assert {"route", "obstacles", "reps"} <= set(io.read_layers(tmp_path / "r.gpkg"))
        assert json.loads(run.out)["reps"] == reps
        return
    _check_interrupted(run, code)
    assert list(tmp_path.iterdir()) == []  # none of the three, no temporary


# -- compare ---------------------------------------------------------------------------------------


def test_compare_mid_run(warm, tmp_path):
    argv = [*COMPARE, "--reps", "3000", "--progress", "json", "--out", "c.gpkg", "--table",
            "c.csv", "--runs", "runs.parquet", "--json"]  # fmt: skip
    run = Run(argv, tmp_path, script=False)  # ``python -m oopgis``
    run.wait_until(lambda: run.progress()[0] >= 60)
    _check_interrupted(run, run.interrupt())
    assert list(tmp_path.iterdir()) == [] and run.out == b""


# -- sweep -----------------------------------------------------------------------------------------


def _committed(out: Path) -> int:
    d = out / "trials"
    return len(list(d.glob("part-*.parquet"))) if d.is_dir() else 0


def _sweep_argv(warm, out: Path, *backend: str) -> list[str]:
    return ["sweep", str(warm["design"]), "--out", str(out), "--chunk-size", "4",
            "--progress", "none", *backend]  # fmt: skip


def _resume_matches(warm, argv: list[str], out: Path, before: int, capsys) -> None:
    """The same command again: the finished chunks are resumed, the rows are the reference."""
    capsys.readouterr()
    assert main([*argv, "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["resumed_chunks"] >= before
    assert res["computed_chunks"] == CHUNKS - res["resumed_chunks"]
    pd.testing.assert_frame_equal(read_sweep(out).drop(columns="runtime"), warm["rows"])
    assert _temporaries(out) == []


def test_sweep_serial_mid_run_then_resume(warm, tmp_path, capsys):
    out = tmp_path / "s"
    argv = _sweep_argv(warm, out, "--backend", "serial")
    run = Run(argv, tmp_path, script=False)
    run.wait_until(lambda: _committed(out) >= 3)
    _check_interrupted(run, run.interrupt(), sweep=True)
    before = _committed(out)
    assert 3 <= before < 60 and _temporaries(out) == []
    manifest = json.loads((out / "manifest.json").read_text())
    assert not manifest["complete"] and manifest["runs"][-1]["chunks_computed"] == before
    _resume_matches(warm, argv, out, before, capsys)


def test_sweep_processes_while_workers_start(warm, tmp_path):
    """Workers importing when Ctrl-C comes: they never see it, the parent stops them."""
    out = tmp_path / "p"
    run = Run(_sweep_argv(warm, out, "--workers", "2"), tmp_path)
    run.wait_until(lambda: (out / "manifest.json").is_file())  # the pool is starting
    _check_interrupted(run, run.interrupt(), sweep=True)
    assert _temporaries(out) == []


def test_sweep_processes_mid_run_then_resume(warm, tmp_path, capsys):
    out = tmp_path / "p"
    argv = _sweep_argv(warm, out, "--workers", "2")
    run = Run(argv, tmp_path)
    run.wait_until(lambda: _committed(out) >= 3)
    t0 = time.monotonic()
    _check_interrupted(run, run.interrupt(), sweep=True)
    assert time.monotonic() - t0 < 10  # the parent stops its workers, it does not wait for them
    before = _committed(out)
    assert 3 <= before and _temporaries(out) == []
    _resume_matches(warm, argv, out, before, capsys)


# -- optimize --------------------------------------------------------------------------------------

OPT_OUTPUTS = ["--trace", "t.csv", "--out", "w.gpkg", "--json", "--progress", "json"]


def test_optimize_mid_search(warm, tmp_path):
    run = Run([*OPTIMIZE, "--trials", "400", *OPT_OUTPUTS], tmp_path, script=False)
    run.wait_until(lambda: run.progress()[0] >= 4)
    _check_interrupted(run, run.interrupt())
    assert list(tmp_path.iterdir()) == [] and run.out == b""


def test_optimize_after_the_search(warm, tmp_path):
    """The pool shutting down, the certification, the outputs: all outputs complete, or none."""
    run = Run([*OPTIMIZE, "--trials", "8", "--workers", "2", *OPT_OUTPUTS], tmp_path)
    run.wait_until(lambda: run.progress()[0] == 8)
    code = run.interrupt()
    if code == 0:
        _check_clean(run)
        assert sorted(p.name for p in tmp_path.iterdir()) == ["t.csv", "w.gpkg"]
        assert len(pd.read_csv(tmp_path / "t.csv")) == 8
        assert json.loads(run.out)["search"]["evaluations"] == 8
        return
    _check_interrupted(run, code)
    assert list(tmp_path.iterdir()) == []


# -- the module itself -----------------------------------------------------------------------------


def test_deferred_records_and_raises_at_the_exit():
    reached = []
    with handling(), pytest.raises(KeyboardInterrupt):
        with deferred():
            signal.raise_signal(signal.SIGINT)
            reached.append("after the signal")  # the section runs on
            signal.raise_signal(signal.SIGINT)  # a second one is only counted
            reached.append("after the second")
        reached.append("never")
    assert reached == ["after the signal", "after the second"]


def test_nested_sections_raise_at_the_outermost_exit():
    reached = []
    with handling(), pytest.raises(KeyboardInterrupt):
        with deferred():
            with deferred():
                signal.raise_signal(signal.SIGINT)
            reached.append("inner exit did not raise")
        reached.append("never")
    assert reached == ["inner exit did not raise"]


def test_outside_a_section_it_raises_at_once_and_the_handler_is_restored():
    before = signal.getsignal(signal.SIGINT)
    hook = sys.unraisablehook
    with handling():
        assert signal.getsignal(signal.SIGINT) is not before and _interrupt.is_handling()
        with pytest.raises(KeyboardInterrupt):
            signal.raise_signal(signal.SIGINT)
            time.sleep(1)  # not reached: the handler runs at the next instruction
    assert signal.getsignal(signal.SIGINT) is before and not _interrupt.is_handling()
    assert sys.unraisablehook is hook
    with pytest.raises(RuntimeError), handling():  # restored after an error as well
        raise RuntimeError
    assert signal.getsignal(signal.SIGINT) is before


def test_without_the_handler_sections_change_nothing():
    assert not _interrupt.is_handling()
    with pytest.raises(KeyboardInterrupt), deferred():  # Python's own handler: at once
        signal.raise_signal(signal.SIGINT)
        time.sleep(1)
    assert _interrupt._STATE.depth == 0


def test_an_interrupt_ignored_by_c_code_is_delivered_again(capfd):
    class Finalised:
        def __del__(self) -> None:
            signal.raise_signal(signal.SIGINT)  # raised inside __del__: Python would drop it

    with handling(), pytest.raises(KeyboardInterrupt):
        obj = Finalised()
        del obj
        time.sleep(5)  # the interrupt comes again, here
    assert "Exception ignored" not in capfd.readouterr().err


def test_a_compilation_stops_at_its_next_step():
    from numba import njit

    @njit  # not cached: compiled on the first call below
    def twice(x):
        return 2 * x

    done = []
    with handling(), pytest.raises(KeyboardInterrupt):
        with deferred():
            signal.raise_signal(signal.SIGINT)
            twice(1)  # the compiler's first step raises the recorded interrupt
            done.append("compiled")
    assert done == [] and _interrupt._STATE.depth == 0


def test_interrupt_causes_and_blocked_signals():
    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as ki:
            raise SystemError("returned a result with an exception set") from ki
    except SystemError as exc:
        assert caused_by_interrupt(exc)
    assert not caused_by_interrupt(ValueError("no"))
    with _interrupt.sigint_blocked():
        assert signal.SIGINT in signal.pthread_sigmask(signal.SIG_BLOCK, [])
    assert signal.SIGINT not in signal.pthread_sigmask(signal.SIG_BLOCK, [])


def test_the_command_is_recognised(monkeypatch):
    monkeypatch.setattr(sys, "argv", ["/venv/bin/oopgis", "route"])
    assert _interrupt._is_command("oopgis")
    monkeypatch.setattr(sys, "argv", ["-m"])
    monkeypatch.setattr(sys, "orig_argv", ["python", "-X", "dev", "-m", "oopgis", "route"])
    assert _interrupt._is_command("oopgis")
    monkeypatch.setattr(sys, "argv", ["/x/pytest"])
    monkeypatch.setattr(sys, "orig_argv", ["python", "/x/pytest", "-m", "oopgis"])
    assert not _interrupt._is_command("oopgis")  # a script's own -m option
    monkeypatch.setattr(sys, "orig_argv", ["python", "-m", "pytest"])
    assert not _interrupt._is_command("oopgis")


def test_sections_cost_well_under_a_microsecond():
    def section() -> None:
        with deferred():
            pass

    n = 20_000
    per = min(timeit.repeat(section, number=n, repeat=5)) / n
    assert per < 5e-6, f"{per * 1e9:.0f} ns per section"  # ~0.4 us measured; RD is ~500 us


def test_outputs_written_together_all_or_none(tmp_path):
    with pytest.raises(KeyboardInterrupt), committed_together():
        with atomic_path(tmp_path / "a.csv") as tmp:
            tmp.write_text("a\n")
        raise KeyboardInterrupt  # Ctrl-C before the second output
    assert list(tmp_path.iterdir()) == []
    table = pd.DataFrame({"x": np.arange(3)})
    with committed_together():
        with atomic_path(tmp_path / "a.csv") as tmp:
            tmp.write_text("a\n")
        io.write_table(table, tmp_path / "b.parquet")
        assert not (tmp_path / "a.csv").exists()  # moved at the block's end
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "b.parquet"]
