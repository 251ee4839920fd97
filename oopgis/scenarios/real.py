"""Real-network scenarios: one call from source options to a Network and to a Scenario."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import _validate
from ..errors import InvalidParameterError, WindowError
from ..network import Network
from ..obstacles import SensorModel
from ..sources.endpoints import (
    Snap,
    check_connected,
    default_endpoints,
    default_snap,
    snap_point,
)
from ..sources.options import LinesOptions, OsmOptions, RasterOptions, SnapOptions
from ..sources.split import split_at_snaps
from ..window import Window
from . import windows
from .base import Scenario
from .options import WindowOptions
from .windows import (
    check_window,
    window_around_path,
    window_from_file,
    window_homothetic,
)

__all__ = ["NETWORK_KEYS", "SOURCES", "load_network", "load_network_from_mapping", "real_scenario"]

#: The network sources of :func:`load_network` (exactly one per call); the CLI options.
SOURCES = ("place", "point", "bbox", "polygon", "osm_file", "graphml", "lines", "raster")


#: The sources each option object applies to (graphml reads none of them).
_OPTION_SOURCES: dict[type, tuple[str, ...]] = {
    OsmOptions: ("place", "point", "bbox", "polygon", "osm_file"),
    LinesOptions: ("lines",),
    RasterOptions: ("raster",),
}

#: The flat keywords of :func:`load_network_from_mapping`: option object fields by keyword.
_OSM_KEYS = {"network_type": "network_type", "simplify": "simplify",
             "retain_all": "retain_all", "cache_folder": "cache_folder",
             "osm_engine": "engine", "dist": "dist"}  # fmt: skip
_LINES_KEYS = {"layer": "layer", "tolerance": "tolerance", "oneway_field": "oneway_field",
               "cost_field": "cost_field", "where": "where", "node": "node",
               "level_field": "level_field", "speed_field": "speed_field"}  # fmt: skip
_RASTER_KEYS = {"passable": "passable", "below": "below", "above": "above", "cost": "cost",
                "corner_cutting": "corner_cutting"}  # fmt: skip
_SHARED_KEYS = ("largest_component", "directed", "weight", "network_cache", "note")


@dataclass(frozen=True)
class _Build:
    """Every option shaping a network: the three option objects and the shared ones."""

    osm: OsmOptions
    lines: LinesOptions
    raster: RasterOptions
    largest_component: bool
    directed: bool | None
    weight: str

    def flat(self) -> dict[str, Any]:
        """Return the options keyed as the network cache has always keyed them."""
        o, li, r = self.osm, self.lines, self.raster
        return {
            "network_type": o.network_type, "simplify": o.simplify, "retain_all": o.retain_all,
            "layer": li.layer, "tolerance": li.tolerance, "oneway_field": li.oneway_field,
            "cost_field": li.cost_field, "where": li.where, "node": li.node,
            "level_field": li.level_field, "passable": r.passable, "below": r.below,
            "above": r.above, "cost": r.cost, "corner_cutting": r.corner_cutting,
            "largest_component": self.largest_component, "directed": self.directed,
            "weight": self.weight, "speed_field": li.speed_field, "osm_engine": o.engine,
            # options added since: keyed only when set, so earlier keys (and caches) hold
            **({} if li.oneway == "warn" else {"oneway": li.oneway}),
            **({} if li.cost_mode == "weight" else {"cost_mode": li.cost_mode}),
        }  # fmt: skip


def load_network(
    source: str,
    value: Any,
    *,
    options: OsmOptions | LinesOptions | RasterOptions | None = None,
    directed: bool | None = None,
    weight: str = "length",
    largest_component: bool = False,
    network_cache: str | Path | None = None,
    note: Callable[[str], None] | None = None,
) -> Network:
    """Build a network from one source.

    The sources (:data:`SOURCES`) are the CLI's ``--place``, ``--point``/``--dist``,
    ``--bbox``, ``--polygon``, ``--osm-file``, ``--graphml``, ``--lines`` and ``--raster``.
    Scenario files and :class:`~oopgis.scenarios.assemble.ScenarioRequest` give the flat
    keywords of :func:`load_network_from_mapping` instead.

    Parameters
    ----------
    source : str
        One of :data:`SOURCES`.
    value : str, pathlib.Path or tuple
        The source: ``place`` a place name, ``point`` ``(lat, lon)`` (``dist`` metres around
        it, :class:`~oopgis.sources.options.OsmOptions`), ``bbox``
        ``(west, south, east, north)``, ``polygon`` a vector file, ``osm_file`` an OSM extract
        (``.osm``, ``.osm.bz2``, ``.osm.pbf``), ``graphml`` an osmnx GraphML file, ``lines``
        an OGR line layer (:func:`oopgis.sources.lines.network_from_lines`), ``raster`` a
        raster grid (:func:`oopgis.sources.raster.network_from_raster`).
    options : OsmOptions, LinesOptions or RasterOptions, optional
        The source's options (:mod:`oopgis.sources.options`): OSM options for ``place``,
        ``point``, ``bbox``, ``polygon`` and ``osm_file``, line-layer options for ``lines``,
        raster options for ``raster``; default their defaults. ``graphml`` takes none.
    directed : bool, optional
        One-way streets one-way (OSM tags; a line layer's ``oneway_field``). Default: directed
        for OSM's drive network types (osmnx's default), undirected otherwise. Rasters are
        undirected.
    weight : {"length", "travel_time"}
        Edge weight: length in metres, or travel time in seconds (OSM: osmnx speeds; line
        layers: :attr:`~oopgis.sources.options.LinesOptions.speed_field`). Disambiguation
        costs are then in the same unit.
    largest_component : bool
        Keep only the largest component (line layers and rasters; OSM keeps it unless
        ``retain_all``).
    network_cache : str or pathlib.Path, optional
        A folder caching networks built from files (``osm_file``, ``graphml``, ``lines``,
        ``raster``), keyed by the file's bytes and these options
        (:func:`oopgis.sources.cache.cached_network`); online sources use osmnx's own cache
        (:attr:`~oopgis.sources.options.OsmOptions.cache_folder`).
    note : callable, optional
        Receives the line layer's one-line noding report and the network cache's lines.

    Returns
    -------
    Network

    Raises
    ------
    oopgis.errors.InvalidParameterError
        An unknown source, no source value, or options of another source kind.
    oopgis.errors.OopgisError
        The source's own errors (see each ``network_from_*`` function).
    """
    if source not in SOURCES:
        msg = f"source must be one of {', '.join(SOURCES)}, got {source!r}"
        raise InvalidParameterError(msg)
    if options is not None:
        kinds = _OPTION_SOURCES.get(type(options))
        if kinds is None:
            msg = (
                "options must be an OsmOptions, LinesOptions or RasterOptions, got "
                f"{type(options).__name__}"
            )
            raise InvalidParameterError(msg)
        if source not in kinds:
            msg = (
                f"{type(options).__name__} are options of the {', '.join(kinds)} source(s), "
                f"not of {source!r}"
            )
            raise InvalidParameterError(msg)
    build = _Build(
        osm=options if isinstance(options, OsmOptions) else OsmOptions(),
        lines=options if isinstance(options, LinesOptions) else LinesOptions(),
        raster=options if isinstance(options, RasterOptions) else RasterOptions(),
        largest_component=largest_component,
        directed=directed,
        weight=weight,
    )
    given = {} if value is None else {source: value}
    return _load(given, build, network_cache, note)


def load_network_from_mapping(spec: Mapping[str, Any]) -> Network:
    """Build a network from flat keywords: a source key and the options of every source kind.

    The keys of a scenario file's ``[network]`` table and of
    :attr:`~oopgis.scenarios.assemble.ScenarioRequest.network`: the sources of
    :data:`SOURCES` (exactly one not ``None``), the fields of
    :class:`~oopgis.sources.options.OsmOptions` (its ``engine`` keyed ``osm_engine``),
    :class:`~oopgis.sources.options.LinesOptions` and
    :class:`~oopgis.sources.options.RasterOptions`, and ``largest_component``, ``directed``,
    ``weight``, ``network_cache`` and ``note`` (see :func:`load_network`). Options of another
    source kind than the one given are ignored (``speed_field`` is refused without
    ``lines``).

    Parameters
    ----------
    spec : mapping of str
        The keywords.

    Returns
    -------
    Network

    Raises
    ------
    TypeError
        An unknown key (``load_network() got an unexpected keyword argument ...``).
    oopgis.errors.InvalidParameterError
        When not exactly one source is given.
    oopgis.errors.OopgisError
        The source's own errors (see each ``network_from_*`` function).
    """
    kw = dict(spec)
    for key in kw:
        if key not in NETWORK_KEYS:
            # the message a keyword call of the flat load_network gave, which files.py reports
            msg = f"load_network() got an unexpected keyword argument {key!r}"
            raise TypeError(msg)
    build = _Build(
        osm=OsmOptions(**{f: kw[k] for k, f in _OSM_KEYS.items() if k in kw}),
        lines=LinesOptions(**{f: kw[k] for k, f in _LINES_KEYS.items() if k in kw}),
        raster=RasterOptions(**{f: kw[k] for k, f in _RASTER_KEYS.items() if k in kw}),
        largest_component=kw.get("largest_component", False),
        directed=kw.get("directed"),
        weight=kw.get("weight", "length"),
    )
    given = {k: kw[k] for k in SOURCES if kw.get(k) is not None}
    return _load(given, build, kw.get("network_cache"), kw.get("note"))


#: The keys :func:`load_network_from_mapping` accepts (a scenario file's ``[network]`` table).
NETWORK_KEYS = frozenset((*SOURCES, *_OSM_KEYS, *_LINES_KEYS, *_RASTER_KEYS, *_SHARED_KEYS))


def _load(
    given: dict[str, Any],
    build: _Build,
    network_cache: str | Path | None,
    note: Callable[[str], None] | None,
) -> Network:
    """Build the network of the one source in ``given`` (else refused) with ``build``."""
    from ..sources import lines as _lines
    from ..sources import osm
    from ..sources import raster as _raster

    if len(given) != 1:
        opts = ", ".join("--" + k.replace("_", "-") for k in SOURCES)
        msg = f"give exactly one network source ({opts}), got {len(given)}"
        raise InvalidParameterError(msg)
    o, li, r = build.osm, build.lines, build.raster
    directed, weight = build.directed, build.weight
    _check_weight(weight, directed, li.speed_field, lines=given.get("lines"),
                  raster=given.get("raster"))  # fmt: skip
    if network_cache is not None:
        return _cached_load(network_cache, given, note, build)
    ((kind, value),) = given.items()
    online: dict[str, Callable[..., Network]] = {
        "place": osm.network_from_place,
        "point": osm.network_from_point,
        "bbox": osm.network_from_bbox,
        "polygon": osm.network_from_polygon,
    }
    if kind in online:
        return online[kind](value, options=o, directed=directed, weight=weight)
    if kind == "osm_file":
        return osm.network_from_osm_file(
            value, network_type=o.network_type, simplify=o.simplify, retain_all=o.retain_all,
            directed=directed, weight=weight, engine=o.engine,
        )  # fmt: skip
    if kind == "graphml":
        return osm.network_from_graphml(value, directed=bool(directed), weight=weight)
    if kind == "lines":
        return _lines.network_from_lines(
            value, options=li, directed=bool(directed), largest_component=build.largest_component,
            note=note,
        )  # fmt: skip
    return _raster.network_from_raster(value, options=r, largest_component=build.largest_component)


def _cached_load(
    folder: str | Path,
    given: dict[str, Any],
    note: Callable[[str], None] | None,
    build: _Build,
) -> Network:
    """:func:`load_network` through the network cache (file sources only)."""
    from ..sources.cache import cached_network

    if not set(given) & {"osm_file", "graphml", "lines", "raster"}:
        msg = "--cache holds networks built from files (--osm-file, --graphml, --lines, --raster)"
        raise InvalidParameterError(msg)
    ((kind, source),) = given.items()
    options = {"source": kind, **build.flat()}
    lines: list[str] = []

    def make() -> tuple[Network, str]:
        net = _load(given, build, None, lines.append)
        return net, "\n".join(lines)

    net, text, _hit = cached_network(folder, source, options, make)
    if note is not None:
        for line in text.splitlines():  # a miss: the build's lines, after any cache line
            note(line)
    return net


def _check_weight(
    weight: str, directed: bool | None, speed_field: str | None, *, lines: Any, raster: Any
) -> None:
    """Refuse weights and directions the chosen source cannot give."""
    from ..network import WEIGHTS

    if weight not in WEIGHTS:
        msg = f"weight (--weight) must be one of {', '.join(WEIGHTS)}, got {weight!r}"
        raise InvalidParameterError(msg)
    if raster is not None and (directed or weight != "length"):
        msg = "raster networks are undirected and weighted by length (no --directed, --weight)"
        raise InvalidParameterError(msg)
    if lines is not None and (weight == "travel_time") != (speed_field is not None):
        msg = (
            "travel times on a line layer need its speeds: give --weight travel_time with "
            "--speed-field FIELD (km/h), both or neither"
        )
        raise InvalidParameterError(msg)
    if lines is None and speed_field is not None:
        msg = "--speed-field is a line-layer option (--lines); OSM speeds come from osmnx"
        raise InvalidParameterError(msg)


def real_scenario(
    network: Network,
    source: int | Snap | tuple[float, float] | str | None = None,
    target: int | Snap | tuple[float, float] | str | None = None,
    *,
    radius: float,
    cost: float,
    window: WindowOptions | None = None,
    snapping: SnapOptions | None = None,
    sensor: SensorModel | None = None,
    penalty_factor: float = 0.5,
) -> Scenario:
    """Build a :class:`~oopgis.scenarios.Scenario` on a real network.

    Points are projected onto the nearest edge by default (``snap="edge"``, as QGIS's native
    shortest path and QNEAT3 do): the scenario's network is then a copy of ``network`` with
    the snapped edges split at the projections and, with ``connector="count"``, a connector
    from each given point to its projection
    (:func:`~oopgis.sources.split.split_at_snaps`), walked like any edge so that the
    route's length and cost include it. Obstacles act on network edges only, never on a
    connector. The window is built on ``network`` itself (``path_buffer``: around the path
    between the endpoints, connectors included).

    Parameters
    ----------
    network : Network
        The network (metric CRS).
    source, target : int, Snap, tuple or str, optional
        Node indices, snaps (:func:`~oopgis.sources.endpoints.snap_point`), or points snapped
        as ``snapping`` says (``(lon, lat)`` or ``(x, y)`` in the network CRS, see its
        ``point_crs``) within its ``max_snap``. Default: the nodes of the largest component
        nearest the north-west and the south-east corners of the network's extent
        (:func:`~oopgis.sources.endpoints.default_endpoints`, 0 m away by construction).
    radius, cost : float
        Disk radius and disambiguation cost, in metres (both are lengths on real data).
    window : WindowOptions, optional
        The insertion window (:class:`~oopgis.scenarios.options.WindowOptions`): a
        :class:`Window` in the network CRS, the polygons of a vector file, the obstacle-free
        shortest path buffered, or the network's extent scaled; default the network's whole
        extent. It must meet the network; ``keep_clear`` and ``on_network`` shape it further.
    snapping : SnapOptions, optional
        How points snap (:class:`~oopgis.sources.options.SnapOptions`): onto the nearest edge
        or to the nearest node, the connector counted or ignored, within ``max_snap`` metres,
        in ``point_crs``; default ``SnapOptions()``. ``connector`` is refused with node snaps.
    sensor, penalty_factor
        As in :class:`~oopgis.scenarios.Scenario`. The scenario is named after the network
        (``dataclasses.replace(scenario, name=...)`` renames it).

    Returns
    -------
    Scenario

    Raises
    ------
    oopgis.errors.NetworkError
        Endpoints outside the network, too far from it, or not connected.
    oopgis.errors.WindowError
        A window not meeting the network.
    """
    snapping = SnapOptions() if snapping is None else snapping
    opts = WindowOptions() if window is None else window
    snap, connector = snapping.snap, snapping.connector
    onto = default_snap(network) if snap is None else snap  # SnapOptions checked ``snap``
    if onto == "node" and connector is not None:
        msg = (
            f"connector (--connector) {connector!r} is an option of edge snaps (--snap edge); "
            "a node snap starts the walk at its node"
        )
        raise InvalidParameterError(msg)
    if source is None or target is None:
        defaults = default_endpoints(network)
        source = defaults[0] if source is None else source
        target = defaults[1] if target is None else target
    base = network
    ends = [_endpoint(base, v, role, snapping.point_crs, snapping.max_snap, onto)
            for v, role in ((source, "source"), (target, "target"))]  # fmt: skip
    network, resolved = split_at_snaps(base, ends, connector=connector or "count")
    s, t = (v.node if isinstance(v, Snap) else int(v) for v in resolved)
    check_connected(network, s, t)
    if opts.window is not None:
        win = check_window(base, opts.window)
    elif opts.window_file is not None:
        win = window_from_file(base, opts.window_file, make_valid=opts.make_valid)
    elif opts.path_buffer is not None:
        win = window_around_path(network, s, t, opts.path_buffer)
    else:
        win = window_homothetic(base, 1.0 if opts.factor is None else opts.factor)
    if opts.keep_clear is not None:
        keep_clear = _validate.real("keep_clear", opts.keep_clear, minimum=0.0)
        import shapely

        # where the endpoints meet the network (their nodes, or their projections)
        entry = [v.node_xy if isinstance(v, Snap) else tuple(network.xy[v]) for v in resolved]
        points = shapely.points(np.asarray(entry, dtype=np.float64))
        geom = win.geometry.difference(shapely.union_all(shapely.buffer(points, keep_clear)))
        if geom.is_empty or geom.area <= 0:
            msg = f"keep_clear = {keep_clear:g} leaves nothing of the window"
            raise WindowError(msg)
        win = check_window(base, Window(geom, crs=win.crs))
    if opts.on_network:
        win = windows.on_network(base, win)
    radius = _validate.real("radius", radius, positive=True)
    cost = _validate.real("cost", cost, minimum=0.0)
    penalty_factor = _validate.real("penalty_factor", penalty_factor, minimum=0.0)
    return Scenario(
        network=network,
        source=s,
        target=t,
        window=win,
        radius=float(radius),
        cost=float(cost),
        sensor=sensor or SensorModel(),
        penalty_factor=float(penalty_factor),
        name=network.name,
        snaps=_snaps_of(network, resolved),
    )


def _endpoint(
    network: Network, v: Any, name: str, crs: Any, max_snap: float | None, onto: str
) -> Snap | int:
    """Return an endpoint as a node index, or a snap on ``network`` (pending for edge snaps)."""
    if isinstance(v, Snap):
        return v
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        if not 0 <= int(v) < network.n_nodes:
            msg = f"{name} = {v} is not a node of {network.name!r} (0..{network.n_nodes - 1})"
            raise InvalidParameterError(msg)
        return int(v)
    return snap_point(network, v, crs=crs, max_distance=max_snap, name=name, onto=onto)


def _snaps_of(network: Network, ends: tuple[Any, ...]) -> tuple[Snap, Snap]:
    """Return the two endpoints as snaps (a node index: its node, 0 m away)."""
    out = []
    for v in ends:
        if not isinstance(v, Snap):
            x, y = (float(c) for c in network.xy[int(v)])
            v = Snap(node=int(v), distance=0.0, point=(x, y), node_xy=(x, y))
        out.append(v)
    return out[0], out[1]
