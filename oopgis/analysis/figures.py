"""The paper's analysis figures as matplotlib Figures (Figure API, no pyplot state)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..errors import AnalysisError
from .data import symbol
from .ordering import dkw_epsilon, ecdf

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from .forest import ForestResult

__all__ = [
    "contour",
    "corr_vs",
    "ecdfs",
    "importance",
    "mean_vs",
]


def _figure(size: tuple[float, float] = (6.4, 4.4)) -> tuple[Figure, Axes]:
    fig = Figure(figsize=size, layout="constrained")
    return fig, fig.add_subplot()


def _check(rows: pd.DataFrame, cols: list[str], what: str) -> None:
    for c in cols:
        if c not in rows:
            msg = f"the {what} figure needs the column {c!r}, which is missing"
            raise AnalysisError(msg)


def _levels_cmap(n: int):
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(v) for v in np.linspace(0.0, 0.92, max(n, 1))]


def mean_vs(
    rows: pd.DataFrame, x: str, by: str, *, response: str = "cost", max_lines: int = 12
) -> Figure:
    """Plot the mean of ``response`` against ``x``, one line per level of ``by``.

    An interaction plot (paper Figs. 3a, 4, 6a): each point is the mean over all other
    factors. Many levels of ``by`` are thinned to ``max_lines`` evenly spaced ones.

    Parameters
    ----------
    rows : pandas.DataFrame
        Trial rows.
    x : str
        Column on the horizontal axis.
    by : str
        Column with one line per level.
    response : str
        Column averaged (default ``cost``, i.e. C).
    max_lines : int
        Most lines drawn.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    oopgis.errors.AnalysisError
        When a column is missing.
    """
    _check(rows, [x, by, response], "interaction")
    m = rows.groupby([by, x])[response].mean().unstack(by)
    levels = list(m.columns)
    if len(levels) > max_lines:
        keep = np.unique(np.linspace(0, len(levels) - 1, max_lines).round().astype(int))
        levels = [levels[i] for i in keep]
    fig, ax = _figure()
    for color, lev in zip(_levels_cmap(len(levels)), levels, strict=False):
        ax.plot(m.index, m[lev], marker="o", ms=3, lw=1.2, color=color,
                label=f"{symbol(by)} = {lev:g}")  # fmt: skip
    ax.set_xlabel(symbol(x))
    ax.set_ylabel(f"mean {symbol(response)}" if response != "cost" else "mean traversal cost C̄")
    ax.set_title(f"C̄ vs {symbol(x)} for each {symbol(by)} (averaged over the other factors)",
                 fontsize=10)  # fmt: skip
    ax.legend(fontsize=7, ncol=2 if len(levels) > 6 else 1, loc="best")
    ax.grid(alpha=0.3)
    return fig


def corr_vs(
    rows: pd.DataFrame, x: str = "d", by: str = "gamma", *, count: str | None = None
) -> Figure:
    """Plot Corr(C̄, ``by``) against ``x`` (paper Fig. 3b).

    At each ``x``, the correlation across the levels of ``by`` of the mean costs C̄: a thick
    line for C̄ averaged over counts and, when ``count`` varies, one thin line per level of
    ``count``. A constant row of means has no correlation (a gap in the line).

    Parameters
    ----------
    rows : pandas.DataFrame
        Trial rows.
    x : str
        Column on the horizontal axis (default ``d``).
    by : str
        Column correlated with C̄ (default ``gamma``).
    count : str, optional
        Obstacle-count column with one thin line per level; ignored when it is missing or
        constant.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    oopgis.errors.AnalysisError
        When ``x``, ``by`` or ``cost`` is missing.
    """
    _check(rows, [x, by, "cost"], "correlation")
    fig, ax = _figure()

    def corr_line(frame):
        m = frame.groupby([x, by])["cost"].mean().unstack(by)
        lv = np.asarray(m.columns, dtype=float)
        return m.index, [np.corrcoef(lv, r)[0, 1] if np.std(r) > 0 else np.nan
                         for r in m.to_numpy()]  # fmt: skip

    if count is not None and count in rows and rows[count].nunique() > 1:
        levels = sorted(rows[count].unique())
        for color, lev in zip(_levels_cmap(len(levels)), levels, strict=False):
            xs, cs = corr_line(rows[rows[count] == lev])
            ax.plot(xs, cs, lw=0.9, color=color, alpha=0.8, label=f"{symbol(count)} = {lev:g}")
    xs, cs = corr_line(rows)
    ax.plot(xs, cs, lw=2.4, color="black", label="all counts")
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_ylim(-1.05, 1.05)
    ax.set_xlabel(symbol(x))
    ax.set_ylabel(f"Corr(C̄, {symbol(by)})")
    ax.set_title(f"Correlation of C̄ with {symbol(by)} at each {symbol(x)}", fontsize=10)
    ax.legend(fontsize=7, ncol=2, loc="best")
    ax.grid(alpha=0.3)
    return fig


def contour(rows: pd.DataFrame, x: str, y: str, *, response: str = "cost") -> Figure:
    """Draw filled contours of the mean ``response`` over the (``x``, ``y``) grid.

    Paper Figs. 5 and 6b.

    Parameters
    ----------
    rows : pandas.DataFrame
        Trial rows.
    x, y : str
        Columns on the horizontal and vertical axes.
    response : str
        Column averaged (default ``cost``, i.e. C).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    oopgis.errors.AnalysisError
        When a column is missing or ``x`` or ``y`` has fewer than two levels.
    """
    _check(rows, [x, y, response], "contour")
    m = rows.groupby([y, x])[response].mean().unstack(x)
    if m.shape[0] < 2 or m.shape[1] < 2:
        msg = f"a contour of C̄ needs at least two levels of {x!r} and of {y!r}"
        raise AnalysisError(msg)
    fig, ax = _figure()
    xx, yy = np.meshgrid(np.asarray(m.columns, float), np.asarray(m.index, float))
    cs = ax.contourf(xx, yy, m.to_numpy(), levels=14, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="mean traversal cost C̄")
    ax.set_xlabel(symbol(x))
    ax.set_ylabel(symbol(y))
    ax.set_title(f"C̄ over ({symbol(x)}, {symbol(y)})", fontsize=10)
    return fig


def importance(
    result: ForestResult, *, title: str = "Random-forest permutation importance"
) -> Figure:
    """Draw a bar chart of a random forest's permutation importance (paper Fig. 7).

    One bar per predictor, most important on top: the increase in MSE when it is permuted,
    with ± its sd over the permutations as error bars.

    Parameters
    ----------
    result : ForestResult
        A fitted forest, as :func:`~oopgis.analysis.forest.random_forest` returns it.
    title : str
        First line of the title (the second gives the OOB R² and MSE).

    Returns
    -------
    matplotlib.figure.Figure
    """
    imp = result.importance.iloc[::-1]
    fig, ax = _figure((6.0, 0.6 + 0.5 * len(imp)))
    ax.barh([symbol(p) for p in imp["predictor"]], imp["perm_mean"], xerr=imp["perm_sd"],
            color="#3b6ea5")  # fmt: skip
    ax.set_xlabel("increase in MSE when permuted")
    ax.set_title(f"{title}\nOOB R² = {result.oob_r2:.3f}, OOB MSE = {result.mse:.2f}", fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    return fig


#: Pooled quantile the ECDF axis is cut at when a few far values would squeeze the curves.
ECDF_AXIS_QUANTILE = 0.999


def _tail_cut(ax, samples: Mapping[str, np.ndarray]) -> str:
    """Cut the x axis at the pooled :data:`ECDF_AXIS_QUANTILE` under a long tail; say so.

    The tail counts as long when the largest value lies beyond the quantile by more than half
    the quantile's distance from the smallest value. Returns the note for the axis label
    (empty when the axis is not cut).
    """
    pooled = np.concatenate([np.asarray(x, dtype=float).ravel() for x in samples.values()])
    pooled = pooled[np.isfinite(pooled)]
    lo, hi = float(pooled.min()), float(pooled.max())
    q = float(np.quantile(pooled, ECDF_AXIS_QUANTILE))
    if not hi - q > 0.5 * (q - lo) > 0:
        return ""
    beyond = int((pooled > q).sum())
    pad = 0.02 * (q - lo)
    ax.set_xlim(lo - pad, q + pad)
    return (f"\n(cut at the pooled {100 * ECDF_AXIS_QUANTILE:g} % quantile {q:.4g}; "
            f"{beyond} of {len(pooled)} beyond, up to {hi:.4g})")  # fmt: skip


def ecdfs(
    samples: Mapping[str, np.ndarray], *, alpha: float = 0.05, xlabel: str = "traversal cost C"
) -> Figure:
    """Plot the ECDFs of several cost samples with their DKW (1 − ``alpha``) bands (paper §6).

    Parameters
    ----------
    samples : mapping of str to numpy.ndarray
        Sample name (legend label) → values, in legend order.
    alpha : float
        One minus the confidence level of each band.
    xlabel : str
        Label of the horizontal axis.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    oopgis.errors.AnalysisError
        When ``samples`` is empty or a sample has fewer than two finite values.
    """
    if not samples:
        msg = "an ECDF figure needs at least one sample"
        raise AnalysisError(msg)
    fig, ax = _figure()
    for color, (name, x) in zip(_levels_cmap(len(samples)), samples.items(), strict=False):
        v, f = ecdf(x)
        eps = dkw_epsilon(len(np.asarray(x)), alpha=alpha)
        ax.step(v, f, where="post", color=color, lw=1.3, label=f"{name} (n = {len(x)})")
        ax.fill_between(v, np.clip(f - eps, 0, 1), np.clip(f + eps, 0, 1), step="post",
                        color=color, alpha=0.15, lw=0)  # fmt: skip
    ax.set_xlabel(xlabel + _tail_cut(ax, samples))
    ax.set_ylabel("empirical CDF")
    ax.set_title(f"ECDFs with {100 * (1 - alpha):.0f} % DKW bands", fontsize=10)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)
    return fig
