"""Endpoints and insertion windows on real networks: snapping, connectivity, window builders."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyproj
import shapely

from ..errors import InvalidParameterError, NetworkError, WindowError
from ..network import Network, _as_crs
from ..window import LineSupport, Window

_LONLAT = pyproj.CRS.from_epsg(4326)


@dataclass(frozen=True)
class Snap:
    """A point snapped to its nearest network node.

    Attributes
    ----------
    node : int
        Node index.
    distance : float
        Distance from the point to the node, in the network's units (metres).
    point : tuple of float
        The point in the network's CRS.
    node_xy : tuple of float
        The node's coordinates.
    """

    node: int
    distance: float
    point: tuple[float, float]
    node_xy: tuple[float, float]


def parse_point(text: str, *, name: str = "point") -> tuple[float, float]:
    """``"a,b"`` as two finite floats (the CLI's ``--from``/``--to``)."""
    try:
        a, b = (float(v) for v in str(text).split(","))
    except ValueError:
        msg = f"{name} must be two numbers 'A,B' (lon,lat or x,y), got {text!r}"
        raise InvalidParameterError(msg) from None
    if not np.isfinite([a, b]).all():
        msg = f"{name} must be finite, got {text!r}"
        raise InvalidParameterError(msg)
    return a, b


def snap_point(
    network: Network,
    point: tuple[float, float] | str,
    *,
    crs: Any = "auto",
    max_distance: float | None = None,
    largest_only: bool = False,
    name: str = "point",
) -> Snap:
    """Snap a point to the nearest node of ``network``.

    Parameters
    ----------
    network : Network
        The network.
    point : tuple of float or str
        ``(lon, lat)`` in degrees or ``(x, y)`` in the network's CRS (or ``"a,b"``).
    crs : pyproj.CRS-like or "auto"
        CRS of ``point``. ``"auto"`` (default): the network's own for a local frame (no CRS);
        else longitude/latitude when ``|a| <= 180`` and ``|b| <= 90``, the network's CRS
        otherwise (UTM coordinates are never that small: their false easting is 500 km).
    max_distance : float, optional
        Largest accepted snap distance (metres). The point must also lie inside the bounding
        box of the network's nodes grown by ``max_distance`` (by nothing when not given).
    largest_only : bool
        Snap only to nodes of the largest connected component (e.g. a network loaded with
        every component kept, whose isolated fragments would otherwise attract the point).
    name : str
        How the point is named in messages (``"source"``, ``"--from"``...).

    Returns
    -------
    Snap

    Raises
    ------
    oopgis.errors.NetworkError
        When the point lies outside the network's extent or farther than ``max_distance``
        from every node.
    """
    if isinstance(point, str):
        point = parse_point(point, name=name)
    try:
        a, b = (float(v) for v in point)
    except (TypeError, ValueError):
        msg = f"{name} must be a pair of numbers, got {point!r}"
        raise InvalidParameterError(msg) from None
    if max_distance is not None and not (np.isfinite(max_distance) and max_distance >= 0):
        msg = f"max_distance must be a non-negative number, got {max_distance!r}"
        raise InvalidParameterError(msg)
    src = _point_crs(network, a, b, crs)
    x, y = a, b
    if src is not None and network.crs is not None and not src.equals(network.crs):
        x, y = pyproj.Transformer.from_crs(src, network.crs, always_xy=True).transform(a, b)
    shown = f"{name} ({a:g}, {b:g})" + (" [lon, lat]" if src is not None and src.is_geographic
                                        else "")  # fmt: skip
    xmin, ymin, xmax, ymax = network.bounds()
    grow = 0.0 if max_distance is None else float(max_distance)
    if not (xmin - grow <= x <= xmax + grow and ymin - grow <= y <= ymax + grow):
        msg = (
            f"{shown} lies outside the extent of network {network.name!r} "
            f"(x {xmin:.1f}..{xmax:.1f}, y {ymin:.1f}..{ymax:.1f} in {_crs_name(network.crs)})"
        )
        raise NetworkError(msg)
    if largest_only:
        labels = components(network)
        cand = np.flatnonzero(labels == np.argmax(np.bincount(labels)))
        d = np.hypot(network.xy[cand, 0] - x, network.xy[cand, 1] - y)
        k = int(np.argmin(d))
        node, dist = int(cand[k]), float(d[k])
    else:
        node, dist = network.nearest_node(x, y)
    if max_distance is not None and dist > max_distance:
        msg = (
            f"{shown} is {dist:.1f} m from the nearest node of network {network.name!r}, "
            f"farther than max_distance = {max_distance:g} m"
        )
        raise NetworkError(msg)
    nx_, ny_ = network.xy[node]
    return Snap(node=node, distance=dist, point=(float(x), float(y)), node_xy=(nx_, ny_))


def components(network: Network) -> np.ndarray:
    """Connected-component label of every node (cached on the network)."""
    labels = network._cache.get("components")
    if labels is None:
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import connected_components

        n = network.n_nodes
        data = np.ones(len(network.indices), dtype=np.int8)
        graph = csr_matrix((data, network.indices, network.indptr), shape=(n, n))
        _, labels = connected_components(graph, directed=False)
        labels.setflags(write=False)
        network._cache["components"] = labels
    return labels


def check_connected(network: Network, source: int, target: int) -> None:
    """Raise :class:`~oopgis.errors.NetworkError` unless ``source`` and ``target`` are joined.

    The one-line message gives both components' sizes and the remedy.
    """
    labels = components(network)
    if labels[source] != labels[target]:
        sizes = np.bincount(labels)
        msg = (
            f"source node {source} and target node {target} of network {network.name!r} are "
            f"not connected (components of {sizes[labels[source]]} and "
            f"{sizes[labels[target]]} nodes); pick endpoints in one component or keep only "
            "the largest component"
        )
        raise NetworkError(msg)


# -- insertion windows ----------------------------------------------------------------------------
def window_from_file(network: Network, path: str | Path, *, layer: str | int | None = None):
    """Insertion window from the polygons of a vector file (any CRS), in the network's CRS.

    Raises :class:`~oopgis.errors.WindowError` when it does not meet the network.
    """
    win = Window.from_file(path, layer=layer, to_crs=network.crs)
    return check_window(network, win)


def window_homothetic(network: Network, factor: float) -> Window:
    """The bounding box of the network's nodes scaled by ``factor`` in (0, 1] about its centre."""
    xmin, ymin, xmax, ymax = network.bounds()
    if not (xmax > xmin and ymax > ymin):
        msg = f"network {network.name!r} has a degenerate extent; give the window explicitly"
        raise WindowError(msg)
    return check_window(
        network, Window.homothetic((xmin, ymin, xmax, ymax), factor, crs=network.crs)
    )


def shortest_path_line(network: Network, source: int, target: int) -> shapely.LineString:
    """The obstacle-free shortest ``source → target`` path as a line (real edge shapes)."""
    from ..io import _walk_coordinates
    from ..obstacles import ObstacleField
    from ..policies.rd import reset_disambiguation

    check_connected(network, source, target)
    trav = reset_disambiguation(network, ObstacleField.empty(crs=network.crs), source, target)
    coords = _walk_coordinates(network, trav.walk)
    return shapely.LineString(coords)


def window_around_path(
    network: Network, source: int, target: int, distance: float, *, quad_segs: int = 16
) -> Window:
    """The obstacle-free shortest path buffered by ``distance`` (metres): a corridor window."""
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
    if (wc is None) != (nc is None) or (wc is not None and not wc.equals(nc)):
        msg = (
            f"window CRS ({_crs_name(wc)}) differs from the network's ({_crs_name(nc)}); "
            "reproject it first"
        )
        raise WindowError(msg)
    from ..obstacles import _strtree

    hits = _strtree(network).query(window.geometry, predicate="intersects")
    if not len(hits):
        b = tuple(round(v, 1) for v in window.bounds)
        msg = f"the window (bounds {b}) does not meet network {network.name!r}"
        raise WindowError(msg)
    return window


def on_network(network: Network, window: Window) -> LineSupport:
    """The support "obstacle centres on the network": the network's lines inside ``window``."""
    return LineSupport.from_network(network, window)


def _point_crs(network: Network, a: float, b: float, crs: Any) -> pyproj.CRS | None:
    if isinstance(crs, str) and crs == "auto":
        if network.crs is None:
            return None
        return _LONLAT if abs(a) <= 180 and abs(b) <= 90 else network.crs
    if crs is None:
        return network.crs
    src = _as_crs(crs)
    if network.crs is None:
        msg = f"network {network.name!r} has no CRS: give points in its own coordinates"
        raise InvalidParameterError(msg)
    return src


def _crs_name(crs: pyproj.CRS | None) -> str:
    return crs.to_string() if crs is not None else "a local frame"
