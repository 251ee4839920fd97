"""OD matrices under uncertain obstacles: common random numbers, statistics, outputs, CLI."""

from __future__ import annotations

import dataclasses
import math

import geopandas as gpd
import networkx as nx
import numpy as np
import pandas as pd
import pyproj
import pytest
import shapely
from helpers import ogrinfo_layers, run_oopgis  # noqa: F401 - the CLI tests below

import oopgis as og
from oopgis.errors import InvalidParameterError, NetworkError
from oopgis.experiment import ODResult, od_matrix, trial_rng, wilson_interval
from oopgis.experiment.od import ODOptions, od_endpoints
from oopgis.obstacles import Composition
from oopgis.processes import Strauss, Uniform


def _node(x: int, y: int) -> int:
    """The paper lattice's node at integer point ``(x, y)``."""
    return y * 101 + x


@pytest.fixture(scope="module")
def lattice():
    return og.paper_scenario()


@pytest.fixture(scope="module")
def mixed():
    return Composition.mixed_single(Strauss(50, 9, 0.0), n_true=25)


@pytest.fixture(scope="module")
def agua():
    return og.load_scenario("aguascalientes")


@pytest.fixture(scope="module")
def lattice_od(lattice, mixed):
    origins = [_node(50, 100), _node(20, 100)]
    destinations = [_node(50, 1), _node(80, 1)]
    return od_matrix(lattice, mixed, origins, destinations, reps=4, seed=7)


# -- common random numbers: the batch path is the single-route path --------------------------------
def test_every_pair_and_realization_is_the_single_route(lattice, mixed, lattice_od):
    res = lattice_od
    assert isinstance(res, ODResult)
    assert len(res.table) == 4 and len(res.runs) == 16
    for row in res.runs.itertuples():
        pair = res.table.iloc[row.pair]
        sc = dataclasses.replace(lattice, source=int(pair.origin_node),
                                 target=int(pair.destination_node))  # fmt: skip
        one = og.run(sc, mixed, seed=7, rep=int(row.rep))
        trav = one.traversal
        assert row.cost == trav.cost and row.length == trav.length
        assert row.n_disambiguations == trav.n_disambiguations
        assert row.replans == trav.replans and row.status == trav.status


def test_every_pair_shares_the_realizations_field(lattice, mixed):
    """Two pairs of one realization see one field: the field of ``trial_rng(seed, r)``."""
    from oopgis.experiment import realize

    res = od_matrix(lattice, mixed, [_node(50, 100)], [_node(50, 1)], reps=2, seed=11)
    for r in range(2):
        real = realize(lattice, mixed, trial_rng(11, r))  # the scenario's own s = (50, 100)
        row = res.runs[res.runs["rep"] == r].iloc[0]
        assert row.cost == real.traversal.cost


def test_the_oracle_holds_on_a_real_network(agua):
    sc = agua.scenario
    comp = agua.composition("regular")
    nodes = np.array([10, 200, 500, 700])
    res = od_matrix(sc, comp, nodes[:2], nodes[2:], reps=3, seed=2)
    for row in res.runs.itertuples():
        pair = res.table.iloc[row.pair]
        one = og.run(dataclasses.replace(sc, source=int(pair.origin_node),
                                         target=int(pair.destination_node)),
                     comp, seed=2, rep=int(row.rep))  # fmt: skip
        assert row.cost == one.traversal.cost and row.status == one.traversal.status


# -- obstacle-free costs ---------------------------------------------------------------------------
def test_free_cost_is_networkx_shortest_path_length(lattice_od, lattice, agua):
    g = lattice.network.to_networkx()
    for row in lattice_od.table.itertuples():
        want = nx.shortest_path_length(g, int(row.origin_node), int(row.destination_node),
                                       weight="length")  # fmt: skip
        assert row.free_cost == pytest.approx(want, rel=1e-12)
    net = agua.scenario.network
    res = od_matrix(agua.scenario, Composition.false_only(Uniform(0)), [10, 200], [500, 700],
                    reps=1)  # fmt: skip
    g = net.to_osmnx()  # a multigraph: the shortest of parallel edges counts
    ids = net.node_ids
    for row in res.table.itertuples():
        o, d = ids[row.origin_node].item(), ids[row.destination_node].item()
        want = nx.shortest_path_length(g, o, d, weight="length")
        assert row.free_cost == pytest.approx(want, rel=1e-9)
        # no obstacle at all: RD walks the free shortest path
        assert row.cost_mean == pytest.approx(row.free_cost, rel=1e-9)
        assert row.ratio == pytest.approx(1.0, rel=1e-9)


# -- statistics ------------------------------------------------------------------------------------
def test_statistics_are_over_reached_runs_and_unreachable_apart(lattice):
    sc = dataclasses.replace(lattice, radius=14.0)  # large true disks: some runs get stuck
    comp = Composition.mixed_single(Uniform(16), n_true=12)
    res = od_matrix(sc, comp, [_node(50, 100), _node(15, 100)], [_node(50, 1)], reps=12, seed=5)
    runs = res.runs
    assert set(runs["status"]) == {"reached", "unreachable"}  # the case is tested
    for j, row in res.table.iterrows():
        mine = runs[runs["pair"] == j]
        hit = mine[mine["status"] == "reached"]
        miss = mine[mine["status"] == "unreachable"]
        k, n = len(hit), len(mine)
        assert (row.reps, row.reached, row.unreachable) == (n, k, len(miss))
        assert row.reached_share == k / n
        z = 1.959963984540054
        p = k / n
        centre = (p + z * z / (2 * n)) / (1 + z * z / n)
        half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
        lo = 0.0 if k == 0 else centre - half
        hi = 1.0 if k == n else centre + half
        assert (row.reached_share_lo, row.reached_share_hi) == pytest.approx((lo, hi))
        assert (row.reached_share_lo, row.reached_share_hi) == wilson_interval(k, n)
        if k:
            assert row.cost_mean == pytest.approx(hit["cost"].mean())
            assert row.cost_median == pytest.approx(hit["cost"].median())
            assert row.cost_q95 == pytest.approx(np.quantile(hit["cost"], 0.95))
            assert row.n_disambiguations_mean == pytest.approx(hit["n_disambiguations"].mean())
            assert row.ratio == pytest.approx(hit["cost"].mean() / row.free_cost)
            assert row.cost_lo <= row.cost_mean <= row.cost_hi
        if len(miss):
            assert row.unreachable_cost_mean == pytest.approx(miss["cost"].mean())
            # never averaged together
            assert row.cost_mean != pytest.approx(mine["cost"].mean())


def test_pairs_all_skip_a_trip_to_itself_and_one_to_one_zips(lattice, mixed):
    a, b = _node(50, 100), _node(50, 1)
    res = od_matrix(lattice, mixed, [a, b], [a, b], reps=1)
    assert list(zip(res.table.origin_node, res.table.destination_node, strict=True)) == [
        (a, b), (b, a)]  # fmt: skip
    zipped = od_matrix(lattice, mixed, [a, b], [b, a], reps=1, pairs="one-to-one")
    assert list(zipped.table.destination_node) == [b, a]
    with pytest.raises(InvalidParameterError, match="as many origins as destinations"):
        od_matrix(lattice, mixed, [a, b], [b], reps=1, pairs="one-to-one")
    with pytest.raises(InvalidParameterError, match="pairs must be one of"):
        od_matrix(lattice, mixed, [a], [b], reps=1, pairs="many")


# -- workers ---------------------------------------------------------------------------------------
def test_results_do_not_depend_on_the_worker_count(lattice, mixed):
    args = (lattice, mixed, [_node(50, 100), _node(30, 100)], [_node(50, 1)])
    one = od_matrix(*args, reps=5, seed=3, options=ODOptions(workers=1))
    seen = []
    opt = ODOptions(workers=2, progress=lambda d, t: seen.append((d, t)))
    two = od_matrix(*args, reps=5, seed=3, options=opt)
    pd.testing.assert_frame_equal(one.table, two.table)
    pd.testing.assert_frame_equal(one.runs, two.runs)
    assert seen[-1] == (5, 5)


# -- endpoints -------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def agua_points(agua):
    """Three origins and three destinations as lon/lat points a few metres off nodes."""
    net = agua.scenario.network
    to_ll = pyproj.Transformer.from_crs(net.crs, "EPSG:4326", always_xy=True)
    nodes = [12, 150, 320, 480, 610, 777]
    lon, lat = to_ll.transform(net.xy[nodes, 0] + 3.0, net.xy[nodes, 1] - 2.0)
    pts = gpd.GeoDataFrame({"name": [f"p{n}" for n in nodes]},
                           geometry=shapely.points(np.column_stack([lon, lat])),
                           crs="EPSG:4326")  # fmt: skip
    return pts.iloc[:3], pts.iloc[3:], nodes


def test_lon_lat_points_are_reprojected_snapped_and_keep_their_ids(agua, agua_points):
    origins, destinations, nodes = agua_points
    res = od_matrix(agua.scenario, agua.composition("regular"), origins, destinations, reps=2,
                    seed=1, options=ODOptions(id_field="name"))  # fmt: skip
    assert len(res.table) == 9
    assert list(res.origins.ids) == ["p12", "p150", "p320"]
    assert list(res.origins.nodes) == nodes[:3] and list(res.destinations.nodes) == nodes[3:]
    assert np.allclose(res.origins.distance, math.hypot(3.0, 2.0), atol=1e-3)
    assert set(res.table.origin_id) == {"p12", "p150", "p320"}
    assert set(res.table.destination_id) == {"p480", "p610", "p777"}
    assert res.table.reached.sum() > 0


def test_a_point_beyond_max_snap_is_refused_naming_it_and_the_distance(agua, agua_points):
    origins, _, _ = agua_points
    far = origins.to_crs(agua.scenario.network.crs)
    far = far.set_geometry(far.geometry.translate(xoff=2000.0))
    with pytest.raises(NetworkError, match=r"origin p12 .* is \d+\.\d m from the nearest node"):
        od_endpoints(agua.scenario, far, role="origin", id_field="name")
    ok = od_endpoints(agua.scenario, far, role="origin", id_field="name", max_snap=math.inf)
    assert len(ok) == 3


def test_coordinates_and_bad_inputs(lattice):
    ends = od_endpoints(lattice, np.array([[50.2, 99.9], [3.0, 4.0]]))
    assert list(ends.nodes) == [_node(50, 100), _node(3, 4)]
    with pytest.raises(NetworkError, match="not a node"):
        od_endpoints(lattice, [10**6])
    with pytest.raises(NetworkError, match=r"origin 0 \(500, 500\) is"):
        od_endpoints(lattice, np.array([[500.0, 500.0]]))
    with pytest.raises(InvalidParameterError, match="shape"):
        od_endpoints(lattice, np.zeros((2, 3)))


# -- outputs ---------------------------------------------------------------------------------------
def test_to_gdf_lines_in_the_network_crs(agua, agua_points):
    origins, destinations, _ = agua_points
    res = od_matrix(agua.scenario, agua.composition("regular"), origins, destinations, reps=1,
                    options=ODOptions(id_field="name"))  # fmt: skip
    gdf = res.to_gdf()
    assert gdf.crs == agua.scenario.network.crs
    assert list(gdf.columns[:-1]) == list(res.table.columns)
    first = gdf.geometry.iloc[0]
    xy = agua.scenario.network.xy
    assert first.coords[0] == tuple(xy[res.table.origin_node.iloc[0]])
    assert first.coords[-1] == tuple(xy[res.table.destination_node.iloc[0]])


def test_the_geopackage_has_the_od_layers_their_crs_and_a_style(agua, agua_points, tmp_path):
    import sqlite3
    import xml.etree.ElementTree as ET

    import pyogrio

    from oopgis.io.od import OD_LAYERS, write_od_gpkg

    origins, destinations, _ = agua_points
    res = od_matrix(agua.scenario, agua.composition("regular"), origins, destinations, reps=2,
                    options=ODOptions(id_field="name"))  # fmt: skip
    path = write_od_gpkg(tmp_path / "od.gpkg", res)
    assert ogrinfo_layers(path)[:4] == list(OD_LAYERS)
    crs = agua.scenario.network.crs
    lines = gpd.read_file(path, layer="od_lines")
    assert lines.crs == crs and len(lines) == 9
    assert list(lines["origin_id"].unique()) == ["p12", "p150", "p320"]
    assert lines["ratio"].to_numpy() == pytest.approx(res.table["ratio"].to_numpy())
    for layer in ("od_origins", "od_destinations"):
        pts = gpd.read_file(path, layer=layer)
        assert pts.crs == crs and len(pts) == 3
    run = pyogrio.read_dataframe(path, layer="run")
    assert run["reps"].iloc[0] == 2 and run["pairs"].iloc[0] == "all"
    with sqlite3.connect(path) as con:
        query = "SELECT styleQML FROM layer_styles WHERE f_table_name = 'od_lines'"
        (qml,) = con.execute(query).fetchone()
    renderer = ET.fromstring(qml.split("\n", 1)[1]).find("renderer-v2")
    assert renderer.get("type") == "graduatedSymbol" and renderer.get("attr") == "ratio"


def test_the_lattice_geopackage_has_no_crs(lattice_od, tmp_path):
    from oopgis.io.od import write_od_gpkg

    path = write_od_gpkg(tmp_path / "lattice.gpkg", lattice_od)
    lines = gpd.read_file(path, layer="od_lines")
    assert lines.crs is None and len(lines) == 4


# -- the command -----------------------------------------------------------------------------------
def test_the_command_on_the_lattice_writes_the_table_and_the_geopackage(tmp_path):
    code, out, err = run_oopgis("od", "--origin-nodes", f"{_node(50, 100)},{_node(20, 100)}",
                                "--destination-nodes", str(_node(50, 1)), "--reps", "3",
                                "--seed", "4", "--table", "od.csv", "--out", "od.gpkg",
                                "--progress", "none", cwd=tmp_path)  # fmt: skip
    assert code == 0, err
    table = pd.read_csv(tmp_path / "od.csv")
    assert len(table) == 2 and set(table["reps"]) == {3}
    want = od_matrix(og.paper_scenario(), Composition.mixed_single(Uniform(50), n_true=25),
                     [_node(50, 100), _node(20, 100)], [_node(50, 1)], reps=3, seed=4)  # fmt: skip
    assert table["cost_mean"].to_numpy() == pytest.approx(want.table["cost_mean"].to_numpy())
    assert ogrinfo_layers(tmp_path / "od.gpkg")[:4] == [
        "od_lines", "od_origins", "od_destinations", "run"]  # fmt: skip
    assert "wrote od.csv" in out


def test_the_command_on_a_real_network_reads_point_layers(agua_points, tmp_path):
    import json

    origins, destinations, nodes = agua_points
    origins.to_file(tmp_path / "o.gpkg", layer="starts")
    destinations.to_file(tmp_path / "d.geojson")
    code, out, err = run_oopgis("od", "--scenario", "aguascalientes", "--origins", "o.gpkg",
                                "--origins-layer", "starts", "--destinations", "d.geojson",
                                "--id-field", "name", "--reps", "2", "--table", "od.json",
                                "--out", "od.gpkg", "--json", "--progress", "none",
                                cwd=tmp_path)  # fmt: skip
    assert code == 0, err
    summary = json.loads(out)
    assert summary["n_pairs"] == 9 and summary["origins"] == 3
    rows = json.loads((tmp_path / "od.json").read_text())
    assert {r["origin_id"] for r in rows} == {"p12", "p150", "p320"}
    assert {r["destination_node"] for r in rows} == set(nodes[3:])
    lines = gpd.read_file(tmp_path / "od.gpkg", layer="od_lines")
    assert lines.crs == og.load_scenario("aguascalientes").scenario.network.crs


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--origin-nodes", "1,2", "--destination-nodes", "3", "--pairs", "one-to-one"],
         "needs as many origins as destinations, got 2 and 1"),
        (["--origin-nodes", "1"], "give the destinations"),
        (["--origin-nodes", "1,x", "--destination-nodes", "3"], "must be node indices"),
        (["--origin-nodes", "1", "--destination-nodes", "99999999"], "is not a node"),
        (["--origin-nodes", "1", "--destination-nodes", "3", "--reps", "0"], "--reps"),
    ],
)  # fmt: skip
def test_the_command_refuses_bad_input_in_one_line(argv, message, tmp_path):
    code, out, err = run_oopgis("od", *argv, "--table", "t.csv", "--progress", "none",
                                cwd=tmp_path)  # fmt: skip
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("oopgis: error: ") and message in err
    assert not (tmp_path / "t.csv").exists()


def test_the_command_refuses_a_point_beyond_max_snap(agua, agua_points, tmp_path):
    origins, destinations, _ = agua_points
    far = origins.to_crs(agua.scenario.network.crs)
    far.set_geometry(far.geometry.translate(xoff=3000.0)).to_file(tmp_path / "far.gpkg")
    destinations.to_file(tmp_path / "d.gpkg")
    code, out, err = run_oopgis("od", "--scenario", "aguascalientes", "--origins", "far.gpkg",
                                "--destinations", "d.gpkg", "--id-field", "name",
                                "--out", "od.gpkg", cwd=tmp_path)  # fmt: skip
    assert code == 2 and err.count("\n") == 1
    assert "origin p12" in err and "m from the nearest node" in err and "max_distance" in err
    assert not (tmp_path / "od.gpkg").exists()
    # an input is never an output
    argv = ["--origins", "d.gpkg", "--destinations", "d.gpkg", "--out", "d.gpkg"]
    code, _, err = run_oopgis("od", "--scenario", "aguascalientes", *argv, cwd=tmp_path)
    assert code == 2 and "inputs are never overwritten" in err


def test_too_many_runs_are_refused_before_any_work(lattice, mixed, monkeypatch):
    from oopgis.experiment import od

    monkeypatch.setattr(od, "MAX_RUNS", 5)
    with pytest.raises(InvalidParameterError, match="2 pairs x 3 realizations is 6 runs"):
        od_matrix(lattice, mixed, [_node(50, 100), _node(20, 100)], [_node(50, 1)], reps=3)
