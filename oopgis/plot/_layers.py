"""The layers of the maps: network, window, disks, route legs, disambiguations, endpoints."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from .._styles import LEG_COLORS
from ..network import Network
from ..obstacles import ObstacleField
from ..policies.base import Traversal
from ..window import Window

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..sources.endpoints import Snap

__all__: list[str] = []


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
#: Route legs named in the legend; later ones are counted in one entry (their colours repeat).
_MAX_LEG_ENTRIES = 6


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


def _is_map(network: Network) -> bool:
    """Tell whether the network lives in a real CRS (a map with furniture) or a local frame."""
    return network.crs is not None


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
