"""``oopgis route --point``: lon,lat like the other point options; LAT,LON refused if it shows."""

from __future__ import annotations

import pytest

from oopgis.cli import main
from oopgis.cli.route import _point_option
from oopgis.errors import InvalidParameterError
from oopgis.sources import osm


def test_point_is_lon_lat_and_reaches_the_loader_as_lat_lon():
    assert _point_option("-85.4808,32.6066") == (32.6066, -85.4808)
    assert _point_option("-102.29,21.88") == (21.88, -102.29)
    assert _point_option(None) is None


@pytest.mark.parametrize("text", ["21.88,-102.29", "-33.87,151.21", "60.17,-180"])
def test_lat_lon_order_is_refused_when_it_shows(text):
    with pytest.raises(InvalidParameterError, match=r"give --point as LON,LAT \(e\.g\."):
        _point_option(text)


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
        "oopgis: error: --point 21.88,-102.29 looks like LAT,LON; give --point as LON,LAT "
        "(e.g. -85.4808,32.6066)"
    )


def test_help_names_lon_lat(capsys):
    assert main(["route", "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "--point LON,LAT" in out and "-85.4808,32.6066" in out


def test_an_old_style_auburn_point_is_refused_with_the_lon_lat_hint(capsys):
    from oopgis.cli import main

    assert main(["route", "--point", "32.6066,-85.4808", "--radius", "20", "--cost", "40"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "outside UTM" in err[0] and "-85.4808,32.6066" in err[0]
