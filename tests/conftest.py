"""Shared test fixtures, on the repository's data folder (``data/``, see ``helpers.py``)."""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import data_file


@pytest.fixture
def lee_county() -> Path:
    """The Lee County, Alabama boundary (US Census outline, EPSG:4326 GeoJSON)."""
    return data_file("boundaries/lee_county_al.geojson")


@pytest.fixture(autouse=True)
def _osm_hosts_unreachable(monkeypatch):
    """Tests never touch the network: the online OSM sources probe a closed local port."""
    monkeypatch.setenv("OOPGIS_OSM_PROBE", "127.0.0.1:9")
