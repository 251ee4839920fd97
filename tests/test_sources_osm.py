"""OpenStreetMap sources on the offline extracts in data/osm (no network access)."""

from __future__ import annotations

import bz2
import time

import networkx as nx
import numpy as np
import pytest
import shapely
from helpers import data_file

import oopgis as og
from oopgis.errors import InputFileError, InvalidParameterError, SourceUnavailableError
from oopgis.incidence import incidence
from oopgis.sources import OsmOptions, osm


@pytest.fixture(scope="module")
def agu_xml():
    return data_file("osm/aguascalientes.osm.bz2")


@pytest.fixture(scope="module")
def agu_pbf():
    return data_file("osm/aguascalientes.osm.pbf")


@pytest.fixture(scope="module")
def agu(agu_xml):
    return osm.network_from_osm_file(agu_xml, retain_all=True)


def _edge_set(net):
    ids = net.node_ids
    return {
        (int(ids[a]), int(ids[b])): (round(float(ell), 6), geom.wkb_hex)
        for (a, b), ell, geom in zip(net.edges, net.length, net.geometry, strict=True)
    }


def test_xml_and_pbf_give_the_same_graph(agu, agu_pbf):
    pbf = osm.network_from_osm_file(agu_pbf, retain_all=True)
    assert sorted(agu.node_ids.tolist()) == sorted(pbf.node_ids.tolist())
    assert _edge_set(agu) == _edge_set(pbf)
    assert pbf.crs.equals(agu.crs)


def test_aguascalientes_matches_the_data_readme(agu):
    # README: osmnx 2.1 graph_from_xml(retain_all=True) -> 1,527 nodes; midpoint nodes of
    # split parallel edges have negative ids
    assert int((agu.node_ids >= 0).sum()) == 1527
    assert agu.crs.to_epsg() == 32613  # UTM 13N
    assert agu.attribution == osm.OSM_ATTRIBUTION
    assert agu.geometry is not None and not agu.straight
    curved = shapely.get_num_coordinates(agu.geometry) > 2
    assert curved.sum() > 50  # simplification leaves curved streets
    chord = np.hypot(*(agu.xy[agu.edges[:, 1]] - agu.xy[agu.edges[:, 0]]).T)
    assert (agu.length >= chord - 1e-6).all()  # Euclidean A* stays admissible
    np.testing.assert_allclose(agu.length, shapely.length(agu.geometry))


@pytest.mark.slow
def test_helsinki_loads(tmp_path):
    path = data_file("osm/helsinki.osm.bz2")
    t0 = time.perf_counter()
    net = osm.network_from_osm_file(path, retain_all=True)
    seconds = time.perf_counter() - t0
    assert int((net.node_ids >= 0).sum()) == 14291
    assert net.crs.to_epsg() == 32635
    assert seconds < 30  # benchmark target 10 s; loose here for slow CI machines
    main = osm.network_from_osm_file(path)  # largest component only
    assert main.n_nodes < net.n_nodes
    labels = og.sources.endpoints.components(main)
    assert len(np.unique(labels)) == 1


def test_network_type_filters_the_ways(agu_xml):
    every = osm.network_from_osm_file(agu_xml)
    drive = osm.network_from_osm_file(agu_xml, network_type="drive")
    walk = osm.network_from_osm_file(agu_xml, network_type="walk")
    assert 0 < drive.n_edges < every.n_edges
    assert 0 < walk.n_edges <= every.n_edges
    import osmnx

    raw = osmnx.graph_from_xml(agu_xml, simplify=False, retain_all=True)
    assert set(drive.node_ids[drive.node_ids >= 0].tolist()) <= set(raw.nodes)
    highways = {h for _, _, h in raw.edges(data="highway")}
    assert "footway" in highways or "pedestrian" in highways or "service" in highways
    with pytest.raises(InvalidParameterError, match="network_type"):
        osm.network_from_osm_file(agu_xml, network_type="boat")


def test_parallel_streets_are_kept_as_split_edges(agu):
    mids = np.flatnonzero(agu.node_ids < 0)
    assert len(mids)
    deg = np.diff(agu.indptr)[mids]
    assert (deg == 2).all()


@pytest.mark.parametrize("kind", ["bz2", "xml", "pbf", "garbage", "missing"])
def test_bad_osm_files_are_one_line_input_errors(tmp_path, agu_xml, agu_pbf, kind):
    raw = bz2.decompress(agu_xml.read_bytes())
    if kind == "bz2":
        path = tmp_path / "cut.osm.bz2"
        path.write_bytes(agu_xml.read_bytes()[:20000])
    elif kind == "xml":
        path = tmp_path / "cut.osm"
        path.write_bytes(raw[: len(raw) // 2])
    elif kind == "pbf":
        path = tmp_path / "cut.osm.pbf"
        path.write_bytes(agu_pbf.read_bytes()[:20000])
    elif kind == "garbage":
        path = tmp_path / "junk.osm"
        path.write_text("this is not xml")
    else:
        path = tmp_path / "nothing.osm"
    with pytest.raises(InputFileError) as info:
        osm.network_from_osm_file(path)
    assert "\n" not in str(info.value)
    assert str(path) in str(info.value)


def test_osm_file_without_streets(tmp_path):
    path = tmp_path / "empty.osm"
    path.write_text('<?xml version="1.0"?><osm version="0.6"><node id="1" lat="0" lon="0"/></osm>')
    with pytest.raises(InputFileError):
        osm.network_from_osm_file(path)


def test_offline_queries_name_the_offline_route(monkeypatch):
    import osmnx
    import requests

    def offline(*args, **kwargs):
        raise requests.exceptions.ConnectionError("Failed to resolve 'nominatim'")

    for fn in ("graph_from_place", "graph_from_point", "graph_from_bbox", "graph_from_polygon"):
        monkeypatch.setattr(osmnx, fn, offline)
    calls = [
        lambda: osm.network_from_place("Auburn, AL"),
        lambda: osm.network_from_point((32.6066, -85.4808), 1000),
        lambda: osm.network_from_bbox((-85.49, 32.60, -85.47, 32.61)),
        lambda: osm.network_from_polygon(shapely.box(-85.49, 32.60, -85.47, 32.61)),
    ]
    for call in calls:
        with pytest.raises(SourceUnavailableError) as info:
            call()
        text = str(info.value)
        assert "--osm-file" in text and "\n" not in text


def test_online_path_projects_and_passes_options(monkeypatch, agu_xml):
    import osmnx

    seen = {}

    def fake(center, **kwargs):
        seen.update(kwargs, center=center)
        return osmnx.graph_from_xml(agu_xml)

    monkeypatch.setattr(osmnx, "graph_from_point", fake)
    net = osm.network_from_point((21.869, -102.27), 500, options=OsmOptions(network_type="drive"))
    assert seen["center"] == (21.869, -102.27) and seen["dist"] == 500.0
    assert seen["network_type"] == "drive"
    assert net.crs.to_epsg() == 32613 and net.attribution == osm.OSM_ATTRIBUTION
    with pytest.raises(InvalidParameterError):
        osm.network_from_point((200, 0), 500)
    with pytest.raises(InvalidParameterError):
        osm.network_from_bbox((1, 2, 0, 3))


def test_graphml_round_trip(tmp_path, agu_xml, agu):
    import osmnx

    G = osmnx.graph_from_xml(agu_xml, retain_all=True)
    path = tmp_path / "agu.graphml"
    osmnx.save_graphml(G, path)
    net = osm.network_from_graphml(path)
    assert _edge_set(net).keys() == _edge_set(agu).keys()
    np.testing.assert_allclose(np.sort(net.length), np.sort(agu.length), rtol=1e-9)
    bad = tmp_path / "bad.graphml"
    bad.write_text("<graphml")
    with pytest.raises(InputFileError):
        osm.network_from_graphml(bad)


def test_rd_without_obstacles_equals_networkx(agu_xml):
    import osmnx

    net = osm.network_from_osm_file(agu_xml)
    G = net.to_networkx()
    # the osmnx graph itself, projected, weights = projected edge geometry lengths
    Gp = osmnx.project_graph(osmnx.graph_from_xml(agu_xml))

    def w(u, v, d):
        return min(
            (e["geometry"].length if "geometry" in e else
             float(np.hypot(Gp.nodes[u]["x"] - Gp.nodes[v]["x"],
                            Gp.nodes[u]["y"] - Gp.nodes[v]["y"])))
            for e in d.values()
        )  # fmt: skip

    Gu = Gp.to_undirected(as_view=False)
    rng = np.random.default_rng(4)
    empty = og.ObstacleField.empty(crs=net.crs)
    for s, t in rng.choice(net.n_nodes, size=(8, 2)):
        if net.node_ids[s] < 0 or net.node_ids[t] < 0:
            continue
        trav = og.reset_disambiguation(net, empty, int(s), int(t))
        a, b = int(net.node_ids[s]), int(net.node_ids[t])
        ref = nx.shortest_path_length(G, a, b, weight="length")
        ref_osmnx = nx.shortest_path_length(Gu, a, b, weight=w)
        assert trav.cost == pytest.approx(ref, rel=1e-12, abs=1e-9)
        assert trav.cost == pytest.approx(ref_osmnx, rel=1e-9)


def test_curved_incidence_matches_shapely_brute_force(agu):
    rng = np.random.default_rng(11)
    k = 200
    # centres near curved streets, so the curvature decides many pairs
    curved = np.flatnonzero(shapely.get_num_coordinates(agu.geometry) > 3)
    near = shapely.line_interpolate_point(
        agu.geometry[rng.choice(curved, k)], rng.random(k), normalized=True
    )
    centers = shapely.get_coordinates(near) + rng.normal(0, 15, size=(k, 2))
    radius = rng.uniform(2, 30, size=k)
    field = og.ObstacleField(centers, radius, np.zeros(k, bool), np.full(k, 0.5), 5.0,
                             crs=agu.crs)  # fmt: skip
    inc = incidence(agu, field, method="strtree")
    got = {(int(e), int(o)) for e, o in inc.pairs()}
    geoms = agu.geometry
    want = set()
    for o in range(k):
        hit = shapely.dwithin(geoms, shapely.Point(centers[o]), radius[o])
        want |= {(int(e), o) for e in np.flatnonzero(hit)}
    # shapely's dwithin is decided in floating point: allow only exact-tangency disagreements
    for e, o in got ^ want:
        d = shapely.distance(geoms[e], shapely.Point(centers[o]))
        assert abs(d - radius[o]) < 1e-6
    assert len(got) > 100
