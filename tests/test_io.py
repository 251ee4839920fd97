"""Tests of the GeoPackage run files: layers, fields, CRS, version, attribution and atomicity."""

from __future__ import annotations

import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
from datetime import datetime
from pathlib import Path

import numpy as np
import pandas as pd
import pyogrio
import pyproj
import pytest
import shapely
from helpers import ogrinfo_layers, run_with_both_outcomes

import oopgis as og
from oopgis import io as ogio
from oopgis._files import check_writable
from oopgis.errors import CRSError, InputFileError, InvalidParameterError, OutputError

LAYERS = [
    "network_edges",
    "window",
    "obstacles",
    "route",
    "route_legs",
    "disambiguations",
    "endpoints",
    "run",
]
#: the default QGIS styles table, written last (oopgis._styles)
STYLES = "layer_styles"
OSM = "© OpenStreetMap contributors, ODbL 1.0"


@pytest.fixture(scope="module")
def local_run():
    return run_with_both_outcomes()


@pytest.fixture(scope="module")
def local_file(local_run, tmp_path_factory):
    sc, field, trav = local_run
    path = tmp_path_factory.mktemp("gpkg") / "run.gpkg"
    reps = pd.DataFrame({"rep": [0, 1, 2], "cost": [99.0, 101.5, 120.25], "note": ["a", None, "c"]})
    out = ogio.write_gpkg(
        path,
        network=sc.network,
        field=field,
        traversal=trav,
        window=sc.window,
        run={"seed": 8, "composition": {"n_true": 50, "n_false": 50}, "radius": sc.radius},
        tables={"reps": reps},
    )
    assert out == path
    return path


def _sql(path, query):
    con = sqlite3.connect(path)
    try:
        return con.execute(query).fetchall()
    finally:
        con.close()


def _small_network(**kwargs):
    """A 3 x 3 lattice-like network with 8-adjacency edges."""
    ii, jj = np.meshgrid(np.arange(3), np.arange(3))
    xy = np.column_stack([ii.ravel(), jj.ravel()]).astype(float) * 10.0 + [500000.0, 3600000.0]
    edges = [(0, 1), (1, 2), (3, 4), (4, 5), (6, 7), (7, 8), (0, 3), (3, 6), (1, 4), (4, 7)]
    edges += [(2, 5), (5, 8), (0, 4), (4, 8)]
    return og.Network.from_arrays(xy, np.array(edges), **kwargs)


# -- round trip -----------------------------------------------------------------------------------
def test_layers_counts_and_fields(local_run, local_file):
    sc, field, trav = local_run
    names = list(pyogrio.list_layers(local_file)[:, 0])
    assert names == [*LAYERS, "reps", STYLES]
    assert len(names) == 10
    assert ogio.read_layers(local_file) == names

    def info(layer):
        return pyogrio.read_info(local_file, layer=layer)

    expected = {
        "network_edges": (sc.network.n_edges, "LineString", ["edge", "u", "v", "length"]),
        "window": (1, "Polygon", []),
        "obstacles": (
            len(field),
            "Polygon",
            ["id", "x", "y", "radius", "truth", "p", "cost", "disambiguated", "order", "outcome"],
        ),
        "route": (
            1,
            "LineString",
            [
                "policy",
                "status",
                "cost",
                "length",
                "disambiguation_cost",
                "n_disambiguations",
                "replans",
                "source",
                "target",
            ],
        ),
        "route_legs": (
            len(trav.legs()),
            "LineString",
            ["leg", "start_vertex", "end_vertex", "length"],
        ),
        "disambiguations": (
            trav.n_disambiguations,
            "Point",
            ["order", "step", "vertex", "obstacle", "outcome", "cost", "cumulative_cost"],
        ),
        "endpoints": (2, "Point", ["role", "node"]),
        "run": (1, None, ["seed", "composition", "oopgis_version", "created", "attribution"]),
        "reps": (3, None, ["rep", "cost", "note"]),
    }
    for layer, (count, gtype, fields) in expected.items():
        got = info(layer)
        assert got["features"] == count, layer
        assert got["geometry_type"] == gtype, layer
        assert set(fields) <= set(got["fields"]), layer
    assert trav.n_disambiguations >= 2


def test_read_obstacles_is_exact(local_run, local_file):
    _, field, _ = local_run
    back = ogio.read_obstacles(local_file)
    assert len(back) == len(field)
    assert np.array_equal(back.centers, field.centers)
    assert np.array_equal(back.radius, field.radius)
    assert np.array_equal(back.truth, field.truth)
    assert back.truth.dtype == bool
    assert np.array_equal(back.p, field.p)
    assert np.array_equal(back.cost, field.cost)
    assert back.crs is None


def test_local_frame_has_no_crs(local_file):
    """A network without CRS: GDAL's "Undefined SRS" record, no engineering CRS for QGIS."""
    rows = _sql(local_file, "SELECT table_name, srs_id FROM gpkg_geometry_columns")
    assert {name for name, _ in rows} == set(LAYERS) - {"run"}
    assert {srs for _, srs in rows} == {99999}  # srs_id -1 made QGIS 3.22 raise errors
    contents = dict(_sql(local_file, "SELECT table_name, srs_id FROM gpkg_contents"))
    assert {contents[name] for name, _ in rows} == {99999}
    (row,) = _sql(local_file, "SELECT srs_name, organization, organization_coordsys_id, "
                  "definition FROM gpkg_spatial_ref_sys WHERE srs_id = 99999")  # fmt: skip
    assert row == ("Undefined SRS", "GDAL", 99999, "undefined")
    for layer in LAYERS[:-1]:
        assert pyogrio.read_info(local_file, layer=layer)["crs"] is None
    assert ogio.read_crs(local_file) is None
    run = pyogrio.read_dataframe(local_file, layer="run")
    assert run.loc[0, "crs"] == "local"
    assert run.loc[0, "unit"] == "lattice units"  # of the costs: no CRS, no metres


def test_projected_crs_round_trip(tmp_path):
    sc, field, trav = run_with_both_outcomes(crs="EPSG:32616")
    path = ogio.write_gpkg(
        tmp_path / "utm.gpkg", network=sc.network, field=field, traversal=trav, window=sc.window
    )
    utm = pyproj.CRS.from_epsg(32616)
    for layer in LAYERS[:-1]:
        assert pyproj.CRS.from_user_input(pyogrio.read_info(path, layer=layer)["crs"]) == utm
    assert ogio.read_crs(path) == utm
    back = ogio.read_obstacles(path)
    assert back.crs == utm
    assert np.array_equal(back.centers, field.centers)
    srs = _sql(path, "SELECT DISTINCT srs_id FROM gpkg_geometry_columns")
    assert srs == [(32616,)]
    run = pyogrio.read_dataframe(path, layer="run")
    assert pyproj.CRS.from_wkt(run.loc[0, "crs"]) == utm


def test_attribute_values(local_run, local_file):
    sc, field, trav = local_run
    obs = pyogrio.read_dataframe(local_file, layer="obstacles")
    ev = trav.events
    dis = obs["disambiguated"].to_numpy()
    assert dis.dtype == bool
    assert set(np.flatnonzero(dis)) == set(trav.event_obstacle)
    # order: the position in the sequence, NULL when never disambiguated
    assert obs.loc[~dis, "order"].isna().all()
    assert obs.loc[~dis, "outcome"].isna().all()
    by_id = obs.set_index("id")
    for row in ev.itertuples():
        assert by_id.loc[row.obstacle, "order"] == row.order
        assert by_id.loc[row.obstacle, "outcome"] == row.outcome
    # disks are centred on the exact centres
    cent = shapely.get_coordinates(shapely.centroid(obs.geometry.values))
    assert np.allclose(cent, field.centers, atol=1e-6)

    pts = pyogrio.read_dataframe(local_file, layer="disambiguations")
    assert pts["obstacle"].tolist() == trav.event_obstacle.tolist()
    assert pts["outcome"].tolist() == ev["outcome"].tolist()
    assert np.array_equal(pts["cumulative_cost"].to_numpy(), trav.event_cumulative)
    assert np.array_equal(
        shapely.get_coordinates(pts.geometry.values), sc.network.xy[trav.event_vertex]
    )

    route = pyogrio.read_dataframe(local_file, layer="route")
    summary = trav.summary()
    for key in ("cost", "length", "disambiguation_cost", "n_disambiguations", "replans"):
        assert route.loc[0, key] == summary[key], key
    assert route.loc[0, "status"] == "reached"
    assert route.loc[0, "policy"] == trav.policy
    assert (route.loc[0, "source"], route.loc[0, "target"]) == (sc.source, sc.target)
    assert np.array_equal(shapely.get_coordinates(route.geometry.values), sc.network.xy[trav.walk])

    legs = pyogrio.read_dataframe(local_file, layer="route_legs")
    assert legs["start_vertex"].tolist() == [int(leg[0]) for leg in trav.legs()]
    assert legs["end_vertex"].tolist() == [int(leg[-1]) for leg in trav.legs()]
    assert legs["length"].sum() == pytest.approx(trav.length, rel=1e-12)

    ends = pyogrio.read_dataframe(local_file, layer="endpoints")
    assert ends["role"].tolist() == ["source", "target"]
    assert ends["node"].tolist() == [sc.source, sc.target]

    edges = pyogrio.read_dataframe(local_file, layer="network_edges", read_geometry=False)
    assert np.array_equal(edges["u"].to_numpy(), sc.network.edges[:, 0])
    assert np.array_equal(edges["length"].to_numpy(), sc.network.length)


def test_run_table(local_file):
    run = pyogrio.read_dataframe(local_file, layer="run")
    row = run.iloc[0]
    assert row["seed"] == 8
    assert json.loads(row["composition"]) == {"n_true": 50, "n_false": 50}
    assert row["radius"] == 4.5
    assert row["oopgis_version"] == og.__version__
    created = datetime.fromisoformat(row["created"])
    assert created.utcoffset().total_seconds() == 0
    assert row["attribution"] == ""
    reps = pyogrio.read_dataframe(local_file, layer="reps")
    assert reps["cost"].tolist() == [99.0, 101.5, 120.25]
    assert reps["note"].isna().tolist() == [False, True, False]


def test_geopackage_version_1_3(local_file):
    assert _sql(local_file, "PRAGMA application_id") == [(0x47504B47,)]  # "GPKG"
    assert _sql(local_file, "PRAGMA user_version") == [(10300,)]


def test_ogrinfo_lists_every_layer(local_file):
    assert ogrinfo_layers(local_file) == [*LAYERS, "reps", STYLES]


# -- attribution, empty layers, degenerate walks --------------------------------------------------
def test_attribution_in_every_description(tmp_path):
    net = _small_network(attribution=OSM, crs="EPSG:32616")
    field = og.ObstacleField.empty(crs="EPSG:32616")
    trav = og.reset_disambiguation(net, field, 0, 8)
    path = ogio.write_gpkg(tmp_path / "osm.gpkg", network=net, field=field, traversal=trav)
    rows = _sql(path, "SELECT table_name, description FROM gpkg_contents")
    assert {name for name, _ in rows} == {*LAYERS, STYLES}
    assert all(desc == OSM for _, desc in rows)
    run = pyogrio.read_dataframe(path, layer="run")
    assert run.loc[0, "attribution"] == OSM


def test_no_attribution_no_description(local_file):
    rows = _sql(local_file, "SELECT description FROM gpkg_contents")
    assert all(not desc for (desc,) in rows)


def test_empty_field_writes_every_layer(tmp_path):
    sc = og.paper_scenario(size=11, window=(2.0, 2.0, 8.0, 8.0), source=(5, 10), target=(5, 0))
    field = og.ObstacleField.empty()
    trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
    assert trav.n_disambiguations == 0
    path = ogio.write_gpkg(tmp_path / "empty.gpkg", network=sc.network, field=field, traversal=trav)
    assert ogio.read_layers(path) == [*LAYERS, STYLES]
    obs = pyogrio.read_info(path, layer="obstacles")
    assert obs["features"] == 0
    assert obs["geometry_type"] == "Polygon"
    assert "order" in obs["fields"]
    ev = pyogrio.read_info(path, layer="disambiguations")
    assert ev["features"] == 0
    assert ev["geometry_type"] == "Point"
    assert list(ev["fields"]) == list(trav.events.columns)
    assert dict(zip(ev["fields"], ev["dtypes"], strict=True))["outcome"] == "object"
    assert dict(zip(ev["fields"], ev["dtypes"], strict=True))["vertex"] == "int64"
    win = pyogrio.read_info(path, layer="window")  # no window given: the layer exists, empty
    assert win["features"] == 0
    assert len(ogio.read_obstacles(path)) == 0
    route = pyogrio.read_dataframe(path, layer="route")
    assert route.loc[0, "length"] == pytest.approx(10.0)


def test_single_vertex_walk_is_a_degenerate_line(tmp_path):
    net = _small_network()
    trav = og.reset_disambiguation(net, og.ObstacleField.empty(), 4, 4)
    assert len(trav.walk) == 1
    path = ogio.write_gpkg(
        tmp_path / "still.gpkg", network=net, field=og.ObstacleField.empty(), traversal=trav
    )
    route = pyogrio.read_dataframe(path, layer="route")
    assert len(route) == 1
    coords = shapely.get_coordinates(route.geometry.values)
    assert np.array_equal(coords, net.xy[[4, 4]])
    assert route.loc[0, "length"] == 0.0
    legs = pyogrio.read_info(path, layer="route_legs")
    assert legs["features"] == len(trav.legs())


def test_route_follows_curved_edges(tmp_path):
    xy = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0]])
    bend = shapely.LineString([(0, 0), (5, 5), (10, 0)])
    # edge 1 is stored from node 2 to node 1, so the walk must reverse its shape
    geometry = [bend, shapely.LineString([(20, 0), (15, -3), (10, 0)])]
    net = og.Network.from_arrays(xy, np.array([[0, 1], [2, 1]]), geometry=geometry)
    trav = og.reset_disambiguation(net, og.ObstacleField.empty(), 0, 2)
    path = ogio.write_gpkg(
        tmp_path / "curved.gpkg", network=net, field=og.ObstacleField.empty(), traversal=trav
    )
    route = pyogrio.read_dataframe(path, layer="route")
    coords = shapely.get_coordinates(route.geometry.values)
    assert coords.tolist() == [[0, 0], [5, 5], [10, 0], [15, -3], [20, 0]]
    assert route.loc[0, "length"] == pytest.approx(net.length.sum())
    legs = pyogrio.read_dataframe(path, layer="route_legs")
    assert legs["length"].sum() == pytest.approx(net.length.sum())


# -- atomicity and output errors ------------------------------------------------------------------
def _write(path, run):
    sc, field, trav = run
    return ogio.write_gpkg(path, network=sc.network, field=field, traversal=trav, window=sc.window)


def test_missing_directory_raises_before_work(tmp_path, local_run):
    target = tmp_path / "nope" / "run.gpkg"
    with pytest.raises(OutputError, match="nope"):
        _write(target, local_run)
    assert not (tmp_path / "nope").exists()
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(OutputError, match="nope"):
        check_writable(target)


def test_bad_output_paths(tmp_path, local_run):
    folder = tmp_path / "dir.gpkg"
    folder.mkdir()
    with pytest.raises(OutputError, match="directory"):
        _write(folder, local_run)
    with pytest.raises(OutputError, match=r"\.gpkg"):
        _write(tmp_path / "run.sqlite", local_run)
    afile = tmp_path / "file.txt"
    afile.write_text("x")
    with pytest.raises(OutputError, match="not a directory"):
        _write(afile / "run.gpkg", local_run)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dir.gpkg", "file.txt"]
    assert check_writable(tmp_path / "ok.GPKG") == tmp_path / "ok.GPKG"
    assert check_writable(tmp_path / "ok.png", suffixes=".png").name == "ok.png"


def _as_nobody(code: str, home: Path) -> subprocess.CompletedProcess:
    """Run ``python -c code`` as the unprivileged user ``nobody`` (root ignores permission bits)."""
    setpriv = shutil.which("setpriv")
    assert setpriv, "setpriv (util-linux) is needed to drop root privileges"
    env = dict(os.environ, HOME=str(home))  # numba's cache falls back to the user's home
    return subprocess.run(
        [setpriv, "--reuid=65534", "--regid=65534", "--clear-groups", sys.executable, "-c", code],
        capture_output=True, text=True, env=env, timeout=300, check=False,
    )  # fmt: skip


@pytest.mark.skipif(os.name != "posix", reason="POSIX permission bits")
def test_unwritable_directory(tmp_path, local_run):
    if os.geteuid() != 0:
        locked = tmp_path / "locked"
        locked.mkdir()
        locked.chmod(0o500)
        try:
            with pytest.raises(OutputError, match="not writable"):
                _write(locked / "run.gpkg", local_run)
        finally:
            locked.chmod(0o700)
        return
    # as root (CI), the same check through the command line, run as nobody
    base = Path(tempfile.mkdtemp(prefix="oopgis-perm-"))
    try:
        base.chmod(0o755)
        (base / "locked").mkdir(mode=0o555)
        (base / "home").mkdir(mode=0o777)
        (base / "home").chmod(0o777)
        out = base / "locked" / "run.gpkg"
        code = f"import sys, oopgis.cli as c; sys.exit(c.main(['route', '--out', {str(out)!r}]))"
        done = _as_nobody(code, base / "home")
        assert done.returncode == 2, done.stderr[-2000:]
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and "not writable" in lines[0], done.stderr
        assert not any((base / "locked").iterdir())
    finally:
        shutil.rmtree(base, ignore_errors=True)


def _fail_on_third_layer(monkeypatch):
    real = pyogrio.write_dataframe
    calls = []

    def flaky(df, path, *args, **kwargs):
        calls.append(kwargs.get("layer"))
        if len(calls) == 3:
            raise RuntimeError("disk on fire")
        return real(df, path, *args, **kwargs)

    monkeypatch.setattr(pyogrio, "write_dataframe", flaky)
    return calls


def test_failure_midway_leaves_nothing(tmp_path, local_run, monkeypatch):
    calls = _fail_on_third_layer(monkeypatch)
    dest = tmp_path / "run.gpkg"
    with pytest.raises(RuntimeError, match="disk on fire"):
        _write(dest, local_run)
    assert len(calls) == 3
    assert not dest.exists()
    assert list(tmp_path.iterdir()) == []  # no temporary file or directory left behind


def test_failed_overwrite_keeps_the_old_file(tmp_path, local_run, monkeypatch):
    dest = tmp_path / "run.gpkg"
    _write(dest, local_run)
    before = dest.read_bytes()
    _fail_on_third_layer(monkeypatch)
    with pytest.raises(RuntimeError):
        _write(dest, local_run)
    assert dest.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["run.gpkg"]
    assert ogio.read_layers(dest) == [*LAYERS, STYLES]


def test_existing_file_is_replaced(tmp_path, local_run):
    dest = tmp_path / "run.gpkg"
    dest.write_bytes(b"not a geopackage")
    _write(dest, local_run)
    assert ogio.read_layers(dest) == [*LAYERS, STYLES]
    assert [p.name for p in tmp_path.iterdir()] == ["run.gpkg"]


def test_invalid_inputs_raise_before_any_file(tmp_path, local_run):
    sc, field, trav = local_run
    dest = tmp_path / "run.gpkg"
    kw = dict(network=sc.network, field=field, traversal=trav)
    with pytest.raises(InvalidParameterError, match="reserved"):
        ogio.write_gpkg(dest, **kw, run={"created": "yesterday"})
    with pytest.raises(InvalidParameterError, match="clashes"):
        ogio.write_gpkg(dest, **kw, tables={"route": pd.DataFrame({"a": [1]})})
    with pytest.raises(InvalidParameterError, match="DataFrame"):
        ogio.write_gpkg(dest, **kw, tables={"reps": [1, 2]})
    utm_field = og.ObstacleField(
        field.centers, field.radius, field.truth, field.p, field.cost, crs="EPSG:32616"
    )
    with pytest.raises(CRSError):
        ogio.write_gpkg(dest, network=sc.network, field=utm_field, traversal=trav)
    other = _small_network()
    with pytest.raises(InvalidParameterError):
        ogio.write_gpkg(dest, network=other, field=field, traversal=trav)
    assert list(tmp_path.iterdir()) == []


# -- reading errors -------------------------------------------------------------------------------
def test_read_obstacles_errors(tmp_path, local_file):
    with pytest.raises(InputFileError, match="missing.gpkg"):
        ogio.read_obstacles(tmp_path / "missing.gpkg")
    with pytest.raises(InputFileError, match="missing.gpkg"):
        ogio.read_layers(tmp_path / "missing.gpkg")
    with pytest.raises(InputFileError, match="'nolayer'"):
        ogio.read_obstacles(local_file, layer="nolayer")
    with pytest.raises(InputFileError, match="'x', 'y'|x, y"):
        ogio.read_obstacles(local_file, layer="route")
    partial = tmp_path / "partial.gpkg"
    obs = pyogrio.read_dataframe(local_file, layer="obstacles").drop(columns=["p"])
    with pytest.warns(UserWarning, match="crs"):  # the lattice's layers have no CRS
        pyogrio.write_dataframe(obs, partial, layer="obstacles")
    with pytest.raises(InputFileError, match=r"\bp\b"):
        ogio.read_obstacles(partial)
    bad = tmp_path / "bad.gpkg"
    bad.write_text("not a geopackage")
    with pytest.raises(InputFileError, match="bad.gpkg"):
        ogio.read_obstacles(bad)


def test_write_table(tmp_path):
    df = pd.DataFrame({"rep": [0, 1], "cost": [99.0, 103.5], "status": ["reached", "reached"]})
    for name in ("reps.parquet", "reps.csv"):
        out = ogio.write_table(df, tmp_path / name)
        back = pd.read_parquet(out) if name.endswith("parquet") else pd.read_csv(out)
        assert back["cost"].tolist() == [99.0, 103.5]
        assert back["status"].tolist() == ["reached", "reached"]
    with pytest.raises(OutputError, match=r"\.parquet"):
        ogio.write_table(df, tmp_path / "reps.xlsx")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["reps.csv", "reps.parquet"]
