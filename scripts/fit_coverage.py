"""Coverage of the parametric-bootstrap intervals of ``oopgis.processes.fit`` (issue acceptance).

Simulates patterns with oopgis's own samplers in the paper's window [10, 90]², fits them
(``fit_strauss`` with r profiled on the default grid, ``fit_cluster`` by minimum contrast),
bootstraps every fit and counts how often the interval of each parameter covers the truth. The
interval construction the library uses (``oopgis.processes.fit.INTERVALS``) is reported beside
the others of ``bootstrap_interval``, computed from the same replicates, so the table says why
it was chosen. Prints and writes one JSON object.

Run: ``.venv/bin/python scripts/fit_coverage.py --sims 200 --boot 99 --out
results/fit-coverage.json`` (about 20 CPU-minutes; ``--workers 2`` halves the wall time).
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import multiprocessing
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from oopgis.processes import MaternCluster, Strauss
from oopgis.processes import fit as F
from oopgis.window import Window

WINDOW = Window.rectangle(10, 10, 90, 90)

#: name -> (kind, process, true values of the parameters checked)
SETTINGS: dict[str, tuple[str, Any, dict[str, float]]] = {
    "strauss(100, 7, 0)": ("strauss", Strauss(100, 7.0, 0.0), {"r": 7.0, "gamma": 0.0}),
    "strauss(100, 7, 0.5)": ("strauss", Strauss(100, 7.0, 0.5), {"r": 7.0, "gamma": 0.5}),
    "matern(kappa 6, r0 5, mu 100/6)": (
        "matern",
        MaternCluster(r0=5.0, mu=100 / 6, parents=6),
        {"kappa": 6.0, "r0": 5.0, "mu": 100 / 6},
    ),
    "matern(kappa 10, r0 10, mu 10)": (
        "matern",
        MaternCluster(r0=10.0, mu=10.0, parents=10),
        {"kappa": 10.0, "r0": 10.0, "mu": 10.0},
    ),
}

#: parameter -> (column of the bootstrap table, key of fit.INTERVALS)
_COLUMNS = {
    "r": ("r", "strauss_r"),
    "gamma": ("gamma", "strauss_gamma"),
    "kappa": ("kappa", "cluster_kappa"),
    "r0": ("scale", "cluster_scale"),
    "mu": ("mu", "cluster_mu"),
}


def _estimates(kind: str, xy: np.ndarray, boot: int, rng: np.random.Generator) -> tuple[
    dict[str, float], dict[str, tuple[float, float] | None], Any
]:  # fmt: skip
    """Fit one pattern; return the estimates, the library's intervals and the replicates."""
    if kind == "strauss":
        prof = F.fit_strauss(xy, WINDOW, nboot=boot, rng=rng)
        est = {"r": prof.fit.r, "gamma": prof.fit.gamma}
        return est, {"r": prof.r_ci, "gamma": prof.gamma_boot_ci}, prof.boot
    fit = F.fit_cluster(xy, WINDOW, model="matern", nboot=boot, rng=rng)
    est = {"kappa": fit.kappa, "r0": fit.scale, "mu": fit.mu}
    ci = {"kappa": fit.kappa_ci, "r0": fit.scale_ci, "mu": fit.mu_ci}
    return est, ci, fit.boot


def run_setting(
    name: str, *, sims: int, boot: int, seed: int, level: float = 0.95, log: Any = None
) -> dict[str, Any]:
    """Coverage of every construction for one setting.

    Parameters
    ----------
    name : str
        A key of :data:`SETTINGS`.
    sims, boot : int
        Simulated patterns, and bootstrap replicates per fit.
    seed : int
        Root seed (pattern ``i`` of setting ``k`` draws from ``SeedSequence(seed,
        spawn_key=(k, i))``).
    level : float
        Interval level.
    log : file, optional
        Where to print progress.

    Returns
    -------
    dict
    """
    kind, proc, truth = SETTINGS[name]
    k = list(SETTINGS).index(name)
    t0 = time.process_time()
    scale = WINDOW.area if kind == "matern" else 1.0  # kappa checked as parents in the window
    hits = {p: {m: 0 for m in F.INTERVAL_METHODS} for p in truth}
    mwidth: dict[str, dict[str, list[float]]] = {
        p: {m: [] for m in F.INTERVAL_METHODS} for p in truth
    }
    lib_hits = dict.fromkeys(truth, 0)
    widths: dict[str, list[float]] = {p: [] for p in truth}
    est_all: dict[str, list[float]] = {p: [] for p in truth}
    below = dict.fromkeys(truth, 0)
    above = dict.fromkeys(truth, 0)
    no_interval = 0
    used: dict[str, dict[str, int]] = {p: {} for p in truth}  # the library's constructions
    for i in range(sims):
        ss = np.random.SeedSequence(seed, spawn_key=(k, i))
        r_pat, r_boot = (np.random.default_rng(s) for s in ss.spawn(2))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # an unreachable hard core is counted, not shown
            xy = np.asarray(proc.sample(WINDOW, r_pat))
            est, ci, reps = _estimates(kind, xy, boot, r_boot)
        if reps is None or len(reps) < 2:
            no_interval += 1
        for p, true in truth.items():
            col, key = _COLUMNS[p]
            if p == "r" and est["gamma"] == 0.0:
                key = "strauss_r_hard_core"
            used[p][F.INTERVALS[key]] = used[p].get(F.INTERVALS[key], 0) + 1
            value = est[p] * (scale if p == "kappa" else 1.0)
            est_all[p].append(value)
            lib = ci[p]
            if lib is not None:
                lo, hi = (v * (scale if p == "kappa" else 1.0) for v in lib)
                ok = lo <= true <= hi
                lib_hits[p] += ok
                below[p] += hi < true
                above[p] += lo > true
                widths[p].append(hi - lo)
            if reps is None or len(reps) < 2:
                continue
            for m in F.INTERVAL_METHODS:
                try:
                    lo, hi = F.bootstrap_interval(est[p], reps[col], level=level, method=m)
                except F.InvalidParameterError:
                    continue
                f = scale if p == "kappa" else 1.0
                hits[p][m] += lo * f <= true <= hi * f
                mwidth[p][m].append((hi - lo) * f)
        if log is not None and (i + 1) % max(1, sims // 10) == 0:
            log.write(f"{name}: {i + 1}/{sims} ({time.process_time() - t0:.0f} s CPU)\n")
            log.flush()
    params = {}
    for p, true in truth.items():
        e = np.array(est_all[p])
        params[p] = {
            "true": true,
            "method": used[p],
            "coverage": lib_hits[p] / sims,
            "covered": lib_hits[p],
            "missed_below": below[p],
            "missed_above": above[p],
            "mc_se": math.sqrt(0.95 * 0.05 / sims),
            "median_width": float(np.median(widths[p])) if widths[p] else None,
            "coverage_by_method": {m: hits[p][m] / sims for m in F.INTERVAL_METHODS},
            "median_width_by_method": {
                m: float(np.median(mwidth[p][m])) if mwidth[p][m] else None
                for m in F.INTERVAL_METHODS
            },
            "estimate_median": float(np.median(e)),
            "estimate_mean": float(np.mean(e)),
            "median_log_ratio": (
                float(np.median(np.log(e / true))) if true > 0 and (e > 0).all() else None
            ),
        }
    return {
        "setting": name,
        "sims": sims,
        "boot": boot,
        "level": level,
        "no_interval": no_interval,
        "cpu_seconds": round(time.process_time() - t0, 1),
        "parameters": params,
    }


def _job(name: str, *, partial: Path | None = None, **kw: Any) -> dict[str, Any]:
    row = run_setting(name, log=sys.stderr, **kw)
    if partial is not None:  # each setting's row as soon as it is done (a long run)
        k = list(SETTINGS).index(name)
        (partial / f"setting-{k}.json").write_text(json.dumps(row, indent=1) + "\n")
    return row


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Run the coverage study; print (and write with ``--out``) its JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sims", type=int, default=200, help="patterns per setting (200)")
    ap.add_argument("--boot", type=int, default=99, help="bootstrap replicates per fit (99)")
    ap.add_argument("--seed", type=int, default=2027, help="root seed (2027)")
    ap.add_argument("--level", type=float, default=0.95, help="interval level (0.95)")
    ap.add_argument(
        "--settings", default=",".join(str(i) for i in range(len(SETTINGS))),
        help="indices of the settings to run, comma-separated (default: all)",
    )  # fmt: skip
    ap.add_argument(
        "--workers", type=int, default=1,
        help="processes, one setting each at a time (1; the results do not depend on it)",
    )  # fmt: skip
    ap.add_argument("--out", type=Path, help="write the JSON there too")
    args = ap.parse_args(argv)
    names = [list(SETTINGS)[int(i)] for i in args.settings.split(",")]
    t0 = time.perf_counter()
    partial = None
    if args.out is not None:
        partial = args.out.with_suffix(".parts")
        partial.mkdir(parents=True, exist_ok=True)
    job = functools.partial(_job, sims=args.sims, boot=args.boot, seed=args.seed,
                            level=args.level, partial=partial)  # fmt: skip
    if args.workers > 1:
        with multiprocessing.Pool(args.workers) as pool:
            rows = pool.map(job, names, chunksize=1)
    else:
        rows = [job(n) for n in names]
    out = {
        "what": "coverage of the parametric-bootstrap intervals of oopgis.processes.fit in the "
        "window [10, 90]^2; kappa is the expected number of parents in the window (the paper's "
        "kappa; spatstat's kappa times the area)",
        "intervals": dict(F.INTERVALS),
        "command": "scripts/fit_coverage.py "
        + " ".join(argv if argv is not None else sys.argv[1:]),
        "seed": args.seed,
        "wall_seconds": round(time.perf_counter() - t0, 1),
        "settings": rows,
    }
    text = json.dumps(out, indent=1)
    if args.out is not None:
        args.out.write_text(text + "\n")
        for f in sorted(partial.glob("setting-*.json")):
            f.unlink()
        partial.rmdir()
    print(text)
    return out


if __name__ == "__main__":
    main()
