"""Guarded endpoint snapping on real networks, and online sources failing fast offline."""

from __future__ import annotations

import json
import math
import re
import shlex
import time
from pathlib import Path

import numpy as np
import pytest
import shapely
from helpers import DATA, data_file

import oopgis as og
from oopgis.cli import main
from oopgis.errors import InvalidParameterError, NetworkError, SourceUnavailableError
from oopgis.scenarios import load_network, real_scenario
from oopgis.sources import OsmOptions, RasterOptions, endpoints, osm, snap_point

#: The user guide page whose first block holds the real-network examples.
GUIDE = Path(__file__).resolve().parents[1] / "docs" / "guide" / "real-networks.md"

#: a stderr line reporting an endpoint: its role, node and snap distance
SNAP_LINE = re.compile(r"oopgis: (source|target)\b.*?node (\d+).*?([0-9.]+) m away")


@pytest.fixture(scope="module")
def agu():
    return load_network("osm_file", data_file("osm/aguascalientes.osm.bz2"))


@pytest.fixture(scope="module")
def bay():
    path = data_file("rasters/mobile_bay_landmask.tif")
    return load_network("raster", path, options=RasterOptions(passable=[0]), largest_component=True)


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


# -- the default limit ----------------------------------------------------------------------------
def test_default_max_snap(agu, bay):
    assert endpoints.default_max_snap(agu) == endpoints.STREET_MAX_SNAP == 250.0
    # 30" cells of the Mobile Bay mask, projected to UTM 16N: ~800 m x ~925 m
    assert 790 < bay.spacing < 940
    assert endpoints.default_max_snap(bay) == pytest.approx(2 * math.sqrt(2) * bay.spacing)
    assert 2300 < endpoints.default_max_snap(bay) < 2600  # two cells' diagonal
    assert endpoints.default_max_snap(og.lattice(11, spacing=5.0)) == pytest.approx(
        10 * math.sqrt(2)
    )


def test_raster_spacing_is_the_projected_cell_size(bay):
    e = bay.edges
    steps = np.hypot(*(bay.xy[e[:, 1]] - bay.xy[e[:, 0]]).T)
    diagonal = 2 * bay.spacing**2  # dx^2 + dy^2
    assert steps.max() == pytest.approx(math.sqrt(diagonal), rel=0.02)


# -- default endpoints ----------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["agu", "bay"])
def test_default_endpoints_are_connected_nodes_at_0_m(request, name):
    net = request.getfixturevalue(name)
    s, t = endpoints.default_endpoints(net)
    assert s.default and t.default and s.distance == t.distance == 0.0
    assert s.node != t.node
    assert s.node_xy == tuple(net.xy[s.node]) and t.node_xy == tuple(net.xy[t.node])
    labels = endpoints.components(net)
    big = np.argmax(np.bincount(labels))
    assert labels[s.node] == labels[t.node] == big
    xmin, ymin, xmax, ymax = net.bounds()
    cand = np.flatnonzero(labels == big)
    nw = np.hypot(net.xy[cand, 0] - xmin, net.xy[cand, 1] - ymax).min()
    se = np.hypot(net.xy[cand, 0] - xmax, net.xy[cand, 1] - ymin).min()
    assert np.hypot(*(net.xy[s.node] - (xmin, ymax))) == pytest.approx(nw)
    assert np.hypot(*(net.xy[t.node] - (xmax, ymin))) == pytest.approx(se)
    sc = real_scenario(net, radius=20, cost=50)  # default endpoints in the Python API
    assert (sc.source, sc.target) == (s.node, t.node)
    assert len(net.shortest_path(s.node, t.node)) >= 2
    assert "default, node" in s.describe("source") and "0.0 m away" in s.describe("source")
    assert json.loads(json.dumps(s.to_dict()))["distance"] == 0.0


# -- given points ---------------------------------------------------------------------------------
def test_a_far_point_names_distance_limit_and_option(bay, agu):
    far = (-88.40, 30.90)  # inland Alabama, north-west of the bay
    with pytest.raises(NetworkError) as info:
        snap_point(bay, far, name="--from", largest_only=True)
    text = str(info.value)
    assert "\n" not in text and "--from" in text and "--max-snap" in text
    dist = float(re.search(r"is ([0-9.]+) m from", text).group(1))
    assert dist > endpoints.default_max_snap(bay)
    assert f"max_distance = {endpoints.default_max_snap(bay):.1f} m" in text
    assert snap_point(bay, far, max_distance=math.inf, largest_only=True).distance == (
        pytest.approx(dist, abs=0.1)
    )
    with pytest.raises(NetworkError, match="farther than max_distance"):
        real_scenario(bay, far, None, radius=1500, cost=3000)
    # street networks: 250 m by default, in the Python API too
    x, y = agu.xy[0]
    with pytest.raises(NetworkError, match=r"farther than max_distance = 250\.0 m"):
        snap_point(agu, (x + 1000.0, y + 1000.0))
    assert snap_point(agu, (x + 1000.0, y + 1000.0), max_distance=5000).distance > 250


def test_bad_max_snap(agu):
    for bad in (-1.0, math.nan, "far"):
        with pytest.raises(InvalidParameterError, match="max_distance"):
            snap_point(agu, tuple(agu.xy[0]), max_distance=bad)
    assert snap_point(agu, tuple(agu.xy[3]), max_distance=0).node == 3


def test_cli_far_point_exits_2_in_one_line(capsys, tmp_path):
    bay = data_file("rasters/mobile_bay_landmask.tif")
    out = tmp_path / "x.gpkg"
    code, _, err = run(capsys, "route", "--raster", bay, "--passable", 0, "--radius", 1500,
                       "--cost", 3000, "--from", "-88.40,30.90", "--out", out)  # fmt: skip
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert lines[0].startswith("oopgis: error: --from") and "--max-snap" in lines[0]
    assert re.search(r"is [0-9.]+ m from", lines[0]) and not out.exists()
    code, _, err = run(capsys, "route", "--raster", bay, "--passable", 0, "--radius", 1500,
                       "--cost", 3000, "--from", "-88.40,30.90", "--max-snap", "-5")  # fmt: skip
    assert code == 2 and "--max-snap" in err
    code, _, err = run(capsys, "route", "--raster", bay, "--passable", 0, "--radius", 1500,
                       "--cost", 3000, "--n-true", 0, "--n-false", 0, "--from", "-88.40,30.90",
                       "--max-snap", "inf", "--json")  # fmt: skip
    assert code == 0, err


def _guide_commands() -> list[list[str]]:
    """The ``oopgis route`` commands of the guide's "Real networks" block on data/ files."""
    text = GUIDE.read_text(encoding="utf-8")
    block = text.split("# Real networks", 1)[1].split("```bash", 1)[1].split("```", 1)[0]
    joined = block.replace("\\\n", " ")
    return [shlex.split(line)[1:] for line in joined.splitlines()
            if line.startswith("oopgis route") and "data/" in line]  # fmt: skip


def test_guide_real_examples_snap_within_the_limit(capsys, tmp_path, monkeypatch):
    commands = _guide_commands()
    assert {c[1] for c in commands} >= {"--osm-file", "--raster"}, commands
    monkeypatch.chdir(DATA.parent)  # the guide runs from the repository
    for argv in commands:
        argv = [str(tmp_path / Path(a).name) if a.endswith((".gpkg", ".png")) else a
                for a in argv]  # fmt: skip
        code, out, err = run(capsys, *argv, "--json")
        assert code == 0, err
        assert json.loads(out)["status"] == "reached"
        snaps = {role: float(d) for role, _, d in SNAP_LINE.findall(err)}
        assert set(snaps) == {"source", "target"}, err
        assert max(snaps.values()) < 50.0, err  # tens of metres at most


# -- online sources offline -----------------------------------------------------------------------
@pytest.mark.parametrize(
    "argv",
    [
        ["--place", "Auburn, AL"],
        ["--place", "Springfield, IL", "--radius", 10, "--cost", 10],
        ["--point", "-85.4808,32.6066", "--radius", 10, "--cost", 10],
        ["--bbox", "-85.49,32.60,-85.47,32.61", "--radius", 10, "--cost", 10],
    ],
)
def test_online_sources_fail_fast_offline(capsys, monkeypatch, argv):
    monkeypatch.setenv(osm.PROBE_ENV, "127.0.0.1:9")  # a closed port, whatever the machine
    t0 = time.perf_counter()
    code, _, err = run(capsys, "route", *argv)
    elapsed = time.perf_counter() - t0
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert lines[0].startswith("oopgis: error:") and "--osm-file" in lines[0]
    assert "127.0.0.1:9 does not answer" in lines[0]
    assert elapsed < 10.0


def test_polygon_source_fails_fast_offline(monkeypatch, lee_county):
    monkeypatch.setenv(osm.PROBE_ENV, "127.0.0.1:9")
    t0 = time.perf_counter()
    with pytest.raises(SourceUnavailableError, match="--osm-file"):
        osm.network_from_polygon(shapely.box(-85.49, 32.60, -85.47, 32.61))
    with pytest.raises(SourceUnavailableError, match="--osm-file"):
        osm.network_from_polygon(lee_county)
    assert time.perf_counter() - t0 < 10.0


def test_offline_queries_still_answer_from_the_osmnx_cache(monkeypatch, tmp_path):
    import osmnx

    monkeypatch.setenv(osm.PROBE_ENV, "127.0.0.1:9")
    asked = []
    original = osmnx._http._retrieve_from_cache

    def spy(url):
        asked.append(url)
        return original(url)

    monkeypatch.setattr(osmnx._http, "_retrieve_from_cache", spy)
    with pytest.raises(SourceUnavailableError):
        osm.network_from_point((32.6066, -85.4808), 150, options=OsmOptions(cache_folder=tmp_path))
    assert len(asked) == 1 and "overpass" in asked[0]
    lat, lon = 32.6066, -85.4808
    nodes = [{"type": "node", "id": i + 1, "lat": lat + 5e-4 * (i // 2),
              "lon": lon + 5e-4 * (i % 2)} for i in range(4)]  # fmt: skip
    way = {"type": "way", "id": 100, "nodes": [1, 2, 4, 3], "tags": {"highway": "residential"}}
    monkeypatch.setattr(osmnx.settings, "cache_folder", str(tmp_path))
    osmnx._http._save_to_cache(asked[0], {"elements": [*nodes, way]}, True)
    net = osm.network_from_point(
        (lat, lon), 150, options=OsmOptions(cache_folder=tmp_path, retain_all=True)
    )
    assert net.n_edges >= 1 and net.crs.to_epsg() == 32616  # simplified: one street


def test_probe_setting(monkeypatch):
    import osmnx

    monkeypatch.setenv(osm.PROBE_ENV, "127.0.0.1:9, [::1]:9")
    assert osm._probe_targets(osmnx, True) == [("127.0.0.1", 9), ("::1", 9)]
    monkeypatch.setenv(osm.PROBE_ENV, "off")
    assert osm._probe_targets(osmnx, True) == []
    monkeypatch.delenv(osm.PROBE_ENV)
    for key in ("https_proxy", "HTTPS_PROXY", "http_proxy", "HTTP_PROXY", "no_proxy", "NO_PROXY"):
        monkeypatch.delenv(key, raising=False)
    hosts = [h for h, _ in osm._probe_targets(osmnx, True)]
    assert hosts == ["overpass-api.de", "nominatim.openstreetmap.org"]
    monkeypatch.setenv("https_proxy", "http://proxy.example:3128")
    assert osm._probe_targets(osmnx, False) == [("proxy.example", 3128)]
    monkeypatch.setenv(osm.PROBE_ENV, "nohost")
    with pytest.raises(InvalidParameterError, match=osm.PROBE_ENV):
        osm._probe_targets(osmnx, False)
    assert osm._unreachable([("127.0.0.1", 9)], 1.0) == "127.0.0.1:9"
    assert osm._unreachable([], 1.0) is None
