"""Sweeps on a real Dask cluster: a scheduler and two workers started on 127.0.0.1."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from oopgis.cli import main
from oopgis.experiment import Execution, read_sweep, run_sweep

pytest.importorskip("distributed")

DESIGN = """
name = "dask-small"
pattern = "strauss"
composition = "true"
replications = 4
seed = 99
[grid]
n_true = [10, 60]
d = [4.0, 8.0]
gamma = [0.0, 0.3, 1.0]
"""


def _spawn(args: list[str], log) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", *args], stdout=log, stderr=log, start_new_session=True
    )


def _stop(proc: subprocess.Popen) -> None:
    """Stop one process we started, and its process group, without leaving it behind."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(timeout=10)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            pass
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait(timeout=10)


@pytest.fixture
def cluster(tmp_path):
    """``dask scheduler`` on a free port of 127.0.0.1 and two single-thread ``dask worker``s."""
    sched_file = tmp_path / "scheduler.json"
    log = open(tmp_path / "dask.log", "wb")  # noqa: SIM115 - closed below
    procs = [
        _spawn(
            [
                "distributed.cli.dask_scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(sched_file),
            ],
            log,
        )
    ]
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            assert procs[0].poll() is None, (tmp_path / "dask.log").read_text()
            time.sleep(0.1)
        time.sleep(0.2)  # the file is written once; let it land
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for _ in range(2):
            procs.append(
                _spawn(
                    [
                        "distributed.cli.dask_worker",
                        address,
                        "--nthreads",
                        "1",
                        "--no-nanny",
                        "--no-dashboard",
                        "--host",
                        "127.0.0.1",
                    ],
                    log,
                )
            )
        from distributed import Client

        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for proc in reversed(procs):
            _stop(proc)
        log.close()


def test_dask_cluster_rows_equal_serial_and_processes(cluster, tmp_path, capsys):
    design = tmp_path / "design.toml"
    design.write_text(DESIGN)
    run_sweep(design, tmp_path / "serial", execution=Execution(backend="serial"))
    run_sweep(
        design,
        tmp_path / "procs",
        execution=Execution(backend="processes", workers=2),
        chunk_size=7,
    )
    code = main(
        [
            "sweep",
            str(design),
            "--out",
            str(tmp_path / "dask"),
            "--scheduler",
            cluster,
            "--chunk-size",
            "5",
            "--json",
            "--progress",
            "none",
        ]
    )
    out, err = capsys.readouterr()
    assert code == 0, err
    res = json.loads(out)
    assert res["rows"] == 48 and res["complete"]
    ref = read_sweep(tmp_path / "serial").drop(columns="runtime")
    pd.testing.assert_frame_equal(read_sweep(tmp_path / "procs").drop(columns="runtime"), ref)
    pd.testing.assert_frame_equal(read_sweep(tmp_path / "dask").drop(columns="runtime"), ref)
    manifest = json.loads((tmp_path / "dask" / "manifest.json").read_text())
    assert manifest["runs"][-1]["scheduler"] == cluster


def test_unreachable_scheduler_is_a_one_line_error(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("oopgis.experiment.backends.DASK_CONNECT_TIMEOUT", 2)
    design = tmp_path / "design.toml"
    design.write_text(DESIGN.replace("replications = 4", "replications = 1"))
    import socket

    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    code = main(
        [
            "sweep",
            str(design),
            "--out",
            str(tmp_path / "o"),
            "--scheduler",
            f"tcp://127.0.0.1:{port}",
            "--progress",
            "none",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("oopgis: error: cannot connect to the Dask scheduler")
