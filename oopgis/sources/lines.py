"""Networks from any OGR line layer (GeoPackage, shapefile, GeoJSON): what QGIS passes."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np
import pyproj
import shapely
import shapely.ops

from .._crs import as_crs, utm_crs_for
from ..errors import CRSError, InputFileError, InvalidParameterError, OopgisWarning
from ..network import Network

__all__ = [
    "COST_MODES",
    "ONEWAY_MODES",
    "ONEWAY_TRUE",
    "OnewayWarning",
    "network_from_lines",
]


#: Values of a one-way field read as "one-way" (OSM and common GIS conventions).
ONEWAY_TRUE = frozenset({"1", "yes", "true", "t", "y", "-1", "reverse", "ft", "tf", "oneway"})

#: What to do with one-way features: oopgis networks are undirected.
ONEWAY_MODES = ("warn", "ignore", "error")

COST_MODES = ("weight", "factor")


class OnewayWarning(OopgisWarning):
    """One-way features were read as two-way (oopgis networks are undirected)."""


def network_from_lines(
    path: str | Path | Any,
    *,
    layer: str | int | None = None,
    tolerance: float = 0.5,
    crs: Any = None,
    to_crs: Any = None,
    oneway_field: str | None = None,
    oneway: str = "warn",
    cost_field: str | None = None,
    cost_mode: str = "weight",
    largest_component: bool = False,
    name: str | None = None,
    attribution: str = "",
) -> Network:
    """Build a network from a line layer: each feature an edge, endpoints snapped into nodes.

    Multi-part features are split into their parts. Endpoints closer than ``tolerance``
    (metres, in the metric CRS) are merged into one node at their mean position (single
    linkage: chains of close endpoints merge transitively), and the lines' end vertices are
    moved onto it. Lines are joined only at their endpoints: a line crossing another (a
    bridge) or ending at its interior is not connected there — node the layer first if it
    should be. Closed rings (both ends in one node) are dropped; distinct lines between the
    same two nodes are all kept (each but the lightest split at its midpoint by a new node).

    Parameters
    ----------
    path : str, pathlib.Path or geopandas.GeoDataFrame
        Any OGR vector file, or a GeoDataFrame (e.g. a QGIS layer already read).
    layer : str or int, optional
        Layer name or index; default the first.
    tolerance : float
        Endpoint snapping distance in metres (>= 0).
    crs : pyproj.CRS-like, optional
        The layer's CRS when the file declares none (else refused: lengths would be
        meaningless).
    to_crs : pyproj.CRS-like, optional
        Metric CRS of the network. Default: the layer's own when projected, else its local
        UTM zone (geographic layers).
    oneway_field : str, optional
        Field marking one-way features (values in :data:`ONEWAY_TRUE`). oopgis networks are
        undirected (RD walks edges both ways), so one-way features are read as two-way:
        ``oneway="warn"`` (default) says how many with an :class:`OnewayWarning`, ``"ignore"``
        keeps quiet, ``"error"`` refuses the layer.
    cost_field : str, optional
        Numeric field giving each edge's cost. ``cost_mode="weight"``: the cost replaces the
        length ``ℓ(e)`` (in metre-equivalents: traversal costs and disambiguation costs then
        share its unit); ``"factor"``: ``ℓ(e) = geometric length × cost``. Costs must be finite
        and > 0. When some ``ℓ(e)`` falls below the edge's straight-line length, the A*
        heuristic is switched off (``Network.heuristic = "none"``) so paths stay optimal.
    largest_component : bool
        Keep only the largest connected component.
    name, attribution : str, optional
        Network name (default the file name) and data attribution for output files.

    Returns
    -------
    Network

    Raises
    ------
    oopgis.errors.InputFileError
        Missing or unreadable file, no line features, missing fields, bad costs.
    oopgis.errors.CRSError
        No CRS, or a geographic target CRS.
    """
    import geopandas as gpd

    tolerance = _check_options(tolerance, oneway, cost_mode)
    if isinstance(path, gpd.GeoDataFrame):
        df, shown = path, name or "line layer"
    else:
        df, shown = _read(Path(path), layer), str(path)
    for field in (oneway_field, cost_field):
        if field is not None and field not in df.columns:
            msg = f"line layer {shown!r} has no field {field!r} (fields: {list(df.columns)})"
            raise InputFileError(msg)
    df, geoms, target = _metric_lines(df, shown, crs, to_crs)
    if oneway_field is not None:
        _check_oneway(df, shown, oneway_field, oneway)
    cost = None if cost_field is None else _edge_costs(df, shown, cost_field)
    G = _graph(geoms, tolerance, cost, cost_mode)
    if G.number_of_edges() == 0:
        msg = f"line layer {shown!r} gives no edge (every line closes on itself)"
        raise InputFileError(msg)
    G.remove_nodes_from([n for n in list(G.nodes) if G.degree(n) == 0])
    if largest_component:
        G = G.subgraph(max(nx.connected_components(G), key=len)).copy()
    return Network.from_networkx(
        G,
        length="length",
        crs=target,
        name=name or Path(shown).name,
        attribution=attribution,
        heuristic="euclidean" if _straight_ok(G) else "none",
    )


def _check_options(tolerance: float, oneway: str, cost_mode: str) -> float:
    """Check the scalar options of :func:`network_from_lines`; return the tolerance as a float."""
    tolerance = float(tolerance)
    if not (np.isfinite(tolerance) and tolerance >= 0):
        msg = f"tolerance must be a non-negative number of metres, got {tolerance!r}"
        raise InvalidParameterError(msg)
    if oneway not in ONEWAY_MODES:
        msg = f"oneway must be one of {', '.join(ONEWAY_MODES)}, got {oneway!r}"
        raise InvalidParameterError(msg)
    if cost_mode not in COST_MODES:
        msg = f"cost_mode must be one of {', '.join(COST_MODES)}, got {cost_mode!r}"
        raise InvalidParameterError(msg)
    return tolerance


def _metric_lines(df: Any, shown: str, crs: Any, to_crs: Any) -> tuple[Any, np.ndarray, pyproj.CRS]:
    """Keep the single-part lines of positive length, in the metric target CRS.

    Returns the filtered frame, its 2D geometries and the target CRS.
    """
    df = df[df.geometry.notna() & ~df.geometry.is_empty]
    df = df[df.geometry.geom_type.isin(["LineString", "MultiLineString"])]
    if df.empty:
        msg = f"line layer {shown!r} has no line features"
        raise InputFileError(msg)
    df = df.explode(index_parts=False, ignore_index=True)
    src = as_crs(df.crs) if df.crs is not None else as_crs(crs)
    if src is None:
        msg = f"line layer {shown!r} declares no CRS; give its CRS (crs=...)"
        raise CRSError(msg)
    df = df.set_crs(src, allow_override=True)
    target = _target_crs(df, src, to_crs)
    if not src.equals(target):
        df = df.to_crs(target)
    geoms = np.asarray(df.geometry.values, dtype=object)
    geoms = shapely.force_2d(geoms)
    keep = shapely.length(geoms) > 0
    df, geoms = df[keep], geoms[keep]
    if not len(geoms):
        msg = f"line layer {shown!r} has no line of positive length"
        raise InputFileError(msg)
    return df, geoms, target


def _check_oneway(df: Any, shown: str, oneway_field: str, oneway: str) -> None:
    """Refuse or warn about one-way features, as ``oneway`` says (they are read as two-way)."""
    flags = df[oneway_field].astype(str).str.strip().str.lower().isin(ONEWAY_TRUE)
    k = int(flags.sum())
    if k and oneway == "error":
        msg = (
            f"line layer {shown!r} has {k} one-way features ({oneway_field!r}); oopgis "
            "networks are undirected: drop the one-way field to read them as two-way"
        )
        raise InputFileError(msg)
    if k and oneway == "warn":
        warnings.warn(
            f"{k} one-way features of {shown!r} read as two-way: oopgis networks are undirected",
            OnewayWarning,
            stacklevel=3,  # the caller of network_from_lines
        )


def _edge_costs(df: Any, shown: str, cost_field: str) -> np.ndarray:
    """Return the cost field as floats, checked finite and > 0."""
    cost = np.asarray(df[cost_field], dtype=np.float64) if _numeric(df[cost_field]) else None
    if cost is None or not (np.isfinite(cost).all() and cost.min() > 0):
        msg = f"cost field {cost_field!r} of {shown!r} must hold finite numbers > 0"
        raise InputFileError(msg)
    return cost


def _graph(
    geoms: np.ndarray, tolerance: float, cost: np.ndarray | None, cost_mode: str
) -> nx.Graph:
    """Snap the lines' endpoints into nodes and join them by the lines (rings dropped)."""
    # snap endpoints: single-linkage clusters within the tolerance
    first = shapely.get_coordinates(shapely.get_point(geoms, 0))
    last = shapely.get_coordinates(shapely.get_point(geoms, -1))
    ends = np.concatenate([first, last])
    label = _clusters(ends, tolerance)
    n_nodes = int(label.max()) + 1
    node_xy = np.zeros((n_nodes, 2))
    np.add.at(node_xy, label, ends)
    node_xy /= np.bincount(label, minlength=n_nodes)[:, None]
    m = len(geoms)
    u, v = label[:m], label[m:]

    G = nx.Graph()
    G.add_nodes_from((i, {"x": float(x), "y": float(y)}) for i, (x, y) in enumerate(node_xy))
    best: dict[tuple[int, int], list[tuple[float, shapely.LineString]]] = {}
    for i in range(m):
        a, b = int(u[i]), int(v[i])
        if a == b:
            continue
        coords = shapely.get_coordinates(geoms[i]).copy()
        coords[0], coords[-1] = node_xy[a], node_xy[b]
        if a > b:
            a, b, coords = b, a, coords[::-1]
        line = shapely.LineString(coords)
        w = line.length
        if cost is not None:
            w = cost[i] if cost_mode == "weight" else line.length * cost[i]
        best.setdefault((a, b), []).append((float(w), line))
    _add_edges(G, best, n_nodes)
    return G


def _add_edges(
    G: nx.Graph, best: dict[tuple[int, int], list[tuple[float, shapely.LineString]]], new: int
) -> None:
    """Add the lines between each pair of nodes: the lightest as an edge, the others split.

    Every line but the lightest is split at its midpoint by a new node (numbered from ``new``).
    """
    for (a, b), cands in best.items():
        cands.sort(key=lambda c: c[0])
        for j, (w, line) in enumerate(cands):
            if j == 0:
                G.add_edge(a, b, geometry=line, length=w)
                continue
            mid = line.interpolate(0.5, normalized=True)
            G.add_node(new, x=mid.x, y=mid.y)
            first_half = shapely.ops.substring(line, 0.0, 0.5, normalized=True)
            second_half = shapely.ops.substring(line, 0.5, 1.0, normalized=True)
            G.add_edge(a, new, geometry=first_half, length=w / 2)
            G.add_edge(new, b, geometry=second_half, length=w / 2)
            new += 1


def _straight_ok(G: nx.Graph) -> bool:
    """Whether every edge weight is >= the straight line between its ends.

    The Euclidean A* heuristic needs it.
    """
    return all(
        d["length"]
        >= np.hypot(G.nodes[a]["x"] - G.nodes[b]["x"], G.nodes[a]["y"] - G.nodes[b]["y"])
        * (1 - 1e-9)
        for a, b, d in G.edges(data=True)
    )


def _read(path: Path, layer: str | int | None):
    import pyogrio

    if not path.exists():
        msg = f"line layer file {str(path)!r} does not exist"
        raise InputFileError(msg)
    try:
        return pyogrio.read_dataframe(path, layer=layer)
    except Exception as exc:  # pyogrio raises several DataSource/Layer errors
        text = str(exc).strip().splitlines()
        msg = f"cannot read line layer {str(path)!r}: {text[0] if text else type(exc).__name__}"
        raise InputFileError(msg) from None


def _numeric(series) -> bool:
    import pandas as pd

    return pd.api.types.is_numeric_dtype(series)


def _target_crs(df, src: pyproj.CRS, to_crs: Any) -> pyproj.CRS:
    if to_crs is not None:
        target = as_crs(to_crs)
        assert target is not None  # as_crs maps only None to None
        if target.is_geographic:
            msg = f"target CRS {target.name!r} is geographic; networks need a metric CRS"
            raise CRSError(msg)
        return target
    if not src.is_geographic:
        return src
    xmin, ymin, xmax, ymax = df.to_crs("EPSG:4326").total_bounds
    return utm_crs_for(0.5 * (xmin + xmax), 0.5 * (ymin + ymax))


def _clusters(points: np.ndarray, tolerance: float) -> np.ndarray:
    """Label the single-linkage clusters of points within ``tolerance``.

    Labels are ``0..k-1``, numbered by first appearance; exact duplicates always merge.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = len(points)
    pairs = cKDTree(points).query_pairs(max(tolerance, 0.0), output_type="ndarray")
    if not len(pairs):
        pairs = np.zeros((0, 2), dtype=np.int64)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, raw = connected_components(graph, directed=False)
    _, first = np.unique(raw, return_index=True)
    order = np.argsort(first)
    relabel = np.empty_like(order)
    relabel[order] = np.arange(len(order))
    return relabel[np.searchsorted(np.unique(raw), raw)]
