"""Line-layer sources: snapping, CRS handling, one-way and cost fields, bad input."""

from __future__ import annotations

import geopandas as gpd
import networkx as nx
import numpy as np
import pytest
import shapely
from helpers import data_file

import oopgis as og
from oopgis.errors import CRSError, InputFileError
from oopgis.sources import endpoints, osm
from oopgis.sources.lines import OnewayWarning, network_from_lines


def _layer(tmp_path, lines, *, crs="EPSG:32616", name="l.gpkg", **cols):
    df = gpd.GeoDataFrame(cols, geometry=list(lines), crs=crs)
    path = tmp_path / name
    df.to_file(path)
    return path


def test_endpoints_snap_within_tolerance(tmp_path):
    lines = [
        shapely.LineString([(0, 0), (100, 0)]),
        shapely.LineString([(100.3, 0.1), (100, 100)]),  # 0.32 m gap
        shapely.LineString([(100, 100), (50, 150), (0, 100)]),  # curved
    ]
    path = _layer(tmp_path, lines)
    net = network_from_lines(path, tolerance=0.5)
    assert net.n_nodes == 4 and net.n_edges == 3
    assert len(np.unique(endpoints.components(net))) == 1
    assert not net.straight
    loose = network_from_lines(path, tolerance=0.1)
    assert loose.n_nodes == 5 and len(np.unique(endpoints.components(loose))) == 2
    # edges end exactly on their (snapped) nodes
    for (a, b), g in zip(net.edges, net.geometry, strict=True):
        c = shapely.get_coordinates(g)
        np.testing.assert_allclose(c[0], net.xy[a])
        np.testing.assert_allclose(c[-1], net.xy[b])


def test_geographic_layer_goes_to_utm(tmp_path):
    lines = [shapely.LineString([(-85.481, 32.606), (-85.480, 32.607)])]
    net = network_from_lines(_layer(tmp_path, lines, crs="EPSG:4326", name="g.geojson"))
    assert net.crs.to_epsg() == 32616
    assert 100 < net.length[0] < 200


def test_parallel_lines_and_rings(tmp_path):
    lines = [
        shapely.LineString([(0, 0), (100, 0)]),
        shapely.LineString([(0, 0), (50, 40), (100, 0)]),  # a longer parallel street
        shapely.LineString([(0, 0), (0, 10), (10, 10), (0, 0)]),  # a closed ring: dropped
    ]
    net = network_from_lines(_layer(tmp_path, lines))
    assert net.n_edges == 3 and net.n_nodes == 3  # the longer one split at its midpoint
    assert net.length.sum() == pytest.approx(100 + 2 * np.hypot(50, 40))


def test_oneway_field(tmp_path):
    lines = [shapely.LineString([(0, 0), (100, 0)]), shapely.LineString([(100, 0), (200, 0)])]
    path = _layer(tmp_path, lines, oneway=["yes", "no"])
    with pytest.warns(OnewayWarning, match="1 one-way"):
        net = network_from_lines(path, oneway_field="oneway")
    assert net.n_edges == 2
    with pytest.raises(InputFileError, match="undirected"):
        network_from_lines(path, oneway_field="oneway", oneway="error")
    with pytest.raises(InputFileError, match="no field"):
        network_from_lines(path, oneway_field="dir")


def test_cost_field(tmp_path):
    lines = [shapely.LineString([(0, 0), (100, 0)]), shapely.LineString([(100, 0), (200, 0)])]
    path = _layer(tmp_path, lines, c=[150.0, 300.0], f=[0.5, 2.0])
    net = network_from_lines(path, cost_field="c")
    assert sorted(net.length) == [150.0, 300.0] and net.heuristic == "euclidean"
    fac = network_from_lines(path, cost_field="f", cost_mode="factor")
    assert sorted(fac.length) == [50.0, 200.0] and fac.heuristic == "none"
    bad = _layer(tmp_path, lines, name="b.gpkg", c=[1.0, -1.0])
    with pytest.raises(InputFileError, match="> 0"):
        network_from_lines(bad, cost_field="c")


def test_bad_line_layers(tmp_path):
    with pytest.raises(InputFileError, match="does not exist"):
        network_from_lines(tmp_path / "none.gpkg")
    pts = _layer(tmp_path, [shapely.Point(0, 0)], name="p.gpkg")
    with pytest.raises(InputFileError, match="no line features"):
        network_from_lines(pts)
    junk = tmp_path / "junk.geojson"
    junk.write_text("{not json")
    with pytest.raises(InputFileError):
        network_from_lines(junk)
    df = gpd.GeoDataFrame(geometry=[shapely.LineString([(0, 0), (1, 0)])])
    with pytest.raises(CRSError, match="no CRS"):
        network_from_lines(df)
    assert network_from_lines(df, crs="EPSG:32616").n_edges == 1


def test_osm_network_round_trips_through_a_gpkg(tmp_path):
    # what the QGIS plugin does: an edge layer written out, read back as lines
    net = osm.network_from_osm_file(data_file("osm/aguascalientes.osm.bz2"))
    df = gpd.GeoDataFrame({"length": net.length}, geometry=list(net.geometry), crs=net.crs)
    path = tmp_path / "edges.gpkg"
    df.to_file(path)
    back = network_from_lines(path, tolerance=0.01)
    assert back.n_edges == net.n_edges and back.n_nodes == net.n_nodes
    s = net.nearest_node(*net.xy[0])[0]
    t = int(np.argmax(np.hypot(*(net.xy - net.xy[0]).T)))
    a = og.reset_disambiguation(net, og.ObstacleField.empty(crs=net.crs), s, t).cost
    bs = back.nearest_node(*net.xy[s])[0]
    bt = back.nearest_node(*net.xy[t])[0]
    b = nx.shortest_path_length(back.to_networkx(), bs, bt, weight="length")
    assert a == pytest.approx(b, rel=1e-9)
