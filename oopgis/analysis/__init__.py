"""Analysis of sweep results (paper §4.5, §6, Appendix A1).

Robust regression, random forests, ZINB, stochastic ordering, figures, the paper-findings table
and the report.
"""

from __future__ import annotations

from .data import Study, load_study, make_study
from .findings import findings_table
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
from .report import analyse_study, build_report
from .variants import variant_fit
from .zinb import ZINBResult, zinb

__all__ = [
    "Dominance",
    "ForestResult",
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
    "findings_table",
    "load_study",
    "make_study",
    "prob_less",
    "random_forest",
    "robust_regression",
    "second_order_terms",
    "variability",
    "variant_fit",
    "zinb",
]
