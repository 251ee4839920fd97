"""oopgis: adversarial obstacle placement and Reset Disambiguation routing for GIS."""

# ruff: noqa: E402 - the imports follow the interrupt guard

from __future__ import annotations

from ._interrupt import guard_command_start

# the oopgis command only: Ctrl-C while it imports (seconds) is a quiet exit, not a traceback
guard_command_start("oopgis", message="oopgis: interrupted")

import sys
import types
from typing import TYPE_CHECKING

from . import datasets, errors
from ._lazy import attach
from ._version import __version__

if TYPE_CHECKING:  # what the names below are, for type checkers and editors
    from .api import RunResult, run
    from .incidence import Incidence, incidence
    from .network import Network
    from .obstacles import Composition, ObstacleField, SensorModel, sample_field
    from .policies import Traversal, clairvoyant, optimistic, reset_disambiguation
    from .processes import MaternCluster, PointProcess, Poisson, Strauss, Thomas, Uniform, fit
    from .scenarios import LatticeScenario, Scenario, load_scenario, paper_scenario
    from .sources import (  # type: ignore[no-redef]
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

#: Where each name of the front door lives: imported on first use (PEP 562), so that
#: ``import oopgis`` and ``oopgis --help`` load no numba, pandas, shapely or scipy.
_LAZY = {
    "run": "api",
    "RunResult": "api",
    "Incidence": "incidence",
    "incidence": "incidence",
    "Network": "network",
    "Composition": "obstacles",
    "ObstacleField": "obstacles",
    "SensorModel": "obstacles",
    "sample_field": "obstacles",
    "Traversal": "policies",
    "clairvoyant": "policies",
    "optimistic": "policies",
    "reset_disambiguation": "policies",
    "MaternCluster": "processes",
    "PointProcess": "processes",
    "Poisson": "processes",
    "Strauss": "processes",
    "Thomas": "processes",
    "Uniform": "processes",
    "fit": "processes",
    "LatticeScenario": "scenarios",
    "Scenario": "scenarios",
    "load_scenario": "scenarios",
    "paper_scenario": "scenarios",
    "lattice": "sources",
    "network_from_bbox": "sources",
    "network_from_graphml": "sources",
    "network_from_lines": "sources",
    "network_from_osm_file": "sources",
    "network_from_place": "sources",
    "network_from_point": "sources",
    "network_from_polygon": "sources",
    "network_from_raster": "sources",
    "envelope": "summaries",
    "kest": "summaries",
    "lest": "summaries",
    "Window": "window",
}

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


__getattr__, __dir__ = attach(__name__, {k: f".{v}" for k, v in _LAZY.items()}, __all__)


class _FrontDoor(types.ModuleType):
    """The package module, keeping :func:`incidence` the function, not the submodule.

    Importing the submodule ``oopgis.incidence`` binds it as the package's attribute; the
    front door's ``oopgis.incidence`` is the function of that module, as it was when the
    package imported it eagerly.
    """

    def __setattr__(self, name: str, value: object) -> None:
        if name == "incidence" and isinstance(value, types.ModuleType):
            value = value.incidence
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _FrontDoor
