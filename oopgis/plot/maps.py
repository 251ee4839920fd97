"""Maps of one run: a route with its network, window, obstacles and disambiguations; fields."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, overload

import numpy as np
import shapely

from ..network import Network
from ..obstacles import ObstacleField
from ..policies.base import Traversal
from ..window import Window
from ._canvas import _figure_and_axes, _settle_layout
from ._layers import (
    _ROUTE_COLOR,
    _WINDOW_COLOR,
    _draw_context,
    _draw_disks,
    _draw_edges,
    _draw_endpoints,
    _draw_events,
    _draw_legs,
    _draw_marked_disks,
    _draw_outcome_disks,
    _draw_snaps,
    _draw_window,
    _is_map,
    _legend_order,
)
from .cartography import _credit, _decorate_map, _panel_data, _scalebar_room

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure, SubFigure

    from ..sources.endpoints import Snap

__all__ = ["plot_obstacles", "plot_traversal"]


# -- route maps ------------------------------------------------------------------------------------


def _stats_line(traversal: Traversal, unit: str = "") -> str:
    """Return ``C = …, L = …, disambiguation cost = …, N_dis = …`` for titles."""
    u = f" {unit}" if unit else ""
    return (
        f"C = {traversal.cost:.2f}{u}, L = {traversal.length:.2f}{u}, "
        f"disambiguation cost = {traversal.disambiguation_cost:.2f}{u}, "
        f"N_dis = {traversal.n_disambiguations}"
    )


@overload
def plot_traversal(
    network: Network,
    field: ObstacleField,
    traversal: Traversal,
    *,
    window: Window | None = ...,
    ax: None = ...,
    title: str | None = ...,
    show_edges: bool = ...,
    snaps: Sequence[Snap] | None = ...,
    credit: str | None = ...,
) -> Figure: ...
@overload
def plot_traversal(
    network: Network,
    field: ObstacleField,
    traversal: Traversal,
    *,
    window: Window | None = ...,
    ax: Axes,
    title: str | None = ...,
    show_edges: bool = ...,
    snaps: Sequence[Snap] | None = ...,
    credit: str | None = ...,
) -> Figure | SubFigure: ...
def plot_traversal(
    network: Network,
    field: ObstacleField,
    traversal: Traversal,
    *,
    window: Window | None = None,
    ax: Axes | None = None,
    title: str | None = None,
    show_edges: bool = True,
    snaps: Sequence[Snap] | None = None,
    credit: str | None = None,
) -> Figure | SubFigure:
    """Draw a traversal on its network: a route map.

    On a network in a local frame (the paper's lattice) the whole network is drawn in light
    grey, the window outlined in black, true disks filled red, false disks dashed grey and
    disambiguated disks thick; the route is blue, each disambiguation is marked where it
    happened (red cross: the obstacle was true, green circle: false), the source is a green
    triangle and the target a purple star (the symbols of QGIS's and the HTML maps).

    On a real network (one with a CRS) the map is framed on the route, the window, the
    obstacles and the endpoints with a margin; streets (grey) or water cells (pale blue) are
    quiet context; the route is drawn on top with a white casing, one colour per leg (the
    walk split at each replan); disks are to scale (true filled, false dashed) and the
    disambiguated ones are outlined in the colour of their outcome; given endpoints are
    joined to their snapped nodes by dotted lines. A scale bar, a north arrow (true north in
    the projected CRS), the CRS name and the data credit are drawn on the map (their
    artists carry the ``gid`` values of :data:`~oopgis.plot.cartography.GIDS`), and the axes
    read in kilometres.

    In both, the legend lists only what is drawn. The title is the axes' title, or the
    figure's (``suptitle``) on a new figure of a map much taller than wide.

    Parameters
    ----------
    network : Network
        The network routed on.
    field : ObstacleField
        The obstacles.
    traversal : Traversal
        The traversal to draw.
    window : Window, optional
        Insertion window to outline.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; default a new figure (no pyplot, no display needed).
    title : str, optional
        First title line (default: the policy and status); a second line always gives C, L,
        the disambiguation cost and N_dis.
    show_edges : bool
        Draw the network edges (a single LineCollection, fast for large networks).
    snaps : sequence of Snap, optional
        The source and target snaps (:func:`oopgis.sources.snap_point`): each given point is
        drawn and joined to its node when it moved.
    credit : str, optional
        Data credit printed on a real-network map (default: the network's attribution, else
        the licence line of the shipped sample it was read from; none when neither exists).

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding the map (``ax``'s :class:`~matplotlib.figure.SubFigure` when it
        belongs to one).
    """
    if not _is_map(network):
        return _plot_lattice(network, field, traversal, window, ax, title, show_edges)
    data = _panel_data(network, field, traversal, window)
    extent = _map_extent(network, [(field, traversal)], window, snaps)
    extent = _scalebar_room(extent, data, left_free=False)
    own_figure = ax is None
    fig, ax = _figure_and_axes(ax, _map_figsize(extent))
    handles: list = []
    _draw_map_panel(ax, network, field, traversal, window, extent, handles, show_edges=show_edges)
    if snaps:
        _draw_snaps(ax, snaps, handles)
    _decorate_map(ax, network.crs, extent, credit=_credit(network, credit), avoid=data)
    head = title if title is not None else f"{traversal.policy}: {traversal.status}"
    text = f"{head}\n{_stats_line(traversal, network.unit)}"
    narrow = extent[3] - extent[2] > 1.5 * (extent[1] - extent[0])
    if own_figure and narrow:  # a tall map is narrower than its title: title the figure
        fig.suptitle(text, fontsize=10)
    else:
        ax.set_title(text, fontsize=10)
    if own_figure:  # a figure legend: the constrained layout makes room for it
        where: Any = "outside right center" if narrow else "outside right upper"  # off the title
        fig.legend(handles=_legend_order(handles), loc=where, fontsize=8)
        _settle_layout(fig)
    else:
        ax.legend(handles=_legend_order(handles), loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  fontsize=8)  # fmt: skip
    return fig


def _plot_lattice(
    network: Network,
    field: ObstacleField,
    traversal: Traversal,
    window: Window | None,
    ax: Axes | None,
    title: str | None,
    show_edges: bool,
) -> Figure | SubFigure:
    """Draw the local-frame map of :func:`plot_traversal` (the whole network, no furniture)."""
    from matplotlib.lines import Line2D

    fig, ax = _figure_and_axes(ax, (9.0, 6.5))
    handles: list = []
    if show_edges and network.n_edges:
        _draw_edges(ax, network, handles)
    if window is not None:
        _draw_window(ax, window, handles)
    if len(field):
        _draw_disks(ax, field, traversal, handles)
    route = network.walk_coordinates(traversal.walk)
    ax.plot(route[:, 0], route[:, 1], color=_ROUTE_COLOR, lw=2.0, zorder=4)
    handles.append(Line2D([], [], color=_ROUTE_COLOR, lw=2.0, label="route"))
    _draw_events(ax, network, traversal, handles)
    _draw_endpoints(ax, network, traversal, handles)
    _set_limits(ax, network, field, route)
    _set_labels(ax, network, traversal, title, handles)
    return fig


def _set_limits(ax: Axes, network: Network, field: ObstacleField, route: np.ndarray) -> None:
    """Fit the axes to the nodes, the route and the disks, with equal aspect."""
    _fit_limits(ax, [network.xy, route], field)


def _set_labels(
    ax: Axes, network: Network, traversal: Traversal, title: str | None, handles: list
) -> None:
    """Set the two-line title, the legend and the axis labels (with the CRS unit)."""
    head = title if title is not None else f"{traversal.policy}: {traversal.status}"
    ax.set_title(f"{head}\n{_stats_line(traversal, network.unit)}", fontsize=10)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    _set_axis_units(ax, network.crs)


# -- real-network maps -----------------------------------------------------------------------------


def _map_extent(
    network: Network,
    runs: Sequence[tuple[ObstacleField, Traversal]],
    window: Window | None,
    snaps: Sequence[Snap] | None,
    *,
    margin: float = 0.08,
) -> tuple[float, float, float, float]:
    """Return ``(xmin, xmax, ymin, ymax)`` around the routes, window, disks and endpoints."""
    pts = []
    for field, trav in runs:
        pts.append(network.walk_coordinates(trav.walk))
        pts.append(network.xy[[int(trav.source), int(trav.target)]])
        if len(field):
            r = field.radius[:, None]
            pts += [field.centers - r, field.centers + r]
    if window is not None:
        xmin, ymin, xmax, ymax = window.geometry.bounds
        pts.append(np.array([[xmin, ymin], [xmax, ymax]], dtype=np.float64))
    for snap in snaps or ():
        pts.append(np.array([snap.point, snap.node_xy], dtype=np.float64))
    allxy = np.concatenate(pts)
    lo, hi = allxy.min(axis=0), allxy.max(axis=0)
    span = hi - lo
    side = max(float(span.max()), 1.0)
    # never thinner than a third of the other side: a straight route still gets context
    span = np.maximum(span, side / 3.0)
    mid = (lo + hi) / 2.0
    half = span / 2.0 + margin * side
    return (mid[0] - half[0], mid[0] + half[0], mid[1] - half[1], mid[1] + half[1])


def _map_size(
    extent: tuple[float, float, float, float], width: float, max_height: float
) -> tuple[float, float]:
    """Return the size in inches of a map of ``extent``: ``width`` wide, at most ``max_height``."""
    ratio = (extent[3] - extent[2]) / max(extent[1] - extent[0], 1e-9)
    height = width * ratio
    if height > max_height:
        height, width = max_height, max_height / ratio
    return (width, height)


def _map_figsize(extent: tuple[float, float, float, float]) -> tuple[float, float]:
    """Return a figure size for one map of ``extent`` (about 7 by 8 inches at most) and legend."""
    w, h = _map_size(extent, 7.0, 8.0)
    return (max(w + 3.6, 7.5), max(h + 1.3, 4.5))


def _draw_map_panel(
    ax: Axes,
    network: Network,
    field: ObstacleField,
    traversal: Traversal,
    window: Window | None,
    extent: tuple[float, float, float, float],
    handles: list,
    *,
    show_edges: bool = True,
) -> None:
    """Draw the context, window, disks, route legs, events and endpoints of one real map."""
    if show_edges and network.n_edges:
        _draw_context(ax, network, handles)
    if window is not None:
        _draw_window(ax, window, handles, color=_WINDOW_COLOR, label="insertion window")
    if len(field):
        _draw_outcome_disks(ax, field, traversal, handles)
    _draw_legs(ax, network, traversal, handles)
    _draw_events(ax, network, traversal, handles)
    _draw_endpoints(ax, network, traversal, handles)
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")


# -- obstacle fields -------------------------------------------------------------------------------


@overload
def plot_obstacles(
    field: ObstacleField,
    window: Window | None = ...,
    *,
    ax: None = ...,
    title: str | None = ...,
    credit: str = ...,
) -> Figure: ...
@overload
def plot_obstacles(
    field: ObstacleField,
    window: Window | None = ...,
    *,
    ax: Axes,
    title: str | None = ...,
    credit: str = ...,
) -> Figure | SubFigure: ...
def plot_obstacles(
    field: ObstacleField,
    window: Window | None = None,
    *,
    ax: Axes | None = None,
    title: str | None = None,
    credit: str = "",
) -> Figure | SubFigure:
    """Draw a sampled obstacle field in its window: a map of the disks, to scale.

    True disks are filled red, false ones are dashed grey outlines, each centre is a small
    dot, and the window is outlined in black. The axes have equal aspect, so every disk is
    drawn with its real radius in the field's units; the axis labels give the CRS unit. A
    field in a CRS is a map like the route maps: a scale bar, a north arrow, the CRS name
    (and ``credit``) and axes in km.

    Parameters
    ----------
    field : ObstacleField
        The obstacles (e.g. from :func:`oopgis.sample_field`).
    window : Window, optional
        Insertion window to outline (and to frame the map).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; default a new figure (no pyplot, no display needed).
    title : str, optional
        First title line (default: ``obstacle field``); a second line always gives the
        counts and the radius.
    credit : str
        Data credit printed beside the CRS name on a map (a field in a CRS).

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding the map (``ax``'s :class:`~matplotlib.figure.SubFigure` when it
        belongs to one).
    """
    from matplotlib.lines import Line2D

    fig, ax = _figure_and_axes(ax, _field_figsize(field, window))
    handles: list = []
    if window is not None:
        _draw_window(ax, window, handles)
    if len(field):
        _draw_marked_disks(ax, field, np.zeros(len(field), dtype=bool), handles)
        ax.scatter(field.centers[:, 0], field.centers[:, 1], s=4, c="black", zorder=4)
        handles.append(Line2D([], [], ls="", marker="o", ms=2, color="black", label="centre"))
    _set_field_limits(ax, field, window)
    ax.ticklabel_format(useOffset=False, style="plain")
    crs = field.crs if field.crs is not None else getattr(window, "crs", None)
    unit = _set_axis_units(ax, crs)
    if crs is not None:  # a map: the route maps' scale bar, north arrow, CRS name, km axes
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
        parts = [] if window is None else [window.geometry.boundary]
        if len(field):
            parts.extend(shapely.buffer(shapely.points(field.centers), field.radius))
        extent = _scalebar_room((x0, x1, y0, y1), shapely.union_all(parts), left_free=False)
        ax.set_ylim(extent[2], extent[3])  # a strip below the data for the bar and the notes
        _decorate_map(ax, crs, extent, credit=credit)
    stats = f"{len(field)} obstacles ({field.n_true} true, {field.n_false} false)"
    if len(field):
        radii = np.unique(field.radius)
        size = f"radius {radii[0]:g}" if len(radii) == 1 else f"radii {radii[0]:g}-{radii[-1]:g}"
        stats += f", {size}{' ' + unit if unit else ''}"
    ax.set_title(f"{title or 'obstacle field'}\n{stats}", fontsize=10)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    return fig


def _field_figsize(field: ObstacleField, window: Window | None) -> tuple[float, float]:
    """Return a figure size fitting the map's aspect: 6.5 inches of map wide, plus the legend."""
    if window is not None:
        xmin, ymin, xmax, ymax = window.geometry.bounds
    elif len(field):
        (xmin, ymin), (xmax, ymax) = field.centers.min(axis=0), field.centers.max(axis=0)
    else:
        return (10.0, 7.0)
    ratio = (ymax - ymin) / max(xmax - xmin, 1e-9)
    return (10.0, float(np.clip(6.5 * ratio + 1.3, 3.5, 9.0)))


def _set_field_limits(ax: Axes, field: ObstacleField, window: Window | None) -> None:
    """Fit the axes to the window and the disks, with equal aspect."""
    pts = []
    if window is not None:
        xmin, ymin, xmax, ymax = window.geometry.bounds
        pts.append(np.array([[xmin, ymin], [xmax, ymax]], dtype=np.float64))
    _fit_limits(ax, pts, field)


def _fit_limits(ax: Axes, pts: list[np.ndarray], field: ObstacleField) -> None:
    """Fit the axes to the points ``pts`` and the disks of ``field``, with equal aspect.

    The margin is 2 % of the larger extent; with neither points nor disks the axes are left.
    """
    if len(field):
        r = field.radius[:, None]
        pts = [*pts, field.centers - r, field.centers + r]
    if not pts:
        return
    allxy = np.concatenate(pts)
    lo, hi = allxy.min(axis=0), allxy.max(axis=0)
    pad = 0.02 * max(float((hi - lo).max()), 1e-9)
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")


def _set_axis_units(ax: Axes, crs: object) -> str:
    """Label the axes with the CRS's unit (``local frame`` without a CRS); return the unit."""
    if crs is None:
        ax.set_xlabel("x (local frame)")
        ax.set_ylabel("y (local frame)")
        return ""
    info = getattr(crs, "axis_info", None)
    unit = str(info[0].unit_name) if info else ""
    ax.set_xlabel(f"x ({unit})" if unit else "x")
    ax.set_ylabel(f"y ({unit})" if unit else "y")
    return unit
