"""The RD variant study: which reading of the paper's RD reproduces its fitted models best.

Runs :func:`oopgis.experiment.variants.variant_study` (the named variants of
``oopgis.experiment.variants.VARIANTS`` on a reduced Strauss grid of the paper's lattice:
false-only, true-only and 50/50 mixed, counts 20/60/100 × d 1/4/7/10/13 × γ 0/0.5/1, paired
trials), writes ``variants.parquet`` and ``manifest.json`` into ``--out``, and prints the fit of
every variant to the paper's models (:func:`oopgis.reproduction.variant_fit`) as JSON; the
fit also goes to ``fit.json``.

Run: ``.venv/bin/python scripts/rd_variants.py --out results/rd-variants --workers 2`` (about
6 minutes of CPU at the default 200 replications: 135 cells × 200 paired trials × 7 variants).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from oopgis._files import atomic_path
from oopgis.experiment.variants import VARIANT_SEED, variant_study, write_variant_study
from oopgis.reproduction import variant_fit


def _progress(done: int, total: int) -> None:
    if done == total or done % 15 == 0:
        sys.stderr.write(f"rd-variants: {done}/{total} cells\n")


def main(argv: list[str] | None = None) -> int:
    """Run the study and write its outputs; return the exit code."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("results/rd-variants"), help="output folder")
    ap.add_argument("--reps", type=int, default=200, help="replications per cell (default 200)")
    ap.add_argument("--workers", type=int, default=1, help="processes (default 1)")
    ap.add_argument("--seed", type=int, default=VARIANT_SEED, help="root seed")
    args = ap.parse_args(argv)
    study = variant_study(reps=args.reps, seed=args.seed, workers=args.workers, progress=_progress)
    write_variant_study(study, args.out)
    fit = variant_fit(study.frame)
    records = fit.to_dict("records")
    with atomic_path(args.out / "fit.json") as tmp:
        tmp.write_text(json.dumps(records, indent=1) + "\n", encoding="utf-8")
    print(json.dumps({"out": str(args.out), "seconds": study.manifest["seconds"], "fit": records}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
