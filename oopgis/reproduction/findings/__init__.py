"""The paper's quantitative claims held against measured studies.

The claims of the abstract, Table "optimal strategies", §4.1–§4.6 and §6, each with the paper's
value, ours, and a verdict: the Strauss studies in :mod:`.strauss`, the Matérn, true-share,
composition and radius studies in :mod:`.others`, assembled by :func:`findings_table`.
"""

from __future__ import annotations

from ._rows import NEEDS_TRIALS, NOT_HERE, PAPER_A1, PAPER_RADIUS, TOLERANCE
from .others import radius_pairs
from .table import findings_table

__all__ = [
    "NEEDS_TRIALS",
    "NOT_HERE",
    "PAPER_A1",
    "PAPER_RADIUS",
    "TOLERANCE",
    "findings_table",
    "radius_pairs",
]
