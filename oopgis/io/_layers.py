"""The layers of a run file as frames: network edges and nodes, window, obstacles, endpoints."""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterator, Mapping
from datetime import date, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import pyproj
import shapely

from ..errors import CRSError, InvalidParameterError
from ..network import Network
from ..obstacles import ObstacleField
from ..policies.base import Traversal
from ..window import Window

if TYPE_CHECKING:
    from collections.abc import Sequence

    import geopandas as gpd

    from ..sources.endpoints import Snap

_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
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


def _window_type(window: Window | None) -> str:
    if window is not None and isinstance(window.geometry, shapely.MultiPolygon):
        return "MultiPolygon"
    return "Polygon"
