"""OSM ids a GIS user can join on: network_nodes, route, route_legs and endpoints by ``osmid``."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pyogrio
import pytest
from helpers import data_file

import oopgis as og
from oopgis import io as ogio
from oopgis.cli import main
from oopgis.scenarios import load_network, real_scenario

AGU_BZ2 = data_file("osm/aguascalientes.osm.bz2")
AGU_PBF = data_file("osm/aguascalientes.osm.pbf")
#: lon,lat of two corners of the Aguascalientes streets (the shipped scenario's endpoints)
FROM, TO = "-102.279,21.874", "-102.2645,21.864"


@pytest.fixture(scope="module")
def agu():
    return load_network("osm_file", AGU_BZ2)


def _layer(path, name):
    return pyogrio.read_dataframe(path, layer=name, read_geometry=False)


def _ids(values) -> list[int | None]:
    """Integer ids as read back (pyogrio gives nullable integer columns as floats)."""
    return [None if pd.isna(v) else int(v) for v in values]


def _route(capsys, tmp_path, *argv):
    out = tmp_path / "run.gpkg"
    code = main([str(a) for a in ("route", *argv, "--out", out, "--json")])
    stdout, err = capsys.readouterr()
    assert code == 0, err
    return out, json.loads(stdout)


@pytest.fixture(scope="module")
def node_run(tmp_path_factory):
    """A CLI run on the OSM file with --snap node: both endpoints are OSM nodes."""
    out = tmp_path_factory.mktemp("ids") / "node.gpkg"
    argv = ["route", "--osm-file", AGU_PBF, f"--from={FROM}", f"--to={TO}", "--snap", "node",
            "--radius", 40, "--cost", 60, "--n-true", 10, "--n-false", 10, "--on-network",
            "--seed", 4, "--out", out, "--json"]  # fmt: skip
    assert main([str(a) for a in argv]) == 0
    return out


def test_network_nodes_carry_the_osm_node_id_beside_the_index(agu, tmp_path):
    sc = real_scenario(agu, radius=20.0, cost=40.0)
    field = og.ObstacleField.empty(crs=agu.crs)
    trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
    path = ogio.write_gpkg(tmp_path / "a.gpkg", network=sc.network, field=field, traversal=trav)
    nodes = _layer(path, "network_nodes")
    assert list(nodes.columns) == ["node", "osmid", "source_id", "x", "y", "degree"]
    ids = agu.node_ids
    made = ids < 0  # midpoints splitting parallel edges: oopgis's own nodes
    assert made.sum() == 10
    assert _ids(nodes["osmid"]) == [None if m else int(v) for v, m in zip(ids, made, strict=True)]
    assert np.array_equal(nodes["source_id"].to_numpy(), ids)  # every node, its graph key


def test_the_nodes_layer_joins_osmnx_graphs_by_osmid(agu, node_run):
    import osmnx as ox

    nodes = _layer(node_run, "network_nodes").dropna(subset=["osmid"])
    osmid = nodes["osmid"].astype(np.int64)
    # osmnx's own graph of the same extract: the same nodes, keyed by the same ids
    G = ox.graph_from_xml(AGU_BZ2)
    assert set(osmid) == set(G.nodes)
    lonlat = np.array([(G.nodes[i]["x"], G.nodes[i]["y"]) for i in osmid])
    import pyproj

    to_utm = pyproj.Transformer.from_crs(4326, agu.crs, always_xy=True)
    x, y = to_utm.transform(lonlat[:, 0], lonlat[:, 1])
    assert np.allclose(x, nodes["x"], atol=1e-6) and np.allclose(y, nodes["y"], atol=1e-6)
    # and the network's own osmnx graph: every node of the layer is one of its keys
    H = agu.to_osmnx()
    assert all(int(i) in H for i in osmid)
    route = _layer(node_run, "route")
    for end in ("source", "target"):
        key = int(route.loc[0, f"{end}_osmid"])
        assert key in G and key in H
        assert key == int(osmid[nodes["node"] == route.loc[0, end]].iloc[0])


def test_route_legs_and_disambiguations_give_their_vertices_osm_ids(node_run):
    nodes = _layer(node_run, "network_nodes").set_index("node")["osmid"]
    legs = _layer(node_run, "route_legs")
    assert len(legs) == 4  # three disambiguations, three replans
    assert list(legs.columns) == [
        "leg", "start_vertex", "start_osmid", "end_vertex", "end_osmid", "length",
    ]  # fmt: skip
    for index, name in (("start_vertex", "start_osmid"), ("end_vertex", "end_osmid")):
        assert _ids(legs[name]) == _ids(nodes[legs[index]])
    events = _layer(node_run, "disambiguations")
    assert len(events) and _ids(events["vertex_osmid"]) == _ids(nodes[events["vertex"]])
    ends = _layer(node_run, "endpoints")
    assert list(ends.columns) == [
        "role", "node", "osmid", "snap", "connector", "counted", "edge_osmid",
    ]  # fmt: skip
    assert _ids(ends["osmid"]) == _ids(nodes[ends["node"]]) and ends["osmid"].notna().all()
    assert ends["edge_osmid"].isna().all()  # node snaps met no edge


@pytest.mark.parametrize("connector", ["count", "ignore"])
def test_an_edge_snap_gives_the_way_it_met(capsys, tmp_path, connector):
    out, result = _route(capsys, tmp_path, "--osm-file", AGU_PBF, f"--from={FROM}",
                         f"--to={TO}", "--connector", connector, "--radius", 40, "--cost", 60,
                         "--n-true", 0, "--n-false", 0)  # fmt: skip
    ends = _layer(out, "endpoints")
    edges = _layer(out, "network_edges")
    nodes = _layer(out, "network_nodes").set_index("node")["osmid"]
    route = _layer(out, "route")
    for i, role in enumerate(("source", "target")):
        snap = result["snaps"][role]
        # the given point (count) or its projection (ignore) is no OSM node
        assert pd.isna(ends.loc[i, "osmid"]) and pd.isna(nodes[ends.loc[i, "node"]])
        assert pd.isna(route.loc[0, f"{role}_osmid"])
        # but the way it snapped onto is named as network_edges names it: they join
        assert ends.loc[i, "edge_osmid"] == edges.loc[snap["edge"], "osmid"]
        way = json.loads(ends.loc[i, "edge_osmid"])
        assert isinstance(way, int) or all(isinstance(w, int) for w in way)


def test_no_osmid_column_on_networks_that_are_not_osm(capsys, tmp_path):
    # a line layer of the same OSM data: its nodes are oopgis's noding, not OSM nodes
    out, _ = _route(capsys, tmp_path, "--lines", AGU_PBF, "--lines-layer", "lines",
                    "--lines-where", "highway IS NOT NULL", f"--from={FROM}", f"--to={TO}",
                    "--radius", 40, "--cost", 60, "--n-true", 0, "--n-false", 0)  # fmt: skip
    _no_osmid(out)
    assert "source_id" in _layer(out, "network_nodes").columns  # the source's own id stays
    (tmp_path / "run.gpkg").unlink()
    out, _ = _route(capsys, tmp_path, "--size", 11, "--from", "5,10", "--to", "5,0")  # lattice
    _no_osmid(out)
    assert "network_nodes" not in ogio.read_layers(out)


def _no_osmid(path):
    for layer in ogio.read_layers(path):
        if layer in ("layer_styles", "run"):
            continue
        columns = _layer(path, layer).columns
        assert not [c for c in columns if "osmid" in c], (layer, list(columns))


def test_the_compare_file_gives_each_route_its_osm_ids(agu, tmp_path):
    sc = real_scenario(agu, radius=20.0, cost=40.0)
    field = og.ObstacleField.empty(crs=agu.crs)
    trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
    path = ogio.write_compare_gpkg(
        tmp_path / "c.gpkg", network=sc.network, runs={"a": (field, trav)}, snaps=sc.snaps
    )
    route = _layer(path, "a_route")
    want = [int(agu.node_ids[sc.source]), int(agu.node_ids[sc.target])]
    assert _ids(route[["source_osmid", "target_osmid"]].iloc[0]) == want  # default: nodes
    ends = _layer(path, "endpoints")
    assert _ids(ends["osmid"]) == want and ends["edge_osmid"].isna().all()
