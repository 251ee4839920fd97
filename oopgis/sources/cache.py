"""A cache of built networks: one ``.npz`` file per source file and build options.

Building a street network from an OSM extract takes seconds (osmnx parses, simplifies and
projects it); reading the built arrays back takes milliseconds. An entry is keyed by the
SHA-256 of the source file's bytes (with a shapefile's sidecar files), the build options, the
cache format and the oopgis version, so a changed file, option or release never reads a stale
network. Entries are written atomically.

Nothing in an entry can run code: it holds plain numeric arrays (read with
``allow_pickle=False``), WKB geometries and JSON, never pickle. Its JSON ``meta`` member
records the format and a SHA-256 over every other member and the meta itself, checked before
any value is used; an entry of another format, with another digest, with unexpected members or
that does not parse is rebuilt and replaced, never trusted.
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import json
import os
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from .._crs import as_crs
from .._files import atomic_path, make_folder, parse_json
from .._version import __version__
from ..errors import InputFileError, InvalidParameterError
from ..network import Network

__all__ = [
    "FORMAT",
    "cache_key",
    "cached_network",
    "read_network",
    "write_network",
]

#: Version of the entry layout; part of every key. 2: JSON and arrays only, with a digest.
FORMAT = 2
_SIDECARS = (".shx", ".dbf", ".prj", ".cpg")

#: The members an entry may hold besides ``meta`` and the ``edge_col_K`` columns.
_MEMBERS = frozenset(
    {"xy", "edges", "length", "oneway", "geom_offsets", "geom_wkb", "node_ids",
     "node_ids_json", "edge_data_json"}
)  # fmt: skip
_COLUMN = "edge_col_"
#: Zip flag bits np.savez may write: a data descriptor (0x08), UTF-8 names (0x800).
_ZIP_FLAGS = 0x808
#: Array kinds stored as they are (``np.save`` writes them without pickle).
_PLAIN_KINDS = "biufcmMUS"
#: The longest reason quoted in the one-line note of a rebuilt entry.
_REASON_CHARS = 160

#: Exceptions a damaged or foreign entry raises while it is parsed (numpy, zipfile, json,
#: shapely's WKB reader, Network's own checks); :func:`read_network` turns them into one
#: :class:`~oopgis.errors.InputFileError`.
_PARSE_ERRORS: tuple[type[BaseException], ...] = (
    ValueError,
    TypeError,
    KeyError,
    IndexError,
    AttributeError,
    OverflowError,
    RecursionError,
    EOFError,
    OSError,
    NotImplementedError,  # zipfile: a zip version or feature np.savez never writes
    zipfile.BadZipFile,
    zipfile.LargeZipFile,
    shapely.errors.ShapelyError,
)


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


# -- JSON values: the edge attributes and node ids that are not plain arrays ---------------------
def _encode(value: Any) -> Any:
    """Return ``value`` as JSON data that :func:`_decode` turns back into an equal value.

    JSON's null, booleans, integers, floats (``NaN`` and ``Infinity`` included), text and
    lists stand for themselves; everything else is a one-key object naming its type, so a
    dict never passes for a tagged value.
    """
    import pandas as pd

    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if isinstance(value, list):
        return [_encode(v) for v in value]
    if isinstance(value, tuple):
        return {"tuple": [_encode(v) for v in value]}
    if isinstance(value, dict):
        return {"dict": [[_encode(k), _encode(v)] for k, v in value.items()]}
    if value is pd.NA:
        return {"NA": None}
    if value is pd.NaT:
        return {"NaT": None}
    if isinstance(value, pd.Timestamp):
        return {"Timestamp": value.isoformat()}
    if isinstance(value, bytes):
        return {"bytes": base64.b64encode(value).decode("ascii")}
    if isinstance(value, shapely.Geometry):
        return {"wkb": shapely.to_wkb(value, hex=True)}
    msg = f"the network cache cannot store a {type(value).__name__} value"
    raise InvalidParameterError(msg)


def _decode(value: Any) -> Any:
    """Invert :func:`_encode` (a foreign tag raises ``ValueError``)."""
    import pandas as pd

    if isinstance(value, list):
        return [_decode(v) for v in value]
    if not isinstance(value, dict):
        return value
    if len(value) != 1:
        msg = f"a tagged value has {len(value)} keys"
        raise ValueError(msg)
    ((tag, inner),) = value.items()
    if tag == "tuple":
        return tuple(_decode(v) for v in inner)
    if tag == "dict":
        return {_decode(k): _decode(v) for k, v in inner}
    if tag == "NA":
        return pd.NA
    if tag == "NaT":
        return pd.NaT
    if tag == "Timestamp":
        return pd.Timestamp(inner)
    if tag == "bytes":
        return base64.b64decode(inner.encode("ascii"), validate=True)
    if tag == "wkb":
        return shapely.from_wkb(inner)
    msg = f"unknown value tag {tag!r}"
    raise ValueError(msg)


def _object_array(values: list) -> np.ndarray:
    """Return a 1-D object array of ``values`` (lists stay elements, not a second axis)."""
    out = np.empty(len(values), dtype=object)
    for i, v in enumerate(values):
        out[i] = v
    return out


def _encode_frame(frame: Any, arrays: dict[str, np.ndarray]) -> tuple[dict, list]:
    """Store a DataFrame's columns: plain arrays into ``arrays``, the rest as JSON.

    Returns the layout (column names, their index dtype, each column's kind and dtype) and the
    JSON values (``None`` for a column stored as an array). Columns whose values JSON cannot
    carry exactly are refused, so a hit never gives back other attributes than were built.
    """
    import pandas as pd

    if isinstance(frame.columns, pd.MultiIndex):
        msg = "the network cache cannot store edge attributes with hierarchical columns"
        raise InvalidParameterError(msg)
    layout: list[dict[str, Any]] = []
    values: list[Any] = []
    for k in range(frame.shape[1]):
        col = frame.iloc[:, k]
        dtype = col.dtype
        if isinstance(dtype, np.dtype) and dtype.kind in _PLAIN_KINDS:
            arrays[f"{_COLUMN}{k}"] = col.to_numpy()
            layout.append({"kind": "array"})
            values.append(None)
        elif isinstance(dtype, np.dtype):  # object: lists, numbers, text, None and NaN mixed
            layout.append({"kind": "object"})
            values.append([_encode(v) for v in col.tolist()])
        elif isinstance(dtype, pd.StringDtype):
            na = "NA" if dtype.na_value is pd.NA else "nan"
            layout.append({"kind": "string", "storage": dtype.storage, "na": na})
            values.append([None if not isinstance(v, str) else v for v in col.tolist()])
        else:  # other extension dtypes: kept only when they read back equal
            layout.append({"kind": "extension", "dtype": str(dtype)})
            values.append([_encode(v) for v in col.astype(object).tolist()])
            back = _decode_column(layout[-1], values[-1], None, len(col))
            if back.dtype != dtype or not back.equals(col.reset_index(drop=True)):
                msg = f"the network cache cannot store edge attributes of dtype {dtype}"
                raise InvalidParameterError(msg)
    head = {
        "rows": int(frame.shape[0]),
        "columns": [_encode(c) for c in frame.columns],
        "columns_dtype": str(frame.columns.dtype),
        "layout": layout,
    }
    return head, values


def _decode_column(spec: Mapping, values: Any, array: np.ndarray | None, rows: int) -> Any:
    """One column of :func:`_encode_frame`, as a Series of ``rows`` values."""
    import pandas as pd

    kind = spec["kind"]
    index = pd.RangeIndex(rows)
    if kind == "array":
        if array is None or array.ndim != 1:
            msg = "an edge attribute column is not a 1-D array"
            raise ValueError(msg)
        out = pd.Series(array, index=index, copy=False)
    elif kind == "object":
        out = pd.Series(_object_array([_decode(v) for v in values]), index=index, dtype=object)
    elif kind == "string":
        na_value = pd.NA if spec["na"] == "NA" else np.nan
        dtype = pd.StringDtype(storage=spec["storage"], na_value=na_value)
        if not all(v is None or isinstance(v, str) for v in values):
            msg = "a text column holds values other than text"
            raise ValueError(msg)
        out = pd.Series(pd.array(values, dtype=dtype), index=index)
    elif kind == "extension":
        dtype = pd.api.types.pandas_dtype(spec["dtype"])
        objects = _object_array([_decode(v) for v in values])
        out = pd.Series(objects, index=index, dtype=object).astype(dtype)
    else:
        msg = f"unknown edge attribute column kind {kind!r}"
        raise ValueError(msg)
    if len(out) != rows:
        msg = f"an edge attribute column has {len(out)} values for {rows} rows"
        raise ValueError(msg)
    return out


def _decode_frame(head: Mapping, values: list, arrays: Mapping[str, np.ndarray]) -> Any:
    """Return the DataFrame that :func:`_encode_frame` stored."""
    import pandas as pd

    rows = int(head["rows"])
    names = [_decode(c) for c in head["columns"]]
    layout = head["layout"]
    if not (len(names) == len(layout) == len(values)):
        msg = "the edge attribute layout does not match its columns"
        raise ValueError(msg)
    cols = {
        k: _decode_column(spec, values[k], arrays.get(f"{_COLUMN}{k}"), rows)
        for k, spec in enumerate(layout)
    }
    frame = pd.DataFrame(cols, index=pd.RangeIndex(rows))
    frame.columns = pd.Index(names, dtype=pd.api.types.pandas_dtype(head["columns_dtype"]))
    return frame


# -- the digest ----------------------------------------------------------------------------------
def _digest(arrays: Mapping[str, np.ndarray], meta: Mapping[str, Any]) -> str:
    """SHA-256 over every member (name, dtype, shape, bytes) and the meta without its digest."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        head = json.dumps([name, a.dtype.str, list(a.shape)]).encode()
        data = a.tobytes()
        for part in (head, data):
            h.update(len(part).to_bytes(8, "little"))
            h.update(part)
    rest = {k: v for k, v in meta.items() if k != "digest"}
    h.update(json.dumps(rest, sort_keys=True, allow_nan=True).encode())
    return h.hexdigest()


def _json_bytes(value: Any) -> np.ndarray:
    return np.frombuffer(json.dumps(value, allow_nan=True).encode(), dtype=np.uint8)


def write_network(network: Network, path: str | os.PathLike, *, note: str = "") -> Path:
    """Write a built network to one ``.npz`` file (atomically).

    Arrays are stored as they are; edge geometries as WKB; the source attributes
    (:attr:`Network.edge_data`, whose OSM columns mix lists, numbers and text) column by
    column, numeric and boolean columns as arrays and the others as JSON; everything else as
    JSON. No member is pickled. :func:`read_network` gives back an equal network.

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

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Edge attributes or node ids holding values JSON cannot carry exactly (e.g. arbitrary
        Python objects); nothing is written.
    oopgis.errors.OutputError
        The file cannot be written.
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
        if ids.dtype.kind in _PLAIN_KINDS:
            arrays["node_ids"] = ids
        else:  # text or mixed ids: a JSON list
            arrays["node_ids_json"] = _json_bytes([_encode(v) for v in ids.tolist()])
    edge_head = None
    if network.edge_data is not None:
        edge_head, values = _encode_frame(network.edge_data, arrays)
        arrays["edge_data_json"] = _json_bytes(values)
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
        "simplified": network.simplified,
        "provenance": network.provenance,
        "note": note,
        "edge_data": edge_head,
        "members": sorted(arrays),
    }
    meta["digest"] = _digest(arrays, meta)
    arrays["meta"] = _json_bytes(meta)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, allow_pickle=False, **arrays)
    return path


def _members(f: Any, size: int) -> list[str]:
    """Return the member names of an ``.npz`` entry, refusing what ``np.savez`` never writes.

    Members must be stored uncompressed (so no member can unpack to more than the file
    holds), be ``.npy`` arrays and appear once.
    """
    with zipfile.ZipFile(f) as zf:
        infos = zf.infolist()
    names = [i.filename for i in infos]
    if len(set(names)) != len(names):
        msg = "duplicate members"
        raise ValueError(msg)
    total = 0
    for info in infos:
        if not info.filename.endswith(".npy") or info.compress_type != zipfile.ZIP_STORED:
            msg = f"member {info.filename!r} is not a stored .npy array"
            raise ValueError(msg)
        if info.flag_bits & ~_ZIP_FLAGS:  # encrypted, patched...: not a file np.savez wrote
            msg = f"member {info.filename!r} has zip flags {info.flag_bits:#x}"
            raise ValueError(msg)
        total += info.file_size
    if total > size:
        msg = "members larger than the file"
        raise ValueError(msg)
    return [n[: -len(".npy")] for n in names]


def _read_entry(path: Path) -> tuple[Network, str]:
    """:func:`read_network` without the wrapping of parse errors."""
    with open(path, "rb") as f:
        names = _members(f, os.fstat(f.fileno()).st_size)
        f.seek(0)
        z = np.load(f, allow_pickle=False)
        if not isinstance(z, np.lib.npyio.NpzFile):
            msg = "not an .npz archive"
            raise ValueError(msg)
        with z:
            if "meta" not in names:
                msg = "no meta member"
                raise ValueError(msg)
            raw = z["meta"]
            if raw.dtype != np.uint8 or raw.ndim != 1:
                msg = "the meta member is not JSON bytes"
                raise ValueError(msg)
            meta = _json(raw, "its meta member")
            if not isinstance(meta, dict):
                msg = "the meta member is not a JSON object"
                raise ValueError(msg)
            if meta.get("format") != FORMAT:
                msg = f"format {meta.get('format')!r}, not {FORMAT}"
                raise ValueError(msg)
            listed = meta.get("members")
            if not isinstance(listed, list) or sorted(names) != sorted([*listed, "meta"]):
                msg = "its members are not the ones its meta lists"
                raise ValueError(msg)
            stray = [n for n in listed if n not in _MEMBERS and not _is_column(n)]
            if stray:
                msg = f"unexpected member(s) {', '.join(map(str, stray))}"
                raise ValueError(msg)
            arrays = {n: z[n] for n in listed}
    digest = meta.get("digest")
    if not isinstance(digest, str) or not hmac.compare_digest(digest, _digest(arrays, meta)):
        msg = "its digest does not match its contents"
        raise ValueError(msg)
    return _network_of(arrays, meta), _typed(meta, "note", str)


def _json(member: np.ndarray, what: str) -> Any:
    """Parse a JSON member, its nesting bounded (a forged entry may hold anything)."""
    return parse_json(member.tobytes().decode("utf-8"), what=what)


def _is_column(name: str) -> bool:
    return name.startswith(_COLUMN) and name[len(_COLUMN) :].isdigit()


def _typed(meta: Mapping[str, Any], key: str, kinds: type | tuple[type, ...]) -> Any:
    """``meta[key]``, refused unless one of ``kinds`` (a boolean is no number here)."""
    value = meta[key]
    if not isinstance(value, kinds) or (isinstance(value, bool) and kinds is not bool):
        msg = f"meta {key!r} has the wrong type"
        raise TypeError(msg)
    return value


def _network_of(arrays: Mapping[str, np.ndarray], meta: Mapping[str, Any]) -> Network:
    """Build the network of a checked entry's members (a foreign layout raises)."""
    geometry = None
    if "geom_wkb" in arrays:
        data, off = arrays["geom_wkb"].tobytes(), arrays["geom_offsets"]
        if off.dtype.kind not in "iu" or off.ndim != 1 or len(off) == 0:
            msg = "bad geometry offsets"
            raise ValueError(msg)
        if off[0] != 0 or off[-1] != len(data) or (np.diff(off) < 0).any():
            msg = "bad geometry offsets"
            raise ValueError(msg)
        wkb = [data[off[i] : off[i + 1]] for i in range(len(off) - 1)]
        geometry = shapely.from_wkb(np.array(wkb, dtype=object))
    node_ids = arrays.get("node_ids")
    if "node_ids_json" in arrays:
        ids = _json(arrays["node_ids_json"], "its node ids")
        if not isinstance(ids, list):
            msg = "node ids are not a JSON list"
            raise ValueError(msg)
        node_ids = _object_array([_decode(v) for v in ids])
    edge_data = None
    head = meta.get("edge_data")
    if head is not None:
        values = _json(arrays["edge_data_json"], "its edge attributes")
        if not isinstance(head, dict) or not isinstance(values, list):
            msg = "bad edge attribute layout"
            raise ValueError(msg)
        edge_data = _decode_frame(head, values, arrays)
    grid = _typed(meta, "grid", (list, type(None)))
    crs = _typed(meta, "crs", (str, type(None)))
    return Network.from_arrays(
        arrays["xy"],
        arrays["edges"],
        length=arrays["length"],
        crs=as_crs(crs) if crs is not None else None,
        geometry=geometry,
        node_ids=node_ids,
        heuristic=_typed(meta, "heuristic", str),
        spacing=float(_typed(meta, "spacing", (int, float))),
        name=_typed(meta, "name", str),
        attribution=_typed(meta, "attribution", str),
        grid=tuple(grid) if grid is not None else None,
        edge_data=edge_data,
        oneway=arrays.get("oneway"),
        weight=_typed(meta, "weight", str),
        unit=_typed(meta, "unit", str),
        simplified=meta.get("simplified") is True,
        provenance=_provenance(meta.get("provenance")),
    )


def read_network(path: str | os.PathLike) -> tuple[Network, str]:
    """Read a network written by :func:`write_network`.

    The entry's format and digest are checked before any of its values is used; arrays are
    read without pickle.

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
    oopgis.errors.InputFileError
        A missing, damaged, foreign or old-format file, or one whose digest does not match
        (:func:`cached_network` then rebuilds the entry); the message says why, in one line.
    """
    path = Path(path)
    try:
        return _read_entry(path)
    except _PARSE_ERRORS as exc:
        reason = " ".join(str(exc).split())[:_REASON_CHARS] or type(exc).__name__
        msg = f"cache entry {str(path)!r} is not a current network entry: {reason}"
        raise InputFileError(msg) from None


def cached_network(
    folder: str | os.PathLike,
    source: str | os.PathLike,
    options: Mapping[str, Any],
    build: Callable[[], tuple[Network, str]],
) -> tuple[Network, str, bool]:
    """Return the network of ``source`` built with ``options``, from ``folder`` when it is there.

    An entry that does not read back (another format, a digest that does not match its
    contents, a damaged or foreign file) is rebuilt and replaced; the returned note then starts
    with one line saying so, for the caller to show.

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
        The network, its note (on a miss: the build's, after the line on a replaced entry or
        on a network the cache cannot hold) and whether it came from the cache.

    Raises
    ------
    oopgis.errors.OutputError
        The folder cannot be created or written.
    """
    folder = make_folder(folder, what="the network cache folder")
    entry = folder / f"network-{cache_key(source, options)}.npz"
    lines: list[str] = []
    if entry.is_file():
        try:
            net, note = read_network(entry)
            return net, note, True
        except InputFileError as exc:  # never trusted: rebuilt and replaced below
            lines.append(f"network {exc}; rebuilt and replaced")
    net, note = build()
    try:
        write_network(net, entry, note=note)
    except InvalidParameterError as exc:  # attributes JSON cannot carry: built, not cached
        lines.append(f"network cache: not cached ({exc})")
    return net, "\n".join([*lines, note] if note else lines), False


def _provenance(value: Any) -> dict | None:
    """Return a stored network's provenance: a table of JSON values, or None (older entries)."""
    if not isinstance(value, dict):
        return None
    return {str(k): v for k, v in value.items()}
