"""Splitting edges where endpoints were projected onto them, and the connectors to the points.

:func:`~oopgis.sources.endpoints.snap_point` with ``onto="edge"`` finds where a point meets
the network; :func:`split_at_snaps` makes that spot a node on a copy of the network (the
query's own network: the source network is never changed) and adds the straight connector
from the point to it.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pandas as pd
import shapely

from ..errors import InvalidParameterError
from ..network import Network
from .endpoints import _SPLIT_TOLERANCE, CONNECTOR_MODES, Snap, _cumulative, _edge_polyline

__all__ = ["split_at_snaps"]


def split_at_snaps(
    network: Network, snaps: Any, *, connector: str = "count"
) -> tuple[Network, tuple[Snap, ...]]:
    """Split the edges that pending edge snaps lie on, on a copy of ``network``; add connectors.

    For each pending snap (:attr:`Snap.pending`, from :func:`snap_point` with
    ``onto="edge"``) the projection becomes a node: an end node of the edge when it lies
    within a micrometre of it, else a new node splitting the edge. The edge is replaced by
    its parts (the first keeps its index, the others are appended): each keeps the edge's
    source attributes (:attr:`~oopgis.network.Network.edge_data`), one-way direction and its
    piece of the geometry, and its weight is the edge's pro rata along the geometry (travel
    times too). Two snaps on one edge split it in three; snaps at the same spot share a node.
    With ``connector="count"`` each given point off the network becomes a node joined to its
    projection by a *connector*: a straight two-way edge whose weight is its length at the
    snapped edge's weight per metre (metres on length networks; on travel-time networks the
    seconds at that street's speed), flagged in :attr:`~oopgis.network.Network.connector`
    (no obstacle acts on it, no point snaps onto it) and without source attributes. The
    endpoint is then that node: the walk, its length and its cost include the connector.
    With ``connector="ignore"`` the endpoint is the projection and the connector is only
    reported (:attr:`Snap.distance`), as QGIS's native shortest path reports its cost.

    New nodes follow the existing ones, projections first, in the order of ``snaps``; their
    source ids (:attr:`~oopgis.network.Network.node_ids`) are negative integers below the
    smallest existing one (text ``"endpoint-<i>"`` for text ids). The split is a pure function
    of the network and the snaps: the same inputs give the same network, node for node.

    Parameters
    ----------
    network : Network
        The network the snaps were made on.
    snaps : sequence of Snap
        Snaps on ``network``; node snaps and resolved ones pass through unchanged.
    connector : {"count", "ignore"}
        Walk the connectors (default), or start and end at the projections
        (:data:`CONNECTOR_MODES`).

    Returns
    -------
    network : Network
        ``network`` itself when no snap is pending, else the split copy (no
        :attr:`~oopgis.network.Network.grid`; an ``"octile"`` heuristic becomes
        ``"euclidean"``, which the connectors keep admissible).
    snaps : tuple of Snap
        The snaps, each pending one resolved: ``node`` is its endpoint node on the split
        network and ``counted`` says whether the connector is walked.

    Raises
    ------
    oopgis.errors.InvalidParameterError
        An unknown ``connector``, or a snap on an edge ``network`` does not have.
    """
    if connector not in CONNECTOR_MODES:
        modes = ", ".join(CONNECTOR_MODES)
        msg = f"connector (--connector) must be one of {modes}, got {connector!r}"
        raise InvalidParameterError(msg)
    snaps = tuple(snaps)
    pending = [s for s in snaps if isinstance(s, Snap) and s.pending]
    if not pending:
        return network, snaps
    for s in pending:
        if not 0 <= s.edge < network.n_edges:
            msg = f"snap on edge {s.edge}, not an edge of network {network.name!r}"
            raise InvalidParameterError(msg)
    plan = _SplitPlan(network, count=connector == "count")
    resolved = {id(s): plan.add(s) for s in pending}
    out = tuple(resolved.get(id(s), s) for s in snaps)
    return plan.network(), out


class _SplitPlan:
    """The nodes, parts and connectors that :func:`split_at_snaps` adds, then the network."""

    def __init__(self, network: Network, *, count: bool) -> None:
        self.base = network
        self.count = count
        self.xy: list[tuple[float, float]] = []  # new nodes, in order
        self.cuts: dict[int, list[tuple[float, int]]] = {}  # edge -> (along, node), in order
        self.entries: dict[tuple[int, float], int] = {}
        self.points: dict[tuple[int, float, float], int] = {}  # (entry, x, y) -> point node
        self.connectors: list[tuple[int, int, float]] = []  # point node, entry node, weight

    def _node(self, x: float, y: float) -> int:
        self.xy.append((float(x), float(y)))
        return self.base.n_nodes + len(self.xy) - 1

    def add(self, snap: Snap) -> Snap:
        """Plan one pending snap; return it resolved."""
        net, e = self.base, int(snap.edge)
        cum = _cumulative(_edge_polyline(net, e))
        total, along = float(cum[-1]), float(snap.along)
        u, v = (int(n) for n in net.edges[e])
        if along <= _SPLIT_TOLERANCE:
            entry, along = u, 0.0
        elif along >= total - _SPLIT_TOLERANCE:
            entry, along = v, total
        else:
            entry = self.entries.get((e, along), -1)
            if entry < 0:
                entry = self._node(*snap.node_xy)
                self.entries[(e, along)] = entry
                self.cuts.setdefault(e, []).append((along, entry))
        exy = self._xy(entry)
        dist = float(math.hypot(snap.point[0] - exy[0], snap.point[1] - exy[1]))
        node = entry
        if self.count and dist > _SPLIT_TOLERANCE:
            key = (entry, float(snap.point[0]), float(snap.point[1]))
            node = self.points.get(key, -1)
            if node < 0:
                node = self._node(*snap.point)
                self.points[key] = node
                self.connectors.append((node, entry, dist * _per_metre(net, e, total)))
        return dataclasses.replace(snap, node=node, distance=dist, node_xy=exy, along=along,
                                   counted=self.count)  # fmt: skip

    def _xy(self, node: int) -> tuple[float, float]:
        if node < self.base.n_nodes:
            x, y = self.base.xy[node]
            return float(x), float(y)
        return self.xy[node - self.base.n_nodes]

    def network(self) -> Network:
        """Return the split copy of the network."""
        net = self.base
        n_edges = net.n_edges
        xy = np.concatenate([net.xy, np.array(self.xy, dtype=np.float64).reshape(-1, 2)])
        edges = net.edges.copy()
        length = net.length.copy()
        geometry = None if net.geometry is None else net.geometry.copy()
        extra_pairs: list[tuple[int, int]] = []
        extra_length: list[float] = []
        extra_geom: list[Any] = []
        source: list[int] = []  # the edge each appended part comes from
        for e in sorted(self.cuts):
            pairs, weights, pieces = self._parts(e, xy)
            edges[e], length[e] = pairs[0], weights[0]
            if geometry is not None:
                geometry[e] = pieces[0]
            extra_pairs += pairs[1:]
            extra_length += weights[1:]
            extra_geom += pieces[1:]
            source += [e] * (len(pairs) - 1)
        for q, entry, w in self.connectors:
            extra_pairs.append((q, entry))
            extra_length.append(w)
            extra_geom.append(shapely.LineString([xy[q], xy[entry]]))
        n_conn = len(self.connectors)
        src = np.asarray(source, dtype=np.int64)
        new_geometry = None
        if geometry is not None:
            new_geometry = np.empty(len(edges) + len(extra_pairs), dtype=object)
            new_geometry[:n_edges] = geometry
            new_geometry[n_edges:] = extra_geom
        flags = np.zeros(n_edges, bool) if net.connector is None else net.connector
        oneway = None
        if net.oneway is not None:
            oneway = np.concatenate([net.oneway, net.oneway[src], np.zeros(n_conn, bool)])
        return Network.from_arrays(
            xy,
            np.concatenate([edges, np.asarray(extra_pairs, dtype=np.int64).reshape(-1, 2)]),
            length=np.concatenate([length, np.asarray(extra_length, dtype=np.float64)]),
            crs=net.crs,
            geometry=new_geometry,
            node_ids=_new_ids(net.node_ids, len(self.xy)),
            heuristic="euclidean" if net.heuristic == "octile" else net.heuristic,
            spacing=net.spacing,
            name=net.name,
            attribution=net.attribution,
            edge_data=None if net.edge_data is None else _edge_rows(
                net.edge_data, np.concatenate([np.arange(n_edges), src]), n_conn),
            oneway=oneway,
            weight=net.weight,
            unit=net.unit,
            connector=np.concatenate([flags, flags[src], np.ones(n_conn, bool)]),
            simplified=net.simplified,
            provenance=net.provenance,
        )  # fmt: skip

    def _parts(self, e: int, xy: np.ndarray) -> tuple[list, list, list]:
        """Return edge ``e``'s parts: node pairs, weights pro rata, geometry pieces."""
        net = self.base
        coords = _edge_polyline(net, e)
        cum = _cumulative(coords)
        total = float(cum[-1])
        cuts = sorted(self.cuts[e])
        pos = [0.0, *(a for a, _ in cuts), total]
        nodes = [int(net.edges[e, 0]), *(n for _, n in cuts), int(net.edges[e, 1])]
        pairs, weights, pieces = [], [], []
        for j in range(len(nodes) - 1):
            a, b = pos[j], pos[j + 1]
            inner = coords[(cum > a) & (cum < b)]
            pairs.append((nodes[j], nodes[j + 1]))
            weights.append(float(net.length[e]) * (b - a) / total)
            pieces.append(shapely.LineString(np.vstack([xy[nodes[j]], inner, xy[nodes[j + 1]]])))
        return pairs, weights, pieces


def _per_metre(network: Network, edge: int, total: float) -> float:
    """Weight per metre of ``edge`` (its weight over its geometry's length): the connector's.

    1 on length networks; seconds per metre on travel-time ones. A zero-length edge takes
    the network's median.
    """
    if total > 0:
        return float(network.length[edge]) / total
    geom = shapely.length(network.edge_geometries())
    ok = geom > 0
    return float(np.median(network.length[ok] / geom[ok])) if ok.any() else 1.0


def _new_ids(ids: np.ndarray | None, k: int) -> np.ndarray | None:
    """Return the source ids with ``k`` new ones appended, none of them taken."""
    if ids is None or k == 0:
        return ids
    ids = np.asarray(ids)
    if ids.dtype.kind in "iu" and (ids.dtype.kind == "i" or ids.max() < 2**63):
        start = min(int(ids.min()) if len(ids) else 0, 0) - 1
        return np.concatenate([ids.astype(np.int64), np.arange(start, start - k, -1)])
    taken = set(ids.tolist())
    new: list[str] = []
    i = 0
    while len(new) < k:
        name = f"endpoint-{i}"
        if name not in taken:
            new.append(name)
        i += 1
    return np.concatenate([ids.astype(object), np.array(new, dtype=object)])


def _edge_rows(data: pd.DataFrame, rows: np.ndarray, blank: int) -> pd.DataFrame:
    """Return the rows ``rows`` of ``data`` then ``blank`` rows of missing values.

    Integer and boolean columns become object columns when blank rows are added (missing
    values): the GeoPackage writer stores them as integers and booleans with NULLs.
    """
    out = data.iloc[rows].reset_index(drop=True)
    if not blank:
        return out
    if not out.shape[1]:  # no attribute at all
        return pd.DataFrame(index=pd.RangeIndex(len(out) + blank))
    cols = []
    for j in range(out.shape[1]):
        col = out.iloc[:, j]
        if col.dtype.kind in "biu":
            col = col.astype(object)
        cols.append(pd.concat([col, pd.Series([None] * blank, dtype=col.dtype)],
                              ignore_index=True))  # fmt: skip
    frame = pd.concat(cols, axis=1)
    frame.columns = out.columns
    return frame
