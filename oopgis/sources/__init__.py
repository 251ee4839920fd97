"""Network sources: the paper's lattice (and, in their modules, OSM and rasters)."""

from __future__ import annotations

from .lattice import LatticeScenario, lattice, paper_scenario

__all__ = ["LatticeScenario", "lattice", "paper_scenario"]
