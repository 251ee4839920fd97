"""The pyosmium OSM reader (engine="osmium") against the osmnx path, on every shipped extract."""

from __future__ import annotations

import bz2
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import shapely
from helpers import DATA, data_file
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from oopgis import datasets
from oopgis.errors import InputFileError, InvalidParameterError
from oopgis.scenarios import load_network
from oopgis.sources import OsmOptions, osm
from oopgis.sources._osm_arrays import _convert as osm_convert
from oopgis.sources._osm_arrays import _rules as osm_settings

#: every OSM sample shipped in data/osm (PBF and XML/bz2 alike)
SAMPLES = sorted(p.name for p in (DATA / "osm").iterdir() if p.name.endswith(osm.OSM_SUFFIXES))
#: build options compared on every sample: the default (every way, undirected), a directed
#: drive network (one-way streets), and a directed walking network (osmnx's bidirectional)
OPTIONS = {
    "default": {},
    "drive-directed": {"network_type": "drive", "directed": True},
    "walk-directed": {"network_type": "walk", "directed": True},
}
#: the big sample takes osmnx tens of seconds per build: the first two option sets there
_HEAVY = {"helsinki.osm.bz2"}


def _cases():
    for name in SAMPLES:
        for label in OPTIONS:
            if name in _HEAVY and label == "walk-directed":
                continue
            yield pytest.param(name, label, id=f"{name}-{label}")


_BUILT: dict[tuple[str, str, str], object] = {}


def _net(name: str, label: str, engine: str):
    key = (name, label, engine)
    if key not in _BUILT:
        path = data_file(f"osm/{name}")
        _BUILT[key] = osm.network_from_osm_file(path, engine=engine, **OPTIONS[label])
    return _BUILT[key]


def test_every_shipped_osm_sample_is_compared():
    described = {datasets.sample(n).name for n in datasets.samples()}
    shipped = {n for n in described if n.endswith(osm.OSM_SUFFIXES)}
    assert shipped == set(SAMPLES)
    assert any(n.endswith(".pbf") for n in SAMPLES) and any(n.endswith(".bz2") for n in SAMPLES)


@pytest.mark.parametrize(("name", "label"), list(_cases()))
def test_same_nodes_edges_and_lengths(name, label):
    fast, ref = _net(name, label, "osmium"), _net(name, label, "osmnx")
    assert (fast.n_nodes, fast.n_edges) == (ref.n_nodes, ref.n_edges)
    assert np.array_equal(fast.node_ids, ref.node_ids)  # OSM ids, in the same order
    assert np.array_equal(fast.edges, ref.edges)
    np.testing.assert_allclose(fast.xy, ref.xy, rtol=0, atol=1e-6)
    np.testing.assert_allclose(fast.length, ref.length, rtol=0, atol=1e-6)
    assert shapely.equals_exact(fast.geometry, ref.geometry, tolerance=1e-6).all()
    assert fast.crs.equals(ref.crs)
    assert (fast.name, fast.attribution) == (ref.name, ref.attribution)
    assert (fast.weight, fast.heuristic, fast.directed) == (ref.weight, ref.heuristic, ref.directed)


@pytest.mark.parametrize(("name", "label"), list(_cases()))
def test_same_one_way_flags_and_attributes(name, label):
    fast, ref = _net(name, label, "osmium"), _net(name, label, "osmnx")
    if ref.directed:
        assert np.array_equal(fast.oneway, ref.oneway)
        assert fast.oneway.any() == (label == "drive-directed")  # walking: every way two-way
    else:
        assert fast.oneway is None
    pd.testing.assert_frame_equal(_sorted_lists(fast.edge_data), _sorted_lists(ref.edge_data))


def test_drive_network_keeps_one_way_streets_one_way():
    net = _net("aguascalientes.osm.bz2", "drive-directed", "osmium")
    assert 0 < int(net.oneway.sum()) < net.n_edges
    # every one-way edge runs along the arcs osmnx built: reversed ways stored reversed
    assert (net.edge_data["oneway"].to_numpy(bool) == net.oneway).all()


@pytest.mark.parametrize(("name", "label"), list(_cases()))
def test_same_shortest_paths_for_random_pairs(name, label):
    fast, ref = _net(name, label, "osmium"), _net(name, label, "osmnx")
    rng = np.random.default_rng(18)
    ids = ref.node_ids[ref.node_ids >= 0]
    pairs = rng.choice(ids, size=(50, 2))
    d_fast = _dijkstra(fast, pairs)
    d_ref = _dijkstra(ref, pairs)
    assert np.isfinite(d_ref).sum() >= 25  # most pairs are joined (largest component)
    np.testing.assert_allclose(d_fast, d_ref, rtol=0, atol=1e-6)
    # the network's own router agrees with the scipy oracle
    for (s, t), want in list(zip(pairs.tolist(), d_fast.tolist(), strict=True))[:5]:
        if np.isfinite(want):
            where = {int(v): i for i, v in enumerate(fast.node_ids)}
            walk = fast.shortest_path(where[s], where[t])
            assert _walk_length(fast, walk) == pytest.approx(want, abs=1e-6)


def test_travel_times_match_osmnx_speeds():
    path = data_file("osm/aguascalientes.osm.pbf")
    kw = {"network_type": "drive", "weight": "travel_time"}
    fast = osm.network_from_osm_file(path, engine="osmium", **kw)
    ref = osm.network_from_osm_file(path, engine="osmnx", **kw)
    assert (fast.weight, fast.unit, fast.heuristic) == ("travel_time", "s", "none")
    np.testing.assert_allclose(fast.length, ref.length, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(fast.edge_data["speed_kph"], ref.edge_data["speed_kph"])


def test_unsimplified_and_all_components_match():
    path = data_file("osm/west-oakland.osm.bz2")
    for kw in (
        {"simplify": False},
        {"retain_all": True},
        {"retain_all": True, "network_type": "bike"},
    ):
        fast = osm.network_from_osm_file(path, engine="osmium", **kw)
        ref = osm.network_from_osm_file(path, engine="osmnx", **kw)
        assert np.array_equal(fast.node_ids, ref.node_ids), kw
        assert np.array_equal(fast.edges, ref.edges), kw
        np.testing.assert_allclose(fast.length, ref.length, rtol=0, atol=1e-6)


def test_fine_coordinates_fall_back_to_osmnx_with_one_warning(tmp_path):
    raw = bz2.decompress(data_file("osm/west-oakland.osm.bz2").read_bytes()).decode()
    # one more decimal than libosmium keeps, on the first node
    text = re.sub(r'\blat="(-?\d+\.\d+)"', lambda m: f'lat="{m.group(1)}00000003"', raw, count=1)
    path = tmp_path / "fine.osm"
    path.write_text(text)
    with pytest.warns(UserWarning, match="more than 7 decimals") as record:
        net = osm.network_from_osm_file(path)
    assert len(record) == 1 and "\n" not in str(record[0].message)
    ref = osm.network_from_osm_file(path, engine="osmnx")
    assert np.array_equal(net.node_ids, ref.node_ids) and np.array_equal(net.xy, ref.xy)


def test_missing_node_references_fall_back_to_osmnx(tmp_path):
    path = tmp_path / "dangling.osm"
    path.write_text(
        '<?xml version="1.0"?><osm version="0.6">'
        '<node id="1" lat="60.1" lon="24.9"/><node id="2" lat="60.1001" lon="24.9"/>'
        '<way id="7"><nd ref="1"/><nd ref="2"/><nd ref="3"/><tag k="highway" v="service"/></way>'
        "</osm>"
    )
    with pytest.warns(UserWarning, match="missing from the file"), pytest.raises(InputFileError):
        osm.network_from_osm_file(path)  # osmnx cannot measure an edge to a node it lacks


def test_unknown_engine_is_refused():
    with pytest.raises(InvalidParameterError, match="engine must be one of osmium, osmnx"):
        osm.network_from_osm_file(data_file("osm/west-oakland.osm.bz2"), engine="pyrosm")


def test_bad_files_are_one_line_input_errors(tmp_path):
    cut = tmp_path / "cut.osm.pbf"
    cut.write_bytes(data_file("osm/aguascalientes.osm.pbf").read_bytes()[:3000])
    empty = tmp_path / "empty.osm"
    empty.write_text('<?xml version="1.0"?><osm version="0.6"><node id="1" lat="0" lon="0"/></osm>')
    for path in (cut, empty):
        with pytest.raises(InputFileError) as info:
            osm.network_from_osm_file(path, engine="osmium")
        assert "\n" not in str(info.value) and str(path) in str(info.value)


def test_copied_osmnx_defaults_equal_osmnx():
    import osmnx as ox

    for network_type in osm.NETWORK_TYPES:
        mine = osm_settings.network_filter(network_type, osm_settings._DEFAULT_ACCESS)
        assert mine == ox._overpass._get_network_filter(network_type)
    assert list(osm_settings._USEFUL_TAGS_WAY) == ox.settings.useful_tags_way
    assert osm_settings._DEFAULT_ACCESS == ox.settings.default_access
    assert list(osm_settings._BIDIRECTIONAL) == ox.settings.bidirectional_network_types
    assert osm_settings._DEFAULT_CRS == ox.settings.default_crs


def test_osmium_engine_does_not_import_osmnx():
    code = (
        "import sys; from oopgis.sources import osm; "
        f"osm.network_from_osm_file({str(data_file('osm/west-oakland.osm.bz2'))!r}); "
        "print('osmnx' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_utm_zone_shortcut_equals_pyproj_query():
    from pyproj.aoi import AreaOfInterest
    from pyproj.database import query_utm_crs_info

    rng = np.random.default_rng(7)
    points = np.column_stack([rng.uniform(-180, 180, 60), rng.uniform(-79.9, 83.9, 60)])
    edges = np.array([[-180.0, 10.0], [24.0, 60.0], [6.0, -5.0], [13.4, 0.0], [179.999, 45.0]])
    for x, y in np.concatenate([points, edges]).tolist():
        aoi = AreaOfInterest(west_lon_degree=x, south_lat_degree=y, east_lon_degree=x,
                             north_lat_degree=y)  # fmt: skip
        want = query_utm_crs_info(datum_name="WGS 84", area_of_interest=aoi)[0].code
        assert osm_convert._utm_zone(x, y).to_epsg() == int(want), (x, y)


def test_cache_key_names_the_engine(tmp_path):
    path = data_file("osm/west-oakland.osm.bz2")
    cache = tmp_path / "cache"
    a = load_network("osm_file", path, network_cache=cache)
    b = load_network("osm_file", path, network_cache=cache,
                     options=OsmOptions(engine="osmnx"))  # fmt: skip
    assert len(list(cache.glob("network-*.npz"))) == 2
    assert np.array_equal(a.node_ids, b.node_ids) and np.array_equal(a.length, b.length)


def test_cli_osm_engine_option(capsys):
    import json

    from oopgis.cli import main

    path = data_file("osm/west-oakland.osm.bz2")
    found = {}
    for engine in ("osmium", "osmnx"):
        argv = ["route", "--osm-file", str(path), "--osm-engine", engine, "--n-true", "0",
                "--n-false", "0", "--radius", "20", "--cost", "50", "--json"]  # fmt: skip
        assert main(argv) == 0
        found[engine] = json.loads(capsys.readouterr().out)
    for key in ("status", "cost", "length", "snaps"):
        assert found["osmium"][key] == found["osmnx"][key], key
    assert main(["route", "--osm-file", str(path), "--osm-engine", "pyrosm"]) == 2
    assert "--osm-engine" in capsys.readouterr().err


# -- oracles --------------------------------------------------------------------------------------
def _sorted_lists(frame: pd.DataFrame) -> pd.DataFrame:
    """A frame with list values sorted (osmnx keeps list(set(...)): order is per process)."""
    return frame.apply(
        lambda col: col.map(lambda v: sorted(v, key=str) if isinstance(v, list) else v)
    )


def _dijkstra(net, pairs: np.ndarray) -> np.ndarray:
    """Shortest-path lengths between OSM ids with scipy (the arcs the network allows)."""
    a, b = net.edges[:, 0], net.edges[:, 1]
    two = np.ones(net.n_edges, bool) if net.oneway is None else ~net.oneway
    rows = np.concatenate([a, b[two]])
    cols = np.concatenate([b, a[two]])
    w = np.concatenate([net.length, net.length[two]])
    # parallel arcs: scipy's sparse sum would add them, keep the lightest instead
    order = np.lexsort((w, cols, rows))
    rows, cols, w = rows[order], cols[order], w[order]
    first = np.ones(len(rows), bool)
    first[1:] = (rows[1:] != rows[:-1]) | (cols[1:] != cols[:-1])
    graph = coo_matrix((w[first], (rows[first], cols[first])), shape=(net.n_nodes,) * 2).tocsr()
    where = {int(v): i for i, v in enumerate(net.node_ids)}
    src = np.array([where[s] for s in pairs[:, 0].tolist()])
    dst = np.array([where[t] for t in pairs[:, 1].tolist()])
    dist = dijkstra(graph, directed=True, indices=np.unique(src))
    row = {s: i for i, s in enumerate(np.unique(src).tolist())}
    return np.array([dist[row[s], t] for s, t in zip(src.tolist(), dst.tolist(), strict=True)])


def _walk_length(net, walk: np.ndarray) -> float:
    total = 0.0
    for u, v in zip(walk[:-1].tolist(), walk[1:].tolist(), strict=True):
        lo, hi = net.indptr[u], net.indptr[u + 1]
        cand = net.adj_edge[lo:hi][net.indices[lo:hi] == v]
        total += float(net.length[cand].min())
    return total
