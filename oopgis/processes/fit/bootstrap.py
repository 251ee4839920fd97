"""Parametric-bootstrap intervals of fitted parameters, by the construction that suits each."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...errors import InvalidParameterError
from ._checks import _level

__all__ = ["INTERVALS", "INTERVAL_METHODS", "bootstrap_interval"]

#: The bootstrap interval constructions :func:`bootstrap_interval` knows.
INTERVAL_METHODS = ("percentile", "basic", "basic-log", "bc")

#: The construction used for each parameter (see :func:`bootstrap_interval`; the coverage of
#: every construction is measured by ``scripts/fit_coverage.py``, ``results/fit-coverage.json``):
#:
#: - the radius of a hard-core fit is the smallest distance from a kept point to another, never
#:   below the true ``r``, and every replicate lies above the estimate in turn: a percentile
#:   interval then misses the truth almost always, and the basic one, built on the excess
#:   ``r* − r̂``, still covered only 85 % at 40 patterns (the excess shrinks as the packing
#:   tightens, so replicates at ``r̂ > r`` understate it). The hard-core ``r`` is therefore
#:   bounded by inverting a Monte Carlo test (:func:`hard_core_interval`): exact up to
#:   simulation error, with ``r̂`` itself as the upper end;
#: - the minimum-contrast κ is biased upward (by about 15–20 % in the median for 6–10 parents
#:   in the window) and its error is multiplicative: the basic interval on the log scale
#:   corrects both, and ``μ = λ̂ / κ`` follows it;
#: - the profiled ``r`` of a soft core, the MPLE ``γ`` and the cluster scale are close to
#:   median-unbiased: percentile intervals.
INTERVALS = {
    "strauss_r": "percentile",
    "strauss_r_hard_core": "inversion",
    "strauss_gamma": "percentile",
    "cluster_kappa": "basic-log",
    "cluster_scale": "percentile",
    "cluster_mu": "basic-log",
}


def bootstrap_interval(
    estimate: float, boot: Any, *, level: float = 0.95, method: str = "basic-log"
) -> tuple[float, float]:
    """Return a parametric-bootstrap interval from an estimate and its bootstrap replicates.

    With ``Q`` the quantiles of the replicates ``θ*`` (refits of patterns simulated from the
    fitted model) and ``a = (1 − level) / 2``:

    - ``"percentile"``: ``[Q(a), Q(1 − a)]``; right only for an unbiased, symmetric
      estimator (up to a transformation), and wrong for the biased minimum-contrast κ;
    - ``"basic"``: ``[2θ̂ − Q(1 − a), 2θ̂ − Q(a)]``, the quantiles of ``θ* − θ̂`` standing
      in for those of ``θ̂ − θ``; it corrects a bias that does not depend on ``θ``;
    - ``"basic-log"``: the same on ``log θ`` (``θ̂² / Q(1 − a)``, ``θ̂² / Q(a)``) for a
      positive parameter whose error is multiplicative (its spread grows with ``θ``);
    - ``"bc"``: Efron's bias-corrected percentile, ``Q(Φ(2 z0 ± z))`` with ``z0`` =
      ``Φ⁻¹(share of θ* below θ̂, ties counted half)``.

    Parameters
    ----------
    estimate : float
        The fitted value ``θ̂``.
    boot : array_like
        Bootstrap replicates (NaN dropped; at least 2).
    level : float
        Interval level.
    method : {"percentile", "basic", "basic-log", "bc"}
        Construction.

    Returns
    -------
    tuple of float
        ``(lo, hi)``. ``"basic-log"`` at ``θ̂ = 0`` (a hard core: every replicate of a
        hard-core fit is one too) gives ``(0, Q(1 − a))``; a replicate at 0 makes its upper end
        infinite.
    """
    if method not in INTERVAL_METHODS:
        msg = f"unknown interval method {method!r}; choose one of {', '.join(INTERVAL_METHODS)}"
        raise InvalidParameterError(msg)
    level = _level(level)
    v = np.asarray(boot, dtype=np.float64).reshape(-1)
    v = v[~np.isnan(v)]
    if len(v) < 2:
        msg = f"a bootstrap interval needs at least 2 replicates, got {len(v)}"
        raise InvalidParameterError(msg)
    a = (1.0 - level) / 2.0
    est = float(estimate)
    if method == "percentile":
        lo, hi = np.quantile(v, [a, 1.0 - a])
        return float(lo), float(hi)
    if method == "basic":
        lo, hi = np.quantile(v, [a, 1.0 - a])
        return float(2.0 * est - hi), float(2.0 * est - lo)
    if method == "basic-log":
        if est < 0 or (v < 0).any():
            msg = "a log-scale interval needs a non-negative estimate and replicates"
            raise InvalidParameterError(msg)
        if est == 0.0:
            return 0.0, float(np.quantile(v, 1.0 - a))
        with np.errstate(divide="ignore"):
            lv = np.log(v)
        # replicates at 0 (hard cores) are −∞ here: quantiles without interpolation then
        if np.isfinite(lv).all():
            qlo, qhi = np.quantile(lv, [a, 1.0 - a])
        else:
            qlo, qhi = np.quantile(lv, [a, 1.0 - a], method="inverted_cdf")
        le = math.log(est)
        with np.errstate(over="ignore"):
            return float(np.exp(2.0 * le - qhi)), float(np.exp(2.0 * le - qlo))
    from scipy.stats import norm

    share = (np.count_nonzero(v < est) + 0.5 * np.count_nonzero(v == est)) / len(v)
    share = min(max(share, 0.5 / len(v)), 1.0 - 0.5 / len(v))
    z0 = float(norm.ppf(share))
    z = float(norm.ppf(1.0 - a))
    lo, hi = np.quantile(v, [float(norm.cdf(2 * z0 - z)), float(norm.cdf(2 * z0 + z))])
    return float(lo), float(hi)
