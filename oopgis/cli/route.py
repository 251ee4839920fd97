"""``oopgis route``: sample obstacles (or read them) and traverse them from s to t."""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import time
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from ._common import (
    Progress,
    add_memory_option,
    add_pattern_options,
    add_progress_option,
    add_snap_options,
    bounds,
    composition_from,
    floats,
    note,
    pair,
    pattern_given,
    pattern_info,
    release_notes,
    sensor_from,
)
from .options import network_kind, refuse_inapplicable

__all__ = ["add_parser", "run"]

#: ``--place`` values that run the paper's Auburn case study (the shipped scenario ``auburn``).
_AUBURN = {"auburn, al", "auburn al", "auburn, alabama", "auburn alabama"}

#: Upper bound of ``--reps``: its rows are kept in memory (about 1 KiB each, with the statistics
#: computed at the end); larger studies belong to ``oopgis sweep``, which streams rows to disk.
MAX_REPS = 100_000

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
    g = _add_obstacle_options(r)
    _add_lattice_options(r)
    _add_real_options(r)
    _add_run_options(r)
    _add_obstacles_file_options(g)
    _add_output_options(r)
    r.set_defaults(func=run)
    return r


def _add_obstacle_options(r: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    """Add the pattern, the disks and the sensor marks; return their group."""
    g = add_pattern_options(r)
    g.add_argument("--radius", type=float, default=None, help="disk radius (default: 4.5)")
    g.add_argument(
        "--cost",
        type=float,
        default=None,
        help="disambiguation cost per disk, in the weight's unit (metres; seconds with "
        "--weight travel_time) (default: 5)",
    )
    g.add_argument(
        "--true-beta",
        default=None,
        metavar="A,B",
        help="Beta law of the marks of true obstacles (default: 6,2)",
    )
    g.add_argument(
        "--false-beta",
        default=None,
        metavar="A,B",
        help="Beta law of the marks of false obstacles (default: 2,6)",
    )
    g.add_argument(
        "--sensor",
        type=Path,
        metavar="FILE.json",
        help="the Beta laws of true and false marks from a calibration (oopgis fit --calibrate "
        "--sensor-out FILE.json), instead of --true-beta/--false-beta",
    )
    return g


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


def _add_lattice_options(r: argparse.ArgumentParser) -> None:
    """Add the paper's lattice (size, window), then the endpoints of every network."""
    n = r.add_argument_group("lattice")
    n.add_argument("--size", type=int, default=None, help="grid points per side (default: 101)")
    n.add_argument(
        "--window",
        default=None,
        metavar="XMIN,YMIN,XMAX,YMAX",
        help="insertion window, within the lattice's extent (default: its middle 80%%; "
        "10,10,90,90 on the default lattice)",
    )
    _add_endpoint_options(r)


def _add_endpoint_options(r: argparse.ArgumentParser) -> None:
    """Add ``--from``/``--to`` (aliases ``--source``/``--target``): every network's endpoints."""
    e = r.add_argument_group("endpoints (the lattice and real networks)")
    e.add_argument(
        "--from",
        "--source",
        dest="from_",
        metavar="A,B",
        help="start: on a real network lon,lat (longitude first) or x,y in the network CRS "
        "(default: the node of the largest component nearest the north-west corner); on the "
        "lattice x,y in its frame (default: 50,100); --source is an alias",
    )
    e.add_argument(
        "--to",
        "--target",
        dest="to",
        metavar="A,B",
        help="target: lon,lat or x,y (default: the node nearest the south-east corner); on "
        "the lattice x,y (default: 50,1); --target is an alias",
    )


def _add_real_options(r: argparse.ArgumentParser) -> None:
    """Add a real network: its source, a shipped scenario, endpoints and the window."""
    rn = r.add_argument_group(
        "real network (instead of the lattice; everything is projected to the local UTM zone)"
    )
    _add_source_options(rn)
    rn.add_argument(
        "--scenario",
        type=Path,
        metavar="NAME_OR_FILE",
        help="a shipped case-study scenario by name (see oopgis scenarios), e.g. "
        "aguascalientes, or a scenario file (.toml)",
    )
    rn.add_argument("--placement", help="named placement of --scenario (default: regular)")
    _add_endpoint_and_window_options(rn)


def _add_source_options(rn: argparse._ArgumentGroup) -> None:
    """Add the network sources (exactly one) and their options."""
    rn.add_argument(
        "--place",
        help="OpenStreetMap place name (online); 'Auburn, AL' runs the "
        "paper's downtown Auburn scenario (data/scenarios/auburn.toml)",
    )
    rn.add_argument(
        "--point",
        metavar="LON,LAT",
        help="OpenStreetMap around a point (online), lon,lat like --from/--to, e.g. "
        "-85.4808,32.6066; a LAT,LON pair is refused when it shows (a first value within "
        "±90 and a second beyond, or a latitude outside UTM's -80..84), not when both orders "
        "fit",
    )
    rn.add_argument("--dist", type=float, help="--point: half-side in metres (default 1000)")
    rn.add_argument("--bbox", metavar="W,S,E,N", help="OpenStreetMap bounding box (online)")
    rn.add_argument("--polygon", type=Path, metavar="FILE", help="OSM inside a polygon file")
    rn.add_argument("--osm-file", type=Path, metavar="FILE", help=".osm, .osm.bz2 or .osm.pbf")
    rn.add_argument(
        "--osm-engine",
        choices=["osmium", "osmnx"],
        default="osmium",
        help="--osm-file reader: pyosmium building the arrays (default; the network osmnx "
        "gives, faster) or osmnx",
    )
    rn.add_argument(
        "--cache",
        type=Path,
        metavar="DIR",
        help="cache networks built from files here (keyed by the file's bytes and the build "
        "options; a rerun reads them in milliseconds); online queries keep osmnx's cache in "
        "DIR/osmnx",
    )
    rn.add_argument("--graphml", type=Path, metavar="FILE", help="osmnx GraphML file")
    rn.add_argument("--lines", type=Path, metavar="FILE", help="any OGR line layer")
    rn.add_argument("--lines-layer", help="layer of --lines (default: the first)")
    rn.add_argument(
        "--snap-tolerance",
        type=float,
        default=0.5,
        help="--lines: endpoint snapping tolerance in metres (default 0.5)",
    )
    rn.add_argument("--cost-field", help="--lines: numeric field whose value replaces the length")
    rn.add_argument(
        "--oneway-field",
        help="--lines: one-way field (yes/true/1/t/y along the line, -1/reverse against it); "
        "with --directed one-way edges are walked one way only, without it they are kept "
        "two-way, with a warning",
    )
    rn.add_argument(
        "--directed",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="one-way streets one-way (OSM tags, or --oneway-field); default: directed for "
        "--network-type drive/drive_service (as osmnx), undirected otherwise; a disk still "
        "blocks both directions of a street",
    )
    rn.add_argument(
        "--weight",
        choices=("length", "travel_time"),
        default="length",
        help="edge weight: length (metres, default) or travel_time (seconds; OSM: osmnx "
        "speeds, --lines: --speed-field); --cost and the reported costs are in its unit",
    )
    rn.add_argument(
        "--speed-field", help="--lines with --weight travel_time: numeric speed field (km/h)"
    )
    rn.add_argument(
        "--lines-where",
        metavar="SQL",
        help='--lines: OGR SQL filter of the features, e.g. "highway IS NOT NULL" for the '
        "lines layer of an .osm.pbf",
    )
    rn.add_argument(
        "--no-node",
        dest="node",
        action="store_false",
        help="--lines: trust the layer's topology (join lines only at their end points; by "
        "default lines are noded where they cross or touch, except across OSM "
        "bridge/tunnel/layer tags or --level-field levels)",
    )
    rn.add_argument(
        "--level-field",
        help="--lines: field of the features' levels; features of different levels join only "
        "at shared end points",
    )
    rn.add_argument("--raster", type=Path, metavar="FILE", help="GeoTIFF grid of cells")
    rn.add_argument("--passable", metavar="V[,V...]", help="--raster: passable cell values")
    rn.add_argument("--below", type=float, help="--raster: cells with value below this pass")
    rn.add_argument("--above", type=float, help="--raster: cells with value above this pass")
    rn.add_argument(
        "--cost-surface",
        action="store_true",
        help="--raster: values are costs; edge weight = length x mean cost",
    )
    rn.add_argument(
        "--corner-cutting",
        action="store_true",
        help="--raster: allow diagonals between two blocked cells",
    )
    rn.add_argument("--network-type", help="OSM network type (drive, walk, all, ...)")


def _add_endpoint_and_window_options(rn: argparse._ArgumentGroup) -> None:
    """Add how endpoints meet a real network, and its insertion window."""
    rn.add_argument(
        "--max-snap",
        type=float,
        metavar="M",
        help="largest distance from --from/--to to the network (to the projection with "
        "--snap edge, to the node with --snap node), in metres (default: 250 on street "
        "networks, two cells' diagonal on rasters; inf accepts any distance)",
    )
    add_snap_options(rn)
    rn.add_argument(
        "--window-file",
        type=Path,
        metavar="FILE",
        help="insertion window polygons (any CRS; on the lattice: a file without CRS, in lattice "
        "coordinates, within its extent)",
    )
    rn.add_argument(
        "--make-valid",
        action="store_true",
        help="repair invalid --window-file polygons (default: refuse them with the GEOS reason)",
    )
    rn.add_argument(
        "--window-factor", type=float, help="window = the network's extent scaled by this factor"
    )
    rn.add_argument(
        "--path-buffer",
        type=float,
        help="window = the obstacle-free shortest path buffered by these metres",
    )
    rn.add_argument(
        "--on-network",
        action="store_true",
        help="obstacle centres on the network's lines (length-weighted)",
    )
    rn.add_argument(
        "--keep-clear", type=float, help="no obstacle centre within these metres of either endpoint"
    )


def _add_run_options(r: argparse.ArgumentParser) -> None:
    """Add the policy, its risk factor, the seed and the what-if repetitions."""
    p = r.add_argument_group("policy and runs")
    p.add_argument(
        "--policy",
        default="rd",
        choices=["rd", "optimistic", "clairvoyant"],
        help="traversal policy (default: rd)",
    )
    p.add_argument(
        "--penalty-factor",
        type=float,
        default=0.5,
        help="factor of the risk term of eq. (2.1) (default: 0.5)",
    )
    _add_variant_options(p)
    p.add_argument("--seed", type=int, default=0, help="root seed (default: 0)")
    p.add_argument(
        "--reps",
        type=int,
        default=None,
        help="what-if: N independent realizations (rep i is seeded by (seed, i); "
        "a single run is rep 0); statistics over the reached runs, unreachable ones apart; "
        f"at most {MAX_REPS:,}",
    )


def _add_variant_options(p: argparse._ArgumentGroup) -> None:
    """Add the RD variants and the marks option (defaults: the specification)."""
    p.add_argument(
        "--penalty-mode",
        default="edge",
        choices=["edge", "crossing"],
        help="rd: every edge meeting an unresolved disk pays its penalty (edge, default), or "
        "each crossing of a disk pays it once (crossing: an edge pays it per end outside "
        "the disk, times the factor)",
    )
    p.add_argument(
        "--disambiguate-at",
        default="vertex",
        choices=["vertex", "contact"],
        help="rd: sense from the last vertex before the disk (vertex, default), or at the "
        "disk's first point on the edge, walking back to the vertex when it is true (contact)",
    )
    p.add_argument(
        "--marks",
        default="sampled",
        choices=["sampled", "mean"],
        help="sensor marks drawn from the Beta laws (sampled, default) or set to their means "
        "(mean: a_T/(a_T+b_T) for true, a_F/(a_F+b_F) for false obstacles)",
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
    scenario, placement, snaps = _scenario(args, sensor)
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
    inputs = _input_files(args)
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


def _input_files(args: argparse.Namespace) -> list[tuple[str, Any]]:
    """Return the input files given, by option (outputs may be none of them)."""
    names = ("obstacles", "window_file", "raster", "lines", "osm_file", "graphml", "scenario",
             "sensor", "polygon")  # fmt: skip
    given = [
        ("--" + n.replace("_", "-"), getattr(args, n, None))
        for n in names
        if isinstance(getattr(args, n, None), (str, os.PathLike))
    ]
    if getattr(args, "scenario", None) is not None:  # and every file the scenario reads
        from ..scenarios.inputs import scenario_inputs

        given += scenario_inputs(args.scenario)
    return given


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


def _scenario(args: argparse.Namespace, sensor: Any) -> tuple[Any, Any, list[Any]]:
    """Return the scenario, a named placement's composition (or None) and the snaps."""
    if args.place is not None and args.place.strip().lower() in _AUBURN and args.scenario is None:
        from ..datasets import scenario_file

        args.scenario = scenario_file("auburn")  # the paper's Auburn case study, shipped
        args.place = None
    refuse_inapplicable(args, network_kind(args))  # one table for every option and network
    if _real_requested(args):
        return _real_scenario(args, sensor)
    return _lattice_scenario(args, sensor), None, []


def _lattice_scenario(args: argparse.Namespace, sensor: Any) -> Any:
    """Build the paper's lattice scenario, with the lattice options given."""
    from ..scenarios import paper_scenario

    return paper_scenario(
        size=101 if args.size is None else args.size,
        source=pair("--from", args.from_ or "50,100"),
        target=pair("--to", args.to or "50,1"),
        window=_lattice_window(args),
        radius=4.5 if args.radius is None else args.radius,
        cost=5.0 if args.cost is None else args.cost,
        sensor=sensor,
        penalty_factor=args.penalty_factor,
    )


def _lattice_window(args: argparse.Namespace) -> Any:
    """Return the lattice window: ``--window``, a local-frame ``--window-file``, or None."""
    from ..window import Window

    if args.window_file is None:
        if args.make_valid:
            msg = "--make-valid repairs --window-file polygons; give --window-file"
            raise InvalidParameterError(msg)
        return None if args.window is None else bounds("--window", args.window)
    if args.window is not None:
        msg = "give --window or --window-file, not both"
        raise InvalidParameterError(msg)
    win = Window.from_file(args.window_file, make_valid=args.make_valid)
    if win.crs is not None:
        msg = (
            f"--window-file {str(args.window_file)!r} is in {win.crs.name}, but the lattice has "
            "no CRS: give a file without a CRS in lattice coordinates, or --window"
        )
        raise InvalidParameterError(msg)
    return win


def _real_keys() -> tuple[str, ...]:
    """Return the options selecting a real network: its sources and ``scenario``."""
    from ..scenarios import SOURCES

    return (*SOURCES, "scenario")


def _real_requested(args: argparse.Namespace) -> bool:
    """Tell whether a real network is asked for (its options are checked by ``_scenario``)."""
    return any(getattr(args, k, None) is not None for k in _real_keys())


def _real_scenario(args: argparse.Namespace, sensor: Any) -> tuple[Any, Any, list[Any]]:
    """Load a case study (shipped or a file), or build a scenario on the options' network."""
    if args.scenario is not None:
        return _case_study(args)
    return _network_scenario(args, sensor)


def _case_study(args: argparse.Namespace) -> tuple[Any, Any, list[Any]]:
    """Load ``--scenario`` (radius and cost overridable) and its placement."""
    from ..scenarios import load_scenario

    others = [k for k in _real_keys() if k != "scenario" and getattr(args, k) is not None]
    if others:
        msg = f"--scenario brings its own network; drop --{others[0].replace('_', '-')}"
        raise InvalidParameterError(msg)
    case = load_scenario(args.scenario, network_cache=_file_cache(args), snap=args.snap,
                         connector=args.connector)  # fmt: skip
    scenario = case.scenario
    if args.radius is not None or args.cost is not None:
        scenario = dataclasses.replace(
            scenario,
            radius=scenario.radius if args.radius is None else args.radius,
            cost=scenario.cost if args.cost is None else args.cost,
        )
    name = _placement_name(args, case)
    return scenario, _placement_composition(case, name), list(case.snaps)


def _placement_name(args: argparse.Namespace, case: Any) -> str | None:
    """Pick ``--placement``, else ``regular``, else the first placement with obstacles."""
    placements = case.placements
    name = args.placement or ("regular" if "regular" in placements else None)
    if name is None:
        name = next((k for k, v in placements.items() if v.get("pattern") != "none"), None)
    if name is not None and name not in placements:
        msg = (
            f"--placement {name!r} is not in {args.scenario}; choose one of {', '.join(placements)}"
        )
        raise InvalidParameterError(msg)
    return name


def _placement_composition(case: Any, name: str | None) -> Any:
    """Build a named placement's composition; no obstacles for ``pattern = "none"``."""
    if name is None:
        return None
    composition = case.composition(name)
    if composition is None:  # the obstacle-free baseline
        from ..obstacles import Composition
        from ..processes import Uniform

        composition = Composition.false_only(Uniform(0))
    return composition


def _network_scenario(args: argparse.Namespace, sensor: Any) -> tuple[Any, None, list[Any]]:
    """Build a scenario on the network of ``--place`` … ``--raster``."""
    from ..scenarios import load_network, real_scenario

    if args.radius is None or args.cost is None:
        msg = (
            "on a real network give --radius and --cost (the radius in metres, the cost in "
            "the weight's unit: metres, or seconds with --weight travel_time)"
        )
        raise InvalidParameterError(msg)
    network = load_network(**_network_options(args))
    src, dst = _endpoints(network, args)
    scenario = real_scenario(
        network,
        src,
        dst,
        radius=args.radius,
        cost=args.cost,
        window_file=args.window_file,
        make_valid=args.make_valid,
        factor=args.window_factor,
        path_buffer=args.path_buffer,
        on_network=args.on_network,
        keep_clear=args.keep_clear,
        sensor=sensor,
        penalty_factor=args.penalty_factor,
        snap=args.snap,
        connector=args.connector,
    )
    return scenario, None, list(scenario.snaps or (src, dst))


def _network_options(args: argparse.Namespace) -> dict[str, Any]:
    """Return the keywords of :func:`oopgis.scenarios.load_network` the options give."""
    passable = None
    if args.passable is not None:
        passable = floats("--passable", args.passable, len(args.passable.split(",")))
    point = _point_option(args.point)
    bbox = floats("--bbox", args.bbox, 4)
    return {
        "place": args.place,
        "point": point,
        "dist": args.dist,
        "bbox": bbox,
        "polygon": args.polygon,
        "osm_file": args.osm_file,
        "osm_engine": args.osm_engine,
        "graphml": args.graphml,
        "lines": args.lines,
        "raster": args.raster,
        "network_type": args.network_type,
        "layer": args.lines_layer,
        "cost_field": args.cost_field,
        "oneway_field": args.oneway_field,
        "directed": args.directed,
        "weight": args.weight,
        "speed_field": args.speed_field,
        "tolerance": args.snap_tolerance,
        "where": args.lines_where,
        "node": args.node,
        "level_field": args.level_field,
        "note": note,
        "passable": passable,
        "below": args.below,
        "above": args.above,
        "cost": args.cost_surface,
        "corner_cutting": args.corner_cutting,
        "largest_component": args.raster is not None or args.lines is not None,
        "network_cache": _file_cache(args),
        "cache_folder": args.cache / "osmnx" if args.cache is not None and _online(args) else None,
    }


def _online(args: argparse.Namespace) -> bool:
    return any(getattr(args, k, None) is not None for k in ("place", "point", "bbox", "polygon"))


def _file_cache(args: argparse.Namespace) -> Path | None:
    """``--cache``: built networks of file sources (online queries: osmnx's cache in it)."""
    return None if args.cache is None or _online(args) else args.cache


#: Latitudes of a ``--point`` (degrees): networks are projected to UTM, which spans -80..84.
_UTM_LATITUDES = (-80.0, 84.0)


def _point_option(text: str | None) -> tuple[float, float] | None:
    """Parse ``--point LON,LAT`` into the ``(lat, lon)`` that :func:`load_network` takes.

    A pair that is a lon,lat pair only when swapped (first value within ±90, second beyond,
    or a latitude outside UTM's -80..84, where oopgis cannot project a network) is refused
    with the swapped pair (:func:`oopgis.sources.endpoints.latlon_hint`); other pairs valid
    in both orders are taken as LON,LAT (they cannot be told apart).
    """
    from ..sources.endpoints import latlon_hint

    if text is None:
        return None
    lon, lat = floats("--point", text, 2) or (0.0, 0.0)
    hint = latlon_hint("--point", lon, lat, latitudes=_UTM_LATITUDES)
    if hint is not None:
        why = "" if abs(lat) > 90 else f" (latitude {lat:g} is outside UTM's -80..84)"
        raise InvalidParameterError(hint + why)
    if abs(lat) > 90 or abs(lon) > 180:
        msg = f"--point {text} is not a lon,lat pair (lon within ±180, lat within ±90)"
        raise InvalidParameterError(msg)
    if not _UTM_LATITUDES[0] <= lat <= _UTM_LATITUDES[1]:
        # networks are projected to UTM (-80..84 degrees of latitude)
        msg = f"--point {text}: latitude {lat:g} is outside UTM's -80..84, where oopgis works"
        raise InvalidParameterError(msg)
    return (lat, lon)


def _endpoints(network: Any, args: argparse.Namespace) -> tuple[Any, Any]:
    """Snap ``--from`` and ``--to`` within ``--max-snap`` (default: the corner nodes)."""
    from ..sources.endpoints import default_endpoints, default_snap

    if args.max_snap is not None and not args.max_snap >= 0:
        msg = f"--max-snap must be >= 0 metres (inf accepts any distance), got {args.max_snap}"
        raise InvalidParameterError(msg)
    corners = default_endpoints(network)
    onto = args.snap or default_snap(network)
    src = _snap(network, "--from", args.from_, corners[0], args.max_snap, onto)
    dst = _snap(network, "--to", args.to, corners[1], args.max_snap, onto)
    return src, dst


def _snap(network: Any, name: str, text: str | None, default: Any, max_snap: float | None,
          onto: str) -> Any:  # fmt: skip
    """Snap an endpoint option ``onto`` an edge or node, or return its default (a node).

    Given points snap onto the largest (strongly) connected component only.
    """
    from ..sources.endpoints import snap_point

    if text is None:
        return default
    given = floats(name, text, 2)
    assert given is not None  # text is not None
    return snap_point(network, (given[0], given[1]), name=name, max_distance=max_snap,
                      largest_only=True, onto=onto)  # fmt: skip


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
