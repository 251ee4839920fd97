"""Run every benchmark in this folder and print one JSON object of their results.

Each benchmark runs in its own process (a fresh interpreter: no benchmark warms another's
caches) and prints one JSON object with its reference measured in the same run. ``--quick``
uses small repetition counts (minutes instead of tens of minutes); ``--results FILE`` also
writes the Markdown record (``benchmarks/RESULTS.md``): the machine, the date and every figure,
below the notes the file opens with, which it keeps.

Usage: python benchmarks/run_all.py [--quick] [--results benchmarks/RESULTS.md] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: Benchmarks and their arguments: (full run, quick run).
BENCHMARKS: dict[str, tuple[list[str], list[str]]] = {
    "rd": (["--reps", "300"], ["--reps", "100", "--ref-reps", "2"]),
    "processes": ([], ["--reps", "10"]),
    "startup": ([], ["--rounds", "3"]),
    "seeding": ([], ["--keys", "5000", "--rounds", "5"]),
    "interrupt": ([], ["--calls", "50000", "--reps", "100", "--rounds", "3"]),
    "snap": ([], ["--points", "100", "--rounds", "2"]),
    "trials": ([], ["--blocks", "6", "--rounds", "3"]),
    "scale": ([], ["--reps", "3"]),
    "cache": ([], ["--reads", "3"]),
    "osm_load": ([], ["--reps", "1"]),
    "real": ([], ["--reps", "20"]),
    "directed": ([], ["--reps", "5"]),
    "noding": ([], ["--runs", "2"]),
    "gpkg_batches": ([], ["--edges", "1000000"]),
    "sweep": (["--dask"], ["--trials", "1000", "--dask"]),
    "backend": ([], ["--rounds", "1", "--sizes", "100,1000,3000"]),
    "optimize": ([], ["--only", "strauss,workers", "--seeds", "2", "--trials", "100"]),
}


def _run(name: str, extra: list[str]) -> dict:
    script = HERE / f"bench_{name}.py"
    if not script.is_file():
        return {"skipped": f"{script.name} is not in this checkout"}
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, str(script), *extra], capture_output=True, text=True, check=False
    )
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        tail = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        return {"failed": f"exit {proc.returncode}: {tail}", "wall_s": round(wall, 1)}
    try:
        out = json.loads(proc.stdout)
    except json.JSONDecodeError:  # a benchmark printing several objects: keep the last
        out = json.loads(proc.stdout.strip().splitlines()[-1])
    return {"wall_s": round(wall, 1), "result": out}


#: The line of the results file above which the text is the maintainers' notes on the figures:
#: ``--results`` keeps it and rewrites only the record below it.
NOTES_END = "<!-- run_all.py writes everything below this line; the notes above are kept -->"


def results_text(report: dict, previous: str | None) -> str:
    """The results file: the notes of ``previous`` (the file as it was), then this run's record."""
    if previous is not None and NOTES_END in previous:
        notes = previous.split(NOTES_END, 1)[0]
    else:
        notes = "# Benchmark results\n\n"
    return notes + NOTES_END + "\n\n" + _markdown(report) + "\n"


def _markdown(report: dict) -> str:
    lines = [
        "## The latest run",
        "",
        f"Recorded {report['date']} by `python benchmarks/run_all.py"
        f"{' --quick' if report['quick'] else ''}` on {report['machine']} "
        f"({report['cpus']} CPUs, Python {report['python']}). Each figure comes with its "
        "reference from the same run; see each script's docstring for what it measures.",
        "",
    ]
    for name, entry in report["benchmarks"].items():
        lines += [f"### {name}", ""]
        if "result" not in entry:
            lines += [f"{next(iter(entry.values()))}", ""]
            continue
        lines += [f"Wall time {entry['wall_s']} s.", "", "```json"]
        lines += [json.dumps(entry["result"], indent=2), "```", ""]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small repetition counts")
    ap.add_argument("--results", type=Path, help="also write the Markdown record here")
    ap.add_argument("--only", nargs="+", choices=sorted(BENCHMARKS), help="run only these")
    args = ap.parse_args()
    names = args.only or list(BENCHMARKS)
    report = {
        "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": f"{platform.system()} {platform.machine()}",
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "quick": args.quick,
        "benchmarks": {},
    }
    for name in names:
        full, quick = BENCHMARKS[name]
        print(f"running bench_{name}.py ...", file=sys.stderr, flush=True)
        report["benchmarks"][name] = _run(name, quick if args.quick else full)
    print(json.dumps(report, indent=2))
    if args.results is not None:
        previous = args.results.read_text(encoding="utf-8") if args.results.exists() else None
        args.results.write_text(results_text(report, previous), encoding="utf-8")


if __name__ == "__main__":
    main()
