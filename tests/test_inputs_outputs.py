"""Inputs stay inputs: sweep fingerprints over file contents, one writer per sweep, full disks."""

from __future__ import annotations

import errno
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import TINY_DESIGN, assert_refused, data_file, snapshot

from oopgis.cli import main
from oopgis.errors import OutputError
from oopgis.experiment import Execution, load_design, run_sweep

LATTICE = TINY_DESIGN.replace("replications = 2", "replications = {reps}")

ON_BAY = """
name = "bay"
pattern = "uniform"
composition = "false"
replications = 2
seed = 5
[grid]
n_false = [2]
[obstacles]
radius = 700.0
cost = 2500.0
[network]
kind = "scenario"
scenario = "{scenario}"
"""


def _bay(folder: Path) -> Path:
    """A scenario file beside its own copy of the Mobile Bay raster."""
    raster = folder / "land.tif"
    raster.write_bytes(data_file("rasters/mobile_bay_landmask.tif").read_bytes())
    text = data_file("scenarios/mobile_bay_minefield.toml").read_text()
    path = folder / "bay.toml"
    path.write_text(text.replace('raster = "sample:mobile-bay"', 'raster = "land.tif"'))
    return path


def test_a_scenario_design_fingerprint_covers_the_bytes_it_reads(tmp_path):
    scenario = _bay(tmp_path)
    design = tmp_path / "d.toml"
    design.write_text(ON_BAY.format(scenario=scenario))
    first = load_design(design)
    before = first.fingerprint  # a property: it reads the files when asked
    assert set(first.input_digests) == {"the scenario file", "[network] raster of bay.toml"}
    run_sweep(design, tmp_path / "s", execution=Execution(backend="serial"))
    # the same bytes resume; a changed raster is another design, named in the refusal
    assert load_design(design).fingerprint == before
    raster = tmp_path / "land.tif"
    data = bytearray(raster.read_bytes())
    data[-1] ^= 1
    raster.write_bytes(bytes(data))
    changed = load_design(design)
    assert changed.fingerprint != before
    assert changed.to_dict() == first.to_dict()  # only the file moved the fingerprint
    with pytest.raises(Exception, match=r"the bytes of \[network\] raster of bay.toml"):
        run_sweep(design, tmp_path / "s", execution=Execution(backend="serial"))


def test_a_lattice_design_fingerprint_reads_no_file(tmp_path):
    design = tmp_path / "d.toml"
    design.write_text(LATTICE.format(reps=2))
    assert load_design(design).input_digests == {}


def test_a_sweep_folder_has_one_writer_at_a_time(tmp_path, capsys):
    design = tmp_path / "d.toml"
    design.write_text(LATTICE.format(reps=400_000))
    out = tmp_path / "s"
    cmd = [sys.executable, "-m", "oopgis", "sweep", str(design), "--out", str(out)]
    first = subprocess.Popen([*cmd, "--backend", "serial", "--progress", "none"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        while not (out / "manifest.json").is_file():  # the first run holds the folder
            assert first.poll() is None, "the first sweep ended before the second started"
            assert time.monotonic() < deadline
            time.sleep(0.1)
        line = assert_refused(
            ["sweep", design, "--out", out, "--backend", "serial"],
            out / "trials",
            capsys,
            match=rf"in use by another oopgis sweep \(pid {first.pid}\)",
        )
        assert str(out) in line
    finally:
        first.kill()
        first.wait()
    # the lock went with the killed process: the folder opens again, to resume
    from oopgis.experiment.store import SweepStore

    manifest = SweepStore.read_manifest(out)
    store = SweepStore.open(out, load_design(design), chunk_size=manifest["chunk_size"])
    assert store.manifest["fingerprint"] == manifest["fingerprint"]


def test_a_full_disk_is_one_line_and_leaves_no_partial_file(tmp_path, monkeypatch, capsys):
    import oopgis._files as files

    design = tmp_path / "d.toml"
    design.write_text(LATTICE.format(reps=2))

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(files.os, "fsync", full)
    monkeypatch.chdir(tmp_path)
    capsys.readouterr()
    assert main(["sweep", "d.toml", "--out", "s", "--backend", "serial"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "the disk is full" in err[0], err
    assert "manifest.json" in err[0] or "part-" in err[0]
    leftovers = [p for p in tmp_path.rglob("*") if ".tmp-" in p.name]
    assert leftovers == []
    assert not (tmp_path / "s" / "manifest.json").exists()


def test_a_write_fault_names_the_file_and_ignores_other_errors(tmp_path):
    from oopgis._files import atomic_path, write_fault

    dest = tmp_path / "x.json"
    with pytest.raises(OutputError, match="x.json.*the disk is full"), atomic_path(dest) as tmp:
        tmp.write_text("{")
        raise OSError(errno.ENOSPC, "No space left on device")
    assert snapshot(tmp_path) == {}
    assert write_fault(RuntimeError("database or disk is full"), dest) is not None
    assert write_fault(ValueError("bad value"), dest) is None
    assert write_fault(OSError(errno.ENOENT, "gone"), dest) is None
    with pytest.raises(ValueError, match="bad"), atomic_path(dest):
        raise ValueError("bad")
