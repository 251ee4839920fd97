"""``oopgis optimize``: the search, its certificate, its outputs and its one-line errors."""

from __future__ import annotations

import json

import geopandas as gpd
import pandas as pd
import pytest

from oopgis import io
from oopgis.cli import main

SMALL = ["--trials", "16", "--batch", "8", "--min-reps", "2", "--max-reps", "6",
         "--startup", "8", "--top", "3", "--certify-reps", "20"]  # fmt: skip
STRAUSS = ["optimize", "--pattern", "strauss", "--n-true", "0", "--n-false", "30",
           "--composition", "independent", "--search", "d=0.5:15", "gamma=0:1"]  # fmt: skip


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_trace_figure_and_worst_case(capsys, tmp_path):
    trace, fig, gpkg = tmp_path / "t.csv", tmp_path / "s.png", tmp_path / "w.gpkg"
    code, out, err = run(capsys, *STRAUSS, *SMALL, "--json", "--trace", str(trace),
                         "--figure", str(fig), "--out", str(gpkg), "--seed", "4")  # fmt: skip
    assert code == 0, err
    res = json.loads(out)
    cert = res["certificate"]
    assert cert["reps"] == 20 and len(cert["candidates"]) == 3
    assert set(cert["best"]["params"]) == {"d", "gamma"}
    lo, hi = cert["best"]["interval"]
    assert lo <= cert["best"]["value"] <= hi
    assert cert["vs_uniform"]["other"].startswith("uniform")
    assert res["search"]["evaluations"] == 16 and res["problem"]["seed"] == 4
    assert res["navigator"]["clairvoyant"]["value"] == pytest.approx(
        cert["best"]["value"] - 99.0
    )  # false only: the clairvoyant walks 99
    tab = pd.read_csv(trace)
    assert len(tab) == 16 and {"d", "gamma", "state", "value", "reps"} <= set(tab.columns)
    assert fig.stat().st_size > 10_000
    assert {"obstacles", "route", "run"} <= set(io.read_layers(gpkg))
    field = io.read_obstacles(gpkg)
    assert len(field) == 30 and field.n_true == 0
    route = gpd.read_file(gpkg, layer="route")
    assert route["cost"].iloc[0] == pytest.approx(res["worst_case"]["cost"])
    assert res["worst_case"]["cost"] >= cert["best"]["value"]  # the worst of the 20


def test_human_output_and_resume(capsys, tmp_path):
    db = tmp_path / "study.db"
    code, out, _ = run(capsys, *STRAUSS, *SMALL, "--storage", str(db))
    assert code == 0
    assert "best {'d':" in out and "minus uniform" in out and "RD regret over" in out
    more = [*SMALL]
    more[1] = "24"
    code, out, _ = run(capsys, *STRAUSS, *more, "--storage", str(db), "--json")
    res = json.loads(out)
    assert res["search"]["evaluations"] == 24
    # only the 8 new candidates ran: at most 8 x 6 replications
    assert res["search"]["replications"] <= 48


def test_human_output_shows_the_navigator_side_the_json_has(capsys):
    argv = [*STRAUSS, *SMALL, "--seed", "4", "--progress", "none"]
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    res = json.loads(out)
    code, text, err = run(capsys, *argv)
    assert code == 0, err
    nav = res["navigator"]
    assert f"navigator: RD with penalty factor {nav['rd_penalty_factor']:g}" in text
    names = {"clairvoyant": "clairvoyant", "optimistic": "optimistic"}
    names |= {k: f"RD with penalty factor {k.removeprefix('rd_factor_')}"
              for k in nav if k.startswith("rd_factor_")}  # fmt: skip
    assert {"rd_factor_0.25", "rd_factor_1", "rd_factor_2"} <= set(names)
    for key, name in names.items():
        e = nav[key]
        lo, hi = e["interval"]
        line = next(ln for ln in text.splitlines() if ln.startswith(f"RD regret over {name}:"))
        assert f"{e['value']:.3f}" in line and f"[{lo:.3f}, {hi:.3f}]" in line
        assert f"over {e['reps']} runs" in line
    cert = res["certificate"]
    assert f"intervals: {cert['interval']}" in text
    others = [c for c in cert["candidates"] if c["params"] != cert["best"]["params"]]
    assert others and all(f"candidate {c['params']}" in text for c in others)


def test_free_placement_against_the_best_strauss(capsys):
    code, out, err = run(capsys, *STRAUSS, *SMALL, "--placement", "free", "--free-spots", "40",
                         "--free-reps", "4", "--free-sweeps", "1", "--json")  # fmt: skip
    assert code == 0, err
    free = json.loads(out)["free"]
    assert len(free["search"]["centres"]) == 30
    vs = free["vs_best_pattern"]
    assert vs["interval"][0] <= vs["value"] <= vs["interval"][1]


def test_on_the_aguascalientes_streets(capsys):
    code, out, err = run(capsys, "optimize", "--scenario", "aguascalientes", "--pattern",
                         "strauss", "--n", "8", "--n-true", "4", "--search", "d=0:400",
                         "gamma=0:1", *SMALL, "--json")  # fmt: skip
    assert code == 0, err
    res = json.loads(out)
    assert res["problem"]["scenario"] == "aguascalientes-downtown"
    assert "snapped" in err
    assert 0 <= res["certificate"]["best"]["params"]["d"] <= 400


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--search", "d=0.5:15", "gamma=0:3"], "gamma must be <= 1"),
        (["--objective", "max"], "unknown objective"),
        (["--d", "5"], "d is both searched and fixed"),
        (["--storage", "study.txt"], "must be a SQLite file"),
        (["--trace", "t.xlsx"], "t.xlsx"),
        (["--seed", "-1"], "--seed must be >= 0"),
        (["--trials", "0"], "--trials must be >= 1"),
        (["--certify-reps", "0"], "--certify-reps must be >= 1"),
    ],
)
def test_errors_are_one_line(capsys, tmp_path, monkeypatch, extra, match):
    monkeypatch.chdir(tmp_path)
    base = STRAUSS[: STRAUSS.index("--search")] if "--search" in extra else STRAUSS  # once
    code, out, err = run(capsys, *base, *extra)
    assert code == 2
    assert err.startswith("oopgis: error:") and len(err.strip().splitlines()) == 1, err
    assert match in err
    assert not any(tmp_path.iterdir())  # nothing written


def test_search_is_required_for_a_pattern(capsys):
    code, _, err = run(capsys, "optimize", "--pattern", "strauss", "--n-false", "10")
    assert code == 2 and "give --search" in err
    code, _, err = run(capsys, "optimize", "--search", "d=1:5")
    assert code == 2 and "give --pattern" in err


def test_free_placement_from_the_best_pattern(capsys):
    code, out, err = run(capsys, *STRAUSS, *SMALL, "--placement", "free", "--free-start",
                         "pattern", "--free-reps", "4", "--free-sweeps", "1", "--json")  # fmt: skip
    assert code == 0, err
    free = json.loads(out)["free"]
    assert free["start"] == "pattern" and len(free["search"]["centres"]) == 30
    code, _, err = run(capsys, "optimize", "--pattern", "strauss", "--placement", "free",
                       "--free-start", "pattern")  # fmt: skip
    assert code == 2 and "give --search" in err
    code, _, err = run(capsys, "optimize", "--pattern", "matern", "--placement", "free")
    assert code == 2 and "needs the obstacle count" in err


def test_the_cmaes_sampler_searches_and_repeats(capsys):
    """optuna's CMA-ES (the cmaes package): a search within the bounds, the same one twice."""
    argv = [*STRAUSS, *SMALL, "--sampler", "cmaes", "--json", "--seed", "3"]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    res = json.loads(out)
    best = res["certificate"]["best"]["params"]
    assert 0.5 <= best["d"] <= 15 and 0 <= best["gamma"] <= 1
    assert res["search"]["evaluations"] == 16
    code, again, err = run(capsys, *argv)
    assert code == 0, err
    assert json.loads(again)["certificate"] == res["certificate"]
