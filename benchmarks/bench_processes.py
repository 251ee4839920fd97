"""Benchmark: milliseconds per pattern of the Strauss and Matérn samplers on the paper's window.

Prints one JSON object. On [10, 90]² it times, after a warm-up call per model (numba compile
and cache load excluded), ``--reps`` patterns each of

- Strauss(n = 100, d = 7, γ = 0) at the default proposal budget (reported), the hard core;
- Strauss(n = 100, d = 7, γ = 0.5) at its default budget;
- Matérn cluster with κ = 6 expected parents in the window (the paper's convention), r0 = 10,
  μ = 10,

and reports the median and 90th percentile, plus the residual close pairs of the Strauss
patterns (residual ones for the hard core, and how many of its patterns reached it).

Usage: python benchmarks/bench_processes.py [--reps 50] [--seed 2024]
"""

from __future__ import annotations

import argparse
import json
import platform
import time
import warnings

import numpy as np

import oopgis as og
from oopgis.errors import HardCoreWarning
from oopgis.experiment import trial_rng


def _time(proc, window, reps, seed, key):
    """Per-pattern seconds and the patterns, each drawn from its own trial generator."""
    secs, pats = [], []
    for i in range(reps):
        rng = trial_rng(seed, key, i)
        t0 = time.perf_counter()
        pats.append(proc.sample(window, rng))
        secs.append(time.perf_counter() - t0)
    return np.array(secs), pats


def _ms(secs):
    return {
        "median_ms": 1e3 * float(np.median(secs)),
        "p90_ms": 1e3 * float(np.quantile(secs, 0.9)),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=50)
    ap.add_argument("--seed", type=int, default=2024)
    args = ap.parse_args()

    window = og.Window.rectangle(10, 10, 90, 90)
    models = [
        ("strauss_hard_core", og.Strauss(100, 7.0, 0.0)),
        ("strauss_gamma_0.5", og.Strauss(100, 7.0, 0.5)),
        ("matern", og.MaternCluster(r0=10.0, mu=10.0, parents=6)),
    ]
    out = {
        "benchmark": "point_process_pattern_ms",
        "window": "[10,90]^2",
        "python": platform.python_version(),
        "machine": platform.machine(),
        "reps": args.reps,
        "results": [],
    }
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", HardCoreWarning)
        for key, (name, proc) in enumerate(models):
            proc.sample(window, np.random.default_rng(0))  # warm up: compile/load (not timed)
            secs, pats = _time(proc, window, args.reps, args.seed, key)
            row = {"model": name, "params": proc.params(), **_ms(secs)}
            if isinstance(proc, og.Strauss):
                left = np.array([p.info["close_pairs"] for p in pats])
                row["proposals"] = proc.default_proposals(window)
                row["close_pairs_mean"] = float(left.mean())
                row["close_pairs_max"] = int(left.max())
                row["acceptance_mean"] = float(np.mean([p.info["acceptance"] for p in pats]))
                if proc.gamma == 0:
                    row["hard_core_reached"] = f"{int((left == 0).sum())}/{len(left)}"
            else:
                n = np.array([len(p) for p in pats])
                row["points_mean"] = float(n.mean())
                row["points_expected"] = proc.parents * proc.mu
            out["results"].append(row)
    out["hard_core_warnings"] = sum(issubclass(w.category, HardCoreWarning) for w in caught)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
