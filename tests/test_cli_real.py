"""``oopgis route`` on real data: OSM extracts and rasters from data/, and bad input."""

from __future__ import annotations

import bz2
import json
import os
import shutil
import subprocess

import pyogrio
import pytest
import shapely
from helpers import data_file

from oopgis.cli import main
from oopgis.scenarios import load_network

LAYERS = {"network_edges", "network_nodes", "window", "obstacles", "route", "route_legs",
          "disambiguations", "endpoints", "run"}  # fmt: skip


@pytest.fixture(scope="module")
def agu():
    return data_file("osm/aguascalientes.osm.bz2")


@pytest.fixture(scope="module")
def bay():
    return data_file("rasters/mobile_bay_landmask.tif")


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _epsg(path, layer):
    return pyogrio.read_info(path, layer=layer)["crs"]


def test_osm_file_route_writes_every_layer_in_utm(capsys, tmp_path, agu):
    out = tmp_path / "agu.gpkg"
    code, res, err = run(
        capsys, "route", "--osm-file", agu, "--pattern", "uniform", "--n-true", 10,
        "--n-false", 10, "--radius", 25, "--cost", 60, "--seed", 3, "--out", out, "--json",
    )  # fmt: skip
    assert code == 0, err
    summary = json.loads(res)
    assert summary["status"] in ("reached", "unreachable") and summary["cost"] > 0
    assert "oopgis: source: default, node " in err and " 0.0 m away" in err
    assert summary["snaps"]["source"]["default"] and summary["snaps"]["source"]["distance"] == 0
    assert {name for name, _ in pyogrio.list_layers(out)} == LAYERS | {"layer_styles"}
    for layer in LAYERS - {"run"}:
        assert _epsg(out, layer) == "EPSG:32613"  # Aguascalientes: UTM zone 13N
    run_table = pyogrio.read_dataframe(out, layer="run")
    assert "OpenStreetMap" in run_table["attribution"][0]
    assert pyogrio.read_info(out, layer="obstacles")["features"] == 20
    if shutil.which("ogrinfo"):
        listing = subprocess.run(["ogrinfo", "-so", str(out)], capture_output=True, text=True)
        assert listing.returncode == 0 and all(name in listing.stdout for name in LAYERS)
    elif os.environ.get("CI"):
        pytest.fail("ogrinfo (gdal-bin) is not installed")


def test_obstacle_free_cost_matches_networkx(capsys, agu):
    import networkx as nx

    code, res, _ = run(
        capsys, "route", "--osm-file", agu, "--n-true", 0, "--n-false", 0, "--radius", 10,
        "--cost", 10, "--json",
    )  # fmt: skip
    assert code == 0
    net = load_network("osm_file", agu)
    from oopgis.sources.endpoints import default_endpoints

    s, t = (snap.node for snap in default_endpoints(net))
    G = net.to_networkx()
    ids = net.node_ids
    want = nx.shortest_path_length(G, ids[s].item(), ids[t].item(), weight="length")
    assert json.loads(res)["cost"] == pytest.approx(want, rel=1e-9)


def test_raster_route_writes_every_layer(capsys, tmp_path, bay):
    out = tmp_path / "bay.gpkg"
    code, res, err = run(
        capsys, "route", "--raster", bay, "--passable", 0, "--radius", 1500, "--cost", 3000,
        "--n-true", 8, "--n-false", 8, "--on-network", "--out", out, "--json",
    )  # fmt: skip
    assert code == 0, err
    assert {name for name, _ in pyogrio.list_layers(out)} == LAYERS | {"layer_styles"}
    assert _epsg(out, "network_edges") == "EPSG:32616"
    assert json.loads(res)["cost"] > 0


def _one_line_exit_2(capsys, tmp_path, *argv, words):
    out = tmp_path / "x.gpkg"
    code, _, err = run(capsys, "route", *argv, "--out", out)
    lines = [line for line in err.strip().splitlines() if not line.startswith("oopgis: source")]
    assert code == 2, err
    assert len(lines) == 1 and lines[0].startswith("oopgis: error:"), err
    assert words in lines[0]
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".x.gpkg")] == []


def test_point_outside_the_network(capsys, tmp_path, agu):
    _one_line_exit_2(capsys, tmp_path, "--osm-file", agu, "--radius", 20, "--cost", 40,
                     "--from", "-100.0,25.0", "--max-snap", 500, words="--from")  # fmt: skip


def test_raster_without_passable_cells(capsys, tmp_path, bay):
    _one_line_exit_2(capsys, tmp_path, "--raster", bay, "--passable", 7, "--radius", 1000,
                     "--cost", 10, words="passable")  # fmt: skip


def test_truncated_osm_file(capsys, tmp_path, agu):
    data = bz2.decompress(agu.read_bytes())
    bad = tmp_path / "cut.osm"
    bad.write_bytes(data[: len(data) // 3])
    _one_line_exit_2(capsys, tmp_path, "--osm-file", bad, "--radius", 20, "--cost", 40,
                     words="cut.osm")  # fmt: skip


def test_window_not_meeting_the_network(capsys, tmp_path, agu):
    far = tmp_path / "far.geojson"
    import geopandas as gpd

    gpd.GeoDataFrame(geometry=[shapely.box(10.0, 50.0, 10.1, 50.1)], crs="EPSG:4326").to_file(far)
    _one_line_exit_2(capsys, tmp_path, "--osm-file", agu, "--radius", 20, "--cost", 40,
                     "--window-file", far, words="window")  # fmt: skip


def test_real_network_needs_metric_radius_and_cost(capsys, tmp_path, agu):
    _one_line_exit_2(capsys, tmp_path, "--osm-file", agu, words="--radius and --cost")


def test_lattice_options_are_refused_on_real_networks(capsys, tmp_path, agu):
    _one_line_exit_2(capsys, tmp_path, "--osm-file", agu, "--radius", 5, "--cost", 5,
                     "--size", 11, words="lattice option")  # fmt: skip


def test_place_offline_names_the_offline_route(capsys, tmp_path, monkeypatch):
    import osmnx
    import requests

    def offline(*args, **kwargs):
        raise requests.exceptions.ConnectionError("no network here")

    monkeypatch.setattr(osmnx, "graph_from_place", offline)
    _one_line_exit_2(capsys, tmp_path, "--place", "Aguascalientes, Mexico", "--radius", 20,
                     "--cost", 40, words="--osm-file")  # fmt: skip


def test_negative_lon_lat_endpoints_need_no_equals_sign(capsys, agu):
    # argparse alone would read "-102.28,21.87" as an option
    args = ["route", "--osm-file", agu, "--n-true", 0, "--n-false", 0, "--radius", 10,
            "--cost", 10, "--json"]  # fmt: skip
    ends = ["-102.2785,21.8735", "-102.2655,21.8645"]
    code, spaced, err = run(capsys, *args, "--from", ends[0], "--to", ends[1])
    assert code == 0, err
    code, glued, _ = run(capsys, *args, f"--from={ends[0]}", f"--to={ends[1]}")
    assert code == 0 and json.loads(spaced) == json.loads(glued)
    assert json.loads(spaced)["cost"] > 0
