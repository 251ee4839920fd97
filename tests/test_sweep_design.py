"""Sweep designs: the shipped TOML files, validation with one-line errors, cells and seeding."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import oopgis as og
from oopgis.cli import main
from oopgis.errors import DesignError
from oopgis.experiment import (
    Design,
    TrialRunner,
    cell_composition,
    design_scenario,
    load_design,
    trial_rng,
)

DESIGNS = Path(__file__).resolve().parents[1] / "data" / "designs"
SMALL = """
name = "small"
pattern = "strauss"
composition = "mixed"
replications = 2
seed = 5
[grid]
n = [6, 12]
d = [3.0, 7.0]
gamma = [0.0, 0.5]
[parameters]
true_share = 0.5
"""


def write(tmp_path, text, name="d.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    ("name", "trials"),
    [
        ("strauss-false", 330_000),
        ("strauss-true", 330_000),
        ("strauss-mixed", 297_000),
        ("strauss-mixed-ratios", 891_000),
        ("matern-false", 4_200),
        ("matern-true", 4_200),
        ("matern-mixed", 4_200),
        ("matern-mixed-ratios", 12_600),
        ("strauss-radius-fixed", 1_000),
        ("strauss-radius-heterogeneous", 1_000),
    ],
)
def test_shipped_designs_load_and_build(name, trials):
    d = load_design(DESIGNS / f"{name}.toml")
    assert d.name == name and d.n_trials == trials
    sc = design_scenario(d)
    for i in {0, d.n_cells // 2, d.n_cells - 1}:
        cell_composition(d, d.cell(i), sc.window)


def test_strauss_grid_is_11_gammas_by_30_ds():
    d = load_design(DESIGNS / "strauss-false.toml")
    assert d.grid["gamma"] == tuple(round(0.1 * i, 1) for i in range(11))
    assert d.grid["d"] == tuple(0.5 * i for i in range(1, 31))
    assert d.grid["n_false"] == tuple(range(10, 101, 10))


def test_cells_in_canonical_order(tmp_path):
    d = load_design(write(tmp_path, SMALL))
    cells = list(d.cells())
    assert len(cells) == d.n_cells == 8 and d.n_trials == 16
    assert cells[0] == {"n": 6, "d": 3.0, "gamma": 0.0, "true_share": 0.5}
    assert cells[1]["gamma"] == 0.5 and cells[2]["d"] == 7.0 and cells[4]["n"] == 12
    assert [d.cell(i) for i in range(8)] == cells


def test_design_object_equals_toml(tmp_path):
    d = load_design(write(tmp_path, SMALL))
    obj = Design(
        pattern="strauss",
        composition="mixed",
        replications=2,
        seed=5,
        grid={"n": [6, 12], "d": [3.0, 7.0], "gamma": [0, 0.5]},
        parameters={"true_share": 0.5},
    )
    assert obj.fingerprint == d.fingerprint
    assert Design.from_dict(json.loads(json.dumps(d.to_dict()))).fingerprint == d.fingerprint
    # labels are not part of the identity; the seed is
    assert Design.from_dict({**d.to_dict(), "name": "x"}).fingerprint == d.fingerprint
    assert Design.from_dict({**d.to_dict(), "seed": 6}).fingerprint != d.fingerprint


def test_trial_uses_trial_rng_of_cell_and_rep(tmp_path):
    d = load_design(write(tmp_path, SMALL))
    row = TrialRunner(d).trial(5, 1)
    sc = og.paper_scenario()
    comp = og.Composition.mixed_single(og.Strauss(12, 3.0, 0.5), n_true=6)
    field = og.sample_field(sc.window, comp, trial_rng(5, 5, 1))
    trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
    assert {k: row[k] for k in trav.summary()} == trav.summary()
    assert (row["realised_n_true"], row["realised_n_false"]) == (6, 6)


def test_heterogeneous_radius_pairs_costs_and_keeps_centres():
    het = TrialRunner(load_design(DESIGNS / "strauss-radius-heterogeneous.toml"))
    fixed = TrialRunner(load_design(DESIGNS / "strauss-radius-fixed.toml"))
    params, comp = het.cell(0)
    rs = het.radius_set
    f_het = og.sample_field(het.scenario.window, comp, trial_rng(20250301, 0, 3), radius=rs)
    f_fix = og.sample_field(fixed.scenario.window, comp, trial_rng(20250301, 0, 3))
    np.testing.assert_array_equal(f_het.centers, f_fix.centers)
    np.testing.assert_array_equal(f_het.p, f_fix.p)
    pairs = dict(zip(rs.radii, rs.costs, strict=True))
    assert set(f_het.radius) <= set(rs.radii) and len(set(f_het.radius)) > 1
    assert all(pairs[r] == c for r, c in zip(f_het.radius, f_het.cost, strict=True))
    assert het.trial(0, 3)["status"] in ("reached", "unreachable")


BAD = [
    ('pattern = "strauss"', 'pattern = "sobol"', "'pattern'"),
    ("n = [6, 12]", "n = [6, -12]", "'grid.n'"),
    ("n = [6, 12]", "n = []", "'grid.n'"),
    ("gamma = [0.0, 0.5]", "gamma = [0.0, 1.5]", "'grid.gamma'"),
    ("gamma = [0.0, 0.5]", "", "'grid.gamma'"),  # missing field
    ("replications = 2", "", "'replications'"),
    ("replications = 2", "replications = 0", "'replications'"),
    ("seed = 5", "seed = 5\nseeds = 3", "'seeds'"),  # unknown key
    ("[parameters]", "[parameters]\nradiuss = 3", "'parameters.radiuss'"),
    ("[grid]", "[grid]\nkappa = [2]", "'grid.kappa'"),  # does not apply to strauss
    ('composition = "mixed"', 'composition = "both"', "'composition'"),
    ("true_share = 0.5", "true_share = 0.5\n[network]\nkind = 'osm'", "'network.kind'"),
    ("true_share = 0.5", "true_share = 0.5\n[obstacles]\nradii = [3, 4]", "'obstacles.costs'"),
]


@pytest.mark.parametrize(("old", "new", "key"), BAD)
def test_bad_design_errors_name_the_key(tmp_path, old, new, key):
    assert old in SMALL
    path = write(tmp_path, SMALL.replace(old, new, 1))
    with pytest.raises(DesignError, match=key):
        load_design(path)


def test_empty_grid_is_refused():
    with pytest.raises(DesignError, match="'grid'"):
        Design(
            pattern="uniform",
            composition="false",
            grid={},
            replications=1,
            seed=0,
            parameters={"n_false": 3},
        )


@pytest.mark.parametrize(("old", "new", "key"), [BAD[0], BAD[1], BAD[4], BAD[7]])
def test_cli_bad_design_exits_2_before_work(tmp_path, capsys, old, new, key):
    path = write(tmp_path, SMALL.replace(old, new, 1))
    out = tmp_path / "out"
    code = main(["sweep", str(path), "--out", str(out), "--progress", "none"])
    _, err = capsys.readouterr()
    assert code == 2
    assert err.startswith("oopgis: error: ") and err.count("\n") == 1 and key in err
    assert not out.exists()


def test_cli_unreadable_and_invalid_toml(tmp_path, capsys):
    assert main(["sweep", str(tmp_path / "none.toml"), "--out", str(tmp_path / "o")]) == 2
    bad = write(tmp_path, "pattern = [", "bad.toml")
    assert main(["sweep", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("oopgis: error: ") == 2 and "not valid TOML" in err


def test_dry_run_reports_counts_and_estimate(tmp_path, capsys):
    path = write(tmp_path, SMALL)
    code = main(["sweep", str(path), "--dry-run", "--json", "--workers", "2"])
    out, _ = capsys.readouterr()
    assert code == 0
    est = json.loads(out)
    assert est["trials"] == 16 and est["cells"] == 8 and est["remaining"] == 16
    assert est["estimated_seconds"] > 0 and est["calibration_trials"] >= 1
    assert list(tmp_path.iterdir()) == [path]  # nothing written
