"""Shared test fixtures, on the repository's data folder (``data/``, see ``helpers.py``)."""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import OOPGIS, build_plugin, data_file, qgis_profile


@pytest.fixture
def lee_county() -> Path:
    """The Lee County, Alabama boundary (US Census outline, EPSG:4326 GeoJSON)."""
    return data_file("boundaries/lee_county_al.geojson")


@pytest.fixture(scope="session")
def plugin_path(tmp_path_factory) -> Path:
    """A ``QGIS_PLUGINPATH`` folder holding the built plugin (``build_zip.py --dir``)."""
    root = tmp_path_factory.mktemp("qgis_plugins")
    build_plugin(root)
    return root


@pytest.fixture(scope="module")
def qgis(tmp_path_factory, plugin_path) -> dict:
    """Environment of a private headless QGIS profile with the plugin enabled.

    The oopgis command passes through ``OOPGIS_COMMAND``. Without qgis_process the test skips,
    or fails when ``CI`` is set.
    """
    home = tmp_path_factory.mktemp("qgis_home")
    return qgis_profile(home, plugin_path, OOPGIS_COMMAND=OOPGIS)


@pytest.fixture(autouse=True)
def _osm_hosts_unreachable(monkeypatch):
    """Tests never touch the network: the online OSM sources probe a closed local port."""
    monkeypatch.setenv("OOPGIS_OSM_PROBE", "127.0.0.1:9")


#: The longest files, longest first (measured with ``--durations``). ``--dist loadfile`` hands
#: a worker a whole file at a time, in collection order (``--no-loadscope-reorder`` keeps it):
#: started first, a long file runs beside the many short ones instead of alone at the end
#: while the other worker idles. A file missing here only runs in its usual place.
LONGEST_FIRST = (
    "test_qgis_plugin.py",
    "test_wheel.py",  # builds the kernels too when nothing is built yet
    "test_docs.py",
    "test_plugin_empty_options.py",
    "test_plugin_fit_compare_optimize.py",
    "test_fit_coverage.py",
    "test_sweep_run.py",
    "test_osm_fast.py",
    "test_optimize.py",
    "test_osmnx_roundtrip.py",
    "test_analysis.py",
    "test_reproduction.py",
    "test_interrupts.py",
    "test_webmap.py",
    "test_plugin_dialogs.py",
    "test_what_if.py",
    "test_point_processes.py",
    "test_cli_fit.py",
    "test_analysis_notebook.py",
    "test_qgis_lattice.py",
    "test_determinism.py",
    "test_qgis_desktop.py",
)


def pytest_collection_modifyitems(config, items):
    """Put the files of :data:`LONGEST_FIRST` first, in its order (a file's tests keep theirs)."""
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))
