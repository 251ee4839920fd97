"""Benchmark: start-up of ``import oopgis`` and the ``oopgis`` command, cold and warm.

Prints one JSON object. Every figure is a whole process (or a whole sweep), and everything
compared runs in the same run:

- **warm**, in this environment: ``python -c pass`` (the interpreter alone), ``import oopgis``,
  ``eager`` (an import of everything ``import oopgis`` used to load at once), ``--version``,
  ``--help`` and three routes — the quick start's lattice route, a Strauss route and the shipped
  ``aguascalientes`` street scenario — interleaved round by round, minimum over rounds (on
  shared cores a median measures the scheduler).
- **cold**, a fresh install: the wheel of this checkout installed in a new venv (its
  dependencies seen through a ``.pth``, as ``tests/test_wheel.py`` does), with an empty numba
  cache and a new home folder, one venv per command so each first run is really a first run;
  then the same command again in that venv (its warm). The kernels built ahead of time
  (``oopgis._kernels``) against numba's JIT in the same fresh venvs (``OOPGIS_KERNELS=jit``):
  the compile wait a user met before.
- **dask**: a two-worker Dask cluster's first sweep chunk — a small sweep run with
  ``--backend dask --workers 2`` on a fresh cluster in a fresh venv (cold), then again on a new
  cluster (warm), both with the build and with the JIT.

Targets (issue "fast from the first call"): cold ≤ 1.5 × warm + 1 s, warm lattice route ≤ 1.2 s,
``import oopgis`` ≤ 0.5 s, ``oopgis --help`` ≤ 0.5 s.

Usage: python benchmarks/bench_startup.py [--rounds 5] [--no-fresh]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import site
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
OOPGIS = str(Path(PY).with_name("oopgis"))
ROUTES = {
    "route": ["route", "--json"],
    "route_strauss": ["route", "--pattern", "strauss", "--d", "7", "--gamma", "0", "--json"],
    "route_aguascalientes": ["route", "--scenario", "aguascalientes", "--json"],
}
#: name -> command line (warm, this environment).
COMMANDS = {
    "python": [PY, "-c", "pass"],
    "import": [PY, "-c", "import oopgis"],
    "eager": [PY, "-c", "import oopgis; oopgis.Network; oopgis.incidence; oopgis.Strauss; "
              "oopgis.kest; oopgis.paper_scenario; oopgis.reset_disambiguation"],
    "version": [OOPGIS, "--version"],
    "help": [OOPGIS, "--help"],
    **{name: [OOPGIS, *argv] for name, argv in ROUTES.items()},
}  # fmt: skip
DESIGN = """name = "startup"
pattern = "strauss"
composition = "mixed"
mode = "single"
replications = 4
seed = 1
[grid]
n = [50, 100]
d = [7.0]
gamma = [0.0]
true_share = [0.5]
"""
_SKIP = shutil.ignore_patterns(
    ".git", ".venv", "build", "dist", "*.egg-info", "__pycache__", ".*_cache", ".hypothesis",
    "results", "docs", "notebooks",
)  # fmt: skip


def _time(cmd: list[str], cwd: str, env: dict | None = None) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   check=True)  # fmt: skip
    return time.perf_counter() - t0


def _wheel(tmp: Path) -> Path:
    """Build this checkout's wheel (the kernels as ``pip install`` builds them)."""
    src = tmp / "src"
    shutil.copytree(ROOT, src, ignore=_SKIP)
    subprocess.run([PY, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp / "dist"),
                    str(src)], check=True, capture_output=True)  # fmt: skip
    (path,) = (tmp / "dist").glob("oopgis-*.whl")
    return path


def _venv(tmp: Path, wheel: Path, name: str) -> tuple[Path, dict]:
    """A new venv with the wheel alone installed, and a first-use environment for it."""
    root = tmp / name
    subprocess.run([PY, "-m", "venv", "--without-pip", str(root)], check=True)
    python = root / "bin" / "python"
    subprocess.run([PY, "-m", "pip", "--python", str(python), "install", "--no-deps", "-q",
                    str(wheel)], check=True, capture_output=True)  # fmt: skip
    code = "import sysconfig; print(sysconfig.get_path('purelib'))"
    purelib = subprocess.run([str(python), "-c", code], check=True, capture_output=True, text=True)
    deps = [p for p in site.getsitepackages() if Path(p).is_dir()]
    Path(purelib.stdout.strip(), "_deps.pth").write_text("".join(f"{p}\n" for p in deps))
    home = root / "home"
    home.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env.update(HOME=str(home), XDG_CACHE_HOME=str(home / ".cache"),
               NUMBA_CACHE_DIR=str(home / "numba"), MPLBACKEND="Agg")  # fmt: skip
    return root / "bin" / "oopgis", env


def _fresh(rounds: int) -> dict:
    out: dict = {"cold": {}, "warm": {}, "jit_cold": {}, "jit_warm": {}}
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        t0 = time.perf_counter()
        wheel = _wheel(tmp)
        out["wheel_build_seconds"] = round(time.perf_counter() - t0, 1)
        work = tmp / "work"
        work.mkdir()
        (work / "design.toml").write_text(DESIGN)
        jobs = {name: argv for name, argv in ROUTES.items()}
        jobs["dask_sweep"] = ["sweep", "design.toml", "--backend", "dask", "--workers", "2"]
        for i, (name, argv) in enumerate(jobs.items()):
            for mode in ("aot", "jit"):
                exe, env = _venv(tmp, wheel, f"venv{i}{mode}")
                if mode == "jit":
                    env["OOPGIS_KERNELS"] = "jit"
                runs = []
                for r in range(1 + (rounds if name != "dask_sweep" else 1)):
                    extra = ["--out", f"store-{mode}-{r}"] if name == "dask_sweep" else []
                    runs.append(_time([str(exe), *argv, *extra], str(work), env))
                key = "" if mode == "aot" else "jit_"
                out[key + "cold"][name] = round(runs[0], 3)
                out[key + "warm"][name] = round(min(runs[1:]), 3)
    out["cold_within_target"] = {
        name: out["cold"][name] <= 1.5 * out["warm"][name] + 1.0 for name in out["cold"]
    }
    out["jit_cold_over_cold"] = {
        name: round(out["jit_cold"][name] / out["cold"][name], 2) for name in out["cold"]
    }
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds")
    ap.add_argument("--no-fresh", action="store_true", help="only the warm figures")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as cwd:
        for argv in ROUTES.values():
            _time([OOPGIS, *argv], cwd)  # load (or compile) the kernels once
        seen: dict[str, list[float]] = {name: [] for name in COMMANDS}
        for _ in range(args.rounds):
            for name, cmd in COMMANDS.items():
                seen[name].append(_time(cmd, cwd))
    best = {name: min(times) for name, times in seen.items()}
    doc = {
        "seconds": {name: round(t, 3) for name, t in best.items()},
        "import_over_eager": round(best["import"] / best["eager"], 3),
        "import_over_python": round(best["import"] / best["python"], 2),
        "targets_met": {
            "route_warm_le_1.2s": best["route"] <= 1.2,
            "import_le_0.5s": best["import"] <= 0.5,
            "help_le_0.5s": best["help"] <= 0.5,
        },
        "rounds": args.rounds,
        "machine": platform.machine(),
        "python": platform.python_version(),
    }
    if not args.no_fresh:
        doc["fresh_install"] = _fresh(max(2, args.rounds // 2))
    print(json.dumps(doc))


if __name__ == "__main__":
    main()
