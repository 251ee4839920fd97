"""osmnx's own functions on ``Network.to_osmnx()`` of every shipped OSM city extract.

Routing, speeds and travel times, simplification, statistics, projection and GraphML, each
checked against oopgis's own answer, and the graph's attributes against osmnx's own graph of
the same file. No network access: the extracts are in ``data/osm``.
"""

from __future__ import annotations

import bz2
import warnings

import networkx as nx
import numpy as np
import pandas as pd
import pytest
import shapely
from helpers import data_file

from oopgis.errors import NetworkError
from oopgis.network import Network
from oopgis.obstacles import ObstacleField
from oopgis.policies import reset_disambiguation
from oopgis.sources import cache, osm

ox = pytest.importorskip("osmnx")

#: the shipped city extracts (data/osm), smallest first; Helsinki is the large one
CITIES = ("west-oakland", "aguascalientes", "helsinki")
#: the extracts whose osmnx graph (``graph_from_xml``, tens of seconds for Helsinki) is compared
COMPARED = ("west-oakland", "aguascalientes")

_BUILT: dict[tuple, Network] = {}


def _net(city: str, **kw) -> Network:
    """The city's network (built once per option set): by default its street network."""
    kw = {"network_type": "all", **kw}
    key = (city, *sorted(kw.items()))
    if key not in _BUILT:
        _BUILT[key] = osm.network_from_osm_file(data_file(f"osm/{city}.osm.bz2"), **kw)
    return _BUILT[key]


@pytest.fixture(scope="module")
def own_graphs(tmp_path_factory):
    """osmnx's own graph of each compared extract (every way, as ``network_type=None``)."""
    tmp = tmp_path_factory.mktemp("osm")
    graphs = {}
    for city in COMPARED:
        xml = tmp / f"{city}.osm"
        xml.write_bytes(bz2.decompress(data_file(f"osm/{city}.osm.bz2").read_bytes()))
        graphs[city] = ox.graph_from_xml(xml)
    return graphs


def _route_length(G: nx.MultiDiGraph, route: list, weight: str = "length") -> float:
    """Length of an osmnx route: the lightest arc of each step, as osmnx routes."""
    steps = zip(route[:-1], route[1:], strict=True)
    return float(sum(min(d[weight] for d in G[u][v].values()) for u, v in steps))


def _walk_cost(net: Network, walk: np.ndarray) -> float:
    return float(net.length[net.walk_edges(walk)].sum())


def _osm_index(net: Network) -> dict[int, int]:
    return {int(v): i for i, v in enumerate(net.node_ids)}


def _pairs(net: Network, n: int, seed: int) -> np.ndarray:
    """Random pairs of OSM nodes (no split midpoints), as OSM ids."""
    ids = net.node_ids[net.node_ids >= 0]
    return np.random.default_rng(seed).choice(ids, size=(n, 2))


# -- what osmnx expects of a graph ----------------------------------------------------------------
@pytest.mark.parametrize("city", CITIES)
def test_the_graph_is_a_valid_osmnx_graph(city):
    net = _net(city)
    G = net.to_osmnx()
    ox.convert.validate_graph(G, strict=True)  # street_count, int ids, osmid, length, crs
    assert G.graph["simplified"] is True and net.simplified
    assert ox.projection.is_projected(G.graph["crs"]) and net.crs.equals(G.graph["crs"])
    # node keys are the OSM node ids (split midpoints of parallel streets negative)
    assert list(G.nodes) == net.node_ids.tolist()
    assert all(type(n) is int for n in G.nodes)
    assert (net.node_ids > 0).sum() > 0.9 * net.n_nodes
    # street_count is osmnx's own count over these arcs
    assert nx.get_node_attributes(G, "street_count") == ox.stats.count_streets_per_node(G)
    for _, _, d in G.edges(data=True):
        assert isinstance(d["osmid"], (int, list)) and d["highway"] is not None
        assert d["length"] > 0 and d["geometry"].geom_type == "LineString"
        assert isinstance(d["oneway"], bool)
        assert isinstance(d["reversed"], (bool, list))
    # an undirected network: every edge both ways, the reverse arc reversed
    assert G.number_of_edges() == 2 * net.n_edges
    for e in range(0, net.n_edges, 7):
        u, v = net.node_ids[net.edges[e]].tolist()
        fwd, back = G[u][v][0], G[v][u][0]
        if isinstance(fwd["reversed"], bool):
            assert back["reversed"] is not fwd["reversed"]
        assert back["geometry"].equals(fwd["geometry"].reverse())


@pytest.mark.parametrize("city", COMPARED)
def test_the_attributes_are_those_of_osmnx_own_graph(city, own_graphs):
    """Every way of the file (osmnx's ``graph_from_xml``): the arcs that osmnx's graph also has,
    with the same shape, carry osmnx's own attributes, including ``reversed``."""
    H = ox.project_graph(own_graphs[city])
    for directed in (False, True):
        net = _net(city, network_type=None, directed=directed)
        G = net.to_osmnx()
        assert set(H.nodes) == {n for n in G.nodes if n >= 0}  # the same OSM node ids
        compared = 0
        for u, v, d in G.edges(data=True):
            if not H.has_edge(u, v) or H.number_of_edges(u, v) + H.number_of_edges(v, u) > 2:
                continue  # a one-way street walked backwards (undirected), parallel streets
            h = H[u][v][0]
            shape = h.get("geometry", shapely.LineString([(H.nodes[n]["x"], H.nodes[n]["y"])
                                                          for n in (u, v)]))  # fmt: skip
            if not shapely.equals_exact(shape, d["geometry"], tolerance=1e-6):
                continue  # another street between the same two nodes
            compared += 1
            if directed:  # oneway: whether the network has the shape only this way round
                back = G.get_edge_data(v, u) or {}
                twin = any(b["geometry"].equals(d["geometry"].reverse()) for b in back.values())
                assert d["oneway"] is not twin
            for key in set(h) - {"length", "geometry", *(["oneway"] if directed else [])}:
                want, got = h[key], d.get(key)
                if isinstance(want, list):  # merged values: osmnx's list(set(...)) order
                    want, got = sorted(map(str, want)), sorted(map(str, got))
                assert got == want, (u, v, key)
            assert set(d) - set(h) <= {"geometry"}  # nothing invented
            assert d["length"] == pytest.approx(h["length"], rel=5e-3)  # projected vs sphere
        assert compared > 0.9 * net.n_edges


@pytest.mark.parametrize("city", COMPARED)
def test_osmnx_functions_do_what_they_do_on_osmnx_own_graph(city, own_graphs):
    """The same outcome, pass or the same error, on both graphs of every way of the file.

    Ways without a highway tag (railways, areas) are read by osmnx as they are, with no
    ``highway``: osmnx then has no speed for them and ``add_edge_travel_times`` fails on its
    own graph as on oopgis's; choose a network type to keep only streets.
    """
    H = ox.project_graph(own_graphs[city])
    G = _net(city, network_type=None).to_osmnx()

    def outcome(graph, f):
        try:
            f(graph.copy())
        except Exception as exc:  # noqa: BLE001 - the outcome is what is compared
            return type(exc).__name__, str(exc)
        return "ok"

    checks = {
        "add_edge_speeds": ox.add_edge_speeds,
        "add_edge_travel_times": lambda g: ox.add_edge_travel_times(
            ox.add_edge_speeds(g, fallback=30.0)
        ),
        "simplify_graph": ox.simplify_graph,
        "project_graph": lambda g: ox.project_graph(g, to_latlong=True),
    }
    for name, f in checks.items():
        assert outcome(G, f) == outcome(H, f), name
    no_highway = sum("highway" not in d for _, _, d in G.edges(data=True))
    assert (no_highway > 0) == (city == "aguascalientes")
    if no_highway:
        assert outcome(G, checks["add_edge_travel_times"])[0] == "ValueError"


# -- routing ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("city", CITIES)
@pytest.mark.parametrize("directed", [False, True], ids=["streets", "drive-one-way"])
def test_osmnx_routes_are_as_short_as_oopgis_routes(city, directed):
    kw = {"network_type": "drive", "directed": True} if directed else {}
    net = _net(city, **kw)
    G = net.to_osmnx()
    where = _osm_index(net)
    pairs = _pairs(net, 12 if city == "helsinki" else 25, seed=5)
    routed = 0
    for s, t in pairs.tolist():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # osmnx logs unreachable targets
            route = ox.shortest_path(G, s, t, weight="length")
        try:
            walk = net.shortest_path(where[s], where[t])
        except NetworkError:
            assert route is None  # one-way streets: unreachable for both
            continue
        routed += 1
        assert route is not None
        assert route[0] == s and route[-1] == t
        assert _route_length(G, route) == pytest.approx(_walk_cost(net, walk), rel=1e-12)
        if routed <= 3:  # the policy's own router, with no obstacle
            trav = reset_disambiguation(net, ObstacleField.empty(crs=net.crs), where[s], where[t])
            assert trav.status == "reached"
            assert trav.cost == pytest.approx(_walk_cost(net, walk), rel=1e-12)
    assert routed >= len(pairs) // 2


# -- speeds and travel times -----------------------------------------------------------------------
@pytest.mark.parametrize("city", CITIES)
def test_speeds_and_travel_times(city):
    net = _net(city)
    G = net.to_osmnx()
    has_maxspeed = net.edge_data is not None and "maxspeed" in net.edge_data
    if not has_maxspeed:  # as on osmnx's own graph: no tag to average
        with pytest.raises(ValueError, match="maxspeed"):
            ox.add_edge_speeds(G.copy())
    G = ox.add_edge_travel_times(ox.add_edge_speeds(G, fallback=None if has_maxspeed else 30.0))
    kph = np.array([d["speed_kph"] for _, _, d in G.edges(data=True)])
    secs = np.array([d["travel_time"] for _, _, d in G.edges(data=True)])
    metres = np.array([d["length"] for _, _, d in G.edges(data=True)])
    assert np.isfinite(kph).all() and (kph > 0).all()
    np.testing.assert_allclose(secs, metres / (kph / 3.6), rtol=1e-12)
    if not has_maxspeed:
        return
    # oopgis's own travel-time network exports its weights as osmnx's attributes
    timed = _net(city, weight="travel_time")
    T = timed.to_osmnx()
    ox.convert.validate_graph(T, strict=True)
    np.testing.assert_allclose(
        [d["length"] for _, _, d in T.edges(data=True)], metres, rtol=1e-12
    )  # metres, not seconds
    for _, _, d in T.edges(data=True):
        assert d["travel_time"] == pytest.approx(d["length"] / (d["speed_kph"] / 3.6), rel=1e-12)
    where = _osm_index(timed)
    for s, t in _pairs(timed, 5, seed=8).tolist():
        route = ox.shortest_path(T, s, t, weight="travel_time")
        walk = timed.shortest_path(where[s], where[t])
        assert _route_length(T, route, "travel_time") == pytest.approx(
            _walk_cost(timed, walk), rel=1e-12
        )


# -- simplification --------------------------------------------------------------------------------
@pytest.mark.parametrize("city", CITIES)
def test_simplification(city):
    net = _net(city)
    with pytest.raises(ox._errors.GraphSimplificationError, match="already been simplified"):
        ox.simplify_graph(net.to_osmnx())
    # oopgis's unsimplified network (its one-way streets as arcs) simplifies as osmnx's graphs do
    raw = _net(city, simplify=False, directed=True)
    assert not raw.simplified and "simplified" not in raw.to_osmnx().graph
    S = ox.simplify_graph(raw.to_osmnx())
    assert S.graph["simplified"] is True and len(S) < raw.n_nodes
    back = Network.from_osmnx(S, directed=True)
    assert back.simplified
    # every intersection osmnx keeps is one of oopgis's simplified network (oopgis's own keeps
    # more: it splits parallel streets at their midpoints, which osmnx would keep as endpoints)
    kept = set(back.node_ids[back.node_ids >= 0].tolist())
    assert kept <= set(_net(city, directed=True).node_ids.tolist())


# -- statistics ------------------------------------------------------------------------------------
@pytest.mark.parametrize("city", CITIES)
def test_basic_stats(city):
    net = _net(city)
    G = net.to_osmnx()
    stats = ox.stats.basic_stats(G)
    assert (stats["n"], stats["m"]) == (net.n_nodes, 2 * net.n_edges)
    # the undirected streets are the network's edges
    assert stats["street_segment_count"] == net.n_edges
    assert stats["street_length_total"] == pytest.approx(net.length.sum(), rel=1e-12)
    degree = np.bincount(net.edges.ravel(), minlength=net.n_nodes)
    assert stats["intersection_count"] == int((degree > 1).sum())
    assert stats["streets_per_node_avg"] == pytest.approx(degree.mean())


# -- projection ------------------------------------------------------------------------------------
@pytest.mark.parametrize("city", CITIES)
def test_projection_round_trip(city):
    net = _net(city)
    G = net.to_osmnx()
    L = ox.project_graph(G, to_latlong=True)
    assert not ox.projection.is_projected(L.graph["crs"])
    assert L.graph.get("simplified") is True
    P = ox.project_graph(L, to_crs=net.crs)
    xy = np.array([(P.nodes[n]["x"], P.nodes[n]["y"]) for n in G.nodes])
    np.testing.assert_allclose(xy, net.xy, rtol=0, atol=1e-6)
    # oopgis reads the lon/lat graph back into the same network (UTM again; osmnx's projection
    # lists the nodes in another order)
    back = Network.from_osmnx(L)
    assert back.crs.equals(net.crs) and back.simplified
    assert sorted(back.node_ids.tolist()) == sorted(net.node_ids.tolist())
    order = np.argsort(back.node_ids)[np.searchsorted(np.sort(back.node_ids), net.node_ids)]
    np.testing.assert_allclose(back.xy[order], net.xy, rtol=0, atol=1e-6)
    lengths = {tuple(sorted(back.node_ids[e].tolist())): w
               for e, w in zip(back.edges, back.length.tolist(), strict=True)}  # fmt: skip
    for e, w in zip(net.edges, net.length.tolist(), strict=True):
        assert lengths[tuple(sorted(net.node_ids[e].tolist()))] == pytest.approx(w, abs=1e-6)
    assert back.n_edges == net.n_edges


# -- GraphML ---------------------------------------------------------------------------------------
def _same_attributes(a: pd.DataFrame, b: pd.DataFrame, flipped: np.ndarray) -> None:
    """The same values, ``reversed`` negated on the rows stored the other way round."""
    assert list(a.columns) == list(b.columns)
    for col in a.columns:
        for x, y, turn in zip(a[col].tolist(), b[col].tolist(), flipped.tolist(), strict=True):
            if isinstance(x, float) and np.isnan(x):
                assert isinstance(y, float) and np.isnan(y), col
            elif col == "reversed" and turn:
                assert (sorted({not v for v in x}) if isinstance(x, list) else not x) == (
                    sorted(y) if isinstance(y, list) else y
                )
            else:
                assert x == y, col


@pytest.mark.parametrize("city", CITIES)
@pytest.mark.parametrize("directed", [False, True], ids=["streets", "drive-one-way"])
def test_graphml_round_trip(city, directed, tmp_path):
    kw = {"network_type": "drive", "directed": True} if directed else {}
    net = _net(city, **kw)
    path = tmp_path / f"{city}.graphml"
    ox.save_graphml(net.to_osmnx(), path)
    H = ox.load_graphml(path)
    ox.convert.validate_graph(H, strict=True)
    assert H.graph["simplified"] is True
    back = osm.network_from_graphml(path, directed=directed)
    assert back.simplified and back.crs.equals(net.crs) and back.directed == directed
    assert np.array_equal(back.node_ids, net.node_ids)
    np.testing.assert_array_equal(back.xy, net.xy)
    # a two-way edge read back directed runs from its end of smaller id: a split half may turn
    flipped = ~(back.edges == net.edges).all(axis=1)
    assert np.array_equal(np.sort(back.edges[flipped], axis=1), np.sort(net.edges[flipped], axis=1))
    assert flipped.sum() <= (net.node_ids < 0).sum() and not (directed is False and flipped.any())
    np.testing.assert_allclose(back.length, net.length, rtol=1e-12)
    if directed:
        assert np.array_equal(back.oneway, net.oneway) and not net.oneway[flipped].any()
    _same_attributes(back.edge_data, net.edge_data, flipped)


# -- the flag and the ids travel with the network --------------------------------------------------
def test_simplified_flag_and_node_ids_survive_every_path(tmp_path):
    path = data_file("osm/aguascalientes.osm.pbf")
    fast = osm.network_from_osm_file(path, engine="osmium")
    ref = osm.network_from_osm_file(path, engine="osmnx")
    assert fast.simplified and ref.simplified
    assert not osm.network_from_osm_file(path, simplify=False).simplified
    cache.write_network(fast, tmp_path / "net.npz")
    cached, _ = cache.read_network(tmp_path / "net.npz")
    assert cached.simplified and np.array_equal(cached.node_ids, fast.node_ids)
    again = Network.from_gdfs(*fast.to_gdfs())
    assert again.simplified and np.array_equal(again.node_ids, fast.node_ids)
    timed = osm.network_from_osm_file(path, network_type="drive", weight="travel_time")
    assert timed.simplified and timed.weight == "travel_time"
