"""Benchmark: snapping a point onto the nearest edge, against a brute-force scan of every edge.

Prints one JSON object. ``snap_point(..., onto="edge")`` finds the nearest edge through the
network's STRtree (built once) and projects the point onto its geometry. The reference, timed
in the same run and interleaved round by round over the same points, measures the distance
from the point to every edge geometry with shapely and takes the nearest. ``agree`` counts the
points where both choose the same edge at the same distance (ties aside). Network: the
Aguascalientes PBF's streets as a line layer (the plugin's case). Minimum over rounds of the
per-point mean.

Usage: python benchmarks/bench_snap.py [--points 300] [--rounds 5]
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import time

import numpy as np
import shapely

from oopgis.datasets import data_dir
from oopgis.scenarios import load_network
from oopgis.sources import LinesOptions, snap_point


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=300, help="random points per round")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds")
    args = ap.parse_args()
    net = load_network("lines", data_dir() / "osm" / "aguascalientes.osm.pbf",
                       options=LinesOptions(layer="lines", where="highway IS NOT NULL"),
                       largest_component=True)  # fmt: skip
    rng = np.random.default_rng(3)
    xmin, ymin, xmax, ymax = net.bounds()
    pts = rng.uniform((xmin, ymin), (xmax, ymax), size=(args.points, 2))
    geoms = net.geometry
    snap_point(net, tuple(pts[0]), crs=None, onto="edge", max_distance=math.inf)  # the tree
    best_tree, best_scan, agree = math.inf, math.inf, 0
    for _ in range(args.rounds):
        t0 = time.perf_counter()
        snaps = [snap_point(net, tuple(p), crs=None, onto="edge", max_distance=math.inf)
                 for p in pts]  # fmt: skip
        best_tree = min(best_tree, (time.perf_counter() - t0) / len(pts))
        t0 = time.perf_counter()
        scans = [shapely.distance(shapely.Point(p), geoms) for p in pts]
        nearest = [int(np.argmin(d)) for d in scans]
        best_scan = min(best_scan, (time.perf_counter() - t0) / len(pts))
        agree = sum(
            s.edge == e or math.isclose(s.distance, float(d[e]), abs_tol=1e-6)
            for s, e, d in zip(snaps, nearest, scans, strict=True)
        )
    print(json.dumps({
        "benchmark": "snap",
        "edges": int(len(net.edges)),
        "points": args.points,
        "tree_us": round(best_tree * 1e6, 1),
        "scan_us": round(best_scan * 1e6, 1),
        "speedup": round(best_scan / best_tree, 2),
        "agree": f"{agree}/{len(pts)}",
        "rounds": args.rounds,
        "machine": platform.machine(),
        "python": platform.python_version(),
    }))  # fmt: skip


if __name__ == "__main__":
    main()
