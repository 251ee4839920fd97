"""Benchmark: a million-edge lattice (501 x 501, 8-adjacency) and RD on it with 1,000 disks.

Prints one JSON object: build time, RD milliseconds per realization (sampling excluded,
median over ``--reps``), writing its GeoPackage, peak memory and bytes per edge, next to the

Dijkstra on the same graph (one obstacle-free query) as the reference. ``curve`` adds the scaling
of RD with the network's size: lattices of about 1e3, 1e4, 1e5 and 1e6 edges with the same disk
density (the paper's: 100 disks per 80 x 80 window, half true), RD per realization beside
networkx's obstacle-free Dijkstra on the same graph.

Usage: python benchmarks/bench_scale.py [--size 501] [--reps 5] [--n 1000]
"""

from __future__ import annotations

import argparse
import json
import platform
import resource
import statistics
import tempfile
import time
from pathlib import Path

import oopgis as og
from oopgis import io
from oopgis.experiment import trial_rng
from oopgis.sources.lattice import lattice_memory


def _peak() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _networkx_ms(net, source: int, target: int) -> float:
    """Milliseconds of one obstacle-free networkx Dijkstra query on the same graph."""
    import networkx as nx

    G = nx.Graph()
    G.add_weighted_edges_from(
        (int(u), int(v), float(w)) for (u, v), w in zip(net.edges, net.length, strict=True)
    )
    t0 = time.perf_counter()
    nx.dijkstra_path_length(G, source, target)
    return 1e3 * (time.perf_counter() - t0)


def _curve(reps: int) -> list[dict]:
    """RD per realization vs network size at the paper's disk density, with networkx."""
    rows = []
    for size in (17, 51, 159, 501):
        m = size - 1
        sc = og.paper_scenario(size=size, source=(m // 2, m), target=(m // 2, 0))
        net = sc.network
        side = 0.8 * m
        n = max(2, round(100 * (side / 80.0) ** 2))
        comp = og.Composition.mixed_single(og.Uniform(n), n_true=n // 2)
        fields = [og.sample_field(sc.window, comp, trial_rng(11, size, i), radius=4.5, cost=5.0)
                  for i in range(reps + 1)]  # fmt: skip
        og.reset_disambiguation(net, fields[0], sc.source, sc.target)
        times = []
        for f in fields[1:]:
            t0 = time.perf_counter()
            og.reset_disambiguation(net, f, sc.source, sc.target)
            times.append(time.perf_counter() - t0)
        nx_ms = _networkx_ms(net, sc.source, sc.target)
        rows.append({"edges": net.n_edges, "disks": n,
                     "rd_ms_median": round(1e3 * statistics.median(times), 3),
                     "networkx_dijkstra_ms": round(nx_ms, 2)})  # fmt: skip
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=501)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--n", type=int, default=1000)
    args = ap.parse_args()
    m = args.size - 1
    t0 = time.perf_counter()
    sc = og.paper_scenario(size=args.size, source=(m // 2, m), target=(m // 2, 0))
    build = time.perf_counter() - t0
    net = sc.network
    comp = og.Composition.mixed_single(og.Uniform(args.n), n_true=args.n // 2)
    # the paper's disk (r = 4.5, c = 5) on the same unit spacing: 1,000 of them cover about 40 %
    # of the 400 x 400 window, as 100 cover the paper's 80 x 80 window
    fields = [
        og.sample_field(sc.window, comp, trial_rng(7, i), radius=4.5, cost=5.0)
        for i in range(args.reps + 1)
    ]
    og.reset_disambiguation(net, fields[0], sc.source, sc.target)  # compile, not timed
    times, costs = [], []
    for f in fields[1:]:
        t0 = time.perf_counter()
        tr = og.reset_disambiguation(net, f, sc.source, sc.target)
        times.append(time.perf_counter() - t0)
        costs.append(tr.cost)
    peak_route = _peak()
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        io.write_gpkg(Path(tmp) / "run.gpkg", network=net, field=fields[1], traversal=tr,
                      window=sc.window)  # fmt: skip
        write = time.perf_counter() - t0
    peak_write = _peak()
    nx_ms = _networkx_ms(net, sc.source, sc.target)
    t0 = time.perf_counter()
    og.reset_disambiguation(net, og.ObstacleField.empty(), sc.source, sc.target)
    free_ms = 1e3 * (time.perf_counter() - t0)
    print(
        json.dumps(
            {
                "benchmark": "million_edge_lattice",
                "python": platform.python_version(),
                "machine": platform.machine(),
                "lattice": f"{args.size}x{args.size}",
                "nodes": net.n_nodes,
                "edges": net.n_edges,
                "obstacles": args.n,
                "build_s": round(build, 3),
                "rd_ms_median": round(1e3 * statistics.median(times), 2),
                "rd_ms_max": round(1e3 * max(times), 2),
                "mean_cost": round(statistics.fmean(costs), 2),
                "obstacle_free_rd_ms": round(free_ms, 2),
                "networkx_dijkstra_ms": round(nx_ms, 1),
                "write_gpkg_s": round(write, 2),
                "peak_rss_mib_build_and_route": round(peak_route / 2**20, 1),
                "peak_rss_mib_with_gpkg": round(peak_write / 2**20, 1),
                "peak_bytes_per_edge_with_gpkg": round(peak_write / net.n_edges, 1),
                "guard_estimate_mib": round(lattice_memory(args.size) / 2**20, 1),
                "curve": _curve(max(args.reps, 3)),
            }
        )
    )


if __name__ == "__main__":
    main()
