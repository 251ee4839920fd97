"""osmnx's graph on arrays: arcs, components, simplification, in osmnx's orders."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from ._extract import _Extract
from ._rules import (
    _ONEWAY_VALUES,
    _REVERSED_VALUES,
    Unsupported,
    _keep,
    _parse_filter,
    _Settings,
)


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
