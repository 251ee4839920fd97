"""Nothing oopgis reads back executes code; paths stay where the user put them.

Each test plants a threat (a pickled payload in a cache entry, a scenario choosing its cache
folder, data paths leading out of a scenario's or design's folder, GDAL virtual sources as
window or obstacles files) and proves that it runs no code and changes no file. The fuzz tests
feed the cache reader and the scenario reader random and mutated inputs: only the documented
errors may escape.
"""

from __future__ import annotations

import io
import json
import math
import os
import pathlib
import pickle
import shutil
import tempfile
import warnings
import zipfile
from pathlib import Path

import geopandas as gpd
import numpy as np
import pytest
import shapely
from helpers import assert_refused, data_file, snapshot
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from oopgis import io as oio
from oopgis.cli import main
from oopgis.errors import InputFileError, OopgisError
from oopgis.experiment import load_design
from oopgis.scenarios import load_network, load_scenario
from oopgis.sources import cache
from oopgis.window import Window

ROUTE = ["route", "--radius", "25", "--cost", "60", "--json"]


class _Touch:
    """Unpickling this creates ``marker``: the payload a planted cache entry carries."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (pathlib.Path.touch, (pathlib.Path(self.marker),))


def _payload(marker: Path) -> bytes:
    return pickle.dumps(_Touch(marker))


def _live(tmp_path: Path) -> None:
    """The payload is live: unpickled, it creates its marker (a control marker here)."""
    control = tmp_path / "control-marker"
    pickle.loads(_payload(control))
    assert control.exists()
    control.unlink()


@pytest.fixture()
def osm(tmp_path):
    """A copy of the Aguascalientes extract in its own folder (the copy is what a run reads)."""
    folder = tmp_path / "in"
    folder.mkdir()
    dst = folder / "aguascalientes.osm.bz2"
    shutil.copy(data_file("osm/aguascalientes.osm.bz2"), dst)
    return dst


def _run(argv, capsys) -> tuple[int, str, str]:
    capsys.readouterr()
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _entry(folder: Path) -> Path:
    (entry,) = folder.glob("network-*.npz")
    return entry


def _npz(path: Path, arrays: dict, *, allow_pickle: bool = False) -> None:
    with open(path, "wb") as f:
        np.savez(f, allow_pickle=allow_pickle, **arrays)


def _meta(values: dict) -> np.ndarray:
    return np.frombuffer(json.dumps(values).encode(), dtype=np.uint8)


def _is_current(entry: Path) -> bool:
    """The entry reads back, and holds no pickled member."""
    net, _ = cache.read_network(entry)
    with zipfile.ZipFile(entry) as zf:
        names = zf.namelist()
    return net.n_edges > 0 and not any("pickle" in n for n in names)


# -- (a) a cache entry carrying a pickle payload ---------------------------------------------------
def _plants(marker: Path) -> dict:
    """Ways to hide the payload in an entry: name → ``write(path, valid_entry_bytes)``."""
    payload = np.frombuffer(_payload(marker), dtype=np.uint8)
    old_meta = {"format": 1, "crs": None, "heuristic": "euclidean", "spacing": 1.0,
                "name": "x", "attribution": "", "grid": None, "weight": "length", "unit": "m",
                "note": ""}  # fmt: skip

    def old_format(path: Path, _valid: bytes) -> None:  # what the pickle-reading format 1 unpickled
        _npz(path, {"xy": np.zeros((2, 2)), "edges": np.array([[0, 1]]),
                    "length": np.ones(1), "node_ids_pickle": payload,
                    "edge_data_pickle": payload, "meta": _meta(old_meta)})  # fmt: skip

    def object_member(
        path: Path, _valid: bytes
    ) -> None:  # an object array: np.load would unpickle it
        _npz(path, {"xy": np.array([_Touch(marker)], dtype=object),
                    "meta": _meta({**old_meta, "format": cache.FORMAT})},
             allow_pickle=True)  # fmt: skip

    def extra_member(path: Path, valid: bytes) -> None:  # a valid entry plus a pickle member
        with np.load(io.BytesIO(valid)) as z:
            arrays = {k: z[k] for k in z.files}
        meta = json.loads(arrays.pop("meta").tobytes())
        arrays["edge_data_pickle"] = payload
        meta["members"] = sorted(arrays)
        meta["digest"] = cache._digest(arrays, meta)  # a forger can compute the digest too
        _npz(path, {**arrays, "meta": _meta(meta)})

    def raw_pickle(
        path: Path, _valid: bytes
    ) -> None:  # not an archive at all: np.load would unpickle it
        path.write_bytes(_payload(marker))

    return {"old-format": old_format, "object-member": object_member,
            "extra-member": extra_member, "raw-pickle": raw_pickle}  # fmt: skip


@pytest.mark.parametrize("plant", ["old-format", "object-member", "extra-member", "raw-pickle"])
def test_a_planted_pickle_entry_runs_no_code_and_is_rebuilt(osm, tmp_path, capsys, plant):
    _live(tmp_path)
    marker = tmp_path / "marker"
    folder = tmp_path / "c"
    argv = [*ROUTE, "--osm-file", osm]
    code, out, _ = _run(argv, capsys)
    assert code == 0
    plain = json.loads(out)
    assert _run([*argv, "--cache", folder], capsys)[0] == 0
    entry = _entry(folder)  # the very name cached_network reads
    _plants(marker)[plant](entry, entry.read_bytes())
    code, out, err = _run([*argv, "--cache", folder], capsys)
    assert code == 0, err
    assert not marker.exists()
    assert json.loads(out)["cost"] == plain["cost"]
    assert "rebuilt and replaced" in err and "Traceback" not in err
    assert _entry(folder) == entry and _is_current(entry)  # rebuilt, replaced, one entry
    assert "rebuilt" not in _run([*argv, "--cache", folder], capsys)[2]  # then a plain hit
    assert not marker.exists()


def test_compare_and_sweep_workers_read_no_planted_entry(tmp_path, capsys):
    marker = tmp_path / "marker"
    folder = tmp_path / "c"
    argv = ["compare", "--scenario", "aguascalientes-compare", "--reps", "2", "--json"]
    code, out, _ = _run([*argv, "--cache", folder], capsys)
    assert code == 0
    table = json.loads(out)["table"]
    entry = _entry(folder)
    _plants(marker)["old-format"](entry, b"")
    code, out, err = _run([*argv, "--cache", folder], capsys)
    assert code == 0, err
    assert json.loads(out)["table"] == table and not marker.exists() and _is_current(entry)
    # sweep workers (two processes) on the same planted entry
    design = tmp_path / "real.toml"
    design.write_text(_REAL_DESIGN)
    _plants(marker)["raw-pickle"](entry, b"")
    code, _, err = _run(["sweep", design, "--out", tmp_path / "p", "--workers", "2", "--cache",
                         folder, "--chunk-size", "2", "--progress", "none"], capsys)  # fmt: skip
    assert code == 0, err
    assert not marker.exists() and _is_current(entry)


_REAL_DESIGN = """
name = "agu"
pattern = "uniform"
composition = "false"
replications = 2
seed = 5
[grid]
n_false = [4]
[obstacles]
radius = 40.0
cost = 60.0
[network]
kind = "scenario"
scenario = "aguascalientes"
"""


# -- (b) digest mismatch, old format, truncation ---------------------------------------------------
def _rewrite(entry: Path, change) -> None:
    """Rewrite a valid entry's members through ``change(arrays, meta)``."""
    with np.load(entry) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(arrays.pop("meta").tobytes())
    change(arrays, meta)
    _npz(entry, {**arrays, "meta": _meta(meta)})


def _moved_node(arrays, meta) -> None:
    arrays["xy"] = arrays["xy"].copy()
    arrays["xy"][0, 0] += 1000.0  # the digest is left as it was


def _old(arrays, meta) -> None:
    meta["format"] = 1


def _renamed(arrays, meta) -> None:
    meta["name"] = "another network"  # the meta is covered by the digest too


@pytest.mark.parametrize(
    ("damage", "reason"),
    [
        (lambda e: _rewrite(e, _moved_node), "digest does not match"),
        (lambda e: _rewrite(e, _renamed), "digest does not match"),
        (lambda e: _rewrite(e, _old), "format 1, not 2"),
        (lambda e: e.write_bytes(e.read_bytes()[: len(e.read_bytes()) // 2]), "not a current"),
        (lambda e: e.write_bytes(b""), "not a current"),
    ],
    ids=["digest-arrays", "digest-meta", "old-format", "truncated", "empty"],
)
def test_a_damaged_entry_is_rebuilt_with_a_note(osm, tmp_path, damage, reason):
    folder = tmp_path / "c"
    built = load_network("osm_file", osm, network_cache=folder)
    entry = _entry(folder)
    good = entry.read_bytes()
    damage(entry)
    with pytest.raises(InputFileError, match=reason):
        cache.read_network(entry)
    notes: list[str] = []
    again = load_network("osm_file", osm, network_cache=folder, note=notes.append)
    assert len(notes) == 1 and reason in notes[0] and "rebuilt and replaced" in notes[0]
    assert np.array_equal(again.xy, built.xy) and again.name == built.name
    assert entry.read_bytes() == good  # the same entry again: the build is deterministic


# -- (c) a scenario choosing its cache folder ------------------------------------------------------
@pytest.mark.parametrize("key", ["network_cache", "cache_folder"])
@pytest.mark.parametrize("folder", ["evil-cache", "../../evil-cache", "/tmp/oopgis-evil-cache"])
def test_a_scenario_file_cannot_choose_a_cache_folder(tmp_path, capsys, key, folder):
    base = tmp_path / "a" / "b"
    base.mkdir(parents=True)
    text = data_file("scenarios/aguascalientes.toml").read_text()
    scenario = base / "s.toml"
    scenario.write_text(text.replace('network_type = "all"', f'network_type = "all"\n{key} = '
                                                            f'"{folder}"'))  # fmt: skip
    line = assert_refused(["route", "--scenario", scenario, "--json"], tmp_path, capsys,
                          match=rf"\[network\] {key} .*--cache DIR")  # fmt: skip
    assert str(scenario) in line
    assert not (base / folder).exists() and not Path("/tmp/oopgis-evil-cache").exists()
    with pytest.raises(InputFileError, match=key):
        load_scenario(scenario, network_cache=tmp_path / "c")  # the caller's folder: still no
    assert not (tmp_path / "c").exists()


# -- (d) data paths leading out of a scenario's or a design's folder -------------------------------
@pytest.fixture()
def outside(tmp_path):
    """A folder beside the scenario's, holding a network and a window file."""
    folder = tmp_path / "outside"
    folder.mkdir()
    shutil.copy(data_file("osm/aguascalientes.osm.bz2"), folder / "x.osm.bz2")
    shutil.copy(data_file("boundaries/lee_county_al.geojson"), folder / "w.geojson")
    shutil.copy(data_file("scenarios/aguascalientes.toml"), folder / "s.toml")
    return folder


def _scenario_with(base: Path, old: str, new: str) -> Path:
    base.mkdir(parents=True, exist_ok=True)
    text = data_file("scenarios/aguascalientes.toml").read_text()
    assert old in text
    path = base / "s.toml"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize("how", ["dotdot", "absolute", "symlink", "home"])
@pytest.mark.parametrize("table", ["network", "window"])
def test_scenario_paths_stay_in_the_scenario_folder(tmp_path, outside, capsys, how, table):
    base = tmp_path / "a" / "b"
    name = "x.osm.bz2" if table == "network" else "w.geojson"
    base.mkdir(parents=True)
    value = {
        "dotdot": f"../../outside/{name}",
        "absolute": str(outside / name),
        "symlink": "link",
        "home": f"~/{name}",
    }[how]
    if how == "symlink":
        (base / "link").symlink_to(outside / name)
    if table == "network":
        path = _scenario_with(base, 'osm_file = "sample:aguascalientes"', f'osm_file = "{value}"')
        key = r"\[network\] osm_file"
    else:
        path = _scenario_with(base, "factor = 0.8 ", f'file = "{value}" ')
        key = r"\[window\] file"
    for argv in (["route", "--scenario", path, "--json"],
                 ["compare", "--scenario", path, "--reps", "1", "--json"]):  # fmt: skip
        line = assert_refused(argv, tmp_path, capsys, match=rf"{key} .*outside the file's folder")
        assert str(path) in line
    with pytest.raises(InputFileError, match="outside"):
        load_scenario(path)


def test_paths_inside_the_folder_and_explicit_choices_load(tmp_path, outside):
    base = tmp_path / "a"
    base.mkdir()
    shutil.copy(outside / "x.osm.bz2", base / "x.osm.bz2")
    (base / "sub").mkdir()
    (base / "sub" / "link.osm.bz2").symlink_to(base / "x.osm.bz2")  # a link that stays inside
    for value in ("x.osm.bz2", "sub/../x.osm.bz2", "sub/link.osm.bz2", str(base / "x.osm.bz2")):
        path = _scenario_with(base, 'osm_file = "sample:aguascalientes"', f'osm_file = "{value}"')
        assert load_scenario(path).scenario.network.n_edges > 0
    # the Python caller's explicit choices: another data folder, or anywhere
    path = _scenario_with(base, 'osm_file = "sample:aguascalientes"', 'osm_file = "x.osm.bz2"')
    assert load_scenario(path, data_dir=outside).scenario.network.n_edges > 0
    far = _scenario_with(base, 'osm_file = "sample:aguascalientes"',
                         f'osm_file = "{outside / "x.osm.bz2"}"')  # fmt: skip
    assert load_scenario(far, allow_outside=True).scenario.network.n_edges > 0


@pytest.mark.parametrize("how", ["dotdot", "absolute", "symlink"])
def test_a_design_names_no_scenario_outside_its_folder(tmp_path, outside, capsys, how):
    designs = tmp_path / "d"
    designs.mkdir()
    value = {"dotdot": "../outside/s.toml", "absolute": str(outside / "s.toml"),
             "symlink": "link.toml"}[how]  # fmt: skip
    if how == "symlink":
        (designs / "link.toml").symlink_to(outside / "s.toml")
    design = designs / "real.toml"
    design.write_text(_REAL_DESIGN.replace('"aguascalientes"', f'"{value}"'))
    line = assert_refused(["sweep", design, "--out", tmp_path / "out", "--progress", "none"],
                          tmp_path, capsys, match="network.scenario .*outside")  # fmt: skip
    assert str(design) in line
    with pytest.raises(InputFileError, match="outside"):
        load_design(design)
    assert load_design(design, allow_outside=True).network["scenario"] == str(
        (outside / "s.toml").resolve()
    )


def test_a_design_reads_the_scenario_beside_it(tmp_path, outside, monkeypatch):
    designs = tmp_path / "d"
    designs.mkdir()
    shutil.copy(outside / "s.toml", designs / "s.toml")
    design = designs / "real.toml"
    design.write_text(_REAL_DESIGN.replace('"aguascalientes"', '"s.toml"'))
    monkeypatch.chdir(tmp_path)  # relative to the design's folder, not the working directory
    assert load_design(design).network["scenario"] == str((designs / "s.toml").resolve())
    shipped = tmp_path / "shipped.toml"
    shipped.write_text(_REAL_DESIGN)
    assert load_design(shipped).network["scenario"] == "aguascalientes"  # a name stays a name


# -- (e) GDAL virtual sources as window and obstacles files ----------------------------------------
def _vrt(source: Path, layer: str, name: str) -> str:
    return (
        f'<OGRVRTDataSource><OGRVRTLayer name="{name}"><SrcDataSource>{source}'
        f"</SrcDataSource><SrcLayer>{layer}</SrcLayer></OGRVRTLayer></OGRVRTDataSource>"
    )


@pytest.fixture()
def window_gpkg(tmp_path):
    """A plain window file elsewhere, in the lattice's local frame."""
    folder = tmp_path / "elsewhere"
    folder.mkdir()
    path = folder / "w.gpkg"
    with warnings.catch_warnings():  # a local frame has no CRS to write
        warnings.simplefilter("ignore", UserWarning)
        gpd.GeoDataFrame(geometry=[shapely.box(20, 20, 80, 80)]).to_file(path, layer="w")
    return path


@pytest.mark.parametrize("name", ["w.vrt", "w.VRT", "w.ovf", "w.gpkg", "w.geojson"])
def test_a_virtual_window_file_is_refused(tmp_path, window_gpkg, capsys, name):
    vrt = tmp_path / name
    vrt.write_text("\n  " + _vrt(window_gpkg, "w", "w"))
    # the planted file is live: with the opt-in, GDAL reads the file it points at
    assert Window.from_file(vrt, allow_virtual=True).geometry.equals(shapely.box(20, 20, 80, 80))
    assert_refused([*ROUTE, "--window-file", vrt], tmp_path, capsys, match="GDAL virtual")
    assert_refused(["sample", "--window-file", vrt, "--out", tmp_path / "s.gpkg"], tmp_path, capsys,
                   match="GDAL virtual")  # fmt: skip
    with pytest.raises(InputFileError, match="allow_virtual=True"):
        Window.from_file(vrt)


@pytest.mark.parametrize(
    "value",
    ["/vsicurl/http://127.0.0.1:9/w.gpkg", "/vsizip/w.zip/w.shp", "https://127.0.0.1:9/w.gpkg",
     "w.zip", "GPKG:w.gpkg:w"],
)  # fmt: skip
def test_virtual_paths_are_refused(tmp_path, capsys, value, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert_refused([*ROUTE, "--window-file", value], tmp_path, capsys, match="GDAL|URL|archive")
    assert_refused([*ROUTE, "--obstacles", value], tmp_path, capsys, match="GDAL|URL|archive")


def test_a_scenario_window_file_that_is_a_vrt_is_refused(tmp_path, capsys):
    base = tmp_path / "a"
    base.mkdir()
    real = base / "real.geojson"
    shutil.copy(data_file("boundaries/lee_county_al.geojson"), real)
    (base / "w.gpkg").write_text(_vrt(real, "lee_county_al", "w"))  # VRT content, plain name
    path = _scenario_with(base, "factor = 0.8 ", 'file = "w.gpkg" ')
    assert_refused(["route", "--scenario", path, "--json"], tmp_path, capsys,
                   match="window file .*its content is a VRT")  # fmt: skip


@pytest.mark.parametrize("name", ["o.vrt", "o.gpkg"])
def test_a_virtual_obstacles_file_is_refused(tmp_path, capsys, name):
    run = tmp_path / "elsewhere" / "run.gpkg"
    run.parent.mkdir()
    assert _run(["route", "--out", run, "--seed", "8", "--json"], capsys)[0] == 0
    vrt = tmp_path / name
    vrt.write_text(_vrt(run, "obstacles", "obstacles"))
    field = oio.read_obstacles(vrt, allow_virtual=True)  # live: the opt-in reads the run's disks
    assert np.array_equal(field.centers, oio.read_obstacles(run).centers)
    assert_refused(["route", "--obstacles", vrt, "--json"], tmp_path, capsys,
                   match="obstacles file .*GDAL virtual")  # fmt: skip
    with pytest.raises(InputFileError, match="allow_virtual=True"):
        oio.read_obstacles(vrt)


# -- fuzzing: the cache reader ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def small_entry(tmp_path_factory):
    """A valid entry of a small line network with mixed attributes, and that network."""
    folder = tmp_path_factory.mktemp("entry")
    lines = [shapely.LineString([(0, 0), (100, 0)]), shapely.LineString([(50, -50), (50, 50)])]
    src = folder / "cross.gpkg"
    gpd.GeoDataFrame({"name": ["a", None], "k": [1, 2], "f": [1.5, math.nan]}, geometry=lines,
                     crs="EPSG:32616").to_file(src)  # fmt: skip
    net = load_network("lines", src)
    entry = folder / "entry.npz"
    cache.write_network(net, entry, note="a note")
    return entry.read_bytes(), net


def _equal(a, b) -> bool:
    import pandas as pd

    pd.testing.assert_frame_equal(a.edge_data, b.edge_data)
    return (np.array_equal(a.xy, b.xy) and np.array_equal(a.edges, b.edges)
            and np.array_equal(a.length, b.length) and a.crs == b.crs and a.name == b.name
            and bool(shapely.equals_exact(a.geometry, b.geometry, 0).all()))  # fmt: skip


def _read(data: bytes, marker: Path):
    """Read ``data`` as an entry: a network, or ``None`` for the one documented refusal."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "e.npz"
        path.write_bytes(data)
        try:
            net = cache.read_network(path)[0]
            event("read")
            return net
        except InputFileError as exc:
            event(f"refused: {str(exc).split(': ', 1)[-1][:30]}")
            return None
        finally:
            assert not marker.exists()


_FUZZ = settings(max_examples=int(os.environ.get("FUZZ_N", 80)), deadline=None,
                 suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
_MARKER = Path(tempfile.gettempdir()) / f"oopgis-fuzz-marker-{os.getpid()}"


@_FUZZ
@given(data=st.one_of(st.binary(max_size=2000),
                      st.just(_payload(_MARKER)),
                      st.binary(max_size=200).map(lambda b: b"PK\x03\x04" + b)))  # fmt: skip
def test_fuzz_random_bytes_are_refused(data):
    assert _read(data, _MARKER) is None


@_FUZZ
@given(st.data())
def test_fuzz_mutated_entries_read_equal_or_are_refused(small_entry, data):
    good, net = small_entry
    raw = bytearray(good)
    for _ in range(data.draw(st.integers(1, 4))):
        kind = data.draw(st.sampled_from(["flip", "cut", "insert"]))
        at = data.draw(st.integers(0, len(raw) - 1))
        if kind == "flip":
            raw[at] ^= data.draw(st.integers(1, 255))
        elif kind == "cut":
            del raw[at : at + data.draw(st.integers(1, 64))]
        else:
            raw[at:at] = data.draw(st.binary(min_size=1, max_size=16))
        if not raw:
            break
    got = _read(bytes(raw), _MARKER)
    assert got is None or _equal(got, net)


_ARRAYS = st.one_of(
    st.builds(np.zeros, st.tuples(st.integers(0, 5)), st.sampled_from(["f8", "i8", "u1", "?"])),
    st.builds(
        np.zeros,
        st.tuples(st.integers(0, 4), st.integers(0, 3)),
        st.sampled_from(["f8", "i8", "i4"]),
    ),  # fmt: skip
    st.binary(max_size=64).map(lambda b: np.frombuffer(b, dtype=np.uint8)),
    st.just(np.frombuffer(_payload(_MARKER), dtype=np.uint8)),
    st.just(np.array(["a", "b"])),
)
_JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),  # fmt: skip
    max_leaves=12,
)


_FORGED_NAMES = ("xy", "edges", "node_ids", "node_ids_json", "geom_offsets", "edge_col_0",
                 "edge_col_9", "edge_data_json", "oneway", "stray")  # fmt: skip


@_FUZZ
@given(st.data())
def test_fuzz_forged_members_with_a_true_digest_are_refused_or_read(small_entry, data):
    """A forger who recomputes the digest: the members themselves must be checked."""
    good, _ = small_entry
    with np.load(io.BytesIO(good)) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(arrays.pop("meta").tobytes())
    for _ in range(data.draw(st.integers(1, 3))):
        names = sorted({*arrays, *_FORGED_NAMES})
        target = data.draw(st.sampled_from([*names, "meta"]))
        if target == "meta":
            key = data.draw(st.sampled_from(sorted(meta)))
            meta[key] = data.draw(_JSON)
        elif data.draw(st.booleans()) and target in arrays:
            del arrays[target]
        else:
            arrays[target] = data.draw(_ARRAYS)
    meta["members"] = sorted(arrays)
    meta["digest"] = cache._digest(arrays, meta)
    buf = io.BytesIO()
    np.savez(buf, **arrays, meta=_meta(meta))
    _read(buf.getvalue(), _MARKER)  # a network or the documented refusal, nothing else


# -- fuzzing: the scenario reader ------------------------------------------------------------------
def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        return ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"{json.dumps(str(k))} = {_toml_value(x)}" for k, x in v.items()) + "}"


def _toml(table: dict, prefix: tuple = ()) -> list[str]:
    """A minimal TOML writer (tables as headers, values inline)."""
    out = [f"{json.dumps(str(k))} = {_toml_value(v)}" for k, v in table.items()
           if not isinstance(v, dict)]  # fmt: skip
    for k, v in table.items():
        if isinstance(v, dict):
            keys = (*prefix, k)
            out.append("[" + ".".join(json.dumps(str(p)) for p in keys) + "]")
            out.extend(_toml(v, keys))
    return out


_LEAVES = (st.booleans() | st.integers(-(2**63), 2**63 - 1) | st.floats() | st.text(max_size=12)
           | st.sampled_from(["../x.osm", "/etc/passwd", "sample:aguascalientes", "sample:nope",
                              "sample:mobile-bay", "", "none", "uniform", "strauss", "EPSG:4326",
                              "~/x", "w.vrt"]))  # fmt: skip
_NUMBERS = st.integers(-3, 300) | st.floats(-1e3, 1e3) | st.sampled_from([0, 0.0, 1, -1.0])
_VALUES = st.one_of(
    _NUMBERS,  # plausible values get past the type checks, into the loaders
    st.lists(_NUMBERS, min_size=2, max_size=4),
    st.recursive(
        _LEAVES,
        lambda inner: (
            st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=6), inner, max_size=3)
        ),  # fmt: skip
        max_leaves=8,
    ),
)
#: Keys the mutations favour (the online sources stay out: no query leaves the machine).
_NETWORK_KEYS = ["osm_file", "graphml", "lines", "raster", "network_type", "simplify",
                 "retain_all", "directed", "weight", "layer", "tolerance", "passable",
                 "osm_engine", "network_cache", "largest_component"]  # fmt: skip
_OFFLINE = {"place", "point", "bbox", "polygon", "dist"}


@pytest.fixture(scope="module")
def fuzz_cache(tmp_path_factory):
    """The caller's network cache folder: the unchanged network is built once."""
    return tmp_path_factory.mktemp("cache")


@settings(max_examples=int(os.environ.get("FUZZ_N", 60)), deadline=None)
@given(data=st.data())
def test_fuzz_scenario_files_raise_only_oopgis_errors(fuzz_cache, data):
    import tomllib

    spec = tomllib.loads(data_file("scenarios/aguascalientes.toml").read_text())
    for _ in range(data.draw(st.integers(1, 3))):
        op = data.draw(st.sampled_from(["set"] * 6 + ["drop", "table", "untable", "top"]))
        value = data.draw(_VALUES)
        tables = [t for t in spec if isinstance(spec[t], dict)]
        placements = spec.get("placements")
        subs = [("placements", p) for p, t in placements.items()
                if isinstance(t, dict)] if isinstance(placements, dict) else []  # fmt: skip
        where = data.draw(st.sampled_from([(t,) for t in tables] + subs)) if tables else None
        if op in ("set", "drop") and where is not None:
            table = spec[where[0]] if len(where) == 1 else spec[where[0]][where[1]]
            known = list(table) + (_NETWORK_KEYS if where == ("network",) else [])
            names = st.text(min_size=1, max_size=6)
            key = data.draw(st.sampled_from(known) | names if known else names)
            if key in _OFFLINE:
                continue
            if op == "drop":
                table.pop(key, None)
            else:
                table[key] = value
        elif op == "table" and where is not None and where != ("network",):
            spec[where[0]] = value  # a table replaced by any value
        elif op == "untable" and where is not None:
            del spec[where[0]]
        elif op == "top":
            top = ["name", "seed", "description", "compare", "x"]
            spec[data.draw(st.sampled_from(top))] = value
    raw = data.draw(st.sampled_from([False] * 4 + [True]))  # now and then text, not TOML
    text = data.draw(st.text(max_size=80)) if raw else "\n".join(_toml(spec))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "s.toml"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        before = snapshot(Path(tmp))
        try:
            load_scenario(path, network_cache=fuzz_cache)
            event("loaded")
        except OopgisError as exc:
            event(type(exc).__name__)
        assert snapshot(Path(tmp)) == before
