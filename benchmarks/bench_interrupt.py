"""Benchmark: the cost of Ctrl-C's safe points (``deferred()`` sections) against a realization.

Prints one JSON object. Every realization, trial and replication runs inside
``oopgis._interrupt.deferred()`` so that Ctrl-C is taken between compiled calls, never inside
one. This times, in the same run and interleaved round by round: an empty ``with deferred():``
section, an empty function call (the floor of any Python-level wrapper), and one realization of
the paper's lattice scenario (a uniform pattern of 50 disks, 25 true: the quick start's job),
all with the CLI's SIGINT handling installed. ``share`` is the sections' time over a
realization's, for the sections a realization opens (``sections_per_realization``, counted).
Minimum over rounds of the per-call mean: on shared cores medians measure the scheduler.

Usage: python benchmarks/bench_interrupt.py [--calls 200000] [--reps 300] [--rounds 7]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

from oopgis import _interrupt
from oopgis.experiment import realize, trial_rng
from oopgis.experiment.compare import parse_placement
from oopgis.scenarios import paper_scenario


def _empty() -> None:
    return None


def _count_sections(scen, comp) -> int:
    """How many deferred() sections one realization enters (counted, not assumed)."""
    import oopgis.experiment.trials as trials

    entered = 0
    real = trials.deferred

    def counting():
        nonlocal entered
        entered += 1
        return real()

    trials.deferred = counting  # the realization's own module: its sections, and only them
    try:
        realize(scen, comp, trial_rng(1, 0, 0))
    finally:
        trials.deferred = real
    return entered


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=200_000, help="empty sections per round")
    ap.add_argument("--reps", type=int, default=300, help="realizations per round")
    ap.add_argument("--rounds", type=int, default=7, help="interleaved rounds")
    args = ap.parse_args()
    scen = paper_scenario()
    comp = parse_placement("uniform n_true=25 n_false=25", scen.window).composition
    realize(scen, comp, trial_rng(1, 0, 0))  # compile and warm
    sections = _count_sections(scen, comp)
    best = {"deferred": float("inf"), "call": float("inf"), "realization": float("inf")}
    with _interrupt.handling():
        for _ in range(args.rounds):
            t0 = time.perf_counter()
            for _ in range(args.calls):
                with _interrupt.deferred():
                    pass
            best["deferred"] = min(best["deferred"], (time.perf_counter() - t0) / args.calls)
            t0 = time.perf_counter()
            for _ in range(args.calls):
                _empty()
            best["call"] = min(best["call"], (time.perf_counter() - t0) / args.calls)
            t0 = time.perf_counter()
            for r in range(args.reps):
                realize(scen, comp, trial_rng(1, 0, r))
            best["realization"] = min(best["realization"], (time.perf_counter() - t0) / args.reps)
    out = {
        "benchmark": "interrupt",
        "deferred_ns": round(best["deferred"] * 1e9, 1),
        "empty_call_ns": round(best["call"] * 1e9, 1),
        "realization_us": round(best["realization"] * 1e6, 1),
        "sections_per_realization": sections,
        "share": round(sections * best["deferred"] / best["realization"], 6),
        "rounds": args.rounds,
        "machine": platform.machine(),
        "python": platform.python_version(),
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
