"""oopgis: adversarial obstacle placement and Reset Disambiguation routing for GIS."""

from __future__ import annotations

from . import errors
from .network import Network
from .obstacles import Composition, Incidence, ObstacleField, SensorModel, incidence, sample_field
from .policies import Traversal, clairvoyant, optimistic, reset_disambiguation
from .processes import MaternCluster, PointProcess, Poisson, Strauss, Thomas, Uniform
from .scenario import Scenario
from .sources.lattice import LatticeScenario, lattice, paper_scenario
from .summaries import envelope, kest, lest
from .window import Window

__version__ = "0.1.0"

__all__ = [
    "Composition",
    "MaternCluster",
    "Strauss",
    "Thomas",
    "envelope",
    "kest",
    "lest",
    "MaternCluster",
    "Strauss",
    "Thomas",
    "envelope",
    "kest",
    "lest",
    "Incidence",
    "LatticeScenario",
    "Network",
    "ObstacleField",
    "PointProcess",
    "Poisson",
    "Scenario",
    "SensorModel",
    "Traversal",
    "Uniform",
    "Window",
    "__version__",
    "clairvoyant",
    "errors",
    "incidence",
    "lattice",
    "optimistic",
    "paper_scenario",
    "reset_disambiguation",
    "sample_field",
]
