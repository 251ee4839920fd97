"""Benchmark: writing a large GeoPackage line layer whole, in indexed batches, in unindexed batches.

Prints one JSON object with the seconds of each way for ``--edges`` random segments (pyogrio),
measured in the same run; ``oopgis.io`` writes layers over ``EDGE_BATCH_ABOVE`` edges the
third way (batches of ``EDGE_BATCH``, no spatial index), which bounds the writer's memory.

Usage: python benchmarks/bench_gpkg_batches.py [--edges 2000000] [--batch 200000]
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
import warnings
from pathlib import Path

import geopandas as gpd
import numpy as np
import pyogrio
import shapely


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--edges", type=int, default=2_000_000)
    ap.add_argument("--batch", type=int, default=200_000)
    args = ap.parse_args()
    n = args.edges
    xy = np.random.default_rng(0).random((n, 2)) * 1000
    seg = np.stack([xy, xy + 1], axis=1)

    def frame(rows: slice) -> gpd.GeoDataFrame:
        return gpd.GeoDataFrame(
            {"edge": np.arange(n)[rows], "length": np.ones(n)[rows]},
            geometry=shapely.linestrings(seg[rows]),
            crs="EPSG:32616",
        )

    out = {"benchmark": "gpkg_line_layer_write_s", "edges": n, "batch": args.batch}
    with tempfile.TemporaryDirectory() as tmp, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for mode in ("whole", "batches_indexed", "batches_no_index"):
            path = Path(tmp) / f"{mode}.gpkg"
            t0 = time.perf_counter()
            if mode == "whole":
                pyogrio.write_dataframe(frame(slice(0, n)), path, layer="e")
            else:
                index = "YES" if mode == "batches_indexed" else "NO"
                for j, start in enumerate(range(0, n, args.batch)):
                    pyogrio.write_dataframe(
                        frame(slice(start, start + args.batch)), path, layer="e",
                        append=j > 0, layer_options={"SPATIAL_INDEX": index} if j == 0 else None,
                    )  # fmt: skip
            out[mode] = round(time.perf_counter() - t0, 2)
    out["indexed_over_unindexed_batches"] = round(
        out["batches_indexed"] / out["batches_no_index"], 2
    )
    print(json.dumps(out))


if __name__ == "__main__":
    main()
