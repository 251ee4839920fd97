"""Test helpers: the repository's data folder (failing loudly on a missing file), lattice runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import oopgis as og

#: The repository's ``data/`` folder (installed as the package ``oopgis.data``).
DATA = Path(__file__).resolve().parents[1] / "data"


def data_file(relative: str) -> Path:
    """Path of a file of ``data/``; a missing file fails the test (it is part of the repository)."""
    path = DATA / relative
    if not path.is_file():
        pytest.fail(f"data file {path} is missing from the repository")
    return path


def run_with_both_outcomes(crs=None):
    """Paper lattice and the first seed whose RD traversal senses a true and a false obstacle."""
    sc = og.paper_scenario(crs=crs)
    for seed in range(200):
        rng = np.random.default_rng(seed)
        field = og.sample_field(
            sc.window,
            og.Composition.mixed(50, 50),
            rng,
            radius=sc.radius,
            cost=sc.cost,
            sensor=sc.sensor,
        )
        trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
        if trav.event_true.any() and (~trav.event_true).any():
            return sc, field, trav
    pytest.fail("no seed in 0..199 gives a traversal with both disambiguation outcomes")
