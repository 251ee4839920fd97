"""GeoPackage output of a run (network, window, obstacles, route, events) and atomic file writes."""

from __future__ import annotations

import json
import math
import os
import re
import sqlite3
import warnings
from collections.abc import Iterable, Iterator, Mapping
from datetime import date, datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import pyproj
import shapely

from ._files import atomic_path, check_writable
from ._styles import styles_layer
from .datasets import check_plain_file
from .errors import CRSError, InputFileError, InvalidParameterError, OutputError
from .network import Network
from .obstacles import ObstacleField
from .policies.base import Traversal
from .window import Window

if TYPE_CHECKING:
    from collections.abc import Sequence

    import geopandas as gpd

    from .sources.endpoints import Snap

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


#: The spatial layers of a run file, in the order they are written.
SPATIAL_LAYERS = (
    "network_edges",
    "window",
    "obstacles",
    "route",
    "route_legs",
    "disambiguations",
    "endpoints",
)
#: The attribute-only table holding the run's parameters and provenance.
RUN_TABLE = "run"
#: Every layer :func:`write_gpkg` always writes (extra ``tables`` come after these).
LAYERS = (*SPATIAL_LAYERS, RUN_TABLE)
#: The nodes layer, written (after ``network_edges``) for networks from a source: those with
#: node ids or edge attributes (OSM, line layers, rasters), not lattices.
NODES_LAYER = "network_nodes"
#: Columns of the ``run`` table that :func:`write_gpkg` fills itself (``edge_attributes`` only
#: for networks with source attributes).
RUN_RESERVED = ("oopgis_version", "created", "attribution", "crs", "edge_attributes")

_GPKG_VERSION = "1.3"
_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_OBSTACLE_FIELDS = ("x", "y", "radius", "truth", "p", "cost")
# field names a source attribute cannot take on network_edges (GeoPackage ignores case)
_EDGE_FIELDS = ("edge", "u", "v", "length", "connector", "fid", "geom", "geometry")
_INT64_MAX = np.iinfo(np.int64).max
#: How network_edges stores source attributes that are not plain numbers, text or booleans.
_ENCODING_NOTE = (
    "Source attributes: list and dict values (e.g. osmid after simplification) are JSON text; "
    "in a column holding such values or mixing text with other values, the non-text values "
    "are JSON text too (a text value stays as it is); empty values are NULL"
)


# -- value helpers --------------------------------------------------------------------------------
def _scalar(value: Any) -> Any:
    """Return a GeoPackage-storable scalar: numbers, text, bools, None; anything else as JSON."""
    if isinstance(value, np.generic):
        value = value.item()
    if value is None or value is pd.NA or value is pd.NaT:
        return None
    if isinstance(value, (bool, int, str, date)):  # datetimes become GeoPackage DateTime
        return value
    if isinstance(value, float):
        return None if math.isnan(value) else value
    return json.dumps(_jsonable(value), ensure_ascii=False, sort_keys=True, default=str)


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (Path, pyproj.CRS)):
        return str(value)
    return value


def _crs_text(crs: pyproj.CRS | None) -> str:
    return "local" if crs is None else crs.to_wkt()


def _check_crs(name: str, crs: pyproj.CRS | None, network_crs: pyproj.CRS | None) -> None:
    if crs is not None and network_crs is not None and crs != network_crs:
        msg = (
            f"{name} CRS {crs.name!r} differs from the network CRS {network_crs.name!r}; "
            "bring both into the network's CRS first"
        )
        raise CRSError(msg)
    if crs is not None and network_crs is None:
        msg = f"{name} has CRS {crs.name!r} but the network has none (a local frame)"
        raise CRSError(msg)


# -- layer builders -------------------------------------------------------------------------------
def _gdf(columns: dict, geometry: np.ndarray, crs: pyproj.CRS | None) -> gpd.GeoDataFrame:
    import geopandas as gpd

    geom = gpd.GeoSeries(np.asarray(geometry, dtype=object), crs=crs)
    return gpd.GeoDataFrame(columns, geometry=geom, crs=crs)


#: Rows per batch of the edges layer: the writer holds one batch of geometries at a time, so
#: any network that fits in memory can be written (a 3000 x 3000 lattice has 36 M edges).
EDGE_BATCH = 200_000
#: Edge layers longer than this are written in batches, without a spatial index: appending
#: batches to an indexed GeoPackage layer updates its R-tree row by row (4.2x slower than
#: unindexed batches for 2 M edges, benchmarks/bench_gpkg_batches.py). The description says so.
EDGE_BATCH_ABOVE = 1_000_000
_NO_INDEX_NOTE = "No spatial index (written in batches of {batch:,} edges; {n:,} edges)"


class _Batches:
    """A layer written in batches: ``frame(i)`` builds rows ``[i, i + size)`` on demand."""

    def __init__(self, n: int, frame: Any, size: int) -> None:
        self.n, self._frame, self.size = n, frame, size

    def __iter__(self) -> Iterator[gpd.GeoDataFrame]:
        for start in range(0, max(self.n, 1), self.size):
            yield self._frame(slice(start, min(start + self.size, self.n)))


def _edges_layer(network: Network) -> tuple[gpd.GeoDataFrame | _Batches, str | None]:
    """Return the edges layer, in batches, and what was written of the source attributes."""
    attrs: dict[str, Any] = {}
    report = None
    if network.edge_data is not None:
        attrs, report = _source_attributes(network.edge_data)
    stored = network.geometry

    def frame(rows: slice) -> gpd.GeoDataFrame:
        edges = network.edges[rows]
        cols: dict[str, Any] = {
            "edge": np.arange(network.n_edges, dtype=np.int64)[rows],
            "u": edges[:, 0],
            "v": edges[:, 1],
            "length": network.length[rows],
        }
        if network.connector is not None:  # the endpoints' connectors (off the network)
            cols["connector"] = network.connector[rows]
        cols.update({k: v[rows] for k, v in attrs.items()})
        if stored is not None:
            geom = stored[rows]
        else:
            seg = np.stack([network.xy[edges[:, 0]], network.xy[edges[:, 1]]], axis=1)
            geom = shapely.linestrings(seg) if len(seg) else np.zeros(0, dtype=object)
        return _gdf(cols, geom, network.crs)

    if network.n_edges <= EDGE_BATCH_ABOVE:
        return frame(slice(0, network.n_edges)), report
    return _Batches(network.n_edges, frame, EDGE_BATCH), report


def _has_source(network: Network) -> bool:
    """Whether the network comes from a source (node ids or edge attributes), not a lattice."""
    return network.node_ids is not None or network.edge_data is not None


def _nodes_layer(network: Network) -> gpd.GeoDataFrame:
    n = network.n_nodes
    ids = network.node_ids if network.node_ids is not None else np.arange(n, dtype=np.int64)
    source_id, _ = _attribute_values(pd.Series(np.asarray(ids)))
    degree = np.bincount(network.edges.ravel(), minlength=n).astype(np.int64)
    cols: dict[str, Any] = {"node": np.arange(n, dtype=np.int64)}
    osmid = network.osm_node_ids()
    if osmid is not None:  # OpenStreetMap: the id osmnx keys its nodes by (NULL: oopgis's own)
        cols["osmid"] = osmid
    cols.update(source_id=source_id, x=network.xy[:, 0], y=network.xy[:, 1], degree=degree)
    return _gdf(cols, shapely.points(network.xy) if n else np.zeros(0, dtype=object), network.crs)


def _source_attributes(data: pd.DataFrame) -> tuple[dict[str, Any], str]:
    """Return the writable columns of ``edge_data`` and a one-line account of what was written.

    A name taken by the layer's own fields (or repeating another up to case) gets a
    ``source_`` prefix; a column whose values cannot be converted is left out and named.
    """
    used = {name.lower() for name in _EDGE_FIELDS}
    out: dict[str, Any] = {}
    encoded: list[str] = []
    notes: list[str] = []
    for col in data.columns:
        name = str(col)
        new = name
        i = 1
        while not new or new.lower() in used:
            new = f"source_{name}" if i == 1 else f"source_{name}_{i}"
            i += 1
        try:
            values, as_json = _attribute_values(data[col])
        except (TypeError, ValueError, OverflowError, RecursionError) as exc:
            notes.append(f"{name!r} not written ({type(exc).__name__}: {exc})")
            continue
        if new != name:
            notes.append(f"{name!r} written as {new!r} (the name is taken)")
        used.add(new.lower())
        out[new] = values
        if as_json:
            encoded.append(new)
    total = len(data.columns)
    head = f"all {total} written" if len(out) == total else f"{len(out)} of {total} written"
    if encoded:
        head += f" (with JSON text: {', '.join(encoded)})"
    return out, "; ".join([head, *notes])


def _is_null(value: Any) -> bool:
    if value is None or value is pd.NA or value is pd.NaT:
        return True
    return isinstance(value, (float, np.floating)) and math.isnan(value)


def _attribute_values(series: pd.Series) -> tuple[Any, bool]:
    """Return a column GeoPackage can store and whether some values became JSON text."""
    dtype = series.dtype
    if pd.api.types.is_object_dtype(dtype) or isinstance(dtype, pd.CategoricalDtype):
        return _object_values(list(series.astype(object)))
    if pd.api.types.is_unsigned_integer_dtype(dtype) and len(series) and series.max() > _INT64_MAX:
        return np.array([str(v) for v in series], dtype=object), False
    if pd.api.types.is_string_dtype(dtype):
        return np.array([None if _is_null(v) else str(v) for v in series], dtype=object), False
    return series.to_numpy() if isinstance(dtype, np.dtype) else series.array, False


def _object_values(values: list) -> tuple[Any, bool]:
    """Type an object column: booleans, integers, floats, text; else text with JSON values."""
    values = [v.item() if isinstance(v, np.generic) else v for v in values]
    kinds = {_kind(v) for v in values if not _is_null(v)}
    if kinds == {"bool"}:
        return pd.array([None if _is_null(v) else v for v in values], dtype="boolean"), False
    if kinds == {"int"} and all(_is_null(v) or abs(v) <= _INT64_MAX for v in values):
        return pd.array([None if _is_null(v) else v for v in values], dtype="Int64"), False
    if kinds and kinds <= {"int", "float"}:
        return np.array([np.nan if _is_null(v) else float(v) for v in values]), False
    if kinds <= {"str"} or kinds == {"date"}:
        return np.array([None if _is_null(v) else v for v in values], dtype=object), False
    text = [None if _is_null(v) else v if isinstance(v, str) else _json(v) for v in values]
    return np.array(text, dtype=object), "json" in kinds


def _kind(value: Any) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "int"
    if isinstance(value, float):
        return "float"
    if isinstance(value, str):
        return "str"
    if isinstance(value, (date, datetime)):
        return "date"
    if isinstance(value, (Mapping, list, tuple, set, frozenset, np.ndarray)):
        return "json"
    return "other"


def _json(value: Any) -> str:
    return json.dumps(_jsonable(value), ensure_ascii=False, default=str)


def _window_layer(window: Window | None, crs: pyproj.CRS | None) -> gpd.GeoDataFrame:
    geoms = [] if window is None else [window.geometry]
    cols = {
        "area": np.array([window.area] if window is not None else [], dtype=np.float64),
    }
    return _gdf(cols, np.array(geoms, dtype=object), crs)


def _obstacles_layer(
    field: ObstacleField, traversal: Traversal | None, crs: pyproj.CRS | None
) -> gpd.GeoDataFrame:
    k = len(field)
    if traversal is None:
        ev_obs = np.zeros(0, dtype=np.int64)
        ev_true = np.zeros(0, dtype=bool)
    else:
        ev_obs = np.asarray(traversal.event_obstacle, dtype=np.int64)
        ev_true = np.asarray(traversal.event_true, dtype=bool)
    if len(ev_obs) and (ev_obs.min() < 0 or ev_obs.max() >= k):
        msg = (
            f"the traversal disambiguates obstacle {int(ev_obs.max())}, but the field has only "
            f"{k} obstacles: the traversal does not belong to this field"
        )
        raise InvalidParameterError(msg)
    order = np.full(k, -1, dtype=np.int64)
    order[ev_obs] = np.arange(len(ev_obs), dtype=np.int64)
    dis = order >= 0
    order_field = pd.array(order, dtype="Int64")
    order_field[~dis] = pd.NA  # NULL in the file: "not disambiguated" is no position at all
    outcome = np.full(k, None, dtype=object)
    outcome[ev_obs] = np.where(ev_true, "true", "false")
    layer = field.to_gdf().set_crs(crs, allow_override=True)
    geometry = layer.geometry.name
    layer["disambiguated"] = dis
    layer["order"] = order_field
    layer["outcome"] = outcome
    return layer[[c for c in layer.columns if c != geometry] + [geometry]]


def _endpoints_layer(
    network: Network, traversal: Traversal, snaps: Sequence[Snap] | None = None
) -> gpd.GeoDataFrame:
    """Return the two endpoints at their nodes: role, node, how each met the network.

    ``snap`` (``"edge"``/``"node"``/``"default"``), ``connector`` (metres from the given
    point to where it meets the network: the connector's length, or the distance to the
    node) and ``counted`` (the connector is walked, in L and C) come from ``snaps``; without
    them, a connector edge at the node (:attr:`Network.connector`) gives them, else NULL.
    """
    nodes = np.array([traversal.source, traversal.target], dtype=np.int64)
    snap: list[str | None] = [None, None]
    connector: list[float | None] = [None, None]
    counted: list[bool | None] = [None, None]
    edge: list[int | None] = [None, None]
    given = list(snaps) if snaps is not None else []
    for i, node in enumerate(nodes):
        if len(given) == 2:
            s = given[i]
            snap[i] = "default" if s.default else s.onto
            connector[i], counted[i] = float(s.distance), bool(s.counted)
            edge[i] = s.edge if s.onto == "edge" and 0 <= s.edge < network.n_edges else None
        elif network.connector is not None:
            at = network.adj_edge[network.indptr[node] : network.indptr[node + 1]]
            at = at[network.connector[at]]
            if len(at):
                geom = network.edge_geometries()[int(at[0])]
                snap[i], connector[i], counted[i] = "edge", float(geom.length), True
    cols: dict[str, Any] = {
        "role": np.array(["source", "target"], dtype=object),
        "node": nodes,
    }
    osmid = network.osm_node_ids()
    if osmid is not None:
        cols["osmid"] = osmid[nodes]
    cols.update(
        snap=np.array(snap, dtype=object),
        connector=pd.array(connector, dtype="Float64"),
        counted=pd.array(counted, dtype="boolean"),
    )
    if osmid is not None:
        cols["edge_osmid"] = _edge_osmids(network, edge)
    return _gdf(cols, shapely.points(network.xy[nodes]), network.crs)


def _edge_osmids(network: Network, edges: list[int | None]) -> Any:
    """Return the OSM way ids (``osmid``) of the edges snapped onto, as ``network_edges`` has them.

    The values of that layer's ``osmid`` column (integers, or JSON text in a column holding
    the lists of merged ways), so that the two join; NULL where no edge was snapped onto.
    """
    assert network.edge_data is not None  # an OSM network (Network.osm_node_ids)
    values, _ = _attribute_values(network.edge_data["osmid"])
    column = pd.Series(values)
    picked = [None if e is None else column.iloc[e] for e in edges]
    if pd.api.types.is_integer_dtype(column.dtype):
        return pd.array(picked, dtype="Int64")
    if pd.api.types.is_float_dtype(column.dtype):
        return pd.array(picked, dtype="Float64")
    return np.array([None if _is_null(v) else v for v in picked], dtype=object)


def _run_table(
    run: Mapping | None, network: Network | None, edge_attributes: str | None = None
) -> pd.DataFrame:
    from ._version import __version__

    run = dict(run or {})
    reserved = {name.lower() for name in (*RUN_RESERVED, "fid")}
    seen: set[str] = set()
    for key in run:
        if not isinstance(key, str) or not _NAME_RE.match(key):
            msg = f"run keys must be identifiers (letters, digits, _), got {key!r}"
            raise InvalidParameterError(msg)
        if key.lower() in reserved:
            msg = f"run key {key!r} is reserved; write_gpkg fills {', '.join(RUN_RESERVED)}"
            raise InvalidParameterError(msg)
        if key.lower() in seen:
            msg = f"run key {key!r} repeats another key up to case (GeoPackage fields ignore case)"
            raise InvalidParameterError(msg)
        seen.add(key.lower())
    row = {key: _scalar(value) for key, value in run.items()}
    row.update(
        oopgis_version=__version__,
        created=datetime.now(timezone.utc).isoformat(timespec="seconds"),
        attribution=(network.attribution or "") if network is not None else "",
        crs=_crs_text(network.crs if network is not None else run.pop("_crs", None)),
    )
    if edge_attributes is not None:
        row["edge_attributes"] = edge_attributes
    if network is not None and "unit" not in {key.lower() for key in row}:
        row["unit"] = network.unit  # of the costs and lengths: m, s or lattice units
    # a lone None has no type: store it as a NULL text field
    return pd.DataFrame(
        {k: pd.array([v], dtype="string") if v is None else [v] for k, v in row.items()}
    )


def _extra_table(name: Any, df: Any) -> pd.DataFrame:
    taken = {n.lower() for n in (*LAYERS, NODES_LAYER)}
    if not isinstance(name, str) or not _NAME_RE.match(name):
        msg = f"table names must be identifiers (letters, digits, _), got {name!r}"
        raise InvalidParameterError(msg)
    if name.lower() in taken:
        msg = (
            f"table name {name!r} clashes with a layer of the run file "
            f"({', '.join((*LAYERS, NODES_LAYER))})"
        )
        raise InvalidParameterError(msg)
    if not isinstance(df, pd.DataFrame):
        msg = f"table {name!r} must be a pandas.DataFrame, got {type(df).__name__}"
        raise InvalidParameterError(msg)
    out = df.copy()
    for col in out.columns:
        if out[col].dtype == object:
            out[col] = [_scalar(v) for v in out[col]]
    return out


# -- public API -----------------------------------------------------------------------------------
def write_gpkg(
    path: str | os.PathLike,
    *,
    network: Network,
    field: ObstacleField,
    traversal: Traversal,
    window: Window | None = None,
    run: Mapping[str, Any] | None = None,
    tables: Mapping[str, pd.DataFrame] | None = None,
    snaps: Sequence[Snap] | None = None,
) -> Path:
    """Write one run to a GeoPackage 1.3 file, atomically.

    Layers (CRS = ``network.crs``; a network without CRS is written with no CRS, the
    "Undefined SRS" record :data:`UNDEFINED_SRS`, ``srs_id = 99999``):

    - ``network_edges`` (LineString): ``edge`` (the row of ``network.edges``), ``u``, ``v``
      (node indices, the ``node`` of ``network_nodes``), ``length``, ``connector`` (for a
      network split at its endpoints: the edge joins a given point to the network, off it;
      source attributes NULL); then, for a network with
      source attributes (:attr:`Network.edge_data`: OSM ``osmid``, ``name``, ``highway``,
      ``oneway``, ``maxspeed``...; a line layer's fields), one field per attribute. Numbers,
      booleans and text keep their type (empty values are NULL); list and dict values (OSM
      ``osmid`` lists after simplification) are JSON text, and in a column holding such values
      or mixing text with other values the non-text values are JSON text too (text stays as
      it is: ``"Avenida"`` and ``'["Avenida", "Calle 5"]'``). The layer description says so.
      An attribute named like one of the fields above (or ``fid``/``geom``/``geometry``, or
      repeating another up to case) is written as ``source_<name>``; the ``run`` table's
      ``edge_attributes`` says what was written, renamed or, if its values cannot be
      converted, left out.
    - ``network_nodes`` (Point), for networks from a source (with node ids or edge
      attributes: OSM, line layers, rasters; not lattices): ``node`` (index into
      ``network.xy``), on OpenStreetMap networks ``osmid`` (the OSM node id, the key of
      osmnx's graphs; NULL for the nodes oopgis made: midpoints splitting parallel edges,
      the split points and given points of edge snaps;
      :meth:`Network.osm_node_ids`), ``source_id`` (:attr:`Network.node_ids`, every node's
      key in :meth:`Network.to_osmnx` including oopgis's own negative ones: the OSM node
      id, raster cell id...; ``node`` when the source has none), ``x``, ``y``, ``degree``
      (incident edges). Line layers, rasters and lattices have no ``osmid`` column.
    - ``window`` (Polygon/MultiPolygon): the insertion window and its ``area``; created empty
      when ``window`` is None, so every run file has the same layers.
    - ``obstacles`` (Polygon, disks with 16 segments per quarter circle; the exact centres are
      the fields): ``id``, ``x``, ``y``, ``radius``, ``truth``, ``p``, ``cost``,
      ``disambiguated``, ``order`` (position in the disambiguation sequence from 0, **NULL**
      when not disambiguated) and ``outcome`` (``"true"``/``"false"``, NULL when not
      disambiguated).
    - ``route`` (LineString, one feature): the walk, with ``policy``, ``status``, ``cost`` (C),
      ``length`` (L), ``disambiguation_cost``, ``n_disambiguations``, ``replans``, ``source``,
      ``target`` (node indices; on OpenStreetMap networks each followed by its OSM id,
      ``source_osmid``, ``target_osmid``, NULL for a node oopgis made). A walk of a single
      vertex (source = target, or stuck at the source) is written as a degenerate two-point
      line on that vertex, so the layer always has its row.
    - ``route_legs`` (LineString): one feature per leg of :meth:`Traversal.legs`, with ``leg``,
      ``start_vertex``, ``end_vertex`` (on OSM networks with ``start_osmid``, ``end_osmid``),
      ``length`` (sum of the walked edges' lengths); a single-vertex leg is a degenerate
      two-point line like the route.
    - ``disambiguations`` (Point, at the event vertex): ``order``, ``step``, ``vertex`` (on
      OSM networks with ``vertex_osmid``), ``obstacle``, ``outcome``, ``cost``,
      ``cumulative_cost``; created empty (with its fields) when nothing was disambiguated.
    - ``endpoints`` (Point, at the endpoint nodes: the given points when their connectors
      are walked): ``role`` (``"source"``/``"target"``), ``node``, ``snap`` (``"edge"``,
      ``"node"`` or ``"default"``), ``connector`` (metres from the given point to where it
      meets the network) and ``counted`` (the connector is in L and C); the last three from
      ``snaps``, or a connector edge at the node, else NULL. On OpenStreetMap networks also
      ``osmid`` after ``node`` (the node's OSM id; NULL for an edge snap's given point or
      split point, which is no OSM node) and ``edge_osmid`` last (edge snaps: the OSM way id
      of the edge snapped onto, as ``network_edges`` has it in ``osmid``, JSON text where
      that column holds merged ways' lists, so the two join; NULL for node and default
      snaps).
    - ``run`` (attribute-only table, one row): the ``run`` items plus ``oopgis_version``,
      ``created`` (UTC, ISO 8601), ``attribution``, ``crs`` (WKT, or ``"local"``) and, for
      a network with source attributes, ``edge_attributes``. Non-scalar values are
      JSON-encoded.
    - one attribute-only table per item of ``tables``.

    When straight edges are replaced by real geometries (OSM, rasters) the route and legs follow
    those shapes. A non-empty ``network.attribution`` is stored as every layer's description
    (``gpkg_contents.description``; ``network_edges`` adds the attribute encoding) and in the
    ``run`` table.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.gpkg`` file; an existing file is replaced.
    network : Network
        The network routed on.
    field : ObstacleField
        The obstacles (same CRS as the network, or none).
    traversal : Traversal
        A traversal of ``network`` among ``field``.
    window : Window, optional
        The insertion window (same CRS as the network, or none).
    run : mapping, optional
        Parameters and provenance for the ``run`` table (seed, composition, ...); keys must be
        identifiers and may not be one of :data:`RUN_RESERVED`.
    tables : mapping of str to pandas.DataFrame, optional
        Extra attribute-only tables (e.g. a per-realization ``reps`` table).
    snaps : sequence of Snap, optional
        How the source and the target snapped onto the network
        (:attr:`Scenario.snaps <oopgis.scenarios.Scenario.snaps>`), for the ``endpoints``
        layer.

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        When ``path`` cannot be written (checked before any work) or writing fails; no partial
        file is left and an existing file at ``path`` is kept.
    oopgis.errors.CRSError
        When the field or window CRS differs from the network's.
    oopgis.errors.InvalidParameterError
        When the traversal does not fit the network or field, or ``run``/``tables`` are invalid.
    """
    dest = check_writable(path)
    crs = network.crs
    _check_crs("obstacle field", field.crs, crs)
    if window is not None:
        _check_crs("window", window.crs, crs)
    for role in ("source", "target"):
        node = int(getattr(traversal, role))
        if not 0 <= node < network.n_nodes:
            msg = f"traversal {role} {node} is not a node of network {network.name!r}"
            raise InvalidParameterError(msg)
    edges_layer, edge_report = _edges_layer(network)
    window_layer = _window_layer(window, crs)
    obstacles_layer = _obstacles_layer(field, traversal, crs)
    frames = traversal.to_gdf(network)
    attribution = network.attribution or ""
    layers: list[tuple[str, Any, str | None]] = [("network_edges", edges_layer, "LineString")]
    if _has_source(network):
        layers.append((NODES_LAYER, _nodes_layer(network), "Point"))
    layers += [
        ("window", window_layer, _window_type(window)),
        ("obstacles", obstacles_layer, "Polygon"),
        ("route", frames.route, "LineString"),
        ("route_legs", frames.legs, "LineString"),
        ("disambiguations", frames.events, "Point"),
        ("endpoints", _endpoints_layer(network, traversal, snaps), "Point"),
        (RUN_TABLE, _run_table(run, network, edge_report), None),
    ]
    for name, df in (tables or {}).items():
        layers.append((name, _extra_table(name, df), None))
    descriptions = {}
    notes = [attribution, _ENCODING_NOTE if edge_report is not None else ""]
    if isinstance(edges_layer, _Batches):
        notes.append(_NO_INDEX_NOTE.format(batch=edges_layer.size, n=edges_layer.n))
    if any(notes[1:]):
        descriptions["network_edges"] = ". ".join(t for t in notes if t)
    layers.append(styles_layer(layers))  # default QGIS styles, in the same atomic write
    _write_layers(dest, layers, crs, attribution, descriptions)
    return dest


def _write_layers(
    dest: Path,
    layers: list,
    crs: pyproj.CRS | None,
    description: str,
    descriptions: Mapping[str, str] | None = None,
) -> None:
    """Write ``(name, frame, geometry type or None)`` layers to ``dest`` atomically.

    Every layer gets ``description`` unless ``descriptions`` names its own.
    """
    import pyogrio

    spatial_opts = {"SRID": "-1"} if crs is None and _gdal_at_least(3, 9) else {}
    with atomic_path(dest) as tmp:
        try:
            for i, (name, df, gtype) in enumerate(layers):
                text = (descriptions or {}).get(name, description)
                opts = {"DESCRIPTION": text} if text else {}
                kwargs: dict[str, Any] = {}
                if gtype is not None:
                    opts.update(spatial_opts)
                    kwargs["geometry_type"] = gtype
                batches = df if isinstance(df, _Batches) else (df,)
                if isinstance(df, _Batches):
                    opts["SPATIAL_INDEX"] = "NO"
                for j, batch in enumerate(batches):
                    with warnings.catch_warnings():
                        # pyogrio warns for every layer without CRS: the local frame here
                        warnings.filterwarnings(
                            "ignore", message=".*crs.*not provided", category=UserWarning
                        )
                        pyogrio.write_dataframe(
                            batch,
                            str(tmp),
                            layer=name,
                            driver="GPKG",
                            dataset_options={"VERSION": _GPKG_VERSION} if i == j == 0 else None,
                            layer_options=(opts or None) if j == 0 else None,
                            append=j > 0,
                            **kwargs,
                        )
            if crs is None:
                _mark_undefined_srs(tmp)
        except (
            OSError,
            sqlite3.Error,
            pyogrio.errors.DataSourceError,
            pyogrio.errors.DataLayerError,
        ) as exc:
            msg = f"cannot write GeoPackage {str(dest)!r}: {exc}"
            raise OutputError(msg) from exc


#: The ``gpkg_spatial_ref_sys`` row of the layers of a network without CRS (the lattice's
#: local frame): GDAL's own "Undefined SRS" record (``srs_id`` 99999), with GeoPackage's
#: ``undefined`` definition. GDAL >= 3.9 reads it as no CRS by its name, and QGIS then draws
#: the layers as they are, marked "no CRS". An engineering CRS (GeoPackage's ``srs_id = -1``,
#: GDAL's own 99999 record with a WKT, or any explicit ``ENGCRS``) becomes the project's CRS in
#: QGIS 3.22, which then fails to transform it to WGS 84 and to its ellipsoid's CRS and puts
#: "No transform available between ..." in the message bar; ``srs_id = 0`` is GeoPackage's
#: undefined *geographic* SRS, which would read the lattice as degrees.
UNDEFINED_SRS = {
    "srs_name": "Undefined SRS",
    "srs_id": 99999,
    "organization": "GDAL",
    "organization_coordsys_id": 99999,
    "definition": "undefined",
    "description": "undefined Cartesian frame: no CRS, coordinates in the network's own units",
}


def _mark_undefined_srs(path: Path) -> None:
    """Give the feature tables of ``path`` the :data:`UNDEFINED_SRS` record (no CRS)."""
    row = UNDEFINED_SRS
    con = sqlite3.connect(path)
    try:
        with con:
            # GDAL < 3.9 wrote its own record there (a WKT that reads as an engineering CRS)
            con.execute("DELETE FROM gpkg_spatial_ref_sys WHERE srs_id = ?", (row["srs_id"],))
            con.execute(
                "INSERT INTO gpkg_spatial_ref_sys (srs_name, srs_id, organization, "
                "organization_coordsys_id, definition, description) VALUES (?, ?, ?, ?, ?, ?)",
                tuple(row[k] for k in (
                    "srs_name", "srs_id", "organization", "organization_coordsys_id",
                    "definition", "description",
                )),
            )  # fmt: skip
            features = "SELECT table_name FROM gpkg_contents WHERE data_type = 'features'"
            for table in ("gpkg_contents", "gpkg_geometry_columns"):
                con.execute(
                    f"UPDATE {table} SET srs_id = ? WHERE table_name IN ({features})",
                    (row["srs_id"],),
                )
    finally:
        con.close()


def write_layers(
    path: str | os.PathLike,
    layers: Iterable[tuple[str, Any, str | None]],
    *,
    crs: pyproj.CRS | None,
    description: str = "",
) -> Path:
    """Write ``(name, frame, geometry type or None)`` layers to a GeoPackage, atomically.

    The general writer behind :func:`write_gpkg` (for outputs with their own layers, such as
    ``oopgis fit``): the same atomic write (temporary file, then rename), GeoPackage version
    and CRS handling, and the default QGIS styles of the layers :mod:`oopgis._styles` knows.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.gpkg`` file; an existing file is replaced.
    layers : iterable of tuple
        ``(name, GeoDataFrame or DataFrame, geometry type)``; ``None`` for attribute tables.
    crs : pyproj.CRS or None
        The layers' CRS (``None``: no CRS, the :data:`UNDEFINED_SRS` record).
    description : str
        Every layer's description (``gpkg_contents.description``).

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    oopgis.errors.OutputError
        ``path`` cannot be written; no partial file is left.
    """
    dest = check_writable(path)
    entries = list(layers)
    entries.append(styles_layer(entries))
    _write_layers(dest, entries, crs, description)
    return dest


def write_obstacles(
    path: str | os.PathLike,
    *,
    field: ObstacleField,
    window: Window | None = None,
    run: Mapping[str, Any] | None = None,
    attribution: str = "",
) -> Path:
    """Write a sampled obstacle field (no traversal) to a GeoPackage 1.3 file, atomically.

    Layers (CRS = the field's): ``points`` (the disk centres as points, with ``id``,
    ``truth``, ``p``, ``cost``, ``radius``), ``obstacles`` (the disks, the fields of
    :func:`write_gpkg`'s layer, which :func:`read_obstacles` and ``oopgis route --obstacles``
    read back), ``window`` and the ``run`` table.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.gpkg`` file; an existing file is replaced.
    field : ObstacleField
        The obstacles.
    window : Window, optional
        The window they were sampled in (same CRS).
    run : mapping, optional
        Parameters and diagnostics for the ``run`` table.
    attribution : str
        Data attribution stored in every layer's description.

    Returns
    -------
    pathlib.Path
    """
    dest = check_writable(path)
    crs = field.crs
    if window is not None:
        _check_crs("window", window.crs, crs)
    k = len(field)
    points = _gdf(
        {
            "id": np.arange(k, dtype=np.int64),
            "truth": field.truth.astype(bool),
            "p": field.p,
            "cost": field.cost,
            "radius": field.radius,
        },
        shapely.points(field.centers) if k else np.zeros(0, dtype=object),
        crs,
    )
    run = dict(run or {})
    run["_crs"] = crs
    layers = [
        ("points", points, "Point"),
        ("obstacles", _obstacles_layer(field, None, crs), "Polygon"),
        ("window", _window_layer(window, crs), _window_type(window)),
        (RUN_TABLE, _run_table_named(run, attribution), None),
    ]
    layers.append(styles_layer(layers))  # default QGIS styles, in the same atomic write
    _write_layers(dest, layers, crs, attribution)
    return dest


#: The per-placement layers of :func:`write_compare_gpkg`, each named ``<label>_<layer>``.
COMPARE_LAYERS = ("obstacles", "route", "route_legs", "disambiguations")


def write_compare_gpkg(
    path: str | os.PathLike,
    *,
    network: Network,
    runs: Mapping[str, tuple[ObstacleField, Traversal]],
    window: Window | None = None,
    run: Mapping[str, Any] | None = None,
    tables: Mapping[str, pd.DataFrame] | None = None,
    snaps: Sequence[Snap] | None = None,
) -> Path:
    """Write several placements on one network to a GeoPackage 1.3 file, atomically.

    The shared layers are those of :func:`write_gpkg`: ``network_edges`` (and
    ``network_nodes`` for networks from a source), ``window`` and ``endpoints``; then, for
    each placement ``label``, a group of layers ``<label>_obstacles``, ``<label>_route``,
    ``<label>_route_legs`` and ``<label>_disambiguations`` with the fields of their
    :func:`write_gpkg` namesakes; the ``run`` table, the extra ``tables`` and the default
    QGIS styles of every layer in ``layer_styles``.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.gpkg`` file; an existing file is replaced.
    network : Network
        The network every placement was routed on.
    runs : mapping of str to (ObstacleField, Traversal)
        Placement label (an identifier) → its field and traversal, in layer order; every
        traversal has the same source and target.
    window : Window, optional
        The insertion window shared by the placements.
    run : mapping, optional
        Items of the ``run`` table (as :func:`write_gpkg`).
    tables : mapping of str to pandas.DataFrame, optional
        Extra attribute-only tables (e.g. the compare table).
    snaps : sequence of Snap, optional
        How the source and the target snapped (as :func:`write_gpkg`).

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        ``path`` cannot be written (checked before any work) or writing fails.
    oopgis.errors.CRSError
        A field or the window in another CRS than the network's.
    oopgis.errors.InvalidParameterError
        No run, a label that is not an identifier, traversals with different endpoints or not
        fitting the network, or invalid ``run``/``tables``.
    """
    from ._styles import STYLED_LAYERS, styles_table

    dest = check_writable(path)
    crs = network.crs
    if not runs:
        msg = "write_compare_gpkg needs at least one placement in runs"
        raise InvalidParameterError(msg)
    if window is not None:
        _check_crs("window", window.crs, crs)
    ends = {(int(t.source), int(t.target)) for _, t in runs.values()}
    if len(ends) != 1:
        msg = f"the placements' traversals have different endpoints {sorted(ends)}"
        raise InvalidParameterError(msg)
    first = next(iter(runs.values()))[1]
    for node in ends.pop():
        if not 0 <= node < network.n_nodes:
            msg = f"traversal endpoint {node} is not a node of network {network.name!r}"
            raise InvalidParameterError(msg)
    edges_layer, edge_report = _edges_layer(network)
    layers: list[tuple[str, Any, str | None]] = [("network_edges", edges_layer, "LineString")]
    if _has_source(network):
        layers.append((NODES_LAYER, _nodes_layer(network), "Point"))
    layers += [
        ("window", _window_layer(window, crs), _window_type(window)),
        ("endpoints", _endpoints_layer(network, first, snaps), "Point"),
    ]
    styled = {name: name for name, _, _ in layers}
    for label, (fld, trav) in runs.items():
        if not isinstance(label, str) or not _NAME_RE.match(label):
            msg = f"placement labels must be identifiers (letters, digits, _), got {label!r}"
            raise InvalidParameterError(msg)
        _check_crs(f"obstacle field of {label!r}", fld.crs, crs)
        frames = trav.to_gdf(network)
        group = (
            ("obstacles", _obstacles_layer(fld, trav, crs), "Polygon"),
            ("route", frames.route, "LineString"),
            ("route_legs", frames.legs, "LineString"),
            ("disambiguations", frames.events, "Point"),
        )
        for base, frame, gtype in group:
            layers.append((f"{label}_{base}", frame, gtype))
            styled[f"{label}_{base}"] = base
    layers.append((RUN_TABLE, _run_table(run, network, edge_report), None))
    for name, df in (tables or {}).items():
        if name.lower() in {n.lower() for n in styled}:
            msg = f"table name {name!r} clashes with a layer of the compare file"
            raise InvalidParameterError(msg)
        layers.append((name, _extra_table(name, df), None))
    styles = styles_table(styled.values())  # one row per styled layer, in layer order
    styles["f_table_name"] = [n for n, base in styled.items() if base in STYLED_LAYERS]
    layers.append(("layer_styles", styles, None))
    attribution = network.attribution or ""
    descriptions = {}
    notes = [attribution, _ENCODING_NOTE if edge_report is not None else ""]
    if isinstance(edges_layer, _Batches):
        notes.append(_NO_INDEX_NOTE.format(batch=edges_layer.size, n=edges_layer.n))
    if any(notes[1:]):
        descriptions["network_edges"] = ". ".join(t for t in notes if t)
    _write_layers(dest, layers, crs, attribution, descriptions)
    return dest


def _run_table_named(run: dict, attribution: str) -> pd.DataFrame:
    crs = run.pop("_crs", None)
    table = _run_table(run, None)
    table["attribution"] = attribution
    table["crs"] = _crs_text(crs)
    return table


def _window_type(window: Window | None) -> str:
    if window is not None and isinstance(window.geometry, shapely.MultiPolygon):
        return "MultiPolygon"
    return "Polygon"


def _gdal_at_least(major: int, minor: int) -> bool:
    import pyogrio

    return tuple(pyogrio.__gdal_version__[:2]) >= (major, minor)


def write_table(table: pd.DataFrame, path: str | os.PathLike) -> Path:
    """Write a plain table (e.g. per-realization results) to Parquet or CSV, atomically.

    Parameters
    ----------
    table : pandas.DataFrame
        The table; its index is not written.
    path : str or os.PathLike
        Output file ending in ``.parquet`` or ``.csv``; an existing file is replaced.

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        When ``path`` cannot be written; no partial file is left.
    """
    if not isinstance(table, pd.DataFrame):
        msg = f"table must be a pandas.DataFrame, got {type(table).__name__}"
        raise InvalidParameterError(msg)
    dest = check_writable(path, suffixes=(".parquet", ".csv"))
    with atomic_path(dest) as tmp:
        try:
            if dest.suffix.lower() == ".csv":
                table.to_csv(tmp, index=False)
            else:
                table.to_parquet(tmp, index=False)
        except OSError as exc:
            msg = f"cannot write table {str(dest)!r}: {exc}"
            raise OutputError(msg) from exc
    return dest


def read_layers(path: str | os.PathLike) -> list[str]:
    """Return the names of the layers and tables of a vector file (e.g. a run GeoPackage).

    Parameters
    ----------
    path : str or os.PathLike
        Any OGR-readable vector file.

    Returns
    -------
    list of str
    """
    import pyogrio

    src = _existing(path)
    try:
        return [str(name) for name in pyogrio.list_layers(src)[:, 0]]
    except Exception as exc:  # pyogrio raises several DataSource errors
        msg = f"cannot read layers of {str(src)!r}: {exc}"
        raise InputFileError(msg) from None


def read_obstacles(
    path: str | os.PathLike, *, layer: str = "obstacles", allow_virtual: bool = False
) -> ObstacleField:
    """Load an obstacle field written by :func:`write_gpkg` (or any layer with the same fields).

    Centres come from the exact ``x``/``y`` fields (not the polygon outlines), with ``radius``,
    ``truth``, ``p`` and ``cost``; rows are ordered by ``id`` when that field exists. The CRS
    is the layer's; GeoPackage's undefined SRSs give ``None`` (a local frame).

    Parameters
    ----------
    path : str or os.PathLike
        The GeoPackage (or other vector file).
    layer : str
        Layer name.
    allow_virtual : bool
        Read GDAL virtual sources too (a VRT, ``/vsi...`` paths, URLs, archives), which can
        make GDAL read other files (:func:`oopgis.datasets.check_plain_file`). Default:
        refuse them.

    Returns
    -------
    ObstacleField

    Raises
    ------
    oopgis.errors.InputFileError
        When the file, the layer or one of the fields is missing, the values are invalid, or
        the file is a virtual source (without ``allow_virtual``).
    """
    import pyogrio

    check_plain_file(path, what="obstacles file", allow_virtual=allow_virtual)
    src = _existing(path)
    names = read_layers(src)
    if layer not in names:
        msg = f"{str(src)!r} has no layer {layer!r} (layers: {', '.join(names) or 'none'})"
        raise InputFileError(msg)
    try:
        info = pyogrio.read_info(src, layer=layer)
    except Exception as exc:
        msg = f"cannot read layer {layer!r} of {str(src)!r}: {exc}"
        raise InputFileError(msg) from None
    fields = [str(f) for f in info["fields"]]
    missing = [f for f in _OBSTACLE_FIELDS if f not in fields]
    if missing:
        msg = (
            f"layer {layer!r} of {str(src)!r} lacks the field(s) {', '.join(missing)} "
            f"(has: {', '.join(fields) or 'none'})"
        )
        raise InputFileError(msg)
    wanted = [*_OBSTACLE_FIELDS, *(["id"] if "id" in fields else [])]
    try:
        df = pyogrio.read_dataframe(src, layer=layer, columns=wanted, read_geometry=False)
    except Exception as exc:
        msg = f"cannot read layer {layer!r} of {str(src)!r}: {exc}"
        raise InputFileError(msg) from None
    try:
        return ObstacleField.from_gdf(df, crs=_read_crs(info.get("crs")))
    except Exception as exc:
        msg = f"layer {layer!r} of {str(src)!r} is not a valid obstacle field: {exc}"
        raise InputFileError(msg) from None


def read_crs(path: str | os.PathLike, *, layer: str = "network_edges") -> pyproj.CRS | None:
    """Return the CRS of a layer; ``None`` for GeoPackage's undefined (local) SRSs.

    Parameters
    ----------
    path : str or os.PathLike
        The GeoPackage.
    layer : str
        Layer name.

    Returns
    -------
    pyproj.CRS or None
    """
    import pyogrio

    src = _existing(path)
    try:
        info = pyogrio.read_info(src, layer=layer)
    except Exception as exc:
        msg = f"cannot read layer {layer!r} of {str(src)!r}: {exc}"
        raise InputFileError(msg) from None
    return _read_crs(info.get("crs"))


def _read_crs(text: str | None) -> pyproj.CRS | None:
    if not text:
        return None
    crs = pyproj.CRS.from_user_input(text)
    if crs.name.startswith("Undefined"):  # GPKG srs_id -1 / 0 / GDAL's 99999
        return None
    return crs


def _existing(path: str | os.PathLike) -> Path:
    src = Path(path).expanduser()
    if not src.is_file():
        what = "is a directory" if src.is_dir() else "does not exist"
        msg = f"input file {str(src)!r} {what}"
        raise InputFileError(msg)
    return src
