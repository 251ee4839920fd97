"""The findings table: each of the paper's claims beside what these results say."""

from __future__ import annotations

import pandas as pd

from ...analysis.data import Study
from ._rows import _find
from .others import (
    _composition_findings,
    _matern_findings,
    _radius_findings,
    _true_share_findings,
    _unanswered_findings,
)
from .strauss import _strauss_findings

__all__ = ["findings_table"]


def findings_table(studies: list[Study], analyses: dict[str, dict]) -> pd.DataFrame:
    """Hold the paper's quantitative claims against the given studies.

    Every quantitative claim of the abstract, Table "optimal strategies", §4.1–§4.6 and §6
    gets a row with the paper's value, ours and a verdict; claims that no study can answer
    say ``not in these results``.

    Parameters
    ----------
    studies : list of Study
        The studies of the report. The Strauss claims use the first Strauss study of each
        composition that varies ``d`` and ``gamma``; the clustering claims every Matérn study
        that varies ``kappa`` and ``r0``; the true-share claims every study that varies
        ``true_share``; the composition ordering the first pattern with at least two
        compositions.
    analyses : dict
        Per study name, the fitted models (``regression``, ``forest``, ``forest_ndis``,
        ``zinb``), as :func:`oopgis.analysis.report.analyse_study` returns them.

    Returns
    -------
    pandas.DataFrame
        Columns ``source``, ``claim``, ``paper``, ``ours``, ``verdict``, ``study``, ``note``.
    """
    strauss = {c: _find(studies, "strauss", c, need=("d", "gamma")) for c in
               ("false", "true", "mixed")}  # fmt: skip
    mat = [s for s in studies if s.pattern == "matern" and {"kappa", "r0"} <= set(s.varying)]
    ratio = [s for s in studies if "true_share" in s.varying]
    rows = [
        *_strauss_findings(strauss, analyses),
        *_matern_findings(mat),
        *_true_share_findings(ratio),
        *_composition_findings(studies),
        *_unanswered_findings(mat, strauss["mixed"], ratio),
        *_radius_findings(studies),
    ]
    return pd.DataFrame(rows)
