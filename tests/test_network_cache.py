"""The network cache: an entry reads back the very network built, and only for the same inputs."""

from __future__ import annotations

import json
import shutil

import geopandas as gpd
import numpy as np
import pandas as pd
import pytest
import shapely
from helpers import data_file

from oopgis.cli import main
from oopgis.errors import OutputError
from oopgis.scenarios import load_network
from oopgis.sources import OsmOptions, cache


def _same(a, b) -> None:
    """Every field of two networks is equal (arrays exactly, geometries exactly)."""
    for name in ("xy", "edges", "length", "indptr", "indices", "adj_edge"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert (a.oneway is None) == (b.oneway is None)
    if a.oneway is not None:
        assert np.array_equal(a.oneway, b.oneway)
    assert np.array_equal(np.asarray(a.node_ids), np.asarray(b.node_ids))
    assert shapely.equals_exact(a.geometry, b.geometry, 0).all()
    pd.testing.assert_frame_equal(a.edge_data, b.edge_data)
    for name in ("crs", "heuristic", "spacing", "name", "attribution", "grid", "weight", "unit"):
        assert getattr(a, name) == getattr(b, name), name


@pytest.fixture()
def osm(tmp_path):
    """A copy of the Aguascalientes extract (inputs stay read-only: the copy is what changes)."""
    dst = tmp_path / "aguascalientes.osm.bz2"
    shutil.copy(data_file("osm/aguascalientes.osm.bz2"), dst)
    return dst


@pytest.mark.parametrize("directed", [False, True])
def test_a_hit_is_the_network_built(osm, tmp_path, directed, monkeypatch):
    built = load_network("osm_file", osm, directed=directed)
    first = load_network("osm_file", osm, directed=directed, network_cache=tmp_path / "c")
    _same(first, built)
    calls = []
    real = cache.cached_network

    def spy(folder, source, options, build):
        net, note, hit = real(folder, source, options, lambda: calls.append(1) or build())
        assert hit
        return net, note, hit

    monkeypatch.setattr(cache, "cached_network", spy)
    again = load_network("osm_file", osm, directed=directed, network_cache=tmp_path / "c")
    assert calls == []
    _same(again, built)


def test_keys_follow_the_bytes_and_the_options(osm, tmp_path):
    folder = tmp_path / "c"
    load_network("osm_file", osm, network_cache=folder)
    load_network("osm_file", osm, network_cache=folder)
    assert len(list(folder.glob("network-*.npz"))) == 1
    load_network("osm_file", osm, network_cache=folder, options=OsmOptions(network_type="drive"))
    assert len(list(folder.glob("network-*.npz"))) == 2
    k1 = cache.cache_key(osm, {"a": 1, "b": 2})
    assert k1 == cache.cache_key(osm, {"b": 2, "a": 1})  # order does not matter
    assert k1 != cache.cache_key(osm, {"a": 1, "b": 3})
    other = tmp_path / "other.osm.bz2"
    other.write_bytes(osm.read_bytes() + b"\0")
    assert cache.cache_key(other, {"a": 1, "b": 2}) != k1


def test_a_damaged_entry_is_rebuilt(osm, tmp_path):
    folder = tmp_path / "c"
    built = load_network("osm_file", osm, network_cache=folder)
    (entry,) = folder.glob("network-*.npz")
    entry.write_bytes(entry.read_bytes()[:100])
    _same(load_network("osm_file", osm, network_cache=folder), built)
    assert entry.stat().st_size > 1000  # replaced by a whole entry


def test_line_layers_replay_their_noding_note(tmp_path):
    lines = [shapely.LineString([(0, 0), (100, 0)]), shapely.LineString([(50, -50), (50, 50)])]
    path = tmp_path / "cross.gpkg"
    gpd.GeoDataFrame({"name": ["a", "b"]}, geometry=lines, crs="EPSG:32616").to_file(path)
    notes_a, notes_b = [], []
    a = load_network("lines", path, network_cache=tmp_path / "c", note=notes_a.append)
    b = load_network("lines", path, network_cache=tmp_path / "c", note=notes_b.append)
    _same(a, b)
    assert notes_a and notes_a == notes_b
    assert a.n_nodes == 5  # noded at the crossing


def test_the_cli_gives_the_same_route_from_the_cache(osm, tmp_path, capsys):
    argv = ["route", "--osm-file", str(osm), "--radius", "25", "--cost", "60", "--json"]
    assert main(argv) == 0
    plain = json.loads(capsys.readouterr().out)
    for _ in range(2):
        assert main([*argv, "--cache", str(tmp_path / "c")]) == 0
        assert json.loads(capsys.readouterr().out)["cost"] == plain["cost"]
    assert len(list((tmp_path / "c").glob("network-*.npz"))) == 1


def test_an_unwritable_cache_folder_is_one_error(osm, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(OutputError, match="network cache folder"):
        load_network("osm_file", osm, network_cache=blocker / "c")


def test_compare_reads_its_file_network_from_the_cache(tmp_path, capsys):
    folder = tmp_path / "c"
    argv = ["compare", "--scenario", "aguascalientes-compare", "--reps", "2", "--json"]
    assert main(argv) == 0
    plain = json.loads(capsys.readouterr().out)
    stamps = []
    for _ in range(2):
        assert main([*argv, "--cache", str(folder)]) == 0
        assert json.loads(capsys.readouterr().out)["table"] == plain["table"]
        (entry,) = folder.glob("network-*.npz")  # one network, built once
        stamps.append(entry.stat().st_mtime_ns)
    assert stamps[0] == stamps[1]  # the second run read it back
    # the lattice has no file to cache: refused, not ignored
    assert main(["compare", "--pattern", "none", "--pattern", "uniform n=4", "--cache", "x"]) == 2
    assert "--cache is an option of --scenario" in capsys.readouterr().err
