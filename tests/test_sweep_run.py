"""Sweeps: identical rows for every backend, worker count and chunking; atomic resumable chunks."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from oopgis.cli import main
from oopgis.errors import DesignError, InvalidParameterError, OutputError
from oopgis.experiment import Execution, load_design, read_sweep, run_sweep

SMALL = """
name = "small"
pattern = "strauss"
composition = "mixed"
replications = 3
seed = 11
[grid]
n = [8, 40]
d = [3.0, 7.0]
gamma = [0.0, 0.5]
[parameters]
true_share = 0.5
"""
# slow enough trials (n = 100 hard core) that a kill lands in the middle of the sweep
KILL = """
name = "kill"
pattern = "strauss"
composition = "false"
replications = 40
seed = 3
[grid]
n_false = [100]
d = [5.0, 7.0, 9.0]
gamma = [0.0, 0.2]
"""


def rows(out) -> pd.DataFrame:
    return read_sweep(out).drop(columns="runtime")


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    base = tmp_path_factory.mktemp("small")
    path = base / "small.toml"
    path.write_text(SMALL)
    ref = base / "serial"
    run_sweep(path, ref, execution=Execution(backend="serial"), chunk_size=24)  # one chunk
    return path, rows(ref)


def test_rows_have_every_parameter_and_result(small):
    path, ref = small
    d = load_design(path)
    assert len(ref) == d.n_trials == 24
    assert list(ref.columns[:6]) == ["cell", "rep", "n", "d", "gamma", "true_share"]
    for col in (
        "realised_n_true",
        "realised_n_false",
        "cost",
        "length",
        "disambiguation_cost",
        "n_disambiguations",
        "replans",
        "status",
        "close_pairs",
    ):
        assert col in ref
    assert (ref.realised_n_true + ref.realised_n_false == ref.n).all()
    assert ref.cost.equals(ref.length + ref.disambiguation_cost)
    assert not ref.duplicated(["cell", "rep"]).any()


@pytest.mark.parametrize(
    ("backend", "workers", "chunk"), [("serial", 1, 5), ("processes", 2, 4), ("processes", 1, 7)]
)
def test_backends_workers_and_chunking_give_identical_rows(
    small, tmp_path, backend, workers, chunk
):
    path, ref = small
    res = run_sweep(
        path,
        tmp_path / "o",
        execution=Execution(backend=backend, workers=workers),
        chunk_size=chunk,
    )
    assert res.computed_trials == 24 and res.summary["rows"] == 24
    pd.testing.assert_frame_equal(rows(tmp_path / "o"), ref)
    manifest = json.loads((tmp_path / "o" / "manifest.json").read_text())
    assert manifest["complete"] and manifest["chunk_size"] == chunk
    assert manifest["fingerprint"] == load_design(path).fingerprint
    assert {"oopgis", "numpy", "numba"} <= set(manifest["versions"])


def test_dask_local_cluster_gives_identical_rows(small, tmp_path):
    pytest.importorskip("distributed")
    path, ref = small
    run_sweep(path, tmp_path / "o", execution=Execution(backend="dask", workers=1), chunk_size=6)
    pd.testing.assert_frame_equal(rows(tmp_path / "o"), ref)


def test_resume_computes_only_missing_chunks(small, tmp_path):
    path, ref = small
    out = tmp_path / "o"
    run_sweep(path, out, execution=Execution(backend="serial"), chunk_size=5)
    parts = sorted((out / "trials").glob("part-*.parquet"))
    assert len(parts) == 5
    for p in parts[1::2]:
        p.unlink()
    (out / "trials" / ".part-000001.parquet.x.tmp").write_bytes(b"half a file")
    stamp = parts[0].stat().st_mtime_ns
    res = run_sweep(path, out, execution=Execution(backend="serial"))  # the manifest's chunk size
    assert res.computed_chunks == 2 and res.skipped_chunks == 3
    assert parts[0].stat().st_mtime_ns == stamp
    assert not list((out / "trials").glob(".*"))
    pd.testing.assert_frame_equal(rows(out), ref)
    again = run_sweep(path, out, execution=Execution(backend="serial"))
    assert again.computed_chunks == 0 and again.summary["complete"]


def test_changed_design_or_chunking_is_refused(small, tmp_path, capsys):
    path, _ = small
    out = tmp_path / "o"
    run_sweep(path, out, execution=Execution(backend="serial"), chunk_size=12)
    changed = tmp_path / "changed.toml"
    changed.write_text(SMALL.replace("d = [3.0, 7.0]", "d = [3.0, 8.0]"))
    with pytest.raises(DesignError, match=r"different design \(changed: grid\.d\)"):
        run_sweep(changed, out, execution=Execution(backend="serial"))
    with pytest.raises(DesignError, match="chunk size 12"):
        run_sweep(path, out, execution=Execution(backend="serial"), chunk_size=5)
    code = main(["sweep", str(changed), "--out", str(out), "--progress", "none"])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("oopgis: error: ") and "grid.d" in err
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "file.txt").write_text("x")
    code = main(["sweep", str(path), "--out", str(tmp_path / "junk")])
    assert code == 2 and "without an oopgis manifest.json" in capsys.readouterr().err


def test_cli_json_summary_and_progress_lines(small, tmp_path, capsys):
    path, ref = small
    out = tmp_path / "o"
    code = main(
        [
            "sweep",
            str(path),
            "--out",
            str(out),
            "--backend",
            "serial",
            "--json",
            "--progress",
            "json",
            "--chunk-size",
            "8",
        ]
    )
    stdout, stderr = capsys.readouterr()
    assert code == 0
    res = json.loads(stdout)
    assert res["rows"] == 24 and res["computed"] == 24 and res["complete"]
    assert res["cost"]["mean"] == pytest.approx(ref.cost.mean())
    lines = [json.loads(x) for x in stderr.splitlines()]
    assert [x["done"] for x in lines] == [0, 8, 16, 24] and lines[-1]["progress"] == 1.0
    assert "eta_seconds" in lines[-1]


def _sweep_cmd(design: Path, out: Path) -> list[str]:
    return [
        sys.executable,
        "-m",
        "oopgis",
        "sweep",
        str(design),
        "--out",
        str(out),
        "--workers",
        "2",
        "--chunk-size",
        "4",
        "--progress",
        "none",
    ]


def _committed(out: Path) -> int:
    d = out / "trials"
    return len(list(d.glob("part-*.parquet"))) if d.is_dir() else 0


def _start(cmd: list[str], *, stderr: int = subprocess.DEVNULL) -> subprocess.Popen:
    # SIGINT as a terminal gives it, even when the suite runs as a background job (a shell
    # starts those with SIGINT ignored, and oopgis keeps an ignored SIGINT ignored)
    return subprocess.Popen(
        cmd,
        stdout=subprocess.DEVNULL,
        stderr=stderr,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def _stop_group(proc: subprocess.Popen, sig: int) -> None:
    """Signal the sweep and the worker processes it started (its own process group)."""
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:
        pass
    proc.wait(timeout=60)
    if sig != signal.SIGKILL:
        return
    try:  # orphaned pool workers exit on their own; make sure none outlives the test
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


@pytest.mark.slow
def test_sigkill_at_random_points_then_resume_gives_identical_rows(tmp_path):
    design = tmp_path / "kill.toml"
    design.write_text(KILL)
    ref = tmp_path / "ref"
    run_sweep(design, ref, execution=Execution(backend="serial"), chunk_size=60)
    expected = rows(ref)
    n_chunks = -(-len(expected) // 4)  # 60 chunks of 4
    out = tmp_path / "o"
    rnd = random.Random(20250101)
    kills = 0
    for _ in range(3):
        before = _committed(out)
        target = min(n_chunks - 5, before + rnd.randint(3, 12))
        proc = _start(_sweep_cmd(design, out))
        deadline = time.monotonic() + 120
        while _committed(out) < target and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)
        if proc.poll() is None:
            _stop_group(proc, signal.SIGKILL)
            kills += 1
        partial = read_sweep(out)
        assert not partial.duplicated(["cell", "rep"]).any()
        pd.testing.assert_frame_equal(
            partial.drop(columns="runtime"),
            expected.merge(partial[["cell", "rep"]], on=["cell", "rep"]),
        )
    assert kills >= 2 and _committed(out) < n_chunks
    done = subprocess.run(
        _sweep_cmd(design, out) + ["--json"], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    res = json.loads(done.stdout)
    assert res["rows"] == len(expected) and res["resumed_chunks"] > 0
    pd.testing.assert_frame_equal(rows(out), expected)


def test_ctrl_c_stops_cleanly_and_resumes(tmp_path):
    design = tmp_path / "kill.toml"
    design.write_text(KILL)
    out = tmp_path / "o"
    proc = _start(_sweep_cmd(design, out), stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while _committed(out) < 3 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    assert proc.poll() is None
    os.killpg(proc.pid, signal.SIGINT)
    _, err_bytes = proc.communicate(timeout=60)  # waits, and closes the pipe
    err = err_bytes.decode()
    assert proc.returncode == 130 and "rerun the same command to resume" in err
    manifest = json.loads((out / "manifest.json").read_text())
    assert not manifest["complete"] and manifest["runs"][-1]["chunks_computed"] >= 3
    res = run_sweep(design, out, execution=Execution(backend="serial"))
    assert res.skipped_chunks >= 3 and res.summary["rows"] == 240


def test_a_damaged_chunk_is_refused_by_readers_kept_on_disk_and_recomputed(small, tmp_path):
    path, ref = small
    out = tmp_path / "o"
    run_sweep(path, out, execution=Execution(backend="serial"), chunk_size=5)
    part = sorted((out / "trials").glob("part-*.parquet"))[2]
    part.write_bytes(b"not parquet at all")
    before = sorted(p.name for p in (out / "trials").iterdir())
    with pytest.raises(OutputError, match="damaged chunk"):
        read_sweep(out)
    assert main(["analyze", str(out), "--out", str(tmp_path / "rep")]) == 2
    # readers never change their input: the damaged file is still there, nothing removed
    assert sorted(p.name for p in (out / "trials").iterdir()) == before
    assert part.read_bytes() == b"not parquet at all"
    res = run_sweep(path, out, execution=Execution(backend="serial"))  # the writer recomputes it
    assert res.computed_chunks == 1
    pd.testing.assert_frame_equal(rows(out), ref)


def test_several_designs_share_one_pool_with_identical_rows(small, tmp_path, capsys):
    path, ref = small
    other = tmp_path / "other.toml"
    other.write_text(
        SMALL.replace('name = "small"', 'name = "other"').replace("seed = 11", "seed = 12")
    )
    solo = tmp_path / "solo"
    run_sweep(other, solo, execution=Execution(backend="serial"), chunk_size=24)
    out = tmp_path / "all"
    cells = str(tmp_path / "cells")
    argv = ["sweep", str(path), str(other), "--out", str(out), "--workers", "2", "--json",
            "--chunk-size", "5", "--progress", "none", "--cells", cells]  # fmt: skip
    assert main(argv) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [Path(r["out"]).name for r in lines] == ["small", "other"]
    assert all(r["rows"] == 24 and r["computed"] == 24 for r in lines)
    pd.testing.assert_frame_equal(rows(out / "small"), ref)
    pd.testing.assert_frame_equal(rows(out / "other"), rows(solo))
    assert (tmp_path / "cells" / "other" / "cells.parquet").is_file()
    # a design named twice is refused before anything runs
    code = main(["sweep", str(path), str(path), "--out", str(tmp_path / "twice")])
    assert code == 2 and "given twice" in capsys.readouterr().err
    assert not (tmp_path / "twice").exists()


def test_process_pool_is_reused_across_run_sweep_calls(small, tmp_path):
    from oopgis.experiment import process_pool

    path, ref = small
    with process_pool(2) as pool:
        first = run_sweep(path, tmp_path / "a", chunk_size=7, executor=pool)
        pids = set(pool._processes)
        second = run_sweep(path, tmp_path / "b", chunk_size=3, executor=pool)
        assert set(pool._processes) == pids  # the same workers served both sweeps
    assert first.computed_trials == second.computed_trials == 24
    pd.testing.assert_frame_equal(rows(tmp_path / "a"), ref)
    pd.testing.assert_frame_equal(rows(tmp_path / "b"), ref)
    with pytest.raises(InvalidParameterError, match="processes backend"):
        run_sweep(path, tmp_path / "c", execution=Execution(backend="serial"), executor=object())

    assert pool.workers == 2


ORPHAN = """
import time
from oopgis.experiment import process_pool

if __name__ == "__main__":
    pool = process_pool(2)
    list(pool.map(abs, [1, 2, 3, 4]))  # the workers are up
    print(" ".join(str(p) for p in pool._processes), flush=True)
    time.sleep(600)
"""


def test_pool_workers_exit_when_their_parent_is_killed(tmp_path):
    """A killed sweep leaves no worker behind (they watch their parent's pid)."""
    import signal
    import subprocess
    import sys
    import time

    script = tmp_path / "orphan.py"
    script.write_text(ORPHAN)
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    try:
        pids = [int(p) for p in proc.stdout.readline().split()]
        assert len(pids) == 2
        proc.send_signal(signal.SIGKILL)  # no shutdown, no cleanup: the workers are orphaned
        proc.wait(timeout=30)
        deadline = time.monotonic() + 20
        alive = pids
        while alive and time.monotonic() < deadline:
            time.sleep(0.2)
            alive = [p for p in pids if _alive(p)]
        assert not alive, f"workers {alive} outlived their parent"
    finally:
        proc.kill()
        proc.wait()
        proc.stdout.close()


def _alive(pid: int) -> bool:
    """Whether ``pid`` runs (a zombie, reaped by init soon, counts as gone)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


REAL = """
name = "agu-uniform"
pattern = "uniform"
composition = "mixed"
mode = "independent"
replications = 3
seed = 5
[grid]
n_true = [4, 8]
[parameters]
n_false = 4
[obstacles]
radius = 40.0
cost = 60.0
[network]
kind = "scenario"
scenario = "aguascalientes"
"""


def test_a_design_on_a_real_network_reads_it_from_the_cache(tmp_path, capsys):
    from oopgis.experiment import realize, trial_rng
    from oopgis.experiment.sweep import cell_composition, design_scenario
    from oopgis.scenarios import load_scenario

    path = tmp_path / "real.toml"
    path.write_text(REAL)
    design = load_design(path)
    cache = tmp_path / "cache"
    argv = ["sweep", str(path), "--out", str(tmp_path / "p"), "--workers", "2", "--cache",
            str(cache), "--chunk-size", "2", "--progress", "none", "--json"]  # fmt: skip
    assert main(argv) == 0
    err = capsys.readouterr().err  # where the endpoints landed, as oopgis route says it
    assert "agu-uniform: source: node " in err and "agu-uniform: target: node " in err
    assert err.count("snapped onto edge") == 2  # projected onto their nearest streets
    (entry,) = cache.glob("network-*.npz")  # built once, read back by both workers
    stamp = entry.stat().st_mtime_ns
    serial = tmp_path / "s"
    run_sweep(path, serial, execution=Execution(backend="serial"), network_cache=cache)
    assert entry.stat().st_mtime_ns == stamp
    got = rows(tmp_path / "p")
    pd.testing.assert_frame_equal(got, rows(serial))
    # each row is the realization the Python API gives on the scenario's own network
    sc = design_scenario(design)
    assert sc.network.n_edges == load_scenario("aguascalientes").scenario.network.n_edges
    assert sc.radius == 40.0 and sc.cost == 60.0
    for r in got.itertuples():
        comp = cell_composition(design, design.cell(r.cell), sc.window)
        real = realize(sc, comp, trial_rng(5, r.cell, r.rep))
        assert real.traversal.cost == r.cost and real.field.n_true == r.realised_n_true
    # --cache on a lattice design is refused, not ignored
    code = main(["sweep", str(_small_path(tmp_path)), "--out", str(tmp_path / "l"), "--cache",
                 str(cache)])  # fmt: skip
    assert code == 2 and "--cache is for designs on a scenario network" in capsys.readouterr().err


def _small_path(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL)
    return path


def test_a_scenario_network_design_is_checked(tmp_path):
    bad = REAL.replace('scenario = "aguascalientes"', 'scenario = "aguascalientes"\nsize = 9')
    with pytest.raises(DesignError, match="network.size.*lattice key"):
        _design_from(bad, tmp_path)
    no_radius = REAL.replace("radius = 40.0\n", "")
    with pytest.raises(DesignError, match="obstacles.radius.*needs its own"):
        _design_from(no_radius, tmp_path)
    with pytest.raises(DesignError, match="network.scenario.*needs kind"):
        _design_from(SMALL + '[network]\nscenario = "auburn"\n', tmp_path)


def _design_from(text, tmp_path):
    path = tmp_path / "d.toml"
    path.write_text(text)
    return load_design(path)


def test_several_designs_are_all_checked_before_the_folder_is_made(small, tmp_path, capsys):
    path, _ = small
    bad = tmp_path / "bad.toml"
    # loads, but its window leaves the lattice: only building the scenario finds out
    bad.write_text(SMALL.replace('name = "small"', 'name = "bad"')
                   + "[network]\nwindow = [10, 10, 500, 500]\n")  # fmt: skip
    out = tmp_path / "never"
    assert main(["sweep", str(path), str(bad), "--out", str(out), "--progress", "none"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("oopgis: error: ") and err.count("\n") == 1
    assert "does not lie within" in err
    assert not out.exists()
