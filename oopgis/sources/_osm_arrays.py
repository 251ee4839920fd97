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

import bz2
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyproj
import shapely
import shapely.ops
from scipy import sparse
from scipy.sparse import csgraph

from ..errors import NetworkError
from ..network import Network

__all__ = ["Unreadable", "Unsupported", "read_osm_arrays"]

# osmnx 2.1's defaults (osmnx.settings), used when osmnx is not imported; when it is, its
# current settings are read instead, so both engines follow the same ones
_USEFUL_TAGS_WAY = (
    "access", "area", "bridge", "est_width", "highway", "junction", "landuse", "lanes",
    "maxspeed", "name", "oneway", "ref", "service", "tunnel", "width",
)  # fmt: skip
_DEFAULT_ACCESS = '["access"!~"private"]'
_BIDIRECTIONAL = ("walk",)
_DEFAULT_CRS = "epsg:4326"
# osmnx graph._add_paths
_ONEWAY_VALUES = frozenset({"yes", "true", "1", "-1", "reverse", "T", "F"})
_REVERSED_VALUES = frozenset({"-1", "reverse", "T"})
# coordinates with more than 7 decimals: libosmium rounds them, osmnx's XML reader does not
_FINE_COORDINATE = re.compile(rb"""\b(?:lat|lon)\s*=\s*["'][-+]?\d*\.\d{8}""")
_FILTER = re.compile(r'\["([^"]+)"(?:(!?~)"([^"]*)")?\]')


class Unsupported(Exception):  # noqa: N818 - a signal to fall back, not an error shown as such
    """The input holds a pattern this reader does not reproduce; use osmnx."""


class Unreadable(Exception):  # noqa: N818 - turned into an InputFileError by the caller
    """libosmium (or bz2) cannot read the file, or it holds no OSM data."""


@dataclass(frozen=True)
class _Settings:
    tags: tuple[str, ...]  # way tags kept as attributes, in order
    all_oneway: bool
    bidirectional: tuple[str, ...]
    default_access: str
    crs: str
    filter: str | None


def _network_filter(network_type: str, access: str) -> str:
    """Return osmnx 2.1's way filter of a network type (``_overpass._get_network_filter``)."""
    hwy = (
        "abandoned|bridleway|bus_guideway|construction|corridor|cycleway|elevator|escalator|"
        "footway|no|path|pedestrian|planned|platform|proposed|raceway|razed|rest_area|"
    )
    filters = {
        "drive": f'["highway"]["area"!~"yes"]{access}["highway"!~"{hwy}service|services|steps|'
        'track"]["motor_vehicle"!~"no"]["motorcar"!~"no"]'
        '["service"!~"alley|driveway|emergency_access|parking|parking_aisle|private"]',
        "drive_service": f'["highway"]["area"!~"yes"]{access}["highway"!~"{hwy}services|steps|'
        'track"]["motor_vehicle"!~"no"]["motorcar"!~"no"]'
        '["service"!~"emergency_access|parking|parking_aisle|private"]',
        "walk": f'["highway"]["area"!~"yes"]{access}["highway"!~"abandoned|bus_guideway|'
        "construction|cycleway|motor|no|planned|platform|proposed|raceway|razed|rest_area|"
        'services"]["foot"!~"no"]["service"!~"private"]["sidewalk"!~"separate"]'
        '["sidewalk:both"!~"separate"]["sidewalk:left"!~"separate"]'
        '["sidewalk:right"!~"separate"]',
        "bike": f'["highway"]["area"!~"yes"]{access}["highway"!~"abandoned|bus_guideway|'
        "construction|corridor|elevator|escalator|footway|motor|no|planned|platform|proposed|"
        'raceway|razed|rest_area|services|steps"]["bicycle"!~"no"]["service"!~"private"]',
        "all_public": f'["highway"]["area"!~"yes"]{access}["highway"!~"abandoned|construction|'
        'no|planned|platform|proposed|raceway|razed|rest_area|services"]["service"!~"private"]',
        "all": '["highway"]["area"!~"yes"]["highway"!~"abandoned|construction|no|planned|'
        'platform|proposed|raceway|razed|rest_area|services"]',
    }
    return filters[network_type]


def _settings(network_type: str | None) -> _Settings:
    """Return osmnx's settings: its live ones when it is imported, else its defaults."""
    ox = sys.modules.get("osmnx")
    if ox is not None and hasattr(ox, "settings"):
        s = ox.settings
        tags = tuple(s.useful_tags_way)
        flt = None if network_type is None else ox._overpass._get_network_filter(network_type)
        setting = _Settings(tags, bool(s.all_oneway), tuple(s.bidirectional_network_types),
                            s.default_access, s.default_crs, flt)  # fmt: skip
    else:
        flt = None if network_type is None else _network_filter(network_type, _DEFAULT_ACCESS)
        setting = _Settings(_USEFUL_TAGS_WAY, False, _BIDIRECTIONAL, _DEFAULT_ACCESS,
                            _DEFAULT_CRS, flt)  # fmt: skip
    if flt is not None:
        # oopgis.sources.osm keeps the filter's keys too, sorted with osmnx's own
        keys = {k for k, _, _ in _parse_filter(flt)}
        setting = _Settings(
            tuple(sorted(keys | set(setting.tags))), *list(vars(setting).values())[1:]
        )
    return setting


def _parse_filter(text: str) -> list[tuple[str, str | None, re.Pattern | None]]:
    return [(k, op or None, re.compile(rx) if op else None) for k, op, rx in _FILTER.findall(text)]


def _keep(tags: dict, flt: list) -> bool:
    """Overpass semantics of ``oopgis.sources.osm._keep`` on a way's (string) tags."""
    for key, op, rx in flt:
        value = tags.get(key)
        if op is None:
            if value is None:
                return False
        elif op == "!~":
            if value is not None and rx.search(value):
                return False
        elif value is None or not rx.search(value):
            return False
    return True


# -- reading --------------------------------------------------------------------------------------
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
    import osmium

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


# -- osmnx's graph on arrays ----------------------------------------------------------------------
@dataclass
class _Arcs:
    """The arcs of osmnx's unsimplified MultiDiGraph, in the order osmnx adds them."""

    u: np.ndarray  # node index (file order)
    v: np.ndarray
    way: np.ndarray  # way index
    rev: np.ndarray  # bool: osmnx's "reversed" attribute


def _arcs(ext: _Extract, s: _Settings, both: bool) -> tuple[_Arcs, np.ndarray, np.ndarray]:
    """Return the arcs of every way, the ways' one-way flags and the node index of refs."""
    n = len(ext.node_id)
    order = np.argsort(ext.node_id, kind="stable")
    sorted_ids = ext.node_id[order]
    if n and (np.diff(sorted_ids) == 0).any():
        msg = "duplicate node ids"
        raise Unsupported(msg)
    pos = np.searchsorted(sorted_ids, ext.refs)
    pos = np.minimum(pos, max(n - 1, 0))
    if len(ext.refs) and (n == 0 or (sorted_ids[pos] != ext.refs).any()):
        msg = "ways refer to nodes missing from the file"
        raise Unsupported(msg)
    ref_idx = order[pos] if len(ext.refs) else np.zeros(0, dtype=np.int64)
    n_ways = len(ext.way_id)
    way_of = np.repeat(np.arange(n_ways), np.diff(ext.way_ptr))
    # osmnx _convert_path: consecutive duplicate nodes removed
    keep = np.ones(len(ref_idx), dtype=bool)
    if len(ref_idx):
        keep[1:] = (ref_idx[1:] != ref_idx[:-1]) | (way_of[1:] != way_of[:-1])
    ref_idx, way_of = ref_idx[keep], way_of[keep]
    size = np.bincount(way_of, minlength=n_ways)
    start = np.zeros(n_ways + 1, dtype=np.int64)
    np.cumsum(size, out=start[1:])
    # osmnx _is_path_one_way / _is_path_reversed
    one = np.zeros(n_ways, dtype=bool)
    rev = np.zeros(n_ways, dtype=bool)
    for i, tags in enumerate(ext.way_tags):
        if s.all_oneway:
            one[i] = True
        elif not both:
            ow = tags.get("oneway") if "oneway" in s.tags else None
            one[i] = (ow in _ONEWAY_VALUES) or (
                "junction" in s.tags and tags.get("junction") == "roundabout"
            )
        rev[i] = one[i] and "oneway" in s.tags and tags.get("oneway") in _REVERSED_VALUES
    p = np.arange(len(ref_idx)) - start[way_of]
    p = np.where(rev[way_of], size[way_of] - 1 - p, p)
    seq = np.empty_like(ref_idx)
    seq[start[way_of] + p] = ref_idx
    first = np.flatnonzero(np.arange(len(seq)) - start[way_of] < size[way_of] - 1)
    fu, fv, fw = seq[first], seq[first + 1], way_of[first]
    two = ~one[fw]
    # per way: its arcs along the path, then (two-way) the reversed arcs in the same order
    u = np.concatenate([fu, fv[two]])
    v = np.concatenate([fv, fu[two]])
    w = np.concatenate([fw, fw[two]])
    block = np.concatenate([np.zeros(len(fu), np.int8), np.ones(int(two.sum()), np.int8)])
    step = np.concatenate([first, first[two]])
    o = np.lexsort((step, block, w))
    return _Arcs(u[o], v[o], w[o], block[o].astype(bool)), one, ref_idx


def _first_occurrence(code: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distinct codes, the index of each one's first occurrence, and each item's distinct id."""
    uniq, first, inverse = np.unique(code, return_index=True, return_inverse=True)
    return uniq, first, inverse.reshape(-1)


def _components(n: int, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    graph = sparse.coo_matrix((np.ones(len(u), dtype=np.int8), (u, v)), shape=(n, n)).tocsr()
    return csgraph.connected_components(graph, directed=True, connection="weak")[1]


def _largest_component_order(ids: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray | None:
    """Node positions osmnx ``truncate.largest_component`` keeps, in its order.

    ``None`` when the graph is connected (nothing changes). networkx iterates the induced
    subgraph in the component set's order when it is under half the graph, else in graph order.
    """
    n = len(ids)
    labels = _components(n, u, v)
    sizes = np.bincount(labels)
    if len(sizes) <= 1:
        return None
    _, first_node = np.unique(labels, return_index=True)
    best = int(np.lexsort((first_node, -sizes))[0])  # max(..., key=len): the first largest
    members = np.flatnonzero(labels == best)
    if not 2 * len(members) < n:
        return members
    return _bfs_set_order(ids, u, v, int(first_node[best]))


def _bfs_set_order(ids: np.ndarray, u: np.ndarray, v: np.ndarray, source: int) -> np.ndarray:
    """Return the iteration order of networkx ``_plain_bfs``'s node set from ``source``."""
    code = u * len(ids) + v
    _, first, _ = _first_occurrence(code)
    pu, pv = u[np.sort(first)], v[np.sort(first)]  # distinct arcs, first-occurrence order
    succ: dict[int, list[int]] = {}
    pred: dict[int, list[int]] = {}
    for a, b in zip(pu.tolist(), pv.tolist(), strict=True):
        succ.setdefault(a, []).append(b)
        pred.setdefault(b, []).append(a)
    seen_idx = {source}
    order = [source]
    level = [source]
    while level:
        nxt = []
        for x in level:
            for y in succ.get(x, ()):
                if y not in seen_idx:
                    seen_idx.add(y)
                    order.append(y)
                    nxt.append(y)
            for y in pred.get(x, ()):
                if y not in seen_idx:
                    seen_idx.add(y)
                    order.append(y)
                    nxt.append(y)
        level = nxt
    idlist = ids[np.asarray(order, dtype=np.int64)].tolist()
    # networkx's sets, built by the same insertions (a set's order depends on its history):
    # _plain_bfs's set, then the component copied from it (set(seen))
    bfs = {idlist[0]}
    for nid in idlist[1:]:
        bfs.add(nid)
    component = set(bfs)
    # G.subgraph(component) keeps the nodes in set(nbunch_iter(component)), added one by one
    as_set = set(iter(list(component)))
    where = {nid: i for i, nid in enumerate(idlist)}
    return np.asarray(order, dtype=np.int64)[[where[nid] for nid in as_set]]


def _endpoints(n: int, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Tell which nodes osmnx ``simplification._is_endpoint`` keeps (default rules)."""
    indeg = np.bincount(v, minlength=n)
    outdeg = np.bincount(u, minlength=n)
    loops = np.zeros(n, dtype=bool)
    loops[u[u == v]] = True
    lo, hi = np.minimum(u, v), np.maximum(u, v)
    und = np.unique(lo * n + hi)
    a, b = und // n, und % n
    nb = np.bincount(a, minlength=n) + np.bincount(b[a != b], minlength=n)
    d = indeg + outdeg
    return loops | (indeg == 0) | (outdeg == 0) | ~((nb == 2) & ((d == 2) | (d == 4)))


@dataclass
class _Graph:
    """A MultiDiGraph as osmnx holds it: node order, arcs with their container ranks."""

    nodes: np.ndarray  # node indices (into the extract) in graph order
    u: np.ndarray  # arcs: node indices
    v: np.ndarray
    nbr: np.ndarray  # rank of v among u's successors (insertion order)
    key: np.ndarray  # rank among the arcs u -> v
    seq_ptr: np.ndarray  # arc node sequences (geometry vertices), CSR
    seq: np.ndarray
    src_ptr: np.ndarray  # per arc: the unsimplified arcs whose attributes it merges, CSR
    src: np.ndarray
    merged: np.ndarray  # bool: a simplified (merged) arc


def _edges_order(g: _Graph) -> np.ndarray:
    """Arc order of ``G.edges``: nodes in graph order, successors and keys in insertion order."""
    pos = np.full(int(max(g.nodes.max(initial=-1), g.u.max(initial=-1))) + 1, -1, np.int64)
    pos[g.nodes] = np.arange(len(g.nodes))
    return np.lexsort((g.key, g.nbr, pos[g.u]))


def _simplify(g: _Graph, ids: np.ndarray) -> _Graph:
    """Run osmnx ``simplify_graph`` (default options) on arrays."""
    n = len(ids)
    u, v = g.u, g.v
    endpoint = _endpoints(n, u, v)
    present = np.zeros(n, dtype=bool)
    present[g.nodes] = True
    endpoint &= present
    # distinct arcs (networkx successors) and their first arc
    code = u * n + v
    uniq, first, inverse = _first_occurrence(code)
    du, dv = uniq // n, uniq % n
    # each node's neighbours (two for an interstitial node)
    lo, hi = np.minimum(du, dv), np.maximum(du, dv)
    und = np.unique(lo * n + hi)
    ua, ub = und // n, und % n
    ends = np.concatenate([ua, ub])
    other = np.concatenate([ub, ua])
    o = np.argsort(ends, kind="stable")
    ends, other = ends[o], other[o]
    start = np.searchsorted(ends, np.arange(n))
    # the arc after (a -> b) through interstitial b: (b -> the neighbour of b that is not a)
    inner = ~endpoint[dv]
    nb0 = other[np.minimum(start[dv], len(other) - 1)]
    nb1 = other[np.minimum(start[dv] + 1, len(other) - 1)]
    nxt_node = np.where(nb0 == du, nb1, nb0)
    nxt_code = dv * n + nxt_node
    k = np.searchsorted(uniq, nxt_code)
    k = np.minimum(k, len(uniq) - 1)
    nxt = np.where(inner & (uniq[k] == nxt_code), k, -1)
    # paths start at each distinct arc endpoint -> interstitial node
    starts = np.flatnonzero(endpoint[du] & inner)
    # osmnx's order: endpoints in its set's iteration order, then successors in insertion order
    ep_nodes = np.flatnonzero(endpoint)
    ep_ids = ids[ep_nodes]
    node_pos = np.full(n, -1, dtype=np.int64)
    node_pos[g.nodes] = np.arange(len(g.nodes))
    ins = ep_nodes[np.argsort(node_pos[ep_nodes], kind="stable")]
    set_rank = {nid: i for i, nid in enumerate(set(ids[ins].tolist()))}
    ep_rank = np.zeros(n, dtype=np.int64)
    ep_rank[ep_nodes] = [set_rank[x] for x in ep_ids.tolist()]
    starts = starts[np.lexsort((g.nbr[first[starts]], ep_rank[du[starts]]))]
    chains: list[np.ndarray] = [starts]
    cur = starts
    active = np.arange(len(starts))
    owner: list[np.ndarray] = [active]
    for _ in range(len(uniq) + 1):
        go = ~endpoint[dv[cur]]
        if not go.any():
            break
        cur, active = cur[go], active[go]
        cur = nxt[cur]
        if (cur < 0).any():
            msg = "an interstitial node osmnx's path builder leaves as a dead end"
            raise Unsupported(msg)
        chains.append(cur)
        owner.append(active)
    else:
        msg = "a path that never reaches an endpoint"
        raise Unsupported(msg)
    step_pair = np.concatenate(chains)
    step_owner = np.concatenate(owner)
    o = np.argsort(step_owner, kind="stable")
    step_pair, step_owner = step_pair[o], step_owner[o]
    n_chain = len(starts)
    count = np.bincount(step_owner, minlength=n_chain)
    cptr = np.zeros(n_chain + 1, dtype=np.int64)
    np.cumsum(count, out=cptr[1:])
    # vertices: the first pair's tail, then every pair's head
    head_first = du[step_pair[cptr[:-1]]] if n_chain else np.zeros(0, np.int64)
    vptr = cptr + np.arange(n_chain + 1)
    verts = np.empty(len(step_pair) + n_chain, dtype=np.int64)
    is_first = np.zeros(len(verts), dtype=bool)
    is_first[vptr[:-1]] = True
    verts[is_first] = head_first
    verts[~is_first] = dv[step_pair]
    removed = np.zeros(n, dtype=bool)
    interior = np.ones(len(verts), dtype=bool)
    interior[vptr[:-1]] = False
    interior[vptr[1:] - 1] = False
    removed[verts[interior]] = True
    mu = du[step_pair[cptr[:-1]]]
    mv = verts[vptr[1:] - 1]
    # surviving arcs keep their container ranks; merged ones follow osmnx's add_edge calls:
    # after the existing arcs u -> v when there are some, else after every old successor
    ka = np.flatnonzero(~removed[u] & ~removed[v])
    big = int(g.key.max(initial=0)) + 1
    morder = np.arange(n_chain)
    mcode = mu * n + mv
    mk = np.minimum(np.searchsorted(uniq, mcode), max(len(uniq) - 1, 0))
    exists = uniq[mk] == mcode if len(uniq) else np.zeros(n_chain, dtype=bool)
    _, mfirst, minv = _first_occurrence(mcode)
    mnbr = np.where(exists, g.nbr[first[mk]] if len(uniq) else 0, big + mfirst[minv])
    seq_len = np.concatenate([np.diff(g.seq_ptr)[ka], np.diff(vptr)])
    src_len = np.concatenate([np.diff(g.src_ptr)[ka], count])
    # attributes of a merged arc: the first arc of each pair along it (G.get_edge_data)
    out = _Graph(
        nodes=g.nodes[~removed[g.nodes]],
        u=np.concatenate([u[ka], mu]),
        v=np.concatenate([v[ka], mv]),
        nbr=np.concatenate([g.nbr[ka], mnbr]),
        key=np.concatenate([g.key[ka], big + morder]),
        seq_ptr=_ptr(seq_len),
        seq=np.concatenate([g.seq[_ranges(g.seq_ptr[ka], np.diff(g.seq_ptr)[ka])], verts]),
        src_ptr=_ptr(src_len),
        src=np.concatenate(
            [
                g.src[_ranges(g.src_ptr[ka], np.diff(g.src_ptr)[ka])],
                g.src[g.src_ptr[first[step_pair]]],
            ]
        ),  # fmt: skip
        merged=np.concatenate([g.merged[ka], np.ones(n_chain, dtype=bool)]),
    )
    return _remove_rings(out, n)


def _remove_rings(g: _Graph, n: int) -> _Graph:
    """Run osmnx ``_remove_rings``: drop components without an endpoint."""
    if not len(g.nodes):
        return g
    endpoint = _endpoints(n, g.u, g.v)
    labels = _components(n, g.u, g.v)
    has = np.zeros(labels.max() + 1, dtype=bool)
    np.logical_or.at(has, labels[g.nodes], endpoint[g.nodes])
    gone = ~has[labels]
    if not gone[g.nodes].any():
        return g
    keep = np.flatnonzero(~gone[g.u])
    return _subset_arcs(g, keep, g.nodes[~gone[g.nodes]])


def _subset_arcs(g: _Graph, keep: np.ndarray, nodes: np.ndarray) -> _Graph:
    seq_len = np.diff(g.seq_ptr)[keep]
    src_len = np.diff(g.src_ptr)[keep]
    seq_ptr = _ptr(seq_len)
    src_ptr = _ptr(src_len)
    return _Graph(
        nodes=nodes,
        u=g.u[keep],
        v=g.v[keep],
        nbr=g.nbr[keep],
        key=g.key[keep],
        seq_ptr=seq_ptr,
        seq=g.seq[_ranges(g.seq_ptr[keep], seq_len)],
        src_ptr=src_ptr,
        src=g.src[_ranges(g.src_ptr[keep], src_len)],
        merged=g.merged[keep],
    )


def _ptr(lengths: np.ndarray) -> np.ndarray:
    ptr = np.zeros(len(lengths) + 1, dtype=np.int64)
    np.cumsum(lengths, out=ptr[1:])
    return ptr


def _ranges(starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Concatenated ``arange(s, s + l)`` for every pair."""
    total = int(lengths.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    offs = np.repeat(starts - np.concatenate([[0], np.cumsum(lengths)[:-1]]), lengths)
    return np.arange(total) + offs


def _graph(ext: _Extract, s: _Settings, *, both: bool, retain_all: bool, simplify: bool):
    """Build osmnx's (filtered, truncated, simplified) MultiDiGraph on arrays."""
    arcs, one, _ = _arcs(ext, s, both)
    n = len(ext.node_id)
    m = len(arcs.u)
    if s.filter is not None:
        flt = _parse_filter(s.filter)
        ok = np.fromiter((_keep(t, flt) for t in ext.way_tags), dtype=bool,
                         count=len(ext.way_tags))  # fmt: skip
        kept = np.flatnonzero(ok[arcs.way])
        nodes = np.flatnonzero(np.bincount(arcs.u[kept], minlength=n)
                               + np.bincount(arcs.v[kept], minlength=n))  # fmt: skip
    else:
        kept = np.arange(m)
        nodes = np.arange(n)
    u, v = arcs.u[kept], arcs.v[kept]
    # a successor's place is that of its first arc, even one the filter removed later
    _, first, inverse = _first_occurrence(arcs.u * max(n, 1) + arcs.v)
    g = _Graph(nodes=nodes, u=u, v=v, nbr=first[inverse][kept], key=kept,
               seq_ptr=2 * np.arange(len(kept) + 1), seq=np.column_stack([u, v]).reshape(-1),
               src_ptr=np.arange(len(kept) + 1), src=kept,
               merged=np.zeros(len(kept), dtype=bool))  # fmt: skip
    if len(nodes) and not retain_all:
        order = _largest_component_order(ext.node_id[nodes], _local(nodes, n, u),
                                         _local(nodes, n, v))  # fmt: skip
        if order is not None:
            members = nodes[order]
            inside = np.zeros(n, dtype=bool)
            inside[members] = True
            g = _subset_arcs(g, np.flatnonzero(inside[g.u]), members)
    if simplify and len(g.u):
        g = _simplify(g, ext.node_id)
    return g, arcs, one


def _local(nodes: np.ndarray, n: int, idx: np.ndarray) -> np.ndarray:
    pos = np.full(n, -1, dtype=np.int64)
    pos[nodes] = np.arange(len(nodes))
    return pos[idx]


# -- projection and conversion --------------------------------------------------------------------
def _utm(lon: np.ndarray, lat: np.ndarray, default_crs: str) -> pyproj.CRS:
    """Return osmnx ``project_gdf``'s CRS for nodes at ``lon``/``lat`` (``estimate_utm_crs``).

    geopandas asks pyproj's database for the UTM zones around the bounds' centre (a quarter of
    a second); away from zone edges the answer is the zone of the centre's longitude, checked
    here against the zone's area of use.
    """
    if lat.min() < -80 or lat.max() > 84:  # osmnx looks at the centroid: UPS near the poles
        c = shapely.union_all(shapely.points(lon, lat)).centroid
        if c.y < -80:
            return pyproj.CRS.from_user_input("epsg:32761")
        if c.y > 84:
            return pyproj.CRS.from_user_input("epsg:32661")
    if not pyproj.CRS.from_user_input(default_crs).is_geographic:
        msg = "osmnx default_crs is not geographic"
        raise Unsupported(msg)
    x = float(np.mean([lon.min(), lon.max()]))
    y = float(np.mean([lat.min(), lat.max()]))
    return _utm_zone(x, y)


def _utm_zone(x: float, y: float) -> pyproj.CRS:
    """Return the first WGS 84 UTM zone pyproj's ``query_utm_crs_info`` gives the point."""
    zone = int(np.floor((x + 180.0) / 6.0)) + 1
    edge = abs((x + 180.0) / 6.0 - round((x + 180.0) / 6.0)) < 1e-9
    if 1 <= zone <= 60 and not edge and y != 0 and -80 <= y <= 84:
        crs = pyproj.CRS.from_epsg((32600 if y > 0 else 32700) + zone)
        area = crs.area_of_use
        if area is not None and area.west < x < area.east and area.south < y < area.north:
            return crs
    from pyproj.aoi import AreaOfInterest
    from pyproj.database import query_utm_crs_info

    found = query_utm_crs_info(
        datum_name="WGS 84",
        area_of_interest=AreaOfInterest(
            west_lon_degree=x, south_lat_degree=y, east_lon_degree=x, north_lat_degree=y
        ),
    )
    if not found:
        msg = f"no UTM zone at ({x}, {y})"
        raise Unsupported(msg)
    return pyproj.CRS.from_epsg(found[0].code)


class _Attributes:
    """The edge attributes osmnx gives each arc, after ``project_graph``'s GeoDataFrame trip.

    An unsimplified arc carries its way's: ``osmid``, the kept tags (osmnx
    ``settings.useful_tags_way``), ``oneway``, ``reversed`` (and ``length``). A simplified one
    merges those of the arcs along it: one value, or ``list(set(values))``. A set's order
    depends only on the order in which its distinct values first arrive, so only the distinct
    (way, direction) sources of each arc matter, in order of first appearance.
    """

    def __init__(self, ext: _Extract, arcs: _Arcs, one: np.ndarray, s: _Settings, g: _Graph):
        self.ext, self.one, self.s, self.g = ext, one, s, g
        tmpl = arcs.way[g.src] * 2 + arcs.rev[g.src]
        owner = np.repeat(np.arange(len(g.u)), np.diff(g.src_ptr))
        code = owner * (2 * len(ext.way_id) + 2) + tmpl
        _, first = np.unique(code, return_index=True)
        first = np.sort(first)
        self.dist = tmpl[first]
        self.dptr = _ptr(np.bincount(owner[first], minlength=len(g.u)))
        self._templates: dict[int, dict[str, Any]] = {}
        self._arcs: dict[int, dict[str, Any]] = {}

    def template(self, t: int) -> dict[str, Any]:
        """Return an unsimplified arc's attributes (osmnx ``_add_paths``; ``length`` last)."""
        d = self._templates.get(t)
        if d is None:
            w, rev = t // 2, bool(t % 2)
            tags = self.ext.way_tags[w]
            d = {"osmid": int(self.ext.way_id[w])}
            d.update((k, tags[k]) for k in self.s.tags if k in tags)
            if not self.s.all_oneway:
                d["oneway"] = bool(self.one[w])
            d["reversed"] = rev
            d["length"] = None
            self._templates[t] = d
        return d

    def of(self, e: int) -> dict[str, Any]:
        """Arc ``e``'s attributes, keys in osmnx's order (``length``/``geometry`` as ``None``)."""
        d = self._arcs.get(e)
        if d is not None:
            return d
        ts = self.dist[self.dptr[e] : self.dptr[e + 1]].tolist()
        if not self.g.merged[e]:
            d = self.template(ts[0])
        else:
            values: dict[str, list[Any]] = {}
            for t in ts:
                for k, val in self.template(t).items():
                    values.setdefault(k, []).append(val)
            d = {}
            for k, vals in values.items():
                uniq = set(vals)
                d[k] = vals[0] if len(uniq) == 1 else list(uniq)
            d["length"] = None
            d["geometry"] = None
        self._arcs[e] = d
        return d


def _columns(order: np.ndarray, attrs: _Attributes) -> list[str]:
    """Return the edge GeoDataFrame's columns: keys in first-appearance order over ``G.edges``.

    An arc's keys are those of its sources in order (a merged arc adds ``geometry`` after
    them), so the first appearance over the sources of every arc in turn decides.
    """
    g = attrs.g
    starts = attrs.dptr[order]
    lengths = attrs.dptr[order + 1] - starts
    flat = attrs.dist[_gather(starts, lengths, np.zeros(len(order), dtype=bool))]
    _, first = np.unique(flat, return_index=True)
    merged = np.flatnonzero(g.merged[order])
    geometry_at = int(_ptr(lengths)[merged[0] + 1]) if len(merged) else None
    cols: dict[str, None] = {}
    for i in np.sort(first).tolist():
        if geometry_at is not None and i >= geometry_at:
            cols.setdefault("geometry")
        cols.update(dict.fromkeys(attrs.template(int(flat[i]))))
    if geometry_at is not None:
        cols.setdefault("geometry")
    return list(cols)


def _rows(attrs: _Attributes, arcs: np.ndarray, cols: list[str]) -> list[dict[str, Any]]:
    """Each arc's attributes in column order, without geometry and length."""
    keep = [c for c in cols if c not in ("geometry", "length")]
    out = []
    for e in arcs.tolist():
        d = attrs.of(e)
        out.append({k: d[k] for k in keep if k in d})
    return out


def _projected_order(g: _Graph, ids: np.ndarray) -> np.ndarray:
    """Node order of osmnx ``graph_from_gdfs``: as the arcs first name them, then the rest."""
    e2 = _edges_order(g)
    seq = np.column_stack([g.u[e2], g.v[e2]]).reshape(-1)
    uniq, firstpos = np.unique(seq, return_index=True)
    nodes = uniq[np.argsort(firstpos)]
    if len(nodes) < len(g.nodes):
        have = set(ids[g.nodes].tolist())
        lone = list(have - set(ids[nodes].tolist()))  # a set difference's order, as osmnx's
        where = {int(ids[i]): int(i) for i in g.nodes.tolist()}
        nodes = np.concatenate([nodes, np.asarray([where[x] for x in lone], dtype=np.int64)])
    return nodes


@dataclass
class _Shapes:
    """Distinct shapes per node pair (``oopgis.network._osmnx_shapes``), pairs in order.

    A pair runs from its node of smaller OSM id (``a``) to the other (``b``); a shape is the
    vertex sequence of its first arc (reversed when that arc runs ``b → a``).
    """

    a: np.ndarray  # per pair
    b: np.ndarray
    pair: np.ndarray  # per shape, shapes of a pair contiguous and in order of appearance
    arc: np.ndarray
    rev: np.ndarray
    fwd: np.ndarray
    back: np.ndarray


def _shapes(g: _Graph, order: np.ndarray, ids: np.ndarray, xy: np.ndarray) -> _Shapes:
    """Group the arcs of ``G.edges`` (in ``order``) by node pair and shape."""
    order = order[g.u[order] != g.v[order]]
    u, v = g.u[order], g.v[order]
    fwd = ids[u] < ids[v]
    a, b = np.where(fwd, u, v), np.where(fwd, v, u)
    n = len(ids)
    _, pfirst, pinv = _first_occurrence(a * n + b)
    prank = np.empty(len(pfirst), dtype=np.int64)
    prank[np.argsort(pfirst)] = np.arange(len(pfirst))
    arc_pair = prank[pinv]
    n_pairs = len(pfirst)
    pa, pb = np.empty(n_pairs, np.int64), np.empty(n_pairs, np.int64)
    pa[arc_pair], pb[arc_pair] = a, b
    # two arcs of a pair have one shape when they run through the same interstitial nodes
    seq_len = np.diff(g.seq_ptr)[order]
    inner_min = np.full(len(order), -1, dtype=np.int64)
    multi = seq_len > 2
    if multi.any():
        inner = g.seq[_ranges(g.seq_ptr[order][multi] + 1, seq_len[multi] - 2)]
        owner = np.repeat(np.arange(int(multi.sum())), seq_len[multi] - 2)
        mins = np.full(int(multi.sum()), np.iinfo(np.int64).max, dtype=np.int64)
        np.minimum.at(mins, owner, inner)
        inner_min[multi] = mins
    _, sfirst, sinv = _first_occurrence(arc_pair * (n + 1) + inner_min + 1)
    fw_any = np.zeros(len(sfirst), dtype=bool)
    bw_any = np.zeros(len(sfirst), dtype=bool)
    np.logical_or.at(fw_any, sinv, fwd)
    np.logical_or.at(bw_any, sinv, ~fwd)
    s_pair = arc_pair[sfirst]
    per_pair = np.bincount(s_pair, minlength=n_pairs)
    simple = per_pair[s_pair] == 1
    sel = np.flatnonzero(simple)
    pair_l, arcpos_l = [s_pair[sel]], [sfirst[sel]]
    fwd_l, back_l = [fw_any[sel]], [bw_any[sel]]
    busy = per_pair > 1
    if busy.any():
        # several shapes: compared as oopgis.network._osmnx_shapes compares them (np.allclose)
        known: dict[int, list[list[Any]]] = {}
        for i in np.flatnonzero(busy[arc_pair]).tolist():
            e = order[i]
            c = xy[g.seq[g.seq_ptr[e] : g.seq_ptr[e + 1]]]
            c = c if fwd[i] else c[::-1]
            items = known.setdefault(int(arc_pair[i]), [])
            for item in items:
                if len(item[0]) == len(c) and np.allclose(item[0], c, atol=1e-6):
                    item[2 if fwd[i] else 3] = True
                    break
            else:
                items.append([c, i, bool(fwd[i]), not bool(fwd[i])])
        rows = [(p, it[1], it[2], it[3]) for p, items in known.items() for it in items]
        pair_l.append(np.array([r[0] for r in rows], dtype=np.int64))
        arcpos_l.append(np.array([r[1] for r in rows], dtype=np.int64))
        fwd_l.append(np.array([r[2] for r in rows], dtype=bool))
        back_l.append(np.array([r[3] for r in rows], dtype=bool))
    sp, sa = np.concatenate(pair_l), np.concatenate(arcpos_l)
    o = np.lexsort((sa, sp))  # shapes of a pair in order of their first arc
    sp, sa = sp[o], sa[o]
    return _Shapes(pa, pb, sp, order[sa], ~fwd[sa], np.concatenate(fwd_l)[o],
                   np.concatenate(back_l)[o])  # fmt: skip


def _gather(starts: np.ndarray, lengths: np.ndarray, rev: np.ndarray) -> np.ndarray:
    """Return the indices of runs ``starts[i]:starts[i] + lengths[i]``, reversed where ``rev``."""
    owner = np.repeat(np.arange(len(lengths)), lengths)
    k = np.arange(int(lengths.sum())) - np.repeat(_ptr(lengths)[:-1], lengths)
    return starts[owner] + np.where(rev[owner], lengths[owner] - 1 - k, k)


class _Coords:
    """Edge coordinate sequences: shapes (vertex runs of arcs) and explicit arrays (splits)."""

    def __init__(self, g: _Graph, xy: np.ndarray) -> None:
        self.g, self.xy = g, xy
        self.parts: list[np.ndarray] = []
        self.starts: list[int] = []
        self.lengths: list[int] = []
        self.size = 0

    def add_shapes(self, arcs: np.ndarray, rev: np.ndarray) -> np.ndarray:
        """Add shapes; return their sequence numbers."""
        g = self.g
        lengths = np.diff(g.seq_ptr)[arcs]
        pts = self.xy[g.seq[_gather(g.seq_ptr[arcs], lengths, rev)]]
        return self._add(pts, lengths)

    def add(self, coords: np.ndarray) -> int:
        return int(self._add(coords, np.array([len(coords)]))[0])

    def _add(self, pts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        first = len(self.starts)
        self.parts.append(pts)
        self.starts.extend((self.size + _ptr(lengths)[:-1]).tolist())
        self.lengths.extend(lengths.tolist())
        self.size += len(pts)
        return np.arange(first, len(self.starts))

    def get(self, i: int) -> np.ndarray:
        return self.flat()[self.starts[i] : self.starts[i] + self.lengths[i]]

    def flat(self) -> np.ndarray:
        if len(self.parts) != 1:
            self.parts = [np.concatenate(self.parts) if self.parts else np.zeros((0, 2))]
        return self.parts[0]

    def lines(self, which: np.ndarray, rev: np.ndarray | None = None) -> np.ndarray:
        """LineStrings of sequences ``which`` (reversed where ``rev``)."""
        starts = np.asarray(self.starts, dtype=np.int64)[which]
        lengths = np.asarray(self.lengths, dtype=np.int64)[which]
        rev = np.zeros(len(which), dtype=bool) if rev is None else rev
        pts = self.flat()[_gather(starts, lengths, rev)]
        return shapely.linestrings(pts, indices=np.repeat(np.arange(len(which)), lengths))

    def ends(self, which: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        starts = np.asarray(self.starts, dtype=np.int64)[which]
        lengths = np.asarray(self.lengths, dtype=np.int64)[which]
        flat = self.flat()
        return flat[starts], flat[starts + lengths - 1]


def _ranked(sh: _Shapes, seqs: np.ndarray, coords: _Coords) -> np.ndarray:
    """Shape order within each pair: by length, stable (``Network.from_osmnx``'s sort)."""
    per_pair = np.bincount(sh.pair, minlength=len(sh.a))
    busy = per_pair[sh.pair] > 1
    length = np.zeros(len(sh.pair))
    if busy.any():
        length[busy] = shapely.length(coords.lines(seqs[busy]))
    return np.lexsort((np.arange(len(sh.pair)), length, sh.pair))


def _split(coords: np.ndarray) -> tuple[Any, np.ndarray, np.ndarray]:
    """Midpoint and halves of a parallel edge (as ``Network.from_osmnx`` splits them)."""
    line = shapely.LineString(coords)
    mid = line.interpolate(0.5, normalized=True)
    first = shapely.ops.substring(line, 0.0, 0.5, normalized=True)
    second = shapely.ops.substring(line, 0.5, 1.0, normalized=True)
    return mid, shapely.get_coordinates(first), shapely.get_coordinates(second)


@dataclass
class _Built:
    """Edges in their final order: ends, coordinate sequences, source arcs, one-way flags."""

    xy: np.ndarray
    node_ids: np.ndarray
    ends: np.ndarray
    seqs: np.ndarray
    arcs: np.ndarray
    oneway: np.ndarray
    against: np.ndarray  # the source arc (its attributes) runs ends[1] -> ends[0]


def _edges(sh: _Shapes, coords: _Coords, nodes: np.ndarray, ids: np.ndarray, directed: bool):
    """``oopgis.network._from_osmnx_undirected``/``_directed``: kept shapes, split parallels."""
    pos = np.full(len(ids), -1, dtype=np.int64)
    pos[nodes] = np.arange(len(nodes))
    seqs = coords.add_shapes(sh.arc, sh.rev)
    rank = _ranked(sh, seqs, coords)
    lead = np.ones(len(rank), dtype=bool)
    lead[1:] = sh.pair[rank][1:] != sh.pair[rank][:-1]
    first, rest = rank[lead], rank[~lead]
    a, b = pos[sh.a[sh.pair[first]]], pos[sh.b[sh.pair[first]]]
    flip = np.zeros(len(first), dtype=bool)
    one = np.zeros(len(first), dtype=bool)
    if directed:  # a shape met only b -> a is stored along its direction
        flip = ~sh.fwd[first]
        a, b = np.where(flip, b, a), np.where(flip, a, b)
        one = ~(sh.fwd[first] & sh.back[first])
    ends = [np.column_stack([a, b])]
    seq_l = [seqs[first]]
    rev_l = [flip]
    arc_l = [sh.arc[first]]
    one_l = [one]
    against_l = [sh.rev[first] ^ flip]
    new_xy: list[tuple[float, float]] = []
    for i in rest.tolist():  # parallel edges: split at their midpoints (new ids -1, -2, ...)
        p = int(sh.pair[i])
        ua, ub = int(pos[sh.a[p]]), int(pos[sh.b[p]])
        c = coords.get(int(seqs[i]))
        o = False
        turned = False
        if directed:
            if not sh.fwd[i]:
                ua, ub, c, turned = ub, ua, c[::-1], True
            o = not (sh.fwd[i] and sh.back[i])
        mid, c1, c2 = _split(c)
        k = len(nodes) + len(new_xy)
        new_xy.append((mid.x, mid.y))
        ends.append(np.array([[ua, k], [k, ub]]))
        seq_l.append(np.array([coords.add(c1), coords.add(c2)]))
        rev_l.append(np.zeros(2, dtype=bool))
        arc_l.append(np.array([sh.arc[i], sh.arc[i]]))
        one_l.append(np.array([o, o]))
        against_l.append(np.full(2, bool(sh.rev[i]) != turned))
    xy = np.concatenate([coords.xy[nodes], np.array(new_xy, dtype=np.float64).reshape(-1, 2)])
    node_ids = np.concatenate([ids[nodes], -1 - np.arange(len(new_xy), dtype=np.int64)])
    return _Built(xy, node_ids, np.concatenate(ends), np.concatenate(seq_l),
                  np.concatenate(arc_l), np.concatenate(one_l),
                  np.concatenate(against_l)), np.concatenate(rev_l)  # fmt: skip


def _network(built: _Built, rev: np.ndarray, coords: _Coords, directed: bool, rows_of, **kw):
    """Build the Network as ``Network.from_osmnx`` does (edge order, orientation, lengths)."""
    pair = built.ends
    lo, hi = pair.min(axis=1), pair.max(axis=1)
    o = np.lexsort((hi, lo))
    if directed:
        # stored along (a, b); geometry ends set to the nodes' coordinates, then measured
        geoms = coords.lines(built.seqs[o], rev[o])
        pts = shapely.get_coordinates(geoms)
        n_pts = shapely.get_num_coordinates(geoms)
        last = np.cumsum(n_pts) - 1
        pts[last - n_pts + 1] = built.xy[pair[o, 0]]
        pts[last] = built.xy[pair[o, 1]]
        geoms = shapely.linestrings(pts, indices=np.repeat(np.arange(len(o)), n_pts))
        data = _stored_direction(rows_of(built.arcs[o]), built.against[o])
        for d, one in zip(data, built.oneway[o].tolist(), strict=True):
            d["oneway"] = bool(one)
        return Network.from_arrays(
            built.xy, pair[o], geometry=geoms, node_ids=built.node_ids,
            edge_data=pd.DataFrame(data, index=pd.RangeIndex(len(data))) if any(data) else None,
            oneway=built.oneway[o], **kw,
        )  # fmt: skip
    # from_networkx measures each geometry as stored, then orients it from its lower node index
    length = shapely.length(coords.lines(built.seqs[o], rev[o]))
    c0, c1 = coords.ends(built.seqs[o])
    c0, c1 = np.where(rev[o][:, None], c1, c0), np.where(rev[o][:, None], c0, c1)
    forward = np.hypot(*(c0 - built.xy[lo[o]]).T) + np.hypot(*(c1 - built.xy[hi[o]]).T)
    backward = np.hypot(*(c0 - built.xy[hi[o]]).T) + np.hypot(*(c1 - built.xy[lo[o]]).T)
    geoms = coords.lines(built.seqs[o], rev[o] ^ (backward < forward))
    data = _stored_direction(rows_of(built.arcs[o]), built.against[o] ^ (pair[o, 0] > pair[o, 1]))
    return Network.from_arrays(
        built.xy, np.column_stack([lo[o], hi[o]]), length=length, geometry=geoms,
        node_ids=built.node_ids,
        edge_data=pd.DataFrame(data, index=pd.RangeIndex(len(data))) if any(data) else None,
        **kw,
    )  # fmt: skip


def _stored_direction(rows: list[dict[str, Any]], against: np.ndarray) -> list[dict[str, Any]]:
    """Give each edge the attributes of its arc as stored (``oopgis.network._along``).

    osmnx's ``reversed`` is negated where the source arc runs the other way.
    """
    for d, turn in zip(rows, against.tolist(), strict=True):
        if turn and "reversed" in d:
            v = d["reversed"]
            d["reversed"] = list({not bool(x) for x in v}) if isinstance(v, list) else not v
    return rows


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
    return net if speeds is None else _travel_times(net)


def _speeds(attrs: _Attributes, order: np.ndarray) -> np.ndarray:
    """Run osmnx ``add_edge_speeds`` (default options) over the arcs of ``G.edges`` (``order``).

    Returns the speed in km/h of every arc (by arc index).
    """
    from osmnx.routing import _clean_maxspeed, _collapse_multiple_maxspeed_values

    rows = []
    for e in order.tolist():
        d = attrs.of(e)
        rows.append({k: d[k] for k in ("highway", "maxspeed") if k in d})
    edges = pd.DataFrame(rows)
    if "highway" not in edges.columns:
        msg = "no highway tags for travel times"
        raise Unsupported(msg)
    edges["highway"] = edges["highway"].map(lambda x: x[0] if isinstance(x, list) else x)
    if "maxspeed" in edges.columns:
        edges["maxspeed"] = edges["maxspeed"].apply(_collapse_multiple_maxspeed_values,
                                                    agg=np.mean)  # fmt: skip
        edges["speed_kph"] = edges["maxspeed"].astype(str).map(_clean_maxspeed).astype(float)
    else:
        edges["speed_kph"] = None
    avg = pd.Series(dtype=float)
    for hwy, group in edges.groupby("highway"):
        avg.loc[hwy] = np.mean(group["speed_kph"])
    avg = avg.fillna(np.nan).fillna(np.mean(avg))
    kph = edges[["highway", "speed_kph"]].set_index("highway").iloc[:, 0].fillna(avg)
    if pd.isna(kph).all():
        msg = "no maxspeed tags for travel times"
        raise Unsupported(msg)
    out = np.full(len(attrs.g.u), np.nan)
    out[order] = kph.to_numpy(dtype=np.float64, na_value=np.nan)
    return out


def _travel_times(net: Network) -> Network:
    """``oopgis.network``'s travel times: length (m) over ``speed_kph``, in seconds."""
    import dataclasses

    assert net.edge_data is not None  # speed_kph added above
    kph = pd.to_numeric(net.edge_data["speed_kph"], errors="coerce").to_numpy(np.float64)
    if not (np.isfinite(kph).all() and (kph > 0).all()):
        bad = int((~(np.isfinite(kph) & (kph > 0))).sum())
        msg = (
            f"{bad} edges of network {net.name!r} have no speed (speed_kph) for travel times "
            "(ways without a highway type?): choose a network type (e.g. drive) or add "
            "speeds first (osmnx.add_edge_speeds(G, hwy_speeds=..., fallback=...))"
        )
        raise NetworkError(msg)
    return dataclasses.replace(
        net, length=net.length / (kph / 3.6), weight="travel_time", unit="s", heuristic="none"
    )
