"""The CLI outputs kept as golden files: the commands, their normalisation, and a writer.

``tests/test_golden_cli.py`` runs every command of :data:`COMMANDS` and compares its JSON
output with ``tests/data/golden_cli/<name>.json``, so a refactoring that changes what a user
sees fails. The golden files were written by the code before the house redesign and must only
change when a behaviour change is meant (say so in the commit and the CHANGELOG)::

    python tests/golden_cli.py --write tests/data/golden_cli     # regenerate
    PYTHONPATH=/path/to/other/checkout python tests/golden_cli.py --write DIR   # another tree

Timings, versions, dates and the run's own paths are masked; everything else, floats included,
must be identical.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import re
import sys
import tempfile
from pathlib import Path
from typing import Any

#: (name, argv) of the commands kept. ``{data}`` is the shipped data folder, ``{tmp}`` a fresh
#: temporary folder of the run (outputs go there). Chosen to cover each command's JSON on the
#: lattice, a shipped scenario, an OSM extract with snapped endpoints and a raster, in seconds.
COMMANDS: list[tuple[str, list[str]]] = [
    ("route-lattice", ["route", "--json"]),
    ("route-lattice-seed", ["route", "--seed", "7", "--n-true", "10", "--n-false", "40", "--json"]),
    ("route-reps", ["route", "--reps", "12", "--seed", "3", "--json"]),
    ("route-strauss", ["route", "--pattern", "strauss", "--d", "7", "--gamma", "0", "--json"]),
    ("route-matern", ["route", "--pattern", "matern", "--kappa", "5", "--r0", "8", "--json"]),
    ("route-single-n", ["route", "--n", "40", "--true-share", "0.3", "--seed", "2", "--json"]),
    ("route-optimistic", ["route", "--policy", "optimistic", "--json"]),
    ("route-scenario", ["route", "--scenario", "aguascalientes", "--json"]),
    ("route-scenario-reps", ["route", "--scenario", "aguascalientes", "--reps", "4", "--json"]),
    (
        "route-osm-from-to",
        [
            "route",
            "--osm-file",
            "{data}/osm/aguascalientes.osm.pbf",
            "--from",
            "-102.2785,21.8738",
            "--to",
            "-102.2650,21.8645",
            "--radius",
            "30",
            "--cost",
            "75",
            "--seed",
            "4",
            "--json",
        ],
    ),
    (
        "route-osm-file",
        [
            "route",
            "--osm-file",
            "{data}/osm/aguascalientes.osm.pbf",
            "--radius",
            "40",
            "--cost",
            "60",
            "--json",
        ],
    ),
    ("route-raster", ["route", "--scenario", "mobile_bay_minefield", "--json"]),
    (
        "route-refusal",
        ["route", "--scenario", "aguascalientes", "--window-factor", "2", "--json"],
    ),
    (
        "compare-lattice",
        [
            "compare",
            "--pattern",
            "uniform",
            "--pattern",
            "strauss d=7 gamma=0",
            "--reps",
            "6",
            "--json",
        ],
    ),
    ("compare-scenario", ["compare", "--scenario", "aguascalientes", "--reps", "3", "--json"]),
    (
        "sample-lattice",
        [
            "sample",
            "--pattern",
            "strauss",
            "--d",
            "7",
            "--gamma",
            "0",
            "--out",
            "{tmp}/s.gpkg",
            "--json",
        ],
    ),
    (
        "optimize-lattice",
        [
            "optimize",
            "--pattern",
            "strauss",
            "--gamma",
            "0",
            "--search",
            "d=0.5:15",
            "--trials",
            "6",
            "--seed",
            "1",
            "--json",
        ],
    ),
    ("scenarios", ["scenarios", "--json"]),
    ("designs", ["designs", "--json"]),
]

#: Key words whose values vary from run to run (timings, versions, dates, machine facts); a key
#: is masked when one of its ``_``-separated words is here.
VOLATILE = frozenset(
    "time times seconds second elapsed runtime duration version versions date created started "
    "finished host hostname python platform wall".split()
)


def _volatile(key: object) -> bool:
    """Whether the value under ``key`` varies from run to run."""
    return any(word in VOLATILE for word in str(key).lower().split("_"))


def _mask(value: Any, roots: list[str]) -> Any:
    """``value`` with volatile keys masked and the run's own folders replaced by placeholders."""
    if isinstance(value, dict):
        return {
            key: ("<masked>" if _volatile(key) else _mask(item, roots))
            for key, item in value.items()
        }
    if isinstance(value, list):
        return [_mask(item, roots) for item in value]
    if isinstance(value, str):
        for placeholder, root in zip(("{tmp}", "{data}"), roots, strict=True):
            value = value.replace(root, placeholder)
        # the package's own location (site-packages, a checkout) is not part of the output
        return re.sub(
            r"\S*/oopgis/data", "{data}", re.sub(r"\S*/data(?=/(osm|rasters)/)", "{data}", value)
        )
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    return value


def run(name: str, argv: list[str]) -> dict[str, Any]:
    """Run one command in this process; its exit code, JSON lines (masked) and error line."""
    from oopgis import datasets
    from oopgis.cli import main

    data = str(datasets.data_dir())
    with tempfile.TemporaryDirectory(prefix=f"golden-{name}-") as tmp:
        args = [a.replace("{data}", data).replace("{tmp}", tmp) for a in argv]
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main([*args, "--progress", "none"] if _has_progress(args) else args)
            except SystemExit as exc:  # argparse refusals
                code = exc.code if isinstance(exc.code, int) else 2
        lines = [
            json.loads(line) for line in out.getvalue().splitlines() if line.startswith(("{", "["))
        ]
        errors = [line for line in err.getvalue().splitlines() if line.startswith("oopgis")]
        return {
            "argv": argv,
            "exit_code": code,
            "json": _mask(lines, [tmp, data]),
            "errors": [_mask(line, [tmp, data]) for line in errors],
        }


def _has_progress(args: list[str]) -> bool:
    """Whether the command takes ``--progress`` (every simulating command does)."""
    return args[0] in {"route", "compare", "optimize", "sweep", "fit"}


def write(folder: Path) -> None:
    """Write every command's golden file into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, argv in COMMANDS:
        result = run(name, argv)
        path = folder / f"{name}.json"
        path.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        print(f"{name}: exit {result['exit_code']}, {len(result['json'])} JSON line(s)")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", type=Path, required=True, metavar="DIR")
    write(parser.parse_args().write)
    sys.exit(0)
