"""Spatial point processes as small frozen models with ``.sample(window, rng) -> (k, 2)``.

Uniform (binomial) and Poisson (:mod:`.base`), Strauss (:mod:`.strauss`, compiled chains in a
private module), Matérn cluster and Thomas (:mod:`.cluster`), and the registry of named
patterns (:mod:`.registry`). Second-order summaries are re-exported from
:mod:`oopgis.summaries`, beside the processes they diagnose.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import attach
from .registry import (
    CLUSTER_PATTERNS,
    COUNT_PATTERNS,
    PATTERNS,
    PatternSpec,
    get_pattern,
    process_from_name,
)

if TYPE_CHECKING:
    from ..summaries import (
        close_pairs,
        envelope,
        k_matern_cluster,
        k_poisson,
        k_thomas,
        kest,
        lest,
        pcf,
    )
    from .base import MAX_POINTS, Pattern, PointProcess, Poisson, Uniform, uniform_points
    from .cluster import ClusterProcess, MaternCluster, Thomas
    from .strauss import STRAUSS_SWEEPS, STRAUSS_SWEEPS_HARD_CORE, Strauss

#: Where each name lives: imported on first use (PEP 562), so that the registry (the CLI's
#: help, the plugin) is read without importing numba, scipy or the compiled samplers.
_LAZY = {
    **dict.fromkeys(
        ("close_pairs", "envelope", "k_matern_cluster", "k_poisson", "k_thomas", "kest", "lest",
         "pcf"),
        "..summaries",
    ),
    **dict.fromkeys(
        ("MAX_POINTS", "Pattern", "PointProcess", "Poisson", "Uniform", "uniform_points"), ".base"
    ),
    **dict.fromkeys(("ClusterProcess", "MaternCluster", "Thomas"), ".cluster"),
    **dict.fromkeys(("STRAUSS_SWEEPS", "STRAUSS_SWEEPS_HARD_CORE", "Strauss"), ".strauss"),
}  # fmt: skip

__all__ = [
    "CLUSTER_PATTERNS",
    "COUNT_PATTERNS",
    "MAX_POINTS",
    "PATTERNS",
    "STRAUSS_SWEEPS",
    "STRAUSS_SWEEPS_HARD_CORE",
    "ClusterProcess",
    "MaternCluster",
    "Pattern",
    "PatternSpec",
    "PointProcess",
    "Poisson",
    "Strauss",
    "Thomas",
    "Uniform",
    "close_pairs",
    "envelope",
    "get_pattern",
    "k_matern_cluster",
    "k_poisson",
    "k_thomas",
    "kest",
    "lest",
    "pcf",
    "process_from_name",
    "uniform_points",
]


__getattr__, __dir__ = attach(__name__, _LAZY, __all__)
