"""Endpoints projected onto the nearest edge: the split, the connector, the guard, the oracles.

Oracles: hand-computed costs on small line layers; networkx on a graph split independently
(shapely's ``line_locate_point`` on the nearest edge found by brute force, no STRtree);
QGIS's own ``native:shortestpathpointtopoint`` run headless through ``qgis_process`` on the
Aguascalientes lines (skipped without QGIS, failed under ``CI``).
"""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import geopandas as gpd
import networkx as nx
import numpy as np
import pyogrio
import pyproj
import pytest
import shapely
from helpers import QGIS_PROCESS, data_file, desktop_env, skip_or_fail

import oopgis as og
from oopgis import io
from oopgis.cli import main
from oopgis.errors import InvalidParameterError, NetworkError
from oopgis.experiment import realize, traverse, trial_rng
from oopgis.incidence import incidence
from oopgis.obstacles import Composition
from oopgis.processes import Uniform
from oopgis.scenarios import WindowOptions, load_network, load_scenario, real_scenario
from oopgis.sources import LinesOptions, SnapOptions, snap_point
from oopgis.sources.lines import network_from_lines

#: A UTM 16N origin for the small layers (points there are not mistaken for lon, lat).
X0, Y0 = 500_000.0, 3_600_000.0
CRS = "EPSG:32616"
#: The QGIS plugin's test endpoints on the Aguascalientes streets (lon, lat).
START = (-102.2790, 21.8740)
END = (-102.2645, 21.8640)
PBF = data_file("osm/aguascalientes.osm.pbf")


def _layer(tmp_path, lines, file="l.gpkg", **cols):
    lines = [shapely.transform(g, lambda c: c + (X0, Y0)) for g in lines]
    path = tmp_path / file
    gpd.GeoDataFrame(cols, geometry=lines, crs=CRS).to_file(path)
    return path


def _pt(x, y):
    return (X0 + x, Y0 + y)


def _empty(sc):
    return og.ObstacleField.empty(crs=sc.network.crs)


@pytest.fixture
def ell(tmp_path):
    """Two edges: A(0,0)-B(100,0) and B-C(100,100), named and typed."""
    lines = [shapely.LineString([(0, 0), (100, 0)]), shapely.LineString([(100, 0), (100, 100)])]
    path = _layer(tmp_path, lines, name=["first", "second"], lanes=[2, 1])
    return network_from_lines(path)


def _node_at(net, x, y):
    return int(np.flatnonzero(np.all(np.isclose(net.xy, _pt(x, y)), axis=1))[0])


# -- (1) hand-computed costs --------------------------------------------------------------------
def test_cost_is_connector_plus_partial_edge(ell):
    c = _node_at(ell, 100, 100)
    sc = real_scenario(ell, _pt(60, 10), c, radius=1, cost=1)
    trav = traverse(sc, _empty(sc))
    assert trav.cost == pytest.approx(10 + 40 + 100, rel=1e-12)  # connector, 40 m of AB, BC
    s = sc.snaps[0]
    assert s.onto == "edge" and s.counted and s.distance == pytest.approx(10.0)
    assert s.node_xy == pytest.approx(_pt(60, 0)) and s.along == pytest.approx(60.0)
    walk = sc.network.walk_coordinates(trav.walk)
    assert tuple(walk[0]) == _pt(60, 10) and tuple(walk[-1]) == _pt(100, 100)  # at the point
    assert "connector counted" in s.describe("source") and "10.0 m away" in s.describe("source")
    # the connector only reported: the walk starts at the projection (QGIS native's cost)
    free = real_scenario(ell, _pt(60, 10), c, radius=1, cost=1,
                         snapping=SnapOptions(connector="ignore"))  # fmt: skip
    assert traverse(free, _empty(free)).cost == pytest.approx(140.0, rel=1e-12)
    assert not free.snaps[0].counted and free.snaps[0].distance == pytest.approx(10.0)
    # node snapping (the former behaviour): B is the nearest node, 41.2 m away, not counted
    old = real_scenario(ell, _pt(60, 10), c, radius=1, cost=1, snapping=SnapOptions(snap="node"))
    assert old.network is ell and old.source == _node_at(ell, 100, 0)
    assert traverse(old, _empty(old)).cost == pytest.approx(100.0)
    assert old.snaps[0].distance == pytest.approx(math.hypot(40, 10))


def test_two_snaps_on_one_edge_split_it_in_three(ell):
    sc = real_scenario(ell, _pt(30, -5), _pt(80, 7), radius=1, cost=1)
    trav = traverse(sc, _empty(sc))
    assert trav.cost == pytest.approx(5 + 50 + 7, rel=1e-12)
    net = sc.network
    assert net.n_nodes == ell.n_nodes + 4 and net.n_edges == ell.n_edges + 2 + 2
    assert int(net.connector.sum()) == 2
    assert net.length[~net.connector].sum() == pytest.approx(ell.length.sum(), rel=1e-12)
    # the parts keep the source attributes; connectors have none
    parts = net.edge_data[~net.connector]
    assert sorted(parts["name"]) == ["first", "first", "first", "second"]
    assert net.edge_data.loc[net.connector, "name"].isna().all()
    # their geometries join exactly at the new nodes
    for (a, b), g in zip(net.edges, net.geometry, strict=True):
        c = shapely.get_coordinates(g)
        assert tuple(c[0]) == tuple(net.xy[a]) and tuple(c[-1]) == tuple(net.xy[b])


def test_same_point_twice_and_points_on_the_line(ell):
    sc = real_scenario(ell, _pt(60, 10), _pt(60, 10), radius=1, cost=1)
    assert sc.source == sc.target and traverse(sc, _empty(sc)).cost == 0.0
    on = real_scenario(ell, _pt(25, 0), _pt(100, 50), radius=1, cost=1)  # on the lines
    assert on.snaps[0].distance == 0.0 and not on.network.connector.any()
    assert traverse(on, _empty(on)).cost == pytest.approx(75 + 50, rel=1e-12)
    # a projection on an edge's end uses that node: nothing is split
    end = real_scenario(ell, _pt(-30, -40), _pt(100, 100), radius=1, cost=1)
    assert end.network.n_nodes == ell.n_nodes + 1  # only the point's own node
    assert traverse(end, _empty(end)).cost == pytest.approx(50 + 200, rel=1e-12)


def test_travel_times_pro_rata_and_the_connector_at_the_street_speed(tmp_path):
    lines = [shapely.LineString([(0, 0), (100, 0)]), shapely.LineString([(100, 0), (100, 100)])]
    path = _layer(tmp_path, lines, kph=[36.0, 72.0])
    net = network_from_lines(path, options=LinesOptions(speed_field="kph"))
    assert net.weight == "travel_time"
    c = _node_at(net, 100, 100)
    sc = real_scenario(net, _pt(60, 10), c, radius=1, cost=1)
    # 10 m of connector and 40 m of AB at 10 m/s, 100 m of BC at 20 m/s
    assert traverse(sc, _empty(sc)).cost == pytest.approx(1 + 4 + 5, rel=1e-12)


# -- (1) networkx on a graph split independently --------------------------------------------------
def _oracle_cost(net, p, q):
    """Shortest p -> q cost with both projected onto their nearest edges, by other means."""
    G = nx.MultiGraph()
    for e, (a, b) in enumerate(net.edges):
        G.add_edge(int(a), int(b), key=e, weight=float(net.length[e]))
    geoms = net.edge_geometries()
    for role, (x, y) in (("s", p), ("t", q)):
        point = shapely.Point(x, y)
        e = int(np.argmin(shapely.distance(geoms, point)))  # brute force, the first of ties
        line = geoms[e]
        along = line.project(point)
        a, b = (int(v) for v in net.edges[e])
        w = float(net.length[e])
        G.remove_edge(a, b, key=e)  # the two points lie on distinct edges (the caller's check)
        G.add_edge(a, (role, "p"), weight=w * along / line.length)
        G.add_edge((role, "p"), b, weight=w * (line.length - along) / line.length)
        G.add_edge((role, "q"), (role, "p"), weight=line.distance(point))
    return nx.shortest_path_length(G, ("s", "q"), ("t", "q"), weight="weight")


@pytest.fixture(scope="module")
def agu():
    return load_network("lines", PBF, options=LinesOptions(layer="lines",
                        where="highway IS NOT NULL"), largest_component=True)  # fmt: skip


def test_costs_equal_networkx_on_an_independent_split(agu):
    rng = np.random.default_rng(7)
    xmin, ymin, xmax, ymax = agu.bounds()
    done = 0
    while done < 12:
        p, q = (tuple(rng.uniform((xmin, ymin), (xmax, ymax))) for _ in range(2))
        geoms = agu.edge_geometries()
        d = shapely.distance(geoms, shapely.points([p, q]).reshape(2, 1))
        if np.argmin(d[0]) == np.argmin(d[1]) or d.min(axis=1).max() > 250:
            continue  # the oracle splits two distinct edges within the default limit
        sc = real_scenario(agu, p, q, radius=10, cost=10,
                           snapping=SnapOptions(point_crs=None))  # fmt: skip
        trav = traverse(sc, _empty(sc))
        assert trav.cost == pytest.approx(_oracle_cost(agu, p, q), rel=1e-9)
        # and networkx on the split network itself
        ids = sc.network.node_ids
        s, t = (int(v) if ids is None else ids[v].item() for v in (sc.source, sc.target))
        ref = nx.shortest_path_length(sc.network.to_networkx(), s, t, weight="length")
        assert trav.cost == pytest.approx(ref, rel=1e-12)
        done += 1


def test_the_split_network_keeps_what_the_network_says_of_itself(agu):
    """A split copy stays the network it was: osmnx's simplified flag, its recorded source."""
    import dataclasses

    net = dataclasses.replace(agu, simplified=True, provenance={"kind": "test"})
    split = real_scenario(net, START, END, radius=30, cost=75).network
    assert split.n_edges > net.n_edges  # the endpoints' edges were split
    assert split.simplified and split.provenance == {"kind": "test"}
    assert split.to_osmnx().graph.get("simplified") is True


def test_the_split_is_deterministic_and_seeds_reproduce(agu):
    a = real_scenario(agu, START, END, radius=30, cost=75,
                      window=WindowOptions(on_network=True))  # fmt: skip
    b = real_scenario(agu, START, END, radius=30, cost=75,
                      window=WindowOptions(on_network=True))  # fmt: skip
    assert a.network is not b.network
    for name in ("xy", "edges", "length", "connector"):
        assert np.array_equal(getattr(a.network, name), getattr(b.network, name)), name
    assert all(shapely.equals_exact(a.network.geometry, b.network.geometry, tolerance=0.0))
    assert a.snaps == b.snaps
    comp = Composition.independent(Uniform(6), Uniform(6))
    for rep in range(3):
        ra, rb = (realize(s, comp, trial_rng(11, rep)).traversal for s in (a, b))
        assert np.array_equal(ra.walk, rb.walk) and ra.cost == rb.cost


# -- obstacles act on network edges only ----------------------------------------------------------
def test_obstacles_never_act_on_connectors(ell):
    c = _node_at(ell, 100, 100)
    sc = real_scenario(ell, _pt(60, 30), c, radius=1, cost=1)  # a 30 m connector
    on_connector = og.ObstacleField(centers=np.array([_pt(60, 20)]), radius=5.0,
                                    truth=np.array([True]), p=np.array([0.9]), cost=50.0,
                                    crs=sc.network.crs)  # fmt: skip
    for method in ("strtree", "grid"):
        net = sc.network
        if method == "grid":  # the same network with straight edges
            net = og.Network.from_arrays(net.xy, net.edges, length=net.length, crs=net.crs,
                                         connector=net.connector)  # fmt: skip
        assert incidence(net, on_connector, method=method).nnz == 0
    trav = traverse(sc, on_connector)
    assert trav.reached and trav.n_disambiguations == 0
    assert trav.cost == pytest.approx(30 + 40 + 100)
    # a disk on the split edge's part acts as on any edge: here it blocks the only way
    on_part = og.ObstacleField(centers=np.array([_pt(80, 0)]), radius=5.0,
                               truth=np.array([True]), p=np.array([0.9]), cost=50.0,
                               crs=sc.network.crs)  # fmt: skip
    blocked = traverse(sc, on_part)
    assert blocked.n_disambiguations == 1 and not blocked.reached


# -- (3) directed networks -----------------------------------------------------------------------
@pytest.fixture
def one_way(tmp_path):
    """A one-way ring A->B->C->D->A (100 m sides), and a one-way spur B->E into a dead end."""
    a, b, c, d, e = (0, 0), (100, 0), (100, 100), (0, 100), (200, 0)
    lines = [shapely.LineString(p) for p in ((a, b), (b, c), (c, d), (d, a), (b, e))]
    path = _layer(tmp_path, lines, oneway=["yes"] * 5)
    return network_from_lines(path, options=LinesOptions(oneway_field="oneway"), directed=True)


def test_one_way_parts_keep_their_direction(one_way):
    net = one_way
    sc = real_scenario(net, _pt(30, -10), _pt(-10, 50), radius=1, cost=1)
    trav = traverse(sc, _empty(sc))
    # forward only: 10 + 70 (to B) + 100 + 100 + 50 (down D->A to the projection) + 10
    assert trav.cost == pytest.approx(10 + 70 + 200 + 50 + 10, rel=1e-12)
    split = sc.network
    assert split.directed and split.oneway[~split.connector].all()
    assert not split.oneway[split.connector].any()  # connectors are two-way
    split.walk_edges(trav.walk)  # every step an allowed arc
    G = split.to_networkx()
    assert isinstance(G, nx.DiGraph)
    ids = split.node_ids
    s, t = (int(v) if ids is None else ids[v].item() for v in (sc.source, sc.target))
    assert trav.cost == pytest.approx(nx.shortest_path_length(G, s, t, weight="length"),
                                      rel=1e-12)  # fmt: skip


def test_a_point_beside_a_dead_end_one_way_snaps_to_a_usable_edge(one_way, capsys):
    net = one_way
    beside = _pt(150, 5)  # 5 m from the spur B->E, 50 m from B->C
    spur = snap_point(net, beside, onto="edge")
    assert net.edges[spur.edge].tolist() == [_node_at(net, 100, 0), _node_at(net, 200, 0)]
    usable = snap_point(net, beside, onto="edge", largest_only=True)
    assert usable.edge != spur.edge and usable.distance == pytest.approx(50.0)
    assert usable.node_xy == pytest.approx(_pt(100, 5))
    # the spur leads nowhere: from it the target cannot be reached
    with pytest.raises(NetworkError, match="one-way"):
        real_scenario(net, spur, _pt(-10, 50), radius=1, cost=1)
    sc = real_scenario(net, usable, _pt(-10, 50), radius=1, cost=1)
    assert traverse(sc, _empty(sc)).cost == pytest.approx(50 + 95 + 100 + 50 + 10, rel=1e-12)


# -- (4) the guard -------------------------------------------------------------------------------
def test_the_guard_is_on_the_connector(tmp_path):
    path = _layer(tmp_path, [shapely.LineString([(0, 0), (2000, 0), (2000, 50)])])
    net = network_from_lines(path)
    beside = _pt(1000, 30)  # 30 m from the street, 1000 m from either node
    with pytest.raises(NetworkError, match=r"1000\.2 m from the nearest node"):
        snap_point(net, beside)
    snap = snap_point(net, beside, onto="edge")
    assert snap.distance == pytest.approx(30.0) and snap.pending
    with pytest.raises(NetworkError) as info:
        real_scenario(net, beside, _pt(0, 0), radius=1, cost=1,
                      snapping=SnapOptions(max_snap=20.0))  # fmt: skip
    text = str(info.value)
    assert "30.0 m from the nearest edge" in text and "max_distance = 20.0 m" in text
    assert "\n" not in text and "--max-snap" in text
    sc = real_scenario(net, beside, _pt(0, 0), radius=1, cost=1)  # within the 250 m default
    assert traverse(sc, _empty(sc)).cost == pytest.approx(1030.0, rel=1e-12)
    # default endpoints are nodes, 0 m away, and stay so
    d = real_scenario(net, radius=1, cost=1)
    assert d.network is net and all(s.default and s.distance == 0 for s in d.snaps)


def test_cli_guard_names_the_connector_length(tmp_path, capsys):
    path = _layer(tmp_path, [shapely.LineString([(0, 0), (2000, 0), (2000, 50)])])
    base = ["route", "--lines", str(path), "--radius", "1", "--cost", "1", "--n-true", "0",
            "--n-false", "0", "--from", "{!r},{!r}".format(*_pt(1000, 30))]  # fmt: skip
    assert main([*base, "--max-snap", "20"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "30.0 m from the nearest edge" in err[0]
    assert main([*base, "--json"]) == 0
    out, err = capsys.readouterr()
    res = json.loads(out)
    assert res["cost"] == pytest.approx(30 + 1000 + 50, rel=1e-12)  # to the SE corner node
    assert res["snaps"]["source"]["snap"] == "edge" and res["snaps"]["source"]["connector_counted"]
    assert "snapped onto edge 0" in err and "30.0 m away, connector counted" in err


# -- (5) node snapping reproduces the former behaviour -----------------------------------------
def test_snap_node_is_the_former_behaviour(agu, capsys):
    old_s = snap_point(agu, START, largest_only=True)
    old_t = snap_point(agu, END, largest_only=True)
    old = real_scenario(agu, old_s.node, old_t.node, radius=30, cost=75)
    new = real_scenario(agu, START, END, radius=30, cost=75, snapping=SnapOptions(snap="node"))
    assert new.network is agu and (new.source, new.target) == (old.source, old.target)
    assert traverse(new, _empty(new)).cost == traverse(old, _empty(old)).cost
    assert new.snaps[0].describe("source") == old_s.describe("source")
    assert new.snaps[0].to_dict() == old_s.to_dict()  # no new keys
    args = ["route", "--lines", str(PBF), "--lines-layer", "lines", "--lines-where",
            "highway IS NOT NULL", f"--from={START[0]},{START[1]}", f"--to={END[0]},{END[1]}",
            "--radius", "30", "--cost", "75", "--n-true", "0", "--n-false", "0",
            "--json"]  # fmt: skip
    assert main([*args, "--snap", "node"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["cost"] == traverse(old, _empty(old)).cost
    assert res["snaps"]["source"] == old_s.to_dict()
    assert main([*args, "--snap", "node", "--connector", "count"]) == 2
    assert "--connector" in capsys.readouterr().err
    assert main(["route", "--snap", "edge"]) == 2  # the lattice: lattice points only
    assert "--snap is a real-network option" in capsys.readouterr().err


def test_scenario_files_take_snap_and_connector(tmp_path):
    case = load_scenario("aguascalientes")
    assert all(s.onto == "edge" and s.counted for s in case.snaps)
    assert case.snaps == case.scenario.snaps
    assert (case.scenario.source, case.scenario.target) == tuple(s.node for s in case.snaps)
    node = load_scenario("aguascalientes", snap="node")
    assert all(s.onto == "node" for s in node.snaps) and node.scenario.snaps == node.snaps
    text = Path(og.datasets.scenario_file("aguascalientes")).read_text(encoding="utf-8")
    text = text.replace(
        'osm_file = "sample:aguascalientes"',
        f'osm_file = "{data_file("osm/aguascalientes.osm.bz2")}"',
    )
    text = text.replace("max_snap = 150.0", 'max_snap = 150.0\nconnector = "ignore"')
    path = tmp_path / "agu.toml"
    path.write_text(text, encoding="utf-8")
    free = load_scenario(path, allow_outside=True)
    assert not any(s.counted for s in free.snaps)
    base = traverse(case.scenario, _empty(case.scenario)).cost
    cost = traverse(free.scenario, _empty(free.scenario)).cost
    assert base == pytest.approx(cost + sum(s.distance for s in case.snaps), rel=1e-12)
    with pytest.raises(InvalidParameterError, match="edge snaps"):
        load_scenario("aguascalientes", snap="node", connector="count")


# -- outputs -------------------------------------------------------------------------------------
def test_geopackage_reports_the_connectors(ell, tmp_path):
    sc = real_scenario(ell, _pt(60, 10), _pt(100, 100), radius=1, cost=1)  # the second on C
    trav = traverse(sc, _empty(sc))
    out = io.write_gpkg(tmp_path / "r.gpkg", network=sc.network, field=_empty(sc),
                        traversal=trav, window=sc.window, snaps=sc.snaps)  # fmt: skip
    ends = pyogrio.read_dataframe(out, layer="endpoints")
    assert ends["snap"].tolist() == ["edge", "edge"]
    assert ends["connector"].tolist() == pytest.approx([10.0, 0.0])
    assert ends["counted"].tolist() == [True, True]
    assert ends.geometry[0].coords[0] == _pt(60, 10)  # the walk's start: the given point
    route = pyogrio.read_dataframe(out, layer="route")
    assert route.geometry[0].coords[0] == _pt(60, 10)
    assert route["length"][0] == pytest.approx(150.0)
    edges = pyogrio.read_dataframe(out, layer="network_edges", read_geometry=False)
    assert edges["connector"].sum() == 1
    assert edges.loc[edges["connector"], "name"].isna().all()
    assert edges.loc[~edges["connector"], "lanes"].notna().all()
    # without the snaps, the connector edge at the node says it
    out2 = io.write_gpkg(tmp_path / "r2.gpkg", network=sc.network, field=_empty(sc),
                         traversal=trav, window=sc.window)  # fmt: skip
    ends2 = pyogrio.read_dataframe(out2, layer="endpoints")
    assert ends2["connector"][0] == pytest.approx(10.0) and ends2["counted"][0]


# -- (2) QGIS native as the oracle ---------------------------------------------------------------
#: qgis_process (QGIS 3.22) runs native algorithms only within a project: an empty one.
PROJECT = """<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>
<qgis projectname="" version="3.22.16">
  <projectCrs><spatialrefsys><authid>EPSG:4326</authid></spatialrefsys></projectCrs>
</qgis>
"""


@pytest.fixture(scope="module")
def native(tmp_path_factory):
    """Run ``native:shortestpathpointtopoint`` headless: ``native(layer, start, end)``."""
    if QGIS_PROCESS is None:
        skip_or_fail("qgis_process.bin not found (apt-get install qgis python3-qgis)")
    home = tmp_path_factory.mktemp("qgis_home")
    env = desktop_env(home, QT_QPA_PLATFORM="offscreen")
    project = home / "empty.qgs"
    project.write_text(PROJECT, encoding="utf-8")

    def run(layer, start, end, crs):
        out = home / f"native_{len(list(home.glob('native_*')))}.gpkg"
        argv = [QGIS_PROCESS, "--json", "run", "native:shortestpathpointtopoint",
                f"--PROJECT_PATH={project}", "--", f"INPUT={layer}", "STRATEGY=0",
                f"START_POINT={start[0]!r},{start[1]!r} [{crs}]",
                f"END_POINT={end[0]!r},{end[1]!r} [{crs}]", f"OUTPUT={out}"]  # fmt: skip
        done = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
        result = json.loads(done.stdout)["results"]
        return float(result["TRAVEL_COST"]), pyogrio.read_dataframe(out).geometry[0]

    return run


def _ellipsoidal(line, crs):
    """The length of a line of ``crs`` on the WGS 84 ellipsoid (what QGIS measures)."""
    lonlat = pyproj.Transformer.from_crs(crs, "EPSG:4326", always_xy=True)
    return pyproj.Geod(ellps="WGS84").geometry_length(shapely.transform(
        line, lambda c: np.column_stack(lonlat.transform(c[:, 0], c[:, 1]))))  # fmt: skip


@pytest.mark.slow
@pytest.mark.qgis
def test_qgis_native_on_the_pbf_lines(native, capsys):
    """The plugin's test case: the PBF ``lines`` layer (lon, lat) and its endpoints.

    QGIS's native shortest path projects both points onto their nearest lines, starts and
    ends there, and measures on the WGS 84 ellipsoid; it neither draws nor counts the
    connectors. oopgis, which measures in UTM metres (here 0.058 % longer than the
    ellipsoid: the zone's scale factor 2.7° from its meridian) and nodes the lines where they
    cross, is within 0.1 % with ``--connector ignore``; counted, the connectors add exactly
    their lengths.
    """
    cost, _ = native(f"{PBF}|layername=lines", START, END, "EPSG:4326")
    args = ["route", "--lines", str(PBF), "--lines-layer", "lines", "--n-true", "0",
            "--n-false", "0", "--radius", "40", "--cost", "60", f"--from={START[0]},{START[1]}",
            f"--to={END[0]},{END[1]}", "--json"]  # fmt: skip
    runs = {}
    for mode in ("ignore", "count"):
        assert main([*args, "--connector", mode]) == 0
        runs[mode] = json.loads(capsys.readouterr().out)
    ignore, count = runs["ignore"], runs["count"]
    assert ignore["cost"] == pytest.approx(cost, rel=1e-3)
    connectors = sum(s["distance"] for s in count["snaps"].values())
    assert 15 < connectors < 20  # 12.3 m and 4.5 m
    assert count["cost"] == pytest.approx(ignore["cost"] + connectors, rel=1e-12)
    assert main([*args, "--snap", "node"]) == 0  # the former snap: 1.5 % off
    node = json.loads(capsys.readouterr().out)
    assert abs(node["cost"] / cost - 1) > 0.01


@pytest.mark.slow
@pytest.mark.qgis
def test_qgis_native_on_the_same_streets_in_utm(native, agu, tmp_path):
    """The same streets in UTM for both: the very same route, to the last digit.

    The streets (``highway IS NOT NULL``) of the PBF, projected to UTM 13N: native's route
    starts and ends at oopgis's projections, its line is oopgis's walk, and its cost is the
    walk's length on the ellipsoid; oopgis's obstacle-free cost is within 0.1 % of native's.
    """
    df = pyogrio.read_dataframe(PBF, layer="lines", where="highway IS NOT NULL")
    layer = tmp_path / "streets_utm.gpkg"
    df.to_crs(agu.crs).to_file(layer, layer="streets")
    net = load_network("lines", layer, largest_component=True)
    free = real_scenario(net, START, END, radius=30, cost=75,
                         snapping=SnapOptions(connector="ignore"))  # fmt: skip
    counted = real_scenario(net, START, END, radius=30, cost=75)
    start, end = (s.point for s in free.snaps)
    cost, line = native(f"{layer}|layername=streets", start, end, agu.crs.to_string())
    trav = traverse(free, _empty(free))
    walk = shapely.LineString(free.network.walk_coordinates(trav.walk))
    assert trav.cost == pytest.approx(cost, rel=1e-3)
    ends = shapely.get_coordinates(line)[[0, -1]]
    assert tuple(ends[0]) == pytest.approx(free.snaps[0].node_xy, abs=1e-6)
    assert tuple(ends[1]) == pytest.approx(free.snaps[1].node_xy, abs=1e-6)
    assert line.hausdorff_distance(walk) < 1e-6
    assert line.length == pytest.approx(trav.cost, rel=1e-9)
    assert _ellipsoidal(walk, agu.crs) == pytest.approx(cost, rel=1e-6)
    full = traverse(counted, _empty(counted))
    assert full.cost == pytest.approx(trav.cost + sum(s.distance for s in free.snaps), rel=1e-12)
