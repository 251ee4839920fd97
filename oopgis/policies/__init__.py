"""Traversal policies on (Network, ObstacleField, source, target): RD and baselines."""

from __future__ import annotations

from .base import REACHED, UNREACHABLE, Traversal, TraversalFrames
from .rd import LatticeRD, clairvoyant, optimistic, reset_disambiguation

POLICIES = {"rd": reset_disambiguation, "optimistic": optimistic, "clairvoyant": clairvoyant}

__all__ = [
    "POLICIES",
    "LatticeRD",
    "REACHED",
    "UNREACHABLE",
    "Traversal",
    "TraversalFrames",
    "clairvoyant",
    "optimistic",
    "reset_disambiguation",
]
