"""Behaviour pinned across refactors: sweep rows and RD costs computed on oopgis 0.1.0.

``tests/data/pinned.json`` holds, for six of the paper's designs (each cut to a small sub-grid
and three replications), every column of every row but ``runtime`` (floats as ``float.hex``),
and the ``--json`` output of five ``oopgis route`` runs (lattice, Aguascalientes, Mobile Bay).
It was computed on the code before the package was re-organised; the same seeds must give the
same rows, bit for bit. Regenerate it only for a deliberate, documented change of behaviour.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from oopgis.experiment import Design, read_sweep, run_sweep

PINNED = json.loads((Path(__file__).parent / "data" / "pinned.json").read_text())
ROOT = Path(__file__).resolve().parents[1]


def _plain(v):
    v = v.item() if hasattr(v, "item") else v
    return float(v).hex() if isinstance(v, float) else v


@pytest.mark.parametrize("name", sorted(PINNED["sweeps"]))
def test_sweep_rows_unchanged(name, tmp_path):
    pinned = PINNED["sweeps"][name]
    run_sweep(Design.from_dict(pinned["design"]), tmp_path / "s", backend="serial")
    df = read_sweep(tmp_path / "s").drop(columns=["runtime"])
    rows = [{k: _plain(v) for k, v in r.items()} for r in df.to_dict("records")]
    assert len(rows) == len(pinned["rows"])
    for got, want in zip(rows, pinned["rows"], strict=True):
        assert got == want


@pytest.mark.parametrize("case", sorted(PINNED["cli"]))
def test_route_costs_unchanged(case):
    args = {
        "lattice-uniform": ["route", "--seed", "3"],
        "lattice-strauss-reps": ["route", "--pattern", "strauss", "--n", "60", "--d", "7",
                                 "--gamma", "0", "--reps", "5", "--seed", "11"],
        "lattice-matern-reps": ["route", "--pattern", "matern", "--kappa", "5", "--r0", "10",
                                "--reps", "5", "--seed", "12"],
        "aguascalientes-regular": ["route", "--scenario", "aguascalientes", "--placement",
                                   "regular", "--seed", "5"],
        "mobile-bay": ["route", "--scenario", "mobile_bay_minefield", "--seed", "6"],
    }[case]  # fmt: skip
    proc = subprocess.run(
        [sys.executable, "-m", "oopgis", *args, "--json", "--progress", "none"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert json.loads(proc.stdout) == PINNED["cli"][case]
