"""Resumable Monte Carlo sweeps: designs run trial by trial on serial, process or Dask backends."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .._validate import fold_legacy
from ..errors import InvalidParameterError, OutputError
from .backends import (
    BACKENDS,
    DASK_CONNECT_TIMEOUT,
    SCHEDULER_PROBE_TIMEOUT,
    Execution,
    SweepPool,
    _check_backend,
    _check_dask,
    _execute,
    parse_scheduler,
    process_pool,
)
from .design import Design, load_design
from .runner import TrialRunner, cell_composition, design_scenario, run_chunk
from .store import SweepStore, now
from .trials import SUMMARY_OVER, wilson_interval

__all__ = [
    "BACKENDS",
    "DASK_CONNECT_TIMEOUT",
    "DEFAULT_CHUNK",
    "SCHEDULER_PROBE_TIMEOUT",
    "SweepPool",
    "SweepResult",
    "TrialRunner",
    "cell_composition",
    "check_design",
    "default_chunk_size",
    "design_scenario",
    "parse_scheduler",
    "process_pool",
    "read_sweep",
    "run_chunk",
    "run_sweep",
    "sweep_summary",
]


#: Largest default chunk (trials); smaller designs get at least ``16`` chunks of >= 10 trials.
DEFAULT_CHUNK = 1000


def default_chunk_size(design: Design) -> int:
    """Trials per chunk when none is asked: ``min(1000, max(10, ⌈trials / 16⌉))``."""
    if design.chunk_size is not None:
        return design.chunk_size
    return min(DEFAULT_CHUNK, max(10, -(-design.n_trials // 16)))


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did: the store, trial counts and wall time."""

    out: Path
    n_trials: int
    computed_trials: int
    computed_chunks: int
    skipped_chunks: int
    seconds: float
    summary: dict

    def to_dict(self) -> dict:
        """Return the result as plain data (JSON-serialisable)."""
        return {
            "out": str(self.out),
            "trials": self.n_trials,
            "computed": self.computed_trials,
            "computed_chunks": self.computed_chunks,
            "resumed_chunks": self.skipped_chunks,
            "seconds": self.seconds,
            **self.summary,
        }


def _as_design(design: Design | str | os.PathLike | dict) -> Design:
    if isinstance(design, Design):
        return design
    if isinstance(design, dict):
        return Design.from_dict(design)
    return load_design(design)


def run_sweep(
    design: Design | str | os.PathLike,
    out: str | os.PathLike,
    *,
    execution: Execution | None = None,
    chunk_size: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    executor: Any = None,
    network_cache: str | os.PathLike | None = None,
    **legacy: Any,
) -> SweepResult:
    """Run (or resume) a Monte Carlo sweep into a Parquet store.

    Every trial of ``design`` not yet committed in ``out`` is computed and written, one Parquet
    file per chunk, atomically; rerunning the same call after an interruption (Ctrl-C,
    SIGKILL, a dead worker) computes only the missing chunks and ends with exactly the rows of
    an uninterrupted run. Rows are identical for every backend, worker count and chunk size.

    Parameters
    ----------
    design : Design or path
        The design, or its TOML file.
    out : str or os.PathLike
        Output directory (created; an existing one must hold the same design).
    execution : Execution, optional
        Where the trials run (:class:`~oopgis.experiment.backends.Execution`): ``backend``
        ``"serial"`` (an in-process loop), ``"processes"`` (a local process pool, default) or
        ``"dask"``; ``workers`` processes (or LocalCluster workers), default all cores,
        ignored with a ``scheduler`` (a running Dask scheduler's ``tcp://host:port``; dask
        only; without it the dask backend starts a LocalCluster).
    chunk_size : int, optional
        Trials per chunk (default :func:`default_chunk_size`; a resumed sweep keeps its own).
    progress : callable, optional
        ``progress(done, total)`` in trials, called at start and after each chunk.
    executor : concurrent.futures.ProcessPoolExecutor, optional
        A pool from :func:`~oopgis.experiment.backends.process_pool` to run the chunks on
        (``processes`` backend), kept open for the next sweep: its workers load the compiled
        kernels once for a whole study instead of once per design; its size is then the number
        of workers (for another executor, ``workers``, default all cores, chunks are kept in
        flight per worker).
        Without it a pool is started and shut down here (and restarted if a worker dies).
    network_cache : str or os.PathLike, optional
        Folder of built networks for a design whose network is a file-based scenario: the
        first process to need the network builds and stores it, the others (every worker)
        read it back (:func:`~oopgis.scenarios.load_network`). Refused for a lattice.
    **legacy
        Deprecated: ``backend``, ``workers`` and ``scheduler`` as keywords (a
        :class:`DeprecationWarning`).

    Returns
    -------
    SweepResult
    """
    import time as _time

    (execution,) = fold_legacy("run_sweep", legacy, ("execution", Execution, execution))
    backend, workers, scheduler = execution.backend, execution.workers, execution.scheduler
    design = _as_design(design)
    n_workers = _check_backend(backend, workers, scheduler)
    if executor is not None:
        if backend != "processes":
            msg = f"an executor runs the processes backend, not {backend!r}"
            raise InvalidParameterError(msg)
        # a SweepPool says its size; another executor runs as many chunks as ``workers`` says
        n_workers = executor.workers if isinstance(executor, SweepPool) else n_workers
    cache = None if network_cache is None else str(Path(network_cache).resolve())
    check_design(design, network_cache=cache)  # network and cell 0 too, before any write
    if backend == "dask":
        _check_dask(scheduler)
    existing = SweepStore.read_manifest(out) if Path(out).is_dir() else None
    if chunk_size is None:
        chunk_size = existing["chunk_size"] if existing else default_chunk_size(design)
    chunk_size = _validate_chunk(chunk_size)
    root_existed = Path(out).exists()
    store = SweepStore.open(out, design, chunk_size=chunk_size)
    done = store.done()
    todo = [k for k in range(store.manifest["n_chunks"]) if k not in done]
    total = design.n_trials
    finished = sum(b - a for a, b in map(store.chunk_range, done))
    if progress is not None:
        progress(finished, total)
    t0 = _time.perf_counter()
    run: dict[str, Any] = {
        "backend": backend,
        "workers": n_workers if scheduler is None else None,
        "scheduler": scheduler,
        "started": now(),
        "chunks_before": len(done),
    }
    computed = 0
    data = design.to_dict()
    discarded = False
    writing: int | None = None
    chunks = None
    try:
        chunks = _execute(backend, (data, cache), store, todo, n_workers, scheduler, executor)
        for chunk, table in chunks:
            writing = chunk
            store.write_chunk(chunk, table)
            computed += 1
            writing = None
            finished += table.num_rows
            if progress is not None:
                progress(finished, total)
    except Exception:
        if existing is None and computed == 0:  # a failed start leaves what was there before
            _discard(store.root, keep_root=root_existed)
            discarded = True
        raise
    finally:
        if chunks is not None:
            chunks.close()  # stopped here (Ctrl-C, a failed write): the workers stop now
        seconds = _time.perf_counter() - t0
        if writing is not None and store.chunk_path(writing).exists():
            computed += 1  # interrupted after the rename committed it: it counts
        if not discarded:
            complete = computed == len(todo)
            run.update(finished=now(), chunks_computed=computed, seconds=round(seconds, 3))
            store.record_run(run, complete=complete)
    computed_trials = sum(b - a for a, b in map(store.chunk_range, todo))
    return SweepResult(
        store.root, total, computed_trials, computed, len(done), seconds, sweep_summary(store.root)
    )


def _discard(root: Path, *, keep_root: bool) -> None:
    """Remove a sweep directory this run created (only its contents when it existed, empty)."""
    import shutil

    if keep_root:
        for child in root.iterdir():
            if child.is_dir():
                shutil.rmtree(child, ignore_errors=True)
            else:
                child.unlink(missing_ok=True)
    else:
        shutil.rmtree(root, ignore_errors=True)


def check_design(design: Design, *, network_cache: str | os.PathLike | None = None) -> None:
    """Build a design's scenario and cell 0's composition, raising what a trial would raise.

    Parameters
    ----------
    design : Design
        The design.

    Raises
    ------
    oopgis.errors.OOPGISError
        A network part (size, window, endpoints), obstacle part or pattern the trials refuse.
    """
    TrialRunner(design, network_cache=network_cache).cell(0)


def _validate_chunk(chunk_size) -> int:
    if isinstance(chunk_size, bool) or int(chunk_size) != chunk_size or chunk_size < 1:
        msg = f"chunk size must be a positive integer, got {chunk_size!r}"
        raise InvalidParameterError(msg)
    return int(chunk_size)


def read_sweep(out: str | os.PathLike, *, columns: list[str] | None = None) -> pd.DataFrame:
    """All committed rows of a sweep, sorted by ``(cell, rep)``."""
    import pyarrow as pa

    store = SweepStore(Path(out), SweepStore.read_manifest(out) or {})
    if not store.manifest:
        msg = f"{out} is not an oopgis sweep (no manifest.json)"
        raise InvalidParameterError(msg)
    tables = list(store.iter_tables(columns))
    if not tables:
        return pd.DataFrame(columns=columns or [])
    df = pa.concat_tables(tables).to_pandas()
    return df.sort_values(["cell", "rep"]).reset_index(drop=True) if "cell" in df else df


def sweep_summary(out: str | os.PathLike) -> dict:
    """Streaming summary of a sweep's rows, reached and unreachable trials apart.

    Parameters
    ----------
    out : str or os.PathLike
        A sweep directory.

    Returns
    -------
    dict
        ``rows`` (trials written), ``complete`` (all the design's trials are there),
        ``reached`` with ``reached_share`` and its Wilson 95 % interval ``reached_share_ci``,
        ``over`` = ``"reached runs"``; ``cost`` and ``n_disambiguations``: ``mean`` and ``sd``
        over the **reached** trials only (``None`` when none reached); ``unreachable`` (count)
        and ``unreachable_cost`` (mean and sd of their partial costs, ``None`` when there is
        none); ``runtime``: mean and sd over all rows.

    Raises
    ------
    oopgis.errors.OutputError
        ``out`` is not an oopgis sweep.
    """
    manifest = SweepStore.read_manifest(out)
    if manifest is None:
        msg = f"{str(out)!r} is not an oopgis sweep (no manifest.json)"
        raise OutputError(msg)
    store = SweepStore(Path(out), manifest)
    # [count, sum, sum of squares] per statistic
    acc = {k: [0, 0.0, 0.0] for k in ("cost", "n_disambiguations", "runtime", "unreachable_cost")}
    n = 0
    for t in store.iter_tables(["cost", "n_disambiguations", "status", "runtime"]):
        n += t.num_rows
        status = t.column("status").to_numpy(zero_copy_only=False)
        reached = status == "reached"
        cost = t.column("cost").to_numpy().astype(np.float64)
        parts = {
            "cost": cost[reached],
            "n_disambiguations": t.column("n_disambiguations").to_numpy()[reached],
            "runtime": t.column("runtime").to_numpy(),
            "unreachable_cost": cost[status == "unreachable"],
        }
        for k, x in parts.items():
            x = np.asarray(x, dtype=np.float64)
            acc[k][0] += len(x)
            acc[k][1] += float(x.sum())
            acc[k][2] += float((x * x).sum())
    k_reached = int(acc["cost"][0])
    out_d: dict = {
        "rows": n,
        "complete": n == manifest["n_trials"],
        "reached": k_reached,
        "reached_share": k_reached / n if n else None,
        "reached_share_ci": list(wilson_interval(k_reached, n)) if n else None,
        "over": SUMMARY_OVER,
        "unreachable": int(acc["unreachable_cost"][0]),
    }
    for k, (m, s1, s2) in acc.items():
        out_d[k] = _mean_sd(int(m), s1, s2)
    return out_d


def _mean_sd(m: int, s1: float, s2: float) -> dict | None:
    """Mean and sd (ddof 1; 0 for one value) from a count, a sum and a sum of squares."""
    if m == 0:
        return None
    mean = s1 / m
    var = (s2 - m * mean * mean) / (m - 1) if m > 1 else 0.0
    return {"mean": mean, "sd": float(np.sqrt(max(var, 0.0)))}
