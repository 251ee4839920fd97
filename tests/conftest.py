"""Shared test fixtures: the offline data folder in ``../shared/data``."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import oopgis as og

#: ``../shared/data`` relative to the repository root (its README: never copied into the repo).
SHARED_DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"


def _shared_file(relative: str) -> Path:
    """Path of a shared data file; missing: fail when ``CI`` is set, skip otherwise."""
    path = SHARED_DATA / relative
    if not path.exists():
        msg = f"shared data file {path} is missing"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    return path


@pytest.fixture
def lee_county() -> Path:
    """The Lee County, Alabama boundary (US Census outline, EPSG:4326 GeoJSON)."""
    return _shared_file("boundaries/lee_county_al.geojson")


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
