"""Benchmark: first load of the Helsinki extract, pyosmium arrays vs the osmnx path, and cached.

Prints one JSON object, every figure measured in this run:

- ``osmium_s`` / ``osmnx_s``: ``network_from_osm_file(helsinki.osm.bz2)`` with
  ``engine="osmium"`` (pyosmium, arrays built directly) and ``engine="osmnx"`` (osmnx
  ``graph_from_xml``, ``project_graph``, ``Network.from_osmnx``), in this process after the
  imports, no cache; the median of ``--reps`` interleaved runs;
- ``osmnx_loader_s``: osmnx's own loader alone (``graph_from_xml`` + ``project_graph``, no
  conversion to a Network);
- ``cold_process_s``: a fresh interpreter loading it, imports included (the osmnx engine
  pays for importing osmnx), one run per engine;
- ``cached_read_s``: the same network read back from ``--cache`` (``load_network``);
- ``identical``: whether both engines gave the same node ids, edges and lengths.

Usage: python benchmarks/bench_osm_load.py [--reps 3]
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from oopgis.datasets import sample
from oopgis.scenarios import load_network
from oopgis.sources import osm


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def _cold(path: str, engine: str) -> float:
    code = (
        "import time; t = time.perf_counter(); from oopgis.sources import osm; "
        f"osm.network_from_osm_file({path!r}, engine={engine!r}); "
        "print(time.perf_counter() - t)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=3)
    args = ap.parse_args()
    path = sample("helsinki")
    import osmnx as ox  # imported before any timing: the in-process figures exclude imports

    times: dict[str, list[float]] = {"osmium": [], "osmnx": [], "loader": []}
    nets = {}
    for _ in range(args.reps):
        for engine in ("osmium", "osmnx"):
            nets[engine], t = _timed(lambda e=engine: osm.network_from_osm_file(path, engine=e))
            times[engine].append(t)
        _, t = _timed(lambda: ox.project_graph(ox.graph_from_xml(path)))
        times["loader"].append(t)
    fast, ref = nets["osmium"], nets["osmnx"]
    identical = bool(
        np.array_equal(fast.node_ids, ref.node_ids)
        and np.array_equal(fast.edges, ref.edges)
        and np.array_equal(fast.length, ref.length)
    )
    with tempfile.TemporaryDirectory() as folder:
        load_network("osm_file", path, network_cache=folder)
        reads = [_timed(lambda: load_network("osm_file", path, network_cache=folder))[1]
                 for _ in range(max(args.reps, 3))]  # fmt: skip
    cold = {engine: round(_cold(str(path), engine), 3) for engine in ("osmium", "osmnx")}
    med = {k: statistics.median(v) for k, v in times.items()}
    print(
        json.dumps(
            {
                "benchmark": "osm_load",
                "network": f"helsinki.osm.bz2: {fast.n_nodes} nodes, {fast.n_edges} edges",
                "python": platform.python_version(),
                "machine": platform.machine(),
                "reps": args.reps,
                "osmium_s": round(med["osmium"], 3),
                "osmnx_s": round(med["osmnx"], 3),
                "osmnx_loader_s": round(med["loader"], 3),
                "speedup_vs_osmnx": round(med["osmnx"] / med["osmium"], 1),
                "cold_process_s": cold,
                "cached_read_s": round(statistics.median(reads), 4),
                "identical": identical,
            }
        )
    )


if __name__ == "__main__":
    main()
