"""Resumable Monte Carlo sweeps: designs run trial by trial on serial, process or Dask backends."""

from __future__ import annotations

import contextlib
import json
import os
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .._interrupt import deferred, interrupting, sigint_blocked, stop_workers
from .._optional import require, require_installed
from ..errors import ExecutionError, InvalidParameterError, OutputError
from ..obstacles import Composition, SensorModel, mean_marks, sampled_arrays
from ..policies import REACHED, UNREACHABLE, LatticeRD
from ..processes import get_pattern
from ..scenarios import Scenario
from .design import RD_OPTIONS, Design, load_design
from .store import SweepStore, now
from .trials import SUMMARY_OVER, Realization, realize, trial_rng, wilson_interval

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
BACKENDS = ("serial", "processes", "dask")
#: Seconds to wait for a Dask scheduler given by address.
DASK_CONNECT_TIMEOUT = 30

#: Seconds to reach a scheduler's port before a sweep starts (no directory is made otherwise).
SCHEDULER_PROBE_TIMEOUT = 3.0

#: Result columns after the parameters; the realised counts are ``realised_*`` because count
#: parameters (``n_true``, ``n_false``) may be columns too, and differ for random-count patterns.
_RESULT_COLUMNS = (
    ("realised_n_true", "int64"),
    ("realised_n_false", "int64"),
    ("cost", "float64"),
    ("length", "float64"),
    ("disambiguation_cost", "float64"),
    ("n_disambiguations", "int64"),
    ("replans", "int64"),
    ("status", "string"),
)


def default_chunk_size(design: Design) -> int:
    """Trials per chunk when none is asked: ``min(1000, max(10, ⌈trials / 16⌉))``."""
    if design.chunk_size is not None:
        return design.chunk_size
    return min(DEFAULT_CHUNK, max(10, -(-design.n_trials // 16)))


def design_scenario(design: Design, *, network_cache: str | os.PathLike | None = None) -> Scenario:
    """Return the scenario of a design: its lattice, or the network of its scenario file.

    A lattice is :func:`~oopgis.scenarios.paper_scenario` with the design's keywords; a
    ``kind = "scenario"`` network is :func:`~oopgis.scenarios.load_scenario`'s (network,
    endpoints, window, penalty factor unless the design gives one) with the design's radius,
    cost and sensor. ``network_cache`` is the folder of built networks for a file-based
    scenario (:func:`~oopgis.scenarios.load_network`); the lattice needs none.
    """
    import dataclasses

    from ..scenarios import load_scenario, paper_scenario

    ob = design.obstacles
    sensor = SensorModel(true_beta=ob.true_beta, false_beta=ob.false_beta)
    net = design.network
    if net.get("kind") == "scenario":
        cache = None if network_cache is None else Path(network_cache)
        sc = load_scenario(net["scenario"], network_cache=cache).scenario
        factor = net.get("penalty_factor", sc.penalty_factor)
        return dataclasses.replace(
            sc, radius=ob.radius, cost=ob.cost, sensor=sensor, penalty_factor=factor
        )
    if network_cache is not None:
        msg = "a network cache is for scenario networks built from files; a lattice needs none"
        raise InvalidParameterError(msg)
    kw = {k: v for k, v in net.items() if k != "kind" and k not in RD_OPTIONS}
    return paper_scenario(radius=ob.radius, cost=ob.cost, sensor=sensor, **kw)


def cell_composition(design: Design, cell: dict, window) -> Composition:
    """Return the :class:`~oopgis.obstacles.Composition` of one cell's parameters."""
    from ..obstacles import build_composition

    spec = get_pattern(design.pattern)
    pat = {k: cell[k] for k in spec.parameter_names if k in cell}
    comp = design.composition
    if spec.kind == "cluster":
        share = {"false": 0.0, "true": 1.0}.get(comp, cell.get("true_share", 0.5))
        return build_composition(design.pattern, window, true_share=share, **pat)
    one_type = {"window": window, "mode": "independent", **pat}  # one pattern of one type
    if comp == "false":
        return build_composition(design.pattern, n_true=0, n_false=cell["n_false"], **one_type)
    if comp == "true":
        return build_composition(design.pattern, n_true=cell["n_true"], n_false=0, **one_type)
    if "n" in cell:
        n = cell["n"]
        n_true = cell.get("n_true")
        if n_true is None:
            n_true = int(np.floor(cell["true_share"] * n + 0.5))
        n_false = n - n_true
    else:
        n_true, n_false = cell["n_true"], cell["n_false"]
    return build_composition(
        design.pattern, window, n_true=n_true, n_false=n_false, mode=design.mode, **pat
    )


def _schema(design: Design):
    import pyarrow as pa

    from .design import INTEGER_KEYS

    fields = [pa.field("cell", pa.int64()), pa.field("rep", pa.int64())]
    fields += [
        pa.field(k, pa.int64() if k in INTEGER_KEYS else pa.float64()) for k in design.columns
    ]
    fields += [
        pa.field(k, pa.string() if t == "string" else pa.from_numpy_dtype(np.dtype(t)))
        for k, t in _RESULT_COLUMNS
    ]
    fields += [pa.field(k, pa.int64()) for k in get_pattern(design.pattern).diagnostics]
    fields.append(pa.field("runtime", pa.float64()))
    return pa.schema(fields)


class TrialRunner:
    """A design, its scenario and per-cell compositions, ready to run trials (one per process)."""

    def __init__(self, design: Design, *, network_cache: str | os.PathLike | None = None) -> None:
        from ..obstacles import RadiusSet

        self.design = design
        self.scenario = design_scenario(design, network_cache=network_cache)
        ob = design.obstacles
        # the design's validation pairs radii with costs; RadiusSet refuses a lone list
        self.radius_set = RadiusSet(ob.radii, ob.costs or ()) if ob.radii is not None else None
        self.schema = _schema(design)
        self._rd = design.rd_options
        self._comps: dict[int, tuple[dict, Composition]] = {}
        self._diagnostics = get_pattern(design.pattern).diagnostics
        self._lattice_rd = self._fast_path()

    def _fast_path(self) -> LatticeRD | None:
        """Return the lattice RD of the trials, when they may skip the field and traversal.

        That is on a lattice without a CRS, with RD's default options and no radius set.
        """
        sc, design = self.scenario, self.design
        net = sc.network
        if net.grid is None or not net.straight or design.policy != "rd":
            return None
        if self._rd["penalty_mode"] != "edge" or self._rd["disambiguate_at"] != "vertex":
            return None
        if self.radius_set is not None or design.obstacles.marks not in ("sampled", "mean"):
            return None
        if sc.window.crs is not None or net.crs is not None:
            return None  # the general path compares the CRSs
        return LatticeRD(net, sc.source, sc.target, penalty_factor=sc.penalty_factor)

    def cell(self, index: int) -> tuple[dict, Composition]:
        """Return cell ``index``'s parameters and composition (cached)."""
        hit = self._comps.get(index)
        if hit is None:
            if len(self._comps) > 4096:
                self._comps.clear()
            params = self.design.cell(index)
            hit = (params, cell_composition(self.design, params, self.scenario.window))
            self._comps[index] = hit
        return hit

    def trial(self, cell: int, rep: int) -> dict:
        """One trial's row; its only randomness is ``trial_rng(seed, cell, rep)``."""
        with _quiet_hard_core(), deferred():
            return self._trial(cell, rep)

    def realize(self, cell: int, rep: int, *, marks: str | None = None) -> Realization:
        """Trial ``(cell, rep)``'s field and traversal (``marks``: override the design's)."""
        params, comp = self.cell(cell)
        radius = self.radius_set if self.radius_set is not None else params.get("radius")
        return realize(
            self.scenario,
            comp,
            trial_rng(self.design.seed, cell, rep),
            policy=self.design.policy,
            radius=radius,
            cost=params.get("cost"),
            marks=self.design.obstacles.marks if marks is None else marks,
            penalty_mode=self._rd["penalty_mode"],
            disambiguate_at=self._rd["disambiguate_at"],
        )

    def _trial(self, cell: int, rep: int) -> dict:
        if self._lattice_rd is not None:
            row = self._lattice_trial(cell, rep)
            if row is not None:
                return row
        params, _ = self.cell(cell)
        real = self.realize(cell, rep)
        field = real.field
        return self._row(cell, rep, params, field.n_true, field.n_false,
                         real.traversal.summary(), field.meta.get("diagnostics", {}),
                         real.seconds)  # fmt: skip

    def _row(self, cell: int, rep: int, params: dict, n_true: int, n_false: int, summary: dict,
             diag: dict, seconds: float) -> dict:  # fmt: skip
        """One trial's row: its cell's parameters, realised counts, results and diagnostics."""
        row = {"cell": cell, "rep": rep, **params, "realised_n_true": n_true,
               "realised_n_false": n_false, **summary}  # fmt: skip
        for key in self._diagnostics:
            row[key] = int(sum(v for name, v in diag.items() if name.endswith(key)))
        row["runtime"] = seconds
        return row

    def _lattice_trial(self, cell: int, rep: int) -> dict | None:
        """Trial ``(cell, rep)``'s row as :meth:`realize` would give it, on the lattice path.

        The same draws in the same order as :func:`~oopgis.obstacles.sample_field` (centres
        and truth, marks), its checks, and the same RD kernel call, without the field and
        traversal objects (3-4 % of a trial's time, ``benchmarks/bench_trials.py``). Returns
        None where :func:`sample_field` would check or refuse the field in full (no obstacle,
        a non-finite centre, a bad radius or cost): the general path then runs the trial from
        its seed again and says what is wrong.
        """
        lattice_rd = self._lattice_rd
        if lattice_rd is None:
            return None
        params, comp = self.cell(cell)
        sc = self.scenario
        rng = trial_rng(self.design.seed, cell, rep)
        t0 = time.perf_counter()
        centers, truth, diag = comp.sample_centers(sc.window, rng)
        sensor = sc.sensor or SensorModel()
        p = sensor.sample(truth, rng)
        if self.design.obstacles.marks == "mean":
            p = mean_marks(sensor, truth)
        radius = params.get("radius")
        cost = params.get("cost")
        arrays = sampled_arrays(centers, sc.radius if radius is None else radius, truth,
                                 sc.cost if cost is None else cost, sc.window.crs,
                                 from_set=False)  # fmt: skip
        if arrays is None or not len(centers):
            return None
        reached, length, dis, n_dis, queries = lattice_rd(centers, arrays[0], p, arrays[1], truth)
        seconds = time.perf_counter() - t0
        n_true = int(truth.sum())
        summary = {"cost": length + dis, "length": length, "disambiguation_cost": dis,
                   "n_disambiguations": n_dis, "replans": max(queries - 1, 0),
                   "status": REACHED if reached else UNREACHABLE}  # fmt: skip
        return self._row(cell, rep, params, n_true, len(centers) - n_true, summary, diag, seconds)

    def run(self, start: int, stop: int):
        """Rows of trials ``[start, stop)`` (canonical order) as a :class:`pyarrow.Table`."""
        import pyarrow as pa

        reps = self.design.replications
        rows = []
        with _quiet_hard_core():
            for t in range(start, stop):
                with deferred():  # Ctrl-C stops between trials, never inside a kernel
                    rows.append(self._trial(*divmod(t, reps)))
        cols = {f.name: [r[f.name] for r in rows] for f in self.schema}
        return pa.Table.from_pydict(cols, schema=self.schema)

    def warm(self) -> None:
        """Compile or load every kernel a trial of this design uses (one trial of cell 0)."""
        self.trial(0, 0)


@contextlib.contextmanager
def _quiet_hard_core() -> Iterator[None]:
    """Ignore :class:`~oopgis.errors.HardCoreWarning` inside the block.

    An unpackable hard core is expected in parts of the paper's grid: the row keeps the
    residual close pairs (``close_pairs``) instead of a warning per trial.
    """
    import warnings

    from ..errors import HardCoreWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HardCoreWarning)
        yield


_WORKER: dict = {}


def _worker_runner(design_data: dict, network_cache: str | None = None) -> TrialRunner:
    """Return this process's runner for a design, built and warmed once per process."""
    key = json.dumps([design_data, network_cache], sort_keys=True)
    runner = _WORKER.get(key)
    if runner is None:
        _WORKER.clear()
        runner = TrialRunner(Design.from_dict(design_data), network_cache=network_cache)
        runner.warm()
        _WORKER[key] = runner
    return runner


def _init_worker(design_data: dict | None, network_cache: str | None = None,
                 parent: int | None = None) -> None:  # fmt: skip
    """Process-pool initializer: build and warm the runner before the first chunk arrives.

    A shared pool (:func:`process_pool`) passes None: each design's runner is built by its
    first chunk. ``parent`` is the pid of the process that owns the pool: the worker exits
    when that process is gone (killed, say), instead of lingering as an orphan.
    """
    import signal

    # Ctrl-C goes to the whole process group; the parent handles it and stops the pool
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if parent is not None:
        _watch_parent(parent)
    if design_data is not None:
        _worker_runner(design_data, network_cache)


def _watch_parent(parent: int, interval: float = 1.0) -> None:
    """Exit this process once ``parent`` is no longer its parent (a daemon thread polls)."""
    import threading
    import time

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(interval)
        os._exit(1)  # orphaned: nobody is left to take the rows

    threading.Thread(target=watch, name="oopgis-parent-watch", daemon=True).start()


def run_chunk(design_data: dict, chunk: int, start: int, stop: int,
              network_cache: str | None = None):  # fmt: skip
    """Worker entry point: ``(chunk, rows of trials [start, stop))`` as a pyarrow Table."""
    return chunk, _worker_runner(design_data, network_cache).run(start, stop)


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


def _check_backend(backend: str, workers: int | None, scheduler: str | None) -> int:
    if backend not in BACKENDS:
        msg = f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}"
        raise InvalidParameterError(msg)
    if scheduler is not None and backend != "dask":
        msg = f"a scheduler address needs the dask backend, not {backend!r}"
        raise InvalidParameterError(msg)
    if workers is not None and (
        isinstance(workers, bool) or int(workers) != workers or workers < 1
    ):
        msg = f"workers must be a positive integer, got {workers!r}"
        raise InvalidParameterError(msg)
    if backend == "serial":
        return 1
    return int(workers) if workers is not None else (os.cpu_count() or 1)


def run_sweep(
    design: Design | str | os.PathLike,
    out: str | os.PathLike,
    *,
    backend: str = "processes",
    workers: int | None = None,
    scheduler: str | None = None,
    chunk_size: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    executor: Any = None,
    network_cache: str | os.PathLike | None = None,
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
    backend : {"serial", "processes", "dask"}
        In-process loop, a local process pool (default), or Dask distributed.
    workers : int, optional
        Processes (or LocalCluster workers); default all cores. Ignored with a scheduler.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:port``); dask backend only. Without
        it the dask backend starts a LocalCluster.
    chunk_size : int, optional
        Trials per chunk (default :func:`default_chunk_size`; a resumed sweep keeps its own).
    progress : callable, optional
        ``progress(done, total)`` in trials, called at start and after each chunk.
    executor : concurrent.futures.ProcessPoolExecutor, optional
        A pool from :func:`process_pool` to run the chunks on (``processes`` backend), kept
        open for the next sweep: its workers load the compiled kernels once for a whole study
        instead of once per design; its size is then the number of workers (for another
        executor, ``workers``, default all cores, chunks are kept in flight per worker).
        Without it a pool is started and shut down here (and restarted if a worker dies).
    network_cache : str or os.PathLike, optional
        Folder of built networks for a design whose network is a file-based scenario: the
        first process to need the network builds and stores it, the others (every worker)
        read it back (:func:`~oopgis.scenarios.load_network`). Refused for a lattice.

    Returns
    -------
    SweepResult
    """
    import time as _time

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


def parse_scheduler(address: str) -> tuple[str, int]:
    """Return ``(host, port)`` of a ``tcp://host:port`` scheduler address, or raise.

    Parameters
    ----------
    address : str
        The address.

    Returns
    -------
    tuple
        Host and port.

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Not of the form ``tcp://host:port`` (or ``tls://``).
    """
    from urllib.parse import urlsplit

    hint = f"scheduler address {address!r} is not of the form tcp://host:port"
    try:
        parts = urlsplit(address)
        port = parts.port
    except ValueError:
        raise InvalidParameterError(hint) from None
    if parts.scheme not in ("tcp", "tls") or not parts.hostname or port is None:
        raise InvalidParameterError(hint)
    if parts.path not in ("", "/") or parts.query or parts.fragment:
        raise InvalidParameterError(hint)
    return parts.hostname, port


def _check_dask(scheduler: str | None) -> None:
    """Refuse a missing dask.distributed, a malformed or an unreachable scheduler address."""
    import socket

    require_installed("distributed", extra="dask", feature="the dask backend")
    if scheduler is None:
        return
    host, port = parse_scheduler(scheduler)
    try:
        socket.create_connection((host, port), timeout=SCHEDULER_PROBE_TIMEOUT).close()
    except OSError as exc:
        reason = exc.strerror or str(exc) or type(exc).__name__
        msg = (
            f"cannot connect to the Dask scheduler {scheduler} within "
            f"{SCHEDULER_PROBE_TIMEOUT:g} s: {reason}"
        )
        raise InvalidParameterError(msg) from None


def _validate_chunk(chunk_size) -> int:
    if isinstance(chunk_size, bool) or int(chunk_size) != chunk_size or chunk_size < 1:
        msg = f"chunk size must be a positive integer, got {chunk_size!r}"
        raise InvalidParameterError(msg)
    return int(chunk_size)


def _execute(backend, data, store, todo, n_workers, scheduler, executor=None):
    """Yield ``(chunk, table)`` for every chunk in ``todo``, in completion order."""
    if not todo:
        return
    if backend == "serial":
        runner = _worker_runner(*data)
        for k in todo:
            yield k, runner.run(*store.chunk_range(k))
    elif executor is not None:
        yield from _execute_shared(executor, data, store, todo, n_workers)
    elif backend == "processes":
        yield from _execute_processes(data, store, todo, n_workers)
    else:
        yield from _execute_dask(data, store, todo, n_workers, scheduler)


class SweepPool(ProcessPoolExecutor):
    """The process pool of :func:`process_pool`: a ``ProcessPoolExecutor`` that says its size.

    Attributes
    ----------
    workers : int
        Its worker processes.
    """

    def __init__(self, workers: int) -> None:
        import multiprocessing as mp

        super().__init__(
            max_workers=workers,
            mp_context=mp.get_context("spawn"),
            initializer=_init_worker,
            initargs=(None, None, os.getpid()),
        )
        self.workers = workers

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        """Shut the pool down; a Ctrl-C meanwhile waits until it is done (then raises)."""
        with deferred():
            super().shutdown(wait=wait, cancel_futures=cancel_futures)


def process_pool(workers: int | None = None) -> SweepPool:
    """Return a process pool for :func:`run_sweep`'s ``executor``, to share across sweeps.

    Its ``workers`` processes (default all cores) are spawned, ignore Ctrl-C (the parent
    handles it), exit if the parent dies, and keep one design's runner at a time; use it as a
    context manager so it is shut down at the end.

    Parameters
    ----------
    workers : int, optional
        Worker processes, ``>= 1``.

    Returns
    -------
    SweepPool
    """
    return SweepPool(_check_backend("processes", workers, None))


def _stream(pool, data, store, queue, n_workers, inflight):
    """Yield ``(k, (chunk, table))`` as chunks of ``queue`` finish on ``pool``.

    At most two chunks per worker are in flight (``inflight``, the caller's, maps each future
    to its chunk so the caller can cancel what is left); ``queue`` is consumed.
    """
    from concurrent.futures import FIRST_COMPLETED, wait

    while queue or inflight:
        while queue and len(inflight) < 2 * n_workers:
            k = queue.pop(0)
            # a worker started here never sees Ctrl-C, even importing; the pool is never left
            # half-way through a submit
            with sigint_blocked(), deferred():
                fut = pool.submit(run_chunk, data[0], k, *store.chunk_range(k), data[1])
            inflight[fut] = k
        ready, _ = wait(inflight, return_when=FIRST_COMPLETED)
        for fut in ready:
            k = inflight.pop(fut)
            yield k, fut.result()


def _execute_shared(executor, data, store, todo, n_workers):
    """:func:`_execute_processes` on a pool the caller owns (no restart: it is theirs)."""
    from concurrent.futures import wait
    from concurrent.futures.process import BrokenProcessPool

    inflight: dict = {}
    try:
        for _, result in _stream(executor, data, store, list(todo), n_workers, inflight):
            yield result
    except BrokenProcessPool:
        msg = "a worker process died; the finished chunks are saved, rerun to resume"
        raise ExecutionError(msg) from None
    except KeyboardInterrupt:
        stop_workers(executor)  # Ctrl-C: what is in flight would be dropped, do not wait for it
        raise
    except GeneratorExit:
        if interrupting():  # Ctrl-C while the caller wrote a chunk
            stop_workers(executor)
        raise
    finally:
        # leave the pool idle for the next sweep: drop what has not started, wait for the rest
        for fut in inflight:
            fut.cancel()
        wait(inflight)


def _execute_processes(data, store, todo, n_workers):
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool

    pending = list(todo)
    restarts = 0
    ctx = mp.get_context("spawn")
    while pending:
        pool = ProcessPoolExecutor(
            max_workers=n_workers, mp_context=ctx, initializer=_init_worker,
            initargs=(*data, os.getpid()),
        )  # fmt: skip
        try:
            for k, result in _stream(pool, data, store, list(pending), n_workers, {}):
                pending.remove(k)
                yield result
        except (KeyboardInterrupt, GeneratorExit):
            # Ctrl-C, or the caller stopped: the chunks in flight would be dropped, so the
            # workers stop at once instead of finishing them (they write nothing)
            stop_workers(pool)
            raise
        except BrokenProcessPool:
            # a worker died (killed, out of memory): start a new pool for what is left
            restarts += 1
            if restarts > 3:
                msg = (
                    "worker processes keep dying; the finished chunks are saved, rerun the "
                    "same command to resume"
                )
                raise ExecutionError(msg) from None
        finally:
            with deferred():  # a Ctrl-C now waits: a pool half shut down outlives the process
                pool.shutdown(wait=True, cancel_futures=True)


def _execute_dask(data, store, todo, n_workers, scheduler):
    distributed = require("distributed", extra="dask", feature="the dask backend")
    Client, LocalCluster, as_completed = (
        distributed.Client,
        distributed.LocalCluster,
        distributed.as_completed,
    )
    cluster = None
    try:
        if scheduler is None:
            cluster = LocalCluster(
                n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None
            )
            client = Client(cluster)
        else:
            client = Client(scheduler, timeout=DASK_CONNECT_TIMEOUT)
    except Exception as exc:  # noqa: BLE001 - refused, timed out, or not a Dask scheduler
        if cluster is not None:
            cluster.close()
        msg = f"cannot connect to the Dask scheduler {scheduler or '(local)'}: {exc}"
        raise InvalidParameterError(msg) from None
    try:
        client.run(_worker_runner, *data)  # warm every current worker once
        slots = max(1, sum(client.nthreads().values()))
        queue = list(todo)
        ac = as_completed()
        for _ in range(min(len(queue), 2 * slots)):
            k = queue.pop(0)
            ac.add(client.submit(run_chunk, data[0], k, *store.chunk_range(k), data[1], pure=False))
        for fut in ac:
            chunk, table = fut.result()
            fut.release()
            if queue:
                k = queue.pop(0)
                ac.add(
                    client.submit(run_chunk, data[0], k, *store.chunk_range(k), data[1], pure=False)
                )
            yield chunk, table
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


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
