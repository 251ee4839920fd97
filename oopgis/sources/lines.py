"""Networks from any OGR line layer (GeoPackage, shapefile, GeoJSON): what QGIS passes."""

from __future__ import annotations

import dataclasses
import warnings
import weakref
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pyproj
import shapely
import shapely.ops

from .._crs import as_crs, metric_target, utm_crs_for
from .._validate import fold_legacy
from ..datasets import check_plain_file
from ..errors import CRSError, InputFileError, InvalidParameterError, OopgisWarning
from ..network import Network, oneway_flags
from ._noding import _clusters, _end_points, _node
from .options import LinesOptions, ReadOptions

if TYPE_CHECKING:
    import networkx as nx


__all__ = [
    "COST_MODES",
    "ONEWAY_MODES",
    "ONEWAY_TRUE",
    "NodingReport",
    "OnewayWarning",
    "network_from_lines",
    "noding_report",
]


#: Values of a one-way field read as "one-way" (OSM and common GIS conventions).
ONEWAY_TRUE = frozenset({"1", "yes", "true", "t", "y", "-1", "reverse", "ft", "tf", "oneway"})

#: What to do with one-way features of an undirected read (``directed=False``).
ONEWAY_MODES = ("warn", "ignore", "error")

COST_MODES = ("weight", "factor")

#: Values of an OSM ``bridge``/``tunnel`` tag that mean "not a bridge/tunnel".
_NOT_STRUCTURE = frozenset({"", "no", "0", "false", "f", "n", "nan", "none"})


class OnewayWarning(OopgisWarning):
    """One-way features were read as two-way (an undirected read; ``directed=True`` keeps them)."""


@dataclass(frozen=True)
class NodingReport:
    """What :func:`network_from_lines` did to the layer's topology.

    Attributes
    ----------
    noded : bool
        Whether the layer was noded (``node=True``) or taken as it is.
    levels : str
        What kept crossing lines apart: ``"none"`` (every crossing is a junction),
        ``"osm"`` (OSM ``bridge``/``tunnel``/``layer`` tags, from fields of those names or
        GDAL's ``other_tags``) or ``"field:NAME"`` (the ``level_field``).
    features : int
        Single-part lines of positive length read.
    pieces : int
        Lines after noding (``features`` when not noded).
    nodes_before : int
        Nodes the features' end points alone give (after snapping within ``tolerance``).
    nodes_added : int
        New nodes noding made inside the features, where they cross or touch (a line ending
        on another joins it at its own end point's node: no new node).
    crossings_kept_apart : int
        Distinct points where features of different levels cross or touch but are not joined.
    """

    noded: bool
    levels: str
    features: int
    pieces: int
    nodes_before: int
    nodes_added: int
    crossings_kept_apart: int

    def as_dict(self) -> dict[str, Any]:
        """Return the report as a JSON-ready dict."""
        return asdict(self)

    def summary(self) -> str:
        """Return the report in one line (what the CLI prints)."""
        if not self.noded:
            return f"noding off: {self.features} lines joined only at their end points"
        why = {"none": "", "osm": " (OSM bridge/tunnel/layer)"}.get(
            self.levels, f" ({self.levels.removeprefix('field:')!r} levels)"
        )
        return (
            f"noding: {self.features} lines -> {self.pieces} pieces, {self.nodes_added} nodes "
            f"added, {self.crossings_kept_apart} crossings kept apart{why}"
        )


#: The noding reports of the networks built here (networks are immutable: keyed by identity).
_REPORTS: weakref.WeakKeyDictionary[Network, NodingReport] = weakref.WeakKeyDictionary()


def noding_report(network: Network) -> NodingReport | None:
    """Return the :class:`NodingReport` of a network built by :func:`network_from_lines`.

    Parameters
    ----------
    network : Network
        Any network.

    Returns
    -------
    NodingReport or None
        ``None`` for networks not built from a line layer.
    """
    return _REPORTS.get(network)


def network_from_lines(
    path: str | Path | Any,
    *,
    options: LinesOptions | None = None,
    read: ReadOptions | None = None,
    directed: bool = False,
    largest_component: bool = False,
    note: Callable[[str], None] | None = None,
    **legacy: Any,
) -> Network:
    """Build a network from a line layer: lines noded where they meet, end points snapped.

    Multi-part features are split into their parts. With ``node=True`` (default) the lines
    are split where they cross or touch — except where the data says they do not meet:

    - OSM tags (fields ``bridge``, ``tunnel``, ``layer``, or inside GDAL's ``other_tags``,
      as the OSM driver reads a ``.osm.pbf``): features at different ``layer`` values, and a
      bridge or tunnel and a street at grade, are joined only at their shared vertices (the
      OSM nodes they share), not where they merely cross;
    - a ``level_field``: features of different levels are joined only at shared end points.

    An end point within ``tolerance`` of another line of its level is joined to it too (a
    T-junction drawn short). Then end points closer than ``tolerance`` (metres, in the
    metric CRS) are merged into one node at their mean position (single linkage: chains of
    close end points merge transitively), and the lines' end vertices are moved onto it.
    Closed rings left whole (both ends in one node) are dropped; distinct lines between the
    same two nodes are all kept (each but the lightest split at its midpoint by a new node).
    Every piece keeps its feature's fields (:attr:`Network.edge_data`); what noding did is in
    :func:`noding_report`.

    Parameters
    ----------
    path : str, pathlib.Path or geopandas.GeoDataFrame
        Any OGR vector file (an ``.osm.pbf`` with ``layer="lines"``), or a GeoDataFrame
        (e.g. a QGIS layer already read).
    options : LinesOptions, optional
        What to read and how (:class:`~oopgis.sources.options.LinesOptions`; default its
        defaults):

        - ``layer``: layer name or index; default the first.
        - ``where``: OGR SQL filter of the features read (e.g. ``"highway IS NOT NULL"``);
          files only.
        - ``tolerance``: end point snapping distance in metres (>= 0).
        - ``node``: node the layer (default). ``False`` trusts its topology as it is: lines
          are joined only where their end points meet.
        - ``level_field``: field of the features' levels (any values, compared for equality;
          missing values are a level of their own). Replaces the OSM tags.
        - ``oneway_field``: field marking one-way features. With ``directed=True``: ``yes``,
          ``true``, ``1``, ``t``, ``y`` mean one-way along the digitised direction, ``-1`` and
          ``reverse`` against it, anything else two-way (other values of
          :data:`ONEWAY_TRUE`, such as ``ft``/``tf``, are read two-way with an
          :class:`OnewayWarning`). Undirected (default), one-way features are read as
          two-way: ``oneway="warn"`` (default) says how many with an :class:`OnewayWarning`,
          ``"ignore"`` keeps quiet, ``"error"`` refuses the layer.
        - ``cost_field``: numeric field giving each feature's cost. ``cost_mode="weight"``:
          the cost replaces the length ``ℓ(e)`` (in metre-equivalents: traversal costs and
          disambiguation costs then share its unit), shared among a feature's pieces in
          proportion to their lengths; ``"factor"``: ``ℓ(e) = geometric length × cost``.
          Costs must be finite and > 0. When some ``ℓ(e)`` falls below the edge's
          straight-line length, the A* heuristic is switched off
          (``Network.heuristic = "none"``) so paths stay optimal.
        - ``speed_field``: numeric field of the features' speeds in km/h (finite, > 0): the
          edges are weighted by travel time in seconds (``Network.weight = "travel_time"``,
          ``unit = "s"``; the A* heuristic is off, as metres bound no seconds). Excludes
          ``cost_field``.
    read : ReadOptions, optional
        The layer's CRS when the file declares none (``crs``), the network's metric CRS
        (``to_crs``; default the layer's own when projected, else its local UTM zone), its
        name (default the file name) and data attribution
        (:class:`~oopgis.sources.options.ReadOptions`).
    directed : bool
        Build a directed network whose one-way edges follow ``oneway_field`` (a disk still
        blocks both directions of a street); default undirected. Its edges' attributes gain a
        boolean ``oneway`` (one-way along the stored edge, whose geometry a ``-1`` feature
        reverses), replacing a field of that name.
    speed_field : str, optional
        Numeric field of the features' speeds in km/h (finite, > 0): the edges are weighted
        by travel time in seconds (``Network.weight = "travel_time"``, ``unit = "s"``; the
        A* heuristic is off, as metres bound no seconds). Excludes ``cost_field``.
    largest_component : bool
        Keep only the largest (weakly) connected component.
    name, attribution : str, optional
        Network name (default the file name) and data attribution for output files.
    note : callable, optional
        Called with :meth:`NodingReport.summary`, one line, once the network is built.
    **legacy
        Deprecated: the fields of ``options`` and ``read`` as keywords (a
        :class:`DeprecationWarning`).

    Returns
    -------
    Network

    Raises
    ------
    oopgis.errors.InputFileError
        Missing or unreadable file, no line features, missing fields, bad costs.
    oopgis.errors.CRSError
        No CRS, or a geographic target CRS.
    oopgis.errors.InvalidParameterError
        A negative ``tolerance``, an unknown ``oneway`` or ``cost_mode``, ``where`` with a
        GeoDataFrame.
    """
    import geopandas as gpd
    import networkx as nx

    options, read = fold_legacy(
        "network_from_lines", legacy, ("options", LinesOptions, options),
        ("read", ReadOptions, read),
    )  # fmt: skip
    o = options
    where, level_field, node, name = o.where, o.level_field, o.node, read.name
    oneway_field, cost_field, speed_field = o.oneway_field, o.cost_field, o.speed_field
    tolerance = _check_options(o.tolerance, o.oneway, o.cost_mode)
    if isinstance(path, gpd.GeoDataFrame):
        if where is not None:
            msg = "where= filters a file as it is read; filter a GeoDataFrame before passing it"
            raise InvalidParameterError(msg)
        df, shown = path, name or "line layer"
    else:
        df, shown = _read(Path(path), o.layer, where), str(path)
    for field in (oneway_field, cost_field, level_field, speed_field):
        if field is not None and field not in df.columns:
            msg = f"line layer {shown!r} has no field {field!r} (fields: {list(df.columns)})"
            raise InputFileError(msg)
    if speed_field is not None and cost_field is not None:
        msg = "give speed_field (travel times) or cost_field, not both"
        raise InvalidParameterError(msg)
    df, geoms, target = _metric_lines(df, shown, read.crs, read.to_crs)
    direction = None
    if oneway_field is not None:
        if directed:
            direction = _directions(df, shown, oneway_field)
        else:
            _check_oneway(df, shown, oneway_field, o.oneway)
    cost, cost_mode = _feature_costs(df, shown, cost_field, o.cost_mode, speed_field)
    level, joints, levels = _levels(df, level_field)
    if node:
        pieces, feature, kept_apart = _node(geoms, level, joints, tolerance)
    else:
        pieces, feature, kept_apart = geoms, np.arange(len(geoms)), 0
    if cost is not None:
        cost = cost[feature]
        if cost_mode == "weight":  # a feature's cost shared in proportion to length
            cost = cost * shapely.length(pieces) / shapely.length(geoms)[feature]
    G = _graph(pieces, tolerance, cost, cost_mode,
               None if direction is None else direction[feature])  # fmt: skip
    if G.number_of_edges() == 0:
        msg = f"line layer {shown!r} gives no edge (every line closes on itself)"
        raise InputFileError(msg)
    G.remove_nodes_from([n for n in list(G.nodes) if G.degree(n) == 0])
    if largest_component:
        G = G.subgraph(max(nx.connected_components(G), key=len)).copy()
    net = Network.from_networkx(
        G,
        length="length",
        crs=target,
        name=name or Path(shown).name,
        attribution=read.attribution,
        heuristic="euclidean" if speed_field is None and _straight_ok(G) else "none",
        weight="length" if speed_field is None else "travel_time",
    )
    before = int(_clusters(_end_points(geoms), tolerance).max()) + 1
    after = int(_clusters(_end_points(pieces), tolerance).max()) + 1 if node else before
    report = NodingReport(
        noded=bool(node),
        levels=levels,
        features=len(geoms),
        pieces=len(pieces),
        nodes_before=before,
        nodes_added=after - before,
        crossings_kept_apart=kept_apart,
    )
    net = dataclasses.replace(net, edge_data=_attributes(df, net, G, feature))
    if directed:
        net = _directed(net, G)
    _REPORTS[net] = report
    if note is not None:
        note(report.summary())
    return net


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
    df = df.explode(index_parts=False)  # parts keep their feature's index label
    src = as_crs(df.crs) if df.crs is not None else as_crs(crs)
    if src is None:
        msg = f"line layer {shown!r} declares no CRS; give its CRS (ReadOptions(crs=...))"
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
            f"line layer {shown!r} has {k} one-way features ({oneway_field!r}) in an "
            "undirected read: give --directed to keep them, or drop the one-way field"
        )
        raise InputFileError(msg)
    if k and oneway == "warn":
        warnings.warn(
            f"{k} one-way features of {shown!r} read as two-way (give --directed to keep them)",
            OnewayWarning,
            stacklevel=3,  # the caller of network_from_lines
        )


def _feature_costs(
    df: Any, shown: str, cost_field: str | None, cost_mode: str, speed_field: str | None
) -> tuple[np.ndarray | None, str]:
    """Return the features' costs and their mode: a cost field, or seconds per metre."""
    if speed_field is not None:  # seconds per metre: length x 3.6 / (km/h)
        return 3.6 / _edge_costs(df, shown, speed_field), "factor"
    return (None if cost_field is None else _edge_costs(df, shown, cost_field)), cost_mode


def _directions(df: Any, shown: str, oneway_field: str) -> np.ndarray:
    """Per feature: 1 one-way along the line, -1 against it, 0 two-way (warns on unknowns)."""
    values = df[oneway_field].to_numpy()
    code = oneway_flags(values)
    text = df[oneway_field].astype(str).str.strip().str.lower().isin(ONEWAY_TRUE).to_numpy()
    unknown = int((text & (code == 0)).sum())
    if unknown:
        warnings.warn(
            f"{unknown} features of {shown!r} have a one-way value ({oneway_field!r}) of no "
            "known direction (yes/true/1/t/y along the line, -1/reverse against it); read as "
            "two-way",
            OnewayWarning,
            stacklevel=3,  # the caller of network_from_lines
        )
    return code


def _directed(net: Network, G: nx.Graph) -> Network:
    """Return ``net`` directed: each edge's ``tail`` (``None``: two-way) from the graph."""
    ids = net.node_ids if net.node_ids is not None else np.arange(net.n_nodes)
    edges = net.edges.copy()
    geometry = None if net.geometry is None else net.geometry.copy()
    oneway = np.zeros(net.n_edges, dtype=bool)
    for e, (a, b) in enumerate(net.edges):
        tail = G.edges[ids[a].item(), ids[b].item()].get("tail")
        if tail is None:
            continue
        oneway[e] = True
        if tail != ids[a].item():  # one-way b -> a: store it along its direction
            edges[e] = (b, a)
            if geometry is not None:
                geometry[e] = geometry[e].reverse()
    edge_data = None if net.edge_data is None else net.edge_data.assign(oneway=oneway)
    return dataclasses.replace(
        net, edges=edges, geometry=geometry, oneway=oneway, edge_data=edge_data
    )


def _edge_costs(df: Any, shown: str, cost_field: str) -> np.ndarray:
    """Return the cost field as floats, checked finite and > 0."""
    cost = np.asarray(df[cost_field], dtype=np.float64) if _numeric(df[cost_field]) else None
    if cost is None or not (np.isfinite(cost).all() and cost.min() > 0):
        msg = f"cost field {cost_field!r} of {shown!r} must hold finite numbers > 0"
        raise InputFileError(msg)
    return cost


def _levels(df: Any, level_field: str | None) -> tuple[np.ndarray, str, str]:
    """Return each feature's level code, where features of different levels may join, and why.

    The second value is ``"ends"`` (shared end points only, a ``level_field``),
    ``"vertices"`` (shared vertices, OSM tags) or ``"none"`` (one level: no exception).
    """
    import pandas as pd

    if level_field is not None:
        codes, _ = pd.factorize(df[level_field], use_na_sentinel=False)
        return np.asarray(codes, dtype=np.int64), "ends", f"field:{level_field}"
    keys = _osm_levels(df)
    if keys is None:
        return np.zeros(len(df), dtype=np.int64), "none", "none"
    codes, _ = pd.factorize(keys)
    return np.asarray(codes, dtype=np.int64), "vertices", "osm"


def _osm_levels(df: Any) -> np.ndarray | None:
    """Return each feature's OSM level ``"layer|structure"``, or None without OSM tags.

    The tags are fields named ``bridge``, ``tunnel`` and ``layer`` where the layer has them
    (osmnx edges), else the ``other_tags`` string of GDAL's OSM driver. A missing or
    non-numeric ``layer`` is 0; ``structure`` is ``bridge``, ``tunnel`` or empty (at grade).
    """
    import pandas as pd

    names = ("bridge", "tunnel", "layer")
    if not any(k in df.columns for k in (*names, "other_tags")):
        return None
    other = df["other_tags"].astype("string") if "other_tags" in df.columns else None
    tags = {}
    for key in names:
        value = pd.Series(pd.NA, index=df.index, dtype="string")
        if other is not None:
            value = other.str.extract(rf'"{key}"=>"((?:[^"\\]|\\.)*)"', expand=False)
        if key in df.columns:
            value = df[key].astype("string").where(df[key].notna(), value)
        tags[key] = value.fillna("").str.strip().str.lower()
    layer = pd.to_numeric(tags["layer"], errors="coerce").fillna(0.0).to_numpy()
    bridge = ~tags["bridge"].isin(_NOT_STRUCTURE).to_numpy()
    tunnel = ~tags["tunnel"].isin(_NOT_STRUCTURE).to_numpy()
    structure = np.where(bridge, "bridge", np.where(tunnel, "tunnel", ""))
    return np.array([f"{z:g}|{s}" for z, s in zip(layer, structure, strict=True)], dtype=object)


def _attributes(df: Any, net: Network, G: nx.Graph, feature: np.ndarray) -> Any:
    """Return the layer's fields (a DataFrame) for each edge of ``net``, through its pieces."""
    import pandas as pd

    ids = net.node_ids if net.node_ids is not None else np.arange(net.n_nodes)
    piece = [G.edges[ids[a].item(), ids[b].item()]["piece"] for a, b in net.edges]
    rows = feature[np.asarray(piece, dtype=np.int64)] if piece else np.zeros(0, np.int64)
    fields = pd.DataFrame(df.drop(columns=df.geometry.name))
    return fields.iloc[rows]


def _graph(
    geoms: np.ndarray,
    tolerance: float,
    cost: np.ndarray | None,
    cost_mode: str,
    direction: np.ndarray | None = None,
) -> nx.Graph:
    """Snap the lines' endpoints into nodes and join them by the lines (rings dropped).

    Each edge's ``piece`` is the index of its line in ``geoms``; with ``direction`` (per line:
    1 one-way along it, -1 against it, 0 two-way), a one-way edge's ``tail`` is the node it
    leaves.
    """
    import networkx as nx

    # snap endpoints: single-linkage clusters within the tolerance
    ends = _end_points(geoms)
    label = _clusters(ends, tolerance)
    n_nodes = int(label.max()) + 1
    node_xy = np.zeros((n_nodes, 2))
    np.add.at(node_xy, label, ends)
    node_xy /= np.bincount(label, minlength=n_nodes)[:, None]
    m = len(geoms)
    u, v = label[:m], label[m:]

    G = nx.Graph()
    G.add_nodes_from((i, {"x": float(x), "y": float(y)}) for i, (x, y) in enumerate(node_xy))
    best: dict[tuple[int, int], list[tuple[float, shapely.LineString, int, int]]] = {}
    for i in range(m):
        a, b = int(u[i]), int(v[i])
        if a == b:
            continue
        coords = shapely.get_coordinates(geoms[i]).copy()
        coords[0], coords[-1] = node_xy[a], node_xy[b]
        d = 0 if direction is None else int(direction[i])
        if a > b:
            a, b, coords, d = b, a, coords[::-1], -d
        line = shapely.LineString(coords)
        w = line.length
        if cost is not None:
            w = cost[i] if cost_mode == "weight" else line.length * cost[i]
        best.setdefault((a, b), []).append((float(w), line, i, d))
    _add_edges(G, best, n_nodes)
    return G


def _add_edges(
    G: nx.Graph,
    best: dict[tuple[int, int], list[tuple[float, shapely.LineString, int, int]]],
    new: int,
) -> None:
    """Add the lines between each pair of nodes: the lightest as an edge, the others split.

    Every line but the lightest is split at its midpoint by a new node (numbered from ``new``).
    A one-way line (direction 1: ``a → b``, -1: ``b → a``) gives its edges a ``tail``.
    """
    for (a, b), cands in best.items():
        cands.sort(key=lambda c: c[0])
        for j, (w, line, piece, d) in enumerate(cands):
            if j == 0:
                G.add_edge(a, b, geometry=line, length=w, piece=piece, tail=_tail(d, a, b))
                continue
            mid = line.interpolate(0.5, normalized=True)
            G.add_node(new, x=mid.x, y=mid.y)
            first_half = shapely.ops.substring(line, 0.0, 0.5, normalized=True)
            second_half = shapely.ops.substring(line, 0.5, 1.0, normalized=True)
            G.add_edge(a, new, geometry=first_half, length=w / 2, piece=piece,
                       tail=_tail(d, a, new))  # fmt: skip
            G.add_edge(new, b, geometry=second_half, length=w / 2, piece=piece,
                       tail=_tail(d, new, b))  # fmt: skip
            new += 1


def _tail(direction: int, a: int, b: int) -> int | None:
    """Return the node a one-way edge ``a — b`` leaves (1: ``a``, -1: ``b``; 0: ``None``)."""
    return a if direction > 0 else b if direction < 0 else None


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


def _read(path: Path, layer: str | int | None, where: str | None = None):
    import pyogrio

    if not path.exists():
        msg = f"line layer file {str(path)!r} does not exist"
        raise InputFileError(msg)
    check_plain_file(path, what="line layer file")  # a VRT could make GDAL read any file
    try:
        return pyogrio.read_dataframe(path, layer=layer, where=where)
    except Exception as exc:  # pyogrio raises several DataSource/Layer errors
        text = str(exc).strip().splitlines()
        msg = f"cannot read line layer {str(path)!r}: {text[0] if text else type(exc).__name__}"
        raise InputFileError(msg) from None


def _numeric(series) -> bool:
    import pandas as pd

    return pd.api.types.is_numeric_dtype(series)


def _target_crs(df, src: pyproj.CRS, to_crs: Any) -> pyproj.CRS:
    target = metric_target(src, to_crs)
    if target is not None:
        return target
    xmin, ymin, xmax, ymax = df.to_crs("EPSG:4326").total_bounds
    return utm_crs_for(0.5 * (xmin + xmax), 0.5 * (ymin + ymax))
