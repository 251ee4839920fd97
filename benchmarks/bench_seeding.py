"""Benchmark: microseconds per trial Generator, ``trial_rng`` against numpy's own seeding.

Prints one JSON object. Every sweep trial gets ``trial_rng(seed, cell, rep)``: numpy's
``default_rng(SeedSequence(seed, spawn_key=(cell, rep)))`` draw for draw, its state words
computed compiled (:class:`oopgis.experiment.trials.TrialSeed`). The reference,
``numpy.random.default_rng(numpy.random.SeedSequence(...))``, is timed in the same run,
interleaved round by round over the same keys (this machine is shared, so only same-run
comparisons mean anything). ``identical`` checks the first draws of every key against the
reference. Minimum over rounds of the per-call mean: on shared cores medians measure the
scheduler as much as the code.

Usage: python benchmarks/bench_seeding.py [--keys 20000] [--rounds 7]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from oopgis.experiment import trial_rng


def _numpy(seed: int, *key: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=key))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keys", type=int, default=20_000, help="(cell, rep) keys per round")
    ap.add_argument("--rounds", type=int, default=7, help="interleaved rounds")
    ap.add_argument("--seed", type=int, default=20250104, help="root seed (a design's)")
    args = ap.parse_args()
    keys = [(c, r) for c in range(args.keys // 100 + 1) for r in range(100)][: args.keys]
    seed = args.seed
    identical = all(
        np.array_equal(trial_rng(seed, *k).random(3), _numpy(seed, *k).random(3))
        for k in keys[:: max(1, len(keys) // 2000)]
    )
    times: dict[str, list[float]] = {"trial_rng": [], "numpy": []}
    for rnd in range(args.rounds):
        order = ("trial_rng", "numpy") if rnd % 2 == 0 else ("numpy", "trial_rng")
        for name in order:
            f = trial_rng if name == "trial_rng" else _numpy
            t0 = time.perf_counter()
            for k in keys:
                f(seed, *k)
            times[name].append((time.perf_counter() - t0) / len(keys) * 1e6)
    best = {k: min(v) for k, v in times.items()}
    print(json.dumps({
        "benchmark": "trial_generator_us",
        "python": platform.python_version(),
        "machine": platform.machine(),
        "numpy": np.__version__,
        "keys": len(keys),
        "rounds": args.rounds,
        "trial_rng_us": round(best["trial_rng"], 2),
        "numpy_us": round(best["numpy"], 2),
        "speedup_vs_numpy": round(best["numpy"] / best["trial_rng"], 2),
        "identical": identical,
    }, indent=2))  # fmt: skip


if __name__ == "__main__":
    main()
