"""The Network: plain arrays in a metric CRS (coordinates, edges, lengths, CSR adjacency)."""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import pyproj
import shapely
import shapely.ops

from .._crs import as_crs
from ..errors import CRSError, InvalidParameterError, NetworkError

# _missing, _orient and oneway_flags re-exported: graphs, frames and the package import them here
from ._arrays import _csr, _edge_array, _missing, _oneway_array, _orient, oneway_flags  # noqa: F401

if TYPE_CHECKING:
    import geopandas as gpd
    import networkx as nx  # the conversions import it (a lattice route needs none)


__all__ = [
    "HEURISTICS",
    "OSM_ATTRIBUTION",
    "WEIGHTS",
    "Network",
]


HEURISTICS = ("euclidean", "octile", "none")


#: Edge weights and their units: ``length`` in metres (the CRS unit), ``travel_time`` in seconds.
WEIGHTS = {"length": "m", "travel_time": "s"}


#: The unit of lengths and costs on a network without CRS (a local frame such as the lattice).
LOCAL_UNIT = "lattice units"


#: Attribution of OpenStreetMap data, the default of :meth:`Network.from_osmnx`.
OSM_ATTRIBUTION = "© OpenStreetMap contributors, ODbL 1.0"


@dataclass(frozen=True, eq=False)
class Network:
    """A weighted network embedded in a metric plane: undirected, or with one-way edges.

    Build one with :meth:`from_arrays` or :meth:`from_networkx` (or a source in
    :mod:`oopgis.sources`) rather than directly.

    Attributes
    ----------
    xy : numpy.ndarray
        ``(N, 2)`` float64 node coordinates in the units of ``crs`` (metres).
    edges : numpy.ndarray
        ``(E, 2)`` int64 node indices of each edge (a one-way edge runs ``edges[e, 0] →
        edges[e, 1]``).
    length : numpy.ndarray
        ``(E,)`` float64 edge weights ``ℓ(e)``: lengths in metres, or travel times in seconds
        (see :attr:`weight` and :attr:`unit`).
    crs : pyproj.CRS or None
        Coordinate reference system; ``None`` is a local Cartesian frame in metres (the lattice).
    geometry : numpy.ndarray or None
        ``(E,)`` shapely LineStrings oriented from ``edges[:, 0]`` to ``edges[:, 1]``, or ``None``
        when every edge is the straight segment between its end nodes.
    node_ids : numpy.ndarray or None
        The node identifiers of the source (OSM ids, raster cells), ``None`` for ``0..N-1``.
    heuristic : str
        Admissible A* heuristic valid for this network: ``"euclidean"`` (any network whose edge
        lengths are at least the straight-line distance between their ends), ``"octile"`` (square
        8-adjacency lattices) or ``"none"`` (plain Dijkstra).
    spacing : float
        Lattice spacing (1.0 elsewhere).
    name, attribution : str
        Description, and the data attribution carried into every output file.
    grid : tuple or None
        ``(nx, ny, diagonal)`` when nodes and edges follow :func:`oopgis.sources.lattice`'s
        layout exactly; enables the analytic lattice incidence path.
    edge_data : pandas.DataFrame or None
        The edges' source attributes (OSM ``osmid``, ``name``, ``highway``, ``oneway``...), one
        row per edge in edge order; ``None`` when the source has none. Routing ignores them.
    oneway : numpy.ndarray or None
        ``(E,)`` bool: edge ``e`` may only be walked ``edges[e, 0] → edges[e, 1]`` (reversed
        one-ways are stored with their ends swapped and their geometry reversed). ``None``: an
        undirected network (every edge both ways). A network with an array, even all
        ``False``, is :attr:`directed`.
    weight : str
        What :attr:`length` holds: ``"length"`` or ``"travel_time"`` (:data:`WEIGHTS`).
    unit : str
        The unit of :attr:`length` (and so of costs and disambiguation costs on this
        network): ``"m"`` or ``"s"``; default the weight's (:data:`WEIGHTS`), and
        :data:`LOCAL_UNIT` (``"lattice units"``) for lengths in a frame without CRS.
    connector : numpy.ndarray or None
        ``(E,)`` bool: edge ``e`` is an endpoint's connector, the straight line from a given
        point to where it was projected onto the network
        (:func:`oopgis.sources.split.split_at_snaps`). It is walked like any edge, but
        it is off the network: no obstacle disk ever acts on it. ``None``: no connector.
    simplified : bool
        The source's topology was simplified (osmnx ``simplify_graph``, or the same rules on
        arrays): nodes where a street merely continues were removed and edges follow the
        streets' shapes, their attributes merged (lists where they differ). :meth:`to_osmnx`
        flags such a graph ``simplified``, as osmnx does.
    provenance : dict or None
        Where the network's data came from when a map needs it again, as JSON values: for a
        raster network ``{"kind": "raster", "path", "band", "passable", "below", "above",
        "cost", "crs"}`` (its file and passability rule: :func:`oopgis.webmap.route_map`
        draws its land and water from them). ``None`` for other sources.
    indptr, indices, adj_edge : numpy.ndarray
        CSR adjacency of the allowed arcs: the nodes reachable in one step from ``u`` are
        ``indices[indptr[u]:indptr[u+1]]`` in ascending order, through edges
        ``adj_edge[indptr[u]:indptr[u+1]]``. Undirected edges give both arcs, one-way edges
        only ``edges[e, 0] → edges[e, 1]``.
    """

    xy: np.ndarray
    edges: np.ndarray
    length: np.ndarray
    crs: pyproj.CRS | None = None
    geometry: np.ndarray | None = None
    node_ids: np.ndarray | None = None
    heuristic: str = "euclidean"
    spacing: float = 1.0
    name: str = "network"
    attribution: str = ""
    grid: tuple | None = None
    edge_data: pd.DataFrame | None = field(default=None, repr=False)
    oneway: np.ndarray | None = field(default=None, repr=False)
    weight: str = "length"
    unit: str = ""
    connector: np.ndarray | None = field(default=None, repr=False)
    simplified: bool = False
    provenance: dict | None = field(default=None, repr=False)
    indptr: np.ndarray = field(init=False, repr=False)
    indices: np.ndarray = field(init=False, repr=False)
    adj_edge: np.ndarray = field(init=False, repr=False)
    _cache: dict = field(init=False, repr=False, default_factory=dict)

    def __post_init__(self) -> None:
        xy = np.ascontiguousarray(self.xy, dtype=np.float64)
        edges = np.ascontiguousarray(_edge_array(self.edges))
        length = np.ascontiguousarray(self.length, dtype=np.float64).reshape(-1)
        if xy.ndim != 2 or xy.shape[1] != 2:
            msg = f"xy must have shape (N, 2), got {xy.shape}"
            raise NetworkError(msg)
        if not np.isfinite(xy).all():
            msg = "xy holds non-finite node coordinates"
            raise NetworkError(msg)
        n = len(xy)
        if len(edges) and (edges.min() < 0 or edges.max() >= n):
            msg = f"edges refer to nodes outside 0..{n - 1}"
            raise NetworkError(msg)
        if len(length) != len(edges):
            msg = f"length has {len(length)} values for {len(edges)} edges"
            raise NetworkError(msg)
        if len(length) and (not np.isfinite(length).all() or length.min() < 0):
            msg = "edge lengths must be finite and non-negative"
            raise NetworkError(msg)
        if self.heuristic not in HEURISTICS:
            msg = f"heuristic must be one of {HEURISTICS}, got {self.heuristic!r}"
            raise NetworkError(msg)
        geometry = self.geometry
        if geometry is not None:
            geometry = np.asarray(geometry, dtype=object)
            if geometry.shape != (len(edges),):
                msg = f"geometry has {geometry.shape} entries for {len(edges)} edges"
                raise NetworkError(msg)
        edge_data = self.edge_data
        if edge_data is not None:
            if not isinstance(edge_data, pd.DataFrame) or len(edge_data) != len(edges):
                rows = len(edge_data) if isinstance(edge_data, pd.DataFrame) else "no"
                msg = f"edge_data needs one DataFrame row per edge ({len(edges)}), got {rows}"
                raise NetworkError(msg)
            edge_data = edge_data.reset_index(drop=True)
        object.__setattr__(self, "edge_data", edge_data)
        oneway = _oneway_array(self.oneway, len(edges))
        object.__setattr__(self, "oneway", oneway)
        object.__setattr__(self, "connector", _oneway_array(self.connector, len(edges),
                                                            name="connector"))  # fmt: skip
        if self.weight not in WEIGHTS:
            msg = f"weight must be one of {tuple(WEIGHTS)}, got {self.weight!r}"
            raise NetworkError(msg)
        local = self.crs is None and self.weight == "length"  # a frame without CRS
        unit = self.unit or (LOCAL_UNIT if local else WEIGHTS[self.weight])
        object.__setattr__(self, "unit", str(unit))
        object.__setattr__(self, "simplified", bool(self.simplified))
        crs = as_crs(self.crs)
        if crs is not None and crs.is_geographic:
            msg = (
                f"network CRS {crs.name!r} is geographic (degrees); project it to a metric CRS "
                "first (e.g. the local UTM zone)"
            )
            raise CRSError(msg)
        for name, value in (("xy", xy), ("edges", edges), ("length", length)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "geometry", geometry)
        object.__setattr__(self, "crs", crs)
        indptr, indices, adj_edge = _csr(n, edges, oneway)
        object.__setattr__(self, "indptr", indptr)
        object.__setattr__(self, "indices", indices)
        object.__setattr__(self, "adj_edge", adj_edge)

    # -- construction -------------------------------------------------------------------------
    @classmethod
    def from_arrays(
        cls,
        xy: np.ndarray,
        edges: np.ndarray,
        *,
        length: np.ndarray | None = None,
        crs: Any = None,
        geometry: Sequence[shapely.LineString] | np.ndarray | None = None,
        node_ids: np.ndarray | None = None,
        heuristic: str = "euclidean",
        spacing: float = 1.0,
        name: str = "network",
        attribution: str = "",
        grid: tuple | None = None,
        edge_data: pd.DataFrame | None = None,
        oneway: np.ndarray | None = None,
        weight: str = "length",
        unit: str = "",
        connector: np.ndarray | None = None,
        simplified: bool = False,
        provenance: dict | None = None,
    ) -> Network:
        """Build a network from node coordinates and an edge list.

        Parameters
        ----------
        xy : numpy.ndarray
            ``(N, 2)`` node coordinates (metres).
        edges : numpy.ndarray
            ``(E, 2)`` node index pairs; each undirected edge once.
        length : numpy.ndarray, optional
            Edge lengths; default the geometry's length, else the straight-line distance.
        crs : pyproj.CRS-like, optional
            The coordinates' CRS; must be projected (metric). ``None``: local Cartesian metres.
        geometry : sequence of shapely.LineString, optional
            Real edge shapes, oriented from ``edges[:, 0]`` to ``edges[:, 1]``.
        node_ids : numpy.ndarray, optional
            Identifiers of the nodes in their source.
        heuristic : {"euclidean", "octile", "none"}
            A* heuristic admissible for this network.
        spacing : float
            Lattice spacing (octile heuristic only).
        name, attribution : str
            Description and data attribution carried into output files.
        grid : tuple, optional
            ``(nx, ny, diagonal)`` for :func:`oopgis.sources.lattice`'s exact layout.
        edge_data : pandas.DataFrame, optional
            Source attributes of the edges, one row per edge.
        oneway : numpy.ndarray, optional
            ``(E,)`` bools: edge ``e`` only runs ``edges[e, 0] → edges[e, 1]``. Given (even all
            ``False``), the network is directed; default undirected.
        weight : {"length", "travel_time"}
            What ``length`` holds (give ``length`` for travel times: seconds per edge).
        unit : str, optional
            Unit of the weights; default the weight's (``"m"``, ``"s"``).
        connector : numpy.ndarray, optional
            ``(E,)`` bools: the endpoints' connectors, which no obstacle acts on
            (:attr:`connector`).
        simplified : bool
            The source's topology was simplified (:attr:`simplified`).
        provenance : dict, optional
            Where the data came from (:attr:`provenance`).

        Returns
        -------
        Network
        """
        xy = np.asarray(xy, dtype=np.float64)
        edges = _edge_array(edges)
        if xy.ndim != 2 or xy.shape[-1] != 2:
            msg = f"xy must have shape (N, 2), got {xy.shape}"
            raise NetworkError(msg)
        if len(edges) and (edges.min() < 0 or edges.max() >= len(xy)):
            msg = f"edges refer to nodes outside 0..{len(xy) - 1}"
            raise NetworkError(msg)
        if geometry is not None and len(geometry) != len(edges):
            msg = f"geometry has {len(geometry)} entries for {len(edges)} edges"
            raise NetworkError(msg)
        if length is None:
            if geometry is not None:
                length = shapely.length(np.asarray(geometry, dtype=object))
            else:
                length = np.hypot(*(xy[edges[:, 1]] - xy[edges[:, 0]]).T)
        return cls(
            xy=xy,
            edges=edges,
            length=np.asarray(length, dtype=np.float64),
            crs=crs,
            geometry=None if geometry is None else np.asarray(geometry, dtype=object),
            node_ids=None if node_ids is None else np.asarray(node_ids),
            heuristic=heuristic,
            spacing=float(spacing),
            name=name,
            attribution=attribution,
            grid=grid,
            edge_data=edge_data,
            oneway=oneway,
            weight=weight,
            unit=unit,
            connector=connector,
            simplified=bool(simplified),
            provenance=provenance,
        )

    # mirrors networkx/osmnx converters: attribute keys (x, y, length, geometry) by keyword
    @classmethod
    def from_networkx(
        cls,
        G: nx.Graph,
        *,
        x: str = "x",
        y: str = "y",
        length: str | None = "length",
        geometry: str | None = "geometry",
        crs: Any = None,
        name: str | None = None,
        attribution: str | None = None,
        heuristic: str = "euclidean",
        attributes: bool = False,
        directed: bool = False,
        weight: str = "length",
    ) -> Network:
        """Build a network from a networkx graph whose nodes carry coordinates.

        See :func:`oopgis.network.graphs.from_networkx`, which documents it.
        """
        from . import graphs

        return graphs.from_networkx(
            G,
            x=x,
            y=y,
            length=length,
            geometry=geometry,
            crs=crs,
            name=name,
            attribution=attribution,
            heuristic=heuristic,
            attributes=attributes,
            directed=directed,
            weight=weight,
        )

    def to_networkx(self) -> nx.Graph:
        """Return the network as a :class:`networkx.Graph`, or a :class:`networkx.DiGraph`.

        See :func:`oopgis.network.graphs.to_networkx`, which documents it.
        """
        from . import graphs

        return graphs.to_networkx(
            self,
        )

    @classmethod
    def from_osmnx(
        cls,
        G: nx.MultiDiGraph,
        *,
        name: str | None = None,
        attribution: str = OSM_ATTRIBUTION,
        directed: bool = False,
        weight: str = "length",
    ) -> Network:
        """Build a network from an osmnx graph, in UTM when it is in degrees.

        See :func:`oopgis.network.graphs.from_osmnx`, which documents it.
        """
        from . import graphs

        return graphs.from_osmnx(
            G, name=name, attribution=attribution, directed=directed, weight=weight
        )

    @classmethod
    def from_gdfs(
        cls,
        nodes: gpd.GeoDataFrame,
        edges: gpd.GeoDataFrame,
        *,
        name: str | None = None,
        attribution: str | None = None,
        heuristic: str | None = None,
        directed: bool | None = None,
    ) -> Network:
        """Build a network from node and edge GeoDataFrames (the inverse of :meth:`to_gdfs`).

        See :func:`oopgis.network.frames.from_gdfs`, which documents it.
        """
        from . import frames

        return frames.from_gdfs(
            nodes, edges, name=name, attribution=attribution, heuristic=heuristic, directed=directed
        )

    def to_gdfs(
        self, *, nodes: bool = True, edges: bool = True
    ) -> tuple[gpd.GeoDataFrame, gpd.GeoDataFrame] | gpd.GeoDataFrame:
        """Return the network as node and edge GeoDataFrames, osmnx's ``graph_to_gdfs`` style.

        See :func:`oopgis.network.frames.to_gdfs`, which documents it.
        """
        from . import frames

        return frames.to_gdfs(self, nodes=nodes, edges=edges)

    def to_osmnx(self, *, bidirectional: bool = True) -> nx.MultiDiGraph:
        """Return the network as an osmnx-style :class:`networkx.MultiDiGraph`.

        See :func:`oopgis.network.graphs.to_osmnx`, which documents it.
        """
        from . import graphs

        return graphs.to_osmnx(self, bidirectional=bidirectional)

    # -- queries ------------------------------------------------------------------------------
    @property
    def workspace(self) -> dict:
        """Per-network memo of derived arrays (edge grids, RD buffers, snapping trees).

        Modules that derive something from the network's (read-only) arrays keep it here, so
        it is built once per network: each under keys of its own (``"rd_csr"``,
        ``"edge_grid"``). A network made from this one (``dataclasses.replace``, an edge split)
        starts with an empty workspace.
        """
        return self._cache

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return len(self.xy)

    @property
    def n_edges(self) -> int:
        """Number of edges (a two-way edge counts once)."""
        return len(self.edges)

    @property
    def directed(self) -> bool:
        """True when the network has one-way information (:attr:`oneway` is an array)."""
        return self.oneway is not None

    @property
    def straight(self) -> bool:
        """True when every edge is the straight segment between its end nodes."""
        return self.geometry is None

    def edge_geometries(self) -> np.ndarray:
        """Return ``(E,)`` shapely LineStrings: the real geometry, or straight segments."""
        if self.geometry is not None:
            return self.geometry
        seg = np.stack([self.xy[self.edges[:, 0]], self.xy[self.edges[:, 1]]], axis=1)
        return shapely.linestrings(seg)

    def edge_tree(self) -> shapely.STRtree:
        """Return the shapely STRtree of :meth:`edge_geometries`, item ``e`` edge ``e``.

        Built once per network and cached (incidence and endpoint snapping share it).
        """
        tree = self._cache.get("strtree")
        if tree is None:
            tree = shapely.STRtree(self.edge_geometries())
            self._cache["strtree"] = tree
        return tree

    def osm_node_ids(self) -> pd.arrays.IntegerArray | None:
        """Return each node's OpenStreetMap node id, or ``None`` when the network is not OSM.

        A network's :attr:`node_ids` are OSM node ids when it comes from OpenStreetMap (every
        OSM source of :mod:`oopgis.sources` and :meth:`from_osmnx`: the attribution
        :data:`OSM_ATTRIBUTION`, integer node ids, edges carrying osmnx's way ids ``osmid``);
        those are the keys of osmnx's graphs of the same data. The nodes oopgis makes itself
        (negative ids: midpoints splitting parallel edges, the split points and given points
        of edge snaps) are no OSM node: NA. Line layers (even of OSM data), rasters and
        lattices have no OSM node ids: ``None``.

        Returns
        -------
        pandas.arrays.IntegerArray or None
            ``(N,)`` ``Int64`` values, NA for nodes oopgis made.
        """
        ids = self.node_ids
        data = self.edge_data
        if ids is None or np.asarray(ids).dtype.kind not in "iu":
            return None
        if "OpenStreetMap" not in self.attribution or data is None or "osmid" not in data:
            return None
        if len(ids) and np.asarray(ids).max() > np.iinfo(np.int64).max:
            return None  # no OSM id is that large
        ids = np.asarray(ids, dtype=np.int64)
        return pd.arrays.IntegerArray(ids.copy(), ids <= 0)

    def node_index(self, node_id: Hashable) -> int:
        """Return the index of the node whose source id is ``node_id``."""
        if self.node_ids is None:
            if isinstance(node_id, (int, np.integer)) and 0 <= int(node_id) < self.n_nodes:
                return int(node_id)
        else:
            hits = np.flatnonzero(self.node_ids == node_id)
            if len(hits):
                return int(hits[0])
        msg = f"node {node_id!r} is not in network {self.name!r}"
        raise NetworkError(msg)

    def nearest_node(self, x: float, y: float) -> tuple[int, float]:
        """Return the index of the node nearest to ``(x, y)`` and its distance (network units)."""
        if not (np.isfinite(x) and np.isfinite(y)):
            # argmin over NaN distances would silently answer node 0
            msg = f"point ({x}, {y}) must have finite coordinates"
            raise NetworkError(msg)
        d = np.hypot(self.xy[:, 0] - x, self.xy[:, 1] - y)
        i = int(np.argmin(d))
        return i, float(d[i])

    def walk_edges(self, vertices: np.ndarray) -> np.ndarray:
        """Return the edge index of each step ``vertices[i] -> vertices[i + 1]``.

        On a :attr:`directed` network each step must follow an allowed arc (never a one-way
        edge backwards).

        Parameters
        ----------
        vertices : array_like of int
            A walk: node indices, consecutive ones joined by an edge.

        Returns
        -------
        numpy.ndarray
            ``(len(vertices) - 1,)`` edge indices (the smallest id among parallel edges).

        Raises
        ------
        oopgis.errors.InvalidParameterError
            A step that is not an edge of this network.
        """
        vertices = np.asarray(vertices, dtype=np.int64)
        if len(vertices) < 2:
            return np.zeros(0, np.int64)
        a, b = vertices[:-1], vertices[1:]
        n = self.n_nodes
        src = np.repeat(np.arange(n, dtype=np.int64), np.diff(self.indptr))
        keys = src * n + self.indices  # CSR rows are sorted by (src, dst, edge): keys ascend
        want = a * n + b
        pos = np.searchsorted(keys, want)
        ok = pos < len(keys)
        ok[ok] = keys[pos[ok]] == want[ok]
        if not ok.all():
            i = int(np.flatnonzero(~ok)[0])
            what = "an allowed arc" if self.directed else "an edge"
            msg = (
                f"the walk steps from node {int(a[i])} to node {int(b[i])}, which is not "
                f"{what} of network {self.name!r}: the traversal does not belong to this network"
            )
            raise InvalidParameterError(msg)
        return self.adj_edge[pos]

    def walk_coordinates(self, vertices: np.ndarray) -> np.ndarray:
        """Return the ``(m, 2)`` coordinates of a walk, following the real edge shapes.

        A single-vertex walk gives that vertex twice (a degenerate two-point line).

        Parameters
        ----------
        vertices : array_like of int
            A walk (see :meth:`walk_edges`).

        Returns
        -------
        numpy.ndarray
        """
        vertices = np.asarray(vertices, dtype=np.int64)
        if len(vertices) == 0:
            return np.zeros((0, 2))
        if len(vertices) == 1:
            return self.xy[[vertices[0], vertices[0]]]
        if self.geometry is None:
            self.walk_edges(vertices)  # validates that every step is an edge
            return self.xy[vertices]
        parts = [self.xy[vertices[:1]]]
        for u, e in zip(vertices[:-1], self.walk_edges(vertices), strict=True):
            c = shapely.get_coordinates(self.geometry[e])
            if u != self.edges[e, 0]:
                c = c[::-1]
            parts.append(c[1:])
        return np.concatenate(parts)

    def shortest_path(self, source: int, target: int) -> np.ndarray:
        """Return the least-weight ``source → target`` walk (plain Dijkstra, scipy).

        No obstacle enters; weights are :attr:`length`, along the allowed arcs only (one-way
        edges forwards) on a :attr:`directed` network. Among parallel edges the shortest
        counts. Ties between equally short paths follow scipy's Dijkstra, deterministically.

        Parameters
        ----------
        source, target : int
            Node indices.

        Returns
        -------
        numpy.ndarray
            The walk's node indices, ``source`` first and ``target`` last.

        Raises
        ------
        oopgis.errors.NetworkError
            When ``target`` cannot be reached from ``source``.
        """
        from scipy.sparse.csgraph import dijkstra

        n = self.n_nodes
        for name, v in (("source", source), ("target", target)):
            if not 0 <= int(v) < n:
                msg = f"{name} = {v} is not a node of {self.name!r} (0..{n - 1})"
                raise NetworkError(msg)
        # directed=True: the CSR rows hold exactly the allowed arcs (both, when undirected)
        dist, pred = dijkstra(self.length_graph(), directed=True, indices=int(source),
                              return_predecessors=True)  # fmt: skip
        if not np.isfinite(dist[int(target)]):
            msg = f"target node {target} cannot be reached from source node {source}"
            raise NetworkError(msg)
        walk = [int(target)]
        while walk[-1] != int(source):
            walk.append(int(pred[walk[-1]]))
        return np.array(walk[::-1], dtype=np.int64)

    def length_graph(self) -> Any:
        """Return the allowed arcs as a scipy CSR matrix of lengths, for ``scipy.sparse.csgraph``.

        One entry per (tail, head): the shortest of parallel edges; both directions of an
        undirected edge, one-way edges forwards only. Built once (kept in :attr:`workspace`).
        """
        graph = self.workspace.get("length_graph")
        if graph is None:
            from scipy.sparse import csr_matrix

            n = self.n_nodes
            src = np.repeat(np.arange(n, dtype=np.int64), np.diff(self.indptr))
            keys = src * n + self.indices  # ascending within the CSR
            first = np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]]) if len(keys) else keys
            lengths = self.length[self.adj_edge]
            weight: Any = np.minimum.reduceat(lengths, first) if len(keys) else []
            graph = csr_matrix((weight, (src[first], self.indices[first])), shape=(n, n))
            self.workspace["length_graph"] = graph
        return graph

    def bounds(self) -> tuple[float, float, float, float]:
        """Return ``(xmin, ymin, xmax, ymax)`` of the node coordinates."""
        lo = self.xy.min(axis=0)
        hi = self.xy.max(axis=0)
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])

    def __repr__(self) -> str:
        crs = self.crs.to_string() if self.crs is not None else "local"
        extra = ""
        if self.directed:
            assert self.oneway is not None
            extra += f", directed (one-way {int(self.oneway.sum())})"
        if self.weight != "length":
            extra += f", weight={self.weight} ({self.unit})"
        size = f"nodes={self.n_nodes}, edges={self.n_edges}"
        return f"Network({self.name!r}, {size}, crs={crs}{extra})"
