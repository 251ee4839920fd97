"""Random-forest regression of C and its predictor importance (paper §4.5.2)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .._optional import require
from ..errors import AnalysisError

__all__ = [
    "ForestResult",
    "random_forest",
]


@dataclass(frozen=True)
class ForestResult:
    """A random forest's fit and predictor importance.

    Attributes
    ----------
    predictors : list of str
    oob_r2 : float
        Out-of-bag R² ("% variance explained" of R's ``randomForest``, as a fraction).
    mse : float
        Out-of-bag mean squared residual.
    importance : pandas.DataFrame
        Per predictor, most important first: ``perm_mean``, ``perm_sd`` (permutation importance:
        the increase in MSE when the predictor is permuted, on held-out rows, R's ``%IncMSE``
        analogue in MSE units), ``perm_pct`` (that increase as a % of the held-out MSE) and
        ``impurity_share`` (each predictor's share of the forest's total decrease of the
        residual sum of squares, R's ``IncNodePurity`` normalised to sum to 1).
    n_train, n_test, n_total : int
    """

    predictors: list[str]
    oob_r2: float
    mse: float
    importance: pd.DataFrame
    n_train: int
    n_test: int
    n_total: int
    settings: dict = field(default_factory=dict)

    @property
    def ranking(self) -> list[str]:
        """Predictors by decreasing permutation importance."""
        return self.importance["predictor"].tolist()

    def summary(self) -> dict:
        """Return a JSON-ready summary of the fit and its settings (without the importance)."""
        return {
            "predictors": list(self.predictors),
            "oob_r2": self.oob_r2,
            "mse": self.mse,
            "ranking": self.ranking,
            "n_train": self.n_train,
            "n_test": self.n_test,
            "n_total": self.n_total,
            **self.settings,
        }


# mirrors scikit-learn RandomForestRegressor and permutation_importance (n_repeats, n_jobs)
def random_forest(
    frame: pd.DataFrame,
    predictors: list[str],
    *,
    response: str = "cost",
    n_estimators: int = 100,
    max_features: int = 1,
    min_samples_leaf: int = 5,
    max_rows: int | None = 100_000,
    test_rows: int = 10_000,
    n_repeats: int = 5,
    seed: int = 0,
    n_jobs: int | None = None,
) -> ForestResult:
    """Fit the paper's random forest: 100 trees, one variable tried per split (mtry = 1).

    Parameters
    ----------
    frame : pandas.DataFrame
        Trial rows.
    predictors : list of str
        Predictor columns.
    response : str
        Response (default ``cost``).
    n_estimators, max_features, min_samples_leaf : int
        Trees, variables tried per split and the leaf size (5: R's regression ``nodesize``).
    max_rows : int or None
        Train on a seeded uniform subsample of at most this many rows (``None``: all). A fully
        grown forest on 330,000 rows takes minutes on two cores; the design has only a few
        thousand distinct predictor combinations, so 100,000 rows estimate the same OOB R² and
        ranking.
    test_rows : int
        Held-out rows (disjoint from the training rows) for the permutation importance.
    n_repeats : int
        Permutations per predictor.
    seed : int
        Seed of the subsamples, the forest and the permutations.
    n_jobs : int, optional
        Parallel jobs (default: all cores).

    Returns
    -------
    ForestResult
    """
    needs = {"extra": "analysis", "feature": "the random forest (oopgis analyze)"}
    RandomForestRegressor = require("sklearn.ensemble", **needs).RandomForestRegressor
    permutation_importance = require("sklearn.inspection", **needs).permutation_importance

    for c in [*predictors, response]:
        if c not in frame:
            msg = f"the random forest needs the column {c!r}, which is missing"
            raise AnalysisError(msg)
    if not predictors:
        msg = "the random forest needs at least one varying predictor"
        raise AnalysisError(msg)
    n_total = len(frame)
    if n_total < 20:
        msg = f"the random forest needs at least 20 rows, got {n_total}"
        raise AnalysisError(msg)
    rng = np.random.default_rng(seed)
    perm = rng.permutation(n_total)
    n_test = min(test_rows, n_total // 4)
    test_idx = perm[:n_test]
    train_idx = perm[n_test:]
    if max_rows is not None and len(train_idx) > max_rows:
        train_idx = train_idx[:max_rows]
    x = frame[list(predictors)].to_numpy(dtype=np.float64)
    y = frame[response].to_numpy(dtype=np.float64)
    rf = RandomForestRegressor(
        n_estimators=n_estimators,
        max_features=max_features,
        min_samples_leaf=min_samples_leaf,
        oob_score=True,
        bootstrap=True,
        random_state=int(rng.integers(2**31)),
        n_jobs=n_jobs if n_jobs is not None else -1,
    )
    rf.fit(x[train_idx], y[train_idx])
    oob = rf.oob_prediction_
    ok = np.isfinite(oob)
    resid = y[train_idx][ok] - oob[ok]
    mse = float(np.mean(resid**2))
    oob_r2 = float(1.0 - mse / np.var(y[train_idx][ok]))
    pi = permutation_importance(
        rf,
        x[test_idx],
        y[test_idx],
        scoring="neg_mean_squared_error",
        n_repeats=n_repeats,
        random_state=int(rng.integers(2**31)),
        n_jobs=1,
    )
    test_mse = float(np.mean((y[test_idx] - rf.predict(x[test_idx])) ** 2))
    imp = pd.DataFrame(
        {
            "predictor": list(predictors),
            "perm_mean": pi.importances_mean,
            "perm_sd": pi.importances_std,
            "perm_pct": 100.0 * pi.importances_mean / max(test_mse, 1e-300),
            "impurity_share": rf.feature_importances_,
        }
    )
    imp = imp.sort_values("perm_mean", ascending=False).reset_index(drop=True)
    return ForestResult(
        predictors=list(predictors),
        oob_r2=oob_r2,
        mse=mse,
        importance=imp,
        n_train=len(train_idx),
        n_test=n_test,
        n_total=n_total,
        settings={
            "n_estimators": n_estimators,
            "max_features": max_features,
            "min_samples_leaf": min_samples_leaf,
            "seed": seed,
        },
    )
