"""Inputs past oopgis's bounds: deep or huge JSON/TOML, fits that cannot be made, memory limits.

Each refusal is the one-line error contract (:func:`helpers.assert_refused`: exit 2, one
``oopgis: error:`` line, no traceback, nothing written or changed); a legitimate input gets its
answer.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import textwrap
from pathlib import Path

import geopandas as gpd
import numpy as np
import pytest
import shapely
from helpers import TINY_DESIGN, assert_refused, snapshot
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oopgis import _memory
from oopgis._files import MAX_NESTING, parse_json, read_json, read_toml
from oopgis.errors import InputFileError, MemoryLimitError

DEEP = 100_000
#: Dotted keys: parsed unchecked, their cost grows with the square of the length (100,000 parts
#: would take tens of GB), so a regression must not take the machine down: 5,000 (~0.1 GB).
DOTS = 5_000

GOOD_DESIGN = TINY_DESIGN


@pytest.fixture
def here(tmp_path, monkeypatch):
    """Run in a fresh folder (the files a case writes are its only content)."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _write(root: Path, files: dict[str, str | bytes]) -> None:
    for name, content in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")


def _arrays(depth: int) -> str:
    return "[" * depth + "]" * depth


def _objects(depth: int) -> str:
    return '{"a":' * depth + "1" + "}" * depth


# -- 1. nesting and size limits of the JSON and TOML readers ---------------------------------------
JSON_CASES = {
    "arrays": (_arrays(DEEP), "nests arrays or tables 100000 levels deep"),
    "objects": (_objects(DEEP), "nests arrays or tables 100000 levels deep"),
    "unclosed": ("[" * 1_000_000, "1000000 levels deep"),
    "just-over": (_arrays(MAX_NESTING + 1), f"{MAX_NESTING + 1} levels deep"),
    "not-utf8": (b'{"true_beta": [6, 2], "x": "\xe9"}', "not UTF-8"),
    "huge-integer": ("1" * 10_000, "not readable JSON"),
    "too-large": (" " * (2**20 + 1), "larger than 1 MiB"),
}


@pytest.mark.parametrize("case", JSON_CASES, ids=list(JSON_CASES))
def test_sensor_json_past_the_bounds_is_refused(here, capsys, case):
    text, match = JSON_CASES[case]
    _write(here, {"s.json": text})
    assert_refused(["route", "--sensor", "s.json"], here, capsys, match=f"s.json'.*{match}")


def test_a_folder_for_a_sensor_file_is_refused(here, capsys):
    (here / "s.json").mkdir()
    assert_refused(["route", "--sensor", "s.json"], here, capsys, match="is a folder")


TOML_CASES = {
    "arrays": ("pattern = " + _arrays(DEEP) + "\n", "100000 levels deep"),
    "inline-tables": ("pattern = " + "{a = " * DEEP + "1" + "}" * DEEP + "\n", "100000 levels"),
    "dotted-key": ("a" + ".a" * DOTS + " = 1\n", f"dotted key of {DOTS + 1} parts"),
    "dotted-header": ("[a" + ".a" * DOTS + "]\n", f"dotted key of {DOTS + 1} parts"),
    "header-and-key": (
        "[" + ".".join(["a"] * 60) + "]\n" + ".".join(["b"] * 60) + " = 1\n",
        f"more than {MAX_NESTING} levels",
    ),
    "huge-integer": ("seed = " + "1" * 10_000 + "\n", "not readable TOML"),
    "too-large": ("#" + " " * (16 * 2**20) + "\n", "larger than 16 MiB"),
}


@pytest.mark.parametrize("case", TOML_CASES, ids=list(TOML_CASES))
def test_design_toml_past_the_bounds_is_refused(here, capsys, case):
    text, match = TOML_CASES[case]
    _write(here, {"d.toml": text})
    assert_refused(
        ["sweep", "d.toml", "--out", "s"], here, capsys, match=f"design 'd.toml' .*{match}"
    )


@pytest.mark.parametrize("case", ["arrays", "inline-tables", "dotted-key"])
def test_scenario_toml_past_the_bounds_is_refused(here, capsys, case):
    text, match = TOML_CASES[case]
    _write(here, {"c.toml": text})
    assert_refused(
        ["route", "--scenario", "c.toml"], here, capsys, match=f"scenario file .*{match}"
    )


def test_deep_sweep_manifests_are_refused(here, capsys):
    """The manifest of an existing --out folder, and of the folders oopgis analyze reads."""
    _write(here, {"d.toml": GOOD_DESIGN, "s/manifest.json": _arrays(DEEP)})
    assert_refused(["sweep", "d.toml", "--out", "s"], here, capsys, match="sweep manifest .*deep")
    (here / "s" / "trials").mkdir()
    assert_refused(["analyze", "s", "--out", "rep"], here, capsys, match="manifest .*deep")
    _write(here, {"c/manifest.json": _objects(DEEP), "c/cells.parquet": b"PAR1"})
    assert_refused(["analyze", "c", "--out", "rep"], here, capsys, match="manifest .*deep")
    _write(here, {"res/one/manifest.json": _objects(DEEP), "res/one/cells.parquet": b"PAR1"})
    assert_refused(["analyze", "res", "--markdown", "r.md"], here, capsys, match="manifest .*deep")


def test_a_manifest_that_is_not_an_object_is_refused(here, capsys):
    _write(here, {"d.toml": GOOD_DESIGN, "s/manifest.json": "[1, 2]"})
    assert_refused(["sweep", "d.toml", "--out", "s"], here, capsys, match="a JSON list")


def test_legitimate_files_at_the_bounds_are_read(tmp_path):
    path = tmp_path / "ok.json"
    path.write_text(_arrays(MAX_NESTING))
    value = read_json(path, what="file")
    for _ in range(MAX_NESTING - 1):
        (value,) = value
    assert value == []
    toml = tmp_path / "ok.toml"
    # brackets, dots and quotes inside strings and comments do not count
    toml.write_text(
        'a = "' + "[" * 500 + '"\n'
        "b = '" + "{" * 500 + "'\n"
        'c = """\n' + "[" * 500 + '\n"""\n'
        "# " + "[" * 500 + "\n"
        '"x.y.z" = 1\n'
        "floats = [\n  [" + ", ".join(["1.5"] * 300) + "],\n]\n",
        encoding="utf-8",
    )
    data = read_toml(toml, what="file")
    assert data["a"] == "[" * 500 and data["x.y.z"] == 1 and len(data["floats"][0]) == 300
    bom = tmp_path / "bom.json"
    bom.write_bytes(b'\xef\xbb\xbf{"a": 1}')
    assert read_json(bom, what="file") == {"a": 1}


def test_deep_json_cannot_crash_the_interpreter(tmp_path):
    """With a raised recursion limit ``json.loads`` recurses in C until the stack overflows.

    The reader refuses the file before parsing: a clean error, not a segmentation fault.
    """
    path = tmp_path / "deep.json"
    path.write_text(_arrays(1_000_000))
    code = textwrap.dedent(
        f"""
        import sys
        sys.setrecursionlimit(10**7)
        from oopgis._files import read_json
        from oopgis.errors import InputFileError
        try:
            read_json({str(path)!r}, what="file")
        except InputFileError as exc:
            print("refused:", exc)
        """
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "refused:" in out.stdout and "1000000 levels deep" in out.stdout


_kinds = st.lists(st.sampled_from(["[", "{"]), max_size=3 * MAX_NESTING)


def _json_nest(kinds: list[str]) -> str:
    head = "".join('{"k":' if k == "{" else "[" for k in kinds)
    tail = "".join("}" if k == "{" else "]" for k in reversed(kinds))
    return head + "1" + tail


def _toml_nest(kinds: list[str]) -> str:
    head = "".join("{k = " if k == "{" else "[" for k in kinds)
    tail = "".join("}" if k == "{" else "]" for k in reversed(kinds))
    return "v = " + head + "1" + tail + "\n"


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kinds=_kinds, cut=st.integers(0, 10**6))
def test_nested_json_is_read_or_refused_in_one_error(tmp_path_factory, kinds, cut):
    text = _json_nest(kinds)
    for t in (text, text[: cut % (len(text) + 1)]):  # the whole nest, and a truncated one
        path = tmp_path_factory.mktemp("j") / "x.json"
        path.write_text(t)
        try:
            read_json(path, what="file")
        except InputFileError as exc:
            assert "\n" not in str(exc) and "x.json" in str(exc)
            if t == text:
                assert len(kinds) > MAX_NESTING and "deep" in str(exc)
        else:
            assert t == text and len(kinds) <= MAX_NESTING


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kinds=_kinds, dots=st.integers(0, 2 * MAX_NESTING), cut=st.integers(0, 10**6))
def test_nested_toml_is_read_or_refused_in_one_error(tmp_path_factory, kinds, dots, cut):
    text = _toml_nest(kinds) + "a" + ".a" * dots + " = 1\n"
    for t in (text, text[: cut % (len(text) + 1)]):
        path = tmp_path_factory.mktemp("t") / "x.toml"
        path.write_text(t)
        try:
            read_toml(path, what="file")
        except InputFileError as exc:
            assert "\n" not in str(exc) and "x.toml" in str(exc)
            if t == text:
                assert len(kinds) > MAX_NESTING or dots + 1 > MAX_NESTING


@settings(max_examples=100, deadline=None)
@given(text=st.text(alphabet="[]{}\"'#.=,:\n a1\\", max_size=400))
def test_any_text_parses_or_is_one_error(text):
    for read in (lambda t: parse_json(t, what="text"),):
        try:
            read(text)
        except InputFileError as exc:
            assert "\n" not in str(exc)


# -- 2. oopgis fit --------------------------------------------------------------------------------
def _points(path: Path, xy, crs="EPSG:32616", **fields) -> None:
    gdf = gpd.GeoDataFrame(fields, geometry=shapely.points(np.asarray(xy, dtype=float)), crs=crs)
    gdf.to_file(path, layer="obstacles")


@pytest.fixture
def fit_inputs(here):
    rng = np.random.default_rng(1)
    xy = rng.uniform(5, 95, (40, 2))
    _points(here / "p.gpkg", xy)
    _points(here / "dup.gpkg", np.vstack([xy, xy[:5]]))
    _points(here / "twice.gpkg", np.vstack([xy, xy]))  # every point: a singular fit once
    win = gpd.GeoDataFrame(geometry=[shapely.box(0, 0, 100, 100)], crs="EPSG:32616")
    win.to_file(here / "w.gpkg")
    return here


@pytest.mark.parametrize("name", ["dup.gpkg", "twice.gpkg"])
@pytest.mark.parametrize("window", [["--window", "w.gpkg"], ["--hull"]])
def test_fit_on_duplicated_points_is_refused(fit_inputs, capsys, name, window):
    n = {"dup.gpkg": 5, "twice.gpkg": 40}[name]
    assert_refused(["fit", name, *window, "--nsim", "19", "--out", "o.gpkg"], fit_inputs, capsys,
                   match=f"'{name}' holds {n} duplicated point.*remove the duplicates")  # fmt: skip


def test_the_library_refuses_duplicates_and_a_singular_variance_is_nan():
    from oopgis.processes import fit as pfit
    from oopgis.processes.fit import strauss as pstrauss
    from oopgis.window import Window

    win = Window(shapely.box(0, 0, 100, 100))
    xy = np.random.default_rng(3).uniform(5, 95, (30, 2))
    with pytest.raises(ValueError, match="30 of the 60 points repeat"):
        pfit.fit_strauss(np.vstack([xy, xy]), win)
    assert np.isnan(pstrauss._inverse_or_nan(np.ones((2, 2)))).all()


@pytest.mark.parametrize(
    ("grid", "match"),
    [
        ("1,50,100000000", "asks for 100,000,000 radii; at most 1,000"),
        ("1,50,1001", "at most 1,000"),
        ("1,inf,10", "finite"),
    ],
)
def test_fit_grids_are_bounded_before_allocation(fit_inputs, capsys, grid, match):
    assert_refused(["fit", "p.gpkg", "--window", "w.gpkg", "--r-grid", grid], fit_inputs, capsys,
                   match=match)  # fmt: skip


@pytest.mark.parametrize("estimated", [["--hull"], ["--buffer", "5"], ["--hull", "--buffer", "5"]])
def test_fit_refuses_a_window_and_an_estimated_one(fit_inputs, capsys, estimated):
    assert_refused(["fit", "p.gpkg", "--window", "w.gpkg", *estimated], fit_inputs, capsys,
                   match="--window FILE or --hull / --buffer D, not both")  # fmt: skip


def _antimeridian(path: Path, *, east: int) -> float:
    """Write 40 points at 10° N across 180° (``east`` of them at 179.9..180); return the true
    area of their hull (in UTM zone 60N)."""
    rng = np.random.default_rng(5)
    lon = np.concatenate([rng.uniform(179.9, 180.0, east), rng.uniform(-180.0, -179.9, 40 - east)])
    lat = rng.uniform(10.0, 10.1, 40)
    pts = gpd.GeoSeries(shapely.points(np.column_stack([lon, lat])), crs="EPSG:4326")
    gpd.GeoDataFrame(geometry=pts).to_file(path, layer="obstacles")
    return float(pts.to_crs("EPSG:32660").union_all().convex_hull.area)


@pytest.mark.filterwarnings("ignore:the window is the points' convex hull")
def test_fit_projects_points_across_the_antimeridian_to_their_zone(here, capsys):
    """The circular mean longitude picks the zone at 180°; the mean of the numbers (90° here)
    gave a zone 90° away and a hull 26 times too large."""
    true_area = _antimeridian(here / "a.gpkg", east=30)
    capsys.readouterr()
    from oopgis.cli import main

    code = main(["fit", "a.gpkg", "--hull", "--nsim", "19", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    s = json.loads(out)
    assert "UTM zone 60N" in s["input"]["projected"] or "UTM zone 1N" in s["input"]["projected"]
    assert s["window_area"] == pytest.approx(true_area, rel=1e-3)


def test_fit_refuses_points_too_wide_for_one_utm_zone(here, capsys):
    lon = np.linspace(-20.0, 20.0, 30)
    lat = np.random.default_rng(2).uniform(0.0, 1.0, 30)
    _points(here / "wide.gpkg", np.column_stack([lon, lat]), crs="EPSG:4326")
    assert_refused(["fit", "wide.gpkg", "--hull"], here, capsys,
                   match="span 40.0° of longitude.*distort")  # fmt: skip


@pytest.mark.parametrize(
    "extra",
    [
        ["--r-grid", "1000,2000,5"],  # fails inside the fit: no point past the border
        ["--scenario", "nothere.toml"],  # fails on the scenario (now read before the fit)
        ["--calibrate"],  # the layer has no marks (now checked before the fit)
    ],
)
def test_a_failing_fit_prints_its_error_alone(fit_inputs, capsys, extra):
    """No hull warning (nor any note) ahead of the one error line."""
    assert_refused(["fit", "p.gpkg", "--hull", "--nsim", "19", *extra], fit_inputs, capsys)


# -- 3. memory limits of the process --------------------------------------------------------------
def test_route_under_an_address_space_limit_is_one_line(tmp_path):
    """``ulimit -v``: refused with the limit named, before a MemoryError can happen."""
    soft = 3 * 2**30

    def limit():
        _, hard = resource.getrlimit(resource.RLIMIT_AS)
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))

    env = {k: v for k, v in os.environ.items() if k != _memory.ENV_VAR}
    before = snapshot(tmp_path)
    out = subprocess.run(
        [sys.executable, "-m", "oopgis", "route", "--size", "3000", "--out", "r.gpkg"],
        cwd=tmp_path, env=env, preexec_fn=limit, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    lines = out.stderr.splitlines()
    assert out.returncode == 2, out.stderr
    assert len(lines) == 1 and lines[0].startswith("oopgis: error:"), out.stderr
    assert "RLIMIT_AS" in lines[0] and "3000 x 3000 lattice" in lines[0]
    assert snapshot(tmp_path) == before


def _fake_cgroups(tmp_path: Path, monkeypatch, files: dict[str, str], own: str) -> None:
    root, proc = tmp_path / "cgroup", tmp_path / "proc"
    for name, text in files.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(text)
    root.mkdir(exist_ok=True)
    proc.mkdir()
    (proc / "cgroup").write_text(own)
    (proc / "status").write_text("VmSize:\t  1000 kB\nVmData:\t  500 kB\n")
    monkeypatch.setattr(_memory, "CGROUP_ROOT", root)
    monkeypatch.setattr(_memory, "PROC_SELF", proc)


def test_cgroup_v2_limits_of_the_group_and_its_parents(tmp_path, monkeypatch):
    _fake_cgroups(
        tmp_path,
        monkeypatch,
        {
            "memory.max": "max\n",  # the root: no limit
            "user.slice/memory.max": f"{4 * 2**30}\n",
            "user.slice/memory.current": f"{2**30}\n",
            "user.slice/job/memory.max": "max\n",
            "user.slice/job/memory.current": f"{2**29}\n",
        },
        "0::/user.slice/job\n",
    )
    rooms = _memory._cgroup_rooms(_memory.CGROUP_ROOT)
    assert [r.bytes for r in rooms] == [3 * 2**30]
    assert "memory.max = 4.0 GiB" in rooms[0].limit and "user.slice" in rooms[0].limit


def test_cgroup_v1_limit_and_the_unlimited_value(tmp_path, monkeypatch):
    _fake_cgroups(
        tmp_path,
        monkeypatch,
        {
            "memory/memory.limit_in_bytes": "9223372036854771712\n",  # v1's "no limit"
            "memory/memory.usage_in_bytes": f"{2**30}\n",
        },
        "4:memory:/\n0::/\n",
    )
    assert _memory._cgroup_rooms(_memory.CGROUP_ROOT) == []
    (_memory.CGROUP_ROOT / "memory" / "memory.limit_in_bytes").write_text(f"{2 * 2**30}\n")
    (room,) = _memory._cgroup_rooms(_memory.CGROUP_ROOT)
    assert room.bytes == 2**30 and "v1 memory = 2.0 GiB" in room.limit


def test_a_container_sees_its_own_group_at_the_root(tmp_path, monkeypatch):
    """``/proc/self/cgroup`` names a host path that is not mounted: the root's files count."""
    _fake_cgroups(
        tmp_path,
        monkeypatch,
        {"memory.max": f"{2**30}\n", "memory.current": f"{2**28}\n"},
        "0::/host/path/not/here\n",
    )
    (room,) = _memory._cgroup_rooms(_memory.CGROUP_ROOT)
    assert room.bytes == 3 * 2**28


def test_the_tightest_limit_binds_and_is_named(tmp_path, monkeypatch):
    _fake_cgroups(tmp_path, monkeypatch,
                  {"memory.max": f"{2**30}\n", "memory.current": "0\n"}, "0::/\n")  # fmt: skip
    monkeypatch.delenv(_memory.ENV_VAR, raising=False)
    with pytest.raises(MemoryLimitError, match=r"only 1\.0 GiB is left under the control group"):
        _memory.check_memory("a request", 2 * 2**30)
    # a configured limit below the group's binds first, with its own message
    with pytest.raises(MemoryLimitError, match="over the limit of 512.0 MiB"):
        _memory.check_memory("a request", 2**29 + 1, limit=2**29)
    _memory.check_memory("a request", 2**29)  # under both


def test_meminfo_counts_available_memory_and_swap(tmp_path, monkeypatch):
    info = tmp_path / "meminfo"
    info.write_text("MemTotal: 100 kB\nMemAvailable:  1024 kB\nSwapFree:  1024 kB\n")
    monkeypatch.setattr(_memory, "MEMINFO", info)
    monkeypatch.setattr(_memory, "CGROUP_ROOT", tmp_path / "none")
    rooms = _memory.memory_rooms()
    assert any(r.bytes == 2 * 2**20 and "MemAvailable" in r.limit for r in rooms)


def test_route_under_a_cgroup_limit_is_refused(here, capsys, monkeypatch):
    _fake_cgroups(here, monkeypatch,
                  {"memory.max": f"{2 * 2**30}\n", "memory.current": f"{2**29}\n"},
                  "0::/\n")  # fmt: skip
    assert_refused(["route", "--size", "3000", "--max-memory", "64G"], here, capsys,
                   match="3000 x 3000 lattice .* control group's memory limit")  # fmt: skip


def test_a_memory_error_past_the_guards_is_one_line(here, capsys, monkeypatch):
    import oopgis.cli.route as route

    def exhausted(args):
        raise MemoryError("Unable to allocate 8.00 GiB for an array")

    monkeypatch.setattr(route, "run", exhausted)
    assert_refused(
        ["route", "--size", "21"], here, capsys, match="out of memory .*Unable to allocate.*--size"
    )
