"""Networks as plain arrays in a metric CRS: coordinates, edges, lengths, CSR adjacency."""

from __future__ import annotations

import dataclasses
from collections.abc import Hashable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import networkx as nx
import numpy as np
import pandas as pd
import pyproj
import shapely
import shapely.ops

from ._crs import as_crs
from ._optional import require
from .errors import CRSError, InvalidParameterError, NetworkError

if TYPE_CHECKING:
    import geopandas as gpd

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

# edge columns of Network.to_gdfs that are not source attributes
_EDGE_COLUMNS = ("u", "v", "key", "length", "geometry")

# words of a one-way field meaning "one-way along the line" and "one-way against it"
_FORWARD = frozenset({"1", "yes", "true", "t", "y"})
_BACKWARD = frozenset({"-1", "reverse"})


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

        Undirected (default): parallel edges (MultiGraph) and the two directions of a DiGraph
        collapse to the shortest undirected edge between each node pair. ``directed=True``
        with a DiGraph: parallel arcs collapse to the shortest arc of each direction; a node
        pair joined both ways with the same length and shape gives one two-way edge, otherwise
        each arc is a one-way edge. Self-loops are dropped.

        Parameters
        ----------
        G : networkx.Graph
            Graph with node attributes ``x`` and ``y`` (metres).
        x, y : str
            Node attribute names of the coordinates.
        length : str or None
            Edge attribute holding the length; missing values fall back to the geometry's length
            or the straight-line distance.
        geometry : str or None
            Edge attribute holding a shapely LineString (osmnx convention).
        crs : pyproj.CRS-like, optional
            CRS of the coordinates; default ``G.graph["crs"]`` when present.
        name : str, optional
            Network name; default ``G.graph["name"]`` or ``"network"``.
        attribution : str, optional
            Data attribution carried into output files (e.g. OpenStreetMap's ODbL notice);
            default ``G.graph["attribution"]`` or none.
        heuristic : {"euclidean", "none"}
            A* heuristic; ``"none"`` when edge weights may be shorter than the straight line
            between their ends.
        attributes : bool
            Keep the other edge attributes (those of the edge kept for each node pair) as
            :attr:`edge_data`.
        directed : bool
            Keep the arcs' directions (a directed network, see above).
        weight : {"length", "travel_time"}
            What the ``length`` attribute holds (travel times: seconds).

        Returns
        -------
        Network
        """
        nodes = list(G.nodes)
        if not nodes:
            msg = "graph G has no nodes"
            raise NetworkError(msg)
        index = {node: i for i, node in enumerate(nodes)}
        try:
            xy = np.array([[G.nodes[n][x], G.nodes[n][y]] for n in nodes], dtype=np.float64)
        except KeyError as exc:
            msg = f"graph node lacks coordinate attribute {exc.args[0]!r}"
            raise NetworkError(msg) from None
        oneway = None
        if directed:
            best, oneway = _directed_arcs(G, index, xy, length, geometry)
        else:
            best = _undirected_edges(G, index, xy, length, geometry)
        keys = sorted(best, key=lambda k: (min(k), max(k), k[0] > k[1]))
        edges = np.array(keys, dtype=np.int64).reshape(-1, 2)
        lengths = np.array([best[k][0] for k in keys], dtype=np.float64)
        geoms = [best[k][1] for k in keys]
        if any(g is not None for g in geoms):
            geoms = [
                g if g is not None else shapely.LineString([xy[a], xy[b]])
                for g, (a, b) in zip(geoms, keys, strict=True)
            ]
            geom_arr = np.asarray(geoms, dtype=object)
        else:
            geom_arr = None
        edge_data = None
        if attributes:
            skip = {length, geometry}
            rows = [{k: v for k, v in best[k][2].items() if k not in skip} for k in keys]
            if any(rows):
                edge_data = pd.DataFrame(rows, index=pd.RangeIndex(len(rows)))
        return cls.from_arrays(
            xy,
            edges,
            length=lengths,
            crs=crs if crs is not None else G.graph.get("crs"),
            geometry=geom_arr,
            node_ids=np.asarray(nodes, dtype=object if not _all_int(nodes) else np.int64),
            name=name or str(G.graph.get("name", "network")),
            attribution=attribution
            if attribution is not None
            else str(G.graph.get("attribution", "")),
            heuristic=heuristic,
            edge_data=edge_data,
            oneway=None if oneway is None else np.array([oneway[k] for k in keys], dtype=bool),
            weight=weight,
        )

    def to_networkx(self) -> nx.Graph:
        """Return the network as a :class:`networkx.Graph`, or a :class:`networkx.DiGraph`.

        Nodes are the source node ids (or ``0..N-1``) with ``x``/``y`` attributes; edges carry
        ``length`` (the weight, :attr:`length`), ``edge`` (the edge index here) and ``geometry``
        when present. A :attr:`directed` network gives a DiGraph with the allowed arcs (both
        arcs of a two-way edge, the reverse with the reversed geometry); between two nodes
        the lightest of parallel edges is kept. An undirected network gives a Graph (of
        parallel edges, the last one).
        """
        directed = self.directed
        G: nx.Graph = (
            nx.DiGraph(crs=self.crs, name=self.name)
            if directed
            else nx.Graph(crs=self.crs, name=self.name)
        )
        ids = self.node_ids if self.node_ids is not None else np.arange(self.n_nodes)
        G.add_nodes_from(
            (ids[i].item() if hasattr(ids[i], "item") else ids[i], {"x": float(px), "y": float(py)})
            for i, (px, py) in enumerate(self.xy)
        )
        for e, (a, b) in enumerate(self.edges):
            data: dict[str, Any] = {"length": float(self.length[e]), "edge": e}
            if self.geometry is not None:
                data["geometry"] = self.geometry[e]
            ua = ids[a].item() if hasattr(ids[a], "item") else ids[a]
            ub = ids[b].item() if hasattr(ids[b], "item") else ids[b]
            if not directed:
                G.add_edge(ua, ub, **data)
                continue
            _add_lighter(G, ua, ub, data)
            assert self.oneway is not None  # directed
            if not self.oneway[e]:
                if self.geometry is not None:
                    data = {**data, "geometry": self.geometry[e].reverse()}
                _add_lighter(G, ub, ua, data)
        return G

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

        The graph is projected to its local UTM zone (``osmnx.project_graph``) when it is in
        degrees. The two directions of a street (identical geometry, reversed) become one edge;
        undirected (default), one-way tags are ignored (the paper's routing walks every street
        both ways); ``directed=True`` keeps the graph's arcs: a shape met in one direction only
        becomes a one-way edge (stored along that direction), one met in both directions one
        two-way edge. Distinct parallel edges between two nodes are all kept: each but the
        shortest is split at its midpoint by a new node (id ``-1, -2, ...``), so no alternative
        street is lost. Self-loops are dropped. ``ℓ(e)`` is the length of the projected edge
        geometry (osmnx's ``length`` is a great circle on a sphere: it differs by the UTM scale
        factor and the ellipsoid's curvature, e.g. -0.4 % to +0.2 % by direction at 22° N), so
        it is never shorter than the straight line between its projected ends and
        the Euclidean A* heuristic stays admissible. The other edge attributes (``osmid``,
        ``name``, ``highway``, ``oneway``...) of the first direction met are kept as
        :attr:`edge_data` (both halves of a split edge carry its attributes), osmnx's
        ``reversed`` negated where that arc runs the other way, so that it says whether the
        edge as stored (``edges[e, 0] → edges[e, 1]``) runs against its OSM way; directed, its
        ``oneway`` is the edge's own flag (:attr:`oneway`). A graph flagged ``simplified``
        (osmnx's own simplified graphs, and their GraphML files) gives a :attr:`simplified`
        network.

        ``weight="travel_time"``: ``ℓ(e)`` is the edge's travel time in seconds, its projected
        length over osmnx's ``speed_kph`` (added with ``osmnx.add_edge_speeds`` when the arcs
        lack it: ``maxspeed`` tags, else the mean of the highway type; osmnx's own
        ``travel_time`` uses the great-circle length instead). Straight-line distance in
        metres bounds no travel time, so the A* heuristic is ``"none"`` (plain Dijkstra).

        Parameters
        ----------
        G : networkx.MultiDiGraph
            An osmnx graph (nodes with ``x``/``y``, graph attribute ``crs``: default lon/lat,
            ``None`` a local frame).
        name : str, optional
            Network name; default ``G.graph["name"]`` or ``"OpenStreetMap"``.
        attribution : str
            Data attribution (default OpenStreetMap's ODbL notice).
        directed : bool
            Keep one-way streets one-way (the graph's arcs); default undirected.
        weight : {"length", "travel_time"}
            Edge weight: metres, or seconds.

        Returns
        -------
        Network

        Raises
        ------
        oopgis.errors.NetworkError
            An empty graph; travel times asked of a graph osmnx cannot give speeds to.
        """
        if G.number_of_nodes() == 0:
            msg = f"the OpenStreetMap graph {name or ''} has no nodes".replace("  ", " ")
            raise NetworkError(msg)
        # no "crs": osmnx's default lon/lat; "crs" None: a local frame (to_osmnx of a lattice)
        crs = as_crs(G.graph.get("crs", "EPSG:4326"))
        if crs is not None and crs.is_geographic:
            osmnx = require("osmnx", extra="osm", feature="projecting a lon/lat graph")

            G = osmnx.project_graph(G)
            crs = as_crs(G.graph["crs"])
        if weight not in WEIGHTS:
            msg = f"weight must be one of {tuple(WEIGHTS)}, got {weight!r}"
            raise InvalidParameterError(msg)
        if weight == "travel_time":
            G = _with_speeds(G)
        name = name or str(G.graph.get("name", "OpenStreetMap"))
        if directed:
            net = _from_osmnx_directed(G, crs, name, attribution)
        else:
            net = _from_osmnx_undirected(G, crs, name, attribution)
        if str(G.graph.get("simplified", False)).lower() == "true":  # GraphML: text
            net = dataclasses.replace(net, simplified=True)
        if weight == "travel_time":
            net = _travel_times(net)
        return net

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

        Accepts :meth:`to_gdfs`'s frames and osmnx's ``graph_to_gdfs`` frames alike: nodes
        indexed by their id (``osmid``), with ``x``/``y`` columns or point geometries; edges with
        ``u``/``v`` node ids as columns or index levels (osmnx's ``(u, v, key)`` index), an
        optional ``length`` and LineString geometries (missing ones are straight). Geometries
        are oriented from ``u`` to ``v``; when every one is the straight segment between its
        ends the network keeps no geometry. Columns other than ``u``, ``v``, ``key``,
        ``length`` and the geometry become :attr:`edge_data`. Frames in degrees are projected
        to their UTM zone, and lengths then come from the projected geometries.

        Parameters
        ----------
        nodes, edges : geopandas.GeoDataFrame
            The nodes (row order = node index) and the undirected edges (one row each).
        name, attribution : str, optional
            Default: those :meth:`to_gdfs` recorded in the frames' ``attrs``, else ``"network"``
            and none.
        heuristic : {"euclidean", "octile", "none"}, optional
            Default: the recorded one when the frames still hold exactly the network
            :meth:`to_gdfs` wrote, else ``"euclidean"``.
        directed : bool, optional
            Read the boolean ``oneway`` column as each row's one-way flag (``u → v`` only);
            default: whether :meth:`to_gdfs` recorded a directed network. Undirected, a
            ``oneway`` column is a source attribute like any other. The weight and its unit
            (``length`` holds travel times in seconds for a travel-time network) are the
            recorded ones, else length in metres.

        Returns
        -------
        Network

        Raises
        ------
        oopgis.errors.CRSError
            When the two frames' CRSs differ.
        oopgis.errors.NetworkError
            Missing columns, duplicate node ids, or edges naming nodes that are not in ``nodes``.
        """
        crs = _frames_crs(nodes, edges)
        projected = crs is not None and crs.is_geographic
        if projected:
            crs = nodes.estimate_utm_crs()
            nodes, edges = nodes.to_crs(crs), edges.to_crs(crs)
        ids = nodes.index
        if not ids.is_unique:
            msg = "the nodes GeoDataFrame has duplicate ids in its index"
            raise NetworkError(msg)
        xy = _node_xy(nodes, use_columns=not projected)
        pair = np.column_stack([ids.get_indexer(_edge_ends(edges, end)) for end in ("u", "v")])
        if len(pair) and (pair < 0).any():
            bad = _edge_ends(edges, "u" if (pair[:, 0] < 0).any() else "v")[pair.min(axis=1) < 0]
            msg = f"edges refer to node ids not in the nodes GeoDataFrame: {list(bad[:5])}"
            raise NetworkError(msg)
        pair = pair.astype(np.int64).reshape(-1, 2)
        geometry = _edge_geometry(edges, xy, pair)
        if not projected and "length" in edges.columns:
            length = edges["length"].to_numpy(np.float64)
        else:
            length = None
        meta = dict(edges.attrs.get("oopgis") or nodes.attrs.get("oopgis") or {})
        directed = bool(meta.get("directed", False)) if directed is None else bool(directed)
        skip = (*_EDGE_COLUMNS, "oneway") if directed else _EDGE_COLUMNS
        extra = [c for c in edges.columns if c not in skip and c != edges.geometry.name]
        edge_data = edges[extra].reset_index(drop=True) if extra else None
        oneway = None
        if directed:
            if "oneway" not in edges.columns:
                msg = "a directed network needs a boolean 'oneway' column in the edges frame"
                raise NetworkError(msg)
            oneway = oneway_flags(edges["oneway"].to_numpy()) != 0
        trusted = meta.get("fingerprint") == _fingerprint(xy, pair)
        default_ids = ids.name in (None, "node") and np.array_equal(ids, np.arange(len(ids)))
        return cls.from_arrays(
            xy,
            pair,
            length=length,
            crs=crs,
            geometry=geometry,
            node_ids=None if default_ids else ids.to_numpy(),
            heuristic=heuristic or (meta.get("heuristic", "euclidean") if trusted else "euclidean"),
            spacing=float(meta.get("spacing", 1.0)) if trusted else 1.0,
            name=name or str(meta.get("name", "network")),
            attribution=attribution
            if attribution is not None
            else str(meta.get("attribution", "")),
            grid=meta.get("grid") if trusted else None,
            edge_data=edge_data,
            oneway=oneway,
            weight=str(meta.get("weight", "length")),
            unit=str(meta.get("unit", "")),
            simplified=meta.get("simplified") is True,
        )

    def to_gdfs(
        self, *, nodes: bool = True, edges: bool = True
    ) -> tuple[gpd.GeoDataFrame, gpd.GeoDataFrame] | gpd.GeoDataFrame:
        """Return the network as node and edge GeoDataFrames, osmnx's ``graph_to_gdfs`` style.

        - nodes: indexed by ``osmid`` (the source ids) when the network has them, else by
          ``node`` (``0..N-1``), in node order; columns ``x``, ``y`` and point ``geometry``.
        - edges: indexed by ``(u, v, key)`` (node ids as in the nodes' index, ``key``
          numbering parallel edges from 0), one row per edge in edge order; the
          source attributes (:attr:`edge_data`) when the network carries them, a boolean
          ``oneway`` (``u → v`` only) when it is :attr:`directed`, ``length`` (the weight) and
          the real ``geometry`` oriented from ``u`` to ``v`` (straight segments otherwise).

        Both have the network's CRS; their ``attrs["oopgis"]`` record the name, attribution,
        heuristic, lattice layout, direction, weight, unit and :attr:`simplified` for
        :meth:`from_gdfs`.

        Parameters
        ----------
        nodes, edges : bool
            Which frames to return.

        Returns
        -------
        geopandas.GeoDataFrame or tuple of geopandas.GeoDataFrame
            ``(nodes, edges)``, or the one asked for.
        """
        import geopandas as gpd

        if not (nodes or edges):
            msg = "to_gdfs needs nodes=True, edges=True or both"
            raise InvalidParameterError(msg)
        ids = self.node_ids if self.node_ids is not None else np.arange(self.n_nodes)
        meta = {
            "name": self.name,
            "attribution": self.attribution,
            "heuristic": self.heuristic,
            "spacing": self.spacing,
            "grid": self.grid,
            "fingerprint": _fingerprint(self.xy, self.edges),
            "directed": self.directed,
            "weight": self.weight,
            "unit": self.unit,
            "simplified": self.simplified,
        }
        frames = []
        if nodes:
            index = pd.Index(ids, name="osmid" if self.node_ids is not None else "node")
            geom = gpd.GeoSeries(shapely.points(self.xy), index=index, crs=self.crs)
            gdf = gpd.GeoDataFrame(
                {"x": self.xy[:, 0], "y": self.xy[:, 1]}, index=index, geometry=geom, crs=self.crs
            )
            gdf.attrs["oopgis"] = dict(meta)
            frames.append(gdf)
        if edges:
            key = pd.DataFrame(self.edges).groupby([0, 1], sort=False).cumcount().to_numpy()
            index = pd.MultiIndex.from_arrays(
                [ids[self.edges[:, 0]], ids[self.edges[:, 1]], key], names=["u", "v", "key"]
            )
            cols: dict[str, Any] = {}
            if self.edge_data is not None:
                cols = {c: self.edge_data[c].to_numpy() for c in self.edge_data.columns}
            if self.oneway is not None:
                cols["oneway"] = self.oneway  # the routing's direction, over any source field
            cols["length"] = self.length
            geom = gpd.GeoSeries(self.edge_geometries(), index=index, crs=self.crs)
            gdf = gpd.GeoDataFrame(cols, index=index, geometry=geom, crs=self.crs)
            gdf.attrs["oopgis"] = dict(meta)
            frames.append(gdf)
        return frames[0] if len(frames) == 1 else (frames[0], frames[1])

    def to_osmnx(self, *, bidirectional: bool = True) -> nx.MultiDiGraph:
        """Return the network as an osmnx-style :class:`networkx.MultiDiGraph`.

        What osmnx functions expect of a graph (``osmnx.convert.validate_graph``, the routing,
        speed, simplification, statistics, projection and GraphML functions):

        - graph attributes ``crs`` (the network's), ``name``, ``attribution`` when there is
          one, and ``simplified=True`` for a :attr:`simplified` network, so that
          ``osmnx.simplify_graph`` refuses to simplify it again as it does osmnx's own graphs;
        - nodes keyed by their source ids (OSM node ids; ``0..N-1`` without ids; the
          midpoints that split parallel edges keep their negative ids) with ``x``/``y`` in
          the network's CRS and ``street_count`` (osmnx's count of the undirected street
          segments meeting there, over the arcs of this graph);
        - arcs keyed ``(u, v, key)`` carrying the source attributes (:attr:`edge_data`,
          without empty values; OSM ``osmid``, ``highway``... as osmnx gives them, merged
          values as lists), ``length`` in metres, ``oneway``, and for real shapes
          ``geometry`` running from ``u`` to ``v``. The reverse arc of a two-way edge has
          the reversed geometry and its ``reversed`` flag negated (element by element for
          a list). A travel-time network (:attr:`weight`) gives ``length`` (the shape's
          length in metres) and ``travel_time`` (its weight, seconds) beside its
          ``speed_kph``.

        Parameters
        ----------
        bidirectional : bool
            Give each two-way edge both arcs (``u → v`` and ``v → u``), as osmnx stores
            two-way streets; ``False``: one arc each. One-way edges of a :attr:`directed`
            network always give their one arc (with ``oneway=True``); an undirected
            network's edges are all two-way, whatever their source ``oneway`` says.

        Returns
        -------
        networkx.MultiDiGraph
        """
        G = nx.MultiDiGraph(crs=self.crs, name=self.name)
        if self.attribution:
            G.graph["attribution"] = self.attribution
        if self.simplified:
            G.graph["simplified"] = True
        ids = [
            _py(v) for v in (self.node_ids if self.node_ids is not None else range(self.n_nodes))
        ]
        G.add_nodes_from(
            (ids[i], {"x": float(p[0]), "y": float(p[1])}) for i, p in enumerate(self.xy)
        )
        rows = self.edge_data.to_dict("records") if self.edge_data is not None else None
        timed = self.weight == "travel_time"
        metres = shapely.length(self.edge_geometries()) if timed else self.length
        for e, (a, b) in enumerate(self.edges):
            data = {} if rows is None else {k: v for k, v in rows[e].items() if not _missing(v)}
            data["length"] = float(metres[e])
            if timed:
                data["travel_time"] = float(self.length[e])
            if self.oneway is not None:
                data["oneway"] = bool(self.oneway[e])
            if self.geometry is not None:
                data["geometry"] = self.geometry[e]
            G.add_edge(ids[a], ids[b], **data)
            if bidirectional and not (self.oneway is not None and self.oneway[e]):
                back = dict(data)
                if "reversed" in back:
                    back["reversed"] = _negated(back["reversed"])
                if self.geometry is not None:
                    back["geometry"] = self.geometry[e].reverse()
                G.add_edge(ids[b], ids[a], **back)
        nx.set_node_attributes(G, _street_counts(G), name="street_count")
        return G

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
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import dijkstra

        n = self.n_nodes
        for name, v in (("source", source), ("target", target)):
            if not 0 <= int(v) < n:
                msg = f"{name} = {v} is not a node of {self.name!r} (0..{n - 1})"
                raise NetworkError(msg)
        # one entry per (row, column): the shortest of parallel edges (CSR keys ascend)
        src = np.repeat(np.arange(n, dtype=np.int64), np.diff(self.indptr))
        keys = src * n + self.indices
        first = np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]])
        weight = np.minimum.reduceat(self.length[self.adj_edge], first)
        graph = csr_matrix((weight, (src[first], self.indices[first])), shape=(n, n))
        # directed=True: the CSR rows hold exactly the allowed arcs (both, when undirected)
        dist, pred = dijkstra(graph, directed=True, indices=int(source), return_predecessors=True)
        if not np.isfinite(dist[int(target)]):
            msg = f"target node {target} cannot be reached from source node {source}"
            raise NetworkError(msg)
        walk = [int(target)]
        while walk[-1] != int(source):
            walk.append(int(pred[walk[-1]]))
        return np.array(walk[::-1], dtype=np.int64)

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


# -- GeoDataFrame and osmnx helpers ---------------------------------------------------------------
def _graph_edges(
    G: nx.Graph, index: dict, xy: np.ndarray, length: str | None, geometry: str | None
) -> Iterator[tuple[int, int, float, Any, dict]]:
    """Yield ``(i, j, weight, geometry, attributes)`` of every non-loop edge of ``G``.

    The weight is the ``length`` attribute, else the geometry's length, else the straight
    distance between the end nodes.
    """
    for u, v, data in G.edges(data=True):
        i, j = index[u], index[v]
        if i == j:
            continue
        geom = data.get(geometry) if geometry else None
        if length and data.get(length) is not None:
            ell = float(data[length])
        elif geom is not None:
            ell = float(geom.length)
        else:
            ell = float(np.hypot(*(xy[j] - xy[i])))
        yield i, j, ell, geom, data


def _undirected_edges(
    G: nx.Graph, index: dict, xy: np.ndarray, length: str | None, geometry: str | None
) -> dict[tuple[int, int], tuple[float, Any, dict]]:
    """Return the shortest edge between each node pair, keyed ``(lo, hi)``, oriented lo → hi."""
    best: dict[tuple[int, int], tuple[float, Any, dict]] = {}
    for i, j, ell, geom, data in _graph_edges(G, index, xy, length, geometry):
        key = (i, j) if i < j else (j, i)
        if geom is not None:
            geom = _orient(geom, xy[key[0]], xy[key[1]])
        if key not in best or ell < best[key][0]:
            best[key] = (ell, geom, data)
    return best


def _directed_arcs(
    G: nx.Graph, index: dict, xy: np.ndarray, length: str | None, geometry: str | None
) -> tuple[dict[tuple[int, int], tuple[float, Any, dict]], dict[tuple[int, int], bool]]:
    """Return the shortest arc of each direction of ``G``, two-way edges where they agree.

    Returns the kept edges (``(i, j)`` → weight, geometry oriented ``i → j``, attributes) and
    their one-way flags.
    """
    arcs: dict[tuple[int, int], tuple[float, Any, dict]] = {}
    for i, j, ell, geom, data in _graph_edges(G, index, xy, length, geometry):
        if geom is not None:
            geom = _orient(geom, xy[i], xy[j])
        for key in ((i, j),) if G.is_directed() else ((i, j), (j, i)):
            g = geom if key == (i, j) or geom is None else geom.reverse()
            if key not in arcs or ell < arcs[key][0]:
                arcs[key] = (ell, g, data)
    best: dict[tuple[int, int], tuple[float, Any, dict]] = {}
    oneway: dict[tuple[int, int], bool] = {}
    for (i, j), arc in arcs.items():
        back = arcs.get((j, i))
        if back is not None and i > j:
            continue  # a two-way pair was merged from (j, i), or (j, i) stands alone
        two_way = back is not None and back[0] == arc[0] and _same_shape(arc[1], back[1])
        best[(i, j)] = arc
        oneway[(i, j)] = not two_way
        if back is not None and not two_way:
            best[(j, i)] = back
            oneway[(j, i)] = True
    return best, oneway


def _same_shape(a: Any, b: Any) -> bool:
    """Whether two geometries (or ``None`` straight segments) are one shape, reversed."""
    if a is None or b is None:
        return a is None and b is None
    return bool(shapely.equals_exact(a, b.reverse(), tolerance=1e-6))


def _add_lighter(G: nx.DiGraph, u: Any, v: Any, data: dict) -> None:
    """Add arc ``u → v`` unless a lighter (or equal, earlier) one is already there."""
    old = G.get_edge_data(u, v)
    if old is None or data["length"] < old["length"]:
        G.add_edge(u, v, **data)


def _from_osmnx_undirected(G: nx.MultiDiGraph, crs: Any, name: str, attribution: str) -> Network:
    """Undirected conversion of a projected osmnx graph (see :meth:`Network.from_osmnx`)."""
    xy = {n: (float(d["x"]), float(d["y"])) for n, d in G.nodes(data=True)}
    position = {n: i for i, n in enumerate(xy)}
    H = nx.Graph(crs=crs)
    H.add_nodes_from((n, {"x": p[0], "y": p[1]}) for n, p in xy.items())
    new_id = -1
    # the attributes describe u -> v; an edge is stored from its node placed first (a split
    # edge's midpoint comes after every node), so (v, midpoint) is stored against it
    for (u, v), found in _osmnx_pairs(G, xy).items():
        lines = sorted(
            ((shapely.LineString(c), data) for c, data in found), key=lambda g: g[0].length
        )
        data = _along(lines[0][1], position[u] < position[v])
        H.add_edge(u, v, **{**data, "geometry": lines[0][0]})
        for line, data in lines[1:]:
            mid = line.interpolate(0.5, normalized=True)
            H.add_node(new_id, x=mid.x, y=mid.y)
            first = shapely.ops.substring(line, 0.0, 0.5, normalized=True)
            second = shapely.ops.substring(line, 0.5, 1.0, normalized=True)
            H.add_edge(u, new_id, **{**data, "geometry": first})
            H.add_edge(new_id, v, **{**_along(data, False), "geometry": second})
            new_id -= 1
    return Network.from_networkx(
        H, length=None, crs=crs, name=name, attribution=attribution, attributes=True
    )


def _from_osmnx_directed(G: nx.MultiDiGraph, crs: Any, name: str, attribution: str) -> Network:
    """Directed conversion of a projected osmnx graph (see :meth:`Network.from_osmnx`).

    Each distinct shape between two nodes is one edge: two-way when the graph has it in both
    directions, else one-way along its one direction (ends and geometry so oriented).
    """
    xy = {n: (float(d["x"]), float(d["y"])) for n, d in G.nodes(data=True)}
    nodes = list(G.nodes)
    extra: list[tuple[Any, float, float]] = []  # midpoint nodes of split parallel edges
    rows: list[tuple[Any, Any, np.ndarray, dict, bool]] = []  # u, v, coords, attrs, oneway
    new_id = -1
    for (u, v), found in _osmnx_shapes(G, xy).items():
        found = sorted(found, key=lambda f: shapely.LineString(f[0]).length)
        for j, (coords, data, fwd, back) in enumerate(found):
            a, b = u, v
            if not fwd:  # only v -> u: store it along its direction
                a, b, coords = v, u, coords[::-1]
            data = _along(data, fwd)  # the attributes describe u -> v
            one = not (fwd and back)
            if j == 0:
                rows.append((a, b, coords, data, one))
                continue
            line = shapely.LineString(coords)
            mid = line.interpolate(0.5, normalized=True)
            extra.append((new_id, mid.x, mid.y))
            first = shapely.ops.substring(line, 0.0, 0.5, normalized=True)
            second = shapely.ops.substring(line, 0.5, 1.0, normalized=True)
            rows.append((a, new_id, shapely.get_coordinates(first), data, one))
            rows.append((new_id, b, shapely.get_coordinates(second), data, one))
            new_id -= 1
    ids = nodes + [e[0] for e in extra]
    index = {node: i for i, node in enumerate(ids)}
    pts = np.array([xy[n] for n in nodes] + [(x, y) for _, x, y in extra], dtype=np.float64)
    pair = np.array([(index[a], index[b]) for a, b, *_ in rows], dtype=np.int64).reshape(-1, 2)
    # edge order as the undirected conversion's: by (smaller, larger) node index
    order = np.lexsort((pair.max(axis=1), pair.min(axis=1))) if len(pair) else np.zeros(0, int)
    rows = [rows[i] for i in order]
    pair = pair[order]
    geoms = np.empty(len(rows), dtype=object)
    for e, (_, _, coords, _, _) in enumerate(rows):
        c = np.array(coords, dtype=np.float64)
        c[0], c[-1] = pts[pair[e, 0]], pts[pair[e, 1]]
        geoms[e] = shapely.LineString(c)
    # the attributes say the routing's direction (osmnx's own oneway may differ: reversed ways)
    data_rows = [{**r[3], "oneway": bool(r[4])} for r in rows]
    return Network.from_arrays(
        pts,
        pair,
        crs=crs,
        geometry=geoms,
        node_ids=np.asarray(ids, dtype=np.int64 if _all_int(ids) else object),
        name=name,
        attribution=attribution,
        edge_data=(
            pd.DataFrame(data_rows, index=pd.RangeIndex(len(rows))) if any(data_rows) else None
        ),
        oneway=np.array([r[4] for r in rows], dtype=bool),
    )


def _osmnx_shapes(
    G: nx.MultiDiGraph, xy: dict
) -> dict[tuple, list[tuple[np.ndarray, dict, bool, bool]]]:
    """Distinct shapes of each node pair ``(u, v)`` (ranked ends) and the directions met.

    Each entry: coordinates running ``u → v``, the first arc's attributes as those of the arc
    ``u → v`` (osmnx's ``reversed`` negated when that first arc runs ``v → u``), whether the
    graph has the shape ``u → v`` and whether ``v → u``.
    """
    pairs: dict[tuple, list[list[Any]]] = {}
    for u, v, data in G.edges(data=True):
        if u == v:
            continue
        geom = data.get("geometry")
        coords = (
            np.asarray(geom.coords, dtype=np.float64)
            if geom is not None
            else np.array([xy[u], xy[v]], dtype=np.float64)
        )
        forward = True
        if _rank(u) > _rank(v):
            u, v, coords, forward = v, u, coords[::-1], False
        coords = coords.copy()
        coords[0], coords[-1] = xy[u], xy[v]
        known = pairs.setdefault((u, v), [])
        for item in known:
            c = item[0]
            if len(c) == len(coords) and np.allclose(c, coords, atol=1e-6):
                item[2 if forward else 3] = True
                break
        else:
            attrs = {k: val for k, val in data.items() if k not in ("geometry", "length")}
            known.append([coords, _along(attrs, forward), forward, not forward])
    return {k: [(c, a, f, b) for c, a, f, b in v] for k, v in pairs.items()}


def _with_speeds(G: nx.MultiDiGraph) -> nx.MultiDiGraph:
    """Return ``G`` with ``speed_kph`` on every arc (osmnx ``add_edge_speeds`` on a copy)."""
    if all(d.get("speed_kph") is not None for _, _, d in G.edges(data=True)):
        return G
    osmnx = require("osmnx", extra="osm", feature="travel times (--weight travel_time)")

    try:
        return osmnx.add_edge_speeds(G.copy())
    except (ValueError, KeyError) as exc:
        msg = (
            f"cannot give the streets travel times ({exc}); add speeds first, e.g. "
            "osmnx.add_edge_speeds(G, hwy_speeds={...}, fallback=30)"
        )
        raise NetworkError(msg) from None


def _travel_times(net: Network) -> Network:
    """Return ``net`` weighted by travel time: length (m) over ``speed_kph``, in seconds."""
    import dataclasses

    data = net.edge_data
    speed = None if data is None or "speed_kph" not in data else data["speed_kph"]
    kph = pd.to_numeric(speed, errors="coerce").to_numpy(np.float64) if speed is not None else None
    if kph is None or not (np.isfinite(kph).all() and (kph > 0).all()):
        bad = net.n_edges if kph is None else int((~(np.isfinite(kph) & (kph > 0))).sum())
        msg = (
            f"{bad} edges of network {net.name!r} have no speed (speed_kph) for travel times "
            "(ways without a highway type?): choose a network type (e.g. drive) or add "
            "speeds first (osmnx.add_edge_speeds(G, hwy_speeds=..., fallback=...))"
        )
        raise NetworkError(msg)
    return dataclasses.replace(
        net, length=net.length / (kph / 3.6), weight="travel_time", unit="s", heuristic="none"
    )


def _py(value: Any) -> Any:
    """Return a numpy scalar as the Python scalar (networkx node keys)."""
    return value.item() if isinstance(value, np.generic) else value


def _along(attrs: dict, forward: bool) -> dict:
    """Return an arc's attributes, or those of its opposite arc (``reversed`` negated)."""
    if forward or "reversed" not in attrs:
        return attrs
    return {**attrs, "reversed": _negated(attrs["reversed"])}


def _negated(value: Any) -> Any:
    """Return osmnx's ``reversed`` flag of the opposite arc (a merged list: each one negated)."""
    if isinstance(value, list):
        return list({not bool(v) for v in value})  # osmnx merges values as list(set(...))
    if isinstance(value, (bool, np.bool_)):
        return not bool(value)
    return value


def _street_counts(G: nx.MultiDiGraph) -> dict[Any, int]:
    """Return osmnx's ``street_count`` of every node (``osmnx.stats.count_streets_per_node``).

    The undirected street segments meeting at each node: the two arcs of a two-way street
    count once, parallel streets once each, a self-loop once (so twice at its node).
    """
    Gu = G.to_undirected(reciprocal=False, as_view=True)
    loops = set(nx.selfloop_edges(Gu, keys=False))
    counts: dict[Any, int] = dict.fromkeys(G.nodes, 0)
    for u, v in [e for e in Gu.edges(keys=False) if e not in loops] + list(loops):
        counts[u] += 1
        counts[v] += 1
    return counts


def _missing(value: Any) -> bool:
    """Whether a scalar attribute value is absent (None or NaN); lists are present."""
    if value is None:
        return True
    return isinstance(value, float) and np.isnan(value)


def _fingerprint(xy: np.ndarray, edges: np.ndarray) -> str:
    """Return a digest of the node coordinates and edges (is a frame still the network?)."""
    import hashlib

    h = hashlib.sha256(np.ascontiguousarray(xy, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(edges, dtype=np.int64).tobytes())
    return h.hexdigest()


def _osmnx_pairs(G: nx.MultiDiGraph, xy: dict) -> dict[tuple, list[tuple[np.ndarray, dict]]]:
    """Distinct shapes (and the first arc's attributes) of each undirected node pair of ``G``."""
    return {k: [(c, a) for c, a, _, _ in v] for k, v in _osmnx_shapes(G, xy).items()}


def _rank(node: Any) -> tuple:
    return (0, node) if isinstance(node, (int, np.integer)) else (1, str(node))


def _frames_crs(nodes: Any, edges: Any) -> pyproj.CRS | None:
    """Return the common CRS of two GeoDataFrames; raise a CRSError naming both."""
    import geopandas as gpd

    for what, frame in (("nodes", nodes), ("edges", edges)):
        if not isinstance(frame, gpd.GeoDataFrame):
            msg = f"{what} must be a geopandas.GeoDataFrame, got {type(frame).__name__}"
            raise NetworkError(msg)
    # GeoPackage's undefined SRSs (a local frame) read back as "Undefined Cartesian SRS"
    a, b = (
        None if c is None or c.name.startswith("Undefined") else c
        for c in (as_crs(nodes.crs), as_crs(edges.crs))
    )
    if (a is None) != (b is None) or (a is not None and b is not None and not a.equals(b)):
        na = a.name if a is not None else "local frame"
        nb = b.name if b is not None else "local frame"
        msg = f"the nodes CRS ({na}) differs from the edges CRS ({nb})"
        raise CRSError(msg)
    return a


def _node_xy(nodes: Any, *, use_columns: bool) -> np.ndarray:
    """``(N, 2)`` node coordinates: the ``x``/``y`` columns, else the point geometries."""
    if use_columns and {"x", "y"} <= set(nodes.columns):
        return np.column_stack([nodes["x"].to_numpy(np.float64), nodes["y"].to_numpy(np.float64)])
    geom = nodes.geometry.to_numpy()
    if len(geom) and not (shapely.get_type_id(geom) == 0).all():
        msg = "the nodes GeoDataFrame needs x/y columns or point geometries"
        raise NetworkError(msg)
    return shapely.get_coordinates(geom).reshape(-1, 2)


def _edge_ends(edges: Any, end: str) -> np.ndarray:
    """Return the ``u`` or ``v`` node ids of an edges frame: a column, else an index level."""
    if end in edges.columns:
        return edges[end].to_numpy()
    if end in (edges.index.names or []):
        return edges.index.get_level_values(end).to_numpy()
    msg = f"the edges GeoDataFrame has no {end!r} column or index level"
    raise NetworkError(msg)


def _edge_geometry(edges: Any, xy: np.ndarray, pair: np.ndarray) -> np.ndarray | None:
    """Edge shapes oriented along ``pair``; ``None`` when every one is the straight segment."""
    geom = np.asarray(edges.geometry.to_numpy(), dtype=object)
    straight = shapely.linestrings(np.stack([xy[pair[:, 0]], xy[pair[:, 1]]], axis=1))
    absent = shapely.is_missing(geom) | shapely.is_empty(geom)
    geom = np.where(absent, straight, geom)
    if len(geom) and not (shapely.get_type_id(geom) == 1).all():
        msg = "edge geometries must be LineStrings"
        raise NetworkError(msg)
    if not len(geom) or bool(shapely.equals_exact(geom, straight, tolerance=0.0).all()):
        return None
    first = shapely.get_coordinates(shapely.get_point(geom, 0))
    flip = ~np.all(first == xy[pair[:, 0]], axis=1)
    if flip.any():
        geom[flip] = [
            _orient(g, xy[a], xy[b]) for g, (a, b) in zip(geom[flip], pair[flip], strict=True)
        ]
    return geom


def _edge_array(edges) -> np.ndarray:
    """``(E, 2)`` int64 node pairs; refuses other shapes and non-integer indices."""
    arr = np.asarray(edges)
    if arr.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        msg = f"edges must have shape (E, 2), got {arr.shape}"
        raise NetworkError(msg)
    if not np.issubdtype(arr.dtype, np.integer):
        if not (np.issubdtype(arr.dtype, np.floating) and np.isfinite(arr).all()):
            msg = f"edges must hold integer node indices, got dtype {arr.dtype}"
            raise NetworkError(msg)
        if not np.array_equal(arr, np.round(arr)):
            msg = "edges must hold integer node indices, got fractional values"
            raise NetworkError(msg)
    return arr.astype(np.int64)


def _orient(geom, start: np.ndarray, end: np.ndarray):
    """Return ``geom`` running from the end nearer ``start`` to the one nearer ``end``."""
    coords = np.asarray(geom.coords)
    forward = np.hypot(*(coords[0] - start)) + np.hypot(*(coords[-1] - end))
    backward = np.hypot(*(coords[0] - end)) + np.hypot(*(coords[-1] - start))
    return geom.reverse() if backward < forward else geom


def _all_int(values: list) -> bool:
    return all(isinstance(v, (int, np.integer)) for v in values)


def _csr(
    n: int, edges: np.ndarray, oneway: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR adjacency of the allowed arcs, neighbours sorted ascending (the documented scan order).

    Every edge gives its arc ``edges[e, 0] → edges[e, 1]``; the reverse arc too unless
    ``oneway[e]`` (``None``: undirected, every edge both arcs).
    """
    e = len(edges)
    back = np.arange(e) if oneway is None else np.flatnonzero(~oneway)
    src = np.concatenate([edges[:, 0], edges[back, 1]])
    dst = np.concatenate([edges[:, 1], edges[back, 0]])
    eid = np.concatenate([np.arange(e), back]).astype(np.int64)
    order = np.lexsort((eid, dst, src))
    src, dst, eid = src[order], dst[order], eid[order]
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.add.at(indptr, src + 1, 1)
    np.cumsum(indptr, out=indptr)
    for arr in (indptr, dst, eid):
        arr.setflags(write=False)
    return indptr, np.ascontiguousarray(dst), np.ascontiguousarray(eid)


def _oneway_array(oneway: Any, n_edges: int, *, name: str = "oneway") -> np.ndarray | None:
    """``(E,)`` read-only bool flags per edge (one-way, connector), or ``None`` (none)."""
    if oneway is None:
        return None
    arr = np.asarray(oneway)
    if arr.shape != (n_edges,):
        msg = f"{name} has shape {arr.shape} for {n_edges} edges"
        raise NetworkError(msg)
    if arr.dtype != np.bool_:
        if not (np.issubdtype(arr.dtype, np.integer) and np.isin(arr, (0, 1)).all()):
            msg = f"{name} must hold booleans, got dtype {arr.dtype}"
            raise NetworkError(msg)
    arr = np.ascontiguousarray(arr, dtype=np.bool_)
    arr.setflags(write=False)
    return arr


def oneway_flags(values: Any) -> np.ndarray:
    """Direction of one-way field values: 1 along the line, -1 against it, 0 two-way.

    ``yes``, ``true``, ``1``, ``t``, ``y`` (any case, booleans too) mean one-way along the
    digitised direction; ``-1`` and ``reverse`` against it; anything else (``no``, missing...)
    two-way.

    Parameters
    ----------
    values : array_like
        The field's values.

    Returns
    -------
    numpy.ndarray
        ``int8`` codes, one per value.
    """
    text = pd.Series(np.asarray(values, dtype=object)).map(_oneway_text)
    out = np.zeros(len(text), dtype=np.int8)
    out[text.isin(_FORWARD).to_numpy()] = 1
    out[text.isin(_BACKWARD).to_numpy()] = -1
    return out


def _oneway_text(value: Any) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (list, tuple)) or _missing(value):
        return ""
    if isinstance(value, (float, np.floating)) and float(value).is_integer():
        value = int(value)
    return str(value).strip().lower()
