"""Real-data scenarios: one call from source options to a Scenario, and case-study files."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import _validate
from ..errors import InputFileError, InvalidParameterError, WindowError
from ..network import Network
from ..obstacles import Composition, SensorModel, build_composition
from ..scenario import Scenario
from ..window import Window
from .endpoints import (
    Snap,
    check_connected,
    check_window,
    snap_point,
    window_around_path,
    window_from_file,
    window_homothetic,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

#: The network sources of :func:`load_network` (exactly one per call); the CLI options.
SOURCES = ("place", "point", "bbox", "polygon", "osm_file", "graphml", "lines", "raster")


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
    passable: Any = None,
    below: float | None = None,
    above: float | None = None,
    cost: bool = False,
    corner_cutting: bool = False,
    largest_component: bool = False,
) -> Network:
    """Build a network from exactly one source (the CLI's ``--place``, ``--point``/``--dist``,
    ``--bbox``, ``--polygon``, ``--osm-file``, ``--graphml``, ``--lines``, ``--raster``).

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
    layer, tolerance, oneway_field, cost_field
        Line-layer options.
    passable, below, above, cost, corner_cutting
        Raster options.
    largest_component : bool
        Keep only the largest component (line layers and rasters; OSM keeps it unless
        ``retain_all``).

    Returns
    -------
    Network
    """
    from . import lines as _lines
    from . import osm
    from . import raster as _raster

    given = {k: v for k, v in {"place": place, "point": point, "bbox": bbox,
                               "polygon": polygon, "osm_file": osm_file, "graphml": graphml,
                               "lines": lines, "raster": raster}.items()
             if v is not None}  # fmt: skip
    if len(given) != 1:
        opts = ", ".join("--" + k.replace("_", "-") for k in SOURCES)
        msg = f"give exactly one network source ({opts}), got {len(given)}"
        raise InvalidParameterError(msg)
    online = {"simplify": simplify, "retain_all": retain_all, "cache_folder": cache_folder,
              "network_type": network_type or "all"}  # fmt: skip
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
            osm_file, network_type=network_type, simplify=simplify, retain_all=retain_all
        )
    if graphml is not None:
        return osm.network_from_graphml(graphml)
    if lines is not None:
        return _lines.network_from_lines(
            lines,
            layer=layer,
            tolerance=tolerance,
            oneway_field=oneway_field,
            cost_field=cost_field,
            largest_component=largest_component,
        )
    return _raster.network_from_raster(
        raster,
        passable=passable,
        below=below,
        above=above,
        cost=cost,
        corner_cutting=corner_cutting,
        largest_component=largest_component,
    )


def real_scenario(
    network: Network,
    source: int | Snap | tuple[float, float] | str,
    target: int | Snap | tuple[float, float] | str,
    *,
    radius: float,
    cost: float,
    window: Window | None = None,
    window_file: str | Path | None = None,
    factor: float | None = None,
    path_buffer: float | None = None,
    on_network: bool = False,
    keep_clear: float | None = None,
    sensor: SensorModel | None = None,
    penalty_factor: float = 0.5,
    max_snap: float | None = None,
    point_crs: Any = "auto",
    name: str | None = None,
) -> Scenario:
    """A :class:`~oopgis.scenario.Scenario` on a real network.

    Parameters
    ----------
    network : Network
        The network (metric CRS).
    source, target : int, Snap, tuple or str
        Node indices, or points snapped with :func:`~oopgis.sources.endpoints.snap_point`
        (``(lon, lat)`` or ``(x, y)`` in the network CRS, see ``point_crs``).
    radius, cost : float
        Disk radius and disambiguation cost, in metres (both are lengths on real data).
    window, window_file, factor, path_buffer : optional
        The insertion window, first given of: a :class:`Window` in the network CRS; the
        polygons of a vector file (any CRS, reprojected); the obstacle-free shortest path
        buffered by ``path_buffer`` metres; the network's extent scaled by ``factor``. Default:
        the network's whole extent. It must meet the network.
    on_network : bool
        Obstacle centres on the network lines inside the window (a
        :class:`~oopgis.window.LineSupport`) instead of anywhere in it.
    keep_clear : float, optional
        Remove the disks of this radius (metres) around both endpoints from the window, so no
        obstacle sits on top of the source or the target (the paper's lattice window leaves
        its endpoints outside too). ``keep_clear >= radius`` keeps every disk off them.
    sensor, penalty_factor
        As in :class:`~oopgis.scenario.Scenario`.
    max_snap : float, optional
        Largest accepted endpoint snap distance (metres).
    point_crs : pyproj.CRS-like or "auto"
        CRS of point endpoints (see :func:`~oopgis.sources.endpoints.snap_point`).
    name : str, optional
        Scenario name (default the network's).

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
    s = _node(network, source, "source", point_crs, max_snap)
    t = _node(network, target, "target", point_crs, max_snap)
    check_connected(network, s, t)
    if window is not None:
        win = check_window(network, window)
    elif window_file is not None:
        win = window_from_file(network, window_file)
    elif path_buffer is not None:
        win = window_around_path(network, s, t, path_buffer)
    else:
        win = window_homothetic(network, 1.0 if factor is None else factor)
    if keep_clear is not None:
        keep_clear = _validate.real("keep_clear", keep_clear, minimum=0.0)
        import shapely

        ends = shapely.points(network.xy[[s, t]])
        geom = win.geometry.difference(shapely.union_all(shapely.buffer(ends, keep_clear)))
        if geom.is_empty or geom.area <= 0:
            msg = f"keep_clear = {keep_clear:g} leaves nothing of the window"
            raise WindowError(msg)
        win = check_window(network, Window(geom, crs=win.crs))
    if on_network:
        from .endpoints import on_network as _on

        win = _on(network, win)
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
    )


def _node(network: Network, v: Any, name: str, crs: Any, max_snap: float | None) -> int:
    if isinstance(v, Snap):
        return v.node
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        if not 0 <= int(v) < network.n_nodes:
            msg = f"{name} = {v} is not a node of {network.name!r} (0..{network.n_nodes - 1})"
            raise InvalidParameterError(msg)
        return int(v)
    return snap_point(network, v, crs=crs, max_distance=max_snap, name=name).node


# -- case-study files -----------------------------------------------------------------------------
@dataclass(frozen=True)
class CaseStudy:
    """A scenario file loaded: the scenario, its named placements and reference figures.

    Attributes
    ----------
    name, description : str
        From the file.
    scenario : Scenario
        Network, endpoints, window (a line support when ``on_network``), radius, cost, marks.
    placements : dict
        Placement name → :func:`~oopgis.obstacles.build_composition` keywords (with
        ``pattern``); ``pattern = "none"`` is the obstacle-free baseline.
    snaps : tuple of Snap
        The source and target snaps (distances in metres).
    seed : int
        Root seed of the file's realizations.
    reference : dict
        Figures to compare with (e.g. the paper's), as given in the file.
    path : pathlib.Path
        The file.
    """

    name: str
    description: str
    scenario: Scenario
    placements: dict
    snaps: tuple[Snap, Snap]
    seed: int = 0
    reference: dict = field(default_factory=dict)
    path: Path | None = None

    def composition(self, placement: str) -> Composition | None:
        """The composition of a placement (``None`` for the obstacle-free baseline)."""
        if placement not in self.placements:
            msg = f"unknown placement {placement!r}; the file has {sorted(self.placements)}"
            raise InvalidParameterError(msg)
        params = dict(self.placements[placement])
        pattern = params.pop("pattern")
        if pattern == "none":
            return None
        return build_composition(pattern, self.scenario.window, **params)


def load_scenario(path: str | Path, *, data_dir: str | Path | None = None) -> CaseStudy:
    """Load a case-study scenario file (TOML; see ``data/scenarios/README.md``).

    Tables: ``[network]`` (keywords of :func:`load_network`; file paths relative to the
    scenario file, or to ``data_dir`` when given), ``[route]`` (``from``/``to`` points or
    nodes, ``crs``, ``max_snap``), ``[window]`` (``file`` | ``bbox`` + ``crs`` |
    ``path_buffer`` | ``factor``, and ``on_network``, ``keep_clear``), ``[obstacles]``
    (``radius``, ``cost``, ``penalty_factor``, ``sensor = [a_T, b_T, a_F, b_F]``),
    ``[placements.NAME]``
    (``pattern`` and its parameters), ``[reference]`` (free-form), ``name``, ``description``,
    ``seed``.

    Parameters
    ----------
    path : str or pathlib.Path
        The scenario file.
    data_dir : str or pathlib.Path, optional
        Folder that relative data paths are resolved against (default the file's folder).

    Returns
    -------
    CaseStudy
    """
    path = Path(path)
    try:
        spec = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        msg = f"scenario file {str(path)!r} does not exist"
        raise InputFileError(msg) from None
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        msg = f"cannot read scenario file {str(path)!r}: {exc}"
        raise InputFileError(msg) from None
    base = Path(data_dir) if data_dir is not None else path.parent
    known = {"name", "description", "seed", "network", "route", "window", "obstacles",
             "placements", "reference"}  # fmt: skip
    stray = sorted(set(spec) - known)
    if stray:
        msg = f"scenario file {str(path)!r}: unknown key(s) {', '.join(stray)}"
        raise InputFileError(msg)
    try:
        net_spec = dict(spec["network"])
        route = dict(spec["route"])
    except KeyError as exc:
        msg = f"scenario file {str(path)!r} lacks the [{exc.args[0]}] table"
        raise InputFileError(msg) from None
    for key in ("polygon", "osm_file", "graphml", "lines", "raster"):
        if key in net_spec:
            net_spec[key] = _resolve(base, net_spec[key])
    for key in ("point", "bbox"):
        if key in net_spec:
            net_spec[key] = tuple(net_spec[key])
    try:
        network = load_network(**net_spec)
    except TypeError as exc:
        msg = f"scenario file {str(path)!r}: bad [network] key: {exc}"
        raise InputFileError(msg) from None
    crs = route.get("crs", "auto")
    max_snap = route.get("max_snap")
    snaps = []
    for key in ("from", "to"):
        if key not in route:
            msg = f"scenario file {str(path)!r}: [route] needs {key!r}"
            raise InputFileError(msg)
        snaps.append(snap_point(network, tuple(route[key]), crs=crs, max_distance=max_snap,
                                name=f"route.{key}"))  # fmt: skip
    win_spec = dict(spec.get("window", {}))
    window = None
    if "bbox" in win_spec:
        window = _bbox_window(network, win_spec["bbox"], win_spec.get("crs", "EPSG:4326"))
    obst = dict(spec.get("obstacles", {}))
    sensor = None
    if "sensor" in obst:
        a_t, b_t, a_f, b_f = obst["sensor"]
        sensor = SensorModel((a_t, b_t), (a_f, b_f))
    scenario = real_scenario(
        network,
        snaps[0],
        snaps[1],
        radius=obst.get("radius", 25.0),
        cost=obst.get("cost", 50.0),
        window=window,
        window_file=_resolve(base, win_spec["file"]) if "file" in win_spec else None,
        factor=win_spec.get("factor"),
        path_buffer=win_spec.get("path_buffer"),
        on_network=bool(win_spec.get("on_network", False)),
        keep_clear=win_spec.get("keep_clear"),
        sensor=sensor,
        penalty_factor=obst.get("penalty_factor", 0.5),
        name=spec.get("name", path.stem),
    )
    placements = {str(k): dict(v) for k, v in spec.get("placements", {}).items()}
    for k, v in placements.items():
        if "pattern" not in v:
            msg = f"scenario file {str(path)!r}: placement {k!r} needs a pattern"
            raise InputFileError(msg)
    case = CaseStudy(
        name=str(spec.get("name", path.stem)),
        description=str(spec.get("description", "")),
        scenario=scenario,
        placements=placements,
        snaps=(snaps[0], snaps[1]),
        seed=int(spec.get("seed", 0)),
        reference=dict(spec.get("reference", {})),
        path=path,
    )
    for k in placements:  # validate every placement now, not at the first realization
        case.composition(k)
    return case


def _resolve(base: Path, value: str) -> Path:
    p = Path(value).expanduser()
    return p if p.is_absolute() else (base / p).resolve()


def _bbox_window(network: Network, bbox, crs: Any) -> Window:
    import shapely

    try:
        xmin, ymin, xmax, ymax = (float(v) for v in bbox)
    except (TypeError, ValueError):
        msg = f"window bbox must be (xmin, ymin, xmax, ymax), got {bbox!r}"
        raise InvalidParameterError(msg) from None
    box = shapely.box(xmin, ymin, xmax, ymax)
    from ..network import _as_crs

    src = _as_crs(crs)
    if src is not None and network.crs is not None and not src.equals(network.crs):
        from ..window import _reproject

        return _reproject(box, src, network.crs)
    return Window(box, crs=network.crs)
