"""Shared test fixtures: the offline data folder in ``../shared/data``."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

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
