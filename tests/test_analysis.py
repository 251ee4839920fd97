"""Analysis: estimators recover known coefficients; the report builds from a small sweep; bad
inputs give one-line errors with exit status 2."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from oopgis.analysis import (
    ModelOptions,
    build_report,
    dominance,
    dominance_chain,
    prob_less,
    random_forest,
    robust_regression,
    variability,
    zinb,
)
from oopgis.cli import main
from oopgis.errors import AnalysisError
from oopgis.experiment import Execution, run_sweep

TINY = """
name = "tiny-strauss-false"
pattern = "strauss"
composition = "false"
replications = 12
seed = 5
[grid]
n_false = [20, 60]
d = [3.0, 7.0, 11.0]
gamma = [0.0, 1.0]
[parameters]
proposals = 2000
"""
ONE_CELL = """
name = "one-cell"
pattern = "uniform"
composition = "false"
replications = 4
seed = 1
[grid]
n_false = [20]
"""


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory):
    base = tmp_path_factory.mktemp("tiny")
    design = base / "tiny.toml"
    design.write_text(TINY)
    out = base / "sweep"
    run_sweep(design, out, execution=Execution(backend="serial"))
    return out


@pytest.fixture(scope="module")
def tiny_report(tiny_sweep, tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "report"
    code = main(["analyze", str(tiny_sweep), "--out", str(out), "--progress", "none"])
    assert code == 0
    return out


# -- estimators on simulated data --------------------------------------------------------------
def test_robust_regression_recovers_coefficients_under_outliers():
    rng = np.random.default_rng(1)
    n = 4000
    x1 = rng.uniform(0, 10, n)
    x2 = rng.uniform(0, 1, n)
    y = 100 + 2.0 * x1 - 3.0 * x2 + 0.5 * x1 * x2 - 0.1 * x1**2 + rng.normal(0, 1, n)
    bad = rng.random(n) < 0.10
    y[bad] += rng.uniform(30, 80, bad.sum())  # 10 % gross outliers, one-sided
    frame = pd.DataFrame({"x1": x1, "x2": x2, "cost": y})
    res = robust_regression(frame, ["x1", "x2"], max_rows=None)
    co = dict(zip(res.coefficients["term"], res.coefficients["estimate"], strict=True))
    assert co["(Intercept)"] == pytest.approx(100, abs=0.6)
    assert co["x1"] == pytest.approx(2.0, abs=0.15)
    assert co["x2"] == pytest.approx(-3.0, abs=0.6)
    assert co["x1:x2"] == pytest.approx(0.5, abs=0.1)
    assert co["x1^2"] == pytest.approx(-0.1, abs=0.015)
    assert "x2^2" in res.dropped  # the one null term is eliminated
    assert res.robust_rse < 1.3 < res.ols_rse  # OLS residual SE is inflated by the outliers
    ols = res.coefficients.set_index("term")["ols_estimate"]
    assert abs(ols["(Intercept)"] - 100) > abs(co["(Intercept)"] - 100)
    assert res.equation().startswith("C = ")


def test_robust_regression_log_and_bad_input():
    frame = pd.DataFrame({"x": np.repeat([1.0, 2.0, 3.0], 20), "cost": np.tile([1.0, 2.0], 30)})
    assert robust_regression(frame, ["x"], log=True).response == "log(cost)"
    with pytest.raises(AnalysisError, match="constant"):
        robust_regression(frame.assign(x=1.0), ["x"])
    with pytest.raises(AnalysisError, match="missing"):
        robust_regression(frame, ["nope"])


def test_zinb_recovers_simulated_coefficients():
    rng = np.random.default_rng(2)
    n = 12000
    g = rng.uniform(0, 1, n)
    d = rng.uniform(0, 15, n)
    nf = rng.integers(10, 101, n).astype(float)
    mu = np.exp(0.5 - 0.6 * g - 0.05 * d)
    alpha = 0.5
    lam = rng.gamma(1 / alpha, alpha * mu)
    y = rng.poisson(lam)
    pi = 1 / (1 + np.exp(-(2.0 - 0.05 * nf)))
    y[rng.random(n) < pi] = 0
    frame = pd.DataFrame({"gamma": g, "d": d, "n_false": nf, "n_disambiguations": y})
    res = zinb(frame, ["gamma", "d"], ["n_false"], max_rows=None)
    assert res.converged
    assert res.coef("count", "gamma") == pytest.approx(-0.6, abs=0.15)
    assert res.coef("count", "d") == pytest.approx(-0.05, abs=0.015)
    assert res.coef("count", "(Intercept)") == pytest.approx(0.5, abs=0.2)
    assert res.coef("zero", "n_false") == pytest.approx(-0.05, abs=0.015)
    assert res.coef("zero", "(Intercept)") == pytest.approx(2.0, abs=0.6)
    assert res.coef("dispersion", "alpha") == pytest.approx(0.5, abs=0.25)
    assert res.lr_p < 1e-10 and res.lr_df == 3
    assert res.coefficients["se"].notna().all()


def test_random_forest_ranks_the_dominant_predictor_first():
    rng = np.random.default_rng(3)
    n = 3000
    frame = pd.DataFrame(rng.uniform(0, 1, (n, 3)), columns=["a", "b", "c"])
    frame["cost"] = 10 * frame["b"] + 1 * frame["a"] + rng.normal(0, 0.5, n)
    res = random_forest(frame, ["a", "b", "c"], n_jobs=1)
    assert res.ranking[0] == "b" and res.ranking[-1] == "c"
    assert 0.8 < res.oob_r2 < 1.0
    assert res.importance.set_index("predictor").loc["c", "perm_mean"] < 0.1


def test_dominance_probability_and_variability():
    rng = np.random.default_rng(4)
    a, b = rng.normal(0, 1, 3000), rng.normal(0.3, 1, 3000)
    assert dominance(a, b, labels=("A", "B")).verdict == "A ≤st B"
    assert dominance(b, a, labels=("B", "A")).verdict == "A ≤st B"
    assert dominance(a, rng.normal(0, 1, 3000)).verdict == "indistinguishable"
    assert dominance(a, rng.normal(0, 3, 3000)).verdict == "crossing"
    ch = dominance_chain({"F": a, "M": b, "T": b + 0.3})
    assert ch["holds"].all() and len(ch) == 3
    p = prob_less(a, b)
    from scipy.stats import norm

    true = norm.cdf(0.3 / np.sqrt(2))
    assert p.low < true < p.high and p.p_tie == 0.0
    assert prob_less([1, 1, 2], [1, 1, 2]).p_tie > 0
    v = variability({"wide": rng.normal(0, 3, 500), "narrow": rng.normal(0, 1, 500)})
    assert v["variance_rank"].tolist() == [1, 2] and v["bf_p_vs_previous"].iloc[1] < 1e-6


# -- report ------------------------------------------------------------------------------------
EXPECTED_FIGURES = {
    "mean_vs_gamma_by_d",
    "mean_vs_d_by_gamma",
    "corr_gamma_vs_d",
    "contour_gamma_d",
    "forest_importance",
    "ecdf_gamma_near",
}


@pytest.mark.slow
def test_report_has_every_figure_table_and_reference(tiny_report):
    html = (tiny_report / "report.html").read_text(encoding="utf-8")
    meta = json.loads((tiny_report / "report.json").read_text(encoding="utf-8"))
    pngs = sorted((tiny_report / "figures").glob("*.png"))
    stems = {p.stem.split("tiny-strauss-false_", 1)[-1] for p in pngs}
    assert EXPECTED_FIGURES <= stems
    for p in pngs:
        data = p.read_bytes()
        assert len(data) > 2000 and data[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"figures/{p.name}" in html
    assert {f"figures/{p.name}" for p in pngs} == set(meta["figures"])
    refs = set(re.findall(r"src='([^']+)'", html))
    assert refs == set(meta["figures"])
    for stem in meta["tables"]:
        assert (tiny_report / "tables" / f"{stem}.csv").stat().st_size > 0
        assert isinstance(json.loads((tiny_report / "tables" / f"{stem}.json").read_text()), list)
        assert f"tables/{stem}.csv" in html
    f = pd.read_csv(tiny_report / "tables" / "findings.csv")
    assert {"source", "claim", "paper", "ours", "verdict"} <= set(f.columns)
    assert (f["ours"] == "not in these results").any() and (
        f["ours"] != "not in these results"
    ).any()
    assert not list(tiny_report.parent.glob(".report.*"))  # no temporary left


def test_a_report_without_the_paper_hooks_has_no_findings(tiny_sweep, tiny_report, tmp_path):
    """The generic report holds no paper claims; ``oopgis analyze`` passes the paper's hooks."""
    bare = build_report(tiny_sweep, tmp_path / "bare", models=ModelOptions(max_rows=100))
    meta = json.loads((bare / "report.json").read_text(encoding="utf-8"))
    assert "findings" not in meta["tables"] and not (bare / "tables" / "findings.csv").exists()
    assert "Paper findings" not in (bare / "report.html").read_text(encoding="utf-8")
    assert "findings" in json.loads((tiny_report / "report.json").read_text())["tables"]


def test_report_replaces_an_earlier_report_and_json(tiny_sweep, tiny_report, capsys):
    code = main(["analyze", str(tiny_sweep), "--out", str(tiny_report), "--json",
                 "--max-rows", "100", "--log-cost"])  # fmt: skip
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert Path(out["report"]).is_file() and out["figures"]
    meta = json.loads((tiny_report / "report.json").read_text())
    assert meta["options"]["log"] is True
    assert meta["models"]["tiny-strauss-false"]["regression"]["response"] == "log(cost)"


def _one_line_error(capsys, argv, pattern):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("oopgis: error: ") and err.count("\n") == 1, err
    assert re.search(pattern, err), err


def test_bad_inputs_exit_2_with_one_line(tmp_path, tiny_sweep, capsys):
    _one_line_error(capsys, ["analyze", str(tmp_path / "nope"), "--out", str(tmp_path / "r")],
                    "not a directory")  # fmt: skip
    plain = tmp_path / "plain"
    plain.mkdir()
    (plain / "x.txt").write_text("x")
    _one_line_error(capsys, ["analyze", str(plain), "--out", str(tmp_path / "r")],
                    "not an oopgis sweep")  # fmt: skip
    _one_line_error(capsys, ["analyze", str(tiny_sweep), "--out", str(plain)],
                    "not an oopgis report")  # fmt: skip
    design = tmp_path / "one.toml"
    design.write_text(ONE_CELL)
    one = tmp_path / "one"
    run_sweep(design, one, execution=Execution(backend="serial"))
    _one_line_error(capsys, ["analyze", str(one), "--out", str(tmp_path / "r")],
                    "needs at least one predictor that varies")  # fmt: skip
    assert not (tmp_path / "r").exists()
    with pytest.raises(AnalysisError):
        build_report([], tmp_path / "r")


def test_ecdf_axis_is_cut_under_a_long_tail_and_says_so():
    from oopgis.analysis.figures import ecdfs

    rng = np.random.default_rng(0)
    body = {"a": rng.normal(100, 5, 5000), "b": rng.normal(104, 6, 5000)}
    tail = {**body, "c": np.r_[rng.normal(102, 5, 4990), np.full(10, 600.0)]}
    fig = ecdfs(tail)
    ax = fig.axes[0]
    q = np.quantile(np.concatenate(list(tail.values())), 0.999)
    assert ax.get_xlim()[1] < 200 and ax.get_xlim()[1] == pytest.approx(q, rel=0.05)
    beyond = int((np.concatenate(list(tail.values())) > q).sum())  # the 10 far ones and a few
    assert 10 <= beyond <= 16 and f"{beyond} of 15000 beyond, up to 600" in ax.get_xlabel()
    plain = ecdfs(body).axes[0]  # no long tail: the whole range, no note
    assert plain.get_xlabel() == "traversal cost C"
    assert plain.get_xlim()[1] > max(x.max() for x in body.values())
