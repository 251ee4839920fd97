"""GeoPackage output of a run (network, window, obstacles, route, events) and atomic file writes.

The writers of one run, of sampled obstacles and of any layers live in :mod:`.write`, the
writer of several placements on one network in :mod:`.compare`, the readers in :mod:`.read`;
the frames of the layers are built in ``_layers``.
"""

from __future__ import annotations

from .compare import write_compare_gpkg
from .read import read_crs, read_layers, read_obstacles
from .write import (
    LAYERS,
    NODES_LAYER,
    RUN_RESERVED,
    RUN_TABLE,
    SPATIAL_LAYERS,
    UNDEFINED_SRS,
    write_gpkg,
    write_layers,
    write_obstacles,
    write_table,
)

__all__ = [
    "LAYERS",
    "NODES_LAYER",
    "RUN_RESERVED",
    "RUN_TABLE",
    "SPATIAL_LAYERS",
    "UNDEFINED_SRS",
    "read_crs",
    "read_layers",
    "read_obstacles",
    "write_compare_gpkg",
    "write_gpkg",
    "write_layers",
    "write_obstacles",
    "write_table",
]
