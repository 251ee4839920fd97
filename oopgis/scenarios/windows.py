"""Insertion windows on real networks: from files, scaled extents, path corridors, on the lines."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import shapely

from .._crs import crs_label, same_crs
from ..errors import WindowError
from ..incidence import edge_tree
from ..network import Network
from ..sources.endpoints import check_connected
from ..window import LineSupport, Window

__all__ = [
    "check_window",
    "on_network",
    "shortest_path_line",
    "window_around_path",
    "window_from_file",
    "window_homothetic",
]


def window_from_file(
    network: Network,
    path: str | Path,
    *,
    layer: str | int | None = None,
    make_valid: bool = False,
):
    """Build the insertion window from a vector file's polygons (any CRS), in the network's CRS.

    Raises :class:`~oopgis.errors.WindowError` when it does not meet the network, and
    :class:`~oopgis.errors.InputFileError` for an invalid polygon unless ``make_valid``.
    """
    win = Window.from_file(path, layer=layer, to_crs=network.crs, make_valid=make_valid)
    return check_window(network, win)


def window_homothetic(network: Network, factor: float) -> Window:
    """Return the nodes' bounding box scaled by ``factor`` in (0, 1] about its centre."""
    xmin, ymin, xmax, ymax = network.bounds()
    if not (xmax > xmin and ymax > ymin):
        msg = f"network {network.name!r} has a degenerate extent; give the window explicitly"
        raise WindowError(msg)
    return check_window(
        network, Window.homothetic((xmin, ymin, xmax, ymax), factor, crs=network.crs)
    )


def shortest_path_line(network: Network, source: int, target: int) -> shapely.LineString:
    """Return the shortest ``source → target`` path by length as a line (Dijkstra)."""
    check_connected(network, source, target)
    walk = network.shortest_path(source, target)
    return shapely.LineString(network.walk_coordinates(walk))


def window_around_path(
    network: Network, source: int, target: int, distance: float, *, quad_segs: int = 16
) -> Window:
    """Return the shortest path buffered by ``distance`` metres: a corridor window."""
    if not (np.isfinite(distance) and distance > 0):
        msg = f"path buffer distance must be > 0, got {distance!r}"
        raise WindowError(msg)
    line = shortest_path_line(network, source, target)
    return check_window(
        network, Window(line.buffer(float(distance), quad_segs=quad_segs), crs=network.crs)
    )


def check_window(network: Network, window: Window) -> Window:
    """Return ``window`` after checking its CRS is the network's and that it meets an edge.

    Raises
    ------
    oopgis.errors.WindowError
        In another CRS, or not meeting the network.
    """
    wc, nc = window.crs, network.crs
    if not same_crs(wc, nc):
        msg = (
            f"window CRS ({crs_label(wc)}) differs from the network's ({crs_label(nc)}); "
            "reproject it first"
        )
        raise WindowError(msg)
    hits = edge_tree(network).query(window.geometry, predicate="intersects")
    if not len(hits):
        b = tuple(round(v, 1) for v in window.bounds)
        msg = f"the window (bounds {b}) does not meet network {network.name!r}"
        raise WindowError(msg)
    return window


def on_network(network: Network, window: Window) -> LineSupport:
    """Return the network's lines inside ``window``: obstacle centres "on the network"."""
    return LineSupport.from_network(network, window)
