"""Intervals of what-if means that stay inside each quantity's support.

Costs, lengths, disambiguation costs and counts are non-negative, shares lie in [0, 1]; a
normal or Student-t interval of their mean can reach below zero (``0.03 [-0.00, 0.06]``) when
most runs sit at the boundary. Each quantity therefore gets an interval built for its support:

- ``cost``, ``length``, ``disambiguation_cost``: the **bootstrap percentile** interval of the
  mean (:func:`bootstrap_mean_interval`, :data:`BOOTSTRAP_RESAMPLES` resamples of the reached
  runs, seeded from the run's seed). No shape is assumed (costs are skewed, disambiguation
  costs mostly zero), and every resampled mean lies within the smallest and largest value
  seen, so the interval does too.
- ``n_disambiguations``: an **exact Poisson** (Garwood) interval of the mean count, scaled by
  the observed dispersion when the counts are over-dispersed (:func:`count_mean_interval`).
  N_dis is often a rare count (a mean of 0.01 over 100 runs is one disambiguation): there the
  percentile bootstrap and the t interval cover the truth 62 % of the time (100 runs), the
  exact interval 99 %, and with no disambiguation at all its upper bound (3.69 / runs) is
  still informative. Var/mean above 1 (the counts are zero-inflated and over-dispersed; the
  analysis fits a ZINB to them) widens it as a quasi-Poisson would: without that the plain
  Poisson interval covers 73-86 % on negative-binomial and zero-inflated counts, with it 94-96 %
  (``scripts/interval_coverage.py``).
- ``reached_share``: the Wilson score interval (:func:`~oopgis.experiment.trials.wilson_interval`).
- paired differences (``diff_cost``), which may be negative: the symmetric Student-t interval
  (:func:`student_mean_interval`).

Below two values there is no interval (NaN bounds).
"""

from __future__ import annotations

import math
import zlib

import numpy as np

from ..errors import InvalidParameterError

__all__ = [
    "BOOTSTRAP_RESAMPLES",
    "INTERVAL_METHODS",
    "bootstrap_mean_interval",
    "count_mean_interval",
    "interval_rng",
    "interval_summary",
    "student_mean_interval",
]

#: Resamples of every bootstrap percentile interval.
BOOTSTRAP_RESAMPLES = 2000

#: The interval of each summarised quantity: its method's name and what it is.
INTERVAL_METHODS: dict[str, tuple[str, str]] = {
    "reached_share": ("wilson", "Wilson score interval of the share"),
    "cost": ("bootstrap-percentile", "bootstrap percentile interval of the mean"),
    "length": ("bootstrap-percentile", "bootstrap percentile interval of the mean"),
    "disambiguation_cost": ("bootstrap-percentile", "bootstrap percentile interval of the mean"),
    "n_disambiguations": (
        "poisson-exact-scaled",
        "exact Poisson (Garwood) interval of the mean count, scaled by var/mean when above 1",
    ),
    "diff_cost": ("student-t", "Student-t interval of the mean paired difference"),
}

#: Spawn-key tag of the bootstrap streams (apart from the runs' two-word keys).
_STREAM = 0x1B007

#: Largest resample block, in drawn indices (8 MiB of int64 at a time).
_BLOCK = 1 << 20


def _check_level(level: float) -> float:
    if not 0.0 < float(level) < 1.0:
        msg = f"level must lie in (0, 1), got {level!r}"
        raise InvalidParameterError(msg)
    return float(level)


def interval_rng(seed: int, label: str = "") -> np.random.Generator:
    """Return the Generator of the bootstrap resamples of ``label`` under root ``seed``.

    ``SeedSequence(seed, spawn_key=(tag, crc32(label), 0))``: the same seed and label give the
    same resamples (so the same interval), whatever else is summarised beside them, and the
    key never equals a run's two-word ``(replicate, stream)`` key.

    Parameters
    ----------
    seed : int
        The run's root seed, ``>= 0``.
    label : str
        What is resampled (a placement's label).

    Returns
    -------
    numpy.random.Generator
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        msg = f"seed must be a non-negative integer, got {seed!r}"
        raise InvalidParameterError(msg)
    key = (_STREAM, zlib.crc32(label.encode("utf-8")), 0)
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=key))


def bootstrap_mean_interval(
    values: np.ndarray,
    *,
    rng: np.random.Generator,
    level: float = 0.95,
    resamples: int = BOOTSTRAP_RESAMPLES,
) -> tuple[np.ndarray, np.ndarray]:
    """Bootstrap percentile interval of the mean of each column, from one set of resamples.

    Each resample draws ``k`` rows with replacement (the same rows for every column); the
    bounds are the ``(1 ∓ level) / 2`` quantiles (linear) of the resampled means. A constant
    column gets its value as both bounds.

    Parameters
    ----------
    values : numpy.ndarray
        ``(k,)`` or ``(k, m)`` values (``k`` runs, ``m`` quantities).
    rng : numpy.random.Generator
        The resamples' stream (:func:`interval_rng`).
    level : float
        Confidence level in (0, 1).
    resamples : int
        Number of resamples, ``>= 1``.

    Returns
    -------
    lo, hi : numpy.ndarray
        ``(m,)`` bounds (scalars' arrays for a 1-d input); NaN below two rows.
    """
    level = _check_level(level)
    if isinstance(resamples, bool) or not isinstance(resamples, (int, np.integer)) or resamples < 1:
        msg = f"resamples must be a positive integer, got {resamples!r}"
        raise InvalidParameterError(msg)
    x = np.asarray(values, dtype=np.float64)
    x = x.reshape(len(x), -1)
    k, m = x.shape
    if k < 2:
        return np.full(m, np.nan), np.full(m, np.nan)
    const = np.ptp(x, axis=0) == 0
    lo, hi = x[0].copy(), x[0].copy()
    vary = np.flatnonzero(~const)
    if not len(vary):  # every column constant (a deterministic placement): nothing to draw
        return lo, hi
    cols = [np.ascontiguousarray(x[:, j]) for j in vary]
    means = np.empty((int(resamples), len(cols)))
    block = max(1, _BLOCK // k)
    for a in range(0, int(resamples), block):  # blocks of resamples, each one vectorised
        b = min(int(resamples), a + block)
        idx = rng.integers(0, k, size=(b - a, k))
        for j, col in enumerate(cols):
            means[a:b, j] = np.take(col, idx).mean(axis=1)
    alpha = (1.0 - level) / 2.0
    lo[vary], hi[vary] = np.quantile(means, [alpha, 1.0 - alpha], axis=0)
    return lo, hi


def count_mean_interval(counts: np.ndarray, *, level: float = 0.95) -> tuple[float, float]:
    """Exact Poisson interval of a mean count, scaled by its over-dispersion.

    With ``S`` the total of ``n`` counts and ``φ = max(1, var / mean)`` (1 without a count),
    the bounds are ``φ/n · G⁻¹(S/φ; α/2)`` (0 when ``S = 0``) and ``φ/n · G⁻¹(S/φ + 1; 1 − α/2)``
    with ``G⁻¹(a; q)`` the ``q`` quantile of a unit Gamma(a): Garwood's exact interval for
    ``φ = 1``, a quasi-Poisson one otherwise. Under-dispersed counts keep ``φ = 1``
    (conservative).

    Parameters
    ----------
    counts : numpy.ndarray
        Non-negative counts, one per run.
    level : float
        Confidence level in (0, 1).

    Returns
    -------
    lo, hi : float
        NaN below two counts.
    """
    from scipy.special import gammaincinv

    level = _check_level(level)
    x = np.asarray(counts, dtype=np.float64)
    n = len(x)
    if n < 2:
        return math.nan, math.nan
    if np.any(x < 0) or not np.all(np.isfinite(x)):
        msg = "counts must be finite and non-negative"
        raise InvalidParameterError(msg)
    total = float(x.sum())
    phi = max(1.0, float(x.var(ddof=1)) * n / total) if total > 0 else 1.0
    alpha = (1.0 - level) / 2.0
    shape = total / phi
    lo = phi * float(gammaincinv(shape, alpha)) / n if total > 0 else 0.0
    hi = phi * float(gammaincinv(shape + 1.0, 1.0 - alpha)) / n
    return lo, hi


def student_mean_interval(x: np.ndarray, *, level: float = 0.95) -> tuple[float, float, float]:
    """Mean and its symmetric Student-t interval (for quantities of either sign).

    Parameters
    ----------
    x : numpy.ndarray
        The values.
    level : float
        Confidence level in (0, 1).

    Returns
    -------
    mean, lo, hi : float
        NaN without values; NaN bounds below two.
    """
    from scipy.stats import t as student

    level = _check_level(level)
    x = np.asarray(x, dtype=np.float64)
    n = len(x)
    if n == 0:
        return math.nan, math.nan, math.nan
    mean = float(np.mean(x))
    if n < 2:
        return mean, math.nan, math.nan
    half = float(student.ppf(0.5 + level / 2.0, n - 1)) * float(np.std(x, ddof=1)) / math.sqrt(n)
    return mean, mean - half, mean + half


def interval_summary(
    columns: tuple[str, ...], *, level: float = 0.95, seed: int | None = None
) -> dict[str, object]:
    """Say which interval each quantity got: the ``intervals`` entry of a JSON result.

    Parameters
    ----------
    columns : tuple of str
        Keys of :data:`INTERVAL_METHODS`.
    level : float
        Their confidence level.
    seed : int, optional
        The root seed the bootstrap streams came from.

    Returns
    -------
    dict
        ``level``, ``methods`` (quantity → method name), ``descriptions`` (method name → what
        it is), ``bootstrap_resamples`` and ``bootstrap_seed``.
    """
    methods = {c: INTERVAL_METHODS[c][0] for c in columns}
    return {
        "level": level,
        "methods": methods,
        "descriptions": {INTERVAL_METHODS[c][0]: INTERVAL_METHODS[c][1] for c in columns},
        "bootstrap_resamples": BOOTSTRAP_RESAMPLES,
        "bootstrap_seed": seed,
    }
