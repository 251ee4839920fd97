"""A bad-input corpus: every hostile input is one ``oopgis: error:`` line, exit 2, and no trace.

Each case runs :func:`oopgis.cli.main` in an empty temporary directory holding only the case's
input files (copies); it must exit 2 with exactly one stderr line starting ``oopgis: error:``,
create no file or directory, and leave every input file byte-identical (sha256 before and after).
"""

from __future__ import annotations

import hashlib
import re
import shutil
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import geopandas as gpd
import numpy as np
import pytest
import shapely
from helpers import TINY_DESIGN, data_file

from oopgis.cli import main
from oopgis.errors import OopgisError
from oopgis.experiment import Execution, run_sweep

# -- input files -----------------------------------------------------------------------------------

GOOD_DESIGN = TINY_DESIGN


def _design(**replace: str) -> Callable[[Path], None]:
    """A maker of the good design with lines replaced (``key = value`` by key)."""

    def make(path: Path) -> None:
        text = GOOD_DESIGN
        for key, line in replace.items():
            text = re.sub(rf"(?m)^{key} = .*$", line, text)
        path.write_text(text)

    return make


def _text(content: str | bytes) -> Callable[[Path], None]:
    def make(path: Path) -> None:
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)

    return make


def _polygons(*geoms, crs=None) -> Callable[[Path], None]:
    def make(path: Path) -> None:
        with warnings.catch_warnings():  # a local frame on purpose: no CRS
            warnings.filterwarnings("ignore", "'crs' was not provided", UserWarning)
            gpd.GeoDataFrame(geometry=list(geoms), crs=crs).to_file(path)

    return make


def _copy(relative: str, *, truncate: int | None = None) -> Callable[[Path], None]:
    def make(path: Path) -> None:
        data = data_file(relative).read_bytes()
        path.write_bytes(data if truncate is None else data[:truncate])

    return make


def _mkdir(*names: str) -> Callable[[Path], None]:
    def make(path: Path) -> None:
        path.mkdir()
        for name in names:
            (path / name).write_text("keep me\n")

    return make


def _copy_obstacles(path: Path) -> None:
    """An obstacles GeoPackage written by ``oopgis sample`` (the paper's window)."""
    assert main(["sample", "--out", str(path), "--n", "5"]) == 0


def _scenario(old: str, new: str) -> Callable[[Path], None]:
    """A maker of the shipped Aguascalientes scenario file with one line edited."""

    def make(path: Path) -> None:
        text = data_file("scenarios/aguascalientes.toml").read_text()
        assert old in text
        path.write_text(text.replace(old, new))

    return make


def _obstacle_layer(**values: float) -> Callable[[Path], None]:
    """A maker of a one-disk obstacles layer with the given field values."""

    def make(path: Path) -> None:
        row = {"x": 50.0, "y": 50.0, "radius": 4.5, "truth": 1, "p": 0.5, "cost": 5.0, **values}
        with warnings.catch_warnings():  # the lattice's local frame: no CRS
            warnings.filterwarnings("ignore", "'crs' was not provided", UserWarning)
            gpd.GeoDataFrame(
                {k: [v] for k, v in row.items()}, geometry=[shapely.Point(50, 50).buffer(4.5)]
            ).to_file(path, layer="obstacles", driver="GPKG")

    return make


BOWTIE = shapely.Polygon([(10, 10), (90, 90), (90, 10), (10, 90)])
SQUARE = shapely.box(10, 10, 90, 90)


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory) -> Path:
    """A finished sweep of the good design over two values of d (four chunks of six trials)."""
    base = tmp_path_factory.mktemp("sweep")
    design = base / "tiny.toml"
    # two cells, so the analysis has a predictor, and enough rows for its models
    _design(d="d = [3.0, 5.0]", replications="replications = 12")(design)
    run_sweep(design, base / "s", execution=Execution(backend="serial"), chunk_size=6)
    return base / "s"


def _sweep(damage: str | None = None) -> Callable[[Path], None]:
    """A maker copying the finished sweep, then damaging one chunk (``truncate``/``delete``)."""

    def make(path: Path, *, source: Path) -> None:
        shutil.copytree(source, path)
        parts = sorted((path / "trials").glob("part-*.parquet"))
        if damage == "truncate":
            parts[0].write_bytes(parts[0].read_bytes()[:40])
        elif damage == "delete":
            parts[0].unlink()

    make.needs_sweep = True  # type: ignore[attr-defined]
    return make


def _report_holding_sweep(path: Path, *, source: Path) -> None:
    """An earlier report folder (its marker) that the user moved a sweep into."""
    path.mkdir()
    (path / "report.json").write_text("{}\n")
    shutil.copytree(source, path / "s")


_report_holding_sweep.needs_sweep = True  # type: ignore[attr-defined]


def _bay_scenario(path: Path) -> None:
    """A scenario file reading its own raster and window file beside it (no shipped data)."""
    import geopandas as gpd

    shutil.copy(data_file("rasters/mobile_bay_landmask.tif"), path.parent / "land.tif")
    box = shapely.box(-88.08, 30.19, -87.94, 30.28)
    gpd.GeoDataFrame(geometry=[box], crs="EPSG:4326").to_file(path.parent / "w.gpkg")
    text = data_file("scenarios/mobile_bay_minefield.toml").read_text()
    text = text.replace('raster = "sample:mobile-bay"', 'raster = "land.tif"')
    text = re.sub(r"(?m)^bbox = .*\ncrs = .*\n", 'file = "w.gpkg"\n', text)
    assert 'file = "w.gpkg"' in text
    path.write_text(text)


BAY = {"s.toml": _bay_scenario}


# -- cases -----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Case:
    """A command line, its input files (name -> maker) and a pattern of the error line."""

    id: str
    category: str
    argv: tuple[str, ...]
    files: dict[str, Callable] = field(default_factory=dict)
    match: str = ""


def case(category, id, argv, files=None, match=""):
    return Case(id, category, tuple(argv.split()), dict(files or {}), match)


DESIGN = {"d.toml": _design()}

CASES = [
    # numbers (NaN, inf, negative, huge, malformed)
    case("numbers", "route-source-nan", "route --source nan,nan", match="finite"),
    case("numbers", "route-source-inf", "route --source inf,1", match="finite"),
    case("numbers", "route-target-huge", "route --target 1e308,0"),
    case("numbers", "route-source-off-lattice", "route --source 50.5,100", match="lattice point"),
    case("numbers", "route-source-text", "route --source abc"),
    case("numbers", "route-source-three", "route --source 1,2,3"),
    case("numbers", "route-radius-nan", "route --radius nan"),
    case("numbers", "route-radius-inf", "route --radius inf"),
    case("numbers", "route-radius-negative", "route --radius -1"),
    case("numbers", "route-radius-zero", "route --radius 0"),
    case("numbers", "route-cost-nan", "route --cost nan"),
    case("numbers", "route-cost-negative", "route --cost -1"),
    case("numbers", "route-penalty-nan", "route --penalty-factor nan"),
    case("numbers", "route-penalty-negative", "route --penalty-factor -2"),
    case("numbers", "route-seed-negative", "route --seed -1", match="--seed"),
    case("numbers", "route-reps-zero", "route --reps 0", match="--reps"),
    case("numbers", "route-reps-negative", "route --reps -3", match="--reps"),
    case("numbers", "route-reps-float", "route --reps 1e9"),
    case("numbers", "route-size-negative", "route --size -5"),
    case("numbers", "route-window-nan", "route --window nan,10,90,90"),
    case("numbers", "route-window-inverted", "route --window 90,90,10,10"),
    case("numbers", "route-window-three", "route --window 10,10,90"),
    case("numbers", "route-true-beta-negative", "route --true-beta=-1,2"),
    case("numbers", "route-false-beta-nan", "route --false-beta nan,2"),
    case("numbers", "sample-window-nan", "sample --window nan,0,1,1 --out o.gpkg"),
    case("numbers", "sample-window-zero-area", "sample --window 10,10,10,90 --out o.gpkg"),
    case("numbers", "sample-radius-negative", "sample --radius -4 --out o.gpkg"),
    case("numbers", "sample-radius-inf", "sample --radius inf --out o.gpkg"),
    case("numbers", "sweep-chunk-size-zero", "sweep d.toml --out s --chunk-size 0", DESIGN),
    case("numbers", "sweep-workers-zero", "sweep d.toml --out s --workers 0", DESIGN),
    # option/source mismatches (honoured or refused, never ignored)
    case(
        "options",
        "route-lattice-window-file-with-crs",
        "route --window-file w.gpkg",
        {"w.gpkg": _polygons(SQUARE, crs="EPSG:32616")},
        match="the lattice has no CRS",
    ),
    case(
        "options",
        "route-lattice-window-file-outside",
        "route --window-file w.gpkg",
        {"w.gpkg": _polygons(shapely.box(200, 200, 300, 300))},
        match="extent",
    ),
    case(
        "geometry",
        "route-lattice-window-file-bowtie",
        "route --window-file w.gpkg",
        {"w.gpkg": _polygons(BOWTIE)},
        match="Self-intersection",
    ),
    case(
        "options",
        "route-lattice-window-and-window-file",
        "route --window 10,10,90,90 --window-file w.gpkg",
        {"w.gpkg": _polygons(SQUARE)},
        match="not both",
    ),
    case(
        "options",
        "route-lattice-window-outside",
        "route --window 200,200,300,300",
        match=r"extent \(0, 0, 100, 100\)",
    ),
    case("options", "route-from-off-lattice", "route --from 50.5,100", match="lattice point"),
    case("options", "route-from-and-source", "route --from 1,2 --source 1,2", match="given twice"),
    case("options", "route-to-and-target", "route --target 1,2 --to 1,2", match="given twice"),
    case("options", "route-lattice-max-snap", "route --max-snap 10", match="--max-snap"),
    case("options", "route-lattice-window-factor", "route --window-factor 0.5"),
    case("options", "route-lattice-path-buffer", "route --path-buffer 5"),
    case("options", "route-lattice-keep-clear", "route --keep-clear 5"),
    case("options", "route-lattice-on-network", "route --on-network"),
    case("options", "route-lattice-make-valid-alone", "route --make-valid", match="--window-file"),
    case(
        "options",
        "route-size-on-raster",
        "route --raster r.tif --passable 0 --size 11 --radius 100 --cost 10",
        {"r.tif": _copy("rasters/mobile_bay_landmask.tif")},
        match="lattice option",
    ),
    case("options", "route-table-without-reps", "route --table t.csv", match="--reps"),
    case(
        "options",
        "sweep-scheduler-without-dask",
        "sweep d.toml --out s --backend serial --scheduler tcp://127.0.0.1:9",
        DESIGN,
    ),
    # geometry (invalid, empty, wrong kind)
    case(
        "geometry",
        "sample-window-file-bowtie",
        "sample --window-file w.gpkg --radius 4.5 --cost 5 --out o.gpkg",
        {"w.gpkg": _polygons(BOWTIE)},
        match="Self-intersection",
    ),
    case(
        "geometry",
        "route-raster-window-file-bowtie",
        "route --raster r.tif --passable 0 --window-file w.gpkg --radius 100 --cost 10",
        {"r.tif": _copy("rasters/mobile_bay_landmask.tif"), "w.gpkg": _polygons(BOWTIE)},
    ),
    case(
        "geometry",
        "sample-window-file-points",
        "sample --window-file w.gpkg --out o.gpkg",
        {"w.gpkg": _polygons(shapely.Point(1, 1))},
    ),
    # files (missing, empty, truncated, wrong format)
    case("files", "sample-window-file-missing", "sample --window-file nope.gpkg --out o.gpkg"),
    case(
        "files",
        "sample-window-file-empty",
        "sample --window-file w.gpkg --out o.gpkg",
        {"w.gpkg": _text(b"")},
    ),
    case(
        "files",
        "sample-window-file-garbage",
        "sample --window-file w.geojson --out o.gpkg",
        {"w.geojson": _text("{not json")},
    ),
    case(
        "files",
        "route-raster-missing",
        "route --raster nope.tif --passable 0 --radius 100 --cost 10",
    ),
    case(
        "files",
        "route-raster-empty",
        "route --raster r.tif --passable 0 --radius 100 --cost 10",
        {"r.tif": _text(b"")},
    ),
    case(
        "files",
        "route-raster-truncated",
        "route --raster r.tif --passable 0 --radius 100 --cost 10",
        {"r.tif": _copy("rasters/mobile_bay_landmask.tif", truncate=300)},
    ),
    case(
        "files",
        "route-raster-text",
        "route --raster r.tif --passable 0 --radius 100 --cost 10",
        {"r.tif": _text("this is not a GeoTIFF\n")},
    ),
    case(
        "files",
        "route-osm-file-empty",
        "route --osm-file m.osm.pbf --radius 10 --cost 10",
        {"m.osm.pbf": _text(b"")},
    ),
    case(
        "files",
        "route-osm-file-truncated",
        "route --osm-file m.osm.pbf --radius 10 --cost 10",
        {"m.osm.pbf": _copy("osm/aguascalientes.osm.pbf", truncate=500)},
    ),
    case("files", "sweep-design-missing", "sweep nope.toml --out s"),
    case("files", "sweep-design-empty", "sweep d.toml --out s", {"d.toml": _text("")}),
    case("files", "sweep-design-not-toml", "sweep d.toml --out s", {"d.toml": _text("[[[ x")}),
    case("files", "analyze-missing", "analyze nope --out r"),
    case("files", "analyze-empty-dir", "analyze s --out r", {"s": _mkdir()}),
    case("files", "analyze-not-a-sweep", "analyze s --out r", {"s": _mkdir("notes.txt")}),
    case("files", "analyze-corrupt-chunk", "analyze s --out r", {"s": _sweep("truncate")}),
    case(
        "files",
        "analyze-missing-chunk",
        "analyze s --out r",
        {"s": _sweep("delete")},
        match="incomplete: 6 of 24 trials missing in 1 chunk",
    ),
    case(
        "outputs",
        "route-out-is-obstacles",
        "route --obstacles o.gpkg --out o.gpkg",
        {"o.gpkg": _copy_obstacles},
        match="is the input of --obstacles",
    ),
    # outputs (wrong suffix, missing parent, directory, same path as an input)
    case("outputs", "route-out-suffix", "route --out o.txt"),
    case("outputs", "route-out-missing-parent", "route --out nodir/o.gpkg"),
    case("outputs", "route-out-directory", "route --out o.gpkg", {"o.gpkg": _mkdir()}),
    case("outputs", "route-png-suffix", "route --png o.jpg"),
    case("outputs", "route-table-suffix", "route --reps 2 --table t.txt"),
    case("outputs", "sample-out-suffix", "sample --out o.txt"),
    case("outputs", "sample-out-missing-parent", "sample --out nodir/o.gpkg"),
    case(
        "outputs",
        "sample-out-is-window-file",
        "sample --window-file w.gpkg --radius 4.5 --cost 5 --out w.gpkg",
        {"w.gpkg": _polygons(SQUARE)},
        match="is the input of --window-file",
    ),
    case("outputs", "sweep-out-is-design", "sweep d.toml --out d.toml", DESIGN),
    case(
        "outputs",
        "sweep-out-non-empty-dir",
        "sweep d.toml --out s",
        {**DESIGN, "s": _mkdir("notes.txt")},
    ),
    case("outputs", "sweep-out-missing-parent", "sweep d.toml --out nodir/s", DESIGN),
    case(
        "outputs",
        "sweep-rerun-different-design",
        "sweep d.toml --out s",
        {"d.toml": _design(), "s": _sweep()},
        match="different design|started",
    ),
    # designs (every section, the network part validated before anything is written)
    case(
        "designs",
        "design-window-outside",
        "sweep d.toml --out s",
        {"d.toml": _design(window="window = [200.0, 200.0, 300.0, 300.0]")},
        match="extent",
    ),
    case(
        "designs",
        "design-source-off-lattice",
        "sweep d.toml --out s",
        {"d.toml": _design(source="source = [10.5, 20.0]")},
        match="lattice point",
    ),
    case(
        "designs",
        "design-size-zero",
        "sweep d.toml --out s",
        {"d.toml": _design(size="size = 0")},
    ),
    case(
        "designs",
        "design-unknown-pattern",
        "sweep d.toml --out s",
        {"d.toml": _design(pattern='pattern = "nope"')},
    ),
    case(
        "designs",
        "design-replications-zero",
        "sweep d.toml --out s",
        {"d.toml": _design(replications="replications = 0")},
    ),
    case(
        "designs",
        "design-seed-negative",
        "sweep d.toml --out s",
        {"d.toml": _design(seed="seed = -1")},
    ),
    case(
        "designs",
        "design-grid-negative-n",
        "sweep d.toml --out s",
        {"d.toml": _design(n_false="n_false = [-4]")},
    ),
    case(
        "designs",
        "design-window-on-dry-run",
        "sweep d.toml --dry-run",
        {"d.toml": _design(window="window = [200.0, 200.0, 300.0, 300.0]")},
        match="extent",
    ),
    # designs: every section, non-finite values included (TOML has nan and inf)
    case(
        "designs",
        "design-grid-nan",
        "sweep d.toml --out s",
        {"d.toml": _design(d="d = [nan]")},
        match="finite",
    ),
    case(
        "designs",
        "design-grid-inf",
        "sweep d.toml --out s",
        {"d.toml": _design(d="d = [inf]")},
        match="finite",
    ),
    case(
        "designs",
        "design-source-nan",
        "sweep d.toml --out s",
        {"d.toml": _design(source="source = [nan, 20.0]")},
        match="finite",
    ),
    case(
        "designs",
        "design-window-inf",
        "sweep d.toml --out s",
        {"d.toml": _design(window="window = [2.0, 2.0, inf, 18.0]")},
        match="finite",
    ),
    case(
        "designs",
        "design-latin1",
        "sweep d.toml --out s",
        {"d.toml": _text(GOOD_DESIGN.replace('"tiny"', '"t\xe9ny"').encode("latin-1"))},
        match="UTF-8",
    ),
    case(
        "designs",
        "design-beta-scalar",
        "sweep d.toml --out s",
        {"d.toml": _text(GOOD_DESIGN + "[obstacles]\ntrue_beta = 3\n")},
        match="true_beta",
    ),
    case(
        "designs",
        "design-lattice-too-big",
        "sweep d.toml --out s --max-memory 1G",
        {"d.toml": _design(size="size = 5000")},
        match="needs about .* over the limit of 1.0 GiB",
    ),
    # scenario files: every value finite and typed
    case(
        "files",
        "scenario-radius-nan",
        "route --scenario s.toml",
        {"s.toml": _scenario("radius = 30.0", "radius = nan")},
        match="radius must be finite",
    ),
    case(
        "files",
        "scenario-seed-negative",
        "route --scenario s.toml",
        {"s.toml": _scenario("seed = 20250604", "seed = -1")},
        match="seed must be an integer >= 0",
    ),
    case(
        "files",
        "scenario-endpoint-nan",
        "route --scenario s.toml",
        {"s.toml": _scenario("from = [-102.2790, 21.8740]", "from = [nan, 21.874]")},
        match="finite",
    ),
    case(
        "files",
        "scenario-kappa-inf",
        "route --scenario s.toml",
        {"s.toml": _scenario("kappa = 3.0", "kappa = inf")},
        match="kappa must be finite",
    ),
    case("options", "route-lattice-cache", "route --cache c", match="--cache"),
    case(
        "outputs",
        "route-cache-is-a-file",
        "route --osm-file a.osm.bz2 --radius 20 --cost 50 --cache f/c",
        {"a.osm.bz2": _copy("osm/aguascalientes.osm.bz2"), "f": _text("a file")},
        match="network cache folder",
    ),
    case(
        "outputs",
        "sweep-cells-is-a-file",
        "sweep d.toml --out s --cells f",
        {**DESIGN, "f": _text("a file")},
        match="--cells",
    ),
    case(
        "outputs",
        "optimize-storage-missing-folder",
        "optimize --pattern strauss --search d=0:15 gamma=0:1 --storage no/s.db --trials 4",
        match="does not exist",
    ),
    case("outputs", "compare-html-suffix", "compare --html x.txt", match="must end in"),
    case("files", "fit-missing-file", "fit nofile.gpkg --hull", match="does not exist"),
    # memory: estimated before building, refused with the estimate and the limit
    case(
        "memory",
        "route-size-over-limit",
        "route --size 3000 --max-memory 4G",
        match="3000 x 3000 lattice needs about 8.7 GiB .* limit of 4.0 GiB",
    ),
    case(
        "memory",
        "route-size-absurd",
        "route --size 100000",
        match="needs about .* GiB",
    ),
    case("memory", "route-reps-huge", "route --reps 1000000000", match="at most|between 1 and"),
    case("memory", "route-max-memory-text", "route --max-memory lots", match="--max-memory"),
    case("memory", "route-max-memory-zero", "route --max-memory 0", match="--max-memory"),
    case(
        "memory",
        "sweep-max-memory-negative",
        "sweep d.toml --out s --max-memory -5G",
        DESIGN,
        match="--max-memory",
    ),
    # obstacle files with non-finite or out-of-range fields
    case(
        "files",
        "obstacles-nan-centre",
        "route --obstacles o.gpkg",
        {"o.gpkg": _obstacle_layer(x=float("nan"))},
        match="empty \\(NULL\\)|finite",  # GeoPackage stores NaN as NULL
    ),
    case(
        "files",
        "obstacles-inf-radius",
        "route --obstacles o.gpkg",
        {"o.gpkg": _obstacle_layer(radius=float("inf"))},
        match="radius",
    ),
    case(
        "files",
        "obstacles-mark-above-one",
        "route --obstacles o.gpkg",
        {"o.gpkg": _obstacle_layer(p=1.5)},
        match="marks p",
    ),
    case(
        "files",
        "obstacles-negative-cost",
        "route --obstacles o.gpkg",
        {"o.gpkg": _obstacle_layer(cost=-1.0)},
        match="cost",
    ),
    # schedulers
    case(
        "schedulers",
        "scheduler-not-a-url",
        "sweep d.toml --out s --backend dask --scheduler notaurl",
        DESIGN,
        match="tcp://host:port",
    ),
    case(
        "schedulers",
        "scheduler-bad-port",
        "sweep d.toml --out s --backend dask --scheduler tcp://localhost:99999",
        DESIGN,
        match="tcp://host:port",
    ),
    case(
        "schedulers",
        "scheduler-unreachable",
        "sweep d.toml --out s --backend dask --scheduler tcp://127.0.0.1:9",
        DESIGN,
        match="cannot connect",
    ),
    # calibrated sensors (oopgis fit --calibrate --sensor-out): malformed files, mixed options
    case("files", "route-sensor-missing", "route --sensor s.json", match="s.json' does not exist"),
    case(
        "files",
        "route-sensor-not-json",
        "route --sensor s.json",
        {"s.json": _text("true_beta = 6,2\n")},
        match="s.json' is not JSON",
    ),
    case(
        "files",
        "route-sensor-no-false-beta",
        "route --sensor s.json",
        {"s.json": _text('{"true_beta": [6, 2]}')},
        match="s.json' has no 'false_beta'",
    ),
    case(
        "files",
        "route-sensor-negative",
        "route --sensor s.json",
        {"s.json": _text('{"true_beta": [6, -2], "false_beta": [2, 6]}')},
        match="true_beta must be two finite numbers > 0",
    ),
    case(
        "files",
        "compare-sensor-list",
        "compare --sensor s.json --pattern uniform --pattern none",
        {"s.json": _text("[6, 2, 2, 6]")},
        match="s.json' must hold a JSON object",
    ),
    case(
        "files",
        "compare-sensor-nan",
        "compare --sensor s.json --pattern uniform --pattern none",
        {"s.json": _text('{"true_beta": [NaN, 2], "false_beta": [2, 6]}')},
        match="true_beta must be two finite numbers",
    ),
    case(
        "files",
        "route-sensor-with-true-beta",
        "route --sensor s.json --true-beta 6,2",
        {"s.json": _text('{"true_beta": [6, 2], "false_beta": [2, 6]}')},
        match="do not combine it with --true-beta",
    ),
    case(
        "files",
        "compare-sensor-with-false-beta",
        "compare --sensor s.json --false-beta 2,6 --pattern uniform --pattern none",
        {"s.json": _text('{"true_beta": [6, 2], "false_beta": [2, 6]}')},
        match="do not combine it with --true-beta",
    ),
    case(
        "files",
        "fit-sensor-out-without-calibrate",
        "fit o.gpkg --hull --sensor-out s.json",
        {"o.gpkg": _copy_obstacles},
        match="give --calibrate too",
    ),
]

# options that do not apply, names that would climb out, outputs onto inputs
SECURITY_CASES = [
    case(
        "names",
        "sweep-name-climbs",
        "sweep d.toml --out s",
        {"d.toml": _design(name='name = "../../x"')},
        match="file-name component",
    ),
    case(
        "names",
        "sweep-name-absolute",
        "sweep d.toml --out s",
        {"d.toml": _design(name='name = "/tmp/x"')},
        match="file-name component",
    ),
    case(
        "names",
        "sweep-name-empty",
        "sweep d.toml --out s",
        {"d.toml": _design(name='name = ""')},
        match="file-name component",
    ),
    case(
        "names",
        "sweep-name-dot",
        "sweep d.toml --out s",
        {"d.toml": _design(name='name = "."')},
        match="file-name component",
    ),
    case(
        "names",
        "sweep-name-hidden",
        "sweep d.toml --out s",
        {"d.toml": _design(name='name = ".x"')},
        match="file-name component",
    ),
    case(
        "names",
        "sweep-grid-scalar",
        "sweep d.toml --out s",
        {"d.toml": _design(d="d = 3.0")},
        match="must be a list of values",
    ),
    case(
        "outputs", "sweep-out-holds-design", "sweep d.toml --out .", DESIGN, match="holds the input"
    ),
    case(
        "outputs",
        "sweep-cells-under-a-file",
        "sweep d.toml --out s --cells f.txt/c",
        {**DESIGN, "f.txt": _text("x")},
        match="not a folder",
    ),
    case(
        "outputs",
        "sweep-cells-onto-the-sweep",
        "sweep d.toml --out r/tiny --cells r",
        {**DESIGN, "r": _mkdir()},
        match="--cells",
    ),
    case(
        "outputs",
        "analyze-out-holds-the-sweep",
        "analyze rep/s --out rep",
        {"rep": _report_holding_sweep},
        match="holds the input",
    ),
    case(
        "outputs",
        "analyze-out-inside-the-sweep",
        "analyze sw --out sw/report",
        {"sw": _sweep()},
        match="lies inside the input",
    ),
    case(
        "outputs",
        "route-scenario-out-onto-its-window",
        "route --scenario s.toml --out w.gpkg",
        BAY,
        match=r"\[window\] file of s.toml",
    ),
    case(
        "outputs",
        "compare-scenario-out-onto-its-window",
        "compare --scenario s.toml --out w.gpkg",
        BAY,
        match=r"\[window\] file of s.toml",
    ),
    case(
        "outputs",
        "compare-table-is-runs",
        "compare --pattern uniform --pattern none --table t.csv --runs ./t.csv",
        match="same file",
    ),
    case(
        "numbers",
        "compare-reps-unbounded",
        "compare --pattern uniform --pattern none --reps 1000000000",
        match="at most 100,000",
    ),
    Case(
        "options",
        "compare-spec-repeats-a-key",
        ("compare", "--pattern", "uniform n=4 n=5", "--pattern", "none"),
        match="n is given twice",
    ),
    case(
        "options",
        "route-lattice-directed",
        "route --directed",
        match="--directed is an option of street networks",
    ),
    case(
        "options",
        "route-lattice-no-directed",
        "route --no-directed",
        match="--directed is an option of street networks",
    ),
    case("options", "route-lattice-weight", "route --weight travel_time", match="--weight"),
    case(
        "options",
        "route-lattice-snap-tolerance",
        "route --snap-tolerance 2",
        match="--snap-tolerance is an option of --lines",
    ),
    case(
        "options",
        "optimize-lattice-directed",
        "optimize --pattern strauss --search d=1:10 --trials 2 --directed",
        match="--directed",
    ),
    case(
        "options",
        "optimize-lattice-weight",
        "optimize --pattern strauss --search d=1:10 --trials 2 --weight travel_time",
        match="--weight",
    ),
    case(
        "options",
        "route-osm-file-oneway-field",
        "route --osm-file a.osm.bz2 --radius 20 --cost 50 --oneway-field oneway",
        {"a.osm.bz2": _copy("osm/aguascalientes.osm.bz2")},
        match="--oneway-field is an option of --lines",
    ),
    case(
        "options",
        "route-raster-directed",
        "route --raster r.tif --passable 0 --radius 100 --cost 10 --directed",
        {"r.tif": _copy("rasters/mobile_bay_landmask.tif")},
        match="not used by --raster",
    ),
    case(
        "options",
        "route-scenario-network-type",
        "route --scenario s.toml --network-type drive",
        BAY,
        match="--network-type",
    ),
    case(
        "options",
        "route-scenario-window-factor",
        "route --scenario s.toml --window-factor 1.2",
        BAY,
        match=r"--window-factor is an option .*\[window\] factor",
    ),
    case(
        "options",
        "route-scenario-path-buffer",
        "route --scenario s.toml --path-buffer 50",
        BAY,
        match=r"--path-buffer is an option .*\[window\] path_buffer",
    ),
    case(
        "options",
        "route-scenario-keep-clear",
        "route --scenario s.toml --keep-clear 10",
        BAY,
        match=r"--keep-clear is an option .*\[window\] keep_clear",
    ),
    case(
        "options",
        "route-scenario-on-network",
        "route --scenario s.toml --on-network",
        BAY,
        match=r"--on-network is an option .*\[window\] on_network",
    ),
    case(
        "options",
        "route-scenario-window-file",
        "route --scenario s.toml --window-file w.geojson",
        BAY,
        match=r"--window-file is an option .*\[window\] file",
    ),
    case(
        "options",
        "route-option-twice",
        "route --radius 3 --radius 4",
        match="--radius is given twice",
    ),
    case(
        "options", "route-directed-and-not", "route --directed --no-directed", match="contradicts"
    ),
    case(
        "options",
        "sweep-option-twice",
        "sweep d.toml --out s --out t",
        DESIGN,
        match="--out is given twice",
    ),
    case(
        "security",
        "route-lines-vrt-content",
        "route --lines l.gpkg --radius 10 --cost 10",
        {
            "l.gpkg": _text(
                '<OGRVRTDataSource><OGRVRTLayer name="l"><SrcDataSource>/etc/passwd'
                "</SrcDataSource></OGRVRTLayer></OGRVRTDataSource>"
            )
        },  # fmt: skip
        match="line layer file 'l.gpkg' is a GDAL virtual dataset",
    ),
    case(
        "security",
        "fit-points-vrt",
        "fit p.vrt --hull",
        {
            "p.vrt": _text(
                '<OGRVRTDataSource><OGRVRTLayer name="p"><SrcDataSource>/etc/passwd'
                "</SrcDataSource></OGRVRTLayer></OGRVRTDataSource>"
            )
        },  # fmt: skip
        match="obstacles file 'p.vrt' is a GDAL virtual dataset",
    ),
    case(
        "security",
        "route-raster-vrt",
        "route --raster r.vrt --passable 0 --radius 10 --cost 10",
        {"r.vrt": _text('<VRTDataset rasterXSize="1" rasterYSize="1"></VRTDataset>')},
        match="raster file 'r.vrt' is a GDAL virtual dataset",
    ),
    Case(
        "lines",
        "compare-snap-lines-held-before-an-error",
        ("compare", "--scenario", "s.toml", "--pattern", "bogus n=3"),
        BAY,
        match="bogus",
    ),
]
CASES += SECURITY_CASES


def _snapshot(root: Path) -> dict[str, str]:
    """Every path under ``root``: a file's sha256, or ``dir``."""
    out = {}
    for p in sorted(root.rglob("*")):
        rel = str(p.relative_to(root))
        out[rel] = "dir" if p.is_dir() else hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def test_the_corpus_is_large_and_named_uniquely():
    ids = [c.id for c in CASES]
    assert len(ids) == len(set(ids))
    assert len(CASES) >= 80


@pytest.mark.parametrize("c", CASES, ids=[c.id for c in CASES])
def test_bad_input_is_one_line_and_touches_nothing(c, tmp_path, monkeypatch, capsys, request):
    for name, make in c.files.items():
        if getattr(make, "needs_sweep", False):
            # the finished sweep only for the few cases that damage one: built on first use
            make(tmp_path / name, source=request.getfixturevalue("sweep_dir"))
        else:
            make(tmp_path / name)
    monkeypatch.chdir(tmp_path)
    before = _snapshot(tmp_path)
    capsys.readouterr()
    code = main(list(c.argv))
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert code == 2, err
    assert len(lines) == 1, err
    assert lines[0].startswith("oopgis: error:"), err
    assert "Traceback" not in err
    assert re.search(c.match, lines[0]), lines[0]
    assert _snapshot(tmp_path) == before


# -- the Python API --------------------------------------------------------------------------------

NAN, INF = float("nan"), float("inf")


def _api_cases() -> list[tuple[str, Callable[[Path], object], type, str]]:
    """``(id, call(tmp_path), exception, pattern)``: each call must raise that exception."""
    import geopandas as gpd

    import oopgis as og
    from oopgis import io
    from oopgis._memory import parse_size
    from oopgis.errors import (
        CRSError,
        DesignError,
        InputFileError,
        InvalidParameterError,
        MemoryLimitError,
        NetworkError,
        ObstacleError,
        OutputError,
        WindowError,
    )
    from oopgis.experiment import load_design
    from oopgis.experiment.design import Design

    good = {
        "pattern": "strauss",
        "composition": "false",
        "replications": 2,
        "seed": 1,
        "grid": {"n_false": [4], "d": [3.0], "gamma": [0.0]},
    }

    def design(**kw):
        return lambda _: Design.from_dict({**good, **kw})

    def field(**kw):
        base = {"centers": [[1.0, 2.0]], "radius": 1.0, "truth": True, "p": 0.5, "cost": 1.0}
        return lambda _: og.ObstacleField(**{**base, **kw})

    rng = np.random.default_rng(0)
    win = og.Window.rectangle(0, 0, 10, 10)
    return [
        ("lattice-nan-spacing", lambda _: og.lattice(11, spacing=NAN), NetworkError, "spacing"),
        ("lattice-inf-origin", lambda _: og.lattice(11, origin=(INF, 0)), NetworkError, "finite"),
        (
            "lattice-over-memory",
            lambda _: og.lattice(3000, max_memory=2**30),
            MemoryLimitError,
            "3000 x 3000",
        ),
        (
            "scenario-size-over-memory",
            lambda _: og.paper_scenario(size=200_000),
            MemoryLimitError,
            "needs about",
        ),
        (
            "scenario-window-outside",
            lambda _: og.paper_scenario(window=(200, 200, 300, 300)),
            WindowError,
            "extent",
        ),
        (
            "scenario-source-nan",
            lambda _: og.paper_scenario(source=(NAN, 1)),
            OopgisError,
            "finite|lattice",
        ),
        ("strauss-nan-d", lambda _: og.Strauss(10, NAN, 0.5), InvalidParameterError, "finite"),
        (
            "strauss-gamma-above-one",
            lambda _: og.Strauss(10, 2.0, 1.5),
            InvalidParameterError,
            "gamma",
        ),
        (
            "matern-inf-kappa",
            lambda _: og.MaternCluster(kappa=INF, r0=5, mu=2),
            InvalidParameterError,
            "finite",
        ),
        ("poisson-negative", lambda _: og.Poisson(-1.0), InvalidParameterError, "intensity"),
        ("uniform-negative", lambda _: og.Uniform(-3), InvalidParameterError, "n"),
        (
            "sample-no-generator",
            lambda _: og.Uniform(3).sample(win, 42),
            InvalidParameterError,
            "Generator",
        ),
        ("window-nan", lambda _: og.Window.rectangle(0, 0, NAN, 10), WindowError, "bounds"),
        ("window-inf", lambda _: og.Window.rectangle(0, 0, INF, 10), WindowError, "finite|bounds"),
        (
            "window-bowtie",
            lambda _: og.Window.from_geometry(BOWTIE),
            WindowError,
            "Self-intersection",
        ),
        (
            "window-gdf-bowtie",
            lambda _: og.Window.from_gdf(gpd.GeoSeries([BOWTIE])),
            WindowError,
            "Self-intersection",
        ),
        (
            "window-geographic",
            lambda _: og.Window.rectangle(0, 0, 1, 1, crs="EPSG:4326"),
            CRSError,
            "geographic",
        ),
        ("field-nan-centre", field(centers=[[NAN, 1.0]]), ObstacleError, "finite"),
        ("field-inf-radius", field(radius=INF), ObstacleError, "radius"),
        ("field-mark-nan", field(p=NAN), ObstacleError, "marks p"),
        ("field-negative-cost", field(cost=-1.0), ObstacleError, "cost"),
        ("field-truth-two", field(truth=2), ObstacleError, "truth"),
        (
            "sensor-beta-nan",
            lambda _: og.SensorModel(true_beta=(NAN, 2)),
            OopgisError,
            "beta|finite",
        ),
        ("design-grid-nan", design(grid={"n_false": [4], "d": [NAN]}), DesignError, "finite"),
        ("design-beta-scalar", design(obstacles={"true_beta": 3}), DesignError, "true_beta"),
        ("design-network-nan", design(network={"source": [NAN, 1.0]}), DesignError, "finite"),
        ("design-spacing-inf", design(network={"spacing": INF}), DesignError, "finite"),
        ("design-missing-file", lambda t: load_design(t / "nope.toml"), DesignError, "nope"),
        (
            "read-obstacles-missing",
            lambda t: io.read_obstacles(t / "nope.gpkg"),
            InputFileError,
            "nope",
        ),
        (
            "write-gpkg-missing-folder",
            lambda t: io.write_obstacles(t / "no" / "o.gpkg", field=og.ObstacleField.empty()),
            OutputError,
            "does not exist",
        ),
        ("size-text", lambda _: parse_size("lots"), InvalidParameterError, "size"),
        ("size-zero", lambda _: parse_size("0G"), InvalidParameterError, "positive"),
        (
            "sample-no-composition",
            lambda _: og.sample_field(win, None, rng),
            OopgisError,
            "composition",
        ),
    ]


API_CASES = _api_cases()


@pytest.mark.parametrize("cid, call, exc, pattern", API_CASES, ids=[c[0] for c in API_CASES])
def test_python_api_refuses_bad_input(cid, call, exc, pattern, tmp_path):
    before = _snapshot(tmp_path)
    with pytest.raises(exc, match=pattern):
        call(tmp_path)
    assert _snapshot(tmp_path) == before


def test_the_api_corpus_is_named_uniquely():
    ids = [c[0] for c in API_CASES]
    assert len(ids) == len(set(ids)) and len(ids) >= 30
