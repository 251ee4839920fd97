"""Benchmark: start-up of ``import oopgis`` and the ``oopgis`` command, as whole processes.

Prints one JSON object. Each command runs as a fresh interpreter, interleaved round by round
with the others, and the minimum over rounds is kept (on shared cores a median measures the
scheduler). References from the same run: ``python -c pass`` (the interpreter alone) and
``eager``, an import of everything ``import oopgis`` used to load at once (the front door's
network, incidence, processes and summaries), against which the lazy ``import oopgis`` is a
ratio. ``route`` is the quick start's main job with a warm kernel cache (run once first); a
cold cache, a fresh install and a Dask worker's first chunk are not measured here.

Usage: python benchmarks/bench_startup.py [--rounds 7]
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PY = sys.executable
OOPGIS = str(Path(PY).with_name("oopgis"))
#: name -> command line.
COMMANDS = {
    "python": [PY, "-c", "pass"],
    "import": [PY, "-c", "import oopgis"],
    "eager": [PY, "-c", "import oopgis; oopgis.Network; oopgis.incidence; oopgis.Strauss; "
              "oopgis.kest; oopgis.paper_scenario; oopgis.reset_disambiguation"],
    "version": [OOPGIS, "--version"],
    "help": [OOPGIS, "--help"],
    "route": [OOPGIS, "route", "--json"],
}  # fmt: skip


def _time(cmd: list[str], cwd: str) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7, help="interleaved rounds")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as cwd:
        _time(COMMANDS["route"], cwd)  # compile (or load) the kernels once
        seen: dict[str, list[float]] = {name: [] for name in COMMANDS}
        for _ in range(args.rounds):
            for name, cmd in COMMANDS.items():
                seen[name].append(_time(cmd, cwd))
    best = {name: min(times) for name, times in seen.items()}
    print(json.dumps({
        "seconds": {name: round(t, 3) for name, t in best.items()},
        "import_over_eager": round(best["import"] / best["eager"], 3),
        "import_over_python": round(best["import"] / best["python"], 2),
        "rounds": args.rounds,
        "machine": platform.machine(),
        "python": platform.python_version(),
    }))  # fmt: skip


if __name__ == "__main__":
    main()
