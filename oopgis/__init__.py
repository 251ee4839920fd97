"""oopgis: adversarial obstacle placement and Reset Disambiguation routing for GIS."""

# ruff: noqa: E402 - the imports follow the interrupt guard

from __future__ import annotations

from ._interrupt import guard_command_start

# the oopgis command only: Ctrl-C while it imports (seconds) is a quiet exit, not a traceback
guard_command_start("oopgis", message="oopgis: interrupted")

from . import datasets, errors
from ._version import __version__
from .incidence import Incidence, incidence
from .network import Network
from .obstacles import Composition, ObstacleField, SensorModel, sample_field
from .policies import Traversal, clairvoyant, optimistic, reset_disambiguation
from .processes import MaternCluster, PointProcess, Poisson, Strauss, Thomas, Uniform, fit
from .scenarios import LatticeScenario, Scenario, load_scenario, paper_scenario
from .sources import (
    lattice,
    network_from_bbox,
    network_from_graphml,
    network_from_lines,
    network_from_osm_file,
    network_from_place,
    network_from_point,
    network_from_polygon,
    network_from_raster,
)
from .summaries import envelope, kest, lest
from .window import Window

__all__ = [
    "Composition",
    "Incidence",
    "LatticeScenario",
    "MaternCluster",
    "Network",
    "ObstacleField",
    "PointProcess",
    "Poisson",
    "RunResult",
    "Scenario",
    "SensorModel",
    "Strauss",
    "Thomas",
    "Traversal",
    "Uniform",
    "Window",
    "__version__",
    "clairvoyant",
    "datasets",
    "envelope",
    "errors",
    "fit",
    "incidence",
    "kest",
    "lattice",
    "lest",
    "load_scenario",
    "network_from_bbox",
    "network_from_graphml",
    "network_from_lines",
    "network_from_osm_file",
    "network_from_place",
    "network_from_point",
    "network_from_polygon",
    "network_from_raster",
    "optimistic",
    "paper_scenario",
    "reset_disambiguation",
    "run",
    "sample_field",
]


def __getattr__(name: str) -> object:
    """Import the front door (:func:`run`, :class:`RunResult`) on first use, not at import."""
    if name in ("run", "RunResult"):
        from . import api

        return getattr(api, name)
    msg = f"module 'oopgis' has no attribute {name!r}"
    raise AttributeError(msg)
