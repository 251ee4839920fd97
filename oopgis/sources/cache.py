"""A cache of built networks: one ``.npz`` file per source file and build options.

Building a street network from an OSM extract takes seconds (osmnx parses, simplifies and
projects it); reading the built arrays back takes milliseconds. An entry is keyed by the
SHA-256 of the source file's bytes (with a shapefile's sidecar files), the build options, the
cache format and the oopgis version, so a changed file, option or release never reads a stale
network. Entries are written atomically; a damaged entry is rebuilt, never trusted.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import pickle
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any
from zipfile import BadZipFile

import numpy as np
import shapely

from .._crs import as_crs
from .._files import atomic_path
from .._version import __version__
from ..errors import OutputError
from ..network import Network

__all__ = [
    "FORMAT",
    "cache_key",
    "cached_network",
    "read_network",
    "write_network",
]

#: Version of the entry layout; part of every key.
FORMAT = 1
_SIDECARS = (".shx", ".dbf", ".prj", ".cpg")


def _file_digest(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def cache_key(source: str | os.PathLike, options: Mapping[str, Any]) -> str:
    """Return the cache key of a network built from ``source`` with ``options``.

    Parameters
    ----------
    source : str or os.PathLike
        The source file (a shapefile's ``.shx``/``.dbf``/``.prj``/``.cpg`` are hashed too).
    options : mapping
        The build options (JSON-serialisable values; keys in any order).

    Returns
    -------
    str
        A hexadecimal SHA-256.
    """
    path = Path(source)
    files = [path] + [path.with_suffix(s) for s in _SIDECARS if path.suffix.lower() == ".shp"]
    parts = {
        "format": FORMAT,
        "oopgis": __version__,
        "files": [_file_digest(p) for p in files if p.is_file()],
        "options": {str(k): options[k] for k in sorted(options)},
    }
    text = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def write_network(network: Network, path: str | os.PathLike, *, note: str = "") -> Path:
    """Write a built network to one ``.npz`` file (atomically).

    Arrays are stored as they are; edge geometries as WKB; the source attributes
    (:attr:`Network.edge_data`, whose OSM columns mix lists, numbers and text) pickled by
    pandas; everything else as JSON. :func:`read_network` gives back an equal network.

    Parameters
    ----------
    network : Network
        The network.
    path : str or os.PathLike
        The file (``.npz``).
    note : str
        A line to keep with it (e.g. a line layer's noding report).

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    arrays: dict[str, np.ndarray] = {
        "xy": network.xy,
        "edges": network.edges,
        "length": network.length,
    }
    if network.oneway is not None:
        arrays["oneway"] = network.oneway
    if network.geometry is not None:
        wkb = shapely.to_wkb(network.geometry)
        sizes = np.fromiter((len(b) for b in wkb), dtype=np.int64, count=len(wkb))
        arrays["geom_offsets"] = np.concatenate([[0], np.cumsum(sizes)])
        arrays["geom_wkb"] = np.frombuffer(b"".join(wkb), dtype=np.uint8)
    if network.node_ids is not None:
        ids = np.asarray(network.node_ids)
        if ids.dtype.kind in "iuf":
            arrays["node_ids"] = ids
        else:
            arrays["node_ids_pickle"] = np.frombuffer(pickle.dumps(ids), dtype=np.uint8)
    if network.edge_data is not None:
        buf = io.BytesIO()
        network.edge_data.to_pickle(buf)
        arrays["edge_data_pickle"] = np.frombuffer(buf.getvalue(), dtype=np.uint8)
    meta = {
        "format": FORMAT,
        "oopgis": __version__,
        "crs": network.crs.to_wkt() if network.crs is not None else None,
        "heuristic": network.heuristic,
        "spacing": network.spacing,
        "name": network.name,
        "attribution": network.attribution,
        "grid": list(network.grid) if network.grid is not None else None,
        "weight": network.weight,
        "unit": network.unit,
        "note": note,
    }
    arrays["meta"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, **arrays)  # type: ignore[arg-type]  # numpy stubs: allow_pickle
    return path


def read_network(path: str | os.PathLike) -> tuple[Network, str]:
    """Read a network written by :func:`write_network`.

    Parameters
    ----------
    path : str or os.PathLike
        The ``.npz`` file.

    Returns
    -------
    tuple
        The network and the note stored with it.

    Raises
    ------
    ValueError, OSError, KeyError, zipfile.BadZipFile
        A damaged or foreign file (:func:`cached_network` then rebuilds the entry).
    """
    with open(path, "rb") as f, np.load(f, allow_pickle=False) as z:
        meta = json.loads(z["meta"].tobytes())
        if meta.get("format") != FORMAT:
            msg = f"cache entry {str(path)!r} has format {meta.get('format')!r}, not {FORMAT}"
            raise ValueError(msg)
        geometry = None
        if "geom_wkb" in z:
            data, off = z["geom_wkb"].tobytes(), z["geom_offsets"]
            wkb = [data[off[i] : off[i + 1]] for i in range(len(off) - 1)]
            geometry = shapely.from_wkb(np.array(wkb, dtype=object))
        node_ids = z["node_ids"] if "node_ids" in z else None
        if "node_ids_pickle" in z:
            node_ids = pickle.loads(z["node_ids_pickle"].tobytes())
        edge_data = None
        if "edge_data_pickle" in z:
            import pandas as pd

            edge_data = pd.read_pickle(io.BytesIO(z["edge_data_pickle"].tobytes()))
        net = Network.from_arrays(
            z["xy"],
            z["edges"],
            length=z["length"],
            crs=as_crs(meta["crs"]),
            geometry=geometry,
            node_ids=node_ids,
            heuristic=meta["heuristic"],
            spacing=meta["spacing"],
            name=meta["name"],
            attribution=meta["attribution"],
            grid=tuple(meta["grid"]) if meta["grid"] is not None else None,
            edge_data=edge_data,
            oneway=z["oneway"] if "oneway" in z else None,
            weight=meta["weight"],
            unit=meta["unit"],
        )
    return net, str(meta.get("note", ""))


def cached_network(
    folder: str | os.PathLike,
    source: str | os.PathLike,
    options: Mapping[str, Any],
    build: Callable[[], tuple[Network, str]],
) -> tuple[Network, str, bool]:
    """Return the network of ``source`` built with ``options``, from ``folder`` when it is there.

    Parameters
    ----------
    folder : str or os.PathLike
        The cache folder (created when missing).
    source : str or os.PathLike
        The source file.
    options : mapping
        The build options (part of the key).
    build : callable
        Builds ``(network, note)`` on a miss.

    Returns
    -------
    tuple
        The network, its note and whether it came from the cache.

    Raises
    ------
    oopgis.errors.OutputError
        The folder cannot be created or written.
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        msg = f"cannot create the network cache folder {str(folder)!r}: {exc.strerror or exc}"
        raise OutputError(msg) from None
    entry = folder / f"network-{cache_key(source, options)}.npz"
    if entry.is_file():
        try:
            net, note = read_network(entry)
            return net, note, True
        except (ValueError, OSError, KeyError, EOFError, pickle.UnpicklingError, BadZipFile):
            pass  # damaged or foreign: rebuilt and replaced below
    net, note = build()
    write_network(net, entry, note=note)
    return net, note, False
