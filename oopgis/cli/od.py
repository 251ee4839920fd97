"""``oopgis od``: an origin–destination matrix under uncertain obstacles (common random numbers)."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

from ..errors import InputFileError, InvalidParameterError
from ._common import (
    Progress,
    add_progress_option,
    composition_from,
    json_default,
    note,
    pattern_given,
    pattern_info,
    release_notes,
    same_file,
    sensor_from,
)
from .network_options import add_lattice_options, add_real_options, input_files, scenario_from_args
from .run_options import MAX_REPS, add_obstacle_options, add_policy_options

__all__ = ["add_parser", "run"]

#: Suffixes of ``--table``.
_TABLE_SUFFIXES = (".csv", ".json", ".parquet")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``oopgis od`` to the top-level subparsers.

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
        "od",
        help="an origin-destination matrix under uncertain obstacles (common random numbers)",
        description=(
            "Walk every origin-destination pair across the same sampled obstacle fields: "
            "realization r samples one field from (seed, r), as oopgis route --seed does, and "
            "every pair is routed on it with RD. Per pair: the reached share (Wilson 95%%), "
            "the cost mean (bootstrap 95%%), median and q95 and N_dis over the reached runs, "
            "the obstacle-free cost and the ratio of the mean to it; unreachable runs apart. "
            "Origins and destinations are point layers (any CRS, snapped to the nearest node "
            "within --max-snap) or node indices; without network options the paper's lattice."
        ),
    )
    add_obstacle_options(c)
    add_lattice_options(c)
    add_real_options(c)
    _add_od_options(c)
    _add_run_options(c)
    _add_output_options(c)
    c.set_defaults(func=run)
    return c


def _add_od_options(c: argparse.ArgumentParser) -> None:
    """Add the origins, the destinations and how they pair."""
    g = c.add_argument_group("origins and destinations")
    for role in ("origins", "destinations"):
        g.add_argument(
            f"--{role}",
            type=Path,
            metavar="FILE",
            help=f"{role}: a point layer (any CRS; reprojected and snapped to the nearest node)",
        )
        g.add_argument(f"--{role}-layer", help=f"layer of --{role} (default: the first)")
        one = role[:-1]
        g.add_argument(
            f"--{one}-nodes",
            metavar="N[,N...]",
            help=f"{role} as node indices of the network (instead of --{role})",
        )
    g.add_argument(
        "--id-field", help="field of the point layers holding the ids (default: the feature order)"
    )
    g.add_argument(
        "--pairs",
        choices=("all", "one-to-one"),
        default="all",
        help="every origin with every destination (all, default; a pair of one node is "
        "skipped), or the i-th origin with the i-th destination (one-to-one)",
    )


def _add_run_options(c: argparse.ArgumentParser) -> None:
    """Add the policy, its options, the seed, the realizations and the workers."""
    p = add_policy_options(c)
    p.add_argument(
        "--reps",
        type=int,
        default=100,
        help=f"realizations, each shared by every pair (default 100, at most {MAX_REPS:,})",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=1,
        help="processes over realizations (default 1); the results do not depend on it",
    )


def _add_output_options(c: argparse.ArgumentParser) -> None:
    """Add the table, the GeoPackage, JSON and progress."""
    o = c.add_argument_group("output")
    o.add_argument(
        "--table", type=Path, metavar="FILE", help="one row per pair (.csv, .parquet or .json)"
    )
    o.add_argument(
        "--out",
        type=Path,
        metavar="FILE.gpkg",
        help="GeoPackage: od_lines (styled by ratio), od_origins, od_destinations and run",
    )
    o.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    add_progress_option(o, "progress on stderr (default: a bar on terminals)")


# -- run -------------------------------------------------------------------------------------------
def run(args: argparse.Namespace) -> int:
    """Run ``oopgis od``.

    Every option, input and output is checked before the realizations run.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        The exit code (0).
    """
    from ..experiment.od import ODOptions, od_endpoints, od_matrix

    sensor = sensor_from(args)
    inputs = _check_options(args)
    scenario, placement, _ = scenario_from_args(args, sensor)
    if placement is not None and not pattern_given(args):
        composition = placement
    else:
        composition = composition_from(args, scenario.window)
    opt = ODOptions(
        policy=args.policy,
        penalty_mode=args.penalty_mode,
        disambiguate_at=args.disambiguate_at,
        marks=args.marks,
        max_snap=getattr(args, "max_snap", None),
        workers=args.workers,
    )
    ends = []
    for role in ("origins", "destinations"):
        points, id_field = _points(args, role)
        ends.append(
            od_endpoints(scenario, points, role=role[:-1], max_snap=opt.max_snap, id_field=id_field)
        )
    if args.pairs == "one-to-one" and len(ends[0]) != len(ends[1]):
        msg = (
            f"--pairs one-to-one needs as many origins as destinations, got {len(ends[0])} "
            f"and {len(ends[1])}"
        )
        raise InvalidParameterError(msg)
    for role, e in zip(("origins", "destinations"), ends, strict=True):
        if getattr(args, role) is not None:  # points read from a layer: how far they moved
            far = float(e.distance.max())
            note(f"{role}: {len(e)} points, snapped to nodes at most {far:.1f} m away")
    release_notes()  # every input is checked
    progress = Progress(args.progress, desc="od", unit="realization", total=args.reps)
    try:
        result = od_matrix(
            scenario,
            composition,
            ends[0],
            ends[1],
            reps=args.reps,
            seed=args.seed,
            pairs=args.pairs,
            options=_with_progress(opt, progress),
        )
    finally:
        progress.close()
    result.params.update(command="od", **pattern_info(args))
    _write_outputs(args, result, inputs, scenario.network.attribution or "")
    summary = _summary(result)
    if args.json:
        print(json.dumps(summary, default=json_default, allow_nan=False))
    else:
        _print_human(summary, args)
    return 0


def _with_progress(opt: Any, progress: Any) -> Any:
    import dataclasses

    return dataclasses.replace(opt, progress=progress)


def _check_options(args: argparse.Namespace) -> list[tuple[str, Any]]:
    """Refuse bad numbers and unwritable outputs before any work; return the inputs."""
    from .._files import check_writable

    if not 1 <= args.reps <= MAX_REPS:
        msg = f"--reps must be between 1 and {MAX_REPS:,}, got {args.reps:,}"
        raise InvalidParameterError(msg)
    if args.seed < 0:
        msg = f"--seed must be >= 0, got {args.seed}"
        raise InvalidParameterError(msg)
    if args.workers < 1:
        msg = f"--workers must be >= 1, got {args.workers}"
        raise InvalidParameterError(msg)
    for dest in ("penalty_mode", "disambiguate_at"):
        default = {"penalty_mode": "edge", "disambiguate_at": "vertex"}[dest]
        if args.policy != "rd" and getattr(args, dest) != default:
            option = "--" + dest.replace("_", "-")
            msg = f"{option} {getattr(args, dest)} is an option of --policy rd, not {args.policy}"
            raise InvalidParameterError(msg)
    inputs = input_files(args)
    inputs += [
        (f"--{r}", getattr(args, r))
        for r in ("origins", "destinations")
        if getattr(args, r) is not None
    ]
    for option, suffixes in (("out", (".gpkg",)), ("table", _TABLE_SUFFIXES)):
        path = getattr(args, option)
        if path is not None:
            check_writable(path, suffixes=suffixes, inputs=inputs)
    if args.out is not None and args.table is not None and same_file(args.out, args.table):
        msg = f"--out and --table are the same file {str(args.out)!r}; give two files"
        raise InvalidParameterError(msg)
    return inputs


def _points(args: argparse.Namespace, role: str) -> tuple[Any, str | None]:
    """Return ``--ROLE FILE``'s points (a GeoDataFrame) or ``--ROLE-nodes``, and the id field."""
    one = role[:-1]
    path, nodes = getattr(args, role), getattr(args, f"{one}_nodes")
    layer = getattr(args, f"{role}_layer")
    if path is not None and nodes is not None:
        msg = f"give --{role} FILE or --{one}-nodes, not both"
        raise InvalidParameterError(msg)
    if path is None:
        for option, value in ((f"--{role}-layer", layer), ("--id-field", args.id_field)):
            if value is not None and (option != "--id-field" or nodes is not None):
                msg = f"{option} is an option of --{role} FILE"
                raise InvalidParameterError(msg)
        if nodes is None:
            msg = f"give the {role}: --{role} FILE (a point layer) or --{one}-nodes N[,N...]"
            raise InvalidParameterError(msg)
        return _node_list(f"--{one}-nodes", nodes), None
    return _read_points(path, layer, role), args.id_field


def _node_list(option: str, text: str) -> list[int]:
    try:
        out = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        msg = f"{option} must be node indices N[,N...], got {text!r}"
        raise InvalidParameterError(msg) from None
    if not out:
        msg = f"{option} names no node"
        raise InvalidParameterError(msg)
    return out


def _read_points(path: Path, layer: str | None, role: str) -> Any:
    """Read a point layer (one-line errors); the CRS checks are :func:`od_endpoints`'s."""
    import pyogrio

    from ..datasets import check_plain_file

    if not path.exists():
        msg = f"--{role} file {str(path)!r} does not exist"
        raise InputFileError(msg)
    check_plain_file(path, what=f"--{role} file")  # a VRT could make GDAL read any file
    try:
        names = [str(n) for n in pyogrio.list_layers(path)[:, 0]]
        df = pyogrio.read_dataframe(path, layer=layer or names[0])
    except Exception as exc:  # noqa: BLE001 - pyogrio raises several DataSource errors
        msg = f"cannot read --{role} file {str(path)!r}: {exc}"
        raise InputFileError(msg) from None
    if len(df) == 0:
        msg = f"--{role} file {str(path)!r} has no features"
        raise InputFileError(msg)
    if df.geometry.isna().any():
        msg = f"--{role} file {str(path)!r} has features without geometry"
        raise InputFileError(msg)
    if df.crs is not None and df.crs.name.startswith("Undefined"):
        df = df.set_crs(None, allow_override=True)
    return df


def _write_outputs(args: argparse.Namespace, result: Any, inputs: list, attribution: str) -> None:
    """Write ``--table`` and ``--out``: every output or none."""
    from .._files import committed_together
    from ..io.od import write_od_gpkg
    from .compare import _write_table

    with committed_together():
        if args.table is not None:
            _write_table(result.table, args.table)
        if args.out is not None:
            write_od_gpkg(args.out, result, inputs=inputs, attribution=attribution)


def _summary(result: Any) -> dict[str, Any]:
    """Return the ``--json`` summary: parameters, counts and the matrix's spread."""
    import numpy as np

    t = result.table
    reached = t["reached"].to_numpy()
    ratio = t["ratio"].to_numpy(dtype=float)
    finite = ratio[np.isfinite(ratio)]
    params = {k: v for k, v in result.params.items() if not k.startswith("_")}
    return {
        **params,
        "origins": len(result.origins),
        "destinations": len(result.destinations),
        "runs": int(len(result.runs)),
        "reached_runs": int(reached.sum()),
        "pairs_never_reached": int((reached == 0).sum()),
        "ratio_median": float(np.median(finite)) if len(finite) else None,
        "ratio_max": float(finite.max()) if len(finite) else None,
        "table": [
            {
                k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                for k, v in row.items()
            }
            for row in t.to_dict(orient="records")
        ],
    }


def _print_human(summary: dict[str, Any], args: argparse.Namespace) -> None:
    """Print the matrix's summary for people, and the files written."""
    n = summary["n_pairs"]
    print(
        f"{summary['scenario']}: {n} pairs ({summary['origins']} origins x "
        f"{summary['destinations']} destinations, {summary['pairs']}), {summary['reps']} "
        f"realizations shared by every pair, seed {summary['seed']}; costs in {summary['unit']}"
    )
    if summary["ratio_median"] is not None:
        print(
            "mean cost over reached runs / obstacle-free cost: median "
            f"{summary['ratio_median']:.3f}, max {summary['ratio_max']:.3f}; "
            f"{summary['pairs_never_reached']} pairs never reached"
        )
    for row in summary["table"][:10]:
        share = f"{row['reached']}/{row['reps']}"
        mean = "-" if row["cost_mean"] is None else f"{row['cost_mean']:,.1f}"
        ratio = "-" if row["ratio"] is None else f"{row['ratio']:.3f}"
        print(
            f"  {row['origin_id']} -> {row['destination_id']}: reached {share}, cost mean "
            f"{mean} (free {row['free_cost']:,.1f}, ratio {ratio})"
        )
    if n > 10:
        print(f"  ... {n - 10} more pairs (--table FILE for all of them)")
    for option in ("table", "out"):
        if getattr(args, option) is not None:
            print(f"wrote {getattr(args, option)}")
