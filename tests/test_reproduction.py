"""The reproduction document regenerates from a results folder; summaries stand in for rows
wherever a model does not need them; the fixed-vs-heterogeneous radius comparison."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from oopgis.analysis import ModelOptions, build_report, load_study
from oopgis.analysis.cells import export_cells
from oopgis.cli import main
from oopgis.experiment import Execution, run_sweep
from oopgis.reproduction.document import (
    level_table,
    share_readings,
    variance_floor,
    write_reproduction,
)
from oopgis.reproduction.findings import NEEDS_TRIALS, NOT_HERE, findings_table, radius_pairs
from oopgis.reproduction.paper import PAPER_MODELS, term_key

_COUNT = {"false": "n_false", "true": "n_true", "mixed": "n"}


def _strauss(comp: str) -> str:
    share = "\n[parameters]\nproposals = 1500" + ("\ntrue_share = 0.5" if comp == "mixed" else "")
    return f"""
name = "strauss-{comp}"
pattern = "strauss"
composition = "{comp}"
replications = 5
seed = 11
[grid]
{_COUNT[comp]} = [20, 60]
d = [3.0, 7.0, 11.0]
gamma = [0.0, 1.0]
{share}
"""


_DESIGNS = {
    **{f"strauss-{c}": _strauss(c) for c in ("false", "true", "mixed")},
    "matern-false": """
name = "matern-false"
pattern = "matern"
composition = "false"
replications = 6
seed = 3
[grid]
kappa = [2, 6]
r0 = [2.5, 10.0, 50.0]
[parameters]
mu = 10
""",
    "strauss-mixed-ratios": """
name = "strauss-mixed-ratios"
pattern = "strauss"
composition = "mixed"
replications = 5
seed = 4
[grid]
n = [40, 80]
true_share = [0.3, 0.5, 0.7]
d = [7.0]
gamma = [0.0, 1.0]
[parameters]
proposals = 1500
""",
}
_RADIUS = """
name = "strauss-radius-{kind}"
pattern = "strauss"
composition = "mixed"
mode = "single"
replications = 24
seed = 20250301
[grid]
d = [7.0]
gamma = [0.1]
[parameters]
n = 50
n_true = 20
proposals = 1500
[obstacles]
{obstacles}
true_beta = [6, 2]
false_beta = [2, 6]
"""
_DESIGNS["strauss-radius-fixed"] = _RADIUS.format(
    kind="fixed", obstacles="radius = 4.5\ncost = 5.0"
)
_DESIGNS["strauss-radius-heterogeneous"] = _RADIUS.format(
    kind="heterogeneous", obstacles="radii = [3.0, 4.5, 6.0, 7.5]\ncosts = [3.0, 5.0, 7.0, 9.0]"
)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """A tiny results folder: sweeps, per-cell summaries, the analysis of the rows."""
    base = tmp_path_factory.mktemp("repro")
    results = base / "results"
    (base / "sweeps").mkdir()
    sweeps = []
    for name, text in _DESIGNS.items():
        (base / f"{name}.toml").write_text(text)
        out = base / "sweeps" / name
        run_sweep(base / f"{name}.toml", out, execution=Execution(backend="serial"))
        export_cells(out, results)
        sweeps.append(out)
    build_report(sweeps, results / "analysis", models=ModelOptions(max_rows=None),
                 findings=findings_table, pairs=radius_pairs)  # fmt: skip
    return base


def test_the_document_regenerates_from_the_results_alone(folder, capsys):
    doc = folder / "docs" / "reproduction.md"
    doc.parent.mkdir()
    code = main(["analyze", "--markdown", str(doc), str(folder / "results")])
    assert code == 0
    text = doc.read_text(encoding="utf-8")
    for key, model in PAPER_MODELS.items():
        if model.study in _DESIGNS:
            assert f"### `{key}`" in text, key
    # every paper coefficient of eq. 4.2 is printed beside ours
    for coef in PAPER_MODELS["strauss-false"].terms.values():
        assert f"| {coef:g} |" in text
    sections = (
        "## Headline claims",
        "## Table of optimal strategies",
        "## Random forests",
        "## Zero-inflated negative binomial",
        "## The true share, read every way",
        "## Every claim of the findings",
        "## Auburn, AL (requires network access)",
    )
    for section in sections:
        assert section in text, section
    # every claim has a verdict from these designs but two that need cells they lack: d ≤ 1.5,
    # and a d near 2r apart from the one near 1.5 r (d = 7 is nearest both)
    lacking = [ln for ln in text.splitlines() if NOT_HERE in ln]
    assert lacking and all("for small d, increased regularity" in ln
                           or "around d = 2r" in ln for ln in lacking), lacking  # fmt: skip
    assert "heterogeneous radii raise the traversal cost" in text
    assert "paired by rep (same seed)" in text
    # figures are linked relative to the document and exist
    links = [ln[ln.index("](") + 2 : -1] for ln in text.splitlines() if ln.startswith("![")]
    assert links and all((doc.parent / ln).is_file() for ln in links)
    # regenerating gives the same bytes
    again = folder / "docs" / "again.md"
    write_reproduction(folder / "results", again)
    assert again.read_text(encoding="utf-8").replace("again.md", "reproduction.md") == text


def test_analyze_reads_per_cell_summaries_and_names_what_needs_rows(folder, capsys):
    res = folder / "results"
    out = folder / "summary-report"
    code = main(["analyze", str(res / "strauss-false"), str(res / "strauss-true"), "--out",
                 str(out), "--progress", "none"])  # fmt: skip
    assert code == 0
    said = capsys.readouterr().out
    assert "read from per-cell summaries" in said and "need the trial rows" in said
    meta = json.loads((out / "report.json").read_text())
    assert [s["read_from"] for s in meta["studies"]] == ["cells", "cells"]
    assert meta["models"]["strauss-false"] == {}  # no model was fitted on means
    figs = {p.name for p in (out / "figures").iterdir()}
    assert "strauss-false_mean_vs_d_by_gamma.png" in figs
    f = pd.read_csv(out / "tables" / "findings.csv")
    assert (f["verdict"] == NEEDS_TRIALS).any()
    # the mean-based claims agree with the same claims computed from the rows
    rows = pd.read_csv(res / "analysis" / "tables" / "findings.csv")
    claim = "cost is maximised at moderate d"
    a = f.loc[f["claim"].str.contains(claim), "ours"].tolist()
    b = rows.loc[rows["claim"].str.contains(claim), "ours"].tolist()
    assert a[:2] == b[:2]  # equal replications per cell: cell means average to row means


def test_summary_study_means_equal_row_means(folder):
    s = load_study(folder / "results" / "strauss-false")
    r = load_study(folder / "sweeps" / "strauss-false")
    assert s.summary and not r.summary
    by_cell = r.rows.groupby("cell")["cost"].mean()
    assert np.allclose(s.rows.set_index("cell")["cost"].loc[by_cell.index], by_cell)


def test_radius_pairs_by_replicate(folder):
    f = load_study(folder / "sweeps" / "strauss-radius-fixed")
    h = load_study(folder / "sweeps" / "strauss-radius-heterogeneous")
    ((_, _, rec),) = radius_pairs([f, h])
    m = f.rows[["rep", "cost"]].merge(h.rows[["rep", "cost"]], on="rep")
    assert rec["pairs"] == len(m)
    assert rec["difference"] == pytest.approx((m["cost_y"] - m["cost_x"]).mean())
    assert rec["difference_lo"] < rec["difference"] < rec["difference_hi"]
    # from summaries the same difference, unpaired
    fs = load_study(folder / "results" / "strauss-radius-fixed")
    hs = load_study(folder / "results" / "strauss-radius-heterogeneous")
    ((_, _, rec2),) = radius_pairs([fs, hs])
    assert rec2["method"].startswith("two independent")
    assert rec2["difference"] == pytest.approx(h.rows["cost"].mean() - f.rows["cost"].mean())


def test_markdown_bad_inputs_are_one_line(folder, tmp_path, capsys):
    res = folder / "results"
    cases = [
        ["analyze", "--markdown", str(tmp_path / "r.md"), str(res), str(res)],
        ["analyze", "--markdown", str(tmp_path / "r.txt"), str(res)],
        ["analyze", "--markdown", str(tmp_path / "r.md"), str(res / "strauss-false")],
        ["analyze", str(res / "strauss-false")],
    ]
    for argv in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("oopgis: error:"), err
    assert not list(tmp_path.iterdir())


def test_the_paper_models_give_the_paper_levels():
    # levels quoted in the issue that asked for the comparison (γ = 1, d = 7, count 100)
    f = pd.DataFrame({"gamma": [1.0], "d": [7.0], "n_false": [100], "n_true": [100], "n": [100],
                      "n_F": [50]})  # fmt: skip
    assert PAPER_MODELS["strauss-false"].predict(f)[0] == pytest.approx(120.87, abs=0.01)
    assert PAPER_MODELS["strauss-true"].predict(f)[0] == pytest.approx(151.46, abs=0.01)
    assert PAPER_MODELS["strauss-mixed"].predict(f)[0] == pytest.approx(125.67, abs=0.01)
    assert term_key("d:gamma") == term_key("gamma:d") == ("d", "gamma")
    assert term_key("d^2") == ("d", "d")


def test_level_table_and_share_readings_on_known_cells():
    levels = [[20, 100], [1.0, 7.0], [0.0, 1.0]]
    g = pd.MultiIndex.from_product(levels, names=["n_false", "d", "gamma"]).to_frame(index=False)
    g["cost_mean"] = PAPER_MODELS["strauss-false"].predict(g) + 2.0
    g["reached"] = 10
    lv = level_table({"strauss-false": ({}, g)})
    assert lv.loc[0, "bias"] == pytest.approx(2.0) and lv.loc[0, "rmse"] == pytest.approx(2.0)
    cells = pd.DataFrame({
        "n": [50, 50], "true_share": [0.3, 0.7], "d": [7.0, 7.0], "gamma": [0.0, 0.0],
        "trials": [10, 10], "reached": [10, 8], "unreachable": [0, 2],
        "unreachable_cost_mean": [np.nan, 50.0], "cost_mean": [109.0, 119.0],
        "length_mean": [104.0, 110.0], "disambiguation_cost_mean": [5.0, 9.0],
        "replans_mean": [1.0, 2.0],
    })  # fmt: skip
    t = share_readings(cells).set_index("reading")["ratio"]
    assert t["mean C − 99 (cost above the obstacle-free route)"] == pytest.approx(2.0)
    assert t["mean disambiguation cost"] == pytest.approx(1.8)
    all_runs = t["mean C over all runs (unreachable with their partial cost)"]
    assert all_runs == pytest.approx((119.0 * 8 + 50.0 * 2) / 10 / 109.0)


def test_variance_floor_matches_the_rows():
    rng = np.random.default_rng(3)
    rows = pd.DataFrame({"cell": np.repeat(np.arange(6), 25)})
    rows["cost"] = 100 + 3.0 * rows["cell"] + rng.normal(0, 2.0, len(rows))
    g = rows.groupby("cell")["cost"]
    cells = pd.DataFrame({"reached": g.size(), "cost_mean": g.mean(), "cost_sd": g.std(ddof=1)})
    v = variance_floor(cells)
    within = float(np.mean(g.var(ddof=1)))  # equal cell sizes: the pooled variance is the mean
    assert v["within"] == pytest.approx(within)
    assert v["total"] == pytest.approx(float(rows["cost"].var(ddof=1)))
    assert v["max_r2"] == pytest.approx(1 - within / float(rows["cost"].var(ddof=1)))
