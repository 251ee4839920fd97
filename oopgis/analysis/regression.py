"""Second-order robust regression with backward elimination, against OLS.

Huber M-estimation, the ``MASS::rlm`` analogue (paper §4.5.1, Appendix A1 eqs. A1–A12).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .._optional import require
from ..errors import AnalysisError
from .data import check_varying, subsample

__all__ = [
    "Z_CRIT",
    "RegressionResult",
    "Term",
    "robust_regression",
    "second_order_terms",
]


#: Two-sided 5 % normal critical value used by the elimination rule.
Z_CRIT = 1.959963984540054


@dataclass(frozen=True)
class Term:
    """A model term: a product of predictor columns (``("d", "d")`` is d², ``("d",)`` is d)."""

    factors: tuple[str, ...]

    @property
    def name(self) -> str:
        """Name of the term in tables: ``d``, ``d^2`` or ``d:gamma``."""
        f = self.factors
        if len(f) == 1:
            return f[0]
        if len(f) == 2 and f[0] == f[1]:
            return f"{f[0]}^2"
        return ":".join(f)

    def values(self, frame: pd.DataFrame) -> np.ndarray:
        """Return the term's values on the rows of ``frame`` (the product of its columns)."""
        out = np.ones(len(frame))
        for c in self.factors:
            out = out * frame[c].to_numpy(dtype=np.float64)
        return out

    def contains(self, other: Term) -> bool:
        """Whether ``other`` is a lower-order term marginal to this one."""
        return len(other.factors) < len(self.factors) and set(other.factors) <= set(self.factors)


def second_order_terms(predictors: list[str]) -> list[Term]:
    """List the terms of the full second-order model of ``predictors`` (paper eq. 4.1).

    Parameters
    ----------
    predictors : list of str
        Predictor columns.

    Returns
    -------
    list of Term
        The linear terms, then the squares, then every two-way interaction (in the order of
        ``predictors``); no intercept.
    """
    lin = [Term((p,)) for p in predictors]
    sq = [Term((p, p)) for p in predictors]
    inter = [Term((a, b)) for a, b in itertools.combinations(predictors, 2)]
    return lin + sq + inter


@dataclass(frozen=True)
class RegressionResult:
    """A fitted robust (Huber) second-order model after backward elimination.

    Attributes
    ----------
    response : str
        ``"cost"`` or ``"log(cost)"``.
    predictors : list of str
    coefficients : pandas.DataFrame
        ``term``, ``estimate``, ``se``, ``t`` of the final robust fit (intercept first).
    dropped : list of str
        Terms eliminated, in order.
    ols_rse : float
        Residual standard error of the OLS fit of the same final terms, √(RSS / (n − p)).
    robust_rse : float
        The robust fit's scale (normalised MAD of the residuals, as ``rlm`` reports).
    n : int
        Rows used.
    n_total : int
        Rows available.
    rule : str
        The elimination rule in words.
    """

    response: str
    predictors: list[str]
    coefficients: pd.DataFrame
    dropped: list[str]
    ols_rse: float
    robust_rse: float
    n: int
    n_total: int
    rule: str
    iterations: int = 0
    notes: list[str] = field(default_factory=list)

    def equation(self, *, digits: int = 4) -> str:
        """Format the fitted model as a formula, e.g. ``C = 99.27 − 4.21 γ + ...``.

        Parameters
        ----------
        digits : int
            Significant digits of each coefficient.

        Returns
        -------
        str
            ``C = ...`` (``log C = ...`` for a log response) with the paper's symbols.
        """
        from .data import symbol

        parts = []
        for term, est in zip(
            self.coefficients["term"], self.coefficients["estimate"], strict=False
        ):
            if term == "(Intercept)":
                parts.append(f"{est:.{digits}g}")
                continue
            name = term
            for col in sorted(self.predictors, key=len, reverse=True):
                name = name.replace(col, symbol(col))
            name = name.replace(":", "·")
            sign = "−" if est < 0 else "+"
            parts.append(f"{sign} {abs(est):.{digits}g} {name}")
        lhs = "log C" if self.response.startswith("log") else "C"
        return f"{lhs} = " + " ".join(parts)

    def summary(self) -> dict:
        """Return a JSON-ready summary of the fit: its terms and equation, not the coefficients."""
        return {
            "response": self.response,
            "predictors": list(self.predictors),
            "terms": self.coefficients["term"].tolist(),
            "dropped": list(self.dropped),
            "ols_rse": self.ols_rse,
            "robust_rse": self.robust_rse,
            "n": self.n,
            "n_total": self.n_total,
            "rule": self.rule,
            "equation": self.equation(),
        }


def _design_matrix(frame: pd.DataFrame, terms: list[Term]) -> np.ndarray:
    return np.column_stack([np.ones(len(frame))] + [t.values(frame) for t in terms])


def _fit_rlm(y: np.ndarray, x: np.ndarray, *, maxiter: int):
    import gc
    import warnings

    sm = require("statsmodels.api", extra="analysis", feature="the robust regression")
    from statsmodels.tools.sm_exceptions import ConvergenceWarning

    # column scaling only conditions the IRLS; estimates are mapped back exactly
    scale = np.abs(x).max(axis=0)
    scale[scale == 0] = 1.0
    model = sm.RLM(y, x / scale, M=sm.robust.norms.HuberT(t=1.345))
    # Each IRLS step leaves a reference cycle (statsmodels' Bunch) over an n x p weighted copy
    # of x, freed only by a collection, and the fit's model and results refer to each other:
    # left to the default thresholds, a 100,000-row fit held 80 copies (1.2 GB). So the
    # collector runs often during the fit, over this fit's objects only (the rest frozen).
    gc.collect()
    gc.freeze()
    thresholds = gc.get_threshold()
    gc.set_threshold(50, 1, 1)
    try:
        with warnings.catch_warnings():
            # an exact fit (e.g. C = L + c·N_dis with L constant) has scale 0; its estimates
            # are exact, and robust_regression notes it
            warnings.simplefilter("ignore", ConvergenceWarning)
            res = model.fit(maxiter=maxiter, tol=1e-8, scale_est="mad", conv="coefs")
        params = res.params / scale
        bse = res.bse / scale
        iters = int(getattr(res, "fit_history", {}).get("iteration", 0))
        out = params, bse, float(res.scale), iters
        del model, res
        gc.collect()
    finally:
        gc.set_threshold(*thresholds)
        gc.unfreeze()
    return out


# mirrors MASS::rlm (Huber weights, maxiter), then backward elimination as stats::step
def robust_regression(
    frame: pd.DataFrame,
    predictors: list[str],
    *,
    response: str = "cost",
    log: bool = False,
    eliminate: bool = True,
    hierarchy: bool = True,
    max_rows: int | None = 100_000,
    seed: int = 0,
    maxiter: int = 100,
) -> RegressionResult:
    """Fit the paper's second-order robust model with Huber weights and backward elimination.

    The full model has an intercept, every predictor, its square and every two-way
    interaction. Elimination rule: refit, and while some term has ``|t| < 1.96`` (two-sided 5 %),
    drop the one with the smallest ``|t|`` — with ``hierarchy=True`` only among terms that no
    remaining higher-order term contains (a main effect stays while its square or an
    interaction with it stays). The paper's own selections sometimes break hierarchy (eq. A5
    keeps n_T² without n_T); ``hierarchy=False`` allows that.

    Parameters
    ----------
    frame : pandas.DataFrame
        Trial rows.
    predictors : list of str
        Predictor columns (at least one, each varying).
    response : str
        Response column (default ``cost``, i.e. C).
    log : bool
        Model log C instead of C.
    eliminate : bool
        Run backward elimination (default) or keep the full model.
    hierarchy : bool
        Respect marginality when eliminating.
    max_rows : int or None
        Fit on a seeded uniform subsample of at most this many trial rows (``None``: all).
        Huber IRLS on the 330,000 rows of a full study is slow per fit, and backward
        elimination refits many times; 100,000 rows keep the standard errors far below the
        effects (timings: ``benchmarks/RESULTS.md``, "Analysis").
    seed : int
        Seed of the subsample.
    maxiter : int
        IRLS iterations per fit.

    Returns
    -------
    RegressionResult

    Raises
    ------
    oopgis.errors.AnalysisError
        When a predictor or the response is missing or constant, or costs are not positive
        with ``log=True``.
    """
    for c in [*predictors, response]:
        if c not in frame:
            msg = f"robust regression needs the column {c!r}, which is missing"
            raise AnalysisError(msg)
    check_varying(frame, predictors, what="robust regression")
    sub, notes = subsample(frame, max_rows, seed)
    y = sub[response].to_numpy(dtype=np.float64)
    if log:
        if np.any(y <= 0):
            msg = f"log({response}) needs positive values"
            raise AnalysisError(msg)
        y = np.log(y)
    terms = second_order_terms(list(predictors))
    # a square of a two-level predictor is collinear with it: leave it out
    terms = [t for t in terms if not (len(set(t.factors)) == 1 and len(t.factors) == 2
                                      and sub[t.factors[0]].nunique() < 3)]  # fmt: skip
    dropped: list[str] = []
    # terms collinear with earlier ones (e.g. a product of two-level predictors) are left out
    kept: list[Term] = []
    for t in terms:
        x = _design_matrix(sub, [*kept, t])
        x = x / np.maximum(np.abs(x).max(axis=0), 1e-300)
        if np.linalg.matrix_rank(x) == x.shape[1]:
            kept.append(t)
        else:
            notes.append(f"{t.name} is collinear with lower terms and was left out")
    terms = kept
    iters = 0
    while True:
        x = _design_matrix(sub, terms)
        params, bse, scale, iters = _fit_rlm(y, x, maxiter=maxiter)
        with np.errstate(divide="ignore", invalid="ignore"):
            tvals = params / bse
        if not eliminate or not terms:
            break
        cands = []
        for i, t in enumerate(terms):
            if hierarchy and any(o.contains(t) for o in terms if o is not t):
                continue
            if abs(tvals[i + 1]) < Z_CRIT or not np.isfinite(tvals[i + 1]):
                cands.append((abs(tvals[i + 1]) if np.isfinite(tvals[i + 1]) else -1.0, i))
        if not cands:
            break
        _, worst = min(cands)
        dropped.append(terms[worst].name)
        terms = terms[:worst] + terms[worst + 1 :]
    if scale == 0.0:
        notes.append("the final fit is exact (robust scale 0): C is a linear function of the terms")
    x = _design_matrix(sub, terms)
    beta, *_ = np.linalg.lstsq(x, y, rcond=None)
    rss = float(np.sum((y - x @ beta) ** 2))
    ols_rse = float(np.sqrt(rss / max(len(y) - x.shape[1], 1)))
    coefs = pd.DataFrame(
        {
            "term": ["(Intercept)"] + [t.name for t in terms],
            "estimate": params,
            "se": bse,
            "t": tvals,
            "ols_estimate": beta,
        }
    )
    rule = (
        "backward elimination: drop the term with the smallest |t| while some |t| < 1.96"
        + (", respecting hierarchy" if hierarchy else "")
        if eliminate
        else "no elimination (full second-order model)"
    )
    return RegressionResult(
        response=f"log({response})" if log else response,
        predictors=list(predictors),
        coefficients=coefs,
        dropped=dropped,
        ols_rse=ols_rse,
        robust_rse=scale,
        n=len(y),
        n_total=len(frame),
        rule=rule,
        iterations=iters,
        notes=notes,
    )
