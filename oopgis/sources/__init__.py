"""Network sources: the paper's lattice, OpenStreetMap, line layers and rasters; real scenarios.

The OSM, line-layer and raster loaders import osmnx, pyogrio and rasterio only when called.
"""

from __future__ import annotations

from .cases import CaseStudy, load_network, load_scenario, real_scenario
from .endpoints import (
    Snap,
    check_connected,
    check_window,
    on_network,
    parse_point,
    shortest_path_line,
    snap_point,
    window_around_path,
    window_from_file,
    window_homothetic,
)
from .lattice import LatticeScenario, lattice, paper_scenario
from .lines import network_from_lines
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

__all__ = [
    "OSM_ATTRIBUTION",
    "CaseStudy",
    "LatticeScenario",
    "Snap",
    "check_connected",
    "check_window",
    "graph_to_network",
    "lattice",
    "load_network",
    "load_scenario",
    "network_from_bbox",
    "network_from_graphml",
    "network_from_lines",
    "network_from_osm_file",
    "network_from_place",
    "network_from_point",
    "network_from_polygon",
    "network_from_raster",
    "on_network",
    "paper_scenario",
    "parse_point",
    "real_scenario",
    "shortest_path_line",
    "snap_point",
    "window_around_path",
    "window_from_file",
    "window_homothetic",
]
