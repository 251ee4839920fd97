"""OpenStreetMap street networks (osmnx): online queries, offline extracts and GraphML."""

from __future__ import annotations

import re
import tempfile
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pyproj
import shapely
import shapely.ops
from shapely.geometry.base import BaseGeometry

from .._optional import require
from .._validate import fold_legacy
from ..errors import InputFileError, InvalidParameterError
from ..network import Network
from .options import OsmOptions

# the probe and its helpers are osm_online's; _probe_targets and _unreachable are re-exported
from .osm_online import (  # noqa: F401
    PROBE_ENV,
    PROBE_TIMEOUT,
    _first_line,
    _online,
    _osmnx,
    _probe_targets,
    _settings,
    _unreachable,
)

if TYPE_CHECKING:
    import networkx as nx

__all__ = [
    "DIRECTED_TYPES",
    "NETWORK_TYPES",
    "OSM_ATTRIBUTION",
    "OSM_ENGINES",
    "OSM_SUFFIXES",
    "PROBE_ENV",
    "PROBE_TIMEOUT",
    "graph_to_network",
    "network_from_bbox",
    "network_from_graphml",
    "network_from_osm_file",
    "network_from_place",
    "network_from_point",
    "network_from_polygon",
]


#: Attribution every layer built from OpenStreetMap data must carry.
OSM_ATTRIBUTION = "© OpenStreetMap contributors, ODbL 1.0"

#: osmnx's network types (the filters of :func:`._osm_arrays._rules.network_filter`).
NETWORK_TYPES = ("all", "all_public", "bike", "drive", "drive_service", "walk")

#: The network types read directed by default (as osmnx builds them: one-way streets one-way).
DIRECTED_TYPES = ("drive", "drive_service")

#: Suffixes read by :func:`network_from_osm_file`.
OSM_SUFFIXES = (".osm", ".xml", ".osm.bz2", ".xml.bz2", ".osm.pbf", ".pbf")

#: Readers of :func:`network_from_osm_file`: pyosmium building the arrays directly (the
#: default, the same network several times faster), or osmnx's graph converted.
OSM_ENGINES = ("osmium", "osmnx")


# -- online queries -------------------------------------------------------------------------------
def _osm_options(
    func: str, options: OsmOptions | None, legacy: dict[str, Any]
) -> tuple[OsmOptions, str]:
    """Return an online loader's options (deprecated keywords folded in), its network type."""
    (o,) = fold_legacy(func, legacy, ("options", OsmOptions, options), stacklevel=4)
    network_type = o.network_type or "all"
    _check_network_type(network_type)
    return o, network_type


def network_from_place(
    query: str | dict,
    *,
    options: OsmOptions | None = None,
    which_result: int | None = None,
    directed: bool | None = None,
    weight: str = "length",
    **legacy: Any,
) -> Network:
    """Street network of a geocoded place (osmnx ``graph_from_place``), in its UTM zone.

    Parameters
    ----------
    query : str or dict
        Place to geocode with Nominatim, e.g. ``"Auburn, Alabama, USA"``.
    options : OsmOptions, optional
        The query's options (:class:`~oopgis.sources.options.OsmOptions`; its ``engine`` and
        ``dist`` are other sources'): ``network_type`` one of :data:`NETWORK_TYPES` (osmnx's
        filters; default ``"all"``); ``simplify`` the topology (osmnx: interstitial nodes
        become curved edge geometries); ``retain_all`` to keep every component (default only
        the largest, weakly, connected one); ``cache_folder`` the osmnx HTTP cache folder for
        this call (default ``osmnx.settings.cache_folder``; cached responses are used without
        network access).
    which_result : int, optional
        Which Nominatim result to use (osmnx's default picks the first polygon).
    directed : bool, optional
        Keep one-way streets one-way (:meth:`Network.from_osmnx
        <oopgis.network.Network.from_osmnx>`); default: directed for the drive network types
        (:data:`DIRECTED_TYPES`, as osmnx), undirected otherwise.
    weight : {"length", "travel_time"}
        Edge weight: length in metres, or travel time in seconds (osmnx speeds).
    **legacy
        Deprecated: ``network_type``, ``simplify``, ``retain_all`` and ``cache_folder`` as
        keywords (a :class:`DeprecationWarning`).

    Returns
    -------
    Network
        Projected to the local UTM zone, edges with their real geometry,
        attribution :data:`OSM_ATTRIBUTION`.

    Raises
    ------
    oopgis.errors.SourceUnavailableError
        Without network access (the message names ``--osm-file``, the offline route). Every
        online source first probes OpenStreetMap's hosts
        (:data:`~oopgis.sources.osm_online.PROBE_TIMEOUT` seconds,
        :data:`~oopgis.sources.osm_online.PROBE_ENV` overrides them); unreachable, only
        osmnx's cache answers and a query not in it fails within seconds.
    """
    ox = _osmnx()
    o, network_type = _osm_options("network_from_place", options, legacy)
    kwargs = {"network_type": network_type, "simplify": o.simplify, "retain_all": o.retain_all}
    if which_result is not None:
        kwargs["which_result"] = which_result
    G = _online(ox.graph_from_place, (query,), kwargs, f"place {query!r}", o.cache_folder,
                nominatim=True)  # fmt: skip
    return graph_to_network(G, name=str(query), **_conversion(network_type, directed, weight))


def network_from_point(
    center: tuple[float, float],
    dist: float | None = None,
    *,
    options: OsmOptions | None = None,
    dist_type: str = "bbox",
    directed: bool | None = None,
    weight: str = "length",
    **legacy: Any,
) -> Network:
    """Download the street network within ``dist`` metres of ``center = (lat, lon)``.

    Through osmnx ``graph_from_point``; projected to its UTM zone.

    Parameters
    ----------
    center : tuple of float
        ``(lat, lon)`` in degrees, osmnx's order (the CLI's ``--point LON,LAT``).
    dist : float, optional
        Distance in metres (> 0); default ``options.dist``, else 1000.
    options : OsmOptions, optional
        ``network_type`` (default ``"all"``), ``simplify``, ``retain_all`` and
        ``cache_folder``, as in :func:`network_from_place`, and ``dist``
        (:class:`~oopgis.sources.options.OsmOptions`; its ``engine`` is a file option).
    dist_type : {"bbox", "network"}
        osmnx's meaning of ``dist``.
    directed, weight
        As in :func:`network_from_place`.
    **legacy
        Deprecated: ``network_type``, ``simplify``, ``retain_all`` and ``cache_folder`` as
        keywords (a :class:`DeprecationWarning`).

    Returns
    -------
    Network

    Raises
    ------
    oopgis.errors.InvalidParameterError
        A ``dist`` that is not positive, or that differs from ``options.dist``.
    """
    ox = _osmnx()
    o, network_type = _osm_options("network_from_point", options, legacy)
    if dist is not None and o.dist is not None and dist != o.dist:
        msg = f"give dist ({dist!r}) or options.dist ({o.dist!r}), not both"
        raise InvalidParameterError(msg)
    dist = (1000.0 if o.dist is None else o.dist) if dist is None else dist
    lat, lon = _latlon(center)
    if not (np.isfinite(dist) and dist > 0):
        msg = f"dist must be a positive number of metres, got {dist!r}"
        raise InvalidParameterError(msg)
    kwargs = {"dist": float(dist), "dist_type": dist_type, "network_type": network_type,
              "simplify": o.simplify, "retain_all": o.retain_all}  # fmt: skip
    where = f"{lon:g},{lat:g} (lon,lat)"  # the order of every point option, whatever osmnx's
    G = _online(ox.graph_from_point, ((lat, lon),), kwargs, f"point {where}", o.cache_folder)
    return graph_to_network(G, name=f"OSM {network_type} within {dist:g} m of {where}",
                            **_conversion(network_type, directed, weight))  # fmt: skip


def network_from_bbox(
    bbox: tuple[float, float, float, float],
    *,
    options: OsmOptions | None = None,
    directed: bool | None = None,
    weight: str = "length",
    **legacy: Any,
) -> Network:
    """Download the street network in ``bbox = (west, south, east, north)`` degrees.

    Through osmnx ``graph_from_bbox`` (the CLI's ``--bbox W,S,E,N``); projected to its UTM
    zone.

    Parameters
    ----------
    bbox : tuple of float
        ``(west, south, east, north)`` = osmnx 2's ``(left, bottom, right, top)``.
    options, directed, weight, **legacy
        As in :func:`network_from_place`.

    Returns
    -------
    Network
    """
    ox = _osmnx()
    o, network_type = _osm_options("network_from_bbox", options, legacy)
    try:
        west, south, east, north = (float(v) for v in bbox)
    except (TypeError, ValueError):
        msg = f"bbox must be (west, south, east, north) in degrees, got {bbox!r}"
        raise InvalidParameterError(msg) from None
    if not (-180 <= west < east <= 180 and -90 <= south < north <= 90):
        msg = f"bbox {bbox!r} needs -180 <= west < east <= 180 and -90 <= south < north <= 90"
        raise InvalidParameterError(msg)
    kwargs = {"network_type": network_type, "simplify": o.simplify, "retain_all": o.retain_all}
    G = _online(ox.graph_from_bbox, ((west, south, east, north),), kwargs, f"bbox {bbox}",
                o.cache_folder)  # fmt: skip
    return graph_to_network(G, name=f"OSM {network_type} in bbox {west},{south},{east},{north}",
                            **_conversion(network_type, directed, weight))  # fmt: skip


def network_from_polygon(
    polygon: BaseGeometry | str | Path,
    *,
    crs: Any = "EPSG:4326",
    options: OsmOptions | None = None,
    directed: bool | None = None,
    weight: str = "length",
    **legacy: Any,
) -> Network:
    """Street network inside a polygon (osmnx ``graph_from_polygon``), in its UTM zone.

    Parameters
    ----------
    polygon : shapely.Polygon, shapely.MultiPolygon, str or pathlib.Path
        The boundary, or a vector file whose polygons are united (any CRS; the CLI's
        ``--polygon FILE``).
    crs : pyproj.CRS-like
        CRS of a geometry given directly (default longitude/latitude).
    options, directed, weight, **legacy
        As in :func:`network_from_place`.

    Returns
    -------
    Network
    """
    ox = _osmnx()
    o, network_type = _osm_options("network_from_polygon", options, legacy)
    if isinstance(polygon, (str, Path)):
        geom, src = _polygon_file(Path(polygon))
    else:
        geom, src = polygon, pyproj.CRS.from_user_input(crs)
    if not isinstance(geom, (shapely.Polygon, shapely.MultiPolygon)) or geom.is_empty:
        msg = f"polygon must be a non-empty Polygon or MultiPolygon, got {geom.geom_type}"
        raise InvalidParameterError(msg)
    if src is None:
        msg = f"polygon {polygon!r} has no CRS; give it one (lon/lat or projected)"
        raise InvalidParameterError(msg)
    if not src.equals(pyproj.CRS.from_epsg(4326)):
        tr = pyproj.Transformer.from_crs(src, "EPSG:4326", always_xy=True)
        geom = shapely.transform(geom, lambda xy: np.column_stack(tr.transform(*xy.T)))
    kwargs = {"network_type": network_type, "simplify": o.simplify, "retain_all": o.retain_all}
    G = _online(ox.graph_from_polygon, (geom,), kwargs, "polygon", o.cache_folder)
    return graph_to_network(G, name=f"OSM {network_type} in polygon",
                            **_conversion(network_type, directed, weight))  # fmt: skip


# -- offline files --------------------------------------------------------------------------------
def network_from_osm_file(
    path: str | Path,
    *,
    network_type: str | None = None,
    simplify: bool = True,
    retain_all: bool = False,
    directed: bool | None = None,
    weight: str = "length",
    engine: str = "osmium",
) -> Network:
    """Read the street network of an OSM extract.

    ``engine="osmium"`` (default) reads the file with pyosmium and builds the network's arrays
    directly, following osmnx's rules (way filter, one-way, simplification, projection) and
    :func:`graph_to_network`'s conversion: the network ``engine="osmnx"`` gives, the same node
    ids in the same order, edges, geometries, lengths, one-way flags and attributes. Where a
    file holds a pattern it does not reproduce (coordinates finer than 1e-7°, a node osmnx's
    simplification walks into a dead end, a reference to a missing node...), it warns in one
    line and falls back to osmnx. ``engine="osmnx"``: ``.osm``/``.osm.bz2`` through osmnx
    ``graph_from_xml``; ``.osm.pbf`` through pyosmium, converted to XML in a temporary file.

    Parameters
    ----------
    path : str or pathlib.Path
        The extract (the CLI's ``--osm-file``).
    network_type : str, optional
        Keep only the ways osmnx's filter of this type keeps (:data:`NETWORK_TYPES`, applied to
        the ways' tags before simplification). Default ``None``: every way of the file, exactly
        as ``osmnx.graph_from_xml`` reads it.
    simplify, retain_all : bool
        As in :func:`network_from_place` (``retain_all=True`` keeps every component).
    directed, weight
        As in :func:`network_from_place` (directed by default for the drive types).
    engine : {"osmium", "osmnx"}
        The reader (:data:`OSM_ENGINES`).

    Returns
    -------
    Network
        Projected to the local UTM zone, with the edges' real geometry.

    Raises
    ------
    oopgis.errors.InputFileError
        Missing, unreadable, truncated or street-less file.
    """
    path = Path(path)
    if network_type is not None:
        _check_network_type(network_type)
    if not path.is_file():
        msg = f"OSM file {str(path)!r} does not exist"
        raise InputFileError(msg)
    name = path.name
    lower = name.lower()
    conversion = _conversion(network_type, directed, weight)
    if not lower.endswith(OSM_SUFFIXES):
        msg = f"OSM file {str(path)!r} must end in one of {', '.join(OSM_SUFFIXES)}"
        raise InputFileError(msg)
    if engine not in OSM_ENGINES:
        msg = f"engine must be one of {', '.join(OSM_ENGINES)}, got {engine!r}"
        raise InvalidParameterError(msg)
    if engine == "osmium":
        net = _read_osmium(path, network_type, simplify, retain_all, conversion)
        if net is not None:
            return net
    # osmnx's walking networks are two-way whatever the one-way tags (directed or not)
    both = conversion["directed"] and network_type in _osmnx().settings.bidirectional_network_types
    if lower.endswith(".pbf"):
        with tempfile.TemporaryDirectory(prefix="oopgis-pbf-") as tmp:
            xml = Path(tmp) / (name[: -len(".pbf")].removesuffix(".osm") + ".osm")
            _pbf_to_xml(path, xml)
            G = _read_xml(xml, path, network_type, simplify, retain_all, both=both)
    else:
        G = _read_xml(path, path, network_type, simplify, retain_all, both=both)
    return graph_to_network(G, name=name, **conversion)


def _read_osmium(
    path: Path,
    network_type: str | None,
    simplify: bool,
    retain_all: bool,
    conversion: dict[str, Any],
) -> Network | None:
    """:func:`network_from_osm_file` with pyosmium; ``None``: read it with osmnx instead."""
    from . import _osm_arrays

    try:
        net = _osm_arrays.read_osm_arrays(
            path,
            network_type=network_type,
            simplify=simplify,
            retain_all=retain_all,
            directed=conversion["directed"],
            weight=conversion["weight"],
            name=path.name,
            attribution=OSM_ATTRIBUTION,
        )
    except _osm_arrays.Unsupported as exc:
        msg = f"OSM file {str(path)!r}: {exc}; reading it with osmnx instead (engine='osmnx')"
        warnings.warn(msg, UserWarning, stacklevel=3)
        return None
    except _osm_arrays.Unreadable as exc:
        msg = (
            f"cannot read OSM file {str(path)!r} (unreadable, truncated or without streets): "
            f"{_first_line(exc)}"
        )
        raise InputFileError(msg) from None
    if net is None:
        what = f"no {network_type} street" if network_type else "no street"
        msg = f"OSM file {str(path)!r} has {what} ways"
        raise InputFileError(msg)
    return net


def network_from_graphml(
    path: str | Path, *, directed: bool = False, weight: str = "length"
) -> Network:
    """Read the street network of an osmnx GraphML file (``osmnx.save_graphml``).

    Projected to its UTM zone unless already projected.

    Parameters
    ----------
    path : str or pathlib.Path
        The GraphML file (the CLI's ``--graphml``).
    directed : bool
        Keep its one-way arcs (default undirected).
    weight : {"length", "travel_time"}
        Edge weight (travel times from the file's ``speed_kph``, else osmnx's speeds).

    Returns
    -------
    Network
    """
    ox = _osmnx()
    path = Path(path)
    if not path.is_file():
        msg = f"GraphML file {str(path)!r} does not exist"
        raise InputFileError(msg)
    try:
        G = ox.load_graphml(path)
    except Exception as exc:  # ElementTree, networkx and osmnx raise various errors
        msg = f"cannot read GraphML file {str(path)!r}: {_first_line(exc)}"
        raise InputFileError(msg) from None
    if "crs" not in G.graph:
        msg = f"GraphML file {str(path)!r} has no graph 'crs' attribute (not an osmnx graph?)"
        raise InputFileError(msg)
    return graph_to_network(G, name=path.name, directed=directed, weight=weight)


# -- conversion -----------------------------------------------------------------------------------
def graph_to_network(
    G: nx.MultiDiGraph,
    *,
    name: str | None = None,
    attribution: str = OSM_ATTRIBUTION,
    directed: bool = False,
    weight: str = "length",
) -> Network:
    """Convert an osmnx graph to a :class:`~oopgis.network.Network` in UTM.

    The graph is projected to its local UTM zone (``osmnx.project_graph``) when it is in
    degrees. The two directions of a street (identical geometry, reversed) become one edge;
    undirected (default), one-way tags are ignored (the paper's routing walks every street
    both ways); ``directed=True`` keeps a street met in one direction only one-way.
    ``weight="travel_time"`` weighs edges in seconds (osmnx speeds; the A* heuristic is off).
    Distinct parallel edges between two nodes are all kept: each but the shortest is split at
    its midpoint by a new node (id ``-1, -2, ...``), so no alternative street is lost.
    Self-loops are dropped. ``ℓ(e)`` is the length of the projected edge geometry (it differs
    from osmnx's spherical great-circle ``length`` by the UTM scale factor and the ellipsoid's
    curvature, e.g. -0.4 % to +0.2 % by direction at 22° N), so it is never
    shorter than the straight line between its projected ends and the Euclidean A* heuristic
    stays admissible. The other edge attributes (OSM ``osmid``, ``name``, ``highway``,
    ``oneway``...) are kept as ``Network.edge_data``. The conversion is
    :meth:`Network.from_osmnx <oopgis.network.Network.from_osmnx>`.

    Parameters
    ----------
    G : networkx.MultiDiGraph
        An osmnx graph (nodes with ``x``/``y``, graph attribute ``crs``).
    name : str, optional
        Network name; default ``G.graph["name"]``.
    attribution : str
        Data attribution (default OpenStreetMap's ODbL notice).
    directed : bool
        Keep one-way streets one-way.
    weight : {"length", "travel_time"}
        Edge weight: metres or seconds.

    Returns
    -------
    Network
    """
    return Network.from_osmnx(
        G, name=name, attribution=attribution, directed=directed, weight=weight
    )


def _conversion(network_type: str | None, directed: bool | None, weight: str) -> dict[str, Any]:
    """Return the ``directed``/``weight`` keywords of :func:`graph_to_network`.

    ``directed=None`` follows osmnx: its drive networks are directed, the others not.
    """
    if directed is None:
        directed = network_type in DIRECTED_TYPES
    return {"directed": bool(directed), "weight": weight}


# -- helpers --------------------------------------------------------------------------------------
def _check_network_type(network_type: str) -> None:
    if network_type not in NETWORK_TYPES:
        msg = f"network_type must be one of {', '.join(NETWORK_TYPES)}, got {network_type!r}"
        raise InvalidParameterError(msg)


def _latlon(center: Any) -> tuple[float, float]:
    try:
        lat, lon = (float(v) for v in center)
    except (TypeError, ValueError):
        msg = f"point must be (lat, lon) in degrees, got {center!r}"
        raise InvalidParameterError(msg) from None
    if not (-90 <= lat <= 90 and -180 <= lon <= 180):
        msg = (
            f"point {center!r} is not a (lat, lon) pair in degrees: read as lon,lat "
            f"{lon:g},{lat:g}, the latitude must lie within ±90 and the longitude within ±180"
        )
        raise InvalidParameterError(msg)
    return lat, lon


def _pbf_to_xml(src: Path, dest: Path) -> None:
    """Copy every object of a PBF file into an OSM XML file (pyosmium)."""
    osmium = require("osmium", extra="osm", feature="reading an .osm.pbf file")
    try:
        with osmium.SimpleWriter(str(dest)) as writer:
            for obj in osmium.FileProcessor(str(src)):
                writer.add(obj)
    except Exception as exc:  # libosmium raises RuntimeError subclasses for corrupt input
        msg = f"cannot read OSM PBF file {str(src)!r} (truncated or corrupt?): {_first_line(exc)}"
        raise InputFileError(msg) from None


def _read_xml(
    xml: Path,
    shown: Path,
    network_type: str | None,
    simplify: bool,
    retain_all: bool,
    *,
    both: bool = False,
) -> nx.MultiDiGraph:
    ox = _osmnx()
    extra = {"bidirectional": True} if both else {}
    try:
        if network_type is None:
            G = ox.graph_from_xml(xml, simplify=simplify, retain_all=retain_all, **extra)
        else:
            from ._osm_arrays._rules import network_filter

            flt = _parse_filter(network_filter(network_type, ox.settings.default_access))
            keys = sorted({k for k, _, _ in flt} | set(ox.settings.useful_tags_way))
            with _settings(useful_tags_way=keys):
                G = ox.graph_from_xml(xml, simplify=False, retain_all=True, **extra)
            drop = [(u, v, k) for u, v, k, d in G.edges(keys=True, data=True)
                    if not _keep(d, flt)]  # fmt: skip
            G.remove_edges_from(drop)
            G.remove_nodes_from([n for n in list(G.nodes) if G.degree(n) == 0])
            if G.number_of_nodes() and not retain_all:
                G = ox.truncate.largest_component(G, strongly=False)
            if simplify and G.number_of_edges():
                G = ox.simplify_graph(G)
    except Exception as exc:  # bz2 EOFError, SAX parse errors, osmnx errors on empty data...
        msg = (
            f"cannot read OSM file {str(shown)!r} (unreadable, truncated or without streets): "
            f"{type(exc).__name__}: {_first_line(exc)}"
        )
        raise InputFileError(msg) from None
    if G.number_of_edges() == 0:
        what = f"no {network_type} street" if network_type else "no street"
        msg = f"OSM file {str(shown)!r} has {what} ways"
        raise InputFileError(msg)
    return G


_FILTER = re.compile(r'\["([^"]+)"(?:(!?~)"([^"]*)")?\]')


def _parse_filter(text: str) -> list[tuple[str, str | None, re.Pattern | None]]:
    """Overpass tag filters ``["k"]``, ``["k"~"re"]``, ``["k"!~"re"]`` as (key, op, regex)."""
    return [(k, op or None, re.compile(rx) if op else None) for k, op, rx in _FILTER.findall(text)]


def _keep(data: dict, flt) -> bool:
    """Tell whether a way's tags pass an Overpass filter.

    Overpass semantics: ``["k"]`` needs the tag; ``!~`` passes when absent or not matching;
    ``~`` needs a matching value (regexes search, unanchored).
    """
    for key, op, rx in flt:
        value = data.get(key)
        values = [] if value is None else [str(v) for v in np.atleast_1d(value)]
        if op is None:
            if not values:
                return False
        elif op == "!~":
            if any(rx.search(v) for v in values):
                return False
        elif not any(rx.search(v) for v in values):
            return False
    return True


def _polygon_file(path: Path) -> tuple[BaseGeometry, pyproj.CRS | None]:
    from ..window import Window

    win = Window.from_file(path, to_crs=None)  # validates and reprojects to a metric CRS
    return win.geometry, win.crs
