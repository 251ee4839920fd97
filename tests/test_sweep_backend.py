"""The sweep's default backend follows the estimated work; ``--dry-run`` times a pilot on the
backend a run would take, start-up included, and says where its estimate came from."""

from __future__ import annotations

import json

import pytest

from oopgis.cli import main
from oopgis.experiment import estimate as sw
from oopgis.experiment import estimate_sweep, load_design

#: One cell, 40 replications: a few tenths of a second of trials (serial pays off).
ONE_CELL = """
name = "one-cell"
pattern = "uniform"
composition = "mixed"
replications = 40
seed = 3
[grid]
n = [20]
[parameters]
true_share = 0.5
"""


@pytest.fixture
def design(tmp_path):
    path = tmp_path / "one.toml"
    path.write_text(ONE_CELL)
    return path


def _cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert code == 0, err
    return out, err


def test_dry_run_of_a_small_design_chooses_serial_from_its_pilot(design, capsys):
    out, _ = _cli(capsys, "sweep", design, "--dry-run", "--json")
    est = json.loads(out)
    assert est["backend"] == "serial" and est["workers"] == 1
    assert f"under the {sw.POOL_MIN_WORK_SECONDS:g} s" in est["backend_reason"]
    pilot = est["pilot"]
    assert pilot["backend"] == "serial" and pilot["workers"] == 1
    # the pilot spreads over the replications of a one-cell design (not one trial)
    assert pilot["trials"] == est["calibration_trials"] == sw.PILOT_TRIALS
    assert pilot["seconds"] > 0 and pilot["startup_seconds"] >= 0
    assert est["startup_seconds"] == pytest.approx(pilot["startup_seconds"])
    assert est["estimated_seconds"] == pytest.approx(
        est["startup_seconds"] + est["remaining"] * est["seconds_per_trial"]
    )
    text, _ = _cli(capsys, "sweep", design, "--dry-run")
    assert "backend serial (chosen: an estimated" in text
    assert "start-up" in text and f"(pilot: {sw.PILOT_TRIALS} trials in" in text


def test_dry_run_on_a_pool_times_its_start_up(design, capsys, tmp_path):
    out, _ = _cli(capsys, "sweep", design, "--dry-run", "--json", "--backend", "processes",
                  "--workers", "2")  # fmt: skip
    est = json.loads(out)
    pilot = est["pilot"]
    assert est["backend"] == pilot["backend"] == "processes" and est["backend_reason"] is None
    assert pilot["workers"] == est["workers"] == 2 and pilot["together"]
    assert pilot["trials"] == sw.PILOT_TRIALS  # every worker timed its share
    # two spawned interpreters importing oopgis and loading its kernels: not free
    assert pilot["startup_seconds"] > 0.3
    assert est["estimated_seconds"] > pilot["startup_seconds"]
    assert list(tmp_path.iterdir()) == [design]  # nothing written


def test_a_run_without_backend_says_which_it_took_and_why(design, capsys, tmp_path):
    out, err = _cli(capsys, "sweep", design, "--out", tmp_path / "s", "--json", "--progress",
                    "none")  # fmt: skip
    res = json.loads(out)
    assert res["backend"] == "serial" and "under the" in res["backend_reason"]
    assert "oopgis: backend serial: an estimated" in err and "(--backend overrides)" in err
    manifest = json.loads((tmp_path / "s" / "manifest.json").read_text())
    assert manifest["runs"][-1]["backend"] == "serial"
    # --backend overrides, and says nothing about a choice
    out, err = _cli(capsys, "sweep", design, "--out", tmp_path / "p", "--json", "--progress",
                    "none", "--backend", "processes", "--workers", "2")  # fmt: skip
    res2 = json.loads(out)
    assert res2["backend"] == "processes" and res2["backend_reason"] is None
    assert "backend processes:" not in err
    assert res2["cost"] == res["cost"]  # the same rows on either backend


def test_choice_follows_the_work_and_the_options(design, monkeypatch):
    d = load_design(design)
    small = sw.choose_backend(d)
    assert small["backend"] == "serial" and 0 < small["work_seconds"] < sw.POOL_MIN_WORK_SECONDS
    assert small["pilot"]["trials"] == sw.PILOT_TRIALS and small["remaining"] == 40
    monkeypatch.setattr(sw, "POOL_MIN_WORK_SECONDS", small["work_seconds"] / 10)
    big = sw.choose_backend(d)
    assert big["backend"] == "processes" and "over the" in big["reason"]
    asked = sw.choose_backend(d, workers=2)  # --workers asks for the pool, no pilot
    assert asked["backend"] == "processes" and asked["pilot"] is None
    assert "--workers 2" in asked["reason"]
    est = estimate_sweep(d, backend="serial", calibration_trials=5)
    assert est["backend"] == "serial" and est["pilot"]["trials"] == 5
