"""Reading the ways, nodes and tags an OSM file holds (pyosmium, or XML by hand)."""

from __future__ import annotations

import bz2
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..._optional import require
from ._rules import _FINE_COORDINATE, Unreadable, Unsupported


@dataclass
class _Extract:
    node_id: np.ndarray  # (N,) int64, file order
    lon: np.ndarray
    lat: np.ndarray
    way_id: np.ndarray  # (W,) int64, file order
    way_tags: list[dict[str, str]]
    way_ptr: np.ndarray  # (W + 1,) offsets into refs
    refs: np.ndarray  # int64 node ids


def _read(path: Path, keys: frozenset[str]) -> _Extract:
    """Nodes and ways of an OSM file (tags limited to ``keys``), in file order."""
    try:
        return _parse(path, keys)
    except (RuntimeError, OSError, EOFError, ValueError) as exc:  # libosmium, bz2
        msg = f"{type(exc).__name__}: {exc}"
        raise Unreadable(msg) from None


def _parse(path: Path, keys: frozenset[str]) -> _Extract:
    osmium = require("osmium", extra="osm", feature="the pyosmium OSM reader")

    lower = path.name.lower()
    source: Any = str(path)
    if not lower.endswith(".pbf"):
        raw = path.read_bytes()
        data = bz2.decompress(raw) if lower.endswith(".bz2") else raw
        if _FINE_COORDINATE.search(data):
            msg = "coordinates with more than 7 decimals"
            raise Unsupported(msg)
        source = osmium.io.FileBuffer(data, "osm")
    ids: list[int] = []
    xs: list[int] = []
    ys: list[int] = []
    way_id: list[int] = []
    way_tags: list[dict[str, str]] = []
    sizes: list[int] = []
    refs: list[int] = []
    obj: Any
    for obj in osmium.FileProcessor(source, osmium.osm.NODE | osmium.osm.WAY):
        if obj.is_node():
            loc = obj.location
            ids.append(obj.id)
            xs.append(loc.x)
            ys.append(loc.y)
        else:
            way_id.append(obj.id)
            tags = obj.tags
            way_tags.append({k: tags[k] for k in keys if k in tags})
            nodes = [n.ref for n in obj.nodes]
            sizes.append(len(nodes))
            refs.extend(nodes)
    # libosmium's fixed-point coordinates: x / 1e7 is the correctly rounded decimal osmnx parses
    lon = np.asarray(xs, dtype=np.float64) / 1e7
    lat = np.asarray(ys, dtype=np.float64) / 1e7
    ptr = np.zeros(len(sizes) + 1, dtype=np.int64)
    np.cumsum(np.asarray(sizes, dtype=np.int64), out=ptr[1:])
    return _Extract(np.asarray(ids, dtype=np.int64), lon, lat,
                    np.asarray(way_id, dtype=np.int64), way_tags, ptr,
                    np.asarray(refs, dtype=np.int64))  # fmt: skip
