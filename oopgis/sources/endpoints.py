"""Endpoints on real networks: parsing points and snapping them onto the network.

A point snaps onto the network in one of two ways (:data:`SNAP_MODES`):

- ``"edge"`` (the default of :func:`~oopgis.scenarios.real_scenario`, scenario files and the
  CLI on real networks), as QGIS's native shortest path and QNEAT3 do: the point is projected
  onto the nearest edge (its real geometry), and :func:`split_at_snaps` splits that edge
  there on a copy of the network — a new node, the edge replaced by its two parts with
  their weights pro rata along the geometry, source attributes, one-way direction and
  geometry pieces kept — and joins the point to the projection by a *connector*, a straight
  edge walked like any other (counted in the route's length and cost; ``connector="ignore"``
  starts the walk at the projection instead, as QGIS native does, and only reports it).
  Connectors are off the network: no obstacle acts on them.
- ``"node"``: the nearest node; the walk starts there and the distance is only reported.

Every snap is bounded by ``max_distance`` (the CLI's ``--max-snap``) on the distance from the
point to where it meets the network (the connector's length, or the distance to the node), for
given and default endpoints alike. Its default, :func:`default_max_snap`, is
:data:`STREET_MAX_SNAP` (250 m) on street networks (OpenStreetMap, line layers) and two cells'
diagonal, ``2·√2·spacing``, on grids (rasters, lattices); ``math.inf`` (``--max-snap inf``)
disables the check. Default endpoints (:func:`default_endpoints`) are nodes of the network, so
they snap at 0 m by construction.

Every point option takes longitude first (lon,lat, or x,y in the network's CRS); a pair
given the other way round is caught by one function, :func:`latlon_hint`, for the CLI's
``--point``, ``--from``/``--to`` and scenario files' ``[route]`` alike.

Whether two endpoints are connected (components, reachability) is
:mod:`oopgis.sources.connectivity`'s, re-exported here.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyproj
import shapely

from .._crs import LONLAT, as_crs, crs_label
from ..errors import InvalidParameterError, NetworkError, OopgisWarning
from ..network import Network
from .connectivity import check_connected, components, reaches

__all__ = [
    "CONNECTOR_MODES",
    "SNAP_MODES",
    "STREET_MAX_SNAP",
    "Snap",
    "check_connected",
    "components",
    "reaches",
    "default_endpoints",
    "default_max_snap",
    "default_snap",
    "latlon_hint",
    "parse_point",
    "snap_point",
]

#: Default largest snap distance (metres) on street networks (OpenStreetMap, line layers).
STREET_MAX_SNAP = 250.0

#: How a point snaps onto a network: projected onto the nearest edge, or to the nearest node.
SNAP_MODES = ("edge", "node")

#: What an edge snap does with its connector: walk it (in L and C), or start at the projection.
CONNECTOR_MODES = ("count", "ignore")

#: Projections closer than this (metres) to an edge's end snap to that end node, and points
#: closer than this to the network get no connector: no part or connector shorter is made.
_SPLIT_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Snap:
    """A point snapped onto a network: to its nearest node, or onto its nearest edge.

    Attributes
    ----------
    node : int
        The endpoint's node: where the walk starts (source) or ends (target). A node snap's
        nearest node. An edge snap's node exists only on the network :func:`split_at_snaps`
        makes (``-1`` before): the node at the given point when the connector is counted, else
        the projection's node.
    distance : float
        Distance from the point to where it meets the network (``node_xy``), in the
        network's units (metres): the connector's length of an edge snap.
    point : tuple of float
        The point in the network's CRS.
    node_xy : tuple of float
        Where the point meets the network: the node (node snaps), the projection onto the
        edge (edge snaps).
    default : bool
        A default endpoint (:func:`default_endpoints`), not a point that was given.
    onto : {"node", "edge"}
        How the point snapped (:data:`SNAP_MODES`).
    edge : int
        Edge snaps: the edge of the network it was projected onto (its index on the network
        given to :func:`snap_point`); ``-1`` for node snaps.
    along : float
        Edge snaps: distance along that edge's geometry, from ``edges[edge, 0]``, to the
        projection (metres).
    counted : bool
        Edge snaps after :func:`split_at_snaps`: the connector is walked, so the route's
        length and cost include it.
    """

    node: int
    distance: float
    point: tuple[float, float]
    node_xy: tuple[float, float]
    default: bool = False
    onto: str = "node"
    edge: int = -1
    along: float = 0.0
    counted: bool = False

    @property
    def pending(self) -> bool:
        """An edge snap whose edge is not split yet (:func:`split_at_snaps` resolves it)."""
        return self.onto == "edge" and self.node < 0

    def describe(self, role: str) -> str:
        """Return one line for people, e.g. ``"source: default, node 12 at (x, y), 0.0 m away"``.

        An edge snap: ``"source: node 1520, snapped onto edge 811 at (x, y), 12.4 m away,
        connector counted"`` (the node where the walk starts; ``x, y`` the projection).

        Parameters
        ----------
        role : str
            ``"source"`` or ``"target"``.

        Returns
        -------
        str
        """
        x, y = self.node_xy
        where = f"at ({x:.1f}, {y:.1f}), {self.distance:.1f} m away"
        if self.onto != "edge":
            how = "default" if self.default else "snapped"
            return f"{role}: {how}, node {self.node} {where}"
        node = "" if self.node < 0 else f"node {self.node}, "
        counted = "connector counted" if self.counted else "connector not counted"
        return f"{role}: {node}snapped onto edge {self.edge} {where}, {counted}"

    def to_dict(self) -> dict[str, Any]:
        """Return the snap as JSON-ready values: node, distance, point, node_xy, default.

        Edge snaps add ``snap`` (``"edge"``), ``edge``, ``along`` and ``connector_counted``.
        """
        out: dict[str, Any] = {
            "node": int(self.node),
            "distance": float(self.distance),
            "point": [float(v) for v in self.point],
            "node_xy": [float(v) for v in self.node_xy],
            "default": bool(self.default),
        }
        if self.onto == "edge":
            out.update(snap="edge", edge=int(self.edge), along=float(self.along),
                       connector_counted=bool(self.counted))  # fmt: skip
        return out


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


#: Latitudes a lon,lat pair may have (degrees).
LATITUDES = (-90.0, 90.0)

#: A given point counts as explained by a swap when it lies this many times farther from the
#: network than its swapped pair (and the pair lies within reach of the network).
_SWAP_MARGIN = 10.0


def latlon_hint(
    name: str,
    a: float,
    b: float,
    *,
    network: Network | None = None,
    crs: Any = "auto",
    max_distance: float | None = None,
    latitudes: tuple[float, float] = LATITUDES,
) -> str | None:
    """Return the hint for a pair given as LAT,LON where LON,LAT is expected, or ``None``.

    The one check of swapped coordinates behind every point option (``--point``,
    ``--from``/``--to``, a scenario file's ``[route] from``/``to``, the Python API's
    endpoints). The swapped pair ``(b, a)`` must itself be a lon,lat pair (longitude within
    ±180, latitude within ``latitudes``); then the pair is taken for LAT,LON

    - without a network, when ``(a, b)`` is not a lon,lat pair (a first value within ±90 and
      a second beyond it, or a latitude outside ``latitudes``): ``--point``;
    - on a network with a CRS, when the swapped pair lies within reach of the network (the
      snap limit, or :func:`default_max_snap` for ``inf``) of its extent and the pair as
      read (lon,lat, or x,y in the network's CRS as :func:`snap_point` reads it) lies at
      least ten times farther: the swap explains the distance. Points read in a projected
      ``crs`` given explicitly, and networks without a CRS (the lattice), get no hint.

    Parameters
    ----------
    name : str
        How the pair is written: an option (``"--from"``, spelled ``--from A,B``) or a key
        (``"[route] from"``, spelled ``[route] from = [A, B]``).
    a, b : float
        The pair as given.
    network : Network, optional
        The network the point should lie on.
    crs : pyproj.CRS-like or "auto"
        The pair's CRS, as :func:`snap_point` takes it.
    max_distance : float, optional
        The snap limit (default :func:`default_max_snap`).
    latitudes : tuple of float
        The latitudes a lon,lat pair may have (``--point``: UTM's -80..84).

    Returns
    -------
    str or None
        ``"--from 21.874,-102.279 looks like LAT,LON; did you mean --from -102.279,21.874?"``,
        or ``None`` when the swap does not explain the pair.
    """
    lo, hi = latitudes

    def lon_lat(lon: float, lat: float) -> bool:
        return abs(lon) <= 180 and lo <= lat <= hi

    if not (np.isfinite(a) and np.isfinite(b)) or not lon_lat(b, a):
        return None
    if network is None:
        explained = not lon_lat(a, b)
    else:
        explained = _swap_lands_near(network, a, b, crs, max_distance)
    if not explained:
        return None
    return f"{_spelled(name, a, b)} looks like LAT,LON; did you mean {_spelled(name, b, a)}?"


def _spelled(name: str, a: float, b: float) -> str:
    """Write a pair as it is given: ``--from A,B`` (an option) or ``key = [A, B]``."""
    first, second = f"{float(a):.15g}", f"{float(b):.15g}"
    if name.startswith("--"):
        return f"{name} {first},{second}"
    return f"{name} = [{first}, {second}]"


def _swap_lands_near(
    network: Network, a: float, b: float, crs: Any, max_distance: float | None
) -> bool:
    """Whether ``(b, a)`` as lon,lat lies near ``network`` and ``(a, b)`` as read far from it."""
    if network.crs is None or network.n_nodes == 0:
        return False  # a local frame (the lattice): no longitudes, no latitudes
    src = _point_crs(network, a, b, crs)
    if src is None:
        return False
    if not src.is_geographic and not (isinstance(crs, str) and crs == "auto"):
        return False  # x,y in a projected CRS given on purpose: not a lon,lat pair at all
    geographic = src if src.is_geographic else LONLAT
    to_network = pyproj.Transformer.from_crs(geographic, network.crs, always_xy=True)
    # as read: x,y in the network's CRS, or lon,lat
    given_xy = to_network.transform(a, b) if src.is_geographic else (a, b)
    swapped_xy = to_network.transform(b, a)
    if not np.isfinite(swapped_xy).all():
        return False
    limit, _ = _limit(network, max_distance)
    reach = limit if math.isfinite(limit) else default_max_snap(network)
    near = _box_distance(network, *swapped_xy)
    if near > reach:
        return False
    if not np.isfinite(given_xy).all():
        return True  # nowhere in the network's CRS as given
    return _box_distance(network, *given_xy) > _SWAP_MARGIN * max(reach, near)


def _box_distance(network: Network, x: float, y: float) -> float:
    """Return the distance from ``(x, y)`` to the network's extent (0 inside it)."""
    xmin, ymin, xmax, ymax = network.bounds()
    dx = max(xmin - x, 0.0, x - xmax)
    dy = max(ymin - y, 0.0, y - ymax)
    return float(math.hypot(dx, dy))


def default_snap(network: Network) -> str:
    """Return how endpoints snap onto ``network`` by default: ``"edge"``, or ``"node"``.

    ``"node"`` on the paper's lattice (``network.grid`` set: its endpoints are lattice
    points), ``"edge"`` on every real network (OpenStreetMap, line layers, rasters).
    """
    return "node" if network.grid is not None else "edge"


def snap_point(
    network: Network,
    point: tuple[float, float] | str,
    *,
    crs: Any = "auto",
    max_distance: float | None = None,
    largest_only: bool = False,
    name: str = "point",
    onto: str = "node",
) -> Snap:
    """Snap a point to the nearest node of ``network``, or onto its nearest edge.

    ``onto="edge"`` projects the point onto the nearest edge's geometry (ties: the lowest edge
    index; an edge it may use: with ``largest_only``, one whose two ends lie in the largest
    connected component, strongly connected on a directed network, so that a one-way street
    leading out of it is never chosen); the result is *pending* (``node = -1``) until
    :func:`split_at_snaps` splits the edge, which :func:`~oopgis.scenarios.real_scenario`
    does. The nearest edge comes from the network's STRtree
    (:meth:`~oopgis.network.Network.edge_tree`, built once per network).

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
        Largest accepted distance from the point to the network (metres): to the nearest node,
        or to the projection onto the nearest edge (the connector's length); default
        :func:`default_max_snap` (250 m on street networks, two cells' diagonal on rasters);
        ``math.inf`` accepts any distance.
    largest_only : bool
        Snap only to nodes (edges) of the largest connected component (e.g. a network loaded
        with every component kept, whose isolated fragments would otherwise attract the
        point); the largest strongly connected one on a directed network.
    name : str
        How the point is named in messages (``"source"``, ``"--from"``...).
    onto : {"node", "edge"}
        Snap to the nearest node (default here, so that the result is a node of
        ``network``), or onto the nearest edge (:data:`SNAP_MODES`; the default of scenarios
        on real networks, :func:`default_snap`).

    Returns
    -------
    Snap

    Raises
    ------
    oopgis.errors.NetworkError
        When the point lies farther than ``max_distance`` from every node (edge) (the one-line
        message names the point, how it was read, the distance, the limit and
        ``--max-snap``); a pair given as LAT,LON whose swap lies on the network gets the hint
        of :func:`latlon_hint` instead (``--from 21.874,-102.279 looks like LAT,LON; did you
        mean --from -102.279,21.874?``).

    Warns
    -----
    oopgis.errors.OopgisWarning
        With ``max_distance=math.inf``, the same hint for a pair the limit accepts.
    """
    if onto not in SNAP_MODES:
        msg = f"snap (--snap) must be one of {', '.join(SNAP_MODES)}, got {onto!r}"
        raise InvalidParameterError(msg)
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
    read = _read_as(network, src)
    shown = f"{name} ({a:g}, {b:g})" + (f" [{read}]" if read else "")

    def hint() -> str | None:
        return latlon_hint(name, a, b, network=network, crs=crs, max_distance=max_distance)

    if not (np.isfinite(x) and np.isfinite(y)):
        msg = hint() or f"{shown} must have finite coordinates in the network's CRS, got ({x}, {y})"
        raise NetworkError(msg)
    guard = _Guard(network, limit, why, shown, read, hint)
    if onto == "edge" and network.n_edges:
        snap = _edge_snap(network, float(x), float(y), largest_only=largest_only)
        guard.check(snap.distance, x, y, "edge")
        return snap
    if largest_only:
        labels = components(network)
        cand = np.flatnonzero(labels == np.argmax(np.bincount(labels)))
        d = np.hypot(network.xy[cand, 0] - x, network.xy[cand, 1] - y)
        k = int(np.argmin(d))
        node, dist = int(cand[k]), float(d[k])
    else:
        node, dist = network.nearest_node(x, y)
    guard.check(dist, x, y, "node")
    nx_, ny_ = network.xy[node]
    node_xy = (float(nx_), float(ny_))
    return Snap(node=node, distance=dist, point=(float(x), float(y)), node_xy=node_xy)


def _read_as(network: Network, src: pyproj.CRS | None) -> str:
    """Say how a point was read: ``"lon, lat"``, ``"x, y in EPSG:32613"``, or ``""`` (no CRS)."""
    if src is None or network.crs is None:
        return ""
    return "lon, lat" if src.is_geographic else f"x, y in {crs_label(src)}"


@dataclass(frozen=True)
class _Guard:
    """The snap limit of one point, and the refusal naming the distance, limit and remedy."""

    network: Network
    limit: float
    why: str
    shown: str
    read: str
    hint: Any  # () -> str | None: the LAT,LON hint when the swap explains the distance

    def check(self, dist: float, x: float, y: float, what: str) -> None:
        """Refuse a snap farther than the limit; warn of a swapped pair that ``inf`` accepts.

        A pair whose swap lies on the network gets the hint instead of the remedy of
        ``--max-snap`` (raising the limit would only walk a connector thousands of
        kilometres long).
        """
        network = self.network
        if dist <= self.limit:
            if not math.isfinite(self.limit) and (hint := self.hint()):
                msg = f"{hint} (as given it lies {dist:.1f} m from the network; inf accepts it)"
                warnings.warn(msg, OopgisWarning, stacklevel=4)
            return
        hint = self.hint()
        if hint:
            msg = (
                f"{hint} (read as {self.read}, it lies {dist:.1f} m from the nearest {what} of "
                f"network {network.name!r})"
            )
            raise NetworkError(msg)
        xmin, ymin, xmax, ymax = network.bounds()
        where = ""
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            where = (
                f" (it lies outside the extent, x {xmin:.1f}..{xmax:.1f}, "
                f"y {ymin:.1f}..{ymax:.1f} in {crs_label(network.crs)})"
            )
        msg = (
            f"{self.shown} is {dist:.1f} m from the nearest {what} of network {network.name!r}"
            f"{where}, farther than max_distance = {self.limit:.1f} m{self.why}; move it onto "
            "the network or raise the limit (--max-snap M, or inf for any distance)"
        )
        raise NetworkError(msg)


# -- edge snaps -----------------------------------------------------------------------------------
def _edge_snap(network: Network, x: float, y: float, *, largest_only: bool) -> Snap:
    """Project ``(x, y)`` onto the nearest (usable) edge: a pending edge snap."""
    tree, items = _snap_tree(network, largest_only=largest_only)
    hits = tree.query_nearest(shapely.Point(x, y), all_matches=True)
    if not len(hits):
        msg = f"network {network.name!r} has no edge to snap onto"
        raise NetworkError(msg)
    edge = int(items[np.asarray(hits, dtype=np.int64)].min())  # ties: the lowest edge index
    coords = _edge_polyline(network, edge)
    along, (px, py) = _project(coords, x, y)
    return Snap(node=-1, distance=float(math.hypot(x - px, y - py)), point=(x, y),
                node_xy=(px, py), onto="edge", edge=edge, along=along)  # fmt: skip


def _snap_tree(network: Network, *, largest_only: bool) -> tuple[shapely.STRtree, np.ndarray]:
    """Return the STRtree of the edges a point may snap onto, and their edge ids (cached).

    Every edge (the network's own tree), or with ``largest_only`` those whose two ends lie
    in the largest (strongly, when directed) connected component. Connectors are never
    snapped onto.
    """
    key = "snap_tree_largest" if largest_only else "snap_tree"
    hit = network.workspace.get(key)
    if hit is not None:
        return hit
    keep = np.ones(network.n_edges, dtype=bool)
    if network.connector is not None:
        keep &= ~network.connector
    if largest_only:
        labels = components(network)
        big = np.argmax(np.bincount(labels))
        keep &= (labels[network.edges[:, 0]] == big) & (labels[network.edges[:, 1]] == big)
    items = np.flatnonzero(keep).astype(np.int64)
    if len(items) == network.n_edges:
        tree = network.edge_tree()
    else:
        tree = shapely.STRtree(network.edge_geometries()[items])
    network.workspace[key] = (tree, items)
    return tree, items


def _edge_polyline(network: Network, edge: int) -> np.ndarray:
    """Return edge ``edge``'s ``(m, 2)`` coordinates, from ``edges[edge, 0]`` to its other end."""
    if network.geometry is None:
        return network.xy[network.edges[edge]].astype(np.float64)
    return np.asarray(shapely.get_coordinates(network.geometry[edge]), dtype=np.float64)


def _project(coords: np.ndarray, x: float, y: float) -> tuple[float, tuple[float, float]]:
    """Return the distance along a polyline to the point of it nearest ``(x, y)``, and that point.

    Ties between pieces go to the first one along the line, so the result is deterministic.
    """
    a, d = coords[:-1], np.diff(coords, axis=0)
    ll = (d * d).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = ((x - a[:, 0]) * d[:, 0] + (y - a[:, 1]) * d[:, 1]) / ll
    t = np.clip(np.where(ll > 0, t, 0.0), 0.0, 1.0)
    px, py = a[:, 0] + t * d[:, 0], a[:, 1] + t * d[:, 1]
    i = int(np.argmin(np.hypot(x - px, y - py)))
    cum = _cumulative(coords)
    if t[i] == 1.0:  # the piece's far vertex, at exactly its cumulative distance
        return float(cum[i + 1]), (float(coords[i + 1, 0]), float(coords[i + 1, 1]))
    return float(cum[i] + t[i] * (cum[i + 1] - cum[i])), (float(px[i]), float(py[i]))


def _cumulative(coords: np.ndarray) -> np.ndarray:
    """Return the distance along a polyline to each of its vertices (0 first)."""
    seg = np.hypot(*np.diff(coords, axis=0).T)
    return np.concatenate([[0.0], np.cumsum(seg)])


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
