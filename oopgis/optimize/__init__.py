"""Placement search: the parameters (or centres) that maximise the navigator's cost, certified.

:mod:`.space` (search ranges), :mod:`.evaluate` (problems and replications under common random
numbers), :mod:`.search` (optuna studies: batches, successive halving, resumable storage),
:mod:`.certify` (fresh common replications, paired bootstrap intervals, the navigator's side)
and :mod:`.free` (centres placed directly).
"""

from __future__ import annotations

from .certify import (
    Certificate,
    bootstrap_interval,
    certify,
    certify_placement,
    navigator_regret,
    paired_difference,
)
from .evaluate import COLUMNS, OBJECTIVES, Problem, objective_value, parse_objective
from .free import FREE_METHODS, FreeMoves, FreeResult, optimize_free, pattern_start
from .search import SAMPLERS, Evaluator, SearchResult, SearchSettings, run_search, storage_url
from .space import Range, SearchSpace, parse_search

__all__ = [
    "COLUMNS",
    "FREE_METHODS",
    "OBJECTIVES",
    "SAMPLERS",
    "Certificate",
    "Evaluator",
    "FreeMoves",
    "FreeResult",
    "Problem",
    "Range",
    "SearchResult",
    "SearchSettings",
    "SearchSpace",
    "bootstrap_interval",
    "certify",
    "certify_placement",
    "navigator_regret",
    "objective_value",
    "optimize_free",
    "paired_difference",
    "parse_objective",
    "parse_search",
    "pattern_start",
    "run_search",
    "storage_url",
]
