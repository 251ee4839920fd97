"""Pointwise simulation envelopes of a summary function (spatstat ``envelope``)."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd

from .. import _validate
from ..errors import InvalidParameterError
from ..window import Window
from ._common import _r_values, as_points
from .estimators import kest

__all__ = ["envelope"]


# mirrors spatstat envelope (nsim, fun, r, savefuns; alpha for its nrank)
def envelope(
    sampler: Any,
    window: Window,
    rng: np.random.Generator,
    *,
    nsim: int = 99,
    fun: Callable[..., pd.DataFrame] = kest,
    r: np.ndarray | None = None,
    alpha: float = 0.05,
    observed: Any = None,
    savefuns: bool = False,
    **kw: Any,
) -> pd.DataFrame:
    """Pointwise simulation envelope of a summary function (spatstat ``envelope``).

    Draws ``nsim`` patterns ``sampler.sample(window, rng)``, evaluates ``fun`` on each at the
    same distances and reports, at each ``r``, the mean and the ``alpha / 2`` and
    ``1 − alpha / 2`` quantiles (numpy's linear interpolation) of the simulated values.

    Parameters
    ----------
    sampler : object
        Anything with ``.sample(window, rng) -> (k, 2) array``, e.g. :class:`~oopgis.Poisson`.
    window : Window
        Window the patterns are drawn in and summarised on.
    rng : numpy.random.Generator
        The only source of randomness; a fixed seed reproduces the envelope.
    nsim : int
        Number of simulated patterns (>= 1).
    fun : callable
        ``fun(points, window, r=..., **kw) -> DataFrame`` with columns ``r``, ``theo`` and one
        estimate column: :func:`kest` (default), :func:`lest` or :func:`pcf`.
    r : array_like, optional
        Distances. Default: :func:`kest`'s grid for ``observed`` when given, else 513 values
        from 0 to a quarter of the shorter side of the window's bounding box.
    alpha : float
        Pointwise level in (0, 1): the band holds the central ``1 − alpha`` of the simulated
        values at each ``r``. spatstat's default (``nrank = 1``: simulated minimum and maximum)
        corresponds to ``alpha = 2 / (nsim + 1)`` up to the quantile interpolation.
    observed : array_like, geopandas.GeoSeries, geopandas.GeoDataFrame or shapely geometry
        A data pattern in ``window`` (coordinates or point geometries as in :func:`kest`);
        its summary is added as column ``obs``.
    savefuns : bool
        Also keep the ``(nsim, len(r))`` simulated values in ``result.attrs["simfuns"]``.
    **kw
        Passed to ``fun`` (e.g. ``correction="border"``).

    Returns
    -------
    pandas.DataFrame
        Columns ``r``, ``obs`` (only with ``observed``), ``theo``, ``mean``, ``lo``, ``hi``.
        Simulated values that are NaN (e.g. patterns with fewer than two points) are left out
        of the mean and quantiles at that ``r``; where every one is NaN the row is NaN.
    """
    rng = _validate.generator("rng", rng)
    if not callable(getattr(sampler, "sample", None)):
        msg = f"sampler must have a .sample(window, rng) method, got {type(sampler).__name__}"
        raise InvalidParameterError(msg)
    if not callable(fun):
        msg = f"fun must be a summary function such as kest, got {fun!r}"
        raise InvalidParameterError(msg)
    nsim = _validate.count("nsim", nsim)
    if nsim < 1:
        msg = "nsim must be at least 1"
        raise InvalidParameterError(msg)
    alpha = _validate.real("alpha", alpha, positive=True)
    if not alpha < 1:
        msg = f"alpha must lie in (0, 1), got {alpha!r}"
        raise InvalidParameterError(msg)
    obs_xy = None if observed is None else as_points(observed, window)
    rr = _r_values(r, window, None if obs_xy is None else len(obs_xy))

    obs = None
    if obs_xy is not None:
        df = fun(obs_xy, window, r=rr, **kw)
        obs = _estimate_column(df, fun)
    sims = np.empty((nsim, len(rr)))
    theo = None
    for i in range(nsim):
        df = fun(sampler.sample(window, rng), window, r=rr, **kw)
        sims[i] = _estimate_column(df, fun)
        if theo is None:
            theo = df["theo"].to_numpy(dtype=np.float64)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns give NaN, silently
        mean = np.nanmean(sims, axis=0)
        lo, hi = np.nanquantile(sims, [alpha / 2.0, 1.0 - alpha / 2.0], axis=0)
    out = pd.DataFrame({"r": rr})
    if obs is not None:
        out["obs"] = obs
    out["theo"] = theo
    out["mean"] = mean
    out["lo"] = lo
    out["hi"] = hi
    out.attrs["nsim"] = nsim
    out.attrs["alpha"] = alpha
    if savefuns:
        out.attrs["simfuns"] = sims
    return out


def _estimate_column(df: pd.DataFrame, fun: Any) -> np.ndarray:
    """Return the one column of a summary table that is neither ``r`` nor ``theo``."""
    cols = [c for c in df.columns if c not in ("r", "theo")]
    if len(cols) != 1:
        name = getattr(fun, "__name__", repr(fun))
        msg = f"{name} must return columns r, theo and one estimate, got {list(df.columns)}"
        raise InvalidParameterError(msg)
    return df[cols[0]].to_numpy(dtype=np.float64)
