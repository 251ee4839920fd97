"""Networks to and from node and edge GeoDataFrames, osmnx's ``graph_to_gdfs`` style."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import pyproj
import shapely
import shapely.ops

from .._crs import as_crs
from ..errors import CRSError, InvalidParameterError, NetworkError
from .core import Network, _orient, oneway_flags

if TYPE_CHECKING:
    import geopandas as gpd

__all__ = ["from_gdfs", "to_gdfs"]

# edge columns of Network.to_gdfs that are not source attributes
_EDGE_COLUMNS = ("u", "v", "key", "length", "geometry")


def from_gdfs(
    nodes: gpd.GeoDataFrame,
    edges: gpd.GeoDataFrame,
    *,
    name: str | None = None,
    attribution: str | None = None,
    heuristic: str | None = None,
    directed: bool | None = None,
) -> Network:
    """Build a network from node and edge GeoDataFrames (the inverse of :meth:`to_gdfs`).

    Accepts :meth:`to_gdfs`'s frames and osmnx's ``graph_to_gdfs`` frames alike: nodes
    indexed by their id (``osmid``), with ``x``/``y`` columns or point geometries; edges with
    ``u``/``v`` node ids as columns or index levels (osmnx's ``(u, v, key)`` index), an
    optional ``length`` and LineString geometries (missing ones are straight). Geometries
    are oriented from ``u`` to ``v``; when every one is the straight segment between its
    ends the network keeps no geometry. Columns other than ``u``, ``v``, ``key``,
    ``length`` and the geometry become :attr:`edge_data`. Frames in degrees are projected
    to their UTM zone, and lengths then come from the projected geometries.

    Parameters
    ----------
    nodes, edges : geopandas.GeoDataFrame
        The nodes (row order = node index) and the undirected edges (one row each).
    name, attribution : str, optional
        Default: those :meth:`to_gdfs` recorded in the frames' ``attrs``, else ``"network"``
        and none.
    heuristic : {"euclidean", "octile", "none"}, optional
        Default: the recorded one when the frames still hold exactly the network
        :meth:`to_gdfs` wrote, else ``"euclidean"``.
    directed : bool, optional
        Read the boolean ``oneway`` column as each row's one-way flag (``u → v`` only);
        default: whether :meth:`to_gdfs` recorded a directed network. Undirected, a
        ``oneway`` column is a source attribute like any other. The weight and its unit
        (``length`` holds travel times in seconds for a travel-time network) are the
        recorded ones, else length in metres.

    Returns
    -------
    Network

    Raises
    ------
    oopgis.errors.CRSError
        When the two frames' CRSs differ.
    oopgis.errors.NetworkError
        Missing columns, duplicate node ids, or edges naming nodes that are not in ``nodes``.
    """
    crs = _frames_crs(nodes, edges)
    projected = crs is not None and crs.is_geographic
    if projected:
        crs = nodes.estimate_utm_crs()
        nodes, edges = nodes.to_crs(crs), edges.to_crs(crs)
    ids = nodes.index
    if not ids.is_unique:
        msg = "the nodes GeoDataFrame has duplicate ids in its index"
        raise NetworkError(msg)
    xy = _node_xy(nodes, use_columns=not projected)
    pair = np.column_stack([ids.get_indexer(_edge_ends(edges, end)) for end in ("u", "v")])
    if len(pair) and (pair < 0).any():
        bad = _edge_ends(edges, "u" if (pair[:, 0] < 0).any() else "v")[pair.min(axis=1) < 0]
        msg = f"edges refer to node ids not in the nodes GeoDataFrame: {list(bad[:5])}"
        raise NetworkError(msg)
    pair = pair.astype(np.int64).reshape(-1, 2)
    geometry = _edge_geometry(edges, xy, pair)
    if not projected and "length" in edges.columns:
        length = edges["length"].to_numpy(np.float64)
    else:
        length = None
    meta = dict(edges.attrs.get("oopgis") or nodes.attrs.get("oopgis") or {})
    directed = bool(meta.get("directed", False)) if directed is None else bool(directed)
    skip = (*_EDGE_COLUMNS, "oneway") if directed else _EDGE_COLUMNS
    extra = [c for c in edges.columns if c not in skip and c != edges.geometry.name]
    edge_data = edges[extra].reset_index(drop=True) if extra else None
    oneway = None
    if directed:
        if "oneway" not in edges.columns:
            msg = "a directed network needs a boolean 'oneway' column in the edges frame"
            raise NetworkError(msg)
        oneway = oneway_flags(edges["oneway"].to_numpy()) != 0
    trusted = meta.get("fingerprint") == _fingerprint(xy, pair)
    default_ids = ids.name in (None, "node") and np.array_equal(ids, np.arange(len(ids)))
    return Network.from_arrays(
        xy,
        pair,
        length=length,
        crs=crs,
        geometry=geometry,
        node_ids=None if default_ids else ids.to_numpy(),
        heuristic=heuristic or (meta.get("heuristic", "euclidean") if trusted else "euclidean"),
        spacing=float(meta.get("spacing", 1.0)) if trusted else 1.0,
        name=name or str(meta.get("name", "network")),
        attribution=attribution if attribution is not None else str(meta.get("attribution", "")),
        grid=meta.get("grid") if trusted else None,
        edge_data=edge_data,
        oneway=oneway,
        weight=str(meta.get("weight", "length")),
        unit=str(meta.get("unit", "")),
        simplified=meta.get("simplified") is True,
    )


def to_gdfs(
    network: Network, *, nodes: bool = True, edges: bool = True
) -> tuple[gpd.GeoDataFrame, gpd.GeoDataFrame] | gpd.GeoDataFrame:
    """Return the network as node and edge GeoDataFrames, osmnx's ``graph_to_gdfs`` style.

    - nodes: indexed by ``osmid`` (the source ids) when the network has them, else by
      ``node`` (``0..N-1``), in node order; columns ``x``, ``y`` and point ``geometry``.
    - edges: indexed by ``(u, v, key)`` (node ids as in the nodes' index, ``key``
      numbering parallel edges from 0), one row per edge in edge order; the
      source attributes (:attr:`edge_data`) when the network carries them, a boolean
      ``oneway`` (``u → v`` only) when it is :attr:`directed`, ``length`` (the weight) and
      the real ``geometry`` oriented from ``u`` to ``v`` (straight segments otherwise).

    Both have the network's CRS; their ``attrs["oopgis"]`` record the name, attribution,
    heuristic, lattice layout, direction, weight, unit and :attr:`simplified` for
    :meth:`from_gdfs`.

    Parameters
    ----------
    nodes, edges : bool
        Which frames to return.

    Returns
    -------
    geopandas.GeoDataFrame or tuple of geopandas.GeoDataFrame
        ``(nodes, edges)``, or the one asked for.
    """
    import geopandas as gpd

    if not (nodes or edges):
        msg = "to_gdfs needs nodes=True, edges=True or both"
        raise InvalidParameterError(msg)
    ids = network.node_ids if network.node_ids is not None else np.arange(network.n_nodes)
    meta = {
        "name": network.name,
        "attribution": network.attribution,
        "heuristic": network.heuristic,
        "spacing": network.spacing,
        "grid": network.grid,
        "fingerprint": _fingerprint(network.xy, network.edges),
        "directed": network.directed,
        "weight": network.weight,
        "unit": network.unit,
        "simplified": network.simplified,
    }
    frames = []
    if nodes:
        index = pd.Index(ids, name="osmid" if network.node_ids is not None else "node")
        geom = gpd.GeoSeries(shapely.points(network.xy), index=index, crs=network.crs)
        gdf = gpd.GeoDataFrame(
            {"x": network.xy[:, 0], "y": network.xy[:, 1]},
            index=index,
            geometry=geom,
            crs=network.crs,
        )
        gdf.attrs["oopgis"] = dict(meta)
        frames.append(gdf)
    if edges:
        key = pd.DataFrame(network.edges).groupby([0, 1], sort=False).cumcount().to_numpy()
        index = pd.MultiIndex.from_arrays(
            [ids[network.edges[:, 0]], ids[network.edges[:, 1]], key], names=["u", "v", "key"]
        )
        cols: dict[str, Any] = {}
        if network.edge_data is not None:
            cols = {c: network.edge_data[c].to_numpy() for c in network.edge_data.columns}
        if network.oneway is not None:
            cols["oneway"] = network.oneway  # the routing's direction, over any source field
        cols["length"] = network.length
        geom = gpd.GeoSeries(network.edge_geometries(), index=index, crs=network.crs)
        gdf = gpd.GeoDataFrame(cols, index=index, geometry=geom, crs=network.crs)
        gdf.attrs["oopgis"] = dict(meta)
        frames.append(gdf)
    return frames[0] if len(frames) == 1 else (frames[0], frames[1])


def _fingerprint(xy: np.ndarray, edges: np.ndarray) -> str:
    """Return a digest of the node coordinates and edges (is a frame still the network?)."""
    import hashlib

    h = hashlib.sha256(np.ascontiguousarray(xy, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(edges, dtype=np.int64).tobytes())
    return h.hexdigest()


def _frames_crs(nodes: Any, edges: Any) -> pyproj.CRS | None:
    """Return the common CRS of two GeoDataFrames; raise a CRSError naming both."""
    import geopandas as gpd

    for what, frame in (("nodes", nodes), ("edges", edges)):
        if not isinstance(frame, gpd.GeoDataFrame):
            msg = f"{what} must be a geopandas.GeoDataFrame, got {type(frame).__name__}"
            raise NetworkError(msg)
    # GeoPackage's undefined SRSs (a local frame) read back as "Undefined Cartesian SRS"
    a, b = (
        None if c is None or c.name.startswith("Undefined") else c
        for c in (as_crs(nodes.crs), as_crs(edges.crs))
    )
    if (a is None) != (b is None) or (a is not None and b is not None and not a.equals(b)):
        na = a.name if a is not None else "local frame"
        nb = b.name if b is not None else "local frame"
        msg = f"the nodes CRS ({na}) differs from the edges CRS ({nb})"
        raise CRSError(msg)
    return a


def _node_xy(nodes: Any, *, use_columns: bool) -> np.ndarray:
    """``(N, 2)`` node coordinates: the ``x``/``y`` columns, else the point geometries."""
    if use_columns and {"x", "y"} <= set(nodes.columns):
        return np.column_stack([nodes["x"].to_numpy(np.float64), nodes["y"].to_numpy(np.float64)])
    geom = nodes.geometry.to_numpy()
    if len(geom) and not (shapely.get_type_id(geom) == 0).all():
        msg = "the nodes GeoDataFrame needs x/y columns or point geometries"
        raise NetworkError(msg)
    return shapely.get_coordinates(geom).reshape(-1, 2)


def _edge_ends(edges: Any, end: str) -> np.ndarray:
    """Return the ``u`` or ``v`` node ids of an edges frame: a column, else an index level."""
    if end in edges.columns:
        return edges[end].to_numpy()
    if end in (edges.index.names or []):
        return edges.index.get_level_values(end).to_numpy()
    msg = f"the edges GeoDataFrame has no {end!r} column or index level"
    raise NetworkError(msg)


def _edge_geometry(edges: Any, xy: np.ndarray, pair: np.ndarray) -> np.ndarray | None:
    """Edge shapes oriented along ``pair``; ``None`` when every one is the straight segment."""
    geom = np.asarray(edges.geometry.to_numpy(), dtype=object)
    straight = shapely.linestrings(np.stack([xy[pair[:, 0]], xy[pair[:, 1]]], axis=1))
    absent = shapely.is_missing(geom) | shapely.is_empty(geom)
    geom = np.where(absent, straight, geom)
    if len(geom) and not (shapely.get_type_id(geom) == 1).all():
        msg = "edge geometries must be LineStrings"
        raise NetworkError(msg)
    if not len(geom) or bool(shapely.equals_exact(geom, straight, tolerance=0.0).all()):
        return None
    first = shapely.get_coordinates(shapely.get_point(geom, 0))
    flip = ~np.all(first == xy[pair[:, 0]], axis=1)
    if flip.any():
        geom[flip] = [
            _orient(g, xy[a], xy[b]) for g, (a, b) in zip(geom[flip], pair[flip], strict=True)
        ]
    return geom
