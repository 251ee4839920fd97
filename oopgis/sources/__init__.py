"""Network sources: the paper's lattice, OpenStreetMap, line layers and rasters; snapping.

Their options are plain frozen dataclasses (:mod:`oopgis.sources.options`).

The OSM, line-layer and raster loaders import osmnx, pyogrio and rasterio only when called.
Scenarios built on these networks live in :mod:`oopgis.scenarios`.
"""

from __future__ import annotations

from .endpoints import (
    Snap,
    check_connected,
    components,
    parse_point,
    snap_point,
)
from .lattice import lattice
from .lines import network_from_lines
from .options import LinesOptions, OsmOptions, RasterOptions, ReadOptions, SnapOptions
from .osm import (
    OSM_ATTRIBUTION,
    graph_to_network,
    network_from_bbox,
    network_from_graphml,
    network_from_osm_file,
    network_from_place,
    network_from_point,
    network_from_polygon,
)
from .raster import network_from_raster
from .split import split_at_snaps

__all__ = [
    "OSM_ATTRIBUTION",
    "LinesOptions",
    "OsmOptions",
    "RasterOptions",
    "ReadOptions",
    "Snap",
    "SnapOptions",
    "check_connected",
    "components",
    "graph_to_network",
    "lattice",
    "network_from_bbox",
    "network_from_graphml",
    "network_from_lines",
    "network_from_osm_file",
    "network_from_place",
    "network_from_point",
    "network_from_polygon",
    "network_from_raster",
    "parse_point",
    "snap_point",
    "split_at_snaps",
]
