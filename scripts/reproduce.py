"""Regenerate the reproduction: every shipped design at full scale, its analysis, the document.

    python scripts/reproduce.py                 # sweeps/ (raw rows), results/, docs/reproduction.md

Steps, each an ``oopgis`` command run in its own process and timed:

1. ``oopgis sweep NAME ... --out SWEEPS --cells RESULTS`` with every design of ``data/designs``,
   one after another on one pool of workers, each into ``SWEEPS/NAME`` (resumes a sweep that is
   already there; a finished one costs nothing);
2. ``oopgis analyze SWEEPS/* --out RESULTS/analysis`` (the models that need the trial rows);
3. ``oopgis analyze --markdown DOC RESULTS`` (the document, from the results only).

``RESULTS/run.json`` records the wall time of each step and the analysis's peak resident memory
(measured on its process alone, ``wait4``), with the machine it ran on.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

DESIGNS = (
    "strauss-false", "strauss-true", "strauss-mixed", "strauss-mixed-ratios", "matern-false",
    "matern-true", "matern-mixed", "matern-mixed-ratios", "strauss-radius-fixed",
    "strauss-radius-heterogeneous",
)  # fmt: skip


def _run(argv: list[str], *, stdout: int | None = None) -> tuple[float, float, str]:
    """Run one command; return its wall seconds, peak RSS (MiB) and stdout when captured."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=stdout, text=True)
    out = proc.stdout.read() if proc.stdout is not None else ""
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.perf_counter() - t0
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit(f"reproduce: {' '.join(argv)} failed with exit status {code}")
    return seconds, usage.ru_maxrss / 1024.0, out


def main(argv: list[str] | None = None) -> int:
    """Run the reproduction; return the exit code."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweeps", type=Path, default=Path("sweeps"), help="raw sweeps (sweeps/)")
    ap.add_argument("--results", type=Path, default=Path("results"), help="results (results/)")
    ap.add_argument("--doc", type=Path, default=Path("docs/reproduction.md"), help="document")
    ap.add_argument("--workers", type=int, default=None, help="sweep workers (all cores)")
    ap.add_argument("--designs", nargs="+", default=list(DESIGNS), help="designs to run")
    ap.add_argument("--note", default="", help="a note stored in run.json")
    args = ap.parse_args(argv)
    oopgis = [sys.executable, "-m", "oopgis"]
    for d in (args.sweeps, args.results, args.doc.parent):
        d.mkdir(parents=True, exist_ok=True)
    # with one design --out is its own directory, with several their folder
    out_dir = args.sweeps / args.designs[0] if len(args.designs) == 1 else args.sweeps
    cmd = [*oopgis, "sweep", *args.designs, "--out", str(out_dir), "--cells",
           str(args.results), "--progress", "none", "--json"]  # fmt: skip
    if args.workers:
        cmd += ["--workers", str(args.workers)]
    sweep_seconds, _, out = _run(cmd, stdout=subprocess.PIPE)
    # each design's own time (its chunks); the pool's start is in the total only
    sweeps: dict[str, float] = {}
    for line in filter(str.strip, out.splitlines()):
        r = json.loads(line)
        sweeps[Path(r["out"]).name] = float(r["seconds"])
    for name, seconds in sweeps.items():
        print(f"reproduce: {name} swept in {seconds:.0f} s", flush=True)
    analysis_seconds, peak, _ = _run([*oopgis, "analyze", *(str(args.sweeps / n) for n in
                                   args.designs), "--out", str(args.results / "analysis"),
                                   "--progress", "text"])  # fmt: skip
    print(f"reproduce: analysis in {analysis_seconds:.0f} s, peak {peak:.0f} MiB", flush=True)
    run = {
        "sweep_seconds": round(sweep_seconds, 1),
        "sweeps": {k: round(v, 1) for k, v in sweeps.items()},
        "analysis_seconds": round(analysis_seconds, 1),
        "analysis_peak_mb": round(peak, 1),
        "total_seconds": round(sweep_seconds + analysis_seconds, 1),
        "machine": f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPUs, "
        f"Python {platform.python_version()}",
        "workers": args.workers or os.cpu_count(),
        "note": args.note,
    }
    (args.results / "run.json").write_text(json.dumps(run, indent=1) + "\n", encoding="utf-8")
    _run([*oopgis, "analyze", "--markdown", str(args.doc), str(args.results)])
    print(f"reproduce: {run['total_seconds'] / 60:.1f} min end to end; wrote {args.doc}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
