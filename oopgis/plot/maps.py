"""Maps (matplotlib): routes with their network, window, obstacles and disambiguations; fields."""

from __future__ import annotations

import functools
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, overload

import numpy as np
import shapely

from .._files import atomic_path, check_writable
from .._optional import require
from .._styles import LEG_COLORS
from ..errors import InputFileError, InvalidParameterError, OutputError
from ..network import OSM_ATTRIBUTION, Network
from ..obstacles import ObstacleField
from ..policies.base import Traversal
from ..window import Window

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure, SubFigure

    from ..sources.endpoints import Snap

__all__ = [
    "FIGURE_SUFFIXES",
    "GIDS",
    "plot_compare",
    "plot_obstacles",
    "plot_reps",
    "plot_traversal",
    "save_figure",
    "save_png",
]

#: File suffixes :func:`save_figure` writes (the format follows the suffix).
FIGURE_SUFFIXES = (".png", ".svg", ".pdf")

#: ``gid`` of the map furniture on real-network maps, to find it in a figure's artists.
GIDS = {
    "scalebar": "oopgis-scalebar",
    "north_arrow": "oopgis-north-arrow",
    "crs": "oopgis-crs",
    "credit": "oopgis-credit",
}

_EDGE_COLOR = "#c8c8c8"
_STREET_COLOR = "#b4b4b4"
_WATER_COLOR = "#dcebf7"
_ROUTE_COLOR = "#1f5fd1"
_TRUE_COLOR = "#d62728"
_FALSE_COLOR = "#7f7f7f"
_FALSE_EVENT_COLOR = "#2ca02c"
_WINDOW_COLOR = "#333333"
#: The endpoints, as in QGIS (oopgis/styles/endpoints.qml) and on the HTML maps: the source a
#: green triangle, the target a purple star.
_SOURCE_COLOR, _TARGET_COLOR = "#2ca02c", "#6a3d9a"
#: Leg colours in walking order (they repeat after the last).
_MAX_LEG_ENTRIES = 6


# -- shared pieces ---------------------------------------------------------------------------------


def _edge_segments(network: Network) -> Sequence[np.ndarray]:
    """Return the edge polylines for a LineCollection (``(2, 2)`` arrays for straight edges)."""
    if network.geometry is None:
        ends = [network.xy[network.edges[:, 0]], network.xy[network.edges[:, 1]]]
        return list(np.stack(ends, axis=1))
    coords, index = shapely.get_coordinates(network.geometry, return_index=True)
    cuts = np.flatnonzero(np.diff(index)) + 1
    return np.split(coords, cuts)


def _disk_collection(field: ObstacleField, mask: np.ndarray, **style):
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    circles = [
        Circle((float(x), float(y)), float(r))
        for (x, y), r in zip(field.centers[mask], field.radius[mask], strict=True)
    ]
    return PatchCollection(circles, match_original=False, **style)


def _figure_and_axes(
    ax: Axes | None, figsize: tuple[float, float]
) -> tuple[Figure | SubFigure, Axes]:
    """Return ``ax``'s figure and ``ax``, or a new off-screen figure of ``figsize`` and its axes."""
    if ax is not None:
        return ax.figure, ax
    fig = _new_figure(figsize)
    return fig, fig.add_subplot()


def _new_figure(figsize: tuple[float, float]) -> Figure:
    """Return a new off-screen figure (Agg canvas, constrained layout; no pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _settle_layout(fig: Any) -> None:
    """Run the constrained layout once ahead of drawing.

    Equal-aspect map axes move when the layout runs; a layout that starts from where the
    previous one left them reserves the right margins on the first draw, so no axis label is
    cut off at the edge of the saved figure.
    """
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.execute(fig)


def _is_map(network: Network) -> bool:
    """Tell whether the network lives in a real CRS (a map with furniture) or a local frame."""
    return network.crs is not None


def _stats_line(traversal: Traversal, unit: str = "") -> str:
    """Return ``C = …, L = …, disambiguation cost = …, N_dis = …`` for titles."""
    u = f" {unit}" if unit else ""
    return (
        f"C = {traversal.cost:.2f}{u}, L = {traversal.length:.2f}{u}, "
        f"disambiguation cost = {traversal.disambiguation_cost:.2f}{u}, "
        f"N_dis = {traversal.n_disambiguations}"
    )


# -- route maps ------------------------------------------------------------------------------------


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
    artists carry the ``gid`` values of :data:`GIDS`), and the axes read in kilometres.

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


#: Legend order of the real-network maps, by label prefix.
_LEGEND_RANKS = (
    "streets",
    "passable cells",
    "insertion window",
    "true obstacle",
    "false obstacle",
    "disambiguated: true",
    "disambiguated: false",
    "route (first leg)",
    "route after replan",
    "replans",
    "sensed: true",
    "sensed: false",
    "source",
    "target",
    "given point",
)


def _legend_order(handles: list) -> list:
    """Sort legend handles in the map's reading order (context, obstacles, route, points)."""

    def rank(handle: Any) -> int:
        label = handle.get_label()
        return next((i for i, p in enumerate(_LEGEND_RANKS) if label.startswith(p)), 99)

    return sorted(handles, key=rank)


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


def _draw_edges(ax: Axes, network: Network, handles: list) -> None:
    """Draw the network edges as one LineCollection."""
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    lw = 0.5 if network.n_edges < 20_000 else 0.3
    ax.add_collection(
        LineCollection(_edge_segments(network), colors=_EDGE_COLOR, linewidths=lw, zorder=1)
    )
    handles.append(Line2D([], [], color=_EDGE_COLOR, lw=1.0, label="network"))


def _draw_window(
    ax: Axes, window: Window, handles: list, *, color: str = "black", label: str = "window"
) -> None:
    """Outline every ring of the window (its holes say so in the legend)."""
    from matplotlib.lines import Line2D

    geoms = getattr(window.geometry, "geoms", [window.geometry])
    holes = False
    for poly in geoms:
        holes = holes or bool(poly.interiors)
        for ring in (poly.exterior, *poly.interiors):
            xy = np.asarray(ring.coords)
            ax.plot(xy[:, 0], xy[:, 1], color=color, lw=1.0, zorder=2)
    text = f"{label} (holes: no obstacle centres)" if holes and label != "window" else label
    handles.append(Line2D([], [], color=color, lw=1.0, label=text))


def _draw_disks(ax: Axes, field: ObstacleField, traversal: Traversal, handles: list) -> None:
    """Draw the disks: true ones filled, false ones dashed, disambiguated ones thick."""
    dis = np.zeros(len(field), dtype=bool)
    dis[np.asarray(traversal.event_obstacle, dtype=np.int64)] = True
    _draw_marked_disks(ax, field, dis, handles)


def _draw_marked_disks(ax: Axes, field: ObstacleField, dis: np.ndarray, handles: list) -> None:
    """Draw the disks to scale: true filled red, false dashed grey, those in ``dis`` thick."""
    from matplotlib.colors import to_rgba
    from matplotlib.patches import Patch

    truth = field.truth.astype(bool)
    for is_true in (True, False):
        for emph in (False, True):
            mask = (truth == is_true) & (dis == emph)
            if not mask.any():
                continue
            lw = 2.2 if emph else 0.9
            if is_true:
                style = dict(facecolor=to_rgba(_TRUE_COLOR, 0.35), edgecolor="#8b0000")
            else:
                style = dict(facecolor="none", edgecolor=_FALSE_COLOR, linestyle="--")
            ax.add_collection(_disk_collection(field, mask, linewidths=lw, zorder=3, **style))
    if truth.any():
        handles.append(
            Patch(facecolor=to_rgba(_TRUE_COLOR, 0.35), edgecolor="#8b0000", label="true obstacle")
        )
    if (~truth).any():
        handles.append(
            Patch(facecolor="none", edgecolor=_FALSE_COLOR, linestyle="--", label="false obstacle")
        )
    if dis.any():
        handles.append(
            Patch(facecolor="none", edgecolor="black", lw=2.2, label="disambiguated (thick)")
        )


def _draw_events(ax: Axes, network: Network, traversal: Traversal, handles: list) -> None:
    """Mark each disambiguation where it happened: a red cross if true, a green circle if not."""
    from matplotlib.lines import Line2D

    ev_xy = network.xy[np.asarray(traversal.event_vertex, dtype=np.int64)]
    ev_true = np.asarray(traversal.event_true, dtype=bool)
    if ev_true.any():
        x, y = ev_xy[ev_true].T
        ax.scatter(x, y, marker="x", s=70, c=_TRUE_COLOR, linewidths=2.0, zorder=6)
        handles.append(
            Line2D([], [], ls="", marker="x", ms=8, mew=2, color=_TRUE_COLOR, label="sensed: true")
        )
    if (~ev_true).any():
        x, y = ev_xy[~ev_true].T
        ax.scatter(
            x,
            y,
            marker="o",
            s=55,
            facecolors="none",
            edgecolors=_FALSE_EVENT_COLOR,
            linewidths=2.0,
            zorder=6,
        )
        handles.append(
            Line2D(
                [],
                [],
                ls="",
                marker="o",
                ms=8,
                mfc="none",
                mew=2,
                color=_FALSE_EVENT_COLOR,
                label="sensed: false",
            )
        )


def _draw_endpoints(ax: Axes, network: Network, traversal: Traversal, handles: list) -> None:
    """Mark the source (green triangle) and the target (purple star), as QGIS and HTML do."""
    from matplotlib.lines import Line2D

    s_xy, t_xy = network.xy[int(traversal.source)], network.xy[int(traversal.target)]
    for (x, y), marker, size, colour, label in (
        (s_xy, "^", 120, _SOURCE_COLOR, "source"),
        (t_xy, "*", 240, _TARGET_COLOR, "target"),
    ):
        ax.scatter([x], [y], marker=marker, s=size, c=colour, edgecolors="black",
                   linewidths=0.9, zorder=7)  # fmt: skip
        ms = 9 if marker == "^" else 13
        handles.append(Line2D([], [], ls="", marker=marker, ms=ms, color=colour, mec="black",
                              mew=0.9, label=label))  # fmt: skip


def _set_limits(ax: Axes, network: Network, field: ObstacleField, route: np.ndarray) -> None:
    """Fit the axes to the nodes, the route and the disks, with equal aspect."""
    pts = [network.xy, route]
    if len(field):
        r = field.radius[:, None]
        pts += [field.centers - r, field.centers + r]
    allxy = np.concatenate(pts)
    lo, hi = allxy.min(axis=0), allxy.max(axis=0)
    pad = 0.02 * max(float((hi - lo).max()), 1e-9)
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")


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


def _draw_context(ax: Axes, network: Network, handles: list) -> None:
    """Draw streets (grey lines) or a raster's passable cells (a pale blue fill) as context."""
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    cells = _cell_area(network)
    if cells is not None:  # a raster's cells (pale blue), or a lattice's square (pale grey)
        face, edge = (_WATER_COLOR, "#9cc3e0") if _is_map(network) else ("#f0f0f0", "#cccccc")
        ax.add_patch(_polygon_patch(cells, facecolor=face, edgecolor=edge, linewidth=0.5,
                                    zorder=1))  # fmt: skip
        handles.append(Patch(facecolor=face, edgecolor=edge, label="passable cells"))
        return
    lw = 0.6 if network.n_edges < 20_000 else 0.4
    ax.add_collection(
        LineCollection(
            _edge_segments(network),
            colors=_STREET_COLOR,
            linewidths=lw,
            zorder=1,
            rasterized=network.n_edges > 5_000,  # small vector files, even for large networks
        )
    )
    handles.append(Line2D([], [], color=_STREET_COLOR, lw=1.5, label="streets"))


def _cell_area(network: Network) -> Any:
    """Return the union of a cell graph's cells (a raster's network), or None for streets.

    A network without edge geometries whose edges mostly run along two perpendicular axes
    (rows and columns of cells, plus diagonals) is a cell graph: each node is drawn as a
    cell of the median row and column spacing.
    """
    if network.geometry is not None or network.n_edges == 0:
        return None
    d = np.abs(network.xy[network.edges[:, 1]] - network.xy[network.edges[:, 0]])
    rows = d[:, 1] < 0.1 * d[:, 0]
    cols = d[:, 0] < 0.1 * d[:, 1]
    if rows.mean() < 0.15 or cols.mean() < 0.15:
        return None
    # a little over the median spacing: projected cells vary in size across a raster
    w, h = 1.12 * np.median(d[rows, 0]), 1.12 * np.median(d[cols, 1])
    x, y = network.xy[:, 0], network.xy[:, 1]
    return shapely.union_all(shapely.box(x - w / 2, y - h / 2, x + w / 2, y + h / 2))


def _polygon_patch(geom: Any, **style: Any) -> Any:
    """Return a PathPatch of a (multi)polygon, holes included."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath

    paths = []
    for poly in getattr(geom, "geoms", [geom]):
        for ring in (poly.exterior, *poly.interiors):
            xy = np.asarray(ring.coords)
            codes = np.full(len(xy), MplPath.LINETO, dtype=MplPath.code_type)
            codes[0], codes[-1] = MplPath.MOVETO, MplPath.CLOSEPOLY
            paths.append(MplPath(xy, codes))
    return PathPatch(MplPath.make_compound_path(*paths), **style)


def _draw_outcome_disks(
    ax: Axes, field: ObstacleField, traversal: Traversal, handles: list
) -> None:
    """Draw the disks to scale; outline disambiguated ones in the colour of their outcome."""
    from matplotlib.colors import to_rgba
    from matplotlib.patches import Patch

    truth = field.truth.astype(bool)
    dis = np.zeros(len(field), dtype=bool)
    dis[np.asarray(traversal.event_obstacle, dtype=np.int64)] = True
    true_style: dict[str, Any] = dict(facecolor=to_rgba(_TRUE_COLOR, 0.30), edgecolor="#8b0000")
    false_style: dict[str, Any] = dict(
        facecolor=to_rgba(_FALSE_COLOR, 0.06), edgecolor="#555555", linestyle="--"
    )
    for mask, style in ((truth & ~dis, true_style), (~truth & ~dis, false_style)):
        if mask.any():
            ax.add_collection(_disk_collection(field, mask, linewidths=1.0, zorder=3, **style))
    if truth.any():
        handles.append(Patch(**true_style, label="true obstacle (to scale)"))
    if (~truth).any():
        handles.append(Patch(**false_style, label="false obstacle (to scale)"))
    for mask, style, label in (
        (truth & dis, {**true_style, "edgecolor": _TRUE_COLOR}, "disambiguated: true"),
        (~truth & dis, {**false_style, "edgecolor": _FALSE_EVENT_COLOR}, "disambiguated: false"),
    ):
        if mask.any():
            ax.add_collection(_disk_collection(field, mask, linewidths=2.4, zorder=3.5, **style))
            handles.append(Patch(**style, lw=2.4, label=label))


def _leg_slices(traversal: Traversal) -> list[tuple[int, np.ndarray]]:
    """Return ``(i, vertices)`` of each leg ``i`` that moves (leg ``i`` begins after replan ``i``).

    Leg ``i`` ends where leg ``i + 1`` starts; a leg that does not move (two replans at one
    vertex) is left out. A walk that never moves is one leg of one vertex.
    """
    walk = np.asarray(traversal.walk, dtype=np.int64)
    starts = [int(s) for s in np.asarray(traversal.leg_starts, dtype=np.int64)] or [0]
    bounds = [*starts, len(walk) - 1]
    legs = [
        (i, walk[a : b + 1]) for i, (a, b) in enumerate(zip(bounds[:-1], bounds[1:], strict=True))
    ]
    return [(i, leg) for i, leg in legs if len(leg) >= 2] or [(0, walk)]


def _draw_legs(ax: Axes, network: Network, traversal: Traversal, handles: list) -> None:
    """Draw the walk on top of everything: a white casing, then one colour per leg."""
    from matplotlib import patheffects
    from matplotlib.lines import Line2D

    casing = [patheffects.Stroke(linewidth=5.5, foreground="white"), patheffects.Normal()]
    legs = _leg_slices(traversal)
    for k, (i, leg) in enumerate(legs):
        xy = network.walk_coordinates(leg)
        color = LEG_COLORS[k % len(LEG_COLORS)]
        ax.plot(xy[:, 0], xy[:, 1], color=color, lw=2.8, zorder=5, path_effects=casing,
                solid_capstyle="round", solid_joinstyle="round")  # fmt: skip
        if k < _MAX_LEG_ENTRIES:
            label = "route (first leg)" if i == 0 else f"route after replan {i}"
            handles.append(Line2D([], [], color=color, lw=2.8, label=label))
    if len(legs) > _MAX_LEG_ENTRIES:
        extra = f"{len(legs) - _MAX_LEG_ENTRIES} later legs: colours repeat"
        handles.append(Line2D([], [], color="none", label=extra))


def _draw_snaps(ax: Axes, snaps: Sequence[Snap], handles: list) -> None:
    """Join each given endpoint to its snapped node with a dotted line."""
    from matplotlib.lines import Line2D

    moved = [s for s in snaps if not s.default and s.distance > 0]
    if not moved:
        return
    for s in moved:
        (px, py), (nx, ny) = s.point, s.node_xy
        ax.plot([px, nx], [py, ny], color="black", lw=1.2, ls=":", zorder=6.5)
        ax.scatter([px], [py], marker="o", s=30, facecolors="white", edgecolors="black",
                   linewidths=1.0, zorder=6.6)  # fmt: skip
    dist = ", ".join(f"{s.distance:.0f} m" for s in moved)
    handles.append(
        Line2D(
            [],
            [],
            color="black",
            lw=1.2,
            ls=":",
            marker="o",
            mfc="white",
            ms=5,
            label=f"given point, snapped ({dist})",
        )  # fmt: skip
    )


def _credit(network: Network, credit: str | None) -> str:
    """Return the data credit: ``credit``, the network's attribution, or its sample's licence."""
    if credit is not None:
        return credit
    if network.attribution:
        return network.attribution
    from .. import datasets

    for name, description in datasets.samples().items():
        try:
            path = datasets.sample(name)
        except InputFileError:  # a sample missing from the installed data
            continue
        if path.name == network.name:  # e.g. a line layer read from a shipped extract
            return OSM_ATTRIBUTION if "OpenStreetMap" in description else f"Data: {description}"
    return ""


def _decorate_map(
    ax: Axes,
    crs: Any,
    extent: tuple[float, float, float, float],
    *,
    credit: str = "",
    north: bool = True,
    notes: bool = True,
    avoid: Any = None,
) -> None:
    """Add the scale bar, the north arrow, the CRS name and credit, and km axis ticks.

    The scale bar goes to the lower corner (right, else left) where it covers nothing of
    ``avoid`` (a shapely geometry of the data: routes, disks, window outline); when both
    would, the map's extent needs the strip of :func:`_scalebar_room` below the data.
    """
    where = _scalebar_place(extent, avoid, left_free=not notes)
    bar = _scalebar_class()(1.0, "m", location=where, length_fraction=0.25, box_alpha=0.85,
                   font_properties={"size": 8}, border_pad=0.6)  # fmt: skip
    bar.set_gid(GIDS["scalebar"])
    ax.add_artist(bar)
    if north:
        _north_arrow(ax, crs, extent)
    if notes:
        _map_notes(ax, crs, credit)
    _km_ticks(ax)


#: Share of a map's width and height the scale bar's box takes in a lower corner.
_SCALEBAR_BOX = (0.34, 0.13)


def _scalebar_corners(
    extent: tuple[float, float, float, float], *, left_free: bool
) -> list[tuple[str, Any]]:
    """Return the lower corners the scale bar may take, with the box it covers there."""
    x0, x1, y0, y1 = extent
    w, h = (x1 - x0) * _SCALEBAR_BOX[0], (y1 - y0) * _SCALEBAR_BOX[1]
    corners = [("lower right", shapely.box(x1 - w, y0, x1, y0 + h))]
    if left_free:  # the lower left holds the CRS name and the credit on a route map
        corners.append(("lower left", shapely.box(x0, y0, x0 + w, y0 + h)))
    return corners


def _scalebar_place(
    extent: tuple[float, float, float, float], avoid: Any, *, left_free: bool
) -> str:
    """Return the lower corner (matplotlib-scalebar's ``location``) clear of ``avoid``."""
    if avoid is None or shapely.is_empty(avoid):
        return "lower right"
    for where, box in _scalebar_corners(extent, left_free=left_free):
        if not shapely.intersects(box, avoid):
            return where
    return "lower right"


def _scalebar_room(
    extent: tuple[float, float, float, float], avoid: Any, *, left_free: bool
) -> tuple[float, float, float, float]:
    """Return ``extent``, grown downwards by a strip for the scale bar when no corner is clear.

    The strip holds the bar below the data (the context still drawn there), so it never
    sits on a route, a disk or the window outline.
    """
    if avoid is None or shapely.is_empty(avoid):
        return extent
    corners = _scalebar_corners(extent, left_free=left_free)
    if any(not shapely.intersects(box, avoid) for _, box in corners):
        return extent
    x0, x1, y0, y1 = extent
    grow = 1.1 * _SCALEBAR_BOX[1] / (1.0 - _SCALEBAR_BOX[1])
    return (x0, x1, y0 - grow * (y1 - y0), y1)


def _panel_data(
    network: Network, field: ObstacleField, traversal: Traversal, window: Window | None
) -> Any:
    """Return the data of one map panel as one geometry: the route, the disks, the window."""
    parts = [
        shapely.linestrings(network.walk_coordinates(traversal.walk))
        if len(traversal.walk) > 1
        else shapely.points(network.xy[int(traversal.source)])
    ]
    if len(field):
        parts.extend(shapely.buffer(shapely.points(field.centers), field.radius))
    if window is not None:
        parts.append(window.geometry.boundary)
    return shapely.union_all(parts)


def _north_arrow(ax: Axes, crs: Any, extent: tuple[float, float, float, float]) -> None:
    """Draw a north arrow (one artist: an "N" and its arrow) pointing to true north."""
    dx, dy = _north_direction(crs, (extent[0] + extent[1]) / 2, (extent[2] + extent[3]) / 2)
    length = 30.0  # points
    arrow = ax.annotate(
        "N",
        xy=(0.955, 0.93),
        xycoords="axes fraction",
        xytext=(-dx * length, -dy * length),
        textcoords="offset points",
        ha="center",
        va="top",
        fontsize=10,
        fontweight="bold",
        arrowprops=dict(
            arrowstyle="-|>,head_length=0.8,head_width=0.4",
            color="black",
            lw=1.6,
            shrinkA=1,
            shrinkB=0,
        ),  # fmt: skip
        zorder=9,
    )
    arrow.set_gid(GIDS["north_arrow"])


@functools.cache
def _scalebar_class() -> type:
    """Return matplotlib-scalebar's ScaleBar, drawn inside a group carrying its gid (SVG id)."""
    require("matplotlib_scalebar", extra="plot", feature="the scale bar of a map (--png)")
    from matplotlib_scalebar.scalebar import ScaleBar

    class _ScaleBar(ScaleBar):
        """A ScaleBar whose gid reaches vector files (the SVG group's id)."""

        def draw(self, renderer: Any, *args: Any, **kwargs: Any) -> None:
            renderer.open_group("scalebar", gid=self.get_gid())
            super().draw(renderer, *args, **kwargs)
            renderer.close_group("scalebar")

    return _ScaleBar


def _north_direction(crs: Any, x: float, y: float) -> tuple[float, float]:
    """Return the unit vector of true north at ``(x, y)`` in ``crs`` (grid north if unknown)."""
    import pyproj

    try:
        if crs.is_geographic:
            return (0.0, 1.0)
        to_geo = pyproj.Transformer.from_crs(crs, crs.geodetic_crs, always_xy=True)
        from_geo = pyproj.Transformer.from_crs(crs.geodetic_crs, crs, always_xy=True)
        lon, lat = to_geo.transform(x, y)
        nx, ny = from_geo.transform(lon, min(lat + 0.01, 89.99))
    except (pyproj.exceptions.ProjError, AttributeError):  # pragma: no cover
        return (0.0, 1.0)
    v = np.array([nx - x, ny - y], dtype=np.float64)
    norm = float(np.hypot(*v))
    if not np.isfinite(norm) or norm == 0:  # pragma: no cover
        return (0.0, 1.0)
    return (float(v[0] / norm), float(v[1] / norm))


def _map_notes(ax: Axes, crs: Any, credit: str) -> None:
    """Write the CRS name and the data credit in the lower left corner of the map."""
    import textwrap

    box = dict(boxstyle="round,pad=0.25", facecolor="white", edgecolor="none", alpha=0.85)
    name = crs.name if crs is not None else "local frame"
    anchor: Any = ax.transAxes
    where = (0.012, 0.015)
    if credit:
        text = ax.text(*where, textwrap.fill(credit, 48), transform=ax.transAxes, fontsize=7,
                       ha="left", va="bottom", bbox=box, zorder=9)  # fmt: skip
        text.set_gid(GIDS["credit"])
        anchor, where = text, (0.0, 1.0)
    crs_text = ax.annotate(f"CRS: {name}", xy=where, xycoords=anchor, xytext=(0, 4),
                           textcoords="offset points", fontsize=7, ha="left", va="bottom",
                           bbox=box, zorder=9)  # fmt: skip
    crs_text.set_gid(GIDS["crs"])


@functools.cache
def _km_formatter_class() -> type:
    """Return a tick formatter writing metres as km, with as many decimals as the step needs."""
    from matplotlib.ticker import Formatter

    class _KmFormatter(Formatter):
        """Metres as kilometres: ``781500`` → ``781.5``; no offset, no scientific notation."""

        ticks: np.ndarray = np.zeros(0)

        def set_locs(self, locs: Any) -> None:
            self.ticks = np.sort(np.asarray(locs, dtype=np.float64))

        def __call__(self, x: float, pos: int | None = None) -> str:
            steps = np.diff(self.ticks)
            step = float(steps.min()) / 1000.0 if len(steps) and steps.min() > 0 else 1.0
            decimals = next(
                (d for d in range(7) if abs(step * 10**d - round(step * 10**d)) < 1e-6), 6
            )
            return f"{x / 1000.0:.{decimals}f}"

    return _KmFormatter


def _crs_name(network: Network) -> str:
    """Return the network CRS's name (``local frame`` without one)."""
    return network.crs.name if network.crs is not None else "local frame"


def _km_ticks(ax: Axes) -> None:
    """Label the axes in kilometres of easting and northing (the data stay in metres)."""
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
        axis.set_major_formatter(_km_formatter_class()())
    ax.set_xlabel("easting (km)", fontsize=9)
    ax.set_ylabel("northing (km)", fontsize=9)
    ax.tick_params(labelsize=8)


# -- side-by-side placements -----------------------------------------------------------------------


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
    Every panel is drawn like a real-network :func:`plot_traversal` map (context, window,
    disks to scale, the route's legs, disambiguations, endpoints) over the union of all the
    panels' extents, so the panels share their extent and scale. Each panel has a scale bar;
    the first also has the north arrow; under the panels, one legend lists what any panel
    draws, beside the CRS name and the data credit (all with the ``gid`` values of
    :data:`GIDS`). On a network without a CRS (the lattice) there is no map furniture and the axes
    read in the local frame.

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


# -- what-if distributions -------------------------------------------------------------------------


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
    if len(field):
        r = field.radius[:, None]
        pts += [field.centers - r, field.centers + r]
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


# -- files -----------------------------------------------------------------------------------------


def save_figure(fig: Figure, path: str | os.PathLike, *, dpi: int = 150) -> Path:
    """Save a figure as PNG, SVG or PDF by the file's suffix, atomically.

    The figure is written to a temporary file in the same directory, then renamed; a failure
    leaves any existing file as it was and no partial file.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (e.g. from :func:`plot_traversal`).
    path : str or os.PathLike
        Output file ending in ``.png``, ``.svg`` or ``.pdf`` (:data:`FIGURE_SUFFIXES`); an
        existing file is replaced.
    dpi : int
        Resolution in dots per inch (of the whole PNG; of the rasterized network context in
        SVG and PDF).

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        When ``path`` has another suffix, its directory is missing or not writable, or saving
        fails; no partial file is left.
    oopgis.errors.InvalidParameterError
        When ``dpi`` is not a positive number.
    """
    return _save(fig, path, FIGURE_SUFFIXES, dpi)


def save_png(fig: Figure, path: str | os.PathLike, *, dpi: int = 150) -> Path:
    """Save a figure as PNG, atomically (temporary file in the same directory, then rename).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (e.g. from :func:`plot_traversal`).
    path : str or os.PathLike
        Output ``.png`` file; an existing file is replaced (:func:`save_figure` also writes
        SVG and PDF).
    dpi : int
        Resolution in dots per inch.

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        When ``path`` does not end in ``.png``, its directory is missing or not writable, or
        saving fails; no partial file is left.
    oopgis.errors.InvalidParameterError
        When ``dpi`` is not a positive number.
    """
    return _save(fig, path, (".png",), dpi)


def _save(fig: Figure, path: str | os.PathLike, suffixes: Sequence[str], dpi: float) -> Path:
    """Check ``dpi`` and ``path``, then write ``fig`` in the suffix's format atomically."""
    if isinstance(dpi, bool) or not (
        isinstance(dpi, (int, float)) and np.isfinite(dpi) and dpi > 0
    ):
        msg = f"dpi must be a positive number, got {dpi!r}"
        raise InvalidParameterError(msg)
    dest = check_writable(path, suffixes=suffixes)
    fmt = dest.suffix.lower().lstrip(".")
    with atomic_path(dest) as tmp:
        try:
            with open(tmp, "wb") as fh:
                fig.savefig(fh, format=fmt, dpi=dpi)
        except OSError as exc:
            msg = f"cannot write {fmt.upper()} {str(dest)!r}: {exc}"
            raise OutputError(msg) from exc
    return dest
