"""GeoPackage run files of real networks: source attributes on network_edges, network_nodes."""

from __future__ import annotations

import json
import math
import sqlite3

import numpy as np
import pandas as pd
import pyogrio
import pytest
import shapely
from helpers import data_file, ogrinfo_layers

import oopgis as og
from oopgis import io as ogio
from oopgis.errors import InvalidParameterError
from oopgis.sources import osm

REAL_LAYERS = [
    "network_edges",
    "network_nodes",
    "window",
    "obstacles",
    "route",
    "route_legs",
    "disambiguations",
    "endpoints",
    "run",
]


@pytest.fixture(scope="module")
def osm_net():
    return osm.network_from_osm_file(data_file("osm/aguascalientes.osm.bz2"))


@pytest.fixture(scope="module")
def osm_file(osm_net, tmp_path_factory):
    sc = og.scenarios.real_scenario(
        osm_net, radius=20.0, cost=40.0, window=og.scenarios.WindowOptions(factor=0.8)
    )
    comp = og.Composition.mixed_single(og.Uniform(30), n_true=10)
    field = og.sample_field(sc.window, comp, np.random.default_rng(7), radius=20.0, cost=40.0)
    trav = og.reset_disambiguation(osm_net, field, sc.source, sc.target)
    path = tmp_path_factory.mktemp("osm") / "agu.gpkg"
    return ogio.write_gpkg(
        path, network=osm_net, field=field, traversal=trav, window=sc.window, run={"seed": 7}
    )


def _null(value):
    return value is None or value is pd.NA or (isinstance(value, float) and math.isnan(value))


def _same(stored, want) -> bool:
    """Whether a stored attribute is the source value (lists and dicts as JSON text)."""
    if _null(want):
        return _null(stored)
    if isinstance(want, (list, dict)):
        return json.loads(stored) == want
    if isinstance(want, str):
        return stored == want
    if isinstance(stored, str):  # a number or boolean in a text column: JSON text
        return json.loads(stored) == want
    return stored == want


def _sql(path, query):
    con = sqlite3.connect(path)
    try:
        return con.execute(query).fetchall()
    finally:
        con.close()


def test_osm_attributes_on_network_edges(osm_net, osm_file):
    edges = pyogrio.read_dataframe(osm_file, layer="network_edges", read_geometry=False)
    data = osm_net.edge_data
    assert list(edges.columns) == ["edge", "u", "v", "length", *data.columns]
    assert np.array_equal(edges["edge"].to_numpy(), np.arange(osm_net.n_edges))
    assert np.array_equal(edges[["u", "v"]].to_numpy(), osm_net.edges)
    assert np.array_equal(edges["length"].to_numpy(), osm_net.length)
    for col in ("osmid", "name", "highway"):
        pairs = enumerate(zip(edges[col], data[col], strict=True))
        bad = [i for i, (a, b) in pairs if not _same(a, b)]
        assert not bad, (col, bad[:5])
    # the lists osmnx makes when it merges ways are there, as JSON arrays
    merged = [i for i, v in enumerate(data["osmid"]) if isinstance(v, list)]
    assert merged and all(json.loads(edges["osmid"][i]) == data["osmid"][i] for i in merged)
    assert edges["oneway"].dtype == bool
    assert edges["oneway"].tolist() == data["oneway"].tolist()
    query = "SELECT description FROM gpkg_contents WHERE table_name = 'network_edges'"
    ((desc,),) = _sql(osm_file, query)
    assert desc.startswith("© OpenStreetMap contributors") and "JSON text" in desc
    run = pyogrio.read_dataframe(osm_file, layer="run")
    note = run.loc[0, "edge_attributes"]
    assert note.startswith(f"all {len(data.columns)} written") and "osmid" in note


def test_network_nodes_map_edges_to_source_ids(osm_net, osm_file):
    nodes = pyogrio.read_dataframe(osm_file, layer="network_nodes")
    assert list(nodes.columns) == ["node", "osmid", "source_id", "x", "y", "degree", "geometry"]
    assert np.array_equal(nodes["node"].to_numpy(), np.arange(osm_net.n_nodes))
    assert np.array_equal(nodes["source_id"].to_numpy(), osm_net.node_ids)
    osm = osm_net.node_ids > 0  # the others split parallel edges: no OSM node, NULL
    assert np.array_equal(nodes["osmid"][osm].to_numpy(), osm_net.node_ids[osm])
    assert nodes["osmid"][~osm].isna().all() and (~osm).any()
    assert np.array_equal(nodes[["x", "y"]].to_numpy(), osm_net.xy)
    assert np.array_equal(shapely.get_coordinates(nodes.geometry.to_numpy()), osm_net.xy)
    degree = np.bincount(osm_net.edges.ravel(), minlength=osm_net.n_nodes)
    assert np.array_equal(nodes["degree"].to_numpy(), degree)
    assert pyogrio.read_info(osm_file, layer="network_nodes")["crs"] == "EPSG:32613"
    # u, v of the edges are node indices: through network_nodes they give the source ids
    edges = pyogrio.read_dataframe(osm_file, layer="network_edges", read_geometry=False)
    ids = nodes.set_index("node")["source_id"]
    gdf_edges = osm_net.to_gdfs(nodes=False)
    assert np.array_equal(ids[edges["u"]].to_numpy(), gdf_edges.index.get_level_values("u"))
    assert np.array_equal(ids[edges["v"]].to_numpy(), gdf_edges.index.get_level_values("v"))


def test_ogrinfo_lists_every_layer_of_a_real_run(osm_file):
    assert ogio.read_layers(osm_file) == [*REAL_LAYERS, "layer_styles"]
    assert ogrinfo_layers(osm_file) == [*REAL_LAYERS, "layer_styles"]


class _Unprintable:
    def __str__(self):
        msg = "no text for this value"
        raise ValueError(msg)


def _attributed_network(edge_data: pd.DataFrame) -> og.Network:
    xy = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]) + [500000.0, 3600000.0]
    edges = np.array([(0, 1), (1, 2), (2, 3)])
    return og.Network.from_arrays(
        xy, edges, crs="EPSG:32616", node_ids=np.array([7, 8, 9, 10]), edge_data=edge_data
    )


def test_attribute_types_renames_and_unwritable_columns(tmp_path):
    data = pd.DataFrame(
        {
            "length": [1.0, 2.0, 3.0],  # taken by the layer's own field
            "U": ["a", "b", "c"],  # the same up to case
            "lanes": [2, None, 3],
            "toll": [True, None, False],
            "tags": [{"a": 1}, None, "plain"],
            "big": np.array([2**64 - 1, 1, 2], dtype=np.uint64),
            "speed": [50.0, "50 mph", None],
            "odd": [[_Unprintable()], None, None],
        }
    )
    net = _attributed_network(data)
    trav = og.reset_disambiguation(net, og.ObstacleField.empty(crs=net.crs), 0, 3)
    path = ogio.write_gpkg(
        tmp_path / "a.gpkg", network=net, field=og.ObstacleField.empty(crs=net.crs), traversal=trav
    )
    edges = pyogrio.read_dataframe(path, layer="network_edges", read_geometry=False)
    assert list(edges.columns) == [
        "edge", "u", "v", "length", "source_length", "source_U", "lanes", "toll", "tags",
        "big", "speed",
    ]  # fmt: skip
    assert edges["source_length"].tolist() == [1.0, 2.0, 3.0]
    assert edges["length"].tolist() == [10.0, 10.0, 10.0]
    assert edges["source_U"].tolist() == ["a", "b", "c"]
    assert edges["lanes"].tolist()[::2] == [2, 3] and _null(edges["lanes"][1])
    assert edges["toll"].tolist()[::2] == [True, False] and _null(edges["toll"][1])
    assert json.loads(edges["tags"][0]) == {"a": 1} and edges["tags"][2] == "plain"
    assert edges["big"].tolist() == [str(2**64 - 1), "1", "2"]
    assert edges["speed"].tolist()[:2] == ["50.0", "50 mph"] and _null(edges["speed"][2])
    note = pyogrio.read_dataframe(path, layer="run").loc[0, "edge_attributes"]
    assert note.startswith("7 of 8 written (with JSON text: tags)")
    assert "'odd' not written (ValueError: no text for this value)" in note
    assert "'length' written as 'source_length'" in note and "'U' written as 'source_U'" in note
    nodes = pyogrio.read_dataframe(path, layer="network_nodes", read_geometry=False)
    assert nodes["source_id"].tolist() == [7, 8, 9, 10]
    assert nodes["degree"].tolist() == [1, 2, 2, 1]


def test_network_nodes_is_a_reserved_name(tmp_path, osm_net):
    net = _attributed_network(pd.DataFrame({"name": ["a", "b", "c"]}))
    field = og.ObstacleField.empty(crs=net.crs)
    trav = og.reset_disambiguation(net, field, 0, 3)
    with pytest.raises(InvalidParameterError, match="network_nodes"):
        ogio.write_gpkg(
            tmp_path / "t.gpkg",
            network=net,
            field=field,
            traversal=trav,
            tables={"network_nodes": pd.DataFrame({"a": [1]})},
        )
    with pytest.raises(InvalidParameterError, match="reserved"):
        ogio.write_gpkg(
            tmp_path / "t.gpkg",
            network=net,
            field=field,
            traversal=trav,
            run={"edge_attributes": "mine"},
        )
