"""oopgis: adversarial obstacle placement and Reset Disambiguation routing for GIS."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from . import datasets, errors
from .incidence import Incidence, incidence
from .network import Network
from .obstacles import Composition, ObstacleField, SensorModel, sample_field
from .policies import Traversal, clairvoyant, optimistic, reset_disambiguation
from .processes import MaternCluster, PointProcess, Poisson, Strauss, Thomas, Uniform
from .scenarios import LatticeScenario, Scenario, load_scenario, paper_scenario
from .sources import lattice
from .summaries import envelope, kest, lest
from .window import Window

try:
    __version__ = version("oopgis")
except PackageNotFoundError:  # pragma: no cover - a checkout on sys.path, not installed
    __version__ = "0+unknown"

__all__ = [
    "Composition",
    "Incidence",
    "LatticeScenario",
    "MaternCluster",
    "Network",
    "ObstacleField",
    "PointProcess",
    "Poisson",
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
    "incidence",
    "kest",
    "lattice",
    "lest",
    "load_scenario",
    "optimistic",
    "paper_scenario",
    "reset_disambiguation",
    "sample_field",
]
