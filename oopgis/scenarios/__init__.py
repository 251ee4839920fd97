"""Scenarios: a network, endpoints, an insertion window and obstacle defaults.

The paper's lattice (:func:`paper_scenario`), real networks (:func:`real_scenario` over
:func:`load_network`, options in :class:`WindowOptions` and :mod:`oopgis.sources.options`),
the window builders they use, and the case-study files shipped with oopgis, loaded by name
(:func:`load_scenario`).
"""

from __future__ import annotations

from .base import Scenario
from .files import CaseStudy, load_scenario
from .lattice import LatticeScenario, paper_scenario
from .options import WindowOptions
from .real import NETWORK_KEYS, SOURCES, load_network, load_network_from_mapping, real_scenario
from .windows import (
    check_window,
    on_network,
    shortest_path_line,
    window_around_path,
    window_from_file,
    window_homothetic,
)

__all__ = [
    "NETWORK_KEYS",
    "SOURCES",
    "CaseStudy",
    "LatticeScenario",
    "Scenario",
    "WindowOptions",
    "check_window",
    "load_network",
    "load_network_from_mapping",
    "load_scenario",
    "on_network",
    "paper_scenario",
    "real_scenario",
    "shortest_path_line",
    "window_around_path",
    "window_from_file",
    "window_homothetic",
]
