"""How long a sweep will take, and which backend pays off: pilots timed on the backend a run uses.

:func:`estimate_sweep` (``oopgis sweep --dry-run``) times a pilot of trials spread over the
design, start-up included; :func:`choose_backend` (``oopgis sweep`` without ``--backend``) picks
serial below :data:`POOL_MIN_WORK_SECONDS` of estimated work, a process pool above.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from .._interrupt import deferred, sigint_blocked, stop_workers
from ..errors import ExecutionError
from .backends import _check_backend
from .design import Design
from .runner import TrialRunner, _init_worker, _worker_runner
from .store import SweepStore
from .sweep import _as_design, _validate_chunk, default_chunk_size

__all__ = [
    "PILOT_TRIALS",
    "POOL_MIN_WORK_SECONDS",
    "choose_backend",
    "estimate_sweep",
    "pilot_chunk",
    "pilot_sweep",
]


#: Serial trial time (seconds of work) from which the default backend is a process pool:
#: below it the pool's start-up (spawning workers, imports, loading the compiled kernels)
#: costs more than its second core saves (it halves the time per trial). Where the two cross
#: on a 2-core machine with 2 workers is measured by ``benchmarks/bench_backend.py``
#: (``benchmarks/RESULTS.md``, "Sweep backends").
POOL_MIN_WORK_SECONDS = 3.5

#: Pilot trials of :func:`choose_backend` and of :func:`estimate_sweep` (spread over the grid).
PILOT_TRIALS = 24

#: Seconds of pilot trials :func:`choose_backend` spends at most (a run pays them).
CHOICE_BUDGET_SECONDS = 1.0

#: Margin on the time per trial for the chunk hand-off and the Parquet writes.
_WRITE_MARGIN = 1.03

#: Efficiency of each extra Dask worker (the pilot of the dask backend runs in-process).
_DASK_EFFICIENCY = 0.9

#: Seconds a pilot worker waits for the others to start (a cold kernel cache compiles first).
_PILOT_BARRIER_SECONDS = 900.0

_PILOT: dict[str, Any] = {}


def _remaining_trials(
    design: Design, out: str | os.PathLike | None, chunk_size: int | None
) -> tuple[int, int]:
    """Return the chunk size a run into ``out`` would use and the trials already done there.

    A started ``out`` keeps its own chunk size; a different one asked is refused, as the run
    would refuse it.
    """
    done = 0
    chunk = default_chunk_size(design) if chunk_size is None else _validate_chunk(chunk_size)
    if out is not None and Path(out).is_dir():
        manifest = SweepStore.read_manifest(out)
        if manifest is not None:
            store = SweepStore(Path(out), manifest)
            asked = manifest["chunk_size"] if chunk_size is None else chunk
            SweepStore.check_same(store.root, manifest, design, asked)
            chunk = manifest["chunk_size"]
            done = sum(b - a for a, b in map(store.chunk_range, store.done()))
    return chunk, done


def _pilot_pairs(design: Design, trials: int) -> list[tuple[int, int]]:
    """``(cell, rep)`` of up to ``trials`` trials spread evenly over the canonical order.

    So they spread over the cells of a grid, and over the replications of a one-cell design.
    """
    k = max(1, min(int(trials), design.n_trials))
    idx = np.unique(np.linspace(0, design.n_trials - 1, k).round().astype(np.int64))
    return [divmod(int(t), design.replications) for t in idx]


def _time_trials(
    runner: TrialRunner, pairs: list[tuple[int, int]], budget: float
) -> tuple[int, float]:
    """Run ``pairs`` (each cell's composition built first, untimed) until ``budget`` seconds.

    Returns the trials run and their wall seconds.
    """
    for cell in dict.fromkeys(c for c, _ in pairs):
        runner.cell(cell)
    t0 = time.perf_counter()
    n = 0
    for cell, rep in pairs:
        runner.trial(cell, rep)
        n += 1
        if time.perf_counter() - t0 > budget:
            break
    return n, time.perf_counter() - t0


def _init_pilot(design_data: dict, network_cache: str | None, parent: int, barrier: Any) -> None:
    """Pilot-pool initializer: as a sweep worker's (runner built and warmed), then ready."""
    _init_worker(design_data, network_cache, parent)
    _PILOT.update(ready=time.time(), barrier=barrier)


def pilot_chunk(
    design_data: dict, network_cache: str | None, pairs: list, budget: float
) -> dict[str, Any]:
    """Pilot-pool task: wait for every worker, then time ``pairs`` (a worker's share).

    Returns
    -------
    dict
        ``pid``, ``ready`` (wall clock when the worker was started and warm), ``trials``,
        ``seconds`` and ``together`` (whether the workers ran their shares at once).
    """
    import threading

    together = True
    try:
        _PILOT["barrier"].wait(timeout=_PILOT_BARRIER_SECONDS)
    except threading.BrokenBarrierError:
        together = False
    n, seconds = _time_trials(_worker_runner(design_data, network_cache), pairs, budget)
    return {"pid": os.getpid(), "ready": _PILOT["ready"], "trials": n, "seconds": seconds,
            "together": together}  # fmt: skip


def _pilot_processes(
    design: Design, pairs: list, workers: int, budget: float, cache: str | None
) -> dict[str, Any]:
    """Time a pilot on a fresh pool of ``workers`` processes started as a run starts them."""
    import multiprocessing as mp
    from concurrent.futures.process import BrokenProcessPool

    ctx = mp.get_context("spawn")
    data = design.to_dict()
    t0 = time.time()
    with deferred():  # locks and queues are not left half made by a Ctrl-C
        barrier = ctx.Barrier(workers)
        pool = ProcessPoolExecutor(
            max_workers=workers, mp_context=ctx, initializer=_init_pilot,
            initargs=(data, cache, os.getpid(), barrier),
        )  # fmt: skip
    shutdown = 0.0
    try:
        with sigint_blocked(), deferred():  # workers never see Ctrl-C; the parent stops them
            futures = [pool.submit(pilot_chunk, data, cache, pairs[i::workers], budget)
                       for i in range(workers)]  # fmt: skip
        parts = [f.result() for f in futures]
    except BrokenProcessPool:
        msg = "a worker process of the pilot died; rerun, or choose --backend serial"
        raise ExecutionError(msg) from None
    except KeyboardInterrupt:
        stop_workers(pool)
        raise
    finally:
        t1 = time.perf_counter()
        with deferred():
            pool.shutdown(wait=True, cancel_futures=True)
        shutdown = time.perf_counter() - t1
    rate = sum(p["trials"] / p["seconds"] for p in parts if p["trials"] and p["seconds"] > 0)
    trials = sum(p["trials"] for p in parts)
    return {
        "backend": "processes",
        "workers": workers,
        "trials": trials,
        "seconds": max(p["seconds"] for p in parts),
        "startup_seconds": float(np.mean([p["ready"] - t0 for p in parts])) + shutdown,
        "seconds_per_trial": 1.0 / rate if rate > 0 else 0.0,
        "together": all(p["together"] for p in parts),
    }


def pilot_sweep(
    design: Design | str | os.PathLike,
    *,
    backend: str = "serial",
    workers: int | None = None,
    trials: int = PILOT_TRIALS,
    budget_seconds: float = 10.0,
    network_cache: str | os.PathLike | None = None,
) -> dict[str, Any]:
    """Time a pilot of a design's trials on a backend, its start-up included.

    The pilot's trials are spread evenly over the design's canonical order (so over the cells
    of a grid and the replications of a one-cell design); each cell's composition is built
    before the timing, as a run builds it once per process. Nothing is written.

    - ``serial``: the trials run in this process after its runner is built and warmed (the
      start-up: the network, imports of the kernels, compiling them when the cache is cold);
      that runner is kept, so a serial run in this process that follows reuses it.
    - ``processes``: a pool of ``workers`` processes is started as a run starts it (spawned,
      imports, runner built and warmed in each: the start-up, the mean time until a worker is
      ready plus the pool's shut-down), then every worker times its share of the trials at
      the same time as the others, so the time per trial is the pool's, under contention.
    - ``dask``: the serial pilot, scaled to ``workers`` at 90 % efficiency each (a cluster's
      start-up is not measured).

    Parameters
    ----------
    design : Design or path
        The design.
    backend : {"serial", "processes", "dask"}
        Where the pilot runs.
    workers : int, optional
        Pool size (default all cores); 1 for serial.
    trials : int
        Pilot trials at most.
    budget_seconds : float
        Seconds of pilot trials at most (per worker).
    network_cache : str or os.PathLike, optional
        As :func:`run_sweep`'s.

    Returns
    -------
    dict
        ``backend``, ``workers``, ``trials`` (timed), ``seconds`` (their wall time),
        ``startup_seconds`` and ``seconds_per_trial`` (wall seconds per trial of the whole
        backend: a pool's trials per second are summed over its workers).
    """
    design = _as_design(design)
    n_workers = _check_backend(backend, workers, None)
    cache = None if network_cache is None else str(Path(network_cache).resolve())
    pairs = _pilot_pairs(design, trials)
    if backend == "processes":
        return _pilot_processes(design, pairs, n_workers, float(budget_seconds), cache)
    t0 = time.perf_counter()
    runner = _worker_runner(design.to_dict(), cache)  # built and warmed, kept for a serial run
    startup = time.perf_counter() - t0
    n, seconds = _time_trials(runner, pairs, float(budget_seconds))
    per_trial = seconds / n
    out = {"backend": "serial", "workers": 1, "trials": n, "seconds": seconds,
           "startup_seconds": startup, "seconds_per_trial": per_trial}  # fmt: skip
    if backend == "dask":
        out.update(backend="dask", workers=n_workers, measured_on="serial (in this process)",
                   seconds_per_trial=per_trial / (n_workers * _DASK_EFFICIENCY))  # fmt: skip
    return out


def choose_backend(
    design: Design | str | os.PathLike,
    *,
    workers: int | None = None,
    out: str | os.PathLike | None = None,
    chunk_size: int | None = None,
    network_cache: str | os.PathLike | None = None,
    trials: int = PILOT_TRIALS,
    budget_seconds: float = CHOICE_BUDGET_SECONDS,
) -> dict[str, Any]:
    """Choose the backend of a run by its estimated work: serial unless a pool pays off.

    A serial pilot (:func:`pilot_sweep`, at most :data:`PILOT_TRIALS` trials and
    :data:`CHOICE_BUDGET_SECONDS` seconds) estimates the serial time of the trials still
    missing in ``out``; from :data:`POOL_MIN_WORK_SECONDS` on the process pool is chosen,
    below it the in-process loop, which starts at once. ``workers`` given (``--workers``)
    asks for the pool whatever the size; with one core there is no pool to choose.

    Parameters
    ----------
    design : Design or path
        The design.
    workers : int, optional
        Worker processes asked for.
    out : str or os.PathLike, optional
        The run's directory (its finished trials are not counted).
    chunk_size : int, optional
        The run's chunk size (checked against a started ``out``).
    network_cache : str or os.PathLike, optional
        As :func:`run_sweep`'s.
    trials, budget_seconds
        The serial pilot's trials and seconds at most.

    Returns
    -------
    dict
        ``backend``, ``reason`` (one line), ``work_seconds`` (the estimated serial time of the
        remaining trials, None without a pilot), ``threshold_seconds``, ``remaining`` and
        ``pilot`` (the serial pilot, or None) with ``seconds`` the time the choice took.
    """
    t0 = time.perf_counter()
    design = _as_design(design)
    _, done = _remaining_trials(design, out, chunk_size)
    remaining = design.n_trials - done
    out_d: dict[str, Any] = {"work_seconds": None, "threshold_seconds": POOL_MIN_WORK_SECONDS,
                             "remaining": remaining, "pilot": None}  # fmt: skip
    if workers is not None:
        _check_backend("processes", workers, None)
        return {**out_d, "backend": "processes", "seconds": 0.0,
                "reason": f"--workers {workers} asks for a pool of processes"}  # fmt: skip
    if (os.cpu_count() or 1) < 2:
        return {
            **out_d,
            "backend": "serial",
            "seconds": 0.0,
            "reason": "one core: a pool cannot be faster than the in-process loop",
        }
    if remaining == 0:
        return {**out_d, "backend": "serial", "seconds": 0.0, "reason": "no trial left to run"}
    pilot = pilot_sweep(
        design, trials=trials, budget_seconds=budget_seconds, network_cache=network_cache
    )
    work = remaining * pilot["seconds_per_trial"] * _WRITE_MARGIN
    big = work >= POOL_MIN_WORK_SECONDS
    reason = (
        f"an estimated {work:.1f} s of trials ({remaining} x "
        f"{pilot['seconds_per_trial'] * 1e3:.2f} ms, from {pilot['trials']} pilot trials) is "
        f"{'over' if big else 'under'} the {POOL_MIN_WORK_SECONDS:g} s from which a pool of "
        "processes pays for its start-up"
    )
    return {**out_d, "backend": "processes" if big else "serial", "reason": reason,
            "work_seconds": work, "pilot": pilot,
            "seconds": time.perf_counter() - t0}  # fmt: skip


def estimate_sweep(
    design: Design | str | os.PathLike,
    *,
    backend: str | None = None,
    workers: int | None = None,
    out: str | os.PathLike | None = None,
    chunk_size: int | None = None,
    calibration_trials: int = PILOT_TRIALS,
    budget_seconds: float = 10.0,
    network_cache: str | os.PathLike | None = None,
) -> dict:
    """Trial count and an estimated wall time from a pilot on the backend (``--dry-run``).

    ``backend`` None chooses it as a run without ``--backend`` does (:func:`choose_backend`,
    whose serial pilot is then part of the run's time). The pilot (:func:`pilot_sweep`: up to
    ``calibration_trials`` trials, at most ``budget_seconds``) runs on that backend, start-up
    included: the estimate is the start-up plus the trials still missing in ``out`` times the
    backend's wall time per trial (3 % more for the hand-off and the Parquet writes).
    ``chunk_size`` is the one the run would use (default :func:`default_chunk_size`; a started
    ``out`` keeps its own, and a different one is refused as the run would refuse it).
    Nothing is written but, for a scenario network, its entry in ``network_cache``.

    Returns
    -------
    dict
        The counts (``trials``, ``cells``, ``replications``, ``done``, ``remaining``,
        ``chunk_size``, ``chunks``), ``backend`` with ``backend_reason`` (None when given),
        ``workers``, ``estimated_seconds``, ``startup_seconds``, ``seconds_per_trial``,
        ``calibration_trials`` and ``pilot``: the pilot it came from (``backend``,
        ``workers``, ``trials``, ``seconds``, ``startup_seconds``, ...).
    """
    design = _as_design(design)
    chunk, done = _remaining_trials(design, out, chunk_size)
    remaining = design.n_trials - done
    reason = None
    choice_seconds = 0.0
    pilot = None
    if backend is None:
        choice = choose_backend(
            design, workers=workers, out=out, chunk_size=chunk_size, network_cache=network_cache,
            trials=calibration_trials, budget_seconds=min(budget_seconds, CHOICE_BUDGET_SECONDS),
        )  # fmt: skip
        backend, reason, choice_seconds = choice["backend"], choice["reason"], choice["seconds"]
        if backend == "serial" and choice["pilot"] is not None:
            pilot = choice["pilot"]  # the run's own serial pilot: nothing more to time
            choice_seconds = 0.0  # its start-up is the pilot's
    if pilot is None:
        pilot = pilot_sweep(
            design,
            backend=backend,
            workers=workers,
            trials=calibration_trials,
            budget_seconds=budget_seconds,
            network_cache=network_cache,
        )
    per_trial = pilot["seconds_per_trial"] * _WRITE_MARGIN
    startup = pilot["startup_seconds"] + choice_seconds
    return {
        "name": design.name,
        "cells": design.n_cells,
        "replications": design.replications,
        "trials": design.n_trials,
        "done": done,
        "remaining": remaining,
        "chunk_size": chunk,
        "chunks": -(-design.n_trials // chunk),
        "backend": backend,
        "backend_reason": reason,
        "workers": pilot["workers"],
        "calibration_trials": pilot["trials"],
        "seconds_per_trial": per_trial,
        "startup_seconds": startup,
        "estimated_seconds": startup + remaining * per_trial,
        "pilot": pilot,
    }
