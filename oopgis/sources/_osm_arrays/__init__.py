"""OSM extracts read with pyosmium into Network arrays, by osmnx's rules but without a graph.

:func:`read_osm_arrays` gives the network ``network_from_osm_file(engine="osmnx")`` gives —
``osmnx.graph_from_xml`` (its way filter, one-way and simplification rules), ``project_graph``
and :meth:`Network.from_osmnx <oopgis.network.Network.from_osmnx>` — node for node, edge for
edge and bit for bit: the same node ids in the same order, the same edges, geometries and
lengths, the same one-way flags and source attributes. The orders follow from the networkx
containers osmnx fills (insertion-ordered dicts, Python sets of node ids), which are
reproduced here on arrays. Where an input shows a pattern these rules do not cover (a node
osmnx's path builder would walk into a dead end, coordinates finer than libosmium keeps, a
reference to a missing node...), :class:`Unsupported` is raised and the caller falls back to
osmnx.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pyproj

from ..._optional import require
from ...network import Network
from ...network.graphs import travel_times
from ._convert import (
    _Attributes,
    _columns,
    _Coords,
    _edges,
    _network,
    _projected_order,
    _rows,
    _shapes,
    _utm,
)
from ._extract import _read
from ._graph import _edges_order, _graph
from ._rules import Unreadable, Unsupported, _settings

__all__ = ["Unreadable", "Unsupported", "read_osm_arrays"]


def read_osm_arrays(
    path: str | Path,
    *,
    network_type: str | None = None,
    simplify: bool = True,
    retain_all: bool = False,
    directed: bool = False,
    weight: str = "length",
    name: str | None = None,
    attribution: str = "",
) -> Network | None:
    """Build the network of an OSM file as the osmnx engine builds it, with pyosmium.

    Parameters
    ----------
    path : str or pathlib.Path
        An ``.osm``, ``.osm.bz2`` or ``.osm.pbf`` file.
    network_type : str, optional
        osmnx's way filter of this type (``None``: every way).
    simplify, retain_all : bool
        osmnx's simplification and component truncation.
    directed : bool
        Build the directed conversion (one-way edges); osmnx's walking networks then take
        every way both ways (``bidirectional``).
    weight : {"length", "travel_time"}
        Edge weight: metres, or seconds at osmnx's speeds (``add_edge_speeds``).
    name, attribution : str
        Network name (default the file name) and data attribution.

    Returns
    -------
    Network or None
        ``None`` when the graph has no edges (the caller reports the empty file).

    Raises
    ------
    Unsupported
        The input holds a pattern this reader does not reproduce exactly.
    Unreadable
        libosmium cannot read the file, or it holds neither nodes nor ways.
    oopgis.errors.NetworkError
        Travel times for edges osmnx gives no speed.
    """
    path = Path(path)
    s = _settings(network_type)
    ext = _read(path, frozenset(s.tags) | {"oneway", "junction"})
    if not len(ext.node_id) and not len(ext.way_id):
        msg = "the file holds no OSM nodes or ways"
        raise Unreadable(msg)
    both = directed and network_type in s.bidirectional
    g, arcs, one = _graph(ext, s, both=both, retain_all=retain_all, simplify=simplify)
    if not len(g.u):
        return None
    ids = ext.node_id
    nodes = _projected_order(g, ids)
    crs = _utm(ext.lon[nodes], ext.lat[nodes], s.crs)
    tr = pyproj.Transformer.from_crs(pyproj.CRS.from_user_input(s.crs), crs, always_xy=True)
    # every node, the removed interstitial ones too (edge geometry vertices)
    xy = np.column_stack(tr.transform(ext.lon, ext.lat))
    pos = np.full(len(ids), -1, dtype=np.int64)
    pos[nodes] = np.arange(len(nodes))
    attrs = _Attributes(ext, arcs, one, s, g)
    cols = _columns(_edges_order(g), attrs)
    e3 = np.lexsort((g.key, g.nbr, pos[g.u]))
    sh = _shapes(g, e3, ids, xy)
    coords = _Coords(g, xy)
    built, rev = _edges(sh, coords, nodes, ids, directed)
    speeds = _speeds(attrs, e3) if weight == "travel_time" else None

    def rows_of(which: np.ndarray) -> list[dict[str, Any]]:
        rows = _rows(attrs, which, cols)
        if speeds is not None:  # osmnx add_edge_speeds puts speed_kph last
            for d, kph in zip(rows, speeds[which].tolist(), strict=True):
                d["speed_kph"] = kph
        return rows

    net = _network(built, rev, coords, directed, rows_of, crs=crs, name=name or path.name,
                   attribution=attribution, simplified=simplify)  # fmt: skip
    return net if speeds is None else travel_times(net)


def _speeds(attrs: _Attributes, order: np.ndarray) -> np.ndarray:
    """Run osmnx ``add_edge_speeds`` (default options) over the arcs of ``G.edges`` (``order``).

    Its public function runs on a stand-in graph: one arc per arc of ``order``, in that order,
    with only the tags it reads (``highway``, ``maxspeed``), so its imputation by highway type
    sees exactly the rows it would see in ``G``. Returns the speed in km/h of every arc (by arc
    index).
    """
    import networkx as nx

    ox = require("osmnx", extra="osm", feature="travel times (--weight travel_time)")
    stand_in = nx.MultiDiGraph(crs="EPSG:4326")
    stand_in.add_nodes_from([(0, {"x": 0.0, "y": 0.0}), (1, {"x": 0.0, "y": 0.0})])
    highway = False
    for key, e in enumerate(order.tolist()):
        d = attrs.of(e)
        tags = {k: d[k] for k in ("highway", "maxspeed") if k in d}
        highway = highway or "highway" in tags
        stand_in.add_edge(0, 1, key=key, **tags)
    if not highway:
        msg = "no highway tags for travel times"
        raise Unsupported(msg)
    try:
        ox.add_edge_speeds(stand_in)
    except ValueError:  # osmnx: no maxspeed at all, and no hwy_speeds or fallback
        msg = "no maxspeed tags for travel times"
        raise Unsupported(msg) from None
    kph = [d["speed_kph"] for _, _, d in stand_in.edges(data=True)]  # in key order
    out = np.full(len(attrs.g.u), np.nan)
    out[order] = np.asarray(kph, dtype=np.float64)
    return out
