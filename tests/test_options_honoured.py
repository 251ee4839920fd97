"""Options are honoured or refused: the positive side of the bad-input corpus."""

from __future__ import annotations

import json
import warnings

import geopandas as gpd
import pytest
import shapely

import oopgis as og
from oopgis.analysis import load_study
from oopgis.cli import main
from oopgis.errors import InputFileError, WindowError
from oopgis.experiment import Execution, estimate_sweep, load_design, run_sweep

BOWTIE = shapely.Polygon([(10, 10), (90, 90), (90, 10), (10, 90)])

DESIGN = """
name = "tiny"
pattern = "strauss"
composition = "false"
replications = 4
seed = 11
[grid]
n_false = [4]
d = [3.0, 5.0]
gamma = [0.0]
[network]
kind = "lattice"
size = 21
source = [10.0, 20.0]
target = [10.0, 1.0]
window = WINDOW
"""


def _bowtie_file(path):
    with warnings.catch_warnings():  # a local frame: no CRS on purpose
        warnings.filterwarnings("ignore", "'crs' was not provided", UserWarning)
        gpd.GeoDataFrame(geometry=[BOWTIE]).to_file(path)
    return path


def test_invalid_window_file_is_refused_with_the_geos_reason(tmp_path):
    path = _bowtie_file(tmp_path / "bow.gpkg")
    with pytest.raises(InputFileError, match=r"invalid \(Self-intersection"):
        og.Window.from_file(path)


def test_make_valid_repairs_the_bowtie_into_two_triangles(tmp_path):
    win = og.Window.from_file(_bowtie_file(tmp_path / "bow.gpkg"), make_valid=True)
    assert win.geometry.geom_type == "MultiPolygon"
    assert len(win.geometry.geoms) == 2
    assert win.area == pytest.approx(3200.0)


def test_sample_make_valid_writes_the_repaired_window(tmp_path, capsys):
    bow = _bowtie_file(tmp_path / "bow.gpkg")
    out = tmp_path / "o.gpkg"
    argv = ["sample", "--window-file", str(bow), "--radius", "4.5", "--cost", "5"]
    assert main([*argv, "--make-valid", "--out", str(out)]) == 0
    assert out.exists()


def _square_file(path, box):
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", "'crs' was not provided", UserWarning)
        gpd.GeoDataFrame(geometry=[shapely.box(*box)]).to_file(path)
    return path


def test_route_on_the_lattice_honours_a_local_frame_window_file(tmp_path, capsys):
    small = _square_file(tmp_path / "small.gpkg", (40, 40, 60, 60))
    argv = ["route", "--pattern", "strauss", "--n", "20", "--d", "3", "--gamma", "0", "--json"]
    argv += ["--seed", "3"]
    assert main([*argv, "--window-file", str(small)]) == 0
    via_file = json.loads(capsys.readouterr().out)
    assert main([*argv, "--window", "40,40,60,60"]) == 0
    via_bounds = json.loads(capsys.readouterr().out)
    assert via_file == via_bounds
    assert main(argv) == 0
    default = json.loads(capsys.readouterr().out)
    assert default != via_file


def test_route_on_the_lattice_repairs_a_bowtie_only_with_make_valid(tmp_path, capsys):
    bow = _bowtie_file(tmp_path / "bow.gpkg")
    assert main(["route", "--window-file", str(bow)]) == 2
    assert "Self-intersection" in capsys.readouterr().err
    assert main(["route", "--window-file", str(bow), "--make-valid", "--json"]) == 0


def test_the_default_lattice_window_is_the_middle_of_its_extent():
    assert og.paper_scenario().window.bounds == (10.0, 10.0, 90.0, 90.0)
    sc = og.paper_scenario(size=21, spacing=0.5, source=(5.0, 10.0), target=(5.0, 0.5))
    assert sc.window.bounds == pytest.approx((1.0, 1.0, 9.0, 9.0))


def test_a_window_outside_the_lattice_is_refused():
    with pytest.raises(WindowError, match="extent"):
        og.paper_scenario(window=(200.0, 200.0, 300.0, 300.0))
    with pytest.raises(WindowError, match="extent"):
        og.paper_scenario(window=(-5.0, 10.0, 90.0, 90.0))  # partly outside


def test_route_with_a_smaller_lattice_uses_its_own_default_window(capsys):
    code = main(["route", "--size", "21", "--source", "10,20", "--target", "10,1", "--json"])
    out, _ = capsys.readouterr()
    assert code == 0
    assert json.loads(out)["status"] in {"reached", "unreachable"}


def test_dry_run_honours_the_chunk_size(tmp_path):
    path = tmp_path / "d.toml"
    path.write_text(DESIGN.replace("WINDOW", "[2.0, 2.0, 18.0, 18.0]"))
    est = estimate_sweep(load_design(path), chunk_size=3, calibration_trials=2)
    assert est["chunk_size"] == 3
    assert est["chunks"] == 3  # 8 trials


def test_a_fixed_design_runs_where_the_refused_one_left_nothing(tmp_path, capsys):
    path = tmp_path / "d.toml"
    out = tmp_path / "s"
    path.write_text(DESIGN.replace("WINDOW", "[200.0, 200.0, 300.0, 300.0]"))
    assert main(["sweep", str(path), "--out", str(out), "--backend", "serial"]) == 2
    assert not out.exists()
    path.write_text(DESIGN.replace("WINDOW", "[2.0, 2.0, 18.0, 18.0]"))
    assert main(["sweep", str(path), "--out", str(out), "--backend", "serial"]) == 0
    assert (out / "manifest.json").exists()


def test_a_failed_start_removes_only_what_it_created(tmp_path, monkeypatch):
    from oopgis.experiment import sweep as sweep_mod

    path = tmp_path / "d.toml"
    path.write_text(DESIGN.replace("WINDOW", "[2.0, 2.0, 18.0, 18.0]"))
    out = tmp_path / "s"
    out.mkdir()  # an empty directory given as --out stays, empty

    def boom(*_a, **_k):
        raise og.errors.ExecutionError("boom")
        yield  # pragma: no cover

    monkeypatch.setattr(sweep_mod, "_execute", boom)
    with pytest.raises(og.errors.ExecutionError):
        run_sweep(path, out, execution=Execution(backend="serial"))
    assert out.is_dir() and not any(out.iterdir())


def test_analysis_of_an_incomplete_sweep_needs_allow_incomplete(tmp_path):
    path = tmp_path / "d.toml"
    path.write_text(DESIGN.replace("WINDOW", "[2.0, 2.0, 18.0, 18.0]"))
    out = tmp_path / "s"
    run_sweep(path, out, execution=Execution(backend="serial"), chunk_size=2)
    (out / "trials" / "part-000001.parquet").unlink()
    with pytest.raises(og.errors.AnalysisError, match="part-000001.parquet"):
        load_study(out)
    with pytest.warns(UserWarning, match="2 of 8 are missing"):
        study = load_study(out, allow_incomplete=True)
    assert len(study.rows) + study.unreachable == 6
