"""Benchmark: noding the Aguascalientes OSM highways read from the .osm.pbf lines layer.

Prints one JSON object: seconds (median of ``--runs``) to load the layer and build the noded
network (``network_from_lines``, ``node=True``), the same without noding (``node=False``, the
reference measured in the same run) and ``shapely.node`` of the same lines (a reference for the
geometric noding alone, without levels or attributes); node and edge counts before and after
noding, nodes added and crossings kept apart.

Usage: python benchmarks/bench_noding.py [--runs 5] [--data DIR]  (default: the repository's data/)
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

import shapely

from oopgis.sources import LinesOptions
from oopgis.sources.lines import network_from_lines, noding_report

#: The repository's data folder (``osm/``).
DATA = Path(__file__).resolve().parents[1] / "data"


def _median_seconds(fn, runs: int) -> tuple[float, object]:
    times, result = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--data", type=Path, default=DATA)
    args = parser.parse_args()
    pbf = args.data / "osm" / "aguascalientes.osm.pbf"

    def load(node: bool):
        return network_from_lines(
            pbf, options=LinesOptions(layer="lines", where="highway IS NOT NULL", node=node)
        )

    load(True)  # warm-up: imports, GDAL's OSM driver
    raw_s, raw = _median_seconds(lambda: load(False), args.runs)
    noded_s, noded = _median_seconds(lambda: load(True), args.runs)
    report = noding_report(noded)
    assert report is not None
    geoms = shapely.multilinestrings(list(raw.geometry))
    shapely_s, _ = _median_seconds(lambda: shapely.node(geoms), args.runs)
    print(
        json.dumps(
            {
                "benchmark": "noding",
                "data": pbf.name,
                "layer": "lines where highway IS NOT NULL",
                "runs": args.runs,
                "load_and_node_s": round(noded_s, 4),
                "load_no_node_s": round(raw_s, 4),
                "shapely_node_s": round(shapely_s, 4),
                "features": report.features,
                "pieces": report.pieces,
                "before": {"nodes": raw.n_nodes, "edges": raw.n_edges},
                "after": {"nodes": noded.n_nodes, "edges": noded.n_edges},
                "nodes_added": report.nodes_added,
                "crossings_kept_apart": report.crossings_kept_apart,
                "python": platform.python_version(),
                "shapely": shapely.__version__,
            }
        )
    )


if __name__ == "__main__":
    main()
