"""Zero-inflated negative binomial models of the number of disambiguations N_dis (paper §4.5.3)."""

from __future__ import annotations

import gc
import warnings
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy import stats

from .._optional import require
from ..errors import AnalysisError
from .data import check_varying, subsample

__all__ = [
    "ALPHA_MIN",
    "ZINBResult",
    "zinb",
]


@dataclass(frozen=True)
class ZINBResult:
    """A fitted ZINB (NB2 count part, logit zero-inflation part), coefficients on the raw scale.

    Attributes
    ----------
    count, inflation : list of str
        Predictors of the count part and of the zero-inflation (logit) part.
    coefficients : pandas.DataFrame
        ``part`` (``count``, ``zero`` or ``dispersion``), ``term``, ``estimate``, ``se``, ``z``,
        ``p`` — like ``summary(pscl::zeroinfl(...))``; ``dispersion`` is statsmodels' α = 1/θ.
    llf, llf_null : float
        Log-likelihoods of the model and of the intercept-only ZINB.
    lr_stat, lr_df, lr_p : float
        Likelihood-ratio test against the intercept-only model (χ² with ``lr_df`` df).
    converged : bool
    n, n_total : int
    """

    count: list[str]
    inflation: list[str]
    coefficients: pd.DataFrame
    llf: float
    llf_null: float
    lr_stat: float
    lr_df: int
    lr_p: float
    converged: bool
    n: int
    n_total: int
    notes: list[str] = field(default_factory=list)

    def coef(self, part: str, term: str) -> float:
        """Return one estimate, e.g. ``coef("count", "gamma")``."""
        row = self.coefficients[
            (self.coefficients["part"] == part) & (self.coefficients["term"] == term)
        ]
        return float(row["estimate"].iloc[0])

    def summary(self) -> dict:
        """Return a JSON-ready summary of the fit (without the coefficient table)."""
        return {
            "count": list(self.count),
            "inflation": list(self.inflation),
            "llf": self.llf,
            "llf_null": self.llf_null,
            "lr_stat": self.lr_stat,
            "lr_df": self.lr_df,
            "lr_p": self.lr_p,
            "converged": self.converged,
            "n": self.n,
            "n_total": self.n_total,
            "notes": list(self.notes),
        }


def _standardise(frame: pd.DataFrame, cols: list[str]):
    x = frame[cols].to_numpy(dtype=np.float64) if cols else np.empty((len(frame), 0))
    mean = x.mean(axis=0)
    sd = x.std(axis=0)
    sd[sd == 0] = 1.0
    return np.column_stack([np.ones(len(frame)), (x - mean) / sd]), mean, sd


def _unscale(mean: np.ndarray, sd: np.ndarray) -> np.ndarray:
    """Matrix A with β_raw = A β_std for a block [const, standardised columns]."""
    k = len(mean)
    a = np.zeros((k + 1, k + 1))
    a[0, 0] = 1.0
    a[0, 1:] = -mean / sd
    a[1:, 1:] = np.diag(1.0 / sd)
    return a


#: Lower bound of the NB2 dispersion α during fitting (α → 0 is the ZIP limit).
ALPHA_MIN = 1e-8


def _fit(y, x_count, x_infl, *, maxiter: int):
    """Maximise the statsmodels ZINB likelihood with bounded L-BFGS-B (α ≥ ``ALPHA_MIN``).

    statsmodels' own ``fit`` lets BFGS step to α < 0 and Newton creep along flat directions,
    so the optimiser is scipy's, on statsmodels' log-likelihood and analytic score, from two
    starts (a plain NB2 fit with little and with moderate zero inflation); the best is kept.
    Returns ``(params, cov, llf, converged, at_boundary)``; ``cov`` is None when the Hessian
    cannot be inverted. At the α boundary the covariance of the other parameters is computed
    with α held fixed.
    """
    from scipy import optimize

    feature = "the ZINB model of N_dis (oopgis analyze)"
    count_model = require("statsmodels.discrete.count_model", extra="analysis", feature=feature)
    ZeroInflatedNegativeBinomialP = count_model.ZeroInflatedNegativeBinomialP
    NegativeBinomial = require(
        "statsmodels.discrete.discrete_model", extra="analysis", feature=feature
    ).NegativeBinomial

    n = len(y)
    model = ZeroInflatedNegativeBinomialP(y, x_count, exog_infl=x_infl, inflation="logit", p=2)
    ki = x_infl.shape[1]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            nb = NegativeBinomial(y, x_count).fit(disp=False, maxiter=200)
            beta0, alpha0 = np.asarray(nb.params[:-1]), float(np.clip(nb.params[-1], 0.05, 10))
        except (np.linalg.LinAlgError, ValueError):
            beta0 = np.r_[np.log(max(y.mean(), 1e-3)), np.zeros(x_count.shape[1] - 1)]
            alpha0 = 1.0

        def f(p):
            v = -model.loglike(p) / n
            return float(v) if np.isfinite(v) else 1e10

        def g(p):
            v = -model.score(p) / n
            return np.where(np.isfinite(v), v, 0.0)

        k = ki + x_count.shape[1] + 1
        bounds = [(None, None)] * (k - 1) + [(ALPHA_MIN, 1e4)]
        fits = [
            optimize.minimize(
                f,
                np.r_[c0, np.zeros(ki - 1), beta0, a0],
                jac=g,
                method="L-BFGS-B",
                bounds=bounds,
                options={"maxiter": maxiter},
            )
            for c0, a0 in ((-2.0, alpha0), (0.0, 0.5))
        ]
        best = min(fits, key=lambda r: r.fun)  # the first of equal optima
        params = best.x
        at_boundary = params[-1] <= ALPHA_MIN * 10
        free = slice(0, k - 1) if at_boundary else slice(0, k)
        cov = None
        try:
            if at_boundary:  # the ZIP limit: its analytic Hessian at the same optimum
                ZeroInflatedPoisson = count_model.ZeroInflatedPoisson

                zip_model = ZeroInflatedPoisson(y, x_count, exog_infl=x_infl, inflation="logit")
                h = zip_model.hessian(params[:-1])
            else:
                h = model.hessian(params)
            if np.all(np.isfinite(h)):
                c = np.linalg.inv(-h)
                cov = np.full((k, k), np.nan)
                cov[free, free] = c
        except (np.linalg.LinAlgError, ValueError):
            cov = None
    converged = bool(best.success) or np.linalg.norm(g(params)[free]) < 1e-5
    return params, cov, -best.fun * n, converged, bool(at_boundary)


def zinb(
    frame: pd.DataFrame,
    count: list[str],
    inflation: list[str],
    *,
    response: str = "n_disambiguations",
    max_rows: int | None = 60_000,
    seed: int = 0,
    maxiter: int = 500,
) -> ZINBResult:
    """Fit a ZINB model of N_dis like ``pscl::zeroinfl(y ~ count | inflation, dist="negbin")``.

    Predictors are standardised for fitting (bounded L-BFGS-B on statsmodels'
    ``ZeroInflatedNegativeBinomialP`` likelihood and score, see :func:`_fit`) and the estimates
    and their covariance are mapped back to the raw scale, so coefficients read per unit of
    each predictor as in the paper.

    Parameters
    ----------
    frame : pandas.DataFrame
        Trial rows.
    count : list of str
        Count-part predictors (log link).
    inflation : list of str
        Zero-inflation predictors (logit link for the probability of an excess zero).
    response : str
        Count column (default ``n_disambiguations``).
    max_rows : int or None
        Fit on a seeded uniform subsample of at most this many rows (``None``: all); the
        likelihood has several thousand evaluations per fit.
    seed : int
        Seed of the subsample.
    maxiter : int
        L-BFGS-B iterations.

    Returns
    -------
    ZINBResult

    Raises
    ------
    oopgis.errors.AnalysisError
        When a predictor is missing or constant, the response is not a non-negative count, or
        it has no zeros or no positive counts.
    """
    for c in [*count, *inflation, response]:
        if c not in frame:
            msg = f"the ZINB model needs the column {c!r}, which is missing"
            raise AnalysisError(msg)
    check_varying(frame, [*count, *inflation], what="the ZINB model")
    sub, notes = subsample(frame, max_rows, seed)
    y = sub[response].to_numpy(dtype=np.float64)
    if np.any(y < 0) or np.any(y != np.round(y)):
        msg = f"{response} must be a non-negative count"
        raise AnalysisError(msg)
    if not np.any(y == 0) or not np.any(y > 0):
        msg = f"the ZINB model needs both zero and positive values of {response}"
        raise AnalysisError(msg)
    xc, mc, sc = _standardise(sub, list(count))
    xi, mi, si = _standardise(sub, list(inflation))
    raw, cov_std, llf, converged, boundary = _fit(y, xc, xi, maxiter=maxiter)
    _, _, llf0, _, _ = _fit(y, np.ones((len(y), 1)), np.ones((len(y), 1)), maxiter=maxiter)
    # statsmodels models and results hold reference cycles over their n-row arrays: free them
    gc.collect()
    # statsmodels orders parameters: inflation block, count block, alpha
    ki, kc = xi.shape[1], xc.shape[1]
    a = np.zeros((ki + kc + 1, ki + kc + 1))
    a[:ki, :ki] = _unscale(mi, si)
    a[ki : ki + kc, ki : ki + kc] = _unscale(mc, sc)
    a[-1, -1] = 1.0
    params = a @ raw
    if cov_std is None:
        se = np.full(len(params), np.nan)
        notes.append("the Hessian is singular: no standard errors")
    else:
        cov = a @ np.nan_to_num(cov_std) @ a.T
        se = np.sqrt(np.clip(np.diag(cov), 0, None))
        se[~np.isfinite(np.diag(cov_std))] = np.nan
    if boundary:
        notes.append(
            "the dispersion α is at its lower bound: no overdispersion beyond the zero "
            "inflation, the ZINB reduces to a zero-inflated Poisson (α has no standard error)"
        )
    with np.errstate(divide="ignore", invalid="ignore"):
        z = params / se
    p = 2.0 * stats.norm.sf(np.abs(z))
    parts = ["zero"] * ki + ["count"] * kc + ["dispersion"]
    terms = ["(Intercept)", *inflation, "(Intercept)", *count, "alpha"]
    coefs = pd.DataFrame({"part": parts, "term": terms, "estimate": params, "se": se, "z": z,
                          "p": p})  # fmt: skip
    order = {"count": 0, "zero": 1, "dispersion": 2}
    coefs = coefs.sort_values("part", key=lambda s: s.map(order), kind="stable")
    lr = float(max(2.0 * (llf - llf0), 0.0))
    df = len(count) + len(inflation)
    if not converged:
        notes.append("the optimiser did not report convergence")
    return ZINBResult(
        count=list(count),
        inflation=list(inflation),
        coefficients=coefs.reset_index(drop=True),
        llf=float(llf),
        llf_null=float(llf0),
        lr_stat=lr,
        lr_df=df,
        lr_p=float(stats.chi2.sf(lr, df)),
        converged=converged,
        n=len(y),
        n_total=len(frame),
        notes=notes,
    )
