"""GeoDataFrames in and out: networks (osmnx-style), traversals, obstacles, windows, summaries."""

from __future__ import annotations

import re
from pathlib import Path

import geopandas as gpd
import numpy as np
import osmnx as ox
import pandas as pd
import pyproj
import pytest
import shapely
from geopandas.testing import assert_geodataframe_equal
from helpers import data_file, run_with_both_outcomes

import oopgis as og
from oopgis import io as ogio
from oopgis.errors import CRSError, InvalidParameterError, NetworkError, ObstacleError
from oopgis.network import OSM_ATTRIBUTION
from oopgis.sources import osm

#: The user guide page with the GeoDataFrame example.
GUIDE = Path(__file__).resolve().parents[1] / "docs" / "guide" / "python.md"
UTM13 = pyproj.CRS.from_epsg(32613)


@pytest.fixture(scope="module")
def osm_graph():
    """The osmnx graph of the shipped Aguascalientes extract (unprojected, lon/lat)."""
    return ox.graph_from_xml(data_file("osm/aguascalientes.osm.bz2"), retain_all=False)


@pytest.fixture(scope="module")
def osm_net():
    return osm.network_from_osm_file(data_file("osm/aguascalientes.osm.bz2"))


def _assert_same_network(a: og.Network, b: og.Network, *, attributes: bool = True) -> None:
    assert np.array_equal(a.xy, b.xy)
    assert np.array_equal(a.edges, b.edges)
    if attributes:
        assert np.array_equal(a.length, b.length)
    else:  # lengths recomputed from reversed shapes may differ in the last bit
        assert np.allclose(a.length, b.length, rtol=1e-12, atol=0)
    assert (a.crs is None and b.crs is None) or a.crs == b.crs
    if a.node_ids is None:
        assert b.node_ids is None
    else:
        assert b.node_ids is not None
        assert a.node_ids.dtype == b.node_ids.dtype
        assert np.array_equal(a.node_ids, b.node_ids)
    if a.geometry is None:
        assert b.geometry is None
    else:
        assert b.geometry is not None
        assert bool(shapely.equals_exact(a.geometry, b.geometry, tolerance=0.0).all()) or (
            not attributes and shapely.equals_exact(a.geometry, b.geometry, 1e-9).all()
        )
    assert (a.name, a.attribution) == (b.name, b.attribution)
    if attributes:
        if a.edge_data is None:
            assert b.edge_data is None
        else:
            pd.testing.assert_frame_equal(a.edge_data, b.edge_data)


# -- networks -------------------------------------------------------------------------------------
def test_osm_network_to_gdfs_is_osmnx_shaped(osm_net):
    nodes, edges = osm_net.to_gdfs()
    assert nodes.index.name == "osmid"
    assert list(nodes.columns) == ["x", "y", "geometry"]
    assert np.array_equal(nodes.index.to_numpy(), osm_net.node_ids)
    assert np.array_equal(nodes[["x", "y"]].to_numpy(), osm_net.xy)
    assert list(edges.index.names) == ["u", "v", "key"]
    assert len(edges) == osm_net.n_edges and edges.index.is_unique
    for col in ("osmid", "highway", "name", "oneway", "length", "geometry"):
        assert col in edges.columns
    assert nodes.crs == edges.crs == osm_net.crs == UTM13
    u = edges.index.get_level_values("u").to_numpy()
    assert np.array_equal(u, osm_net.node_ids[osm_net.edges[:, 0]])
    # real geometry, oriented from u to v
    assert bool(shapely.equals_exact(edges.geometry.to_numpy(), osm_net.geometry, 0.0).all())
    starts = shapely.get_coordinates(shapely.get_point(edges.geometry.to_numpy(), 0))
    assert np.array_equal(starts, osm_net.xy[osm_net.edges[:, 0]])
    assert osm.graph_to_network is not None and osm_net.attribution == osm.OSM_ATTRIBUTION
    assert OSM_ATTRIBUTION == osm.OSM_ATTRIBUTION
    only_nodes = osm_net.to_gdfs(edges=False)
    assert isinstance(only_nodes, gpd.GeoDataFrame) and len(only_nodes) == osm_net.n_nodes
    with pytest.raises(InvalidParameterError):
        osm_net.to_gdfs(nodes=False, edges=False)


def test_osm_network_gdfs_round_trip(osm_net):
    nodes, edges = osm_net.to_gdfs()
    back = og.Network.from_gdfs(nodes, edges)
    _assert_same_network(osm_net, back)
    assert back.heuristic == osm_net.heuristic


def test_lattice_gdfs_round_trip_keeps_the_layout():
    net = og.lattice(21, 21, diagonal=True)
    nodes, edges = net.to_gdfs()
    assert nodes.index.name == "node" and edges.crs is None
    back = og.Network.from_gdfs(nodes, edges)
    _assert_same_network(net, back)
    assert back.straight and back.edge_data is None
    assert (back.heuristic, back.grid, back.spacing) == (net.heuristic, net.grid, net.spacing)
    # an edited frame is no longer the lattice: no layout, no octile heuristic
    cut = og.Network.from_gdfs(nodes, edges.iloc[1:])
    assert cut.grid is None and cut.heuristic == "euclidean" and cut.n_edges == net.n_edges - 1


def test_from_gdfs_errors(osm_net):
    nodes, edges = osm_net.to_gdfs()
    with pytest.raises(CRSError, match=r"WGS 84 / UTM zone 13N.*WGS 84\b"):
        og.Network.from_gdfs(nodes, edges.to_crs(4326))
    with pytest.raises(NetworkError, match="not in the nodes"):
        og.Network.from_gdfs(nodes.iloc[1:], edges)
    with pytest.raises(NetworkError, match="GeoDataFrame"):
        og.Network.from_gdfs(pd.DataFrame(nodes), edges)


def test_from_osmnx_is_the_osm_source_conversion(osm_graph):
    net = og.Network.from_osmnx(osm_graph, name="aguascalientes.osm.bz2")
    _assert_same_network(net, osm.graph_to_network(osm_graph, name="aguascalientes.osm.bz2"))
    assert net.crs == UTM13  # projected to its UTM zone
    assert {"osmid", "highway", "name"} <= set(net.edge_data.columns)
    # an already projected graph is taken as it is
    projected = og.Network.from_osmnx(ox.project_graph(osm_graph))
    assert projected.crs == UTM13 and projected.n_edges == net.n_edges
    assert np.allclose(projected.xy, net.xy, atol=1e-6)


def test_to_osmnx_feeds_osmnx(osm_net):
    G = osm_net.to_osmnx()
    assert G.is_multigraph() and G.is_directed() and G.graph["crs"] == osm_net.crs
    gdf_nodes, gdf_edges = ox.graph_to_gdfs(G)
    assert len(gdf_nodes) == osm_net.n_nodes
    assert len(gdf_edges) == 2 * osm_net.n_edges  # both directions, as osmnx stores streets
    assert gdf_edges.crs == osm_net.crs
    one_way = ox.graph_to_gdfs(osm_net.to_osmnx(bidirectional=False), nodes=False)
    assert len(one_way) == osm_net.n_edges
    # and back: the two directions collapse to the same network
    _assert_same_network(og.Network.from_osmnx(G, name=osm_net.name), osm_net, attributes=False)
    # osmnx's own frames are accepted too (every arc an edge)
    from_frames = og.Network.from_gdfs(gdf_nodes, gdf_edges)
    assert from_frames.n_edges == 2 * osm_net.n_edges and from_frames.crs == osm_net.crs
    assert np.array_equal(from_frames.node_ids, gdf_nodes.index.to_numpy())


def test_from_gdfs_projects_lonlat_frames(osm_graph):
    gdf_nodes, gdf_edges = ox.graph_to_gdfs(osm_graph)
    net = og.Network.from_gdfs(gdf_nodes, gdf_edges)
    assert net.crs == UTM13
    assert bool((net.length >= np.hypot(*(net.xy[net.edges[:, 1]] - net.xy[net.edges[:, 0]]).T)
                 - 1e-9).all())  # fmt: skip


def test_lattice_to_osmnx():
    net = og.lattice(5, 4)
    gdf_nodes, gdf_edges = ox.graph_to_gdfs(net.to_osmnx())
    assert len(gdf_nodes) == 20 and len(gdf_edges) == 2 * net.n_edges
    back = og.Network.from_osmnx(net.to_osmnx(), name=net.name, attribution=net.attribution)
    assert back.crs is None  # a local frame stays local, it is not taken for degrees
    assert np.array_equal(back.xy, net.xy)
    order = np.lexsort(net.edges.T[::-1])  # from_osmnx orders edges by node pair
    assert np.array_equal(back.edges, net.edges[order])
    assert np.allclose(back.length, net.length[order])


# -- traversals -----------------------------------------------------------------------------------
def _read(path: Path, layer: str) -> gpd.GeoDataFrame:
    return gpd.read_file(path, layer=layer, engine="pyogrio")


@pytest.mark.parametrize("crs", [None, "EPSG:32613"])
def test_traversal_to_gdf_matches_the_geopackage(tmp_path, crs):
    sc, field, trav = run_with_both_outcomes(crs=crs)
    frames = trav.to_gdf(sc.network)
    assert isinstance(frames, og.policies.TraversalFrames)
    route, legs, events = frames
    assert len(route) == 1 and len(legs) == trav.replans + 1
    assert len(events) == trav.n_disambiguations > 0
    row = route.iloc[0]
    assert (row["cost"], row["length"], row["n_disambiguations"]) == (
        trav.cost,
        trav.length,
        trav.n_disambiguations,
    )
    assert (row["status"], row["policy"]) == (trav.status, trav.policy)
    dest = ogio.write_gpkg(
        tmp_path / "run.gpkg", network=sc.network, field=field, traversal=trav, window=sc.window
    )
    for layer, frame in (("route", route), ("route_legs", legs), ("disambiguations", events)):
        stored = _read(dest, layer)
        if crs is None:
            stored = stored.set_crs(None, allow_override=True)
        assert_geodataframe_equal(stored, frame, check_crs=crs is not None)
    assert frames.route.crs == sc.network.crs


def test_osm_traversal_to_gdf_follows_the_streets(tmp_path, osm_net):
    sc = og.scenarios.real_scenario(
        osm_net, radius=20.0, cost=40.0, window=og.scenarios.WindowOptions(factor=0.8)
    )
    comp = og.Composition.mixed_single(og.Uniform(30), n_true=10)
    field = og.sample_field(sc.window, comp, np.random.default_rng(7), radius=20.0, cost=40.0)
    trav = og.reset_disambiguation(osm_net, field, sc.source, sc.target)
    route, legs, events = trav.to_gdf(osm_net)
    assert route.crs == UTM13
    assert route.geometry.iloc[0].length == pytest.approx(trav.length)
    assert legs["length"].sum() == pytest.approx(trav.length)
    dest = ogio.write_gpkg(tmp_path / "osm.gpkg", network=osm_net, field=field, traversal=trav)
    assert {"source_osmid", "target_osmid"} <= set(route.columns)  # OSM node ids
    for layer, frame in (("route", route), ("route_legs", legs), ("disambiguations", events)):
        stored = _read(dest, layer)
        for col in [c for c in frame.columns if c.endswith("_osmid")]:
            # nullable integers (NULL for nodes oopgis made) come back as numbers
            stored[col] = stored[col].astype("Int64")
        assert_geodataframe_equal(stored, frame)
    other = og.lattice(5, 5)
    with pytest.raises(InvalidParameterError):
        trav.to_gdf(other)


# -- obstacle fields ------------------------------------------------------------------------------
def _field(crs=UTM13) -> og.ObstacleField:
    rng = np.random.default_rng(3)
    k = 12
    return og.ObstacleField(
        centers=rng.uniform(0, 500, (k, 2)) + [780000.0, 2420000.0],
        radius=rng.uniform(5, 20, k),
        truth=rng.random(k) < 0.5,
        p=rng.random(k),
        cost=rng.uniform(1, 10, k),
        crs=crs,
    )


def _assert_same_field(a: og.ObstacleField, b: og.ObstacleField) -> None:
    for name in ("centers", "radius", "truth", "p", "cost"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert (a.crs is None and b.crs is None) or a.crs == b.crs


def test_field_gdf_round_trip():
    field = _field()
    gdf = field.to_gdf()
    assert list(gdf.columns) == ["id", "x", "y", "radius", "truth", "p", "cost", "geometry"]
    assert gdf.crs == UTM13 and (gdf.geom_type == "Polygon").all()
    _assert_same_field(field, og.ObstacleField.from_gdf(gdf))
    _assert_same_field(field, og.ObstacleField.from_gdf(gdf.iloc[::-1]))  # ordered by id
    empty = og.ObstacleField.empty(crs=UTM13)
    _assert_same_field(empty, og.ObstacleField.from_gdf(empty.to_gdf()))


def test_field_from_points_and_disks():
    field = _field()
    pts = gpd.GeoDataFrame(
        {"truth": field.truth, "p": field.p, "cost": field.cost},
        geometry=shapely.points(field.centers),
        crs=UTM13,
    )
    scalar = og.ObstacleField.from_gdf(pts, radius=7.5)
    assert np.array_equal(scalar.centers, field.centers) and (scalar.radius == 7.5).all()
    pts["radius"] = field.radius
    _assert_same_field(field, og.ObstacleField.from_gdf(pts))
    # disk polygons only: centres and radii from the outlines
    disks = field.to_gdf()[["truth", "p", "cost", "geometry"]]
    back = og.ObstacleField.from_gdf(disks)
    assert np.allclose(back.centers, field.centers, rtol=0, atol=1e-6)
    assert np.allclose(back.radius, field.radius, rtol=1e-9)
    assert np.array_equal(back.truth, field.truth)
    with pytest.raises(ObstacleError, match="cost"):
        og.ObstacleField.from_gdf(pts.drop(columns=["cost"]))
    with pytest.raises(CRSError, match="UTM zone 13N.*WGS 84"):
        og.ObstacleField.from_gdf(pts, crs=4326)


def test_read_obstacles_uses_the_same_reader(tmp_path):
    sc, field, trav = run_with_both_outcomes()
    dest = ogio.write_gpkg(tmp_path / "r.gpkg", network=sc.network, field=field, traversal=trav)
    _assert_same_field(field, ogio.read_obstacles(dest))
    _assert_same_field(field, og.ObstacleField.from_gdf(_read(dest, "obstacles")))


# -- windows and summaries ------------------------------------------------------------------------
def test_window_from_gdf():
    box = shapely.box(780000, 2420000, 780500, 2420500)
    gdf = gpd.GeoDataFrame({"a": [1, 2]}, geometry=[box, shapely.Point(0, 0)], crs=UTM13)
    win = og.Window.from_gdf(gdf)
    assert win.crs == UTM13 and win.geometry.equals(box)
    assert og.Window.from_geometry(gdf.geometry).geometry.equals(box)
    lonlat = og.Window.from_gdf(gdf.to_crs(4326))
    assert lonlat.crs == UTM13 and lonlat.area == pytest.approx(win.area, rel=1e-6)
    with pytest.raises(CRSError, match="UTM zone 13N.*WGS 84"):
        og.Window.from_geometry(gdf.geometry, crs=4326)
    with pytest.raises(og.errors.WindowError, match="no polygon"):
        og.Window.from_gdf(gdf.iloc[1:])


def test_summaries_take_geoseries_and_multipoints():
    win = og.Window.rectangle(780000, 2420000, 780500, 2420500, crs=UTM13)
    xy = og.Poisson(4e-4).sample(win, np.random.default_rng(5))
    expect = og.kest(xy, win)
    series = gpd.GeoSeries(shapely.points(xy), crs=UTM13)
    pd.testing.assert_frame_equal(og.kest(series, win), expect)
    pd.testing.assert_frame_equal(og.kest(gpd.GeoDataFrame(geometry=series), win), expect)
    pd.testing.assert_frame_equal(og.kest(shapely.MultiPoint(xy), win), expect)
    pd.testing.assert_frame_equal(og.lest(series, win), og.lest(xy, win))
    pd.testing.assert_frame_equal(og.summaries.pcf(series, win), og.summaries.pcf(xy, win))
    assert og.summaries.close_pairs(series, 10.0) == og.summaries.close_pairs(xy, 10.0)
    env = og.envelope(og.Poisson(4e-4), win, np.random.default_rng(1), nsim=3, observed=series)
    assert np.array_equal(env["obs"].to_numpy(), expect["k"].to_numpy(), equal_nan=True)
    with pytest.raises(CRSError, match=r"WGS 84\).*UTM zone 13N"):
        og.kest(series.to_crs(4326), win)
    with pytest.raises(CRSError, match="local frame"):
        og.kest(series, og.Window.rectangle(0, 0, 10, 10))
    with pytest.raises(InvalidParameterError, match="Points"):
        og.kest(gpd.GeoSeries([win.geometry], crs=UTM13), win)


# -- the user guide's example ----------------------------------------------------------------------
def test_guide_geodataframe_example_runs():
    text = GUIDE.read_text(encoding="utf-8")
    found = re.search(r"<!-- example: geodataframes -->\s*```python\n(.*?)```", text, re.DOTALL)
    assert found, "docs/guide/python.md lost its GeoDataFrame example"
    scope: dict = {}
    exec(compile(found.group(1), "docs/guide/python.md", "exec"), scope)  # noqa: S102 - our guide
    for name in ("route", "legs", "events", "nodes", "edges"):
        assert isinstance(scope[name], gpd.GeoDataFrame), name
    assert scope["route"].crs == scope["net"].crs == UTM13
    assert scope["route"]["status"].iloc[0] == scope["trav"].status
