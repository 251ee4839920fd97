"""``oopgis route``: sample obstacles (or read them) and traverse them from s to t."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from ._common import (
    Progress,
    add_memory_option,
    add_progress_option,
    composition_from,
    note,
    pattern_given,
    pattern_info,
    release_notes,
    sensor_from,
)
from .network_options import add_lattice_options, add_real_options, input_files, scenario_from_args
from .run_options import MAX_REPS, add_obstacle_options, add_policy_options

__all__ = ["add_parser", "run"]


# -- parser ----------------------------------------------------------------------------------------


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``oopgis route`` to the top-level subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``oopgis`` command's subparsers.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    r = subparsers.add_parser(
        "route",
        help="sample obstacles and route across them with RD (default: the paper's lattice)",
        description=(
            "Sample an obstacle field in the insertion window and traverse it from s to t. "
            "Without options this is the paper's lattice scenario: 101x101 8-adjacency grid, "
            "s=(50,100), t=(50,1), window [10,90]^2, r=4.5, c=5, Beta(6,2)/Beta(2,6) marks."
        ),
    )
    g = add_obstacle_options(r)
    add_lattice_options(r)
    add_real_options(r)
    _add_run_options(r)
    _add_obstacles_file_options(g)
    _add_output_options(r)
    r.set_defaults(func=run)
    return r


def _add_obstacles_file_options(g: argparse._ArgumentGroup) -> None:
    """Add ``--obstacles`` and its layer (in the obstacle group, listed after the runs)."""
    g.add_argument(
        "--obstacles",
        type=Path,
        metavar="FILE",
        help="route across the obstacles of a vector layer (fields x, y, radius, truth, p, "
        "cost, e.g. the obstacles layer of an oopgis GeoPackage) instead of sampling them",
    )
    g.add_argument(
        "--obstacles-layer", default="obstacles", help="layer of --obstacles (default: obstacles)"
    )


def _add_run_options(r: argparse.ArgumentParser) -> None:
    """Add the policy, its risk factor, the seed and the what-if repetitions."""
    p = add_policy_options(r)
    p.add_argument(
        "--reps",
        type=int,
        default=None,
        help="what-if: N independent realizations (rep i is seeded by (seed, i); "
        "a single run is rep 0); statistics over the reached runs, unreachable ones apart; "
        f"at most {MAX_REPS:,}",
    )


#: ``route`` options of the RD variants and their defaults (recorded when not the default).
_VARIANT_DEFAULTS = {"penalty_mode": "edge", "disambiguate_at": "vertex", "marks": "sampled"}


def _add_output_options(r: argparse.ArgumentParser) -> None:
    """Add the GeoPackage, PNG and table outputs, JSON and progress."""
    o = r.add_argument_group("output")
    o.add_argument("--out", type=Path, help="GeoPackage of the run (rep 0 with --reps)")
    o.add_argument(
        "--png",
        type=Path,
        metavar="FILE",
        help="figure, .png, .svg or .pdf by suffix: the route map (a real network's with scale "
        "bar, north arrow, CRS and data credit); with --reps the cost distribution over the "
        "reached runs (ECDF, histogram, mean, median, q05-q95, reached share) and where the "
        "disambiguations of all reps happened",
    )
    o.add_argument(
        "--html",
        type=Path,
        metavar="FILE.html",
        help="self-contained interactive map (Leaflet, WGS 84; rep 0 with --reps) of the "
        "route, legs, obstacles (popups: mark, truth, cost, outcome) and window; opens "
        "without a tile server",
    )
    o.add_argument(
        "--tiles",
        metavar="NAME_OR_URL",
        help="--html: background tiles, e.g. OpenStreetMap (needs the network; default none)",
    )
    o.add_argument("--table", type=Path, help="per-rep table, .parquet or .csv (with --reps)")
    o.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    add_progress_option(o, "progress on stderr (default: a bar on terminals)")
    add_memory_option(o)


# -- run -------------------------------------------------------------------------------------------


def run(args: argparse.Namespace) -> int:
    """Run ``oopgis route``.

    Every option and every output path is checked before any work.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        The exit code (0).
    """
    sensor = sensor_from(args)
    _check_options(args)
    scenario, placement, snaps = scenario_from_args(args, sensor)
    if placement is not None and not pattern_given(args):
        composition = placement
    else:
        composition = composition_from(args, scenario.window)
    _check_disks(scenario)
    roles = ("source", "target")
    for role, snap in zip(roles, snaps, strict=False):
        note(snap.describe(role))
    run_info = _run_info(args, scenario, sensor, composition)
    release_notes()  # every input is checked: say where the endpoints landed
    events: list[Any] | None = [] if args.png is not None and args.reps is not None else None
    table, first = _realizations(args, scenario, composition, run_info, events=events)
    result = _result(args, table, first, run_info)
    if snaps:  # real networks: where each endpoint landed, and how far it moved
        result["snaps"] = {r: s.to_dict() for r, s in zip(roles, snaps, strict=False)}
    from .._files import committed_together

    with committed_together():  # every output or none (a failure, Ctrl-C)
        _write_outputs(args, scenario, table, first, run_info, snaps=snaps, events=events)
    if args.json:
        print(json.dumps(result))
    else:
        _print_human(result, args, scenario.network.unit)
    return 0


def _check_options(args: argparse.Namespace) -> None:
    """Refuse inconsistent run options and unwritable outputs."""
    from .._files import check_writable

    if args.reps is not None and not 1 <= args.reps <= MAX_REPS:
        msg = (
            f"--reps must be between 1 and {MAX_REPS:,}, got {args.reps:,} (the per-rep rows "
            "are kept in memory; oopgis sweep streams any number of trials to disk)"
        )
        raise InvalidParameterError(msg)
    if args.seed < 0:
        msg = f"--seed must be >= 0, got {args.seed}"
        raise InvalidParameterError(msg)
    if args.table is not None and args.reps is None:
        msg = "--table needs --reps"
        raise InvalidParameterError(msg)
    if args.obstacles is not None and args.reps is not None:
        msg = "--reps samples new obstacles each time; it cannot be combined with --obstacles"
        raise InvalidParameterError(msg)
    _check_variant_options(args)
    inputs = input_files(args)
    if args.out is not None:
        check_writable(args.out, suffixes=(".gpkg",), inputs=inputs)
    if args.png is not None:
        from ..plot import FIGURE_SUFFIXES

        check_writable(args.png, suffixes=FIGURE_SUFFIXES, inputs=inputs)
    if args.table is not None:
        check_writable(args.table, suffixes=(".parquet", ".csv"), inputs=inputs)
    if args.html is not None:
        check_writable(args.html, suffixes=(".html", ".htm"), inputs=inputs)
    elif args.tiles is not None:
        msg = "--tiles is an option of --html; give --html FILE.html"
        raise InvalidParameterError(msg)


def _check_variant_options(args: argparse.Namespace) -> None:
    """Refuse RD variants with another policy, and --marks mean with --obstacles."""
    for dest in ("penalty_mode", "disambiguate_at"):
        if args.policy != "rd" and getattr(args, dest) != _VARIANT_DEFAULTS[dest]:
            option = "--" + dest.replace("_", "-")
            msg = f"{option} {getattr(args, dest)} is an option of --policy rd, not {args.policy}"
            raise InvalidParameterError(msg)
    if args.obstacles is not None and args.marks != "sampled":
        msg = "--marks mean sets the marks of sampled obstacles; --obstacles has its own marks"
        raise InvalidParameterError(msg)


def _variant_info(args: argparse.Namespace) -> dict[str, str]:
    """Return the RD variant options given with another value than their default."""
    return {k: getattr(args, k) for k, v in _VARIANT_DEFAULTS.items() if getattr(args, k) != v}


def _check_disks(scenario: Any) -> None:
    """Validate radius and cost on a field (a zero-size field would not check them)."""
    import numpy as np

    from ..obstacles import ObstacleField

    ObstacleField(
        centers=np.array([[0.0, 0.0]]),
        radius=scenario.radius,
        truth=np.array([False]),
        p=np.array([0.5]),
        cost=scenario.cost,
    )


def _run_info(
    args: argparse.Namespace, scenario: Any, sensor: Any, composition: Any
) -> dict[str, Any]:
    """Return the run metadata written to the GeoPackage.

    ``composition`` is the mode used (``single``: one pattern, ``n_true`` of its points
    true; ``independent``: one pattern per type), whatever ``--composition`` said (cluster
    patterns and ``--n`` are always one pattern); ``None`` for ``--obstacles``.
    """
    return {
        "command": "route",
        "scenario": scenario.name,
        "network": scenario.network.name,
        **pattern_info(args),
        "composition": None if args.obstacles is not None else _mode(args, composition),
        "radius": scenario.radius,
        "cost": scenario.cost,
        **_sensor_file(args),
        "true_beta": list(sensor.true_beta),
        "false_beta": list(sensor.false_beta),
        "penalty_factor": args.penalty_factor,
        "penalty_mode": args.penalty_mode,
        "disambiguate_at": args.disambiguate_at,
        "marks": args.marks,
        "policy": args.policy,
        "seed": args.seed,
        "reps": args.reps or 1,
        "rng": "SeedSequence(seed, spawn_key=(rep,))",
        **_weight_info(scenario.network),
    }


def _sensor_file(args: argparse.Namespace) -> dict[str, str]:
    """Return ``{"sensor_file": path}`` with ``--sensor`` (nothing without: the pinned keys)."""
    return {} if args.sensor is None else {"sensor_file": str(args.sensor)}


def _weight_info(network: Any) -> dict[str, Any]:
    """Return the network's direction, weight and unit (costs and --cost are in the unit)."""
    return {"directed": network.directed, "weight": network.weight, "unit": network.unit}


def _mode(args: argparse.Namespace, composition: Any) -> str:
    """Return the composition mode used; for one type only (the modes coincide), the asked one."""
    one_type = composition.true_process is None or composition.false_process is None
    if composition.mode == "independent" and one_type:
        return str(args.composition)
    return str(composition.mode)


# -- scenario --------------------------------------------------------------------------------------


# -- realizations and outputs ----------------------------------------------------------------------


def _realizations(
    args: argparse.Namespace,
    scenario: Any,
    composition: Any,
    run_info: dict[str, Any],
    *,
    events: list[Any] | None = None,
) -> tuple[Any, Any]:
    """Run the reps: the per-rep table and rep 0 (or one run across ``--obstacles``).

    ``events``, when given, receives each rep's disambiguation coordinates (for ``--png``).
    """
    import pandas as pd

    reps = args.reps or 1
    progress = Progress(args.progress, desc="route", unit="rep", total=reps)
    try:
        if args.obstacles is not None:
            rows, first = _route_file_obstacles(args, scenario, run_info)
        else:
            rows, first = _route_sampled(args, scenario, composition, reps, progress, events=events)
    finally:
        progress.close()
    return pd.DataFrame(rows), first


def _route_file_obstacles(
    args: argparse.Namespace, scenario: Any, run_info: dict[str, Any]
) -> tuple[list[dict[str, Any]], Any]:
    """Traverse the obstacles of ``--obstacles`` once."""
    from .. import io
    from ..experiment import Realization, rep_row, traverse

    field = io.read_obstacles(args.obstacles, layer=args.obstacles_layer)
    run_info.update(obstacles=str(args.obstacles), pattern="file")
    t0 = time.perf_counter()
    trav = traverse(scenario, field, policy=args.policy, penalty_mode=args.penalty_mode,
                    disambiguate_at=args.disambiguate_at)  # fmt: skip
    first = Realization(field, trav, time.perf_counter() - t0)
    return [rep_row(0, args.seed, first)], first


def _route_sampled(
    args: argparse.Namespace,
    scenario: Any,
    composition: Any,
    reps: int,
    progress: Progress,
    *,
    events: list[Any] | None = None,
) -> tuple[list[dict[str, Any]], Any]:
    """Sample and traverse ``reps`` realizations, rep ``i`` seeded by ``(seed, i)``.

    ``events``, when given, receives each rep's disambiguation coordinates.
    """
    from .._interrupt import deferred
    from ..experiment import realize, rep_row, trial_rng

    rows, first = [], None
    options = {k: getattr(args, k) for k in _VARIANT_DEFAULTS}
    for i in range(reps):
        with deferred():  # Ctrl-C stops between reps (the seeding kernel included)
            real = realize(scenario, composition, trial_rng(args.seed, i), policy=args.policy,
                           **options)  # fmt: skip
        if first is None:
            first = real
        rows.append(rep_row(i, args.seed, real))
        if events is not None:
            events.append(scenario.network.xy[real.traversal.event_vertex])
        progress(i + 1, reps)
    return rows, first


def _write_outputs(
    args: argparse.Namespace,
    scenario: Any,
    table: Any,
    first: Any,
    run_info: dict[str, Any],
    *,
    snaps: Any = (),
    events: list[Any] | None = None,
) -> None:
    """Write the GeoPackage (rep 0), the figure (map, or distribution) and the per-rep table."""
    from .. import io

    if args.out is not None:
        io.write_gpkg(
            args.out,
            network=scenario.network,
            field=first.field,
            traversal=first.traversal,
            window=scenario.window,
            run=run_info,
            tables={"reps": table} if args.reps is not None else None,
            snaps=snaps or None,
        )
    if args.png is not None:
        _write_figure(args, scenario, table, first, snaps, events)
    if args.html is not None:
        from ..webmap import route_map, save_html

        m = route_map(scenario.network, first.field, first.traversal, window=scenario.window,
                      title=scenario.name, tiles=args.tiles)  # fmt: skip
        save_html(m, args.html)
    if args.table is not None:
        io.write_table(table, args.table)


def _write_figure(
    args: argparse.Namespace,
    scenario: Any,
    table: Any,
    first: Any,
    snaps: Any,
    events: list[Any] | None,
) -> None:
    """Draw ``--png``: rep 0's route map, or with ``--reps`` the what-if distribution."""
    import numpy as np

    from ..plot import plot_reps, plot_traversal, save_figure

    if args.reps is None:
        trav = first.traversal
        fig = plot_traversal(scenario.network, first.field, trav, window=scenario.window,
                             snaps=snaps or None,
                             title=f"{scenario.name}: {trav.policy}, {trav.status}")  # fmt: skip
    else:
        from ..experiment import summarize

        where = np.concatenate(events) if events else np.zeros((0, 2))
        fig = plot_reps(
            table,
            summarize(table),
            events=where,
            network=scenario.network,
            window=scenario.window,
            title=f"{scenario.name}: what-if over {args.reps} realizations",
        )
    save_figure(fig, args.png)


def _result(
    args: argparse.Namespace, table: Any, first: Any, run_info: dict[str, Any]
) -> dict[str, Any]:
    """Return the JSON result, and add the what-if summary to the ``run`` table's items.

    One run: the traversal's summary. ``--reps``: :func:`oopgis.experiment.summarize`
    (statistics over the reached runs, unreachable runs apart). Both say the
    ``composition`` used.
    """
    from ..experiment import summarize

    if args.reps is None:
        result: dict[str, Any] = first.traversal.summary()
    else:
        result = summarize(table)
        run_info.update(_run_summary(result))
    result["composition"] = run_info["composition"]
    result.update(_variant_info(args))  # the defaults keep the pinned keys
    if args.sensor is not None:  # the Beta laws read from the file, as the run table has them
        result["sensor"] = {
            "file": str(args.sensor),
            "true_beta": run_info["true_beta"],
            "false_beta": run_info["false_beta"],
        }
    if run_info["directed"] or run_info["weight"] != "length":
        # the default (undirected, length) keeps its pinned keys; otherwise say the unit
        result.update(directed=run_info["directed"], weight=run_info["weight"],
                      unit=run_info["unit"])  # fmt: skip
    return result


def _run_summary(summary: dict[str, Any]) -> dict[str, Any]:
    """Flatten a what-if summary into ``run`` table fields (statistics over reached runs)."""
    lo, hi = summary["reached_share_ci"]
    row: dict[str, Any] = {
        "reached": summary["reached"],
        "reached_share": summary["reached_share"],
        "reached_share_lo": lo,
        "reached_share_hi": hi,
        "unreachable": summary["unreachable"],
        "stats_over": summary["over"],
    }
    for key in ("cost", "length", "disambiguation_cost", "n_disambiguations", "unreachable_cost"):
        stats = summary[key] or {}
        row[f"{key}_mean"] = stats.get("mean")
        row[f"{key}_sd"] = stats.get("sd")
    return row


def _print_human(result: dict[str, Any], args: argparse.Namespace, unit: str) -> None:
    """Print the summary for people (costs in the network's ``unit``), and the files written."""
    if "reps" in result:
        _print_reps(result, unit)
    else:
        print(
            f"{result['status']}: cost {result['cost']:.3f} {unit} = length "
            f"{result['length']:.3f} + disambiguation {result['disambiguation_cost']:.3f} "
            f"({result['n_disambiguations']} disambiguations, {result['replans']} replans)"
        )
    if result.get("composition") is not None:
        print(f"composition: {result['composition']}")
    for name in ("out", "png", "html", "table"):
        path = getattr(args, name, None)
        if path is not None:
            print(f"wrote {path}")


def _print_reps(result: dict[str, Any], unit: str) -> None:
    """Print a what-if summary: reached share, statistics over reached runs, unreachable apart."""
    n, k = result["reps"], result["reached"]
    lo, hi = result["reached_share_ci"]
    print(
        f"{n} realizations: {k} reached the target ({result['reached_share']:.1%}, "
        f"Wilson 95% [{lo:.1%}, {hi:.1%}]), {result['unreachable']} unreachable"
    )
    c, d, ln = result["cost"], result["n_disambiguations"], result["length"]
    if c is None:
        print(f"over 0 reached runs of {n}: no cost statistics (no run reached the target)")
    else:
        print(
            f"over {k} reached runs of {n}: cost mean {c['mean']:.3f} {unit} (sd {c['sd']:.3f}, "
            f"median {c['median']:.3f}, 90% [{c['q05']:.3f}, {c['q95']:.3f}]); "
            f"length mean {ln['mean']:.3f}; disambiguations mean {d['mean']:.3f}"
        )
    u = result["unreachable_cost"]
    if u is not None:
        print(
            f"apart, {result['unreachable']} unreachable runs: partial cost mean "
            f"{u['mean']:.3f} (sd {u['sd']:.3f}, median {u['median']:.3f})"
        )
