"""The rows of the findings table: verdicts, tolerances, the studies a finding needs."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...analysis.data import Study
from ...analysis.ordering import ProbLess, prob_less

__all__ = ["NEEDS_TRIALS", "NOT_HERE", "PAPER_A1", "PAPER_RADIUS", "TOLERANCE"]


NOT_HERE = "not in these results"
#: Verdict of a claim that needs trial rows when the studies were read from cell summaries.
NEEDS_TRIALS = "needs the trial rows (per-cell summaries given)"
#: Paper §4.3 (Fig. radius_comparison): total cost, fixed r = 4.5 vs radii {3, 4.5, 6, 7.5}.
PAPER_RADIUS = {"fixed": 109.77, "heterogeneous": 114.63}
#: Relative tolerance for "agrees" on a numeric claim.
TOLERANCE = 0.25

#: Paper's eq. (A1) (= eq. 4.2), false obstacles, Strauss, terms in our column names.
PAPER_A1 = {
    "(Intercept)": 99.270, "gamma": -4.21, "d": 0.33, "n_false": 0.1897, "gamma^2": 1.68,
    "d^2": -0.025, "n_false^2": 0.0006, "d:gamma": 0.365, "n_false:d": -0.0064,
}  # fmt: skip


def _row(source, claim, paper, ours, verdict, study="", note=""):
    return {"source": source, "claim": claim, "paper": paper, "ours": ours,
            "verdict": verdict, "study": study, "note": note}  # fmt: skip


def _finite(*values: object) -> bool:
    """Whether every value is a finite number: a comparison with NaN gives no verdict."""
    try:
        return all(bool(np.isfinite(float(v))) for v in values)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return False


def _enough(samples: dict) -> bool:
    """Whether every sample has the two finite values an ordering test needs."""
    return all(np.isfinite(np.asarray(v, dtype=np.float64)).sum() >= 2 for v in samples.values())


def _unavailable(source, claim, paper, study="", why=""):
    """Return the row of a claim these results cannot answer (a comparison without data)."""
    return _row(source, claim, paper, NOT_HERE, NOT_HERE, study, why)


def _num_verdict(ours: float, paper: float, *, unit: str = "", tol: float = TOLERANCE) -> str:
    if not _finite(ours, paper):
        return NOT_HERE
    diff = ours - paper
    ok = abs(diff) <= tol * abs(paper)
    return f"{'agrees' if ok else 'differs'} ({diff:+.3g}{unit}; {100 * diff / paper:+.0f} %)"


def _find(studies: list[Study], pattern: str, composition: str | None = None, *, need=()):
    for s in studies:
        if s.pattern == pattern and (composition is None or s.composition == composition):
            if all(c in s.varying for c in need):
                return s
    return None


def _count_col(s: Study) -> str:
    c = s.count_column
    return c if c in s.rows else "n_o"


def _means(s: Study, keys: list[str]) -> pd.Series:
    return s.rows.groupby(keys)["cost"].mean()


def _conjecture_prob(rows: pd.DataFrame, col: str, sym: str, a, b, claim: str, study: str
                     ) -> ProbLess | dict:  # fmt: skip
    """Return ``P(W_a ≤ W_b)`` of the costs at ``col == a`` and ``col == b`` (a §6.4 conjecture).

    Without two reached trials on each side, return instead the row saying so (``sym`` names
    ``col`` there and in the labels).
    """
    xa = rows.loc[rows[col] == a, "cost"].to_numpy(np.float64)
    xb = rows.loc[rows[col] == b, "cost"].to_numpy(np.float64)
    if min(np.isfinite(xa).sum(), np.isfinite(xb).sum()) < 2:
        return _unavailable(
            "§6.4 conjecture",
            claim,
            "> 0.5",
            study,
            f"needs two reached trials at {sym} = {a:g} and at {sym} = {b:g}",
        )
    return prob_less(xa, xb, labels=(f"{sym}={a:g}", f"{sym}={b:g}"))
