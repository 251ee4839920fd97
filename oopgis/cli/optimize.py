"""``oopgis optimize``: search the placement that maximises the navigator's cost, certified."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from . import network_options
from ._common import (
    Progress,
    add_pattern_options,
    add_progress_option,
    json_default,
    note,
    pattern_parameters,
    release_notes,
    sensor_from,
)

__all__ = ["add_parser", "run"]

#: The count keywords passed to the problem as fixed.
_COUNTS = ("n", "n_true", "n_false", "true_share")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``oopgis optimize`` to the top-level subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``oopgis`` command's subparsers.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    p = subparsers.add_parser(
        "optimize",
        help="search the obstacle placement that maximises the navigator's RD cost",
        description=(
            "Search a point-process family's parameters (--search d=0.5:15 gamma=0:1) or the "
            "centres themselves (--placement free) for the placement that maximises the RD "
            "navigator's cost, with optuna (batches, successive halving over replications, "
            "resumable --storage), then certify the best on fresh common replications: "
            "95%% paired bootstrap intervals, the difference to the runner-up and to the "
            "uniform placement of the same counts."
        ),
    )
    g = add_pattern_options(p)
    g.add_argument("--radius", type=float, default=None, help="disk radius (default: 4.5)")
    g.add_argument("--cost", type=float, default=None, help="disambiguation cost (default: 5)")
    g.add_argument("--true-beta", default="6,2", metavar="A,B", help="true marks (6,2)")
    g.add_argument("--false-beta", default="2,6", metavar="A,B", help="false marks (2,6)")
    network_options.add_lattice_options(p)
    rn = p.add_argument_group("real network (instead of the lattice)")
    network_options.add_source_options(rn)
    rn.add_argument(
        "--scenario",
        type=Path,
        metavar="NAME_OR_FILE",
        help="a shipped case study by name (e.g. aguascalientes) or a scenario file",
    )
    network_options.add_endpoint_and_window_options(rn)
    _add_search_options(p)
    _add_output_options(p)
    p.set_defaults(func=run)
    return p


def _add_search_options(p: argparse.ArgumentParser) -> None:
    s = p.add_argument_group("search")
    s.add_argument(
        "--placement",
        choices=("pattern", "free"),
        default="pattern",
        help="search --pattern's parameters (default), or place the --n centres directly "
        "(free; compared with the best of a --search of --pattern when given)",
    )
    s.add_argument(
        "--search",
        nargs="+",
        default=None,
        metavar="NAME=LOW:HIGH",
        help="searched parameters and ranges, e.g. d=0.5:15 gamma=0:1 (':log' for a log scale)",
    )
    s.add_argument(
        "--objective",
        default="mean",
        help="mean (RD cost over reached runs; default), qNN (a quantile, e.g. q90), regret "
        "(RD minus clairvoyant cost), unreachable (share of runs)",
    )
    s.add_argument("--trials", type=int, default=100, help="candidates to evaluate (100)")
    s.add_argument("--batch", type=int, default=8, help="candidates asked at once (8)")
    s.add_argument("--min-reps", type=int, default=4, help="first rung's replications (4)")
    s.add_argument("--max-reps", type=int, default=36, help="a complete candidate's reps (36)")
    s.add_argument("--reduction-factor", type=int, default=3, help="successive halving eta (3)")
    s.add_argument("--sampler", default="tpe", choices=("tpe", "random", "cmaes"))
    s.add_argument("--startup", type=int, default=16, help="random candidates first (16)")
    s.add_argument("--storage", type=Path, metavar="FILE", help="SQLite study (resumable)")
    s.add_argument("--study-name", default="oopgis", help="study name in --storage")
    s.add_argument("--top", type=int, default=5, help="candidates re-evaluated (5)")
    s.add_argument("--certify-reps", type=int, default=200, help="fresh replications (200)")
    s.add_argument("--free-reps", type=int, default=16, help="free: search replications (16)")
    s.add_argument("--free-spots", type=int, default=120, help="free: greedy spots (120)")
    s.add_argument("--free-sweeps", type=int, default=2, help="free: local-move sweeps (2)")
    s.add_argument(
        "--free-start",
        choices=("greedy", "pattern"),
        default="greedy",
        help="free: start the local moves from greedy insertion (default) or from the best of "
        "16 realizations of the certified best pattern (needs --search)",
    )
    s.add_argument("--penalty-factor", type=float, default=0.5, help="RD's risk factor (0.5)")
    s.add_argument("--seed", type=int, default=0, help="root seed (default: 0)")
    s.add_argument("--workers", type=int, default=1, help="processes (the result is the same)")
    s.add_argument(
        "--backend",
        choices=("processes", "dask"),
        default="processes",
        help="local processes (default; --workers 1 runs in this process) or Dask distributed "
        "(a LocalCluster of --workers, or --scheduler)",
    )
    s.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="a running Dask scheduler")


def _add_output_options(p: argparse.ArgumentParser) -> None:
    o = p.add_argument_group("output")
    o.add_argument("--trace", type=Path, help="search trace, .csv or .json")
    o.add_argument("--figure", type=Path, help="PNG of the explored surface")
    o.add_argument("--out", type=Path, help="GeoPackage of the best placement's worst case")
    o.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    add_progress_option(o, "progress on stderr (default: a bar on terminals)")


# -- run -------------------------------------------------------------------------------------------


def _check_outputs(args: argparse.Namespace) -> None:
    from .._files import check_writable

    inputs = network_options.input_files(args)
    for name, suffixes in (("trace", (".csv", ".json")), ("figure", (".png",)),
                           ("out", (".gpkg",))):  # fmt: skip
        path = getattr(args, name)
        if path is not None:
            check_writable(path, suffixes=suffixes, inputs=inputs)
    if args.storage is not None and args.storage.suffix not in (".db", ".sqlite", ".sqlite3"):
        msg = f"--storage {str(args.storage)!r} must be a SQLite file (.db, .sqlite, .sqlite3)"
        raise InvalidParameterError(msg)
    if args.storage is not None:  # an existing study is resumed; its folder must be writable
        check_writable(args.storage, suffixes=(".db", ".sqlite", ".sqlite3"), inputs=inputs)
        from ..optimize.storage import check_storage

        check_storage(args.storage)  # not an oopgis study, damaged, read-only or in use
    if args.seed < 0:
        msg = f"--seed must be >= 0, got {args.seed}"
        raise InvalidParameterError(msg)
    for name in ("trials", "batch", "top", "certify_reps", "workers", "free_reps"):
        if getattr(args, name) < 1:
            msg = f"--{name.replace('_', '-')} must be >= 1, got {getattr(args, name)}"
            raise InvalidParameterError(msg)


def _problem(args: argparse.Namespace) -> Any:
    """Build the scenario and the problem the options describe."""
    from ..optimize import Problem

    sensor = sensor_from(args)
    ns = argparse.Namespace(**vars(args))
    ns.placement = None  # route's named placements of a case study are not used here
    ns.given = frozenset(getattr(args, "given", ())) - {"placement"}  # here: pattern or free
    scenario, _, snaps = network_options.scenario_from_args(ns, sensor)
    for role, snap in zip(("source", "target"), snaps, strict=False):
        note(snap.describe(role))
    if args.pattern is None:
        msg = "give --pattern (the family searched; with --placement free, the one compared)"
        raise InvalidParameterError(msg)
    fixed: dict[str, Any] = {k: getattr(args, k) for k in _COUNTS if getattr(args, k) is not None}
    given = {k: getattr(args, k) for k in pattern_parameters() if getattr(args, k) is not None}
    fixed.update(given)
    fixed["mode"] = args.composition
    return Problem(scenario, args.pattern, fixed, objective=args.objective, seed=args.seed)


def run(args: argparse.Namespace) -> int:
    """Run ``oopgis optimize``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        The exit code (0).
    """
    from ..optimize import parse_objective, parse_search

    _check_outputs(args)
    parse_objective(args.objective)
    problem = _problem(args)
    space = None
    if args.search is not None:
        space = parse_search(args.pattern, args.search)
        clash = sorted(set(space.names) & set(problem.fixed))
        if clash:
            msg = f"{', '.join(clash)} is both searched and fixed; drop --{clash[0]} or its range"
            raise InvalidParameterError(msg)
    elif args.placement == "pattern":
        msg = "give --search NAME=LOW:HIGH ... (e.g. --search d=0.5:15 gamma=0:1)"
        raise InvalidParameterError(msg)
    if args.placement == "free":
        _free_count(args, problem)
    result: dict[str, Any] = {"problem": problem.describe()}
    search = cert = None
    if space is not None:
        search, cert = _pattern_search(args, problem, space)
        result["search"] = _search_info(search)
        result["certificate"] = cert.to_dict()
    if args.placement == "free":
        result["free"], rows, centres = _free(args, problem, cert)
        best: tuple[Any, ...] = ("free", centres, result["free"]["search"]["n_true"])
        best_rows = rows
    elif cert is not None:
        best, best_rows = ("pattern", cert.best["params"]), cert.rows["best"]
    else:  # not reached: a pattern placement needs --search, checked above
        msg = "nothing was optimised"
        raise InvalidParameterError(msg)
    result["navigator"] = _navigator(problem, best_rows, best, result)
    worst = _worst(args, problem, best, best_rows, result) if args.out is not None else None
    from .._files import committed_together

    with committed_together():  # every output or none (a failure, Ctrl-C)
        _write_outputs(args, search, cert, space, worst)
    if args.json:
        print(json.dumps(result, default=json_default))
    else:
        _print_human(result, problem.scenario.network.unit)
    return 0


def _pattern_search(args: argparse.Namespace, problem: Any, space: Any) -> tuple[Any, Any]:
    from ..optimize import SearchSettings, certify, run_search

    release_notes()  # the inputs are checked: the snap lines come before the search
    bar = Progress(args.progress, desc="optimize", unit="candidate", total=args.trials)
    try:
        settings = SearchSettings(
            n_trials=args.trials, batch=args.batch, min_reps=args.min_reps,
            max_reps=args.max_reps, reduction_factor=args.reduction_factor,
            sampler=args.sampler, startup=args.startup,
        )  # fmt: skip
        search = run_search(problem, space, settings=settings, storage=args.storage,
                            study_name=args.study_name, execution=_execution(args),
                            progress=bar)  # fmt: skip
    finally:
        bar.close()
    top = search.top(args.top)
    cert = certify(problem, top, reps=args.certify_reps, execution=_execution(args))
    return search, cert


def _execution(args: argparse.Namespace) -> Any:
    """Return the :class:`~oopgis.experiment.backends.Execution` of the command's options."""
    from ..experiment import Execution

    return Execution(backend=args.backend, workers=args.workers, scheduler=args.scheduler)


def _search_info(search: Any) -> dict[str, Any]:
    states = search.trace["state"].value_counts().to_dict()
    return {
        **search.settings,
        "evaluations": search.evaluations,
        "states": {str(k): int(v) for k, v in states.items()},
        "replications": search.replications,
        "abandoned": search.abandoned,
        "seconds": search.seconds,
        "evaluations_per_second": search.evaluations / max(search.seconds, 1e-9),
    }


def _free_count(args: argparse.Namespace, problem: Any) -> tuple[int, int]:
    """Return the free placement's ``(n, n_true)`` from the counts (refused before any work)."""
    if args.free_start == "pattern":
        if args.search is None:
            msg = "--free-start pattern starts from the best pattern found: give --search"
            raise InvalidParameterError(msg)
        return 0, 0  # the pattern's realization decides
    n = problem.fixed.get("n")
    if n is None:
        n = (problem.fixed.get("n_true") or 0) + (problem.fixed.get("n_false") or 0)
    if not n:
        msg = "--placement free needs the obstacle count: --n, or --n-true/--n-false"
        raise InvalidParameterError(msg)
    return int(n), _free_n_true(problem, int(n))


def _free(args: argparse.Namespace, problem: Any, cert: Any) -> tuple[dict[str, Any], Any, Any]:
    from ..optimize import FreeMoves, certify_placement, optimize_free, pattern_start

    n, n_true = _free_count(args, problem)
    start = None
    if args.free_start == "pattern":
        start, n_true = pattern_start(problem, cert.best["params"], reps=args.free_reps)
        n = len(start)
    fr = optimize_free(
        problem, n=n, n_true=n_true, reps=args.free_reps,
        moves=FreeMoves(spots=args.free_spots, sweeps=args.free_sweeps), start=start,
        execution=_execution(args),
    )  # fmt: skip
    against = cert.rows["best"] if cert is not None else None
    out = certify_placement(problem, fr.centres, n_true, reps=args.certify_reps,
                            against=against, execution=_execution(args))  # fmt: skip
    info = {"search": fr.to_dict(), "certified": out["placement"], "vs_best_pattern": out["vs"],
            "start": args.free_start}  # fmt: skip
    return info, out["rows"], fr.centres


def _free_n_true(problem: Any, n: int) -> int:
    f = problem.fixed
    if f.get("n_true") is not None:
        return int(f["n_true"])
    if f.get("n_false") is not None and f.get("n") is not None:
        return n - int(f["n_false"])
    share = f.get("true_share")
    return int(0.5 * n + 0.5) if share is None else int(share * n + 0.5)


def _navigator(problem: Any, rows: Any, best: tuple, result: dict[str, Any]) -> dict[str, Any]:
    from ..optimize import navigator_regret

    if best[0] == "free":
        return navigator_regret(problem, rows, centres=best[1], n_true=best[2])
    return navigator_regret(problem, rows, params=best[1])


def _worst(
    args: argparse.Namespace, problem: Any, best: tuple, rows: Any, result: dict[str, Any]
) -> dict[str, Any]:
    """Traverse the best placement's worst replication: what ``--out`` writes."""
    import numpy as np

    from ..optimize.evaluate import column, crn_field, rep_streams

    reached = column(rows, "reached") > 0.5
    cost = np.where(reached, column(rows, "cost"), -np.inf)
    rep = int(np.argmax(cost)) if reached.any() else 0
    if best[0] == "free":
        field = crn_field(problem.scenario, best[1], best[2], rep_streams(problem.seed, 1, rep))
    else:
        field, _ = problem.realize(best[1], 1, rep)
    trav = problem.traverse(field)
    run = {"command": "optimize", "placement": best[0], "pattern": problem.pattern,
           "params": json.dumps(best[1] if best[0] == "pattern" else "free"),
           "worst_rep": rep, "rng": "SeedSequence(seed, spawn_key=(1, rep, stream))",
           "objective": problem.objective, "seed": problem.seed}  # fmt: skip
    result["worst_case"] = {"rep": rep, "cost": trav.cost, "status": trav.status,
                            "out": str(args.out)}  # fmt: skip
    return {"network": problem.scenario.network, "field": field, "traversal": trav,
            "window": problem.scenario.window, "run": run}  # fmt: skip


def _write_outputs(
    args: argparse.Namespace, search: Any, cert: Any, space: Any, worst: dict[str, Any] | None
) -> None:
    """Write ``--trace``, ``--figure`` and ``--out`` once everything is computed, together.

    Each is written to a temporary next to it and moved into place only when all are
    written: a failure or Ctrl-C before that leaves no output (and no earlier file replaced).
    """
    import contextlib

    from .. import io
    from .._files import atomic_path, write_fault

    wanted = {"trace": args.trace if search is not None else None,
              "figure": args.figure if search is not None else None,
              "out": args.out if worst is not None else None}  # fmt: skip
    current = ""
    with contextlib.ExitStack() as stack:
        tmp = {k: stack.enter_context(atomic_path(v)) for k, v in wanted.items() if v}
        try:
            if "trace" in tmp:
                current = "trace"
                _write_trace(tmp["trace"], search.trace)
            if "figure" in tmp:
                current = "figure"
                _plot_surface(search, cert, space, tmp["figure"])
            if "out" in tmp:
                current = "out"
                assert worst is not None
                io.write_gpkg(tmp["out"], **worst)
        except Exception as exc:  # a full disk, a read-only folder: named here, not by another
            dest = wanted.get(current)
            fault = write_fault(exc, dest) if dest is not None else None
            if fault is None:
                raise
            raise fault from None


def _write_trace(path: Path, trace: Any) -> None:
    if path.suffix == ".csv":
        path.write_bytes(trace.to_csv(index=False).encode())
    else:
        path.write_bytes(trace.to_json(orient="records", indent=1).encode())


def _plot_surface(search: Any, cert: Any, space: Any, path: Path) -> None:
    """Plot the objective over the first two searched parameters, trials marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plot import save_png

    tr = search.trace
    seen = tr[tr["state"].isin(["COMPLETE", "PRUNED"])].dropna(subset=["value"])
    done = tr[tr["state"] == "COMPLETE"].dropna(subset=["value"])
    pruned = tr[tr["state"] == "PRUNED"]
    names = space.names
    fig, ax = plt.subplots(figsize=(7.0, 5.6), layout="constrained")
    best = cert.best["params"]
    over = "over all runs" if cert.objective == "unreachable" else "over reached runs"
    label = f"{search.settings['space']['pattern']}: RD cost, {cert.objective} {over}"
    if len(names) >= 2:
        x, y = names[0], names[1]
        if len(seen) >= 4:
            cs = ax.tricontourf(seen[x], seen[y], seen["value"], levels=14, cmap="viridis")
            fig.colorbar(cs, ax=ax, label=f"{cert.objective}: each trial's last estimate")
        ax.scatter(pruned[x], pruned[y], s=10, c="0.55", marker="x", label="pruned")
        ax.scatter(done[x], done[y], s=22, c="white", edgecolors="k", linewidths=0.6,
                   label=f"complete ({search.settings['schedule'][-1]} reps)")  # fmt: skip
        ax.scatter([best[x]], [best[y]], s=160, marker="*", c="red", edgecolors="k",
                   label="certified best", zorder=5)  # fmt: skip
        rx, ry = space.ranges[0], space.ranges[1]
        ax.set_xlim(rx.low - 0.03 * (rx.high - rx.low), rx.high + 0.03 * (rx.high - rx.low))
        ax.set_ylim(ry.low - 0.03 * (ry.high - ry.low), ry.high + 0.03 * (ry.high - ry.low))
        ax.set_xlabel(x)
        ax.set_ylabel(y)
    else:
        x = names[0]
        ax.scatter(pruned[x], pruned["value"], s=10, c="0.55", marker="x", label="pruned")
        ax.scatter(done[x], done["value"], s=22, c="C0", label="complete")
        ax.axvline(best[x], color="red", label="certified best")
        ax.set_xlabel(x)
        ax.set_ylabel(cert.objective)
    ax.set_title(f"{label}; {search.evaluations} candidates (pruned: fewer reps)", fontsize=10)
    # below the axes: the optimum often lies in a corner of the range
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, fontsize=8, frameon=False)
    save_png(fig, path)
    plt.close(fig)


def _fmt_int(d: dict[str, Any], unit: str = "") -> str:
    lo, hi = d["interval"]
    u = f" {unit}" if unit else ""
    return f"{d['value']:.3f}{u} (95% [{lo:.3f}, {hi:.3f}])"


def _print_human(result: dict[str, Any], unit: str) -> None:
    """Print the search, the certificate and the regrets; costs in the network's ``unit``."""
    cert = result.get("certificate")
    regret_unit = unit  # the regrets are costs whatever the objective
    if cert is not None and cert["objective"] == "unreachable":  # a share, not a cost
        unit = ""
    if cert is not None:
        s = result["search"]
        print(f"searched {s['evaluations']} candidates ({s['states']}) in {s['seconds']:.1f} s")
        b = cert["best"]
        print(f"best {b['params']}: {cert['objective']} {_fmt_int(b, unit)} over {cert['reps']} "
              f"fresh replications ({b['over']}, reached {b['reached_share']:.1%})")  # fmt: skip
        if cert["vs_runner_up"] is not None:
            print(f"  minus runner-up {cert['vs_runner_up']['other']}: "
                  f"{_fmt_int(cert['vs_runner_up'], unit)}")  # fmt: skip
        if cert["vs_uniform"] is not None:
            print(f"  minus uniform: {_fmt_int(cert['vs_uniform'], unit)}")
        for c in cert["candidates"]:
            if c is not b and c["params"] != b["params"]:
                print(f"  candidate {c['params']}: {_fmt_int(c, unit)}, reached "
                      f"{c['reached_share']:.1%}")  # fmt: skip
        print(f"  intervals: {cert['interval']}")
    free = result.get("free")
    if free is not None:
        print(f"free placement: {_fmt_int(free['certified'], unit)}")
        if free["vs_best_pattern"] is not None:
            print(f"  minus best pattern: {_fmt_int(free['vs_best_pattern'], unit)}")
    _print_navigator(result["navigator"], regret_unit)
    if "worst_case" in result:
        print(f"wrote {result['worst_case']['out']}")


def _print_navigator(nav: dict[str, Any], unit: str) -> None:
    """Print the navigator's side as ``--json`` has it: RD's regret over every other policy.

    The clairvoyant and the optimistic policies, then RD with each other penalty factor, each
    the mean of ``C_RD − C_other`` over the replications both reached, its interval and count.
    """
    print(f"navigator: RD with penalty factor {nav['rd_penalty_factor']:g}; regret = C_RD - "
          "C_other, mean over the replications both reached")  # fmt: skip
    for key, entry in nav.items():
        if not isinstance(entry, dict):
            continue
        name = key
        if key.startswith("rd_factor_"):
            name = f"RD with penalty factor {key.removeprefix('rd_factor_')}"
        print(f"RD regret over {name}: {_fmt_int(entry, unit)} over {entry['reps']} runs")
