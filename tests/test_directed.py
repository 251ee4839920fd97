"""Directed routing (one-way streets) and travel-time weights: right answers on real networks."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import geopandas as gpd
import networkx as nx
import numpy as np
import pytest
import shapely
import shapely.affinity
from helpers import data_file, oopgis_json

import oopgis as og
from oopgis.errors import InvalidParameterError, NetworkError
from oopgis.network import Network, oneway_flags
from oopgis.obstacles import ObstacleField
from oopgis.sources import LinesOptions, endpoints, osm
from oopgis.sources.lines import OnewayWarning, network_from_lines

ROOT = Path(__file__).resolve().parents[1]
CRS = "EPSG:32613"
N_PAIRS = 50


# -- fixtures --------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def agu_path():
    return data_file("osm/aguascalientes.osm.bz2")


@pytest.fixture(scope="module")
def drive_graph(agu_path):
    """osmnx's drive graph of the extract, exactly as oopgis converts it (lon/lat)."""
    return osm._read_xml(agu_path, agu_path, "drive", True, False)


@pytest.fixture(scope="module")
def drive(agu_path):
    return osm.network_from_osm_file(agu_path, network_type="drive")


@pytest.fixture(scope="module")
def drive_tt(agu_path):
    return osm.network_from_osm_file(agu_path, network_type="drive", weight="travel_time")


def _pairs(net: Network, G: nx.DiGraph, n: int, seed: int) -> list[tuple[int, int]]:
    """``n`` random (source, target) OSM node pairs with target reachable from source."""
    rng = np.random.default_rng(seed)
    cand = np.flatnonzero(net.node_ids >= 0)
    out: list[tuple[int, int]] = []
    while len(out) < n:
        s, t = (int(v) for v in rng.choice(cand, 2, replace=False))
        if nx.has_path(G, net.node_ids[s].item(), net.node_ids[t].item()):
            out.append((s, t))
    return out


def _rd_cost(net: Network, s: int, t: int) -> og.Traversal:
    trav = og.reset_disambiguation(net, ObstacleField.empty(crs=net.crs), s, t)
    assert trav.status == "reached"
    return trav


def _assert_allowed(net: Network, walk: np.ndarray) -> None:
    """Every step of ``walk`` follows an allowed arc (never a one-way edge backwards)."""
    assert net.oneway is not None
    for a, b in zip(walk[:-1], walk[1:], strict=True):
        ok = [
            e
            for e in range(net.n_edges)
            if (net.edges[e, 0] == a and net.edges[e, 1] == b)
            or (not net.oneway[e] and net.edges[e, 0] == b and net.edges[e, 1] == a)
        ]
        assert ok, f"step {a} -> {b} follows no allowed arc"


# -- (1) OSM drive network, directed, lengths ------------------------------------------------------
def test_drive_networks_are_directed_by_default(drive, agu_path):
    assert drive.directed and drive.oneway.any() and not drive.oneway.all()
    assert drive.weight == "length" and drive.unit == "m" and drive.heuristic == "euclidean"
    undirected = osm.network_from_osm_file(agu_path, network_type="drive", directed=False)
    assert not undirected.directed and undirected.oneway is None
    # the same streets, the same edges: only the one-way arcs are gone
    assert undirected.n_edges == drive.n_edges
    assert len(drive.indices) == 2 * drive.n_edges - int(drive.oneway.sum())
    assert len(undirected.indices) == 2 * undirected.n_edges
    # the geometry of a one-way edge runs along its direction
    first = shapely.get_coordinates(shapely.get_point(drive.geometry, 0))
    np.testing.assert_allclose(first, drive.xy[drive.edges[:, 0]], atol=1e-6)


def test_drive_rd_cost_equals_networkx_directed(drive, drive_graph):
    G = drive.to_networkx()
    assert isinstance(G, nx.DiGraph)
    proj = osm._osmnx().project_graph(drive_graph)
    longer = 0
    for s, t in _pairs(drive, G, N_PAIRS, seed=20261215):
        trav = _rd_cost(drive, s, t)
        _assert_allowed(drive, trav.walk)
        ids = drive.node_ids[s].item(), drive.node_ids[t].item()
        want = nx.shortest_path_length(G, *ids, weight="length")
        assert trav.cost == pytest.approx(want, rel=1e-9)
        osmnx_len = nx.shortest_path_length(drive_graph, *ids, weight="length")
        assert trav.cost == pytest.approx(osmnx_len, rel=5e-3)
        # the projected graph gives the same lengths as the oopgis geometries
        assert nx.shortest_path_length(proj, *ids, weight="length") == pytest.approx(
            osmnx_len, rel=1e-9
        )
        und = nx.shortest_path_length(G.to_undirected(), *ids, weight="length")
        longer += trav.cost > und * (1 + 1e-9)
    assert longer > 0  # one-way streets lengthen some of the routes


def test_directed_endpoints_and_connectivity(drive):
    s, t = endpoints.default_endpoints(drive)
    assert endpoints.reaches(drive, s.node, t.node) and endpoints.reaches(drive, t.node, s.node)
    strong = endpoints.components(drive)
    weak = endpoints.components(drive, strong=False)
    assert strong.max() >= weak.max()
    # a node with no way out (a one-way dead end) reaches nothing else
    out_degree = np.diff(drive.indptr)
    sinks = np.flatnonzero(out_degree == 0)
    if len(sinks):
        with pytest.raises(NetworkError, match="one-way"):
            endpoints.check_connected(drive, int(sinks[0]), s.node)


# -- (2) a one-way street is never walked backwards ------------------------------------------------
def _square(oneway_value: str = "yes", reverse: bool = False, at=(0.0, 0.0)) -> gpd.GeoDataFrame:
    """A 100 m square; its bottom side one-way from (100, 0) to (0, 0).

    ``reverse`` digitises the bottom from (0, 0) to (100, 0) instead (then ``-1`` says the same).
    """
    bottom = [(0, 0), (100, 0)] if reverse else [(100, 0), (0, 0)]
    lines = [
        shapely.LineString(bottom),
        shapely.LineString([(100, 0), (100, 100)]),
        shapely.LineString([(100, 100), (0, 100)]),
        shapely.LineString([(0, 100), (0, 0)]),
    ]
    lines = [shapely.affinity.translate(g, *at) for g in lines]
    return gpd.GeoDataFrame(
        {"oneway": [oneway_value, "no", None, "no"], "speed": [36.0, 18.0, 18.0, 18.0]},
        geometry=lines,
        crs=CRS,
    )


def _node(net: Network, x: float, y: float) -> int:
    return net.nearest_node(x, y)[0]


@pytest.mark.parametrize(("value", "reverse"), [("yes", False), ("-1", True), ("True", False)])
def test_one_way_side_is_not_walked_backwards(value, reverse):
    net = network_from_lines(
        _square(value, reverse), options=LinesOptions(oneway_field="oneway"), directed=True
    )
    assert net.directed and int(net.oneway.sum()) == 1
    s, t = _node(net, 0, 0), _node(net, 100, 0)
    e = int(np.flatnonzero(net.oneway)[0])
    assert tuple(net.edges[e]) == (t, s)  # stored along its direction
    coords = shapely.get_coordinates(net.geometry[e])
    np.testing.assert_allclose(coords[0], net.xy[t])
    undirected = network_from_lines(
        _square(value, reverse), options=LinesOptions(oneway="ignore", oneway_field="oneway")
    )
    assert _rd_cost(undirected, s, t).cost == pytest.approx(100.0)
    trav = _rd_cost(net, s, t)
    assert trav.cost == pytest.approx(300.0)  # around the square
    _assert_allowed(net, trav.walk)
    assert len(trav.walk) == 4  # s, (0, 100), (100, 100), t
    back = _rd_cost(net, t, s)
    assert back.cost == pytest.approx(100.0)  # along the one-way side
    np.testing.assert_array_equal(net.shortest_path(s, t), trav.walk)
    with pytest.raises(InvalidParameterError, match="allowed arc"):
        net.walk_edges(np.array([s, t]))
    net.walk_coordinates(trav.walk)  # follows the real shapes along allowed arcs


def test_undirected_line_layers_still_warn():
    with pytest.warns(OnewayWarning, match="read as two-way"):
        net = network_from_lines(_square(), options=LinesOptions(oneway_field="oneway"))
    assert not net.directed


def test_unknown_one_way_values_are_two_way_with_a_warning():
    with pytest.warns(OnewayWarning, match="no known direction"):
        net = network_from_lines(
            _square("ft"), options=LinesOptions(oneway_field="oneway"), directed=True
        )
    assert net.directed and not net.oneway.any()


def test_oneway_flags():
    got = oneway_flags(["yes", "TRUE", "1", "t", "Y", "-1", "reverse", "no", None, 1.0, -1, True,
                        False, np.nan, "ft"])  # fmt: skip
    np.testing.assert_array_equal(got, [1, 1, 1, 1, 1, -1, -1, 0, 0, 1, -1, 1, 0, 0, 0])


def test_rd_with_disks_on_a_directed_network():
    """A true disk on the one-way side: RD senses it, replans around; both ways are blocked."""
    net = network_from_lines(_square(), options=LinesOptions(oneway_field="oneway"), directed=True)
    s, t = _node(net, 0, 0), _node(net, 100, 0)
    field = ObstacleField(
        centers=np.array([[50.0, 0.0]]),
        radius=np.array([5.0]),
        truth=np.array([True]),
        p=np.array([0.9]),
        cost=np.array([5.0]),
        crs=net.crs,
    )
    trav = og.reset_disambiguation(net, field, t, s)  # along the one-way side first
    assert trav.status == "reached" and trav.n_disambiguations == 1
    assert trav.cost == pytest.approx(5.0 + 300.0)
    _assert_allowed(net, trav.walk)
    # s -> t never uses the side (it is one-way against): no disambiguation, around the square
    trav = og.reset_disambiguation(net, field, s, t)
    assert trav.n_disambiguations == 0 and trav.cost == pytest.approx(300.0)
    # a true disk on a two-way side blocks it both ways: with the left side blocked, s cannot
    # reach t (the only other way is the one-way side, backwards)
    left = dataclasses.replace(field, centers=np.array([[0.0, 50.0]]))
    trav = og.reset_disambiguation(net, left, s, t)
    assert trav.status == "unreachable" and trav.n_disambiguations == 1
    trav = og.reset_disambiguation(net, left, _node(net, 0, 100), s)
    assert trav.status == "reached"  # (0, 100) -> (100, 100) -> (100, 0) -> (0, 0)
    _assert_allowed(net, trav.walk)
    assert trav.cost == pytest.approx(5.0 + 300.0)


def test_all_two_way_directed_network_routes_as_undirected():
    sc = og.paper_scenario()
    net = dataclasses.replace(sc.network, oneway=np.zeros(sc.network.n_edges, dtype=bool))
    assert net.directed and np.array_equal(net.indices, sc.network.indices)
    rng = np.random.default_rng(4)
    field = og.sample_field(sc.window, og.Composition.independent(30, 30), rng, radius=sc.radius,
                            cost=sc.cost, sensor=sc.sensor)  # fmt: skip
    a = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
    b = og.reset_disambiguation(net, field, sc.source, sc.target)
    assert a.cost == b.cost and np.array_equal(a.walk, b.walk)


# -- conversions keep the direction ----------------------------------------------------------------
def test_conversions_keep_one_way(drive):
    nodes, edges = drive.to_gdfs()
    assert edges["oneway"].dtype == bool
    back = Network.from_gdfs(nodes, edges)
    assert back.directed and np.array_equal(back.oneway, drive.oneway)
    np.testing.assert_array_equal(back.edges, drive.edges)
    G = drive.to_osmnx()
    assert G.number_of_edges() == 2 * drive.n_edges - int(drive.oneway.sum())
    again = Network.from_osmnx(G, directed=True)
    assert again.n_edges == drive.n_edges and int(again.oneway.sum()) == int(drive.oneway.sum())
    H = drive.to_networkx()
    net = Network.from_networkx(H, directed=True, crs=drive.crs)
    assert int(net.oneway.sum()) == int(drive.oneway.sum())
    s, t = endpoints.default_endpoints(drive)
    assert _rd_cost(net, s.node, t.node).cost == pytest.approx(
        _rd_cost(drive, s.node, t.node).cost, rel=1e-12
    )


def test_undirected_networks_are_unchanged(agu_path):
    net = osm.network_from_osm_file(agu_path)
    assert not net.directed and isinstance(net.to_networkx(), nx.Graph)
    assert not isinstance(net.to_networkx(), nx.DiGraph)
    _, edges = net.to_gdfs()
    assert not Network.from_gdfs(*net.to_gdfs()).directed
    assert "oneway" in edges.columns  # the OSM attribute, as before


# -- (3) travel time -------------------------------------------------------------------------------
def test_drive_travel_time_equals_networkx(drive_tt, drive_graph):
    assert drive_tt.weight == "travel_time" and drive_tt.unit == "s"
    assert drive_tt.heuristic == "none"  # metres bound no seconds
    ox = osm._osmnx()
    timed = ox.add_edge_travel_times(ox.add_edge_speeds(drive_graph.copy()))
    G = drive_tt.to_networkx()
    for s, t in _pairs(drive_tt, G, N_PAIRS, seed=7):
        trav = _rd_cost(drive_tt, s, t)
        ids = drive_tt.node_ids[s].item(), drive_tt.node_ids[t].item()
        assert trav.cost == pytest.approx(nx.shortest_path_length(G, *ids, weight="length"),
                                          rel=1e-9)  # fmt: skip
        want = nx.shortest_path_length(timed, *ids, weight="travel_time")
        assert trav.cost == pytest.approx(want, rel=5e-3)


def test_line_layer_travel_times():
    net = network_from_lines(
        _square(), options=LinesOptions(oneway_field="oneway", speed_field="speed"), directed=True
    )
    assert net.weight == "travel_time" and net.unit == "s" and net.heuristic == "none"
    s, t = _node(net, 0, 0), _node(net, 100, 0)
    assert _rd_cost(net, t, s).cost == pytest.approx(100 / 10)  # 36 km/h = 10 m/s
    assert _rd_cost(net, s, t).cost == pytest.approx(300 / 5)  # 18 km/h = 5 m/s
    nodes, edges = net.to_gdfs()
    back = Network.from_gdfs(nodes, edges)
    assert back.weight == "travel_time" and back.unit == "s"


def test_load_network_refuses_what_a_source_cannot_give(tmp_path):
    with pytest.raises(InvalidParameterError, match="speed-field"):
        og.scenarios.load_network("lines", tmp_path / "x.gpkg", weight="travel_time")
    with pytest.raises(InvalidParameterError, match="weight"):
        og.scenarios.load_network("osm_file", tmp_path / "x.osm", weight="seconds")


def test_cli_route_directed_travel_time(tmp_path):
    path = tmp_path / "square.gpkg"
    _square(at=(780000.0, 2420000.0)).to_file(path, driver="GPKG")
    args = ["--lines", str(path), "--oneway-field", "oneway", "--directed",
            "--from", "780000,2420000", "--to", "780100,2420000",
            "--radius", "5", "--cost", "5", "--n", "0"]  # fmt: skip
    out = oopgis_json("route", *args, cwd=ROOT)  # in this process, see helpers.run_oopgis
    assert out["directed"] is True and out["weight"] == "length" and out["unit"] == "m"
    assert out["cost"] == pytest.approx(300.0)
    out = oopgis_json("route", *args, "--weight", "travel_time", "--speed-field", "speed",
                      cwd=ROOT)  # fmt: skip
    assert out["weight"] == "travel_time" and out["unit"] == "s"
    assert out["cost"] == pytest.approx(60.0)
