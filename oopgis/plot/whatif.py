"""What-if figures: a cost distribution over realizations and where its disambiguations happened."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..errors import InvalidParameterError
from ..network import Network
from ..window import Window
from ._canvas import _new_figure, _settle_layout
from ._layers import _WINDOW_COLOR, _draw_context, _draw_window, _is_map
from .cartography import _credit, _decorate_map

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["plot_reps"]


def plot_reps(
    table: pd.DataFrame,
    summary: dict,
    *,
    events: np.ndarray | None = None,
    network: Network | None = None,
    window: Window | None = None,
    unit: str | None = None,
    title: str | None = None,
) -> Figure:
    """Draw a what-if's cost distribution, and optionally where its disambiguations happened.

    The first panel is the empirical CDF of the cost C over the **reached** runs, the second
    its histogram; both mark the mean (dashed), the median (solid) and the q05–q95 band
    (shaded) of ``summary`` (:func:`oopgis.experiment.summarize` of ``table``). The reached
    share with its Wilson 95 % interval is written on the figure, and unreachable runs are
    reported apart (count and mean partial cost), never mixed into the distribution. With
    ``events`` a third panel is a hexbin density of the disambiguation locations over all the
    realizations, on the network.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per realization with ``cost`` and ``status`` (``oopgis route --reps``'s table).
    summary : dict
        :func:`oopgis.experiment.summarize` of ``table``.
    events : numpy.ndarray, optional
        ``(k, 2)`` coordinates of every disambiguation of every realization.
    network : Network, optional
        Context drawn under the density (required with ``events``).
    window : Window, optional
        Insertion window outlined on the density map.
    unit : str, optional
        Unit of the costs, for the axis labels (default: the network's unit, ``lattice
        units`` on a network without CRS; none without a network).
    title : str, optional
        Figure title (default: the number of realizations).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    oopgis.errors.InvalidParameterError
        ``table`` lacks ``cost``/``status``, or ``events`` is not ``(k, 2)`` or comes without
        a network.
    """
    for col in ("cost", "status"):
        if col not in table.columns:
            msg = (
                f"table must have a {col!r} column (one row per realization), "
                f"got {list(table.columns)}"
            )
            raise InvalidParameterError(msg)
    if events is not None:
        events = (
            np.asarray(events, dtype=np.float64).reshape(-1, 2)
            if np.size(events)
            else np.zeros((0, 2))
        )
        if network is None:
            msg = "plot_reps: events need the network to draw them on"
            raise InvalidParameterError(msg)
    if unit is None:
        unit = network.unit if network is not None else ""
    reached = table["status"].to_numpy() == "reached"
    costs = np.sort(table["cost"].to_numpy(dtype=np.float64)[reached])
    ncols = 3 if events is not None else 2
    fig = _new_figure((5.0 * ncols, 4.6))
    axes = fig.subplots(1, ncols, squeeze=False)[0]
    u = f" ({unit})" if unit else ""
    stats = summary.get("cost") or None
    _ecdf_panel(axes[0], costs, stats, u)
    _hist_panel(axes[1], costs, stats, u)
    if events is not None and network is not None:
        _density_panel(axes[2], events, network, window, len(table))
    n, k = int(summary["reps"]), int(summary["reached"])
    lo, hi = summary["reached_share_ci"]
    line = (
        f"reached the target: {k} of {n} realizations ({summary['reached_share']:.1%}, "
        f"Wilson 95% [{lo:.1%}, {hi:.1%}]); cost statistics over the {k} reached runs"
    )
    part = summary.get("unreachable_cost")
    if summary["unreachable"]:
        line += f"; {summary['unreachable']} unreachable runs apart"
        if part:
            line += f" (partial cost mean {part['mean']:,.1f}{' ' + unit if unit else ''})"
    fig.suptitle(f"{title or f'what-if over {n} realizations'}\n{line}", fontsize=10)
    _settle_layout(fig)
    return fig


def _mark_stats(ax: Axes, stats: dict | None, *, vertical: bool = True) -> None:
    """Shade the q05–q95 band and draw the mean (dashed) and median (solid) lines."""
    if not stats:
        return
    ax.axvspan(stats["q05"], stats["q95"], color="#1f5fd1", alpha=0.12, zorder=0,
               label=f"q05–q95 [{stats['q05']:,.1f}, {stats['q95']:,.1f}]")  # fmt: skip
    ax.axvline(stats["mean"], color="black", ls="--", lw=1.3, label=f"mean {stats['mean']:,.1f}")
    ax.axvline(stats["median"], color="#e66100", ls="-", lw=1.3,
               label=f"median {stats['median']:,.1f}")  # fmt: skip


def _ecdf_panel(ax: Axes, costs: np.ndarray, stats: dict | None, u: str) -> None:
    """Draw the empirical CDF of the reached runs' costs."""
    if len(costs):
        y = np.arange(1, len(costs) + 1) / len(costs)
        ax.step(np.r_[costs[0], costs], np.r_[0.0, y], where="post", color="#1f5fd1", lw=1.8,
                label="ECDF (reached runs)")  # fmt: skip
    else:
        ax.text(0.5, 0.5, "no run reached the target", transform=ax.transAxes, ha="center")
    _mark_stats(ax, stats)
    ax.set_ylim(0, 1.02)
    ax.set_xlabel(f"cost C{u}")
    ax.set_ylabel("share of reached runs with cost ≤ C")
    ax.set_title("empirical CDF of cost", fontsize=10)
    if len(costs):
        ax.legend(fontsize=7.5, loc="lower right")
    ax.grid(alpha=0.3)


def _hist_panel(ax: Axes, costs: np.ndarray, stats: dict | None, u: str) -> None:
    """Draw the histogram of the reached runs' costs."""
    if len(costs):
        bins = int(np.clip(np.sqrt(len(costs)) * 1.5, 5, 40))
        if costs[0] == costs[-1]:
            bins = 1
        ax.hist(costs, bins=bins, color="#9ebbe8", edgecolor="white", label="reached runs")
    else:
        ax.text(0.5, 0.5, "no run reached the target", transform=ax.transAxes, ha="center")
    _mark_stats(ax, stats)
    ax.set_xlabel(f"cost C{u}")
    ax.set_ylabel("realizations")
    ax.set_title("histogram of cost", fontsize=10)
    if len(costs):
        ax.legend(fontsize=7.5, loc="upper right")
    ax.grid(alpha=0.3, axis="y")


def _density_panel(
    ax: Axes, events: np.ndarray, network: Network, window: Window | None, reps: int
) -> None:
    """Draw a hexbin density of the disambiguation locations over the network."""
    from matplotlib.ticker import MaxNLocator

    _draw_context(ax, network, [])
    if window is not None:
        _draw_window(ax, window, [], color=_WINDOW_COLOR, label="insertion window")
        xmin, ymin, xmax, ymax = window.geometry.bounds
    else:
        xmin, ymin, xmax, ymax = network.bounds()
    pad = 0.08 * max(xmax - xmin, ymax - ymin)
    extent = (xmin - pad, xmax + pad, ymin - pad, ymax + pad)
    if len(events):
        hb = ax.hexbin(events[:, 0], events[:, 1], gridsize=25, mincnt=1, cmap="magma_r",
                       extent=extent, zorder=3, alpha=0.9, vmin=1)  # fmt: skip
        counts = np.asarray(hb.get_array(), dtype=np.float64)
        hb.set_clim(1, max(2.0, float(counts.max())))
        bar = ax.figure.colorbar(hb, ax=ax, shrink=0.8, label="disambiguations per hexagon")
        bar.locator = MaxNLocator(integer=True)
        bar.update_ticks()
    else:
        ax.text(0.5, 0.5, "no disambiguation in any run", transform=ax.transAxes, ha="center")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    k = len(events)
    what = f"{k} disambiguation{'' if k == 1 else 's'}"
    ax.set_title(f"where the {what} happened\n(all {reps} realizations)", fontsize=10)
    if _is_map(network):
        _decorate_map(ax, network.crs, extent, credit=_credit(network, None))
    else:
        ax.set_xlabel("x (local frame)")
        ax.set_ylabel("y (local frame)")
