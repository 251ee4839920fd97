"""Option objects of the network sources and of endpoint snapping (plain frozen dataclasses)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from .endpoints import SNAP_MODES

__all__ = ["LinesOptions", "OsmOptions", "RasterOptions", "ReadOptions", "SnapOptions"]


@dataclass(frozen=True)
class OsmOptions:
    """Options of the OpenStreetMap sources (online queries and ``osm_file`` extracts).

    The defaults are :func:`oopgis.scenarios.load_network`'s. The values are checked by the
    loaders when the network is built (:mod:`oopgis.sources.osm`), not here: an option the
    chosen source does not read was never refused.

    Attributes
    ----------
    network_type : str, optional
        OSM network type; default ``"all"`` online (osmnx's) and every way of a file.
    simplify : bool
        Simplify the graph's topology (osmnx's ``simplify``).
    retain_all : bool
        Keep every component (default: the largest only).
    cache_folder : str or pathlib.Path, optional
        osmnx's cache of online queries.
    engine : {"osmium", "osmnx"}
        Reader of an ``osm_file`` (:func:`oopgis.sources.osm.network_from_osm_file`'s
        ``engine``; part of the network cache's key). The flat keyword is ``osm_engine``.
    dist : float, optional
        The ``point`` source: metres around the point (default 1000).
    """

    network_type: str | None = None
    simplify: bool = True
    retain_all: bool = False
    cache_folder: str | Path | None = None
    engine: str = "osmium"
    dist: float | None = None


@dataclass(frozen=True)
class LinesOptions:
    """Options of the line-layer source (:func:`oopgis.sources.lines.network_from_lines`).

    The defaults are :func:`oopgis.scenarios.load_network`'s; the values are checked when the
    layer is read.

    Attributes
    ----------
    layer : str or int, optional
        Layer name or index; default the first.
    tolerance : float
        End point snapping distance in metres (>= 0).
    oneway_field, cost_field, level_field : str, optional
        Fields of the features' one-way flags (read with ``directed=True``), costs and
        levels (replacing the OSM tags).
    where : str, optional
        OGR SQL filter of the features read (e.g. ``"highway IS NOT NULL"``).
    node : bool
        Node the layer (default); ``False`` trusts its topology as it is.
    speed_field : str, optional
        With ``weight="travel_time"``: the features' speeds in km/h (both or neither).
    oneway : {"warn", "ignore", "error"}
        An undirected read of one-way features: say how many with an ``OnewayWarning``,
        keep quiet, or refuse the layer.
    cost_mode : {"weight", "factor"}
        ``cost_field`` replaces the length (shared among a feature's pieces), or multiplies
        the geometric length.
    """

    layer: str | int | None = None
    tolerance: float = 0.5
    oneway_field: str | None = None
    cost_field: str | None = None
    where: str | None = None
    node: bool = True
    level_field: str | None = None
    speed_field: str | None = None
    oneway: str = "warn"
    cost_mode: str = "weight"


@dataclass(frozen=True)
class RasterOptions:
    """Options of the raster source (:func:`oopgis.sources.raster.network_from_raster`).

    The defaults are :func:`oopgis.scenarios.load_network`'s; the values are checked when the
    raster is read.

    Attributes
    ----------
    passable : sequence of float, optional
        The passable cell values.
    below, above : float, optional
        Passable cells: values below ``below`` or above ``above``.
    cost : bool
        Read the band as a cost surface: every valid cell with a value > 0 is passable, an
        edge's length is its geometric length times the mean cost of its two cells.
    corner_cutting : bool
        Allow diagonals between two blocked cells.
    """

    passable: Any = None
    below: float | None = None
    above: float | None = None
    cost: bool = False
    corner_cutting: bool = False


@dataclass(frozen=True)
class ReadOptions:
    """How a file source is georeferenced and labelled (line layers and rasters).

    Attributes
    ----------
    crs : pyproj.CRS-like, optional
        The file's CRS when it declares none (else refused: lengths would be meaningless).
    to_crs : pyproj.CRS-like, optional
        Metric CRS of the network. Default: the file's own when projected, else its local
        UTM zone (geographic files).
    name : str, optional
        Network name; default the file name.
    attribution : str
        Data attribution for output files.
    """

    crs: Any = None
    to_crs: Any = None
    name: str | None = None
    attribution: str = ""


@dataclass(frozen=True)
class SnapOptions:
    """How point endpoints snap onto a network (:func:`oopgis.scenarios.real_scenario`).

    Attributes
    ----------
    snap : {"edge", "node"}, optional
        Onto the nearest edge, or to the nearest node (the walk then starts at the node, and
        the distance is only reported). Default
        :func:`~oopgis.sources.endpoints.default_snap`: ``"edge"``, except on the paper's
        lattice (``"node"``).
    connector : {"count", "ignore"}, optional
        Edge snaps: walk the connector from each given point to the network, so that L and C
        include it (``"count"``, the default), or start at the projection and only report it
        (``"ignore"``). Refused with a node snap.
    max_snap : float, optional
        Largest accepted distance from a point to the network (metres); default
        :func:`~oopgis.sources.endpoints.default_max_snap`; ``math.inf`` accepts any.
    point_crs : pyproj.CRS-like or "auto"
        CRS of point endpoints (see :func:`~oopgis.sources.endpoints.snap_point`).

    Raises
    ------
    oopgis.errors.InvalidParameterError
        A ``snap`` that is not one of :data:`~oopgis.sources.endpoints.SNAP_MODES`.
    """

    snap: str | None = None
    connector: str | None = None
    max_snap: float | None = None
    point_crs: Any = "auto"

    def __post_init__(self) -> None:
        if self.snap is not None and self.snap not in SNAP_MODES:
            msg = f"snap (--snap) must be one of {', '.join(SNAP_MODES)}, got {self.snap!r}"
            raise InvalidParameterError(msg)
