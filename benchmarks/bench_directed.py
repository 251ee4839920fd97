"""Benchmark: Helsinki's drive network, directed with travel times, and RD on it (100 disks).

Prints one JSON object: the load time (file to projected, directed, travel-time Network, osmnx
speeds included), then for ``--reps`` realizations of 100 obstacles (one uniform pattern, 50
of them true, radius 20 m, cost 10 s) in the window around the endpoints, the RD traversal alone
on pre-sampled fields (incidence included) and sampling + RD ("realization"). The same on the
undirected length network of the same file, for comparison (travel times switch the A*
heuristic off: plain Dijkstra), and every way of the file directed by its one-way tags (the
extract is mostly footways: its drive network is a few hundred nodes, the whole ~14k).

Usage: python benchmarks/bench_directed.py [--reps 20] [--data DIR]  (default: the repository's
data/)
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
from oopgis.sources import osm, snap_point

#: The repository's data folder (``osm/``).
DATA = Path(__file__).resolve().parents[1] / "data"

ENDS = ((24.9384, 60.1700), (24.9500, 60.1650))


def _case(name: str, load, cost: float, reps: int, seed: int) -> dict:
    t0 = time.perf_counter()
    net = load()
    load_s = time.perf_counter() - t0
    s = snap_point(net, ENDS[0], largest_only=True)
    t = snap_point(net, ENDS[1], largest_only=True)
    sc = real_scenario(net, s, t, radius=20.0, cost=cost, window=WindowOptions(factor=0.8))
    comp = og.Composition.mixed_single(og.Uniform(100), n_true=50)
    # warm-up: compile kernels, build and cache the spatial index
    f0 = og.sample_field(sc.window, comp, trial_rng(seed, 0), radius=20.0, cost=cost)
    og.reset_disambiguation(net, f0, sc.source, sc.target, incidence=incidence(net, f0))
    fields = [
        og.sample_field(sc.window, comp, trial_rng(seed, 1, i), radius=20.0, cost=cost)
        for i in range(reps)
    ]
    t0 = time.perf_counter()
    travs = [
        og.reset_disambiguation(net, f, sc.source, sc.target, incidence=incidence(net, f))
        for f in fields
    ]
    rd_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    for i in range(reps):
        f = og.sample_field(sc.window, comp, trial_rng(seed, 2, i), radius=20.0, cost=cost)
        og.reset_disambiguation(net, f, sc.source, sc.target, incidence=incidence(net, f))
    real_s = time.perf_counter() - t0
    free = og.reset_disambiguation(net, og.ObstacleField.empty(crs=net.crs), sc.source, sc.target)
    return {
        "case": name,
        "nodes": net.n_nodes,
        "edges": net.n_edges,
        "directed": net.directed,
        "one_way_edges": int(net.oneway.sum()) if net.oneway is not None else 0,
        "weight": net.weight,
        "unit": net.unit,
        "heuristic": net.heuristic,
        "load_s": round(load_s, 3),
        "snap_m": [round(s.distance, 1), round(t.distance, 1)],
        "obstacle_free_cost": round(free.cost, 3),
        "obstacles": 100,
        "cost": cost,
        "reps": reps,
        "rd_ms": round(1e3 * rd_s / reps, 3),
        "realization_ms": round(1e3 * real_s / reps, 3),
        "mean_queries": float(np.mean([tr.replans + 1 for tr in travs])),
        "mean_n_dis": float(np.mean([tr.n_disambiguations for tr in travs])),
        "reached": float(np.mean([tr.reached for tr in travs])),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=20)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--data", type=Path, default=DATA)
    args = ap.parse_args()
    helsinki = args.data / "osm" / "helsinki.osm.bz2"
    out = {
        "machine": {"python": platform.python_version(), "processor": platform.machine()},
        "cases": [
            _case(
                "helsinki.osm.bz2 drive, directed, travel_time",
                lambda: osm.network_from_osm_file(
                    helsinki, network_type="drive", directed=True, weight="travel_time"
                ),
                cost=10.0,
                reps=args.reps,
                seed=args.seed,
            ),
            _case(
                "helsinki.osm.bz2 every way, directed (one-way tags), length",
                lambda: osm.network_from_osm_file(helsinki, directed=True),
                cost=100.0,
                reps=args.reps,
                seed=args.seed,
            ),
            _case(
                "helsinki.osm.bz2 drive, undirected, length",
                lambda: osm.network_from_osm_file(helsinki, network_type="drive", directed=False),
                cost=100.0,
                reps=args.reps,
                seed=args.seed,
            ),
        ],
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
