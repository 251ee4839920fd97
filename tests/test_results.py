"""The committed results/ match the shipped designs (a changed design makes them stale)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from oopgis.datasets import designs
from oopgis.experiment import load_design

RESULTS = Path(__file__).resolve().parents[1] / "results"


@pytest.mark.parametrize("name", designs())
def test_every_design_has_fresh_results(name):
    design = load_design(name)
    meta = json.loads((RESULTS / name / "manifest.json").read_text())
    assert meta["fingerprint"] == design.fingerprint, "rerun: see results/README.md"
    cells = pd.read_parquet(RESULTS / name / "cells.parquet")
    assert len(cells) == design.n_cells == meta["n_cells"]
    assert (cells["trials"] == design.replications).all()
    assert cells["trials"].sum() == design.n_trials
    ok = cells["reached"] > 0
    assert (cells.loc[ok, "cost_mean"] >= cells.loc[ok, "length_mean"]).all()
    assert (cells["reached_lo"] <= cells["reached_share"]).all()
