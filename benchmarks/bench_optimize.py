"""Placement search: the issue's acceptance runs, with evaluations per second and wall time.

Prints one JSON object with a section per run:

- ``strauss``: lattice, false-only n_F = 100, Strauss (d, gamma) over d in [0.5, 15], gamma in
  [0, 1], ``--trials`` candidates (300) for each of ``--seeds`` seeds (5); the certified best
  (top 5 re-evaluated on 200 fresh replications) and whether d in [6, 8] and gamma <= 0.1;
- ``matern``: lattice, false-only Matérn (mu = 10) over kappa in [2, 15], r0 in [2.5, 50];
- ``free20``, ``free50``: free placement of n false obstacles vs the best Strauss placement of
  the same n (a 150-candidate search), paired difference on 200 fresh replications;
- ``methods20`` (not in the default run): greedy insertion vs a start from the best Strauss
  realization, both followed by the same local moves, certified alike;
- ``aguascalientes``: the shipped street network, obstacles on the streets (Strauss d, gamma
  with 12 obstacles, half true; 60 candidates);
- ``workers``: the same 32-candidate study with 1 and 2 workers (identical trace or not).

Usage::

    python benchmarks/bench_optimize.py [--only strauss,matern] [--trials 300] [--seeds 5]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from oopgis.experiment import Execution
from oopgis.optimize import (
    FreeMoves,
    Problem,
    SearchSettings,
    certify,
    certify_placement,
    optimize_free,
    parse_search,
    pattern_start,
    run_search,
)
from oopgis.scenarios import load_scenario, paper_scenario

_FALSE = {"n_true": 0, "mode": "independent"}


def _search_and_certify(problem, ranges, trials, workers=1):
    space = parse_search(problem.pattern, ranges)
    res = run_search(
        problem,
        space,
        settings=SearchSettings(n_trials=trials),
        execution=Execution(workers=workers),
    )
    t0 = time.perf_counter()
    cert = certify(problem, res.top(5), execution=Execution(workers=workers), reps=200)
    return res, cert, time.perf_counter() - t0


def _summary(res, cert, cert_seconds):
    return {
        "evaluations": res.evaluations,
        "replications": res.replications,
        "search_seconds": round(res.seconds, 2),
        "evaluations_per_second": round(res.evaluations / res.seconds, 2),
        "certify_seconds": round(cert_seconds, 2),
        "best": cert.best,
        "vs_runner_up": cert.vs_runner_up,
        "vs_uniform": {k: v for k, v in (cert.vs_uniform or {}).items() if k != "uniform"},
    }


def strauss(trials, seeds):
    out = []
    for seed in range(seeds):
        pb = Problem(paper_scenario(), "strauss", {**_FALSE, "n_false": 100}, seed=seed)
        res, cert, cs = _search_and_certify(pb, ["d=0.5:15", "gamma=0:1"], trials)
        p = cert.best["params"]
        out.append({"seed": seed, "in_target": bool(6 <= p["d"] <= 8 and p["gamma"] <= 0.1),
                    **_summary(res, cert, cs)})  # fmt: skip
    return {"runs": out, "all_in_target": all(r["in_target"] for r in out)}


def matern(trials, seeds):
    out = []
    for seed in range(seeds):
        pb = Problem(paper_scenario(), "matern", {"true_share": 0.0, "mu": 10.0}, seed=seed)
        res, cert, cs = _search_and_certify(pb, ["kappa=2:15", "r0=2.5:50"], trials)
        out.append({"seed": seed, **_summary(res, cert, cs)})
    return {"runs": out}


def free(n, trials):
    pb = Problem(paper_scenario(), "strauss", {**_FALSE, "n_false": n}, seed=0)
    res, cert, cs = _search_and_certify(pb, ["d=0.5:15", "gamma=0:1"], trials)
    fr = optimize_free(pb, moves=FreeMoves(spots=120, sweeps=2), n=n, reps=16)
    out = certify_placement(pb, fr.centres, 0, reps=200, against=cert.rows["best"])
    return {
        "strauss": _summary(res, cert, cs),
        "free_search": {k: v for k, v in fr.to_dict().items() if k != "centres"},
        "free_certified": out["placement"],
        "free_minus_best_strauss": out["vs"],
    }


def free_methods(n, trials):
    """Greedy insertion + moves vs the best Strauss realization + moves, same budget of moves."""
    pb = Problem(paper_scenario(), "strauss", {**_FALSE, "n_false": n}, seed=1)
    res, cert, _ = _search_and_certify(pb, ["d=0.5:15", "gamma=0:1"], trials)
    out = {"best_strauss": cert.best}
    for method in ("greedy", "pattern"):
        start = None
        if method == "pattern":
            start, _ = pattern_start(pb, cert.best["params"], reps=16)
        fr = optimize_free(pb, moves=FreeMoves(spots=120, sweeps=2), n=n, reps=16, start=start)
        c = certify_placement(pb, fr.centres, 0, reps=200, against=cert.rows["best"])
        out[method] = {"seconds": round(fr.seconds, 2), "evaluations": fr.evaluations,
                       "search_value": fr.value, "certified": c["placement"],
                       "minus_best_strauss": c["vs"]}  # fmt: skip
    return out


def aguascalientes(trials):
    sc = load_scenario("aguascalientes").scenario
    pb = Problem(sc, "strauss", {"n": 12, "n_true": 6}, seed=0)
    res, cert, cs = _search_and_certify(pb, ["d=0:400", "gamma=0:1"], trials)
    return {"scenario": sc.name, "window": type(sc.window).__name__, **_summary(res, cert, cs)}


def workers():
    pb = Problem(paper_scenario(), "strauss", {**_FALSE, "n_false": 100}, seed=11)
    space = parse_search("strauss", ["d=0.5:15", "gamma=0:1"])
    runs = {}
    for w in (1, 2):
        r = run_search(
            pb, space, settings=SearchSettings(n_trials=32), execution=Execution(workers=w)
        )
        runs[w] = r
    cols = ["number", "state", "d", "gamma", "value", "reps"]
    same = runs[1].trace[cols].equals(runs[2].trace[cols])
    return {"identical": bool(same), "seconds": {w: round(r.seconds, 2) for w, r in runs.items()},
            "best": runs[1].top(1)}  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="strauss,matern,free20,free50,aguascalientes,workers")
    ap.add_argument("--trials", type=int, default=300)
    ap.add_argument("--seeds", type=int, default=5)
    args = ap.parse_args()
    t0 = time.perf_counter()
    result: dict = {}
    for name in args.only.split(","):
        t = time.perf_counter()
        if name == "strauss":
            result[name] = strauss(args.trials, args.seeds)
        elif name == "matern":
            result[name] = matern(args.trials, min(args.seeds, 3))
        elif name in ("free20", "free50"):
            result[name] = free(int(name[4:]), 150)
        elif name.startswith("methods"):
            result[name] = free_methods(int(name[7:]), 150)
        elif name == "aguascalientes":
            result[name] = aguascalientes(60)
        elif name == "workers":
            result[name] = workers()
        result[name]["wall_seconds"] = round(time.perf_counter() - t, 2)
    result["wall_seconds"] = round(time.perf_counter() - t0, 2)
    print(json.dumps(result, default=lambda v: v.item() if isinstance(v, np.generic) else str(v)))


if __name__ == "__main__":
    main()
