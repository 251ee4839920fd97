"""Benchmark: loading the Helsinki extract (7.7k nodes) built by osmnx vs read from the cache.

Prints one JSON object: the seconds of a cold build through ``load_network("osm_file", ...)``
(osmnx parse, simplify, project, convert), of the first cached call (build + write) and of
cached reads (median of ``--reads``), with their ratio, measured in the same run.

Usage: python benchmarks/bench_cache.py [--reads 5]
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import tempfile
import time

from oopgis.datasets import sample
from oopgis.scenarios import load_network


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reads", type=int, default=5)
    args = ap.parse_args()
    path = sample("helsinki")
    net, cold = _timed(lambda: load_network("osm_file", path))
    with tempfile.TemporaryDirectory() as folder:
        _, first = _timed(lambda: load_network("osm_file", path, network_cache=folder))
        reads = [_timed(lambda: load_network("osm_file", path, network_cache=folder))[1]
                 for _ in range(args.reads)]  # fmt: skip
    read = statistics.median(reads)
    print(
        json.dumps(
            {
                "benchmark": "network_cache",
                "network": f"helsinki.osm.bz2: {net.n_nodes} nodes, {net.n_edges} edges",
                "python": platform.python_version(),
                "machine": platform.machine(),
                "build_s": round(cold, 3),
                "first_cached_call_s": round(first, 3),
                "cached_read_s": round(read, 4),
                "speedup": round(cold / read, 1),
            }
        )
    )


if __name__ == "__main__":
    main()
