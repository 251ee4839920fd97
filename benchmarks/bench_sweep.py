"""Sweep throughput: trials per second per worker on the paper's Strauss mixed cell, 2 vs 1 workers.

Prints one JSON object. The cell is Strauss(n = 100, d = 7, gamma = 0) with 50 of the 100 points
true (the paper's mixed case) on the default lattice; each measurement is a fresh sweep
(``oopgis.experiment.run_sweep``, processes backend, worker start-up included) into a temporary
directory. ``--dask`` adds the Dask backend the way a cluster runs it: a ``LocalCluster`` of 1,
then 2, single-threaded worker processes is started and warmed first (one small sweep), and the
sweep is sent to its scheduler address, so the figure is the cluster's steady throughput, not
its start-up (reported apart). ``--full DESIGN.toml --out DIR`` instead runs (or resumes) a
whole design and reports its wall time, rows and peak RSS (the largest of this process and any
worker).

Usage::

    python benchmarks/bench_sweep.py [--trials 2000] [--dask]
    python benchmarks/bench_sweep.py --full data/designs/strauss-false.toml --out /tmp/sf
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import resource
import sys
import tempfile
import time

from oopgis.experiment import Design, Execution, load_design, run_sweep


def _cell_design(trials: int) -> Design:
    return Design(
        name="bench-strauss-mixed-cell",
        pattern="strauss",
        composition="mixed",
        grid={"d": [7.0], "gamma": [0.0]},
        parameters={"n": 100, "true_share": 0.5},
        replications=trials,
        seed=12345,
    )


def _peak_rss_mb() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, kids) / 1024.0  # Linux reports KiB


def _timed(design: Design, workers: int, chunk: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        run_sweep(
            design,
            os.path.join(tmp, "out"),
            execution=Execution(backend="processes", workers=workers),
            chunk_size=chunk,
        )
        return time.perf_counter() - t0


def bench(trials: int) -> dict:
    design = _cell_design(trials)
    chunk = max(10, trials // 16)
    t1 = _timed(design, 1, chunk)
    t2 = _timed(design, 2, chunk)
    return {
        "cell": "strauss n=100 d=7 gamma=0, 50 true (single pattern)",
        "trials": trials,
        "chunk_size": chunk,
        "seconds_1_worker": round(t1, 3),
        "seconds_2_workers": round(t2, 3),
        "trials_per_second_1_worker": round(trials / t1, 1),
        "trials_per_second_per_worker_2_workers": round(trials / t2 / 2, 1),
        "speedup_2_over_1": round(t1 / t2, 3),
        "cpus": os.cpu_count(),
    }


def _dask_timed(design: Design, workers: int, chunk: int) -> tuple[float, float]:
    """Seconds of a sweep sent to a warm local cluster of ``workers``, and its start-up."""
    from distributed import Client, LocalCluster

    t0 = time.perf_counter()
    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
    )
    try:
        with Client(cluster), tempfile.TemporaryDirectory() as tmp:
            warm = dataclasses.replace(design, replications=2 * workers)
            run_sweep(
                warm,
                os.path.join(tmp, "warm"),
                execution=Execution(backend="dask", scheduler=cluster.scheduler_address),
                chunk_size=1,
            )
            start = time.perf_counter() - t0
            t1 = time.perf_counter()
            run_sweep(
                design,
                os.path.join(tmp, "out"),
                execution=Execution(backend="dask", scheduler=cluster.scheduler_address),
                chunk_size=chunk,
            )
            return time.perf_counter() - t1, start
    finally:
        cluster.close()


def bench_dask(trials: int) -> dict:
    design = _cell_design(trials)
    chunk = max(10, trials // 32)
    t1, s1 = _dask_timed(design, 1, chunk)
    t2, s2 = _dask_timed(design, 2, chunk)
    return {
        "trials": trials,
        "chunk_size": chunk,
        "seconds_1_worker": round(t1, 3),
        "seconds_2_workers": round(t2, 3),
        "startup_seconds_1_worker": round(s1, 3),
        "startup_seconds_2_workers": round(s2, 3),
        "speedup_2_over_1": round(t1 / t2, 3),
    }


def full(path: str, out: str, workers: int | None) -> dict:
    design = load_design(path)
    t0 = time.perf_counter()
    res = run_sweep(design, out, execution=Execution(backend="processes", workers=workers))
    wall = time.perf_counter() - t0
    return {
        "design": design.name,
        "trials": design.n_trials,
        "rows": res.summary["rows"],
        "computed": res.computed_trials,
        "wall_seconds": round(wall, 1),
        "trials_per_second": round(res.computed_trials / wall, 1),
        "peak_rss_mb": round(_peak_rss_mb(), 1),
        "workers": workers or os.cpu_count(),
        "cost_mean": res.summary["cost"]["mean"],
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=2000, help="trials per measurement")
    ap.add_argument("--full", metavar="DESIGN", help="run a whole design instead")
    ap.add_argument("--out", help="output directory of --full")
    ap.add_argument("--workers", type=int, help="workers of --full (default: all cores)")
    ap.add_argument("--dask", action="store_true", help="also measure the Dask backend")
    args = ap.parse_args(argv)
    if args.full:
        if not args.out:
            ap.error("--full needs --out")
        print(json.dumps(full(args.full, args.out, args.workers)))
    else:
        out = bench(args.trials)
        if args.dask:
            out["dask"] = bench_dask(args.trials)
        print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
