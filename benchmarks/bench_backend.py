"""Serial vs a 2-process pool by design size: where the pool starts to pay for its start-up.

Prints one JSON object. Each measurement is a fresh ``oopgis sweep`` command (a new
interpreter: imports, the pool's worker start-up and kernel loading all included, as a user
sees it) of one lattice cell — Strauss(n = 50, d = 7, γ = 0.1), 20 of the 50 points true,
and a heavier Strauss(n = 100, d = 7, γ = 0), 50 true — at increasing replication counts, on
``--backend serial`` and on ``--backend processes --workers 2``, into a temporary directory.
Compiled kernels come from the warm numba cache (one warm-up run first). The best of
``--rounds`` runs of each is kept (the machine may be shared). A third run without
``--backend`` checks the default: which backend it chose and how far its time is from the
faster of the two (it pays its own serial pilot, at most a second).

The work of a design is its serial trial time, ``trials × ms per trial`` (what the sweep's
pilot estimates before it chooses a backend). Least squares of wall time against work, per
backend, give the start-up (intercept) and the cost per second of work (slope); the threshold
is where the two lines cross: below it serial is faster.

Usage::

    python benchmarks/bench_backend.py [--rounds 3] [--sizes 100,300,1000,3000,6000]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from oopgis.experiment.estimate import POOL_MIN_WORK_SECONDS

_CELLS = {
    "strauss-n50-mixed": ("n = 50\nn_true = 20", "d = [7.0]\ngamma = [0.1]"),
    "strauss-n100-mixed": ("n = 100\nn_true = 50", "d = [7.0]\ngamma = [0.0]"),
}


def _design(folder: Path, cell: str, reps: int) -> Path:
    params, grid = _CELLS[cell]
    path = folder / f"{cell}-{reps}.toml"
    path.write_text(
        f'name = "{cell}-{reps}"\npattern = "strauss"\ncomposition = "mixed"\nmode = "single"\n'
        f"replications = {reps}\nseed = 7\n[grid]\n{grid}\n[parameters]\n{params}\n",
        encoding="utf-8",
    )
    return path


def _run(design: Path, out: Path, backend: str) -> tuple[float, dict]:
    argv = [sys.executable, "-m", "oopgis", "sweep", str(design), "--out", str(out),
            "--progress", "none", "--json"]  # fmt: skip
    if backend != "auto":  # auto: no --backend, the sweep chooses by the estimated work
        argv += ["--backend", backend]
    if backend == "processes":
        argv += ["--workers", "2"]
    t0 = time.perf_counter()
    done = subprocess.run(argv, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    return wall, json.loads(done.stdout.strip().splitlines()[-1])


def _fit(work: np.ndarray, wall: np.ndarray) -> tuple[float, float]:
    slope, intercept = np.polyfit(work, wall, 1)
    return float(intercept), float(slope)


def bench(sizes: list[int], rounds: int) -> dict:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for cell in _CELLS:
            warm = _design(folder, cell, 20)
            _run(warm, folder / f"{cell}-warm-serial", "serial")  # fills the kernel cache
            _run(warm, folder / f"{cell}-warm-pool", "processes")
            for reps in sizes:
                design = _design(folder, cell, reps)
                best: dict[str, float] = {}
                chosen = set()
                for r in range(rounds):
                    for backend in ("serial", "processes", "auto"):
                        out = folder / f"{cell}-{reps}-{backend}-{r}"
                        wall, res = _run(design, out, backend)
                        best[backend] = min(best.get(backend, np.inf), wall)
                        if backend == "serial":
                            best["computed"] = min(best.get("computed", np.inf), res["seconds"])
                        if backend == "auto":
                            chosen.add(res["backend"])
                print(cell, reps, best, file=sys.stderr, flush=True)
                rows.append({
                    "cell": cell,
                    "trials": reps,
                    "serial_compute_seconds": round(best["computed"], 3),
                    "ms_per_trial": round(1e3 * best["computed"] / reps, 3),
                    "serial_seconds": round(best["serial"], 3),
                    "processes_2_seconds": round(best["processes"], 3),
                    "pool_over_serial": round(best["processes"] / best["serial"], 3),
                    "default_seconds": round(best["auto"], 3),
                    "default_chose": sorted(chosen),
                    "default_over_best": round(best["auto"] / min(best["serial"],
                                                                   best["processes"]), 3),
                })  # fmt: skip
    work = np.array([r["serial_compute_seconds"] for r in rows])
    a_s, b_s = _fit(work, np.array([r["serial_seconds"] for r in rows]))
    a_p, b_p = _fit(work, np.array([r["processes_2_seconds"] for r in rows]))
    threshold = (a_p - a_s) / (b_s - b_p) if b_s > b_p else float("inf")
    return {
        "benchmark": "serial vs 2-process pool by design work",
        "cpus": os.cpu_count(),
        "load_average": [round(v, 2) for v in os.getloadavg()],
        "rounds": rounds,
        "rows": rows,
        "fit": {
            "serial_startup_seconds": round(a_s, 3),
            "serial_seconds_per_work_second": round(b_s, 3),
            "pool_startup_seconds": round(a_p, 3),
            "pool_seconds_per_work_second": round(b_p, 3),
        },
        "threshold_work_seconds": round(threshold, 2),
        "threshold_in_use_seconds": POOL_MIN_WORK_SECONDS,
        "smallest_work_where_pool_was_faster": min(
            (r["serial_compute_seconds"] for r in rows if r["pool_over_serial"] < 1.0),
            default=None,
        ),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3, help="runs of each measurement (best kept)")
    ap.add_argument("--sizes", default="100,300,1000,3000,6000", help="replication counts")
    args = ap.parse_args(argv)
    sizes = [int(v) for v in args.sizes.split(",")]
    print(json.dumps(bench(sizes, args.rounds)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
