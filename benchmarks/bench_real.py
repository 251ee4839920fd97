"""Benchmark: load time and RD time per realization on real data (Helsinki OSM, Mobile Bay).

Prints one JSON object. For each case it times the load (file to projected Network), then,
for ``--reps`` realizations of 100 obstacles (one uniform pattern, 50 of them true) in the
case's window, the RD traversal alone on pre-sampled fields ("rd", incidence included: the
"strtree" path for curved OSM edges, the compiled grid path for the straight raster edges) and
sampling + RD ("realization"). Also reported: the incidence time alone and the mean number of
shortest-path queries, to say where the time goes. Targets: load <= 10 s, RD <= 50 ms.

Usage: python benchmarks/bench_real.py [--reps 100] [--data DIR]  (default: the repository's data/)
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np

import oopgis as og
from oopgis.experiment import trial_rng
from oopgis.incidence import incidence
from oopgis.scenarios import WindowOptions, real_scenario
from oopgis.sources import RasterOptions, osm, raster, snap_point

#: The repository's data folder (``osm/``, ``rasters/``).
DATA = Path(__file__).resolve().parents[1] / "data"


def _case(name: str, load, ends, radius: float, cost: float, reps: int, seed: int) -> dict:
    t0 = time.perf_counter()
    net = load()
    load_s = time.perf_counter() - t0
    s = snap_point(net, ends[0], largest_only=True)
    t = snap_point(net, ends[1], largest_only=True)
    sc = real_scenario(net, s, t, radius=radius, cost=cost, window=WindowOptions(factor=0.8))
    comp = og.Composition.mixed_single(og.Uniform(100), n_true=50)
    method = "strtree" if not net.straight else "grid"
    # warm-up: compile kernels, build and cache the spatial indexes
    f0 = og.sample_field(sc.window, comp, trial_rng(seed, 0), radius=radius, cost=cost)
    og.reset_disambiguation(net, f0, sc.source, sc.target, incidence=incidence(net, f0))
    fields = [
        og.sample_field(sc.window, comp, trial_rng(seed, 1, i), radius=radius, cost=cost)
        for i in range(reps)
    ]
    t0 = time.perf_counter()
    incs = [incidence(net, f, method=method) for f in fields]
    inc_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    travs = [
        og.reset_disambiguation(net, f, sc.source, sc.target, incidence=incidence(net, f))
        for f in fields
    ]
    rd_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    for i in range(reps):
        f = og.sample_field(sc.window, comp, trial_rng(seed, 2, i), radius=radius, cost=cost)
        og.reset_disambiguation(net, f, sc.source, sc.target, incidence=incidence(net, f))
    real_s = time.perf_counter() - t0
    del incs
    return {
        "case": name,
        "nodes": net.n_nodes,
        "edges": net.n_edges,
        "crs": net.crs.to_string(),
        "curved_edges": not net.straight,
        "incidence_method": method,
        "load_s": round(load_s, 3),
        "snap_m": [round(s.distance, 1), round(t.distance, 1)],
        "obstacles": 100,
        "reps": reps,
        "incidence_ms": round(1e3 * inc_s / reps, 3),
        "rd_ms": round(1e3 * rd_s / reps, 3),
        "realization_ms": round(1e3 * real_s / reps, 3),
        "mean_queries": float(np.mean([tr.replans + 1 for tr in travs])),
        "mean_n_dis": float(np.mean([tr.n_disambiguations for tr in travs])),
        "reached": float(np.mean([tr.reached for tr in travs])),
        "targets": {"load_s": 10.0, "rd_ms": 50.0},
        "meets_targets": bool(load_s <= 10.0 and 1e3 * rd_s / reps <= 50.0),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=100)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--data", type=Path, default=DATA)
    args = ap.parse_args()
    helsinki = args.data / "osm" / "helsinki.osm.bz2"
    bay = args.data / "rasters" / "mobile_bay_landmask.tif"
    out = {
        "machine": {"python": platform.python_version(), "processor": platform.machine()},
        "cases": [
            _case(
                "helsinki.osm.bz2 (retain_all, ~14k nodes)",
                lambda: osm.network_from_osm_file(helsinki, retain_all=True),
                ((24.9384, 60.1700), (24.9500, 60.1650)),
                radius=20.0,
                cost=50.0,
                reps=args.reps,
                seed=args.seed,
            ),
            _case(
                "mobile_bay_landmask.tif (water, largest component)",
                lambda: raster.network_from_raster(
                    bay, options=RasterOptions(passable=0), largest_component=True
                ),
                ((-88.00, 30.05), (-88.00, 30.55)),
                radius=700.0,
                cost=2500.0,
                reps=args.reps,
                seed=args.seed,
            ),
        ],
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
