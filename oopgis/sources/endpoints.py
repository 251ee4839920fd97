"""Endpoints on real networks: parsing points, snapping them to nodes, checking connectivity."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pyproj

from .._crs import LONLAT, as_crs, crs_label
from ..errors import InvalidParameterError, NetworkError
from ..network import Network

__all__ = ["Snap", "check_connected", "components", "parse_point", "snap_point"]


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
            f"(x {xmin:.1f}..{xmax:.1f}, y {ymin:.1f}..{ymax:.1f} in {crs_label(network.crs)})"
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


def _point_crs(network: Network, a: float, b: float, crs: Any) -> pyproj.CRS | None:
    if isinstance(crs, str) and crs == "auto":
        if network.crs is None:
            return None
        return LONLAT if abs(a) <= 180 and abs(b) <= 90 else network.crs
    if crs is None:
        return network.crs
    src = as_crs(crs)
    if network.crs is None:
        msg = f"network {network.name!r} has no CRS: give points in its own coordinates"
        raise InvalidParameterError(msg)
    return src
