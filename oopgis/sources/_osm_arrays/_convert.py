"""From the simplified graph to a projected Network: UTM, attributes, shapes, edges."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import pyproj
import shapely
import shapely.ops

from ...network import Network
from ...network.graphs import merged_values
from ._extract import _Extract
from ._graph import _Arcs, _edges_order, _first_occurrence, _Graph, _ptr, _ranges
from ._rules import Unsupported, _Settings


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
    merges those of the arcs along it: one value, or the distinct values (osmnx's
    ``list(set(values))``) in :func:`~oopgis.network.graphs.merged_values` order, the same
    in every run.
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
                # one order whatever the hash seed (osmnx's list(set(...)) order is not)
                d[k] = vals[0] if len(uniq) == 1 else merged_values(uniq)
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
