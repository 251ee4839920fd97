"""Memory guards: estimates before building, limits from options, and batched edge layers."""

from __future__ import annotations

import numpy as np
import pyogrio
import pytest
import shapely

import oopgis as og
from oopgis import _memory, io
from oopgis.cli import main
from oopgis.errors import InvalidParameterError, MemoryLimitError
from oopgis.sources.lattice import lattice_memory


@pytest.mark.parametrize(
    "text, expected",
    [
        ("8G", 8 * 2**30),
        ("512MiB", 512 * 2**20),
        ("1.5g", int(1.5 * 2**30)),
        ("2 GB", 2 * 2**30),
        ("1024", 1024),
        (4096, 4096),
    ],
)
def test_sizes_parse_in_powers_of_1024(text, expected):
    assert _memory.parse_size(text) == expected


@pytest.mark.parametrize("text", ["", "lots", "-1G", "0", "1e3G", "8Q", True])
def test_bad_sizes_are_refused(text):
    with pytest.raises(InvalidParameterError, match="size"):
        _memory.parse_size(text)


def test_the_limit_comes_from_the_environment_else_half_the_memory(monkeypatch):
    monkeypatch.delenv(_memory.ENV_VAR, raising=False)
    total = _memory.physical_memory()
    assert total > 0
    assert _memory.memory_limit() == int(total * _memory.DEFAULT_SHARE)
    monkeypatch.setenv(_memory.ENV_VAR, "3G")
    assert _memory.memory_limit() == 3 * 2**30
    monkeypatch.setenv(_memory.ENV_VAR, "nonsense")
    with pytest.raises(InvalidParameterError, match=_memory.ENV_VAR):
        _memory.memory_limit()


def test_the_lattice_estimate_is_checked_before_building(monkeypatch):
    need = lattice_memory(40)
    assert lattice_memory(80) > 3.5 * (need - lattice_memory(1))  # linear in the node count
    assert lattice_memory(40, diagonal=False) < need
    og.lattice(40, max_memory=need)  # exactly at the limit: built
    with pytest.raises(MemoryLimitError, match=r"40 x 40 lattice needs about .* over the limit"):
        og.lattice(40, max_memory=need - 1)
    monkeypatch.setenv(_memory.ENV_VAR, str(need - 1))
    with pytest.raises(MemoryLimitError):
        og.paper_scenario(size=40)


def test_the_estimate_covers_a_measured_route():
    """The estimate bounds a real run's peak (a fresh process, kernels compiled beforehand).

    The peak is the kernel's high-water mark (``VmHWM``), reset through ``/proc/self/clear_refs``
    after a warm-up run on a small lattice, so a cold numba cache's compilation does not count.
    """
    import json
    import subprocess
    import sys

    code = (
        "import json, oopgis as og\n"
        "from oopgis.experiment import realize, trial_rng\n"
        "from oopgis.obstacles import Composition\n"
        "comp = Composition.false_only(og.Uniform(100))\n"
        "small = og.paper_scenario(size=41, source=(20, 40), target=(20, 0))\n"
        "realize(small, comp, trial_rng(1, 0))\n"
        "open('/proc/self/clear_refs', 'w').write('5')\n"
        "sc = og.paper_scenario(size=801, source=(400, 800), target=(400, 0))\n"
        "realize(sc, comp, trial_rng(1, 0))\n"
        "hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM')][0]\n"
        "print(json.dumps(int(hwm.split()[1]) * 1024))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    peak = json.loads(out.strip().splitlines()[-1])
    assert lattice_memory(801) / 3 < peak < lattice_memory(801)


def test_the_cli_limit_option_is_honoured(capsys):
    assert main(["route", "--size", "60", "--max-memory", "1M"]) == 2
    err = capsys.readouterr().err
    assert "60 x 60 lattice needs about" in err and "limit of 1.0 MiB" in err
    assert main(["route", "--size", "21", "--source", "10,20", "--target", "10,1"]) == 0


def test_large_edge_layers_are_written_in_batches(tmp_path, monkeypatch):
    """Batches give the same layer as one write, and the description says how it was written."""
    sc = og.paper_scenario(size=9, source=(4, 8), target=(4, 0), window=(1, 1, 7, 7))
    field = og.ObstacleField.empty()
    trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
    whole = tmp_path / "whole.gpkg"
    io.write_gpkg(whole, network=sc.network, field=field, traversal=trav, window=sc.window)
    monkeypatch.setattr("oopgis.io._layers.EDGE_BATCH_ABOVE", 10)
    monkeypatch.setattr("oopgis.io._layers.EDGE_BATCH", 7)
    batched = tmp_path / "batched.gpkg"
    io.write_gpkg(batched, network=sc.network, field=field, traversal=trav, window=sc.window)
    a = pyogrio.read_dataframe(whole, layer="network_edges")
    b = pyogrio.read_dataframe(batched, layer="network_edges")
    assert len(b) == sc.network.n_edges == 2 * 8 * 9 + 2 * 8 * 8
    for col in ("edge", "u", "v", "length"):
        assert np.array_equal(a[col].to_numpy(), b[col].to_numpy())
    assert shapely.equals(a.geometry.values, b.geometry.values).all()
    assert _description(batched) == "No spatial index (written in batches of 7 edges; 272 edges)"
    assert _description(whole) is None or "spatial index" not in _description(whole)
    assert io.read_layers(batched) == io.read_layers(whole)


def _description(path):
    import sqlite3

    with sqlite3.connect(path) as con:
        (text,) = con.execute(
            "SELECT description FROM gpkg_contents WHERE table_name = 'network_edges'"
        ).fetchone()
    return text
