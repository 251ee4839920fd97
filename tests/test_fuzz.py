"""Fuzzing the readers users feed by hand: the TOML design loader and the obstacles reader.

Whatever the input, each either returns a valid object or raises an ``OopgisError`` (which the
CLI turns into one line); any other exception is a traceback a user would see.
"""

from __future__ import annotations

from pathlib import Path

import geopandas as gpd
import numpy as np
import pytest
import shapely
from helpers import DATA
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import oopgis as og
from oopgis import io
from oopgis.errors import OopgisError
from oopgis.experiment import load_design
from oopgis.experiment.design import Design
from oopgis.experiment.sweep import check_design

_SETTINGS = settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

_DESIGN_TEXT = (DATA / "designs" / "strauss-false.toml").read_bytes()

# values a hand-written TOML can hold, hostile ones included
_scalars = st.one_of(
    st.integers(-(2**63), 2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(),
    st.text(max_size=12),
    st.sampled_from(["strauss", "matern", "uniform", "false", "true", "mixed", "lattice"]),
)
_values = st.one_of(
    _scalars,
    st.lists(_scalars, max_size=4),
    st.dictionaries(st.text(max_size=8), _scalars, max_size=3),
)
_keys = st.sampled_from(
    [
        "pattern",
        "composition",
        "replications",
        "seed",
        "policy",
        "mode",
        "chunk_size",
        "name",
        "description",
        "bogus",
    ]
)
_grid_keys = st.sampled_from(
    ["n", "n_true", "n_false", "true_share", "d", "gamma", "kappa", "r0", "mu", "radius", "zz"]
)
_obstacle_keys = st.sampled_from(["radius", "cost", "radii", "costs", "true_beta", "false_beta"])
_network_keys = st.sampled_from(
    ["kind", "size", "spacing", "source", "target", "window", "penalty_factor"]
)


@st.composite
def _designs(draw):
    """A design dict: a valid base with some sections replaced by hostile values."""
    base = {
        "pattern": draw(st.sampled_from(["strauss", "matern", "uniform", "thomas", "poisson"])),
        "composition": draw(st.sampled_from(["false", "true", "mixed"])),
        "replications": draw(st.integers(-2, 5)),
        "seed": draw(st.integers(-5, 2**64)),
        "grid": {"n_false": [draw(st.integers(-1, 30))], "d": [draw(st.floats(-1, 20))]},
        "parameters": {"gamma": draw(st.floats(allow_nan=True))},
        "obstacles": {},
        "network": {"kind": "lattice", "size": draw(st.integers(-1, 40))},
    }
    for _ in range(draw(st.integers(0, 4))):
        base[draw(_keys)] = draw(_values)
    for section, keys in (
        ("grid", _grid_keys),
        ("parameters", _grid_keys),
        ("obstacles", _obstacle_keys),
        ("network", _network_keys),
    ):
        for _ in range(draw(st.integers(0, 2))):
            base[section][draw(keys)] = draw(_values)
    if draw(st.booleans()):
        base[draw(st.sampled_from(["grid", "obstacles", "network"]))] = draw(_values)
    return base


@_SETTINGS
@given(data=_designs())
def test_design_dicts_validate_or_refuse(data):
    """``Design.from_dict`` and the whole-design check raise only ``OopgisError``."""
    try:
        design = Design.from_dict(data)
    except OopgisError:
        return
    assert design.n_trials >= 0
    if design.n_trials > 0:
        try:
            check_design(design)
        except OopgisError:
            pass


@_SETTINGS
@given(
    edits=st.lists(
        st.tuples(st.integers(0, len(_DESIGN_TEXT) - 1), st.binary(min_size=0, max_size=3)),
        min_size=1,
        max_size=4,
    )
)
def test_mutated_design_files_load_or_refuse(tmp_path_factory, edits):
    """A shipped design with bytes overwritten, cut or inserted: a design or one error."""
    text = bytearray(_DESIGN_TEXT)
    for pos, chunk in edits:
        pos = min(pos, len(text))
        text[pos : pos + len(chunk) % 2] = chunk
    path = tmp_path_factory.mktemp("design") / "mutated.toml"
    path.write_bytes(bytes(text))
    try:
        design = load_design(path)
    except OopgisError:
        return
    assert design.n_cells >= 1


def test_design_in_another_encoding_is_one_error(tmp_path):
    """A Latin-1 file (not UTF-8) is refused as a design error, not a decode traceback."""
    path = tmp_path / "latin1.toml"
    path.write_bytes(_DESIGN_TEXT.replace(b"paper", b"pap\xe9r"))
    with pytest.raises(OopgisError, match="UTF-8"):
        load_design(path)


_field_values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-10, 110),
    st.integers(-3, 3),
)


@st.composite
def _obstacle_tables(draw):
    """Obstacle columns with hostile values (NaN, inf, negative, out of range)."""
    n = draw(st.integers(0, 5))
    cols = {}
    for name in ("x", "y", "radius", "p", "cost"):
        cols[name] = [draw(_field_values) for _ in range(n)]
    cols["truth"] = [draw(st.integers(-1, 2)) for _ in range(n)]
    if draw(st.booleans()):
        cols["id"] = [draw(st.integers(-2, 6)) for _ in range(n)]
    drop = draw(st.sampled_from([None, "x", "p", "truth"]))
    if drop is not None and draw(st.integers(0, 4)) == 0:
        del cols[drop]
    return cols


@_SETTINGS
@given(cols=_obstacle_tables())
def test_obstacle_layers_read_or_refuse(tmp_path_factory, cols):
    """Any obstacles layer reads into a finite, valid field or raises one error."""
    n = len(cols["radius"])
    # the reader takes centres from the x/y fields, so the outlines only need to exist
    geom = [shapely.Point(i, 0.0).buffer(1.0) for i in range(n)]
    gdf = gpd.GeoDataFrame(cols, geometry=geom, crs="EPSG:32614")
    path = tmp_path_factory.mktemp("obstacles") / "fuzz.gpkg"
    gdf.to_file(path, layer="obstacles", driver="GPKG")
    before = path.read_bytes()
    try:
        field = io.read_obstacles(path)
    except OopgisError:
        pass
    else:
        assert len(field) == n
        for arr in (field.centers, field.radius, field.p, field.cost):
            assert np.isfinite(np.asarray(arr, dtype=float)).all()
        assert ((field.p >= 0) & (field.p <= 1)).all()
        assert (field.radius > 0).all()
        assert (field.cost >= 0).all()
    assert path.read_bytes() == before


def test_obstacle_reader_never_writes(tmp_path):
    """Reading a real run's obstacles leaves the file byte-identical (read-only input)."""
    field = og.ObstacleField(
        centers=[[10.0, 20.0], [30.0, 40.0]],
        radius=4.5,
        truth=[True, False],
        p=[0.7, 0.2],
        cost=5.0,
    )
    path = Path(tmp_path) / "run.gpkg"
    io.write_obstacles(path, field=field)
    before = path.read_bytes()
    got = io.read_obstacles(path)
    assert np.array_equal(got.centers, field.centers)
    assert path.read_bytes() == before
