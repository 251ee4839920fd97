"""Line-layer sources: noding, snapping, CRS handling, one-way and cost fields, bad input."""

from __future__ import annotations

import geopandas as gpd
import networkx as nx
import numpy as np
import pytest
import shapely
from helpers import data_file

import oopgis as og
from oopgis.errors import CRSError, InputFileError, InvalidParameterError
from oopgis.sources import LinesOptions, ReadOptions, endpoints, osm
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
    net = network_from_lines(path, options=LinesOptions(tolerance=0.5))
    assert net.n_nodes == 4 and net.n_edges == 3
    assert len(np.unique(endpoints.components(net))) == 1
    assert not net.straight
    loose = network_from_lines(path, options=LinesOptions(tolerance=0.1))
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
        net = network_from_lines(path, options=LinesOptions(oneway_field="oneway"))
    assert net.n_edges == 2
    with pytest.raises(InputFileError, match="undirected"):
        network_from_lines(path, options=LinesOptions(oneway_field="oneway", oneway="error"))
    with pytest.raises(InputFileError, match="no field"):
        network_from_lines(path, options=LinesOptions(oneway_field="dir"))


def test_cost_field(tmp_path):
    lines = [shapely.LineString([(0, 0), (100, 0)]), shapely.LineString([(100, 0), (200, 0)])]
    path = _layer(tmp_path, lines, c=[150.0, 300.0], f=[0.5, 2.0])
    net = network_from_lines(path, options=LinesOptions(cost_field="c"))
    assert sorted(net.length) == [150.0, 300.0] and net.heuristic == "euclidean"
    fac = network_from_lines(path, options=LinesOptions(cost_field="f", cost_mode="factor"))
    assert sorted(fac.length) == [50.0, 200.0] and fac.heuristic == "none"
    bad = _layer(tmp_path, lines, name="b.gpkg", c=[1.0, -1.0])
    with pytest.raises(InputFileError, match="> 0"):
        network_from_lines(bad, options=LinesOptions(cost_field="c"))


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
    assert network_from_lines(df, read=ReadOptions(crs="EPSG:32616")).n_edges == 1


def test_osm_network_round_trips_through_a_gpkg(tmp_path):
    # what the QGIS plugin does: an edge layer written out, read back as lines
    net = osm.network_from_osm_file(data_file("osm/aguascalientes.osm.bz2"))
    df = gpd.GeoDataFrame({"length": net.length}, geometry=list(net.geometry), crs=net.crs)
    path = tmp_path / "edges.gpkg"
    df.to_file(path)
    # an edge layer is already noded; without its bridge/tunnel/layer fields, noding it again
    # would join the streets that cross under bridges: trust its topology
    back = network_from_lines(path, options=LinesOptions(tolerance=0.01, node=False))
    assert back.n_edges == net.n_edges and back.n_nodes == net.n_nodes
    assert network_from_lines(path, options=LinesOptions(tolerance=0.01)).n_nodes > net.n_nodes
    s = net.nearest_node(*net.xy[0])[0]
    t = int(np.argmax(np.hypot(*(net.xy - net.xy[0]).T)))
    a = og.reset_disambiguation(net, og.ObstacleField.empty(crs=net.crs), s, t).cost
    bs = back.nearest_node(*net.xy[s])[0]
    bt = back.nearest_node(*net.xy[t])[0]
    b = nx.shortest_path_length(back.to_networkx(), bs, bt, weight="length")
    assert a == pytest.approx(b, rel=1e-9)


# -- noding ---------------------------------------------------------------------------------------


def _frame(lines, crs="EPSG:32616", **cols):
    return gpd.GeoDataFrame(cols, geometry=list(lines), crs=crs)


def _degrees(net):
    return np.bincount(net.edges.ravel(), minlength=net.n_nodes)


def test_crossing_and_touching_lines_are_noded(tmp_path):
    lines = [
        shapely.LineString([(0, 0), (100, 0)]),
        shapely.LineString([(50, -50), (50, 50)]),  # crosses the first at (50, 0)
        shapely.LineString([(80, 40), (80, 0)]),  # ends on the first's interior (a T)
        shapely.LineString([(20, 30), (20, 0.3)]),  # stops 0.3 m short of it (within tolerance)
        shapely.LineString([(35, 30), (35, 2)]),  # 2 m short: a dead end
    ]
    path = _layer(tmp_path, lines, label=["a", "b", "c", "d", "e"])
    net = network_from_lines(path)
    report = og.sources.lines.noding_report(net)
    # one new node (the crossing); the T-junctions reuse the end points of the lines ending there
    assert report.nodes_added == 1 and report.crossings_kept_apart == 0
    assert report.features == 5 and report.pieces == 9 and report.levels == "none"
    assert net.n_nodes == 11 and net.n_edges == 9
    assert sorted(_degrees(net)) == [1] * 8 + [3, 3, 4]  # (35, 2) stays a dead end
    assert net.length.sum() == pytest.approx(100 + 100 + 40 + 30 + 28, abs=0.5)
    # every piece carries its feature's fields
    names = net.edge_data["label"].to_numpy()
    assert sorted(names) == ["a", "a", "a", "a", "b", "b", "c", "d", "e"]
    for e, g in enumerate(net.geometry):
        assert g.distance(lines["abcde".index(names[e])]) < 0.5
    raw = network_from_lines(path, options=LinesOptions(node=False))
    assert raw.n_nodes == 10 and raw.n_edges == 5
    assert len(np.unique(endpoints.components(raw))) == 5
    assert og.sources.lines.noding_report(raw).noded is False


def test_noding_keeps_parallel_pieces_and_rings(tmp_path):
    lines = [
        shapely.LineString([(0, 0), (100, 0)]),
        # crosses the street twice: between the crossings, two pieces join the same two nodes
        shapely.LineString([(20, -10), (30, 10), (70, 10), (80, -10)]),
        # a roundabout (a closed way) met only where it closes: a ring, dropped
        shapely.LineString([(200, 0), (210, 10), (220, 0), (210, -10), (200, 0)]),
        shapely.LineString([(100, 0), (200, 0)]),
    ]
    net = network_from_lines(_frame(lines))
    assert net.length.sum() == pytest.approx(sum(g.length for g in lines) - lines[2].length)
    assert og.sources.lines.noding_report(net).nodes_added == 2
    # street: 3 pieces; the other: 3 pieces, its middle one parallel to the street's (split at
    # its midpoint: both survive); the link street
    assert net.n_edges == 3 + 4 + 1
    lines.append(shapely.LineString([(220, 0), (300, 0)]))  # meets the roundabout at (220, 0)
    both = network_from_lines(_frame(lines))
    assert both.length.sum() == pytest.approx(sum(g.length for g in lines))
    assert both.n_edges == 3 + 4 + 1 + 3 + 1  # the roundabout: two parallel halves, one split


def test_osm_bridges_and_layers_are_not_joined_where_they_cross():
    tags = [
        None,
        '"bridge"=>"yes","layer"=>"1","surface"=>"asphalt"',
        '"bridge"=>"viaduct","layer"=>"1"',
        '"layer"=>"-1","tunnel"=>"yes"',
        None,
    ]
    lines = [
        shapely.LineString([(0, 0), (100, 0)]),  # a street at grade
        shapely.LineString([(50, -50), (50, 50)]),  # a bridge over it: kept apart
        shapely.LineString([(40, 30), (60, 30)]),  # a bridge crossing it on its deck: joined
        shapely.LineString([(70, -50), (70, 50)]),  # a tunnel under the street: kept apart
        shapely.LineString([(50, 50), (50, 80)]),  # continues the bridge at its end: joined
    ]
    df = _frame(lines, osm_id=[1, 2, 3, 4, 5], highway="residential", other_tags=tags)
    net = network_from_lines(df)
    report = og.sources.lines.noding_report(net)
    assert report.levels == "osm" and report.crossings_kept_apart == 2
    assert report.nodes_added == 1  # bridge x layer-1 street
    assert len(np.unique(endpoints.components(net))) == 3  # street, bridge + deck, tunnel
    assert sorted(net.edge_data["osm_id"]) == [1, 2, 2, 3, 3, 4, 5]
    # a street sharing a vertex with the bridge (an OSM node they share) is joined there
    ramp = shapely.LineString([(10, 10), (50, 10), (90, 10)])
    bridge = shapely.LineString([(50, -50), (50, 10), (50, 50)])
    shared = network_from_lines(_frame([lines[0], bridge, ramp], other_tags=[None, tags[1], None]))
    assert og.sources.lines.noding_report(shared).crossings_kept_apart == 1
    assert len(np.unique(endpoints.components(shared))) == 2  # street | bridge + ramp
    # the same tags as fields (an osmnx edge layer) mean the same
    cols = _frame(lines[:2], bridge=[None, "yes"], layer=[None, "1"])
    assert og.sources.lines.noding_report(network_from_lines(cols)).crossings_kept_apart == 1
    # every crossing is a junction when nothing says otherwise
    plain = network_from_lines(_frame(lines))
    assert len(np.unique(endpoints.components(plain))) == 1


def test_level_field_joins_levels_only_at_shared_end_points():
    lines = [
        shapely.LineString([(0, 0), (100, 0)]),  # level 0
        shapely.LineString([(50, -50), (50, 50)]),  # level 1 crossing it: kept apart
        shapely.LineString([(100, 0), (100, 50)]),  # level 1, shares an end point: joined
        shapely.LineString([(80, 40), (80, 0)]),  # level 1 ending on level 0's interior: apart
        shapely.LineString([(30, 40), (70, 40)]),  # level 1 crossing level 1: joined
    ]
    df = _frame(lines, deck=[0, 1, 1, 1, 1])
    net = network_from_lines(df, options=LinesOptions(level_field="deck"))
    report = og.sources.lines.noding_report(net)
    assert report.levels == "field:deck" and report.crossings_kept_apart == 2
    assert report.nodes_added == 1
    comps = endpoints.components(net)
    assert len(np.unique(comps)) == 3  # street + end-joined line | cross pair | the T
    assert net.n_edges == 1 + 2 + 1 + 1 + 2
    assert "('deck' levels)" in report.summary()
    with pytest.raises(InputFileError, match="no field 'floor'"):
        network_from_lines(df, options=LinesOptions(level_field="floor"))


def test_noded_costs_are_shared_by_length():
    lines = [shapely.LineString([(0, 0), (100, 0)]), shapely.LineString([(25, -10), (25, 10)])]
    df = _frame(lines, c=[400.0, 20.0])
    net = network_from_lines(df, options=LinesOptions(cost_field="c"))
    assert net.length.sum() == pytest.approx(420.0)
    assert sorted(net.length) == pytest.approx([10.0, 10.0, 100.0, 300.0])
    fac = network_from_lines(df, options=LinesOptions(cost_field="c", cost_mode="factor"))
    assert fac.length.sum() == pytest.approx(400.0 * 100 + 20.0 * 20)


def test_noding_reads_a_pbf_lines_layer_with_a_filter():
    pbf = data_file("osm/aguascalientes.osm.pbf")
    notes = []
    net = network_from_lines(
        pbf, options=LinesOptions(layer="lines", where="highway IS NOT NULL"), note=notes.append
    )
    assert net.edge_data["highway"].notna().all()
    report = og.sources.lines.noding_report(net)
    assert report.features == 674 and report.nodes_added > 100
    assert 0 < report.crossings_kept_apart < 30  # the bridges over at-grade streets
    assert notes == [report.summary()] and notes[0].startswith("noding: 674 lines")
    with pytest.raises(InputFileError, match="cannot read"):
        network_from_lines(pbf, options=LinesOptions(layer="lines", where="no_such_field = 1"))
    with pytest.raises(InvalidParameterError, match="filter a GeoDataFrame"):
        network_from_lines(
            _frame([shapely.LineString([(0, 0), (1, 0)])]), options=LinesOptions(where="x = 1")
        )
