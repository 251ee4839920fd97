"""The findings never turn a missing comparison into a verdict: no NaN reaches a verdict."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from oopgis.analysis import load_study
from oopgis.experiment import Execution, run_sweep
from oopgis.reproduction.document import _findings_section, _headline_section
from oopgis.reproduction.findings import NOT_HERE, findings_table

#: No cell with d ≤ 1.5, and the d nearest 2r = 9 is the one nearest 1.5 r = 6.75 (d = 7).
SMALL = """
name = "small-strauss-false"
pattern = "strauss"
composition = "false"
replications = 6
seed = 5
[grid]
n_false = [20, 60]
d = [3.0, 7.0, 11.0]
gamma = [0.0, 1.0]
[parameters]
proposals = 1000
"""


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    base = tmp_path_factory.mktemp("findings")
    (base / "small.toml").write_text(SMALL)
    run_sweep(base / "small.toml", base / "sweep", execution=Execution(backend="serial"))
    return load_study(base / "sweep")


def _no_nan(table: pd.DataFrame) -> None:
    for col in ("ours", "verdict"):
        bad = table[table[col].astype(str).str.contains("nan", case=False)]
        assert bad.empty, bad[["claim", col]].to_dict(orient="records")


def _row(table: pd.DataFrame, words: str) -> pd.Series:
    (i,) = np.flatnonzero(table["claim"].str.contains(words, regex=False))
    return table.iloc[i]


def test_claims_without_their_cells_are_not_in_these_results(small, tmp_path):
    f = findings_table([small], {})
    _no_nan(f)
    r = _row(f, "for small d, increased regularity")
    assert r["verdict"] == r["ours"] == NOT_HERE and "d ≤ 1.5" in r["note"]
    r = _row(f, "around d = 2r")  # d = 7 is nearest both 2r and 1.5 r: nothing to compare
    assert r["verdict"] == NOT_HERE and "d = 7" in r["note"]
    # what the cells can answer still gets a verdict
    r = _row(f, "increasing the count")
    assert r["verdict"].startswith(("agrees", "differs"))
    # the reproduction renders them as they are, without a reason for a difference
    path = tmp_path / "tables"
    path.mkdir()
    f.to_csv(path / "findings.csv", index=False)
    md, _ = _findings_section(tmp_path, {"increased regularity": "a reason"})
    text = "\n".join(md)
    assert "nan" not in text.lower() and "a reason" not in text
    head = "\n".join(_headline_section(f, [("s", pd.DataFrame({"ratio": [np.nan],
                                                               "reading": ["x"]}))]))  # fmt: skip
    assert "nan" not in head.lower() and NOT_HERE in head


def test_missing_cells_and_single_trials_give_no_nan_verdict(small):
    rows = small.rows
    # one (count, d, γ) cell without a reached trial, another with a single one
    gone = (rows["n_false"] == 60) & (rows["d"] == 3.0) & (rows["gamma"] == 0.0)
    one = (rows["n_false"] == 20) & (rows["d"] == 11.0) & (rows["gamma"] == 1.0)
    keep = ~gone & ~(one & (rows["rep"] > 0))
    cut = dataclasses.replace(small, name="cut", rows=rows.loc[keep].reset_index(drop=True))
    f = findings_table([cut], {})
    _no_nan(f)
    assert set(f["verdict"]) - {NOT_HERE} and f["verdict"].notna().all()


def test_a_radius_pair_of_single_runs_has_no_verdict(small):
    """One reached run per study: no interval of the difference, so no verdict (not 'differs')."""
    base = small.rows[small.rows["cell"] == 0].iloc[:1].assign(d=7.0, gamma=0.1)
    grid = {"d": [7.0], "gamma": [0.1]}
    design = {**small.design, "grid": grid, "seed": 1}
    fixed = dataclasses.replace(small, name="fixed", rows=base, grid=grid,
                                design={**design, "obstacles": {"radius": 4.5}})  # fmt: skip
    het = dataclasses.replace(
        small,
        name="het",
        rows=base.assign(cost=base["cost"] + 5.0),
        grid=grid,
        design={**design, "obstacles": {"radii": [3.0, 6.0]}},
    )
    f = findings_table([fixed, het], {})
    _no_nan(f)
    r = _row(f, "heterogeneous radii raise the traversal cost over fixed radii")
    assert r["verdict"] == NOT_HERE and "two reached runs" in r["note"]
