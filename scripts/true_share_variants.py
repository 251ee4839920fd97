"""Which reading of RD gives the paper's "×2" for the true share (30 % → 70 %), if any.

    python scripts/true_share_variants.py --out results/true-share-variants

Runs the shipped ``strauss-mixed-ratios`` design cut to n ∈ {60, 100}, true share ∈ {0.3, 0.7},
d ∈ {4, 7, 10}, γ ∈ {0, 1}, once per RD variant (the options of
``oopgis.experiment.variants.VARIANTS`` plus a low penalty factor), with the same seed for every
variant (paired fields), and writes the per-cell summaries of all of them to
``OUT/cells.parquet`` (a ``variant`` column) with ``OUT/manifest.json``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

import pandas as pd

from oopgis._files import atomic_path
from oopgis._version import __version__
from oopgis.analysis.cells import cell_summaries
from oopgis.experiment import Execution, run_sweep
from oopgis.experiment.design import Design, load_design
from oopgis.experiment.variants import VARIANT_DEFAULTS, VARIANTS

GRID = {"n": [60, 100], "true_share": [0.3, 0.7], "d": [4.0, 7.0, 10.0], "gamma": [0.0, 1.0]}
EXTRA = {"factor-0.1": {"penalty_factor": 0.1}}


def _design(name: str, options: dict, reps: int, seed: int) -> Design:
    data = load_design("strauss-mixed-ratios").to_dict()
    data.update(name=f"true-share-{name}", replications=reps, seed=seed, grid=dict(GRID))
    opts = {**VARIANT_DEFAULTS, **options}
    for key in ("penalty_factor", "penalty_mode", "disambiguate_at"):
        if opts[key] != VARIANT_DEFAULTS[key]:
            data["network"][key] = opts[key]
    if opts["marks"] != VARIANT_DEFAULTS["marks"]:
        data["obstacles"]["marks"] = opts["marks"]
    return Design.from_dict(data)


def main(argv: list[str] | None = None) -> int:
    """Run every variant; write the summaries; return the exit code."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("results/true-share-variants"))
    ap.add_argument("--reps", type=int, default=100)
    ap.add_argument("--seed", type=int, default=20251219)
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args(argv)
    variants = {**VARIANTS, **EXTRA}
    frames, t0 = [], time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for name, options in variants.items():
            out = Path(tmp) / name
            run_sweep(
                _design(name, options, args.reps, args.seed),
                out,
                execution=Execution(workers=args.workers),
            )
            cells = cell_summaries(out)
            cells.insert(0, "variant", name)
            frames.append(cells)
            shutil.rmtree(out)
            print(f"true-share variants: {name} done", flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    with atomic_path(args.out / "cells.parquet") as p:
        pd.concat(frames, ignore_index=True).to_parquet(p, index=False)
    manifest = {"grid": GRID, "reps": args.reps, "seed": args.seed, "variants": variants,
                "base_design": "strauss-mixed-ratios", "oopgis": __version__,
                "seconds": round(time.perf_counter() - t0, 1),
                "over": "cost summaries over reached trials per cell"}  # fmt: skip
    with atomic_path(args.out / "manifest.json") as p:
        p.write_text(json.dumps(manifest, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
