"""Sweep backends: chunks of trials run serially, on a local process pool or on Dask."""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor

from .._execution import Execution
from .._interrupt import deferred, interrupting, sigint_blocked, stop_workers
from .._optional import require, require_installed
from ..errors import ExecutionError, InvalidParameterError
from .runner import _init_worker, _worker_runner, run_chunk

__all__ = [
    "BACKENDS",
    "DASK_CONNECT_TIMEOUT",
    "Execution",
    "SCHEDULER_PROBE_TIMEOUT",
    "SweepPool",
    "parse_scheduler",
    "process_pool",
]

BACKENDS = ("serial", "processes", "dask")
#: Seconds to wait for a Dask scheduler given by address.
DASK_CONNECT_TIMEOUT = 30

#: Seconds to reach a scheduler's port before a sweep starts (no directory is made otherwise).
SCHEDULER_PROBE_TIMEOUT = 3.0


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

        # a Ctrl-C inside the constructor would leave a lock half made (its finaliser fails
        # at exit with a traceback): it waits until the pool exists
        with deferred():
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
    """Return a process pool to share across sweeps (:func:`~.sweep.run_sweep`'s ``executor``).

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
        with deferred():  # not half made by a Ctrl-C (see SweepPool)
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
