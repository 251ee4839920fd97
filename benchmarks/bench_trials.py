"""Benchmark: microseconds per sweep trial, the lattice path against the general one.

Prints one JSON object. A sweep's worker runs each trial of a lattice design through
``TrialRunner``'s lattice path: the field drawn as ``sample_field`` draws it and RD's compiled
kernel called through ``oopgis.policies.LatticeRD``, without the field and traversal objects.
The reference is the general path of the same runner (``realize``: ``ObstacleField``,
``Traversal``, their checks), timed in the same run, interleaved round by round over the
same trials (this machine is shared, so only same-run comparisons mean anything); ``identical``
checks that both give the same rows. The trials are ``--blocks`` runs of ``--block`` trials
spread over the design's grid, so every kind of cell is in. Minimum over rounds of the
per-trial mean.

Usage: python benchmarks/bench_trials.py [--design strauss-mixed-ratios] [--rounds 5]
"""

from __future__ import annotations

import argparse
import json
import platform
import time
import warnings

import numpy as np

from oopgis.errors import HardCoreWarning
from oopgis.experiment import load_design
from oopgis.experiment.sweep import TrialRunner


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--design", default="strauss-mixed-ratios", help="a shipped design")
    ap.add_argument("--blocks", type=int, default=12, help="runs of trials over the grid")
    ap.add_argument("--block", type=int, default=200, help="trials per run")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds")
    args = ap.parse_args()
    warnings.simplefilter("ignore", HardCoreWarning)
    design = load_design(args.design)
    lattice, general = TrialRunner(design), TrialRunner(design)
    general._lattice_rd = None  # the general path: realize(), ObstacleField, Traversal
    lattice.warm()
    general.warm()
    total = design.n_cells * design.replications
    starts = [int(s) for s in np.linspace(0, total - args.block, args.blocks)]
    identical = all(
        lattice.run(s, s + 20)
        .drop_columns(["runtime"])
        .equals(general.run(s, s + 20).drop_columns(["runtime"]))
        for s in starts
    )
    n = len(starts) * args.block
    times: dict[str, list[float]] = {"lattice": [], "general": []}
    for rnd in range(args.rounds):
        order = ("lattice", "general") if rnd % 2 == 0 else ("general", "lattice")
        for name in order:
            runner = lattice if name == "lattice" else general
            t0 = time.perf_counter()
            for s in starts:
                runner.run(s, s + args.block)
            times[name].append((time.perf_counter() - t0) / n * 1e6)
    best = {k: min(v) for k, v in times.items()}
    print(json.dumps({
        "benchmark": "sweep_trial_us",
        "python": platform.python_version(),
        "machine": platform.machine(),
        "design": design.name,
        "trials": n,
        "rounds": args.rounds,
        "lattice_path_us": round(best["lattice"], 1),
        "general_path_us": round(best["general"], 1),
        "speedup_vs_general": round(best["general"] / best["lattice"], 3),
        "identical": identical,
    }, indent=2))  # fmt: skip


if __name__ == "__main__":
    main()
