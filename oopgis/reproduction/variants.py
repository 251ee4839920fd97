"""How well each RD variant's cell means reproduce the paper's fitted models of C."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..errors import AnalysisError

__all__ = ["VARIANT_MODELS", "variant_fit"]

#: The paper model each composition of the variant study is compared with.
VARIANT_MODELS = {"false": "strauss-false", "true": "strauss-true", "mixed": "strauss-mixed"}

_NEEDED = ("variant", "composition", "cost_mean")


def variant_fit(frame: pd.DataFrame) -> pd.DataFrame:
    """Compare the variants' cell means of C with the paper's models, per composition and overall.

    Each row of ``frame`` is a cell (the frame of
    :func:`oopgis.experiment.variants.variant_study`); its ``cost_mean`` (over reached runs) is
    set against ``PAPER_MODELS[VARIANT_MODELS[composition]].predict`` on the same row. Cells
    without a reached run (``cost_mean`` NaN) are left out and counted apart.

    Parameters
    ----------
    frame : pandas.DataFrame
        Columns ``variant``, ``composition`` (``false``, ``true`` or ``mixed``), ``cost_mean``
        and the models' predictors (``gamma``, ``d``, ``n_false``, ``n_true``, ``n``, ``n_F``).

    Returns
    -------
    pandas.DataFrame
        One row per variant and composition, and per variant over all compositions
        (``composition == "all"``): ``cells`` compared, ``missing`` (cells without a reached
        run), ``rmse`` = √mean((C̄ − Ĉ)²), ``mean_rel_error`` = mean((C̄ − Ĉ)/Ĉ) (signed:
        positive when the variant costs more than the paper), ``mean_abs_rel_error``, and
        ``best``: True for the variant with the smallest RMSE of its composition (and of
        ``all``).

    Raises
    ------
    oopgis.errors.AnalysisError
        A missing column, or a composition without a paper model.
    """
    from .paper import PAPER_MODELS

    missing = [c for c in _NEEDED if c not in frame]
    if missing:
        msg = f"variant_fit needs columns {missing}; got {list(frame.columns)}"
        raise AnalysisError(msg)
    unknown = sorted(set(frame["composition"]) - set(VARIANT_MODELS))
    if unknown:
        msg = f"no paper model for composition {unknown[0]!r}; known: {', '.join(VARIANT_MODELS)}"
        raise AnalysisError(msg)
    parts = []
    for comp, sub in frame.groupby("composition", sort=False):
        pred = PAPER_MODELS[VARIANT_MODELS[str(comp)]].predict(sub)
        parts.append(sub.assign(_pred=pred))
    scored = pd.concat(parts)
    rows = []
    for (variant, comp), sub in scored.groupby(["variant", "composition"], sort=False):
        rows.append(_scores(str(variant), str(comp), sub))
    for variant, sub in scored.groupby("variant", sort=False):
        rows.append(_scores(str(variant), "all", sub))
    out = pd.DataFrame(rows)
    out["best"] = out["rmse"] == out.groupby("composition")["rmse"].transform("min")
    out["_order"] = out["composition"].map({c: i for i, c in enumerate([*VARIANT_MODELS, "all"])})
    out = out.sort_values(["_order", "rmse"], kind="stable").drop(columns="_order")
    return out.reset_index(drop=True)


def _scores(variant: str, composition: str, sub: pd.DataFrame) -> dict:
    """RMSE and relative errors of the cell means in ``sub`` against the ``_pred`` column."""
    obs = sub["cost_mean"].to_numpy(dtype=np.float64)
    pred = sub["_pred"].to_numpy(dtype=np.float64)
    ok = np.isfinite(obs)
    err = obs[ok] - pred[ok]
    rel = err / pred[ok]
    return {
        "variant": variant,
        "composition": composition,
        "cells": int(ok.sum()),
        "missing": int((~ok).sum()),
        "rmse": float(np.sqrt(np.mean(err**2))) if ok.any() else np.nan,
        "mean_rel_error": float(rel.mean()) if ok.any() else np.nan,
        "mean_abs_rel_error": float(np.abs(rel).mean()) if ok.any() else np.nan,
    }
