"""Benchmark: milliseconds per RD realization on the paper's lattice, vs the reference RD.

Prints one JSON object. For n = 10, 50, 100 obstacles (half true, one uniform pattern with n/2
chosen as true), it times ``incidence + reset_disambiguation`` on pre-sampled fields ("excluding
sampling") and ``sample_field + incidence + reset_disambiguation`` ("including sampling"), and
the pure-Python reference RD of ``oopgis.testing`` (networkx Dijkstra, brute-force
incidence) on a few of the same fields, in the same run, to report the speed ratio.

Usage: python benchmarks/bench_rd.py [--reps 300] [--ref-reps 3]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

import oopgis as og
from oopgis.experiment import trial_rng
from oopgis.testing import reference_rd


def _fields(sc, n, reps, seed):
    comp = og.Composition.mixed_single(og.Uniform(n), n_true=n // 2)
    return [
        og.sample_field(sc.window, comp, trial_rng(seed, n, i), radius=sc.radius, cost=sc.cost)
        for i in range(reps)
    ]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=300)
    ap.add_argument("--ref-reps", type=int, default=3)
    ap.add_argument("--seed", type=int, default=2024)
    args = ap.parse_args()

    sc = og.paper_scenario()
    net = sc.network
    # warm up: compile/load kernels once (not timed)
    warm = _fields(sc, 10, 1, 0)[0]
    og.reset_disambiguation(net, warm, sc.source, sc.target)
    out = {
        "benchmark": "rd_realization_ms",
        "lattice": "101x101 8-adjacency",
        "python": platform.python_version(),
        "machine": platform.machine(),
        "reps": args.reps,
        "ref_reps": args.ref_reps,
        "results": [],
    }
    for n in (10, 50, 100):
        comp = og.Composition.mixed_single(og.Uniform(n), n_true=n // 2)
        fields = _fields(sc, n, args.reps, args.seed)
        excl = []
        for f in fields:
            t0 = time.perf_counter()
            og.reset_disambiguation(net, f, sc.source, sc.target)
            excl.append(time.perf_counter() - t0)
        incl = []
        for i in range(args.reps):
            t0 = time.perf_counter()
            f = og.sample_field(sc.window, comp, trial_rng(args.seed + 1, n, i))
            og.reset_disambiguation(net, f, sc.source, sc.target)
            incl.append(time.perf_counter() - t0)
        ref, fast_same, agree = [], [], 0
        edges = net.edges.tolist()
        for f in fields[: args.ref_reps]:
            t0 = time.perf_counter()
            r = reference_rd(
                net.xy, edges, f.centers, f.radius, f.truth, f.p, f.cost, sc.source, sc.target
            )
            ref.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            tr = og.reset_disambiguation(net, f, sc.source, sc.target)
            fast_same.append(time.perf_counter() - t0)
            agree += int(abs(r["cost"] - tr.cost) <= 1e-9 * max(1.0, tr.cost))
        med_ref = float(np.median(ref))
        med_fast = float(np.median(fast_same))
        out["results"].append(
            {
                "n": n,
                "n_true": n // 2,
                "median_ms_excluding_sampling": 1e3 * float(np.median(excl)),
                "median_ms_including_sampling": 1e3 * float(np.median(incl)),
                "p90_ms_excluding_sampling": 1e3 * float(np.quantile(excl, 0.9)),
                "reference_median_ms": 1e3 * med_ref,
                "speedup_vs_reference": med_ref / med_fast,
                "reference_cost_agreement": f"{agree}/{len(ref)}",
            }
        )
    out["call_history"] = _call_history(args.reps)
    print(json.dumps(out, indent=2))


_HISTORY = """
import json, sys, time
import numpy as np
import oopgis as og
from oopgis.experiment import trial_rng
sc = og.paper_scenario()
def fields(n, reps, seed):
    comp = og.Composition.mixed_single(og.Uniform(n), n_true=n // 2)
    return [og.sample_field(sc.window, comp, trial_rng(seed, n, i)) for i in range(reps)]
og.reset_disambiguation(sc.network, fields(int(sys.argv[1]), 1, 0)[0], sc.source, sc.target)
times = []
for f in fields(100, int(sys.argv[2]), 5):
    t0 = time.perf_counter()
    og.reset_disambiguation(sc.network, f, sc.source, sc.target)
    times.append(time.perf_counter() - t0)
print(json.dumps(1e3 * float(np.median(times))))
"""


def _call_history(reps: int) -> dict:
    """Steady-state n = 100 time in fresh processes whose first call had 10 or 100 disks.

    The speed once depended on the first call's size (per-call allocations of network-sized
    arrays met glibc's moving mmap threshold); the two must agree.
    """
    import subprocess
    import sys

    out = {}
    for first in (10, 100):
        res = subprocess.run(
            [sys.executable, "-c", _HISTORY, str(first), str(reps)],
            capture_output=True,
            text=True,
            check=True,
        )
        out[f"median_ms_n100_after_first_call_n{first}"] = json.loads(res.stdout.strip())
    a, b = out.values()
    out["ratio"] = max(a, b) / min(a, b)
    return out


if __name__ == "__main__":
    main()
