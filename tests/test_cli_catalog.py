"""``oopgis scenarios|designs|data``, shipped names in ``sweep``/``route``, registry-built options.

Oracles: ``oopgis.datasets`` and the shipped TOML files read directly, ``load_design``, the same
route computed through the Python API (``load_scenario``, ``CaseStudy.composition``,
``realize``), and the pattern registry itself.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pytest

from oopgis import datasets
from oopgis.cli import build_parser, main
from oopgis.experiment import load_design, realize, trial_rng
from oopgis.processes import Uniform
from oopgis.processes.registry import PATTERNS, Parameter, PatternSpec
from oopgis.scenarios import load_scenario

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def one_error_line(capsys, *argv) -> str:
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oopgis: error: "), err
    return lines[0]


# == oopgis scenarios ===========================================================================
def test_scenarios_json_lists_every_shipped_scenario(capsys):
    code, out, err = run(capsys, "scenarios", "--json")
    assert code == 0, err
    entries = json.loads(out)["scenarios"]
    assert [e["name"] for e in entries] == datasets.scenarios()
    by_name = {e["name"]: e for e in entries}
    assert {"aguascalientes", "auburn", "mobile_bay_minefield"} <= set(by_name)
    # Auburn downloads from OpenStreetMap; the others run on shipped samples
    assert by_name["auburn"]["offline"] is False
    assert by_name["aguascalientes"]["offline"] is True
    assert by_name["mobile_bay_minefield"]["offline"] is True
    for e in entries:
        path = Path(e["path"])
        assert path.is_absolute() and path == datasets.scenario_file(e["name"]).resolve()
        spec = tomllib.loads(path.read_text(encoding="utf-8"))
        assert e["title"] == spec["name"]
        assert e["description"] == spec["description"].strip().splitlines()[0]
        assert e["description"]


def test_scenarios_table_has_one_line_per_scenario(capsys):
    code, out, _ = run(capsys, "scenarios")
    assert code == 0
    lines = out.strip().splitlines()
    assert [line.split()[0] for line in lines] == datasets.scenarios()
    table = {line.split()[0]: line.split()[1] for line in lines}
    assert table["auburn"] == "online" and table["aguascalientes"] == "offline"


def test_scenarios_path_by_name(capsys):
    code, out, _ = run(capsys, "scenarios", "--path", "mobile-bay-minefield")
    assert code == 0
    assert Path(out.strip()) == datasets.scenario_file("mobile_bay_minefield").resolve()


# == oopgis designs =============================================================================
def test_designs_json_matches_load_design(capsys):
    code, out, err = run(capsys, "designs", "--json")
    assert code == 0, err
    entries = json.loads(out)["designs"]
    assert [e["name"] for e in entries] == datasets.designs() and len(entries) == 10
    for e in entries:
        design = load_design(e["name"])
        assert e["pattern"] == design.pattern
        assert e["composition"] == design.composition
        assert e["trials"] == design.n_trials == design.n_cells * design.replications
    by_name = {e["name"]: e for e in entries}
    assert by_name["strauss-false"]["trials"] == 330_000  # the paper's count (§A1.1)


def test_designs_table(capsys):
    code, out, _ = run(capsys, "designs")
    assert code == 0
    rows = {line.split()[0]: line.split() for line in out.strip().splitlines()}
    assert set(rows) == set(datasets.designs())
    assert rows["strauss-false"][1:4] == ["strauss", "false", "330000"]
    assert rows["matern-true"][1:3] == ["matern", "true"]


# == oopgis data ================================================================================
def test_data_lists_the_samples_with_their_licences(capsys):
    code, out, err = run(capsys, "data", "--json")
    assert code == 0, err
    entries = json.loads(out)["data"]
    assert {e["name"]: e["description"] for e in entries} == datasets.samples()
    for e in entries:
        path = Path(e["path"])
        assert (
            path.is_absolute() and path.is_file() and path == datasets.sample(e["name"]).resolve()
        )
    code, out, _ = run(capsys, "data")
    assert code == 0
    lines = {line.split()[0]: line for line in out.strip().splitlines()}
    assert set(lines) == set(datasets.samples())
    assert "ODbL" in lines["aguascalientes"] and "public domain" in lines["mobile-bay"]


def test_data_path_prints_the_absolute_path(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "data", "--path", "aguascalientes")
    assert code == 0 and err == ""
    path = Path(out.strip())
    assert out == f"{path}\n" and path.is_absolute() and path.is_file()
    assert path == datasets.sample("aguascalientes").resolve()
    assert path.name == "aguascalientes.osm.bz2"
    code, out, _ = run(capsys, "data", "--path", "mobile-bay", "--json")
    assert code == 0
    expected = str(datasets.sample("mobile-bay").resolve())
    assert json.loads(out) == {"name": "mobile-bay", "path": expected}


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["data", "--path", "atlantis"], ["'atlantis'", "aguascalientes", "mobile-bay"]),
        (["scenarios", "--path", "atlantis"], ["'atlantis'", "aguascalientes", "auburn"]),
        (["designs", "--path", "atlantis"], ["'atlantis'", "strauss-false"]),
        (["sweep", "atlantis", "--dry-run"], ["'atlantis'", "strauss-false"]),
        (["route", "--scenario", "atlantis", "--json"], ["'atlantis'", "aguascalientes"]),
    ],
)
def test_unknown_names_are_one_line_exit_2(capsys, tmp_path, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)
    line = one_error_line(capsys, *argv)
    for word in words:
        assert word in line


# == shipped names in sweep and route ===========================================================
def test_sweep_dry_run_of_a_shipped_design_by_name(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # names do not depend on the working directory
    out = tmp_path / "o"
    code, stdout, err = run(capsys, "sweep", "strauss-false", "--out", out, "--dry-run", "--json")
    assert code == 0, err
    est = json.loads(stdout)
    design = load_design(datasets.design_file("strauss-false"))
    assert est["name"] == "strauss-false" == design.name
    assert est["trials"] == design.n_trials == 330_000
    assert est["cells"] == design.n_cells and est["replications"] == design.replications
    assert est["done"] == 0 and est["remaining"] == est["trials"]
    assert not out.exists()  # a dry run writes nothing
    # the human form, and a file path is still accepted
    code, stdout, _ = run(
        capsys, "sweep", datasets.design_file("strauss-false"), "--out", out, "--dry-run"
    )
    assert code == 0 and stdout.startswith("strauss-false: 330000 trials (3300 cells x 100")


def test_route_runs_a_shipped_scenario_by_name(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # outside the checkout: the name is not a relative path
    assert not (tmp_path / "aguascalientes").exists()
    argv = ["route", "--scenario", "aguascalientes", "--placement", "regular", "--seed", "5"]
    code, out, err = run(capsys, *argv, "--json", "--progress", "none")
    assert code == 0, err
    res = json.loads(out)
    assert res["status"] == "reached" and res["cost"] > 0
    # the same realization through the API: rep 0 of seed 5 on the case study's placement
    case = load_scenario("aguascalientes")
    real = realize(case.scenario, case.composition("regular"), trial_rng(5, 0))
    assert res.pop("composition") == "single"  # one Strauss pattern, 6 of its 12 points true
    snaps = res.pop("snaps")
    assert res == real.traversal.summary()
    assert [snaps[r]["node"] for r in ("source", "target")] == [s.node for s in case.snaps]
    assert [line.split(":")[1].strip() for line in err.strip().splitlines()] == [
        "source",
        "target",
    ]
    # each endpoint projected onto its nearest street: its node (at the given point, the
    # connector walked) and the edge it snapped onto
    for role, snap in zip(("source", "target"), case.snaps, strict=True):
        assert f"{role}: node {snap.node}, snapped onto edge {snap.edge} " in err


# == pattern options come from the registry =====================================================
def _subparser(parser: argparse.ArgumentParser, name: str) -> argparse.ArgumentParser:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[name]


def _options(cmd: argparse.ArgumentParser) -> dict[str, argparse.Action]:
    return {a.dest: a for a in cmd._actions}


def _registry_parameters() -> dict[str, Parameter]:
    return {p.name: p for spec in PATTERNS.values() for p in spec.parameters}


@pytest.mark.parametrize("command", ["route", "sample"])
def test_pattern_options_equal_the_registry(command):
    opts = _options(_subparser(build_parser(), command))
    assert opts["pattern"].choices == list(PATTERNS)
    params = _registry_parameters()
    counts = {"n_true", "n_false", "n", "true_share"}
    group = next(
        g for g in _subparser(build_parser(), command)._action_groups
        if g.title == "obstacle pattern"
    )  # fmt: skip
    in_group = {a.dest for a in group._group_actions} - {"pattern", "composition"} - counts
    assert set(params) <= in_group
    for name, p in params.items():
        assert opts[name].help == p.help
        assert opts[name].type is (int if p.integer else float)
        assert opts[name].option_strings == [f"--{name.replace('_', '-')}"]


def test_a_pattern_added_to_the_registry_appears_in_the_cli(monkeypatch, capsys):
    zeta = Parameter("zeta", "fake: a parameter only this pattern has", positive=True)
    spec = PatternSpec("fake", Uniform, "count", (zeta,), "a pattern for this test")
    monkeypatch.setitem(PATTERNS, "fake", spec)
    parser = build_parser()
    args = parser.parse_args(["route", "--pattern", "fake", "--zeta", "2.5"])
    assert args.pattern == "fake" and args.zeta == 2.5
    assert _options(_subparser(parser, "sample"))["zeta"].help == zeta.help
    monkeypatch.delitem(PATTERNS, "fake")
    with pytest.raises(SystemExit):
        build_parser().parse_args(["route", "--pattern", "fake"])
    assert "invalid choice: 'fake'" in capsys.readouterr().err
