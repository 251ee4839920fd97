"""Placements side by side on one network: the same extent and scale, costs in the titles."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from ..errors import InvalidParameterError
from ..network import Network
from ..obstacles import ObstacleField
from ..policies.base import Traversal
from ..window import Window
from ._canvas import _new_figure, _settle_layout
from ._layers import _is_map, _legend_order
from .cartography import GIDS, _credit, _crs_name, _decorate_map, _panel_data, _scalebar_room
from .maps import _draw_map_panel, _map_extent, _map_size

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["plot_compare"]


def plot_compare(
    panels: Sequence[tuple[str, ObstacleField, Traversal]],
    network: Network,
    *,
    window: Window | None = None,
    ncols: int | None = None,
    title: str | None = None,
) -> Figure:
    """Draw placements side by side on one network: same extent, same scale, costs in titles.

    One panel per placement (label, field, traversal) on the same network: same extent, same
    scale, each panel titled with its label and the run's cost.
    Every panel is drawn like a real-network :func:`~oopgis.plot.maps.plot_traversal` map
    (context, window, disks to scale, the route's legs, disambiguations, endpoints) over the
    union of all the panels' extents, so the panels share their extent and scale. Each panel
    has a scale bar; the first also has the north arrow; under the panels, one legend lists
    what any panel draws, beside the CRS name and the data credit (all with the ``gid``
    values of :data:`~oopgis.plot.cartography.GIDS`). On a network without a CRS (the
    lattice) there is no map furniture and the axes read in the local frame.

    Parameters
    ----------
    panels : sequence of (str, ObstacleField, Traversal)
        The placements, in order: a label, the obstacles and the traversal across them.
    network : Network
        The network every traversal ran on.
    window : Window, optional
        Insertion window outlined on every panel.
    ncols : int, optional
        Panels per row (default: all in one row up to 3 panels, else ⌈√n⌉: 2 × 2 for 4).
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    oopgis.errors.InvalidParameterError
        No panels, a panel that is not (label, field, traversal), or ``ncols`` < 1.
    """
    panels = _check_panels(panels)
    n = len(panels)
    if ncols is None:  # one row up to 3 panels, then a square-ish grid (2 x 2 for 4)
        ncols = n if n <= 3 else int(np.ceil(np.sqrt(n)))
    if isinstance(ncols, bool) or not isinstance(ncols, (int, np.integer)) or ncols < 1:
        msg = f"ncols must be a positive integer, got {ncols!r}"
        raise InvalidParameterError(msg)
    ncols = min(int(ncols), n)
    nrows = -(-n // ncols)
    extent = _map_extent(network, [(f, t) for _, f, t in panels], window, None)
    if _is_map(network):  # the panels' scale bars below their data, not on it
        data = shapely.union_all([_panel_data(network, f, t, window) for _, f, t in panels])
        extent = _scalebar_room(extent, data, left_free=True)
    w, h = _map_size(extent, 4.6 if ncols > 1 else 7.0, 6.0)
    w = max(w, 3.2)  # room for the panel titles beside tall, narrow maps
    footer = 1.0  # the legend, the CRS name and the credit, in a row of their own
    fig = _new_figure((w * ncols + 0.8, (h + 0.8) * nrows + footer + (0.4 if title else 0.0)))
    grid = fig.add_gridspec(nrows + 1, ncols, height_ratios=[h + 0.8] * nrows + [footer])
    handles: dict[str, Any] = {}
    for i, (label, field, trav) in enumerate(panels):
        row, col = divmod(i, ncols)
        ax = fig.add_subplot(grid[row, col])
        own: list = []
        _draw_map_panel(ax, network, field, trav, window, extent, own)
        handles.update((hd.get_label(), hd) for hd in own if hd.get_label() not in handles)
        if _is_map(network):
            _decorate_map(ax, network.crs, extent, north=i == 0, notes=False,
                          avoid=_panel_data(network, field, trav, window))  # fmt: skip
        else:
            ax.set_xlabel("x (local frame)", fontsize=9)
            ax.set_ylabel("y (local frame)", fontsize=9)
        if col:  # the same extent in every panel: the y axis is labelled once per row
            ax.set_ylabel("")
        ax.set_title(_panel_title(label, trav, network.unit), fontsize=9)
    _compare_footer(fig.add_subplot(grid[nrows, :]), network, list(handles.values()))
    if title:
        fig.suptitle(title, fontsize=11)
    _settle_layout(fig)
    return fig


def _compare_footer(ax: Axes, network: Network, handles: list) -> None:
    """Fill the footer row: one legend for all panels, then the CRS name and the credit."""
    ax.set_axis_off()
    ax.legend(handles=_legend_order(handles), loc="upper center", ncols=min(len(handles), 5),
              fontsize=8, frameon=False)  # fmt: skip
    if not _is_map(network):
        return
    crs = ax.text(0.0, 0.0, f"CRS: {_crs_name(network)}", transform=ax.transAxes, fontsize=7.5,
                  ha="left", va="bottom")  # fmt: skip
    crs.set_gid(GIDS["crs"])
    credit = _credit(network, None)
    if credit:
        text = ax.text(1.0, 0.0, credit, transform=ax.transAxes, fontsize=7.5, ha="right",
                       va="bottom")  # fmt: skip
        text.set_gid(GIDS["credit"])


def _check_panels(
    panels: Sequence[tuple[str, ObstacleField, Traversal]],
) -> list[tuple[str, ObstacleField, Traversal]]:
    """Check that ``panels`` is a non-empty sequence of (label, field, traversal)."""
    out = list(panels)
    if not out:
        msg = "plot_compare needs at least one panel (label, field, traversal)"
        raise InvalidParameterError(msg)
    for i, panel in enumerate(out):
        ok = (
            isinstance(panel, tuple)
            and len(panel) == 3
            and isinstance(panel[1], ObstacleField)
            and isinstance(panel[2], Traversal)
        )
        if not ok:
            msg = f"panel {i} must be a (label, ObstacleField, Traversal) tuple, got {panel!r}"
            raise InvalidParameterError(msg)
    return [(str(label), f, t) for label, f, t in out]


def _panel_title(label: str, traversal: Traversal, unit: str) -> str:
    """Return a compare panel's title: the label and status, then the run's costs."""
    u = f" {unit}" if unit else ""
    status = "" if traversal.status == "reached" else f" ({traversal.status})"
    return (
        f"{label}{status}: C = {traversal.cost:,.0f}{u}\nL {traversal.length:,.0f}{u} + "
        f"disamb. {traversal.disambiguation_cost:,.0f}{u} (N_dis {traversal.n_disambiguations})"
    )
