"""The front door: ``og.run`` and the ``og.network_from_*`` loaders, as a notebook uses them."""

from __future__ import annotations

import json
import subprocess
import sys

import geopandas as gpd
import pytest
from helpers import data_file

import oopgis as og
from oopgis.cli import main
from oopgis.errors import InvalidParameterError
from oopgis.sources import LinesOptions


def test_run_gives_the_layers_of_a_realization():
    scenario = og.paper_scenario()
    composition = og.Composition.mixed_single(og.Strauss(50, 9, 0.0), n_true=25)
    result = og.run(scenario, composition, seed=3)
    layers = result.to_gdfs()
    assert set(layers) == {"network_nodes", "network_edges", "window", "obstacles", "route",
                           "route_legs", "disambiguations"}  # fmt: skip
    assert all(isinstance(v, gpd.GeoDataFrame) for v in layers.values())
    assert len(layers["obstacles"]) == 50 and int(layers["obstacles"]["truth"].sum()) == 25
    assert len(layers["network_nodes"]) == 101 * 101
    assert layers["route"]["cost"].iloc[0] == pytest.approx(result.cost)
    # the same trial again: the same field and walk
    again = og.run(scenario, composition, seed=3)
    assert again.cost == result.cost and (again.traversal.walk == result.traversal.walk).all()
    assert og.run(scenario, composition, seed=3, rep=1).field.centers.tolist() != \
        result.field.centers.tolist()  # fmt: skip


def test_run_on_a_scenario_file_is_oopgis_route(capsys, tmp_path):
    """``og.run(name, seed=s)`` is ``oopgis route --scenario name --seed s``."""
    result = og.run("aguascalientes", seed=2)
    assert main(["route", "--scenario", "aguascalientes", "--seed", "2", "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    assert result.cost == cli["cost"] and result.traversal.n_disambiguations == cli[
        "n_disambiguations"]  # fmt: skip
    out = result.to_gpkg(tmp_path / "run.gpkg")
    route = gpd.read_file(out, layer="route")
    assert route["cost"].iloc[0] == pytest.approx(cli["cost"])
    clustered = og.run("aguascalientes", "clustered", seed=2)
    assert clustered.field.meta["diagnostics"] is not None


def test_run_refuses_what_it_cannot_use():
    with pytest.raises(InvalidParameterError, match="give the obstacles' Composition"):
        og.run(og.paper_scenario())
    with pytest.raises(InvalidParameterError, match="give the obstacles' Composition"):
        og.run(og.paper_scenario(), "regular")
    with pytest.raises(InvalidParameterError, match="'nosuch' is not in"):
        og.run("aguascalientes", "nosuch")


def test_loaders_are_at_the_top_level():
    net = og.network_from_lines(
        data_file("osm/aguascalientes.osm.pbf"),
        options=LinesOptions(layer="lines", where="highway IS NOT NULL"),
    )
    assert net.n_edges > 1000 and net.crs.utm_zone == "13N"
    assert og.network_from_osm_file is og.sources.network_from_osm_file
    assert og.network_from_raster is og.sources.network_from_raster


def test_import_oopgis_leaves_the_front_door_for_first_use():
    seen = "print('oopgis.api' in sys.modules)"
    code = f"import sys, oopgis; {seen}; oopgis.run; {seen}"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "True"]
