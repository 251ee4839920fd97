"""``oopgis compare``: several placements on one scenario with common random numbers."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from ._common import (
    Progress,
    add_progress_option,
    json_default,
    note,
    pair,
    release_notes,
    same_file,
)
from .run_options import MAX_REPS

__all__ = ["add_parser", "run"]

#: Suffixes of ``--table``.
_TABLE_SUFFIXES = (".csv", ".json", ".parquet")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``oopgis compare`` to the top-level subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``oopgis`` command's subparsers.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    c = subparsers.add_parser(
        "compare",
        help="compare obstacle placements on one network (same endpoints, common random numbers)",
        description=(
            "Run several placements on the same network, endpoints, window and obstacle "
            "defaults, replicate r of every placement drawing from the same seeded streams "
            "(common random numbers), and tabulate cost, length, disambiguation cost, N_dis "
            "and the reached share; with --reps, means over reached runs with 95%% intervals "
            "inside each quantity's support (bootstrap percentile for costs and length, exact "
            "Poisson for N_dis, Wilson for the share) and the paired difference to the first "
            "placement (Student t). Placements come from a "
            "scenario or compare file (--scenario, --placements) and/or --pattern specs; "
            "without --scenario they run on the paper's lattice."
        ),
    )
    s = c.add_argument_group("placements")
    s.add_argument(
        "--scenario",
        type=Path,
        metavar="NAME_OR_FILE",
        help="a shipped scenario or compare file by name (see oopgis scenarios), e.g. "
        "aguascalientes-compare, or a scenario file (.toml); its [compare] table (if any) "
        "gives the placements, reps and seed; default: the paper's lattice",
    )
    s.add_argument(
        "--cache",
        type=Path,
        metavar="DIR",
        help="--scenario: cache the network its file source builds here (as oopgis route "
        "--cache: keyed by the file's bytes and the build options)",
    )
    s.add_argument(
        "--placements",
        metavar="NAME[,NAME...]",
        help="--scenario: the placements of the file to compare, in order (default: its "
        "[compare] placements, else all of them)",
    )
    s.add_argument(
        "--pattern",
        action="append",
        default=[],
        metavar="SPEC",
        help="a placement '[LABEL:]PATTERN key=value ...', repeatable, after those of "
        "--scenario; keys as build_composition takes them (n_true, n_false, n, true_share, "
        "mode, d, gamma, proposals, kappa, r0, sigma, mu), e.g. --pattern "
        "'regular:strauss n=12 n_true=6 d=250 gamma=0'; 'none' is the obstacle-free baseline",
    )
    s.add_argument("--radius", type=float, help="disk radius for every placement")
    s.add_argument("--cost", type=float, help="disambiguation cost for every placement")
    s.add_argument("--true-beta", metavar="A,B", help="Beta law of true marks (default 6,2)")
    s.add_argument("--false-beta", metavar="A,B", help="Beta law of false marks (default 2,6)")
    s.add_argument(
        "--sensor",
        type=Path,
        metavar="FILE.json",
        help="the Beta laws of true and false marks from a calibration (oopgis fit --calibrate "
        "--sensor-out FILE.json), for every placement, instead of --true-beta/--false-beta",
    )
    r = c.add_argument_group("runs")
    r.add_argument(
        "--policy",
        default="rd",
        choices=["rd", "optimistic", "clairvoyant"],
        help="traversal policy (default: rd)",
    )
    r.add_argument(
        "--reps",
        type=int,
        help="replicates per placement (default: the compare file's, else 1); replicate r "
        "of every placement uses the streams SeedSequence(seed, spawn_key=(r, k))",
    )
    r.add_argument("--seed", type=int, help="root seed (default: the file's, else 0)")
    add_progress_option(r, "progress on stderr (default: a bar on terminals)")
    _add_outputs(c)
    c.set_defaults(func=run)
    return c


def _add_outputs(c: argparse.ArgumentParser) -> None:
    """Add the output files and ``--json``."""
    o = c.add_argument_group("outputs (replicate 0 of each placement in the maps and layers)")
    o.add_argument(
        "--out",
        type=Path,
        metavar="FILE.gpkg",
        help="GeoPackage: shared network_edges, window, endpoints; per placement LABEL_obstacles, "
        "LABEL_route, LABEL_route_legs, LABEL_disambiguations; tables run, compare and "
        "compare_runs",
    )
    o.add_argument(
        "--png",
        type=Path,
        metavar="FILE",
        help="side-by-side maps, one panel per placement, same extent and scale "
        "(.png, .svg or .pdf)",
    )
    o.add_argument(
        "--html",
        type=Path,
        metavar="FILE.html",
        help="self-contained interactive map (Leaflet, no tile server needed), one layer "
        "group per placement",
    )
    o.add_argument(
        "--tiles",
        metavar="NAME_OR_URL",
        help="--html: background tiles (e.g. OpenStreetMap; needs the network; default none)",
    )
    o.add_argument(
        "--table", type=Path, metavar="FILE", help="the compare table (.csv, .json or .parquet)"
    )
    o.add_argument("--runs", type=Path, metavar="FILE", help="one row per run (.csv or .parquet)")
    o.add_argument("--json", action="store_true", help="print the table as JSON on stdout")


# -- run -------------------------------------------------------------------------------------------


def run(args: argparse.Namespace) -> int:
    """Run ``oopgis compare``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        The exit code (0).

    Raises
    ------
    oopgis.errors.OopgisError
        Bad options, scenarios or placements, unwritable outputs (checked before running).
    """
    from ..experiment.compare import compare_placements, unique_labels

    _check_outputs(args)
    scenario, placements, reps, seed, name, reference = _setup(args)
    chosen = unique_labels(placements)
    if len(chosen) < 2:
        msg = (
            f"compare needs at least two placements, got {len(placements)}: add --pattern "
            "specs or choose more --placements"
        )
        raise InvalidParameterError(msg)
    if reps > MAX_REPS:  # a file's reps too: every run's row is kept in memory
        msg = (
            f"--reps must be at most {MAX_REPS:,}, got {reps:,} (the rows are kept in memory; "
            "oopgis sweep streams any number of trials to disk)"
        )
        raise InvalidParameterError(msg)
    release_notes()
    progress = Progress(args.progress, desc="compare", unit="run", total=reps * len(placements))
    try:
        result = compare_placements(
            scenario, chosen, reps=reps, seed=seed, policy=args.policy, progress=progress
        )
    finally:
        progress.close()
    from .._files import committed_together

    with committed_together():  # every output or none (a failure, Ctrl-C)
        _write_outputs(args, scenario, result, name)
    if args.json:
        out = {**_json_result(result, name, reference), "sensor": _sensor_info(args, scenario)}
        text = json.dumps(out, default=json_default, allow_nan=False)
        print(text)
    else:
        _print_table(result, scenario.network.unit, name)
        if reference:
            items = ", ".join(f"{k} {v:g}" if isinstance(v, (int, float)) else f"{k} {v}"
                              for k, v in reference.items())  # fmt: skip
            print(f"reference figures of the file (to compare with, not computed): {items}")
        for option in ("out", "png", "html", "table", "runs"):
            if getattr(args, option) is not None:
                print(f"wrote {getattr(args, option)}")
    return 0


def _check_outputs(args: argparse.Namespace) -> None:
    """Refuse unwritable outputs, and bad numbers, before any work."""
    from .._files import check_writable
    from ..plot import FIGURE_SUFFIXES

    inputs = [(f"--{k}", getattr(args, k)) for k in ("scenario", "sensor")
              if getattr(args, k) is not None]  # fmt: skip
    if args.scenario is not None:  # and every file the scenario reads
        from ..scenarios.inputs import scenario_inputs

        inputs += scenario_inputs(args.scenario)
    for option, suffixes in (
        ("out", (".gpkg",)),
        ("png", FIGURE_SUFFIXES),
        ("html", (".html", ".htm")),
        ("table", _TABLE_SUFFIXES),
        ("runs", (".csv", ".parquet")),
    ):
        path = getattr(args, option)
        if path is not None:
            check_writable(path, suffixes=suffixes, inputs=inputs)
    if args.table is not None and args.runs is not None and same_file(args.table, args.runs):
        msg = f"--table and --runs are the same file {str(args.runs)!r}; give two files"
        raise InvalidParameterError(msg)
    if args.reps is not None and args.reps < 1:
        msg = f"--reps must be a positive integer, got {args.reps}"
        raise InvalidParameterError(msg)
    if args.seed is not None and args.seed < 0:
        msg = f"--seed must be a non-negative integer, got {args.seed}"
        raise InvalidParameterError(msg)
    if args.tiles is not None and args.html is None:
        msg = "--tiles is an option of --html; give --html FILE.html"
        raise InvalidParameterError(msg)


def _setup(args: argparse.Namespace) -> tuple[Any, list[Any], int, int, str, dict[str, Any]]:
    """Return the scenario, the placements, reps, seed, a name and the file's reference."""
    from ..experiment.compare import load_compare, parse_placement

    if args.scenario is None:
        for option, value in (("--placements", args.placements), ("--cache", args.cache)):
            if value is not None:
                msg = f"{option} is an option of --scenario (the paper's lattice is built in "
                msg += "milliseconds and has no placements of its own); give --scenario"
                raise InvalidParameterError(msg)
        from ..scenarios import paper_scenario

        scenario = paper_scenario()
        placements: list[Any] = []
        file_reps, file_seed, name = None, 0, "paper-lattice"
        reference: dict[str, Any] = {}
    else:
        spec = load_compare(args.scenario, network_cache=args.cache)
        for role, snap in zip(("source", "target"), spec.case.snaps, strict=True):
            note(snap.describe(role))  # where each endpoint landed
        scenario = spec.case.scenario
        placements = list(_chosen(spec, args.placements))
        file_reps, file_seed, name = spec.reps, spec.seed, spec.case.name
        reference = {**spec.case.reference, **spec.reference}
    scenario = _override(scenario, args)
    placements += [parse_placement(text, scenario.window) for text in args.pattern]
    reps = args.reps if args.reps is not None else (file_reps or 1)
    seed = args.seed if args.seed is not None else file_seed
    return scenario, placements, reps, seed, name, reference


def _chosen(spec: Any, names: str | None) -> list[Any]:
    """Return the ``--placements`` of a compare spec (default: its own)."""
    from ..experiment.compare import placement_from_spec

    if names is None:
        return list(spec.placements)
    case = spec.case
    out = []
    for name in (n.strip() for n in names.split(",")):
        if name not in case.placements:
            known = ", ".join(case.placements)
            msg = f"--placements: {name!r} is not in {case.path}; choose from {known}"
            raise InvalidParameterError(msg)
        out.append(placement_from_spec(name, case.placements[name], case.scenario.window))
    return out


def _override(scenario: Any, args: argparse.Namespace) -> Any:
    """Apply ``--radius``, ``--cost`` and the Beta laws to the scenario."""
    from ..obstacles import SensorModel

    changes: dict[str, Any] = {}
    for key in ("radius", "cost"):
        value = getattr(args, key)
        if value is not None:
            if not (math.isfinite(value) and (value > 0 if key == "radius" else value >= 0)):
                bound = "> 0" if key == "radius" else ">= 0"
                msg = f"--{key} must be a finite number {bound}, got {value}"
                raise InvalidParameterError(msg)
            changes[key] = value
    if args.sensor is not None:
        if args.true_beta is not None or args.false_beta is not None:
            msg = "--sensor gives the Beta laws: do not combine it with --true-beta/--false-beta"
            raise InvalidParameterError(msg)
        from ..sensor import read_sensor

        changes["sensor"] = read_sensor(args.sensor)
    elif args.true_beta is not None or args.false_beta is not None:
        sensor = scenario.sensor
        changes["sensor"] = SensorModel(
            true_beta=pair("--true-beta", args.true_beta) if args.true_beta else sensor.true_beta,
            false_beta=(
                pair("--false-beta", args.false_beta) if args.false_beta else sensor.false_beta
            ),
        )
    return dataclasses.replace(scenario, **changes) if changes else scenario


# -- outputs ---------------------------------------------------------------------------------------


def _run_info(args: argparse.Namespace, scenario: Any, result: Any, name: str) -> dict[str, Any]:
    """Return the items of the GeoPackage's ``run`` table."""
    return {
        "command": "compare",
        "scenario": name,
        "network": scenario.network.name,
        "placements": [p.label for p in result.placements],
        "patterns": [p.description for p in result.placements],
        "reference": result.placements[0].label,
        "radius": scenario.radius,
        "cost": scenario.cost,
        "sensor_file": None if args.sensor is None else str(args.sensor),
        "true_beta": list(scenario.sensor.true_beta),
        "false_beta": list(scenario.sensor.false_beta),
        "penalty_factor": scenario.penalty_factor,
        "policy": args.policy,
        "seed": result.seed,
        "reps": result.reps,
        "rng": "replicate r: SeedSequence(seed, spawn_key=(r, k)), k = 0 centres, 1 true "
        "marks, 2 false marks, 3 radii; shared by every placement",
        "layers_from": "replicate 0 of each placement",
        "unit": scenario.network.unit,
    }


def _write_outputs(args: argparse.Namespace, scenario: Any, result: Any, name: str) -> None:
    """Write the GeoPackage, the figure, the HTML map and the tables."""
    from .. import io

    runs = {label: (r.field, r.traversal) for label, r in result.first.items()}
    if args.out is not None:
        io.write_compare_gpkg(
            args.out,
            network=scenario.network,
            runs=runs,
            window=scenario.window,
            run=_run_info(args, scenario, result, name),
            tables={"compare": result.table, "compare_runs": result.runs},
        )
    if args.png is not None:
        from ..plot import plot_compare, save_figure

        panels = [(label, f, t) for label, (f, t) in runs.items()]
        fig = plot_compare(panels, scenario.network, window=scenario.window, title=name)
        save_figure(fig, args.png)
    if args.html is not None:
        from ..webmap import compare_map, save_html

        m = compare_map(scenario.network, runs, window=scenario.window, title=name,
                        tiles=args.tiles)  # fmt: skip
        save_html(m, args.html)
    if args.table is not None:
        _write_table(result.table, args.table)
    if args.runs is not None:
        io.write_table(result.runs, args.runs)


def _write_table(table: Any, path: Path) -> None:
    """Write the compare table as CSV, Parquet or JSON records, atomically."""
    from .. import io
    from .._files import write_bytes

    if path.suffix.lower() == ".json":
        text = json.dumps(_records(table), default=json_default, allow_nan=False, indent=1)
        write_bytes(path, (text + "\n").encode("utf-8"))
    else:
        io.write_table(table, path)


def _records(table: Any) -> list[dict[str, Any]]:
    """Return the table's rows as dicts, NaN as None (JSON has no NaN)."""
    rows = table.to_dict(orient="records")
    return [
        {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in r.items()}
        for r in rows
    ]


def _sensor_info(args: argparse.Namespace, scenario: Any) -> dict[str, Any]:
    """Return the Beta laws every placement used, and the ``--sensor`` file they came from."""
    return {
        "file": None if args.sensor is None else str(args.sensor),
        "true_beta": list(scenario.sensor.true_beta),
        "false_beta": list(scenario.sensor.false_beta),
    }


def _json_result(result: Any, name: str, reference: dict[str, Any]) -> dict[str, Any]:
    """Return the JSON of ``--json``: the table, what it is over, the file's reference figures.

    ``reference`` is the placement the paired differences are taken to; ``reference_figures``
    the file's ``[reference]`` (e.g. the paper's costs), given, not computed.
    """
    from ..experiment.compare import compare_intervals

    return {
        "scenario": name,
        "reps": result.reps,
        "seed": result.seed,
        "reference": result.placements[0].label,
        "over": "reached runs (paired differences: replicates reached under both)",
        "intervals": {
            **compare_intervals(seed=result.seed),
            "no_width": [p.label for p in result.placements if p.composition is None],
        },  # one fixed run
        "table": _records(result.table),
        "reference_figures": reference,
    }


def _fmt(mean: float, lo: float, hi: float, reps: int) -> str:
    """``mean [lo, hi]`` (just the mean for one replicate or an undefined interval)."""
    if not math.isfinite(mean):
        return "-"
    if reps == 1 or not (math.isfinite(lo) and math.isfinite(hi)):
        return f"{mean:,.1f}"
    return f"{mean:,.1f} [{lo:,.1f}, {hi:,.1f}]"


def _print_table(result: Any, unit: str, name: str) -> None:
    """Print the compare table for people."""
    t = result.table
    n = result.reps
    over = f"means over reached runs with 95% intervals (*); {n} replicates" if n > 1 else "1 run"
    print(f"{name}: {len(t)} placements, {over}, seed {result.seed}; costs in {unit}")
    cols = [
        ("placement", lambda r: str(r["placement"])),
        ("reached", lambda r: _reached(r, n)),
        ("cost", lambda r: _fmt(*_ci(r, "cost"), n)),
        ("length", lambda r: _fmt(*_ci(r, "length"), n)),
        ("disamb. cost", lambda r: _fmt(*_ci(r, "disambiguation_cost"), n)),
        ("N_dis", lambda r: _nfmt(r, n)),
        (f"cost - {t['placement'].iloc[0]} (paired)", lambda r: _diff(r, n)),
    ]
    cells = [[head for head, _ in cols]]
    cells += [[f(row) for _, f in cols] for row in t.to_dict(orient="records")]
    widths = [max(len(row[i]) for row in cells) for i in range(len(cols))]
    for row in cells:
        print("  ".join(c.ljust(w) if i == 0 else c.rjust(w)
                        for i, (c, w) in enumerate(zip(row, widths, strict=True))))  # fmt: skip
    if n > 1:
        from ..experiment.intervals import BOOTSTRAP_RESAMPLES

        text = _INTERVALS_NOTE.format(seed=result.seed, resamples=BOOTSTRAP_RESAMPLES)
        fixed = [p.label for p in result.placements if p.composition is None]
        if fixed:
            text += f"; {', '.join(fixed)} runs alike every time (no width)"
        print(text)
    unreached = t[t["unreachable"] > 0]
    for row in unreached.to_dict(orient="records"):
        print(
            f"apart, {row['placement']}: {row['unreachable']} unreachable runs, partial cost "
            f"mean {row['unreachable_cost_mean']:,.1f}"
        )
    sys.stdout.flush()


#: The footnote of the printed table: which interval each column has.
_INTERVALS_NOTE = (
    "(*) 95% intervals: reached Wilson; cost, length, disamb. cost bootstrap percentile of the "
    "mean ({resamples} resamples of the reached runs, seed {seed}); N_dis exact Poisson, scaled "
    "by var/mean when over-dispersed; paired difference Student t"
)


def _ci(row: dict[str, Any], col: str) -> tuple[float, float, float]:
    """Return ``(mean, lo, hi)`` of a column of the compare table."""
    return row[f"{col}_mean"], row[f"{col}_lo"], row[f"{col}_hi"]


def _reached(row: dict[str, Any], reps: int) -> str:
    """``k/n (share) [Wilson lo, hi]``."""
    text = f"{row['reached']}/{row['reps']}"
    if reps > 1:
        text += f" {row['reached_share']:.0%} [{row['reached_share_lo']:.0%}, "
        text += f"{row['reached_share_hi']:.0%}]"
    return text


def _nfmt(row: dict[str, Any], reps: int) -> str:
    """N_dis with two decimals."""
    mean, lo, hi = (row[f"n_disambiguations_{k}"] for k in ("mean", "lo", "hi"))
    if not math.isfinite(mean):
        return "-"
    if reps == 1 or not (math.isfinite(lo) and math.isfinite(hi)):
        return f"{mean:.2f}"
    return f"{mean:.2f} [{lo:.2f}, {hi:.2f}]"


def _diff(row: dict[str, Any], reps: int) -> str:
    """Format the paired cost difference to the first placement and its count."""
    text = _fmt(row["diff_cost_mean"], row["diff_cost_lo"], row["diff_cost_hi"], reps)
    return f"{text} (n={row['paired']})" if reps > 1 else text
