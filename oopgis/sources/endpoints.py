"""Endpoints on real networks: parsing points, snapping them to nodes, checking connectivity.

Every snap is bounded by ``max_distance`` (the CLI's ``--max-snap``), for given and default
endpoints alike. Its default, :func:`default_max_snap`, is :data:`STREET_MAX_SNAP` (250 m) on
street networks (OpenStreetMap, line layers) and two cells' diagonal, ``2·√2·spacing``, on grids
(rasters, lattices); ``math.inf`` (``--max-snap inf``) disables the check. Default endpoints
(:func:`default_endpoints`) are nodes of the network, so they snap at 0 m by construction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyproj

from .._crs import LONLAT, as_crs, crs_label
from ..errors import InvalidParameterError, NetworkError
from ..network import Network

__all__ = [
    "STREET_MAX_SNAP",
    "Snap",
    "check_connected",
    "components",
    "reaches",
    "default_endpoints",
    "default_max_snap",
    "parse_point",
    "snap_point",
]

#: Default largest snap distance (metres) on street networks (OpenStreetMap, line layers).
STREET_MAX_SNAP = 250.0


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
    default : bool
        A default endpoint (:func:`default_endpoints`), not a point that was given.
    """

    node: int
    distance: float
    point: tuple[float, float]
    node_xy: tuple[float, float]
    default: bool = False

    def describe(self, role: str) -> str:
        """Return one line for people, e.g. ``"source: default, node 12 at (x, y), 0.0 m away"``.

        Parameters
        ----------
        role : str
            ``"source"`` or ``"target"``.

        Returns
        -------
        str
        """
        x, y = self.node_xy
        how = "default" if self.default else "snapped"
        return f"{role}: {how}, node {self.node} at ({x:.1f}, {y:.1f}), {self.distance:.1f} m away"

    def to_dict(self) -> dict[str, Any]:
        """Return the snap as JSON-ready values: node, distance, point, node_xy, default."""
        return {
            "node": int(self.node),
            "distance": float(self.distance),
            "point": [float(v) for v in self.point],
            "node_xy": [float(v) for v in self.node_xy],
            "default": bool(self.default),
        }


def default_max_snap(network: Network) -> float:
    """Return the default largest snap distance on ``network``, in its units (metres).

    Two cells' diagonal, ``2·√2·spacing``, on grids of cell centres: networks whose edges
    carry no geometry of their own (rasters, whose ``spacing`` is the projected cell size, and
    the lattice); :data:`STREET_MAX_SNAP` (250 m) on every other network (OpenStreetMap, line
    layers).

    Parameters
    ----------
    network : Network
        The network.

    Returns
    -------
    float
    """
    if _is_grid(network):
        return 2.0 * math.sqrt(2.0) * float(network.spacing)
    return STREET_MAX_SNAP


def _is_grid(network: Network) -> bool:
    """Tell whether ``network`` is a grid of cell centres (its edges carry no geometry)."""
    return network.grid is not None or network.geometry is None


def default_endpoints(network: Network) -> tuple[Snap, Snap]:
    """Return the default source and target: nodes nearest the extent's NW and SE corners.

    Both are nodes of the largest connected component (ties: the lowest index), so they are
    joined and snap at 0 m; on a directed network the largest strongly connected one, so
    each reaches the other along the one-way streets.

    Parameters
    ----------
    network : Network
        The network.

    Returns
    -------
    tuple of Snap
        The source (north-west) and the target (south-east), ``default=True``.
    """
    labels = components(network)
    cand = np.flatnonzero(labels == np.argmax(np.bincount(labels)))
    xmin, ymin, xmax, ymax = network.bounds()
    out = []
    for cx, cy in ((xmin, ymax), (xmax, ymin)):
        d = np.hypot(network.xy[cand, 0] - cx, network.xy[cand, 1] - cy)
        node = int(cand[int(np.argmin(d))])
        x, y = (float(v) for v in network.xy[node])
        out.append(Snap(node=node, distance=0.0, point=(x, y), node_xy=(x, y), default=True))
    return out[0], out[1]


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
        Largest accepted snap distance (metres); default :func:`default_max_snap` (250 m on
        street networks, two cells' diagonal on rasters); ``math.inf`` accepts any distance.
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
        When the point lies farther than ``max_distance`` from every node (the one-line
        message names the point, the distance, the limit and ``--max-snap``).
    """
    if isinstance(point, str):
        point = parse_point(point, name=name)
    try:
        a, b = (float(v) for v in point)
    except (TypeError, ValueError):
        msg = f"{name} must be a pair of numbers, got {point!r}"
        raise InvalidParameterError(msg) from None
    limit, why = _limit(network, max_distance)
    src = _point_crs(network, a, b, crs)
    x, y = a, b
    if src is not None and network.crs is not None and not src.equals(network.crs):
        x, y = pyproj.Transformer.from_crs(src, network.crs, always_xy=True).transform(a, b)
    shown = f"{name} ({a:g}, {b:g})" + (" [lon, lat]" if src is not None and src.is_geographic
                                        else "")  # fmt: skip
    if largest_only:
        labels = components(network)
        cand = np.flatnonzero(labels == np.argmax(np.bincount(labels)))
        d = np.hypot(network.xy[cand, 0] - x, network.xy[cand, 1] - y)
        k = int(np.argmin(d))
        node, dist = int(cand[k]), float(d[k])
    else:
        node, dist = network.nearest_node(x, y)
    if dist > limit:
        xmin, ymin, xmax, ymax = network.bounds()
        where = ""
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            where = (
                f" (it lies outside the extent, x {xmin:.1f}..{xmax:.1f}, "
                f"y {ymin:.1f}..{ymax:.1f} in {crs_label(network.crs)})"
            )
        msg = (
            f"{shown} is {dist:.1f} m from the nearest node of network {network.name!r}"
            f"{where}, farther than max_distance = {limit:.1f} m{why}; move it onto the "
            "network or raise the limit (--max-snap M, or inf for any distance)"
        )
        raise NetworkError(msg)
    nx_, ny_ = network.xy[node]
    node_xy = (float(nx_), float(ny_))
    return Snap(node=node, distance=dist, point=(float(x), float(y)), node_xy=node_xy)


def components(network: Network, *, strong: bool | None = None) -> np.ndarray:
    """Connected-component label of every node (cached on the network).

    Parameters
    ----------
    network : Network
        The network.
    strong : bool, optional
        Strongly connected components (along the allowed arcs: each node of one reaches every
        other) rather than weakly connected ones; default: whether the network is directed.
        Undirected, both are the connected components.

    Returns
    -------
    numpy.ndarray
        ``(N,)`` int labels.
    """
    strong = network.directed if strong is None else bool(strong)
    key = "strong_components" if strong and network.directed else "components"
    labels = network._cache.get(key)
    if labels is None:
        from scipy.sparse.csgraph import connected_components

        _, labels = connected_components(
            _arc_matrix(network), directed=key == "strong_components", connection="strong"
        )
        labels.setflags(write=False)
        network._cache[key] = labels
    return labels


def _arc_matrix(network: Network) -> Any:
    """Return the allowed arcs as a sparse ``(N, N)`` matrix (both arcs of an undirected edge)."""
    from scipy.sparse import csr_matrix

    n = network.n_nodes
    data = np.ones(len(network.indices), dtype=np.int8)
    return csr_matrix((data, network.indices, network.indptr), shape=(n, n))


def reaches(network: Network, source: int, target: int) -> bool:
    """Whether ``target`` can be reached from ``source`` along the allowed arcs.

    Parameters
    ----------
    network : Network
        The network (one-way edges only forwards when it is directed).
    source, target : int
        Node indices.

    Returns
    -------
    bool
    """
    if not network.directed:
        labels = components(network)
        return bool(labels[source] == labels[target])
    from scipy.sparse.csgraph import breadth_first_order

    order = breadth_first_order(
        _arc_matrix(network), int(source), directed=True, return_predecessors=False
    )
    return bool(np.isin(int(target), order))


def check_connected(network: Network, source: int, target: int) -> None:
    """Raise :class:`~oopgis.errors.NetworkError` unless ``target`` is reachable from ``source``.

    On a directed network reachability follows the one-way streets (``source`` → ``target``
    only). The one-line message gives both components' sizes and the remedy.
    """
    if network.directed:
        if not reaches(network, source, target):
            msg = (
                f"target node {target} of network {network.name!r} cannot be reached from "
                f"source node {source} along its one-way streets; pick other endpoints (the "
                "default ones lie in the largest strongly connected component)"
            )
            raise NetworkError(msg)
        return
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


def _limit(network: Network, max_distance: float | None) -> tuple[float, str]:
    """Return the snap limit and, for the default, why it is that (for messages)."""
    if max_distance is None:
        kind = "grids: two cells' diagonal" if _is_grid(network) else "street networks"
        return default_max_snap(network), f", the default on {kind}"
    try:
        limit = float(max_distance)
    except (TypeError, ValueError):
        limit = math.nan
    if not limit >= 0:
        msg = f"max_distance (--max-snap) must be a number >= 0 or inf, got {max_distance!r}"
        raise InvalidParameterError(msg)
    return limit, ""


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
