"""Real-data scenarios end to end: endpoints, windows, case-study files, GeoPackage output."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import geopandas as gpd
import networkx as nx
import numpy as np
import pyogrio
import pytest
import shapely
from helpers import data_file

import oopgis as og
from oopgis import io, scenarios
from oopgis.errors import InputFileError, NetworkError, WindowError
from oopgis.experiment import realize, traverse, trial_rng
from oopgis.scenarios import WindowOptions, load_network, load_scenario, real_scenario
from oopgis.sources import endpoints, osm, snap_point
from oopgis.window import LineSupport, Window

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

#: the case-study files of this repository
HERE_SCENARIOS = Path(__file__).resolve().parents[1] / "data" / "scenarios"


@pytest.fixture(scope="module")
def agu():
    return osm.network_from_osm_file(data_file("osm/aguascalientes.osm.bz2"))


@pytest.fixture(scope="module")
def agu_all():
    return osm.network_from_osm_file(data_file("osm/aguascalientes.osm.bz2"), retain_all=True)


@pytest.fixture(scope="module")
def agu_case():
    data_file("osm/aguascalientes.osm.bz2")
    return load_scenario(HERE_SCENARIOS / "aguascalientes.toml")


@pytest.fixture(scope="module")
def bay_case():
    data_file("rasters/mobile_bay_landmask.tif")
    return load_scenario(HERE_SCENARIOS / "mobile_bay_minefield.toml")


# -- endpoints ------------------------------------------------------------------------------------
def test_snap_lonlat_and_projected(agu):
    snap = snap_point(agu, (-102.2712, 21.8690))
    assert 0 <= snap.distance < 100
    again = snap_point(agu, snap.point)  # x, y in the network's CRS
    assert again.node == snap.node and again.distance == pytest.approx(snap.distance)
    assert snap_point(agu, "-102.2712,21.8690").node == snap.node
    exact = snap_point(agu, tuple(agu.xy[10]))
    assert exact.node == 10 and exact.distance == 0


def test_snap_errors(agu):
    with pytest.raises(NetworkError, match="outside the extent") as info:
        snap_point(agu, (-85.4808, 32.6066), name="--from")  # Auburn, not Aguascalientes
    assert "--from" in str(info.value) and "\n" not in str(info.value)
    with pytest.raises(NetworkError, match="farther than max_distance"):
        snap_point(agu, (agu.xy[:, 0].mean() + 0.3, agu.xy[:, 1].mean()), max_distance=0.1)


def test_disconnected_endpoints(agu_all):
    labels = endpoints.components(agu_all)
    sizes = np.bincount(labels)
    big = np.flatnonzero(labels == np.argmax(sizes))[0]
    small = np.flatnonzero(labels != np.argmax(sizes))[0]
    with pytest.raises(NetworkError, match="not connected") as info:
        real_scenario(agu_all, int(big), int(small), radius=20, cost=50)
    assert "\n" not in str(info.value)


# -- windows --------------------------------------------------------------------------------------
def test_window_from_a_file_in_another_crs(tmp_path, agu):
    poly = shapely.box(-102.275, 21.866, -102.268, 21.872)
    path = tmp_path / "w.geojson"
    gpd.GeoDataFrame(geometry=[poly], crs="EPSG:4326").to_file(path)
    win = scenarios.window_from_file(agu, path)
    assert win.crs.equals(agu.crs)
    assert 0.45e6 < win.area < 0.51e6  # ~ 723 m x 664 m
    assert LineSupport.from_network(agu, win).length > 0


def test_window_not_meeting_the_network(agu):
    far = Window.rectangle(0, 0, 100, 100, crs=agu.crs)
    with pytest.raises(WindowError, match="does not meet") as info:
        real_scenario(agu, 0, 1, radius=20, cost=50, window=WindowOptions(window=far))
    assert "\n" not in str(info.value)
    lee = data_file("boundaries/lee_county_al.geojson")  # Alabama, far from Mexico
    with pytest.raises(WindowError, match="does not meet"):
        scenarios.window_from_file(agu, lee)


def test_window_around_the_shortest_path(agu):
    s = snap_point(agu, (-102.2790, 21.8740)).node
    t = snap_point(agu, (-102.2645, 21.8640)).node
    line = scenarios.shortest_path_line(agu, s, t)
    win = scenarios.window_around_path(agu, s, t, 50.0)
    assert win.geometry.buffer(1e-6).contains(line)
    ref = nx.shortest_path_length(agu.to_networkx(), int(agu.node_ids[s]), int(agu.node_ids[t]),
                                  weight="length")  # fmt: skip
    assert line.length == pytest.approx(ref, rel=1e-9)
    sc = real_scenario(agu, s, t, radius=20, cost=50,
                       window=WindowOptions(path_buffer=80.0, on_network=True))  # fmt: skip
    assert isinstance(sc.window, LineSupport)


def test_homothetic_window_and_keep_clear(agu):
    sc = real_scenario(agu, 0, 5, radius=20, cost=50,
                       window=WindowOptions(factor=0.5, keep_clear=40.0))  # fmt: skip
    xmin, ymin, xmax, ymax = agu.bounds()
    assert sc.window.area <= 0.25 * (xmax - xmin) * (ymax - ymin) + 1e-6
    ends = shapely.points(agu.xy[[0, 5]])
    assert not shapely.dwithin(sc.window.geometry, ends, 39.0).any()


# -- case studies ---------------------------------------------------------------------------------
def test_aguascalientes_case(agu_case, tmp_path):
    case = agu_case
    sc = case.scenario
    assert isinstance(sc.window, LineSupport) and sc.network.crs.to_epsg() == 32613
    assert set(case.placements) >= {"baseline", "clustered", "regular"}
    assert all(s.distance < 150 for s in case.snaps)
    base = traverse(sc, og.ObstacleField.empty(crs=sc.network.crs))
    ids = sc.network.node_ids
    ref = nx.shortest_path_length(sc.network.to_networkx(), int(ids[sc.source]),
                                  int(ids[sc.target]), weight="length")  # fmt: skip
    assert base.cost == pytest.approx(ref, rel=1e-12)
    for name in ("clustered", "regular", "uniform"):
        comp = case.composition(name)
        costs = []
        for rep in range(6):
            real = realize(sc, comp, trial_rng(case.seed, rep))
            assert sc.window.contains(real.field.centers).all()  # on the streets
            assert real.traversal.cost >= base.cost - 1e-9 or not real.traversal.reached
            costs.append(real.traversal.cost)
        again = [realize(sc, comp, trial_rng(case.seed, r)).traversal.cost for r in range(6)]
        assert costs == again
    real = realize(sc, case.composition("regular"), trial_rng(case.seed, 0))
    out = io.write_gpkg(tmp_path / "agu.gpkg", network=sc.network, field=real.field,
                        traversal=real.traversal, window=sc.window,
                        run={"scenario": case.name})  # fmt: skip
    layers = {name for name, _ in pyogrio.list_layers(out)}
    assert {"network_edges", "window", "obstacles", "route", "route_legs", "endpoints"} <= layers
    route = gpd.read_file(out, layer="route")
    assert route.crs.to_epsg() == 32613
    run = gpd.read_file(out, layer="run")
    assert "OpenStreetMap" in run["attribution"][0]


def test_mobile_bay_minefield_case(bay_case):
    case = bay_case
    sc = case.scenario
    # the 5313 water cells, and the scenario's own nodes: each endpoint is projected onto the
    # nearest edge between cells (a node splitting it) and joined from its given point
    assert sc.network.crs.to_epsg() == 32616 and sc.network.n_nodes == 5313 + 2 + 2
    assert int(sc.network.connector.sum()) == 2 and all(s.onto == "edge" for s in case.snaps)
    assert isinstance(sc.window, LineSupport)
    base = traverse(sc, og.ObstacleField.empty(crs=sc.network.crs))
    assert base.reached and 40_000 < base.cost < 80_000
    # the route crosses the mined bay mouth
    line = scenarios.shortest_path_line(sc.network, sc.source, sc.target)
    assert line.intersects(sc.window.geometry)
    comp = case.composition("uniform")
    real = realize(sc, comp, trial_rng(case.seed, 0))
    assert real.field.n_true == 10 and real.field.n_false == 20
    assert real.traversal.cost >= base.cost - 1e-6 or not real.traversal.reached


def test_auburn_file_is_well_formed():
    spec = tomllib.loads((HERE_SCENARIOS / "auburn.toml").read_text(encoding="utf-8"))
    assert set(spec["network"]) <= scenarios.NETWORK_KEYS
    assert spec["network"]["point"] == [32.6066, -85.4808]  # Toomer's Corner (lat, lon)
    ref = spec["reference"]
    assert (ref["baseline_cost"], ref["clustered_cost"], ref["regular_cost"]) == (
        2067.0, 2236.0, 2480.0
    )  # fmt: skip


def test_auburn_loader_path_offline(monkeypatch):
    # osmnx cannot run here: stand a 2 km street grid in UTM 16N around Toomer's Corner in for
    # the download, and run the whole loader and a realization of every placement on it
    import pyproj

    x0, y0 = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32616", always_xy=True).transform(
        -85.4808, 32.6066
    )
    grid = og.lattice(41, spacing=50.0, origin=(x0 - 1000, y0 - 1000), crs="EPSG:32616",
                      diagonal=False)  # fmt: skip
    seen = {}

    def fake(center, dist=None, **kwargs):
        seen.update(kwargs, center=center, dist=dist)
        return grid

    monkeypatch.setattr(osm, "network_from_point", fake)
    case = load_scenario(HERE_SCENARIOS / "auburn.toml")
    assert seen["center"] == (32.6066, -85.4808) and seen["options"].network_type == "drive"
    sc = case.scenario
    assert isinstance(sc.window, LineSupport)
    base = traverse(sc, og.ObstacleField.empty(crs=sc.network.crs))
    assert 1500 < base.cost < 3500
    for name in ("clustered", "regular"):
        real = realize(sc, case.composition(name), trial_rng(case.seed, 0))
        assert sc.window.contains(real.field.centers).all()


def test_scenario_file_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        "name = 'x'\n[network]\nosm_file = 'missing.osm'\n[route]\nfrom = [0, 0]\nto = [1, 1]\n"
    )
    with pytest.raises(InputFileError, match="does not exist"):
        load_scenario(bad)
    with pytest.raises(InputFileError, match="neither a packaged scenario nor an existing file"):
        load_scenario(tmp_path / "none.toml")
    stray = tmp_path / "stray.toml"
    stray.write_text("colour = 'red'\n")
    with pytest.raises(InputFileError, match="unknown key"):
        load_scenario(stray)
    with pytest.raises(og.errors.InvalidParameterError, match="exactly one"):
        load_network("osm_file", None)
    with pytest.raises(og.errors.InvalidParameterError, match="source must be one of"):
        load_network("shapefile", "x.shp")
    json.dumps(scenarios.SOURCES)


def test_option_objects_belong_to_their_source_kind():
    from oopgis.scenarios import load_network_from_mapping
    from oopgis.sources import LinesOptions, OsmOptions, SnapOptions

    with pytest.raises(og.errors.InvalidParameterError, match="LinesOptions are options of"):
        load_network("osm_file", "x.osm", options=LinesOptions())
    with pytest.raises(og.errors.InvalidParameterError, match="not of 'graphml'"):
        load_network("graphml", "x.graphml", options=OsmOptions())
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        load_network_from_mapping({"osm_file": "x.osm", "colour": "red"})
    with pytest.raises(og.errors.InvalidParameterError, match="exactly one"):
        load_network_from_mapping({"osm_file": "x.osm", "lines": "x.gpkg"})
    with pytest.raises(og.errors.InvalidParameterError, match=r"snap \(--snap\) must be one"):
        SnapOptions(snap="vertex")
