"""Networks to and from networkx and osmnx graphs (osmnx's own, projected, with speeds)."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import shapely
import shapely.ops

from .._crs import as_crs
from .._optional import require
from ..errors import InvalidParameterError, NetworkError
from .core import OSM_ATTRIBUTION, WEIGHTS, Network, _missing, _orient

if TYPE_CHECKING:
    import networkx as nx  # imported where a conversion runs

__all__ = [
    "from_networkx",
    "from_osmnx",
    "merged_values",
    "to_networkx",
    "to_osmnx",
    "travel_times",
]


# mirrors networkx/osmnx converters: attribute keys (x, y, length, geometry) by keyword
def from_networkx(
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
    return Network.from_arrays(
        xy,
        edges,
        length=lengths,
        crs=crs if crs is not None else G.graph.get("crs"),
        geometry=geom_arr,
        node_ids=np.asarray(nodes, dtype=object if not _all_int(nodes) else np.int64),
        name=name or str(G.graph.get("name", "network")),
        attribution=attribution if attribution is not None else str(G.graph.get("attribution", "")),
        heuristic=heuristic,
        edge_data=edge_data,
        oneway=None if oneway is None else np.array([oneway[k] for k in keys], dtype=bool),
        weight=weight,
    )


def to_networkx(network: Network) -> nx.Graph:
    """Return the network as a :class:`networkx.Graph`, or a :class:`networkx.DiGraph`.

    Nodes are the source node ids (or ``0..N-1``) with ``x``/``y`` attributes; edges carry
    ``length`` (the weight, :attr:`length`), ``edge`` (the edge index here) and ``geometry``
    when present. A :attr:`directed` network gives a DiGraph with the allowed arcs (both
    arcs of a two-way edge, the reverse with the reversed geometry); between two nodes
    the lightest of parallel edges is kept. An undirected network gives a Graph (of
    parallel edges, the last one).
    """
    import networkx as nx

    directed = network.directed
    G: nx.Graph = (
        nx.DiGraph(crs=network.crs, name=network.name)
        if directed
        else nx.Graph(crs=network.crs, name=network.name)
    )
    ids = network.node_ids if network.node_ids is not None else np.arange(network.n_nodes)
    G.add_nodes_from(
        (ids[i].item() if hasattr(ids[i], "item") else ids[i], {"x": float(px), "y": float(py)})
        for i, (px, py) in enumerate(network.xy)
    )
    for e, (a, b) in enumerate(network.edges):
        data: dict[str, Any] = {"length": float(network.length[e]), "edge": e}
        if network.geometry is not None:
            data["geometry"] = network.geometry[e]
        ua = ids[a].item() if hasattr(ids[a], "item") else ids[a]
        ub = ids[b].item() if hasattr(ids[b], "item") else ids[b]
        if not directed:
            G.add_edge(ua, ub, **data)
            continue
        _add_lighter(G, ua, ub, data)
        assert network.oneway is not None  # directed
        if not network.oneway[e]:
            if network.geometry is not None:
                data = {**data, "geometry": network.geometry[e].reverse()}
            _add_lighter(G, ub, ua, data)
    return G


def from_osmnx(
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
    if net.edge_data is not None:
        net = dataclasses.replace(net, edge_data=_merged_in_order(net.edge_data))
    if weight == "travel_time":
        net = travel_times(net)
    return net


def merged_values(values: Iterable[Any]) -> list[Any]:
    """Return the distinct values of a merged edge attribute in one order, whatever the run.

    osmnx's simplification keeps ``list(set(values))``, whose order for strings changes
    with each process's hash seed (``PYTHONHASHSEED``), so a GeoPackage's ``highway`` or
    ``name`` lists would differ between two runs of one command. Numbers and text sort by
    value, anything else by its ``repr``.

    Parameters
    ----------
    values : iterable
        The values of the edges merged into one (hashable).

    Returns
    -------
    list
        The distinct values, sorted.
    """
    return sorted(set(values), key=_value_order)


def _value_order(value: Any) -> tuple[str, Any]:
    """Sort key of :func:`merged_values`: kind first, then the value (or its ``repr``)."""
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        return (type(value).__name__, repr(value))
    return ("number", value) if not isinstance(value, str) else ("str", value)


def _merged_in_order(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with every list value in :func:`merged_values` order (osmnx graphs)."""
    out = frame.copy()
    for column in out.columns:
        if out[column].dtype == object:
            out[column] = out[column].map(lambda v: merged_values(v) if isinstance(v, list) else v)
    return out


def to_osmnx(network: Network, *, bidirectional: bool = True) -> nx.MultiDiGraph:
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
    import networkx as nx

    G = nx.MultiDiGraph(crs=network.crs, name=network.name)
    if network.attribution:
        G.graph["attribution"] = network.attribution
    if network.simplified:
        G.graph["simplified"] = True
    ids = [
        _py(v)
        for v in (network.node_ids if network.node_ids is not None else range(network.n_nodes))
    ]
    G.add_nodes_from(
        (ids[i], {"x": float(p[0]), "y": float(p[1])}) for i, p in enumerate(network.xy)
    )
    rows = network.edge_data.to_dict("records") if network.edge_data is not None else None
    timed = network.weight == "travel_time"
    metres = shapely.length(network.edge_geometries()) if timed else network.length
    for e, (a, b) in enumerate(network.edges):
        data = {} if rows is None else {k: v for k, v in rows[e].items() if not _missing(v)}
        data["length"] = float(metres[e])
        if timed:
            data["travel_time"] = float(network.length[e])
        if network.oneway is not None:
            data["oneway"] = bool(network.oneway[e])
        if network.geometry is not None:
            data["geometry"] = network.geometry[e]
        G.add_edge(ids[a], ids[b], **data)
        if bidirectional and not (network.oneway is not None and network.oneway[e]):
            back = dict(data)
            if "reversed" in back:
                back["reversed"] = _negated(back["reversed"])
            if network.geometry is not None:
                back["geometry"] = network.geometry[e].reverse()
            G.add_edge(ids[b], ids[a], **back)
    nx.set_node_attributes(G, _street_counts(G), name="street_count")
    return G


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
    import networkx as nx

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


def travel_times(net: Network) -> Network:
    """Return the network weighted by travel time: each length (m) over its ``speed_kph``.

    The speeds are the ``speed_kph`` column of :attr:`~oopgis.network.Network.edge_data`
    (osmnx's ``add_edge_speeds``); lengths become seconds, the unit ``"s"`` and the A*
    heuristic ``"none"`` (straight-line metres bound no travel time).

    Parameters
    ----------
    net : Network
        A network weighted by length in metres, with ``speed_kph`` edge data.

    Returns
    -------
    Network

    Raises
    ------
    oopgis.errors.NetworkError
        Some edges lack a finite positive speed (or the network has no ``speed_kph``).
    """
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
    import networkx as nx

    Gu = G.to_undirected(reciprocal=False, as_view=True)
    loops = set(nx.selfloop_edges(Gu, keys=False))
    counts: dict[Any, int] = dict.fromkeys(G.nodes, 0)
    for u, v in [e for e in Gu.edges(keys=False) if e not in loops] + list(loops):
        counts[u] += 1
        counts[v] += 1
    return counts


def _osmnx_pairs(G: nx.MultiDiGraph, xy: dict) -> dict[tuple, list[tuple[np.ndarray, dict]]]:
    """Distinct shapes (and the first arc's attributes) of each undirected node pair of ``G``."""
    return {k: [(c, a) for c, a, _, _ in v] for k, v in _osmnx_shapes(G, xy).items()}


def _rank(node: Any) -> tuple:
    return (0, node) if isinstance(node, (int, np.integer)) else (1, str(node))


def _all_int(values: list) -> bool:
    return all(isinstance(v, (int, np.integer)) for v in values)
