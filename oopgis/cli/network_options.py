"""The options every network command shares, and the scenario they describe.

The paper's lattice (``--size``, ``--window``), the endpoints (``--from``/``--to``), the real
network's sources (``--place`` … ``--raster``, ``--scenario``), its endpoint snapping and its
window, as ``oopgis route`` and ``oopgis optimize`` (and through ``route`` the QGIS plugin) take
them; :func:`scenario_from_args` turns them into a
:class:`~oopgis.scenarios.assemble.ScenarioRequest` and builds it.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from ._common import add_snap_options, bounds, floats, note, pair
from .options import network_kind, refuse_inapplicable

__all__ = [
    "add_endpoint_and_window_options",
    "add_endpoint_options",
    "add_lattice_options",
    "add_real_options",
    "add_source_options",
    "input_files",
    "scenario_from_args",
]

#: ``--place`` values that run the paper's Auburn case study (the shipped scenario ``auburn``).
_AUBURN = {"auburn, al", "auburn al", "auburn, alabama", "auburn alabama"}


def add_lattice_options(r: argparse.ArgumentParser) -> None:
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
    add_endpoint_options(r)


def add_endpoint_options(r: argparse.ArgumentParser) -> None:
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


def add_real_options(r: argparse.ArgumentParser) -> None:
    """Add a real network: its source, a shipped scenario, endpoints and the window."""
    rn = r.add_argument_group(
        "real network (instead of the lattice; everything is projected to the local UTM zone)"
    )
    add_source_options(rn)
    rn.add_argument(
        "--scenario",
        type=Path,
        metavar="NAME_OR_FILE",
        help="a shipped case-study scenario by name (see oopgis scenarios), e.g. "
        "aguascalientes, or a scenario file (.toml)",
    )
    rn.add_argument("--placement", help="named placement of --scenario (default: regular)")
    add_endpoint_and_window_options(rn)


def add_source_options(rn: argparse._ArgumentGroup) -> None:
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


def add_endpoint_and_window_options(rn: argparse._ArgumentGroup) -> None:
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


def scenario_from_args(args: argparse.Namespace, sensor: Any) -> tuple[Any, Any, list[Any]]:
    """Return the scenario, a named placement's composition (or None) and the snaps."""
    from ..scenarios.assemble import assemble

    if args.place is not None and args.place.strip().lower() in _AUBURN and args.scenario is None:
        from ..datasets import scenario_file

        args.scenario = scenario_file("auburn")  # the paper's Auburn case study, shipped
        args.place = None
    refuse_inapplicable(args, network_kind(args))  # one table for every option and network
    built = assemble(_request(args, sensor))
    return built.scenario, built.placement, list(built.snaps)


def _request(args: argparse.Namespace, sensor: Any) -> Any:
    """Translate the options into a :class:`~oopgis.scenarios.assemble.ScenarioRequest`."""
    from ..scenarios.assemble import ScenarioRequest

    common = {"radius": args.radius, "cost": args.cost, "sensor": sensor,
              "penalty_factor": args.penalty_factor}  # fmt: skip
    if args.scenario is not None:
        others = [k for k in _real_keys() if k != "scenario" and getattr(args, k) is not None]
        if others:
            msg = f"--scenario brings its own network; drop --{others[0].replace('_', '-')}"
            raise InvalidParameterError(msg)
        return ScenarioRequest(scenario=args.scenario, placement=args.placement,
                               network_cache=_file_cache(args), snap=args.snap,
                               connector=args.connector, **common)  # fmt: skip
    if not _real_requested(args):
        return ScenarioRequest(
            size=101 if args.size is None else args.size,
            source=pair("--from", args.from_ or "50,100"),
            target=pair("--to", args.to or "50,1"),
            window=_lattice_window(args),
            **common,
        )
    if args.radius is None or args.cost is None:
        msg = (
            "on a real network give --radius and --cost (the radius in metres, the cost in "
            "the weight's unit: metres, or seconds with --weight travel_time)"
        )
        raise InvalidParameterError(msg)
    if args.max_snap is not None and not args.max_snap >= 0:
        msg = f"--max-snap must be >= 0 metres (inf accepts any distance), got {args.max_snap}"
        raise InvalidParameterError(msg)
    return ScenarioRequest(
        network=_network_options(args),
        source=floats("--from", args.from_, 2),  # type: ignore[arg-type]
        target=floats("--to", args.to, 2),  # type: ignore[arg-type]
        window_file=args.window_file,
        make_valid=args.make_valid,
        window_factor=args.window_factor,
        path_buffer=args.path_buffer,
        on_network=args.on_network,
        keep_clear=args.keep_clear,
        max_snap=args.max_snap,
        snap=args.snap,
        connector=args.connector,
        names=("--from", "--to"),
        **common,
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


def input_files(args: argparse.Namespace) -> list[tuple[str, Any]]:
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
