"""Real-network scenarios: one call from source options to a Network and to a Scenario."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, TypedDict

import numpy as np

from .. import _validate
from ..errors import InvalidParameterError, WindowError
from ..network import Network
from ..obstacles import SensorModel
from ..sources.endpoints import (
    SNAP_MODES,
    Snap,
    check_connected,
    default_endpoints,
    default_snap,
    snap_point,
)
from ..sources.split import split_at_snaps
from ..window import Window
from . import windows
from .base import Scenario
from .windows import (
    check_window,
    window_around_path,
    window_from_file,
    window_homothetic,
)

__all__ = ["SOURCES", "load_network", "real_scenario"]

#: The network sources of :func:`load_network` (exactly one per call); the CLI options.
SOURCES = ("place", "point", "bbox", "polygon", "osm_file", "graphml", "lines", "raster")


class _OnlineOptions(TypedDict):
    """Keywords shared by the online OpenStreetMap sources of :mod:`oopgis.sources.osm`."""

    simplify: bool
    retain_all: bool
    cache_folder: str | Path | None
    network_type: str
    directed: bool | None
    weight: str


def load_network(
    *,
    place: str | None = None,
    point: tuple[float, float] | None = None,
    dist: float | None = None,
    bbox: tuple[float, float, float, float] | None = None,
    polygon: str | Path | None = None,
    osm_file: str | Path | None = None,
    graphml: str | Path | None = None,
    lines: str | Path | None = None,
    raster: str | Path | None = None,
    network_type: str | None = None,
    simplify: bool = True,
    retain_all: bool = False,
    cache_folder: str | Path | None = None,
    layer: str | int | None = None,
    tolerance: float = 0.5,
    oneway_field: str | None = None,
    cost_field: str | None = None,
    where: str | None = None,
    node: bool = True,
    level_field: str | None = None,
    note: Callable[[str], None] | None = None,
    passable: Any = None,
    below: float | None = None,
    above: float | None = None,
    cost: bool = False,
    corner_cutting: bool = False,
    largest_component: bool = False,
    directed: bool | None = None,
    weight: str = "length",
    speed_field: str | None = None,
    network_cache: str | Path | None = None,
    osm_engine: str = "osmium",
) -> Network:
    """Build a network from exactly one source.

    The sources are the CLI's ``--place``, ``--point``/``--dist``, ``--bbox``, ``--polygon``,
    ``--osm-file``, ``--graphml``, ``--lines`` and ``--raster``.

    Parameters
    ----------
    place, point, dist, bbox, polygon : optional
        Online OpenStreetMap queries (:mod:`oopgis.sources.osm`); ``point`` is ``(lat, lon)``
        with ``dist`` metres (default 1000), ``bbox`` is ``(west, south, east, north)``.
    osm_file, graphml : str or pathlib.Path, optional
        Offline OpenStreetMap extract (``.osm``, ``.osm.bz2``, ``.osm.pbf``) or osmnx GraphML.
    lines : str or pathlib.Path, optional
        OGR line layer (:func:`oopgis.sources.lines.network_from_lines`).
    raster : str or pathlib.Path, optional
        Raster grid (:func:`oopgis.sources.raster.network_from_raster`).
    network_type : str, optional
        OSM network type; default ``"all"`` online (osmnx's) and every way of a file.
    simplify, retain_all, cache_folder
        OSM options.
    layer, tolerance, oneway_field, cost_field, where, node, level_field, note
        Line-layer options (``node=False`` trusts the layer's topology; ``note`` receives the
        one-line noding report).
    passable, below, above, cost, corner_cutting
        Raster options.
    largest_component : bool
        Keep only the largest component (line layers and rasters; OSM keeps it unless
        ``retain_all``).
    directed : bool, optional
        One-way streets one-way (OSM tags; a line layer's ``oneway_field``). Default: directed
        for OSM's drive network types (osmnx's default), undirected otherwise. Rasters are
        undirected.
    weight : {"length", "travel_time"}
        Edge weight: length in metres, or travel time in seconds (OSM: osmnx speeds; line
        layers: ``speed_field``). Disambiguation costs are then in the same unit.
    speed_field : str, optional
        Line layers, ``weight="travel_time"``: the features' speeds in km/h.
    network_cache : str or pathlib.Path, optional
        A folder caching networks built from files (``osm_file``, ``graphml``, ``lines``,
        ``raster``), keyed by the file's bytes and these options
        (:func:`oopgis.sources.cache.cached_network`); online sources use osmnx's own cache
        (``cache_folder``).
    osm_engine : {"osmium", "osmnx"}
        Reader of ``osm_file`` (:func:`oopgis.sources.osm.network_from_osm_file`'s ``engine``;
        part of the cache key).

    Returns
    -------
    Network

    Raises
    ------
    oopgis.errors.InvalidParameterError
        When not exactly one source is given.
    oopgis.errors.OopgisError
        The source's own errors (see each ``network_from_*`` function).
    """
    from ..sources import lines as _lines
    from ..sources import osm
    from ..sources import raster as _raster

    given = {k: v for k, v in {"place": place, "point": point, "bbox": bbox,
                               "polygon": polygon, "osm_file": osm_file, "graphml": graphml,
                               "lines": lines, "raster": raster}.items()
             if v is not None}  # fmt: skip
    if len(given) != 1:
        opts = ", ".join("--" + k.replace("_", "-") for k in SOURCES)
        msg = f"give exactly one network source ({opts}), got {len(given)}"
        raise InvalidParameterError(msg)
    _check_weight(weight, directed, speed_field, lines=lines, raster=raster)
    online: _OnlineOptions = {
        "simplify": simplify,
        "retain_all": retain_all,
        "cache_folder": cache_folder,
        "network_type": network_type or "all",
        "directed": directed,
        "weight": weight,
    }
    if network_cache is not None:
        return _cached_load(network_cache, given, note, locals())
    if place is not None:
        return osm.network_from_place(place, **online)
    if point is not None:
        return osm.network_from_point(point, 1000.0 if dist is None else dist, **online)
    if bbox is not None:
        return osm.network_from_bbox(bbox, **online)
    if polygon is not None:
        return osm.network_from_polygon(polygon, **online)
    if osm_file is not None:
        return osm.network_from_osm_file(
            osm_file, network_type=network_type, simplify=simplify, retain_all=retain_all,
            directed=directed, weight=weight, engine=osm_engine,
        )  # fmt: skip
    if graphml is not None:
        return osm.network_from_graphml(graphml, directed=bool(directed), weight=weight)
    if lines is not None:
        return _lines.network_from_lines(
            lines,
            layer=layer,
            where=where,
            tolerance=tolerance,
            node=node,
            level_field=level_field,
            oneway_field=oneway_field,
            cost_field=cost_field,
            largest_component=largest_component,
            note=note,
            directed=bool(directed),
            speed_field=speed_field,
        )
    assert raster is not None  # the one source given
    return _raster.network_from_raster(
        raster,
        passable=passable,
        below=below,
        above=above,
        cost=cost,
        corner_cutting=corner_cutting,
        largest_component=largest_component,
    )


#: The options of :func:`load_network` that shape a network built from a file.
_BUILD_OPTIONS = (
    "network_type", "simplify", "retain_all", "layer", "tolerance", "oneway_field", "cost_field",
    "where", "node", "level_field", "passable", "below", "above", "cost", "corner_cutting",
    "largest_component", "directed", "weight", "speed_field", "osm_engine",
)  # fmt: skip


def _cached_load(
    folder: str | Path,
    given: dict[str, Any],
    note: Callable[[str], None] | None,
    arguments: dict[str, Any],
) -> Network:
    """:func:`load_network` through the network cache (file sources only)."""
    from ..sources.cache import cached_network

    if not set(given) & {"osm_file", "graphml", "lines", "raster"}:
        msg = "--cache holds networks built from files (--osm-file, --graphml, --lines, --raster)"
        raise InvalidParameterError(msg)
    ((kind, source),) = given.items()
    options = {"source": kind, **{k: arguments[k] for k in _BUILD_OPTIONS}}
    lines: list[str] = []

    def build() -> tuple[Network, str]:
        kw = {k: arguments[k] for k in _BUILD_OPTIONS}
        net = load_network(**{kind: source}, **kw, note=lines.append)
        return net, "\n".join(lines)

    net, text, _hit = cached_network(folder, source, options, build)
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
    window: Window | None = None,
    window_file: str | Path | None = None,
    make_valid: bool = False,
    factor: float | None = None,
    path_buffer: float | None = None,
    on_network: bool = False,
    keep_clear: float | None = None,
    sensor: SensorModel | None = None,
    penalty_factor: float = 0.5,
    max_snap: float | None = None,
    point_crs: Any = "auto",
    name: str | None = None,
    snap: str | None = None,
    connector: str | None = None,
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
        as ``snap`` says (``(lon, lat)`` or ``(x, y)`` in the network CRS, see ``point_crs``)
        within ``max_snap``. Default: the nodes of the largest component nearest the
        north-west and the south-east corners of the network's extent
        (:func:`~oopgis.sources.endpoints.default_endpoints`, 0 m away by construction).
    radius, cost : float
        Disk radius and disambiguation cost, in metres (both are lengths on real data).
    window, window_file, factor, path_buffer : optional
        The insertion window, first given of: a :class:`Window` in the network CRS; the
        polygons of a vector file (any CRS, reprojected); the obstacle-free shortest path
        buffered by ``path_buffer`` metres; the network's extent scaled by ``factor``. Default:
        the network's whole extent. It must meet the network.
    make_valid : bool
        Repair invalid polygons of ``window_file`` (default: refuse them with the GEOS reason).
    on_network : bool
        Obstacle centres on the network lines inside the window (a
        :class:`~oopgis.window.LineSupport`) instead of anywhere in it.
    keep_clear : float, optional
        Remove the disks of this radius (metres) around both endpoints from the window, so no
        obstacle sits on top of the source or the target (the paper's lattice window leaves
        its endpoints outside too). ``keep_clear >= radius`` keeps every disk off them. The
        disks are centred where the endpoints meet the network: their projections (edge
        snaps) or nodes.
    sensor, penalty_factor
        As in :class:`~oopgis.scenarios.Scenario`.
    max_snap : float, optional
        Largest accepted distance from a point to the network (metres): to its projection
        (the connector's length) or to its node; default
        :func:`~oopgis.sources.endpoints.default_max_snap` (250 m on street networks, two
        cells' diagonal on rasters); ``math.inf`` accepts any distance.
    point_crs : pyproj.CRS-like or "auto"
        CRS of point endpoints (see :func:`~oopgis.sources.endpoints.snap_point`).
    name : str, optional
        Scenario name (default the network's).
    snap : {"edge", "node"}, optional
        How points snap: onto the nearest edge, or to the nearest node (the walk then starts
        at the node, and the distance is only reported). Default
        :func:`~oopgis.sources.endpoints.default_snap`: ``"edge"``, except on the paper's
        lattice (``"node"``).
    connector : {"count", "ignore"}, optional
        Edge snaps: walk the connector from each given point to the network, so that L and C
        include it (``"count"``, the default: the walk starts at the point, as QNEAT3 counts
        its entry cost), or start at the projection and only report it (``"ignore"``: QGIS
        native's cost). Refused with ``snap="node"``.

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
    onto = default_snap(network) if snap is None else snap
    if onto not in SNAP_MODES:
        msg = f"snap (--snap) must be one of {', '.join(SNAP_MODES)}, got {snap!r}"
        raise InvalidParameterError(msg)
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
    ends = [_endpoint(base, v, role, point_crs, max_snap, onto)
            for v, role in ((source, "source"), (target, "target"))]  # fmt: skip
    network, resolved = split_at_snaps(base, ends, connector=connector or "count")
    s, t = (v.node if isinstance(v, Snap) else int(v) for v in resolved)
    check_connected(network, s, t)
    if window is not None:
        win = check_window(base, window)
    elif window_file is not None:
        win = window_from_file(base, window_file, make_valid=make_valid)
    elif path_buffer is not None:
        win = window_around_path(network, s, t, path_buffer)
    else:
        win = window_homothetic(base, 1.0 if factor is None else factor)
    if keep_clear is not None:
        keep_clear = _validate.real("keep_clear", keep_clear, minimum=0.0)
        import shapely

        # where the endpoints meet the network (their nodes, or their projections)
        entry = [v.node_xy if isinstance(v, Snap) else tuple(network.xy[v]) for v in resolved]
        points = shapely.points(np.asarray(entry, dtype=np.float64))
        geom = win.geometry.difference(shapely.union_all(shapely.buffer(points, keep_clear)))
        if geom.is_empty or geom.area <= 0:
            msg = f"keep_clear = {keep_clear:g} leaves nothing of the window"
            raise WindowError(msg)
        win = check_window(base, Window(geom, crs=win.crs))
    if on_network:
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
        name=name or network.name,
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
