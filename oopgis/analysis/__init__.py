"""Analysis of sweep results (paper §4.5, §6, Appendix A1).

Robust regression, random forests, ZINB, stochastic ordering, figures and the report. Nothing
here imports the paper: its reference numbers and claims are :mod:`oopgis.reproduction`, whose
findings ``oopgis analyze`` hands to :func:`build_report`.
"""

from __future__ import annotations

from .data import Study, load_study, make_study
from .forest import ForestResult, random_forest
from .ordering import (
    Dominance,
    ProbLess,
    dkw_epsilon,
    dominance,
    dominance_chain,
    ecdf,
    prob_less,
    variability,
)
from .regression import RegressionResult, robust_regression, second_order_terms
from .report import FindingsHook, ModelOptions, PairsHook, analyse_study, build_report
from .zinb import ZINBResult, zinb

__all__ = [
    "Dominance",
    "FindingsHook",
    "ForestResult",
    "ModelOptions",
    "PairsHook",
    "ProbLess",
    "RegressionResult",
    "Study",
    "ZINBResult",
    "analyse_study",
    "build_report",
    "dkw_epsilon",
    "dominance",
    "dominance_chain",
    "ecdf",
    "load_study",
    "make_study",
    "prob_less",
    "random_forest",
    "robust_regression",
    "second_order_terms",
    "variability",
    "zinb",
]
