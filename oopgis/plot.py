"""Maps (matplotlib): routes with their network, window, obstacles and disambiguations; fields."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, overload

import numpy as np
import shapely

from ._files import atomic_path, check_writable
from .errors import InvalidParameterError, OutputError
from .network import Network
from .obstacles import ObstacleField
from .policies.base import Traversal
from .window import Window

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure, SubFigure

__all__ = [
    "plot_obstacles",
    "plot_traversal",
    "save_png",
]


_EDGE_COLOR = "#c8c8c8"
_ROUTE_COLOR = "#1f5fd1"
_TRUE_COLOR = "#d62728"
_FALSE_COLOR = "#7f7f7f"
_FALSE_EVENT_COLOR = "#2ca02c"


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
) -> Figure | SubFigure:
    """Draw a traversal on its network: a route map.

    Network edges are light grey, the window is outlined in black, true disks are filled red,
    false disks are dashed grey outlines, and disambiguated disks get a thicker edge. The route
    is blue; each disambiguation is marked where it happened (red cross: the obstacle was true,
    green circle: false); the source is a black triangle and the target a black star.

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

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding the map (``ax``'s :class:`~matplotlib.figure.SubFigure` when it
        belongs to one).
    """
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


def _figure_and_axes(
    ax: Axes | None, figsize: tuple[float, float]
) -> tuple[Figure | SubFigure, Axes]:
    """Return ``ax``'s figure and ``ax``, or a new off-screen figure of ``figsize`` and its axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot()


def _draw_edges(ax: Axes, network: Network, handles: list) -> None:
    """Draw the network edges as one LineCollection."""
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    lw = 0.5 if network.n_edges < 20_000 else 0.3
    ax.add_collection(
        LineCollection(_edge_segments(network), colors=_EDGE_COLOR, linewidths=lw, zorder=1)
    )
    handles.append(Line2D([], [], color=_EDGE_COLOR, lw=1.0, label="network"))


def _draw_window(ax: Axes, window: Window, handles: list) -> None:
    """Outline every ring of the window."""
    from matplotlib.lines import Line2D

    geoms = getattr(window.geometry, "geoms", [window.geometry])
    for poly in geoms:
        for ring in (poly.exterior, *poly.interiors):
            xy = np.asarray(ring.coords)
            ax.plot(xy[:, 0], xy[:, 1], color="black", lw=1.0, zorder=2)
    handles.append(Line2D([], [], color="black", lw=1.0, label="window"))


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
    handles.append(
        Patch(facecolor=to_rgba(_TRUE_COLOR, 0.35), edgecolor="#8b0000", label="true obstacle")
    )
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
    """Mark the source (black triangle) and the target (black star)."""
    from matplotlib.lines import Line2D

    s_xy, t_xy = network.xy[int(traversal.source)], network.xy[int(traversal.target)]
    ax.scatter([s_xy[0]], [s_xy[1]], marker="^", s=110, c="black", zorder=7)
    ax.scatter([t_xy[0]], [t_xy[1]], marker="*", s=180, c="black", zorder=7)
    handles.append(Line2D([], [], ls="", marker="^", ms=9, color="black", label="source"))
    handles.append(Line2D([], [], ls="", marker="*", ms=12, color="black", label="target"))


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
    stats = (
        f"C = {traversal.cost:.2f}, L = {traversal.length:.2f}, "
        f"disambiguation cost = {traversal.disambiguation_cost:.2f}, "
        f"N_dis = {traversal.n_disambiguations}"
    )
    ax.set_title(f"{head}\n{stats}", fontsize=10)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    _set_axis_units(ax, network.crs)


@overload
def plot_obstacles(
    field: ObstacleField,
    window: Window | None = ...,
    *,
    ax: None = ...,
    title: str | None = ...,
) -> Figure: ...
@overload
def plot_obstacles(
    field: ObstacleField,
    window: Window | None = ...,
    *,
    ax: Axes,
    title: str | None = ...,
) -> Figure | SubFigure: ...
def plot_obstacles(
    field: ObstacleField,
    window: Window | None = None,
    *,
    ax: Axes | None = None,
    title: str | None = None,
) -> Figure | SubFigure:
    """Draw a sampled obstacle field in its window: a map of the disks, to scale.

    True disks are filled red, false ones are dashed grey outlines, each centre is a small
    dot, and the window is outlined in black. The axes have equal aspect, so every disk is
    drawn with its real radius in the field's units; the axis labels give the CRS unit.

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


def save_png(fig: Figure, path: str | os.PathLike, *, dpi: int = 150) -> Path:
    """Save a figure as PNG, atomically (temporary file in the same directory, then rename).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (e.g. from :func:`plot_traversal`).
    path : str or os.PathLike
        Output ``.png`` file; an existing file is replaced.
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
    if isinstance(dpi, bool) or not (
        isinstance(dpi, (int, float)) and np.isfinite(dpi) and dpi > 0
    ):
        msg = f"dpi must be a positive number, got {dpi!r}"
        raise InvalidParameterError(msg)
    dest = check_writable(path, suffixes=(".png",))
    with atomic_path(dest) as tmp:
        try:
            with open(tmp, "wb") as fh:
                fig.savefig(fh, format="png", dpi=dpi)
        except OSError as exc:
            msg = f"cannot write PNG {str(dest)!r}: {exc}"
            raise OutputError(msg) from exc
    return dest
