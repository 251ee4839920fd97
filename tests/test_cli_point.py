"""Point options are lon,lat: ``--point``, ``--from``/``--to`` and scenario files catch LAT,LON."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from helpers import DATA, data_file

import oopgis as og
from oopgis.cli import main
from oopgis.cli.network_options import _point_option
from oopgis.errors import (
    InvalidParameterError,
    NetworkError,
    OopgisWarning,
    SourceUnavailableError,
)
from oopgis.scenarios import load_network, load_scenario
from oopgis.sources import osm, snap_point
from oopgis.sources.endpoints import latlon_hint


def test_point_is_lon_lat_and_reaches_the_loader_as_lat_lon():
    assert _point_option("-85.4808,32.6066") == (32.6066, -85.4808)
    assert _point_option("-102.29,21.88") == (21.88, -102.29)
    assert _point_option(None) is None


@pytest.mark.parametrize(
    ("text", "swapped"),
    [("21.88,-102.29", "-102.29,21.88"), ("-33.87,151.21", "151.21,-33.87"),
     ("60.17,-180", "-180,60.17")],
)  # fmt: skip
def test_lat_lon_order_is_refused_with_the_swapped_pair(text, swapped):
    want = f"--point {text} looks like LAT,LON; did you mean --point {swapped}?"
    with pytest.raises(InvalidParameterError) as info:
        _point_option(text)
    assert str(info.value) == want


def test_an_ambiguous_pair_is_read_as_lon_lat():
    # 45,10 fits both orders (and both lie in UTM's latitudes): it cannot be told apart
    assert _point_option("45,10") == (10.0, 45.0)


@pytest.mark.parametrize("text", ["200,10", "-181,0", "100,95", "1", "a,b"])
def test_point_out_of_range_or_malformed(text):
    with pytest.raises(InvalidParameterError, match="--point"):
        _point_option(text)


def test_lat_lon_point_exits_2_with_one_line(capsys, monkeypatch):
    monkeypatch.setenv(osm.PROBE_ENV, "127.0.0.1:9")  # never the network, whatever happens
    code = main(["route", "--point", "21.88,-102.29", "--radius", "10", "--cost", "10"])
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert lines[0] == (
        "oopgis: error: --point 21.88,-102.29 looks like LAT,LON; did you mean --point "
        "-102.29,21.88?"
    )


def test_help_names_lon_lat(capsys):
    assert main(["route", "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "--point LON,LAT" in out and "-85.4808,32.6066" in out


def test_an_old_style_auburn_point_is_refused_with_the_lon_lat_hint(capsys):
    from oopgis.cli import main

    assert main(["route", "--point", "32.6066,-85.4808", "--radius", "20", "--cost", "40"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "outside UTM" in err[0]
    assert "did you mean --point -85.4808,32.6066?" in err[0]


# -- one check for every point option ------------------------------------------------------------
AGU_PBF = data_file("osm/aguascalientes.osm.pbf")


@pytest.fixture(scope="module")
def agu():
    return load_network("osm_file", data_file("osm/aguascalientes.osm.bz2"))


def _route(capsys, *argv):
    code = main([str(a) for a in ("route", *argv)])
    out, err = capsys.readouterr()
    return code, out, err.strip().splitlines()


@pytest.mark.parametrize("option", ["--from", "--to"])
def test_a_lat_lon_endpoint_gets_the_swapped_pair(capsys, tmp_path, option):
    # 21.874,-102.279 fits only as LAT,LON: read as x,y it lies 2,542 km from the streets
    other = "--to" if option == "--from" else "--from"
    out = tmp_path / "x.gpkg"
    code, _, err = _route(capsys, "--osm-file", AGU_PBF, option, "21.874,-102.279", other,
                          "-102.2645,21.8640", "--radius", 40, "--cost", 60,
                          "--out", out)  # fmt: skip
    assert code == 2 and len(err) == 1, err
    assert err[0].startswith(
        f"oopgis: error: {option} 21.874,-102.279 looks like LAT,LON; did you mean "
        f"{option} -102.279,21.874? (read as x, y in EPSG:32613, it lies 2541"
    ), err
    assert "--max-snap" not in err[0] and not out.exists()  # raising the limit is no remedy


def test_a_pair_valid_both_ways_gets_the_hint_when_the_swap_lies_on_the_network():
    net = _square_network_at(45.0, 10.0)  # a block of streets at 45°E 10°N
    assert snap_point(net, (45.0, 10.0), name="--from").distance < 1.0
    with pytest.raises(NetworkError) as info:
        snap_point(net, (10.0, 45.0), name="--from")  # a lon,lat pair too: 10°E 45°N, Italy
    assert str(info.value).startswith(
        "--from 10,45 looks like LAT,LON; did you mean --from 45,10? (read as lon, lat, it lies"
    )


def _square_network_at(lon, lat):
    import pyproj

    from oopgis.network import Network

    crs = pyproj.CRS.from_epsg(32638)  # UTM 38N, around 45°E
    x, y = pyproj.Transformer.from_crs(4326, crs, always_xy=True).transform(lon, lat)
    xy = np.array([[x, y], [x + 100, y], [x + 100, y + 100], [x, y + 100]])
    return Network.from_arrays(xy, np.array([(0, 1), (1, 2), (2, 3), (3, 0)]), crs=crs)


def test_no_hint_where_the_swap_does_not_explain_the_distance(agu):
    # Auburn's lon,lat on the Aguascalientes streets: far either way round, no swap hint
    with pytest.raises(NetworkError) as info:
        snap_point(agu, (-85.4808, 32.6066), name="--from")
    assert "LAT,LON" not in str(info.value) and "[lon, lat]" in str(info.value)
    assert latlon_hint("--from", 32.6066, -85.4808, network=agu) is None
    # x,y given in a projected CRS on purpose is no lon,lat pair whichever the order
    assert latlon_hint("--from", 21.874, -102.279, network=agu, crs="EPSG:32613") is None
    # a local frame (the lattice) has no longitudes
    assert latlon_hint("--from", 21.0, 100.0, network=og.lattice(11)) is None
    # within reach of the network as given: nothing to explain
    x, y = agu.xy[0]
    assert latlon_hint("--from", x, y, network=agu) is None


def test_the_one_check_without_a_network():
    assert latlon_hint("--point", 21.874, -102.279) == (
        "--point 21.874,-102.279 looks like LAT,LON; did you mean --point -102.279,21.874?"
    )
    assert latlon_hint("--point", -102.279, 21.874) is None  # lon,lat
    assert latlon_hint("--point", 45.0, 10.0) is None  # both ways: read as lon,lat
    assert latlon_hint("--point", 100.0, 95.0) is None  # no order fits
    assert latlon_hint("--point", 32.6, -85.5, latitudes=(-80.0, 84.0)) is not None
    assert latlon_hint("[route] from", 21.874, -102.279) == (
        "[route] from = [21.874, -102.279] looks like LAT,LON; did you mean [route] from = "
        "[-102.279, 21.874]?"
    )


def test_max_snap_inf_takes_a_swapped_pair_but_warns(agu):
    with pytest.warns(OopgisWarning, match=r"--to 21\.864,-102\.2645 looks like LAT,LON; did you"):
        snap = snap_point(agu, (21.864, -102.2645), name="--to", max_distance=math.inf)
    assert snap.distance > 2e6


def test_a_scenario_file_endpoint_gets_the_hint_naming_file_and_key(capsys, tmp_path):
    text = (DATA / "scenarios" / "aguascalientes.toml").read_text(encoding="utf-8")
    assert "to = [-102.2645, 21.8640]" in text
    path = tmp_path / "swapped.toml"
    path.write_text(text.replace("to = [-102.2645, 21.8640]", "to = [21.8640, -102.2645]"))
    with pytest.raises(NetworkError) as info:
        load_scenario(path)
    assert str(info.value).startswith(
        f"scenario file {str(path)!r}: [route] to = [21.864, -102.2645] looks like LAT,LON; "
        "did you mean [route] to = [-102.2645, 21.864]?"
    )
    code, _, err = _route(capsys, "--scenario", path)
    assert code == 2 and len(err) == 1 and "did you mean [route] to = [-102.2645" in err[0]


def test_an_offline_point_query_prints_lon_lat(monkeypatch):
    monkeypatch.setenv(osm.PROBE_ENV, "127.0.0.1:9")  # never the network
    with pytest.raises(SourceUnavailableError) as info:
        osm.network_from_point((32.6066, -85.4808), 1000)  # the loader's (lat, lon)
    assert "for point -85.4808,32.6066 (lon,lat):" in str(info.value)


def test_the_auburn_place_offline_prints_lon_lat(capsys, monkeypatch):
    monkeypatch.setenv(osm.PROBE_ENV, "127.0.0.1:9")
    code, _, err = _route(capsys, "--place", "Auburn, AL")
    assert code == 2 and len(err) == 1, err
    assert "point -85.4808,32.6066 (lon,lat)" in err[0] and "32.6066,-85.4808" not in err[0]


# -- --from/--to on the lattice -------------------------------------------------------------------
def test_from_and_to_work_on_the_lattice_with_source_and_target_as_aliases(capsys):
    argv = ["--size", 21, "--n-true", 3, "--n-false", 3, "--radius", 1.5, "--seed", 3, "--json"]
    code, new, err = _route(capsys, *argv, "--from", "10,20", "--to", "10,1")
    assert code == 0, err
    code, old, err = _route(capsys, *argv, "--source", "10,20", "--target", "10,1")
    assert code == 0, err
    assert json.loads(new) == json.loads(old)
    code, moved, _ = _route(capsys, *argv, "--from", "2,20", "--to", "10,1")
    assert code == 0 and json.loads(moved) != json.loads(new)  # --from is honoured


@pytest.mark.parametrize(
    ("argv", "want"),
    [
        (["--from", "10,20", "--source", "10,20"], "--from is given twice (as --from and --source"),
        (["--target", "10,1", "--to", "10,1"], "--to is given twice (as --target and --to"),
    ],
)
def test_an_endpoint_given_under_both_names_is_refused(capsys, argv, want):
    code, _, err = _route(capsys, "--size", 21, *argv)
    assert code == 2 and len(err) == 1 and want in err[0], err


def test_help_documents_the_aliases(capsys):
    assert main(["route", "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "--from A,B, --source A,B" in out and "--to A,B, --target A,B" in out
    assert "--source is an alias" in out and "--target is an alias" in out


@pytest.mark.parametrize("option", ["--from=-102.2712,21.8690", "--to=-102.2712,21.8690",
                                    "--max-snap=3"])  # fmt: skip
def test_a_scenario_refuses_endpoint_options_it_would_ignore(capsys, option):
    code, _, err = _route(capsys, "--scenario", "aguascalientes", option)
    assert code == 2 and len(err) == 1, err
    assert "not used by a --scenario" in err[0] and "[route]" in err[0]
