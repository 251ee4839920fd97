"""Benchmark: milliseconds per pattern of the Strauss and Matérn samplers on the paper's window.

Prints one JSON object. On [10, 90]² it times, after a warm-up call per model (numba compile
and cache load excluded), ``--reps`` patterns each of

- Strauss(n = 100, d = 7, γ = 0) at the default proposal budget (reported), the hard core;
- Strauss(n = 100, d = 7, γ = 0.5) at its default budget;
- Matérn cluster with κ = 6 expected parents in the window (the paper's convention), r0 = 10,
  μ = 10,

and reports the median and 90th percentile, plus the residual close pairs of the Strauss
patterns (residual ones for the hard core, and how many of its patterns reached it).

For the hard core, three references are timed in the same run, interleaved with it pattern by
pattern (this machine is shared, so only same-run comparisons mean anything):

- ``previous``: the kernel this one replaced (scan-based start, a raster of per-cell cover
  counts with a floating-point own-cover test, the rare moves as a call), kept below for
  rectangles and n <= BRUTE_MAX. It must return the very same patterns (``identical``); it is
  timed without the Python front end, which favours it slightly;
- ``draws_only``: the three xoshiro draws per proposal and the index/spot arithmetic, nothing
  else: the floor any kernel consuming the same stream pays;
- ``start_only``: the same patterns with no proposal (start and repair only).

Speedup and ``chain_ns_per_proposal_min`` ((pattern − start) / proposals, next to the draws'
share) come from the fastest runs: on shared cores, medians measure the scheduler as much as
the code.

Usage: python benchmarks/bench_processes.py [--reps 50] [--seed 2024]
"""

from __future__ import annotations

import argparse
import json
import platform
import time
import warnings

import numpy as np
from numba import njit

import oopgis as og
from oopgis._kernels.strauss import _scan, _seed_state, _unif
from oopgis.errors import HardCoreWarning
from oopgis.experiment import trial_rng


# -- the previous hard-core kernel (for rectangles, n <= BRUTE_MAX), the reference ---------------
@njit(cache=True)
def _previous_cover(cov, px, py, d2, gx0, gy0, c, gx, gy, delta):
    r = np.sqrt(d2)
    i0 = max(int((px - r - gx0) / c), 0)
    i1 = min(int((px + r - gx0) / c), gx - 1)
    j0 = max(int((py - r - gy0) / c), 0)
    j1 = min(int((py + r - gy0) / c), gy - 1)
    for j in range(j0, j1 + 1):
        ya = gy0 + j * c - py
        yb = ya + c
        dy2 = max(ya * ya, yb * yb)
        for i in range(i0, i1 + 1):
            xa = gx0 + i * c - px
            xb = xa + c
            if max(xa * xa, xb * xb) + dy2 < d2:  # the farthest corner is inside
                cov[j * gx + i] += delta


@njit(cache=True)
def _previous_move(xs, ys, cov, i, vx, vy, d2, x0, y0, c, gx, gy):
    n = len(xs)
    dx = xs[i] - vx
    dy = ys[i] - vy
    if _scan(xs, ys, n, vx, vy, d2) - ((dx * dx + dy * dy) < d2) != 0:
        return -1
    t_old = _scan(xs, ys, n, xs[i], ys[i], d2) - 1
    _previous_cover(cov, xs[i], ys[i], d2, x0, y0, c, gx, gy, -1)
    _previous_cover(cov, vx, vy, d2, x0, y0, c, gx, gy, 1)
    xs[i] = vx
    ys[i] = vy
    return t_old


@njit(cache=True)
def _previous_pattern(n, d, n_prop, seed, x0, y0, sx, sy, thin):  # noqa: C901
    st = _seed_state(seed)
    d2 = d * d
    xs = np.empty(n)
    ys = np.empty(n)
    for i in range(n):
        px = py = 0.0
        for _ in range(20):
            px = x0 + sx * _unif(st)
            py = y0 + sy * _unif(st)
            if _scan(xs, ys, i, px, py, d2) == 0:
                break
        xs[i] = px
        ys[i] = py
    budget = 20 * n
    failed = 0
    for i in range(n):
        if _scan(xs, ys, n, xs[i], ys[i], d2) == 1:
            continue
        moved = False
        while budget > 0:
            budget -= 1
            vx = x0 + sx * _unif(st)
            vy = y0 + sy * _unif(st)
            dx = xs[i] - vx
            dy = ys[i] - vy
            if _scan(xs, ys, n, vx, vy, d2) - ((dx * dx + dy * dy) < d2) == 0:
                xs[i] = vx
                ys[i] = vy
                moved = True
                break
        failed += not moved
    s = 0
    for i in range(n):
        s += _scan(xs, ys, n, xs[i], ys[i], d2) - 1
    s //= 2
    c = max(d / 4.0, sx / 512.0, sy / 512.0)
    gx = int(sx / c) + 1
    gy = int(sy / c) + 1
    inv_c = 1.0 / c
    cov = np.zeros(gx * gy, np.int32)
    for q in range(n):
        _previous_cover(cov, xs[q], ys[q], d2, x0, y0, c, gx, gy, 1)
    trace = np.empty(n_prop // thin + 2, np.int64)
    trace[0] = s
    nt, since, accepted = 1, 0, 0
    for _ in range(n_prop):
        i = min(int(_unif(st) * n), n - 1)
        vx = x0 + sx * _unif(st)
        vy = y0 + sy * _unif(st)
        ci = min(int((vx - x0) * inv_c), gx - 1)
        cj = min(int((vy - y0) * inv_c), gy - 1)
        k = cov[cj * gx + ci]
        if k > 0:  # does the moving point itself cover this cell?
            xa = x0 + ci * c - xs[i]
            xb = xa + c
            ya = y0 + cj * c - ys[i]
            yb = ya + c
            if max(xa * xa, xb * xb) + max(ya * ya, yb * yb) < d2:
                k -= 1
        if k == 0:
            moved = _previous_move(xs, ys, cov, i, vx, vy, d2, x0, y0, c, gx, gy)
            if moved >= 0:
                s -= moved
                accepted += 1
        since += 1
        if since == thin:
            since = 0
            trace[nt] = s
            nt += 1
    if since > 0:
        trace[nt] = s
        nt += 1
    out = np.empty((n, 2))
    out[:, 0] = xs
    out[:, 1] = ys
    return out, s, accepted, failed, trace[:nt]


@njit(cache=True)
def _draws_only(seed, n, n_prop, x0, y0, sx, sy):
    """The chain's draws alone: point index and spot, summed so that nothing is elided."""
    st = _seed_state(seed)
    acc = 0.0
    for _ in range(n_prop):
        i = min(int(_unif(st) * n), n - 1)
        acc += i + (x0 + sx * _unif(st)) + (y0 + sy * _unif(st))
    return acc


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
        "min_ms": 1e3 * float(np.min(secs)),  # the least disturbed run, when the cores are shared
    }


def _hard_core_references(proc, window, reps, seed, key):
    """Interleave the hard core with its references, pattern by pattern (see the docstring)."""
    xmin, ymin, xmax, ymax = window.bounds
    sx, sy = xmax - xmin, ymax - ymin
    n, d, n_prop = proc.n, proc.d, proc.default_proposals(window)
    start = og.Strauss(n, d, 0.0, proposals=0)
    args = (n, d, n_prop, 0, xmin, ymin, sx, sy, n)
    _previous_pattern(*args)  # compile / load, not timed
    _draws_only(0, n, 10, xmin, ymin, sx, sy)
    secs = {"pattern": [], "previous": [], "draws_only": [], "start_only": []}
    identical = 0
    for i in range(reps):
        chain_seed = int(trial_rng(seed, key, i).integers(0, 2**63 - 1))  # what sample draws
        t0 = time.perf_counter()
        pat = proc.sample(window, trial_rng(seed, key, i))
        t1 = time.perf_counter()
        ref = _previous_pattern(n, d, n_prop, chain_seed, xmin, ymin, sx, sy, n)
        t2 = time.perf_counter()
        _draws_only(chain_seed, n, n_prop, xmin, ymin, sx, sy)
        with warnings.catch_warnings():  # no proposal: the hard core is not reached
            warnings.simplefilter("ignore", HardCoreWarning)
            t3 = time.perf_counter()
            start.sample(window, trial_rng(seed, key, i))
            t4 = time.perf_counter()
        for k, v in zip(secs, (t1 - t0, t2 - t1, t3 - t2, t4 - t3), strict=True):
            secs[k].append(v)
        identical += bool(
            np.array_equal(pat, ref[0])
            and pat.info["close_pairs"] == ref[1]
            and pat.info["accepted"] == ref[2]
            and np.array_equal(pat.info["trace"], ref[4])
        )
    med = {k: float(np.median(v)) for k, v in secs.items()}
    low = {k: float(np.min(v)) for k, v in secs.items()}
    return {
        "previous_kernel_median_ms": 1e3 * med["previous"],
        "previous_kernel_min_ms": 1e3 * low["previous"],
        "speedup_vs_previous": low["previous"] / low["pattern"],  # fastest runs: see above
        "previous_identical": f"{identical}/{reps}",
        "draws_only_median_ms": 1e3 * med["draws_only"],
        "draws_only_min_ms": 1e3 * low["draws_only"],
        "start_only_median_ms": 1e3 * med["start_only"],
        "start_only_min_ms": 1e3 * low["start_only"],
        "chain_ns_per_proposal_min": 1e9 * (low["pattern"] - low["start_only"]) / n_prop,
        "draws_ns_per_proposal_min": 1e9 * low["draws_only"] / n_prop,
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
                    row.update(_hard_core_references(proc, window, args.reps, args.seed, key))
            else:
                n = np.array([len(p) for p in pats])
                row["points_mean"] = float(n.mean())
                row["points_expected"] = proc.parents * proc.mu
            out["results"].append(row)
    out["hard_core_warnings"] = sum(issubclass(w.category, HardCoreWarning) for w in caught)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
