"""Stochastic ordering of traversal costs (paper §6).

ECDFs, DKW bands, one-sided KS dominance verdicts, variability ordering and P(W_A ≤ W_B) with
confidence intervals.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from ..errors import AnalysisError

__all__ = [
    "Dominance",
    "ProbLess",
    "dkw_epsilon",
    "dominance",
    "dominance_chain",
    "ecdf",
    "prob_less",
    "variability",
]


def _sample(x, name: str) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64).ravel()
    x = x[np.isfinite(x)]
    if len(x) < 2:
        msg = f"{name} needs at least 2 finite values, got {len(x)}"
        raise AnalysisError(msg)
    return x


def ecdf(x) -> tuple[np.ndarray, np.ndarray]:
    """Compute the empirical CDF of ``x``.

    Parameters
    ----------
    x : array_like
        Sample; non-finite values are dropped.

    Returns
    -------
    values : numpy.ndarray
        The sorted distinct values.
    cdf : numpy.ndarray
        F̂ at those values: the share of the sample at or below each.

    Raises
    ------
    oopgis.errors.AnalysisError
        When ``x`` has fewer than two finite values.
    """
    x = np.sort(_sample(x, "an ECDF"))
    vals, counts = np.unique(x, return_counts=True)
    return vals, np.cumsum(counts) / len(x)


def dkw_epsilon(n: int, *, alpha: float = 0.05) -> float:
    """Return the half-width ε of the Dvoretzky–Kiefer–Wolfowitz band: P(sup|F̂ − F| > ε) ≤ α.

    Parameters
    ----------
    n : int
        Sample size.
    alpha : float
        One minus the confidence level of the band.

    Returns
    -------
    float
        ε = √(log(2 / α) / (2 n)).
    """
    return float(np.sqrt(np.log(2.0 / alpha) / (2.0 * n)))


@dataclass(frozen=True)
class Dominance:
    """Verdict on ``A ≤st B`` (F_A ≥ F_B everywhere) from two samples.

    Attributes
    ----------
    a, b : str
        Labels.
    n_a, n_b : int
    d_violation : float
        sup_x (F̂_B − F̂_A)(x): how far the data go against ``A ≤st B``.
    p_violation : float
        One-sided KS p-value of that violation (null: A ≤st B).
    d_support : float
        sup_x (F̂_A − F̂_B)(x): how far A sits below B somewhere.
    p_support : float
        One-sided KS p-value against "B ≤st A" (small: A is strictly smaller somewhere).
    dkw_violation : bool
        Whether F̂_B − F̂_A exceeds the sum of both DKW half-widths (each at α/2) somewhere:
        a violation outside the simultaneous bands.
    verdict : str
        ``"A ≤st B"``; ``"B ≤st A"``; ``"indistinguishable"``; or ``"crossing"`` (both
        one-sided tests reject: the CDFs cross, no ordering).
    mean_a, mean_b, median_a, median_b : float
    """

    a: str
    b: str
    n_a: int
    n_b: int
    d_violation: float
    p_violation: float
    d_support: float
    p_support: float
    dkw_violation: bool
    verdict: str
    mean_a: float
    mean_b: float
    median_a: float
    median_b: float

    def as_dict(self) -> dict:
        """Return the fields as a dict (a table row), in declaration order."""
        return dict(self.__dict__)


def dominance(a, b, *, labels: tuple[str, str] = ("A", "B"), alpha: float = 0.05) -> Dominance:
    """Test ``A ≤st B`` with one-sided two-sample KS tests and DKW bands.

    Parameters
    ----------
    a, b : array_like
        Samples of the two costs.
    labels : (str, str)
        Names used in the verdict.
    alpha : float
        Level of each one-sided test and of the simultaneous bands.

    Returns
    -------
    Dominance
    """
    x, y = _sample(a, labels[0]), _sample(b, labels[1])
    grid = np.union1d(x, y)
    fa = np.searchsorted(np.sort(x), grid, side="right") / len(x)
    fb = np.searchsorted(np.sort(y), grid, side="right") / len(y)
    d_viol = float(max(np.max(fb - fa), 0.0))
    d_supp = float(max(np.max(fa - fb), 0.0))
    # scipy: alternative="less" has null F_x >= F_y everywhere, i.e. x ≤st y
    p_viol = float(stats.ks_2samp(x, y, alternative="less").pvalue)
    p_supp = float(stats.ks_2samp(x, y, alternative="greater").pvalue)
    eps = dkw_epsilon(len(x), alpha=alpha / 2) + dkw_epsilon(len(y), alpha=alpha / 2)
    la, lb = labels
    viol, supp = p_viol < alpha, p_supp < alpha
    if viol and supp:
        verdict = "crossing"
    elif supp:
        verdict = f"{la} ≤st {lb}"
    elif viol:
        verdict = f"{lb} ≤st {la}"
    else:
        verdict = "indistinguishable"
    return Dominance(
        la, lb, len(x), len(y), d_viol, p_viol, d_supp, p_supp, bool(d_viol > eps), verdict,
        float(x.mean()), float(y.mean()), float(np.median(x)), float(np.median(y)),
    )  # fmt: skip


def dominance_chain(samples: Mapping[str, np.ndarray], *, alpha: float = 0.05) -> pd.DataFrame:
    """Test every consecutive pair of an intended order, e.g. F ≤st M ≤st T.

    Parameters
    ----------
    samples : mapping of str to numpy.ndarray
        Sample name → values, ordered from the (conjectured) smallest to the largest.
    alpha : float
        Level of each test, as in :func:`dominance`.

    Returns
    -------
    pandas.DataFrame
        One row per pair (consecutive pairs first, then, with more than two samples, the
        first against the last): the fields of :class:`Dominance` and ``holds``, whether the
        verdict is the conjectured ``A ≤st B``.
    """
    names = list(samples)
    pairs = list(zip(names[:-1], names[1:], strict=False))
    if len(names) > 2:
        pairs.append((names[0], names[-1]))
    rows = []
    for a, b in pairs:
        dm = dominance(samples[a], samples[b], labels=(a, b), alpha=alpha)
        rows.append({**dm.as_dict(), "holds": dm.verdict == f"{a} ≤st {b}"})
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class ProbLess:
    """An estimate of P(W_A ≤ W_B) for independent samples, with a normal CI.

    ``p_tie`` is P̂(W_A = W_B): costs tie often, e.g. on the straight route, so
    P(W_A ≤ W_B) > ½ can come from ties alone; compare ``estimate - p_tie / 2`` with ½ as well.
    """

    a: str
    b: str
    estimate: float
    low: float
    high: float
    se: float
    n_a: int
    n_b: int
    p_tie: float = 0.0

    def as_dict(self) -> dict:
        """Return the fields as a dict (a table row), in declaration order."""
        return dict(self.__dict__)


def prob_less(a, b, *, labels: tuple[str, str] = ("A", "B"), level: float = 0.95) -> ProbLess:
    """Estimate ``P(W_A ≤ W_B)`` (ties count) with a DeLong-type confidence interval.

    The estimate is the two-sample U statistic mean 1[a_i ≤ b_j] over all pairs; its variance
    is var(V_A)/n_A + var(V_B)/n_B with the placement values V_A(i) = P̂(a_i ≤ W_B) and
    V_B(j) = P̂(W_A ≤ b_j).

    Parameters
    ----------
    a, b : array_like
        Independent samples.
    labels : (str, str)
    level : float
        Confidence level.

    Returns
    -------
    ProbLess
    """
    x, y = _sample(a, labels[0]), _sample(b, labels[1])
    ys, xs = np.sort(y), np.sort(x)
    va = 1.0 - np.searchsorted(ys, x, side="left") / len(y)  # share of b ≥ a_i
    vb = np.searchsorted(xs, y, side="right") / len(x)  # share of a ≤ b_j
    est = float(va.mean())
    se = float(np.sqrt(va.var(ddof=1) / len(x) + vb.var(ddof=1) / len(y)))
    z = stats.norm.ppf(0.5 + level / 2)
    tie = float(
        np.mean(np.searchsorted(ys, x, side="right") - np.searchsorted(ys, x, side="left")) / len(y)
    )
    return ProbLess(labels[0], labels[1], est, max(0.0, est - z * se), min(1.0, est + z * se),
                    se, len(x), len(y), tie)  # fmt: skip


def variability(samples: Mapping[str, np.ndarray]) -> pd.DataFrame:
    """Compare the spread of several samples.

    Parameters
    ----------
    samples : mapping of str to numpy.ndarray
        Sample name → values, in the order of the consecutive comparisons.

    Returns
    -------
    pandas.DataFrame
        One row per sample: ``sample``, ``n``, ``mean``, ``range``, ``variance``, ``sd`` and
        ``iqr`` (of the finite values); ``range_rank`` and ``variance_rank`` (1 = largest);
        and ``bf_p_vs_previous``, the p-value of the Brown–Forsythe test of equal variances
        against the previous sample (NaN for the first).

    Raises
    ------
    oopgis.errors.AnalysisError
        When a sample has fewer than two finite values.
    """
    rows = []
    names = list(samples)
    for k in names:
        x = _sample(samples[k], k)
        q1, q3 = np.quantile(x, [0.25, 0.75])
        rows.append({"sample": k, "n": len(x), "mean": float(x.mean()),
                     "range": float(np.ptp(x)), "variance": float(x.var(ddof=1)),
                     "sd": float(x.std(ddof=1)), "iqr": float(q3 - q1)})  # fmt: skip
    out = pd.DataFrame(rows)
    out["range_rank"] = out["range"].rank(ascending=False, method="min").astype(int)
    out["variance_rank"] = out["variance"].rank(ascending=False, method="min").astype(int)
    p = [np.nan]
    for a, b in zip(names[:-1], names[1:], strict=False):
        p.append(float(stats.levene(samples[a], samples[b], center="median").pvalue))
    out["bf_p_vs_previous"] = p
    return out
