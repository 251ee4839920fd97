"""The QGIS plugin's kept inputs (``oopgis_qgis/cache.py``, standard library only).

The plugin keeps each distinct written input under ``CACHE/inputs/<digest>/`` so oopgis's
network cache hits (``test_qgis_plugin.py`` runs that under QGIS); here the module is loaded
by path, without QGIS: reuse, the trimming to the most recently used, its grace period, and
no temporary file left by a failed copy.
"""

from __future__ import annotations

import importlib.util
import os
import time
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[1] / "qgis_plugin" / "oopgis_qgis" / "cache.py"


@pytest.fixture(scope="module")
def cache():
    spec = importlib.util.spec_from_file_location("_plugin_input_cache", SOURCE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _written(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / "written" / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _age(folder: Path, seconds_ago: float, now: float) -> None:
    """Date every file of a kept input ``seconds_ago`` before ``now``."""
    for f in folder.iterdir():
        os.utime(f, (now - seconds_ago, now - seconds_ago))


def test_an_input_is_kept_once_and_reused(cache, tmp_path):
    inputs = tmp_path / "CACHE" / "inputs"
    first = cache.keep_input(_written(tmp_path, "network.gpkg", "a"), inputs / "d1")
    now = time.time()
    _age(inputs / "d1", 3600, now)
    stamp = os.stat(first).st_mtime_ns
    again = cache.keep_input(_written(tmp_path, "network.gpkg", "changed"), inputs / "d1")
    assert again == first and Path(first).read_text() == "a"  # the kept bytes never change
    assert os.stat(first).st_mtime_ns == stamp  # the kept file itself is never touched
    assert os.stat(inputs / "d1" / cache.USED).st_mtime > now - 60  # its use is marked
    assert sorted(os.listdir(inputs / "d1")) == [cache.USED, "network.gpkg"]


def test_inputs_beyond_the_most_recent_are_removed_after_the_grace(cache, tmp_path):
    inputs = tmp_path / "inputs"
    now = time.time()
    for k in range(6):
        cache.keep_input(_written(tmp_path, "n.gpkg", str(k)), inputs / f"d{k}", keep=99)
        _age(inputs / f"d{k}", cache.GRACE_SECONDS * (10 - k), now)  # d0 oldest, all past grace
    _age(inputs / "d1", 0, now)  # d1 used just now
    removed = cache.trim_inputs(inputs, keep=3, now=now)
    # kept: the three most recently used (d1, d5, d4); d0, d2, d3 go
    assert sorted(Path(p).name for p in removed) == ["d0", "d2", "d3"]
    assert sorted(os.listdir(inputs)) == ["d1", "d4", "d5"]
    # within the grace nothing goes, however many there are; the spared folder never goes
    assert cache.trim_inputs(inputs, keep=1, now=now - 10 * cache.GRACE_SECONDS + 1) == []
    later = now + cache.GRACE_SECONDS
    assert cache.trim_inputs(inputs, keep=0, now=later, spare=str(inputs / "d4")) != []
    assert os.listdir(inputs) == ["d4"]
    assert cache.trim_inputs(tmp_path / "missing") == []


def test_a_failed_copy_leaves_no_temporary(cache, tmp_path, monkeypatch):
    def fail(src, dst):
        Path(dst).write_text("half")
        raise OSError("disk full")

    monkeypatch.setattr(cache.shutil, "copyfile", fail)
    folder = tmp_path / "inputs" / "d"
    with pytest.raises(OSError, match="disk full"):
        cache.keep_input(_written(tmp_path, "n.gpkg", "x"), folder)
    assert os.listdir(folder) == []
