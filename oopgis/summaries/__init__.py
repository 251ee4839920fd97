"""Second-order summary functions (K, L, pair correlation) and simulation envelopes.

One import path per summary: everything public is importable from ``oopgis.summaries``.
The estimators (:func:`kest`, :func:`lest`, :func:`pcf`, :func:`k_isotropic`) live in
:mod:`~oopgis.summaries.estimators`, the closed forms of the models in
:mod:`~oopgis.summaries.theory` and :func:`envelope` in :mod:`~oopgis.summaries.envelope`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import attach
from ._common import MAX_EDGE_WEIGHT, N_R, as_points, rmax_rule

if TYPE_CHECKING:
    from .envelope import envelope
    from .estimators import close_pairs, k_isotropic, kest, lest, pcf
    from .theory import k_matern_cluster, k_poisson, k_thomas

#: Where each summary lives: imported on first use (PEP 562), so that a sampler or a route
#: does not load scipy.spatial and pandas for the estimators it does not call.
_LAZY = {
    "envelope": ".envelope",
    **dict.fromkeys(("close_pairs", "k_isotropic", "kest", "lest", "pcf"), ".estimators"),
    **dict.fromkeys(("k_matern_cluster", "k_poisson", "k_thomas"), ".theory"),
}

__all__ = [
    "MAX_EDGE_WEIGHT",
    "N_R",
    "as_points",
    "close_pairs",
    "envelope",
    "k_isotropic",
    "k_matern_cluster",
    "k_poisson",
    "k_thomas",
    "kest",
    "lest",
    "pcf",
    "rmax_rule",
]


__getattr__, __dir__ = attach(__name__, _LAZY, __all__)
