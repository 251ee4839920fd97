"""The paper's reported models and figures, as data, for side-by-side comparison.

Every number here is transcribed from the paper (its §4 and Appendix): the
second-order robust regressions of C (named by their equation labels in the source), their OLS
and robust residual standard errors, the random-forest figures (R², mean squared residual,
importance order) and the ZINB coefficients of N_dis. Terms use the sweep's column names:
``gamma``, ``d``, ``kappa``, ``r0``, ``n_false`` / ``n_true`` (the grid counts of false-only and
true-only studies), ``n`` (n_o, the total of a mixed study), ``n_F`` / ``n_T`` (realised counts)
and ``n_disambiguations`` (N_dis).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..errors import AnalysisError

__all__ = [
    "AUBURN",
    "HEADLINES",
    "PAPER_FORESTS",
    "PAPER_MODELS",
    "PAPER_ZINB",
    "PaperForest",
    "PaperModel",
    "PaperZINB",
    "STRATEGIES",
    "term_key",
]


def term_key(name: str) -> tuple[str, ...]:
    """Return the order-free key of a term name: ``d:gamma`` and ``gamma:d`` are the same term.

    Parameters
    ----------
    name : str
        ``(Intercept)``, ``d``, ``d^2`` or ``d:gamma``.

    Returns
    -------
    tuple of str
        The sorted factors (``("d", "d")`` for ``d^2``; ``()`` for the intercept).
    """
    if name == "(Intercept)":
        return ()
    if name.endswith("^2"):
        base = name[:-2]
        return (base, base)
    return tuple(sorted(name.split(":")))


@dataclass(frozen=True)
class PaperModel:
    """One of the paper's fitted robust regressions of C (MASS::rlm, Huber weights)."""

    key: str
    study: str
    equation: str
    section: str
    terms: dict[str, float]
    rse_ols: float | None = None
    rse_robust: float | None = None
    removed: tuple[str, ...] = ()
    note: str = ""
    predictors: tuple[str, ...] = field(default=())

    @property
    def with_ndis(self) -> bool:
        """Whether N_dis is a predictor (the paper's post-traversal models)."""
        return "n_disambiguations" in self.predictors

    def predict(self, frame: pd.DataFrame) -> np.ndarray:
        """Evaluate the fitted equation on the rows of ``frame``.

        Parameters
        ----------
        frame : pandas.DataFrame
            Columns named as the model's predictors.

        Returns
        -------
        numpy.ndarray
            Ĉ for every row.
        """
        missing = [p for p in self.predictors if p not in frame]
        if missing:
            msg = f"paper model {self.key!r} needs columns {missing}; got {list(frame.columns)}"
            raise AnalysisError(msg)
        out = np.zeros(len(frame))
        for name, coef in self.terms.items():
            v = np.full(len(frame), float(coef))
            for f in term_key(name):
                v = v * frame[f].to_numpy(dtype=np.float64)
            out += v
        return out


def _model(key, study, equation, section, terms, predictors, **kw) -> PaperModel:
    return PaperModel(key, study, equation, section, terms, predictors=tuple(predictors), **kw)


_ND = "n_disambiguations"
_REG_FALSE, _REG_TRUE, _REG_MIXED = (
    f"{c} obstacles, uniform to regular" for c in ("false", "true", "mixed")
)
_CLU_FALSE, _CLU_TRUE, _CLU_MIXED = (
    f"{c} obstacles, uniform to clustered" for c in ("false", "true", "mixed")
)

#: The paper's robust regressions, by key (``<design>`` and ``<design>+ndis``).
PAPER_MODELS: dict[str, PaperModel] = {
    m.key: m
    for m in [
        _model(
            "strauss-false", "strauss-false", "eq. 4.2 (rlm-false-regular)", _REG_FALSE,
            {"(Intercept)": 99.270, "gamma": -4.21, "d": 0.33, "n_false": 0.1897,
             "gamma^2": 1.68, "d^2": -0.025, "n_false^2": 0.0006, "d:gamma": 0.365,
             "d:n_false": -0.0064},
            ["gamma", "d", "n_false"], rse_ols=4.48, rse_robust=3.78, removed=("gamma:n_false",),
        ),
        _model(
            "strauss-false+ndis", "strauss-false", "rlm-false-regular-Ndis", _REG_FALSE,
            {"(Intercept)": 99.336, "gamma": -2.16, "d": 0.16, "n_false": 0.1965, _ND: 3.135,
             "gamma^2": 0.54, "d^2": -0.0125, "n_false^2": -0.00044, f"{_ND}^2": -0.0193,
             "d:gamma": 0.15, "gamma:n_false": 0.0185, f"gamma:{_ND}": -0.71,
             "d:n_false": -0.0029, f"d:{_ND}": 0.043, f"n_false:{_ND}": 0.0096},
            ["gamma", "d", "n_false", _ND],
        ),
        _model(
            "strauss-true", "strauss-true", "rlm-true-regular", _REG_TRUE,
            {"(Intercept)": 100.108, "gamma": -10.91, "d": 1.082, "gamma^2": 4.73,
             "d^2": -0.042, "n_true^2": 0.0067, "d:gamma": 0.86, "d:n_true": -0.03},
            ["gamma", "d", "n_true"], rse_ols=49.53, rse_robust=7.46,
            removed=("n_true", "gamma:n_true"),
        ),
        _model(
            "strauss-true+ndis", "strauss-true", "rlm-true-regular-Ndis", _REG_TRUE,
            {"(Intercept)": 99.525, "gamma": -6.11, "d": 0.416, "n_true": 0.176, _ND: 18.88,
             "gamma^2": 2.15, "d^2": -0.024, "n_true^2": -0.0012, "d:gamma": 0.43,
             "gamma:n_true": 0.03, f"gamma:{_ND}": -0.90, "d:n_true": -0.011,
             f"d:{_ND}": 0.005, f"n_true:{_ND}": 0.047},
            ["gamma", "d", "n_true", _ND], removed=(f"{_ND}^2",),
        ),
        _model(
            "strauss-mixed", "strauss-mixed", "rlm-mix-regular", _REG_MIXED,
            {"(Intercept)": 99.545, "gamma": -11.114, "d": 0.95, "n": 0.10, "n_F": 0.087,
             "gamma^2": 4.32, "d^2": -0.054, "n^2": 0.0038, "n_F^2": 0.002, "d:gamma": 0.845,
             "gamma:n": 0.0185, "gamma:n_F": -0.014, "d:n": -0.02, "d:n_F": 0.01,
             "n:n_F": -0.005},
            ["gamma", "d", "n", "n_F"], rse_ols=26.97, rse_robust=6.32,
            note="the paper varies n_F at each n_o; our 50/50 design has n_F = n_o/2",
        ),
        _model(
            "strauss-mixed+ndis", "strauss-mixed", "rlm-mix-regular-Ndis", _REG_MIXED,
            {"(Intercept)": 99.645, "gamma": -3.05, "d": 0.27, "n": 0.245, "n_F": -0.048,
             _ND: 4.535, "gamma^2": 0.953, "d^2": -0.02, "n^2": -0.00025, "n_F^2": 0.0043,
             f"{_ND}^2": 0.42, "d:gamma": 0.335, "gamma:n_F": 0.0044, "d:n": -0.0051,
             "d:n_F": 0.0012, f"d:{_ND}": 0.024, "n:n_F": -0.004, f"n:{_ND}": 0.1086,
             f"n_F:{_ND}": -0.177},
            ["gamma", "d", "n", "n_F", _ND], removed=(f"gamma:{_ND}", "gamma:n"),
        ),
        _model(
            "matern-false", "matern-false", "rlm-false-cluster", _CLU_FALSE,
            {"(Intercept)": 95.996, "kappa": 0.65, "r0": 0.51, "r0^2": -0.01,
             "kappa:r0": 0.038},
            ["kappa", "r0"], rse_ols=6.88, rse_robust=5.62, removed=("kappa^2",),
        ),
        _model(
            "matern-false+ndis", "matern-false", "rlm-false-cluster-Ndis", _CLU_FALSE,
            {"(Intercept)": 97.82, "kappa": 0.544, "r0": 0.31, _ND: 6.75, "r0^2": -0.0056,
             f"{_ND}^2": -0.209, "kappa:r0": 0.016, f"r0:{_ND}": -0.038},
            ["kappa", "r0", _ND], removed=(f"kappa:{_ND}",),
        ),
        _model(
            "matern-true", "matern-true", "rlm-true-cluster", _CLU_TRUE,
            {"(Intercept)": 96.23, "kappa": 0.27, "r0": 0.39, "r0^2": -0.013,
             "kappa:r0": 0.132},
            ["kappa", "r0"], rse_ols=34.78, rse_robust=7.68, removed=("kappa^2",),
        ),
        _model(
            "matern-true+ndis", "matern-true", "rlm-true-cluster-Ndis", _CLU_TRUE,
            {"(Intercept)": 97.36, "r0": 0.516, _ND: 25.11, "kappa^2": 0.04, "r0^2": -0.012,
             f"{_ND}^2": -0.345, "kappa:r0": 0.06, f"kappa:{_ND}": 0.447,
             f"r0:{_ND}": -0.0756},
            ["kappa", "r0", _ND], removed=("kappa",),
        ),
        _model(
            "matern-mixed", "matern-mixed", "rlm-mixed-cluster", _CLU_MIXED,
            {"(Intercept)": 97.165, "kappa": -0.84, "r0": 0.64, "n_F": 0.134, "kappa^2": 0.125,
             "r0^2": -0.0155, "n_F^2": 0.0009, "kappa:r0": 0.09, "kappa:n_F": -0.02,
             "n_F:r0": -0.005},
            ["kappa", "r0", "n_F"], rse_ols=34.78, rse_robust=7.68,
            note="the paper quotes the true-only RSEs (34.78 → 7.68) again here",
        ),
        _model(
            "matern-mixed+ndis", "matern-mixed", "rlm-mixed-cluster-Ndis", _CLU_MIXED,
            {"(Intercept)": 101.8, "r0": 0.37, "n_F": -0.10, _ND: 11.674, "r0^2": -0.009,
             "n_F^2": 0.00055, f"{_ND}^2": 0.11, "kappa:r0": 0.043, "kappa:n_F": 0.0072,
             f"kappa:{_ND}": 0.876, "n_F:r0": -0.0015, f"r0:{_ND}": -0.052,
             f"n_F:{_ND}": -0.194},
            ["kappa", "r0", "n_F", _ND], removed=("kappa",),
        ),
    ]
}  # fmt: skip


@dataclass(frozen=True)
class PaperForest:
    """The paper's random forest (100 trees, mtry = 1) of C for one study."""

    key: str
    study: str
    importance: tuple[str, ...]
    r2: float | None = None
    msr: float | None = None
    with_ndis: bool = False


#: The paper's random forests, by key (``<design>`` and ``<design>+ndis``); R² as a fraction.
PAPER_FORESTS: dict[str, PaperForest] = {
    f.key: f
    for f in [
        PaperForest("strauss-false", "strauss-false", ("n_false", "d", "gamma"), 0.6686, 19.04),
        PaperForest("strauss-false+ndis", "strauss-false", (_ND, "n_false", "d", "gamma"),
                    0.745, 14.65, True),
        PaperForest("strauss-true", "strauss-true", ("n_true", "d", "gamma")),
        PaperForest("strauss-true+ndis", "strauss-true", (_ND, "n_true", "d", "gamma"),
                    with_ndis=True),
        PaperForest("strauss-mixed", "strauss-mixed", ("n", "n_F", "d", "gamma")),
        PaperForest("strauss-mixed+ndis", "strauss-mixed", (_ND, "n_F", "n", "d", "gamma"),
                    0.8286, 164.17, True),
        PaperForest("matern-false", "matern-false", ("r0", "kappa"), 0.4782, 48.07),
        PaperForest("matern-false+ndis", "matern-false", (_ND, "r0", "kappa"), with_ndis=True),
        PaperForest("matern-true", "matern-true", ("r0", "kappa")),
        PaperForest("matern-true+ndis", "matern-true", (_ND, "r0", "kappa"), with_ndis=True),
        PaperForest("matern-mixed", "matern-mixed", ("kappa", "r0", "n_F")),
        PaperForest("matern-mixed+ndis", "matern-mixed", (_ND, "n_F", "r0", "kappa"),
                    with_ndis=True),
    ]
}  # fmt: skip


@dataclass(frozen=True)
class PaperZINB:
    """The paper's zero-inflated negative binomial model of N_dis (pscl::zeroinfl)."""

    study: str
    count: dict[str, float]
    zero: dict[str, float]
    not_significant: tuple[str, ...] = ()


#: The paper's ZINB coefficients by design: count part (log N_dis) and zero part (logit).
PAPER_ZINB: dict[str, PaperZINB] = {
    z.study: z
    for z in [
        PaperZINB("strauss-false", {"gamma": -0.062, "d": -0.054}, {"n_false": -0.0925}),
        PaperZINB("strauss-true", {"gamma": -0.08, "d": -0.024}, {"n_true": -0.067}),
        PaperZINB("strauss-mixed", {"gamma": -0.065, "d": -0.07, "n_F": -0.003}, {"n": -0.1}),
        PaperZINB("matern-false", {"kappa": 0.198, "r0": 0.042}, {"n_F": -0.07}),
        PaperZINB("matern-true", {"r0": 0.069}, {"n_T": -0.067}, ("kappa",)),
        PaperZINB("matern-mixed", {"r0": 0.08, "n_F": 0.018}, {"n_T": -0.063}, ("kappa",)),
    ]
}  # fmt: skip

#: The abstract's headline claims.
HEADLINES = {
    "regular": "strongly regular (Strauss, low γ) placements raise traversal cost by up to 40 %",
    "clustered": "tight clustering (Matérn, small r0) lowers it by about 25 %",
    "true_share": "raising the true share from 30 % to 70 % nearly doubles the cost",
}

#: The paper's table of optimal strategies (tab:optimal-strategies): scenario → (Strauss, Matérn).
STRATEGIES = {
    "false": ("moderate d ∈ (6, 8), low γ < 0.1", "larger r0, high κ"),
    "true": ("moderate d ∈ (6, 8), low γ < 0.4", "larger r0, high κ"),
    "mixed": (
        "same as false obstacles, prefer n_T > n_F",
        "same as true obstacles, prefer n_T > n_F",
    ),
}

#: The Auburn, AL street-network case study (needs OpenStreetMap access to reproduce).
AUBURN = {"shortest": 2067.0, "clustered": 2236.0, "regular": 2480.0, "unit": "m"}
