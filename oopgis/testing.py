"""A pure-Python reference implementation of Reset Disambiguation (RD): the tests' oracle.

This module imports nothing else of oopgis and shares no code with it (a test checks that). It
exists so that the tests and the benchmarks can compare the fast implementation
(:func:`oopgis.policies.reset_disambiguation`) against an independent, obviously-correct one,
as ``numpy.testing`` serves numpy. Speed is irrelevant here; every step is written out plainly:

* The incidence (which disk meets which edge) is computed by brute force, every edge against
  every disk, with the closed point-segment test ``d2 <= r * r``.
* Every shortest-path query builds a fresh :class:`networkx.Graph` holding only the usable
  edges, weighted by the current RD weights, and runs Dijkstra on it.
* Every query also checks whether its least-weight path is unique (see
  :func:`_query_is_unique`); the caller uses that flag to skip instances on which two correct
  implementations could legitimately break a tie differently.

RD as implemented here
----------------------
``w(e) = len(e) + penalty_factor * sum(c(x) / (1 - p(x)))`` over the unresolved obstacles ``x``
meeting ``e`` (summed in ascending obstacle id); ``w(e) = inf`` if an obstacle known to be true
meets ``e``, or an unresolved obstacle with ``p(x) == 1`` meets it.

Starting at ``u = s``: plan a least-weight ``u -> t`` path; if there is none, stop
("unreachable"). Walk it edge by edge; before traversing an edge ``a -> b`` that meets an
unresolved obstacle, disambiguate the one the edge enters first when travelling from ``a``
(ties by smaller id), pay its cost, record the event, and replan from ``a``. Otherwise traverse
the edge. Stop ("reached") at ``t``.

Variants (keyword options; the defaults are the rules above):

* ``penalty_mode="crossing"``: the term of obstacle ``x`` on edge ``e`` is multiplied by
  ``k``, the number of the edge's two end points strictly outside the closed disk
  (``(px - cx)**2 + (py - cy)**2 > r * r``); a ``p(x) == 1`` obstacle still makes ``w = inf``.
* ``disambiguate_at="contact"``: when the disambiguated obstacle is true, ``2 * delta`` is
  added to the length walked before the event is recorded, ``delta`` being its entry distance
  from ``a`` along the edge; a false one adds nothing.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np

__all__ = [
    "TIE_RTOL",
    "brute_force_incidence",
    "entry_distance",
    "reference_rd",
    "segment_meets_disk",
]


#: Relative tolerance under which two path weights are considered tied.
TIE_RTOL = 1e-9


# -- geometry -------------------------------------------------------------------------------------
def _floats(a, b, c, r) -> tuple[float, float, float, float, float, float, float]:
    """Return ``a``, ``b``, ``c`` (points) and ``r`` as the plain floats the geometry uses."""
    return float(a[0]), float(a[1]), float(b[0]), float(b[1]), float(c[0]), float(c[1]), float(r)


def segment_meets_disk(a, b, c, r) -> bool:
    """Tell whether the closed disk (centre ``c``, radius ``r``) meets the segment ``a``--``b``.

    Exactly: ``t_ = clamp(((c - a) . (b - a)) / |b - a|^2, 0, 1)``, ``q = a + t_ (b - a)``,
    ``d2 = |c - q|^2``; the disk meets the segment iff ``d2 <= r * r``.
    """
    ax, ay, bx, by, cx, cy, r = _floats(a, b, c, r)
    dx, dy = bx - ax, by - ay
    seg2 = dx * dx + dy * dy
    if seg2 == 0.0:
        t_ = 0.0
    else:
        t_ = ((cx - ax) * dx + (cy - ay) * dy) / seg2
        t_ = min(max(t_, 0.0), 1.0)
    qx, qy = ax + t_ * dx, ay + t_ * dy
    d2 = (cx - qx) ** 2 + (cy - qy) ** 2
    return d2 <= r * r


def entry_distance(a, b, c, r) -> float:
    """Distance along the segment from ``a`` (towards ``b``) to the first point of the disk.

    0 if ``a`` lies in the closed disk; otherwise ``proj - sqrt(r^2 - perp^2)`` where ``proj``
    is the projection of ``c - a`` on the unit direction ``(b - a) / |b - a|`` and ``perp^2``
    the squared distance from ``c`` to the line. Only meaningful when the disk meets the
    segment (the caller checks that first).
    """
    ax, ay, bx, by, cx, cy, r = _floats(a, b, c, r)
    acx, acy = cx - ax, cy - ay
    ac2 = acx * acx + acy * acy
    if ac2 <= r * r:
        return 0.0
    dx, dy = bx - ax, by - ay
    seg = math.hypot(dx, dy)
    ux, uy = dx / seg, dy / seg
    proj = acx * ux + acy * uy
    perp2 = max(ac2 - proj * proj, 0.0)
    return proj - math.sqrt(max(r * r - perp2, 0.0))


def brute_force_incidence(xy, edges, centers, radii) -> list[list[int]]:
    """For each edge, the ascending list of obstacle ids whose closed disk meets it."""
    meets = []
    for u, v in edges:
        hit = []
        for x in range(len(centers)):
            if segment_meets_disk(xy[u], xy[v], centers[x], radii[x]):
                hit.append(x)
        meets.append(hit)
    return meets


# -- shortest paths ----------------------------------------------------------------------------
def _ends_outside(a, b, c, r) -> int:
    """Count the end points ``a``, ``b`` of a segment strictly outside the closed disk."""
    k = 0
    for px, py in (a, b):
        dx, dy = float(px) - float(c[0]), float(py) - float(c[1])
        if dx * dx + dy * dy > float(r) * float(r):
            k += 1
    return k


def _edge_weight(e, length, meets, state, p, cost, penalty_factor, mult=None) -> float:
    """Return the current RD weight of edge ``e`` (``inf`` when unusable).

    ``state[x]`` is ``None`` (unresolved), ``True`` (known true) or ``False`` (known false).
    ``mult``, when given, maps ``(e, x)`` to the crossing-mode multiplier of the term.
    """
    penalty = 0.0
    for x in meets[e]:  # ascending obstacle id
        if state[x] is True:
            return math.inf
        if state[x] is None:
            if p[x] >= 1.0:
                return math.inf  # certain obstacle: treated as blocked without sensing
            term = cost[x] / (1.0 - p[x])
            penalty += term if mult is None else mult[(e, x)] * term
    return length[e] + penalty_factor * penalty


def _build_graph(n_nodes, edges, weights) -> nx.Graph:
    """Return a fresh networkx graph with every node and only the edges of finite weight."""
    G = nx.Graph()
    G.add_nodes_from(range(n_nodes))
    for (u, v), w in zip(edges, weights, strict=True):
        if math.isfinite(w):
            G.add_edge(u, v, weight=w)
    return G


def _query_is_unique(G, path, dist_from_u, dist_to_t) -> bool:
    """Tell whether ``path`` is the only least-weight ``u -> t`` path of ``G`` (to ``TIE_RTOL``).

    With ``D* = dist_from_u[t]`` and ``tol = TIE_RTOL * max(1, D*)``:

    * a node ``x`` lies on some least-weight path iff ``dist_from_u[x] + dist_to_t[x] <= D*``;
    * an edge ``(x, y)`` lies on some least-weight path iff, in one of its orientations,
      ``dist_from_u[x] + w(x, y) + dist_to_t[y] <= D*``.

    The path is unique iff the "tight" nodes (within ``tol``) are exactly the path's nodes AND
    the tight edges are exactly the path's edges. (All weights are > 0 here, so least-weight
    paths are simple.) The node test alone would miss a tie between a path and a shortcut
    that skips one of its vertices (``w(x, z) == w(x, y) + w(y, z)``); the edge test covers
    that. Counting near-ties (within ``tol``) as ties is deliberately conservative: such
    instances are simply not compared, since floating-point summation order may break them
    either way.
    """
    d_star = dist_from_u[path[-1]]
    tol = TIE_RTOL * max(1.0, d_star)
    tight_nodes = [
        x
        for x in G.nodes
        if x in dist_from_u and x in dist_to_t and dist_from_u[x] + dist_to_t[x] <= d_star + tol
    ]
    if len(tight_nodes) != len(path):
        return False
    n_tight_edges = 0
    for x, y, data in G.edges(data=True):
        if x not in dist_from_u or y not in dist_from_u:
            continue
        w = data["weight"]
        forward = dist_from_u[x] + w + dist_to_t[y] <= d_star + tol
        backward = dist_from_u[y] + w + dist_to_t[x] <= d_star + tol
        if forward or backward:
            n_tight_edges += 1
    return n_tight_edges == len(path) - 1


def _shortest_path(n_nodes, edges, weights, u, t):
    """Least-weight ``u -> t`` path (node list, or ``None``) and whether it is unique."""
    G = _build_graph(n_nodes, edges, weights)
    dist_from_u, paths = nx.single_source_dijkstra(G, u, weight="weight")
    if t not in dist_from_u:
        return None, True
    dist_to_t = nx.single_source_dijkstra_path_length(G, t, weight="weight")  # undirected
    path = [int(x) for x in paths[t]]
    return path, _query_is_unique(G, path, dist_from_u, dist_to_t)


# -- the policy ---------------------------------------------------------------------------------
# mirrors the RD kernel's arguments (oopgis.policies.rd), so the oracle runs the same inputs
def reference_rd(  # noqa: C901 - written out plainly on purpose
    xy,
    edges,
    centers,
    radii,
    truth,
    p,
    cost,
    s,
    t,
    *,
    penalty_factor=0.5,
    penalty_mode="edge",
    disambiguate_at="vertex",
) -> dict:
    """Run Reset Disambiguation from ``s`` to ``t``; see the module docstring for the rules.

    Parameters
    ----------
    xy : array_like
        ``(N, 2)`` node coordinates.
    edges : array_like
        ``(E, 2)`` undirected edges ``(u, v)``, straight segments, each node pair at most once.
    centers, radii, truth, p, cost : array_like
        The ``k`` disk obstacles: centres ``(k, 2)``, radii, true status, sensor marks in
        ``[0, 1]`` and disambiguation costs.
    s, t : int
        Source and target node indices.
    penalty_factor : float
        Multiplier of the ``c(x) / (1 - p(x))`` penalty.
    penalty_mode : {"edge", "crossing"}
        Every edge meeting the disk pays the term, or the term times the number of the edge's
        ends outside the disk.
    disambiguate_at : {"vertex", "contact"}
        Sense at ``a``, or at the disk's first point on the edge (a true disk adds twice the
        entry distance to the length).

    Returns
    -------
    dict
        ``status``, ``cost``, ``length``, ``disambiguation_cost``, ``n_disambiguations``,
        ``replans``, ``walk`` (list of int), ``events`` (list of ``(vertex, obstacle, outcome,
        cost, cumulative)``) and ``unique`` (every shortest-path query had a unique answer).
    """
    xy = [(float(px), float(py)) for px, py in np.asarray(xy, dtype=float).reshape(-1, 2)]
    edges = [(int(u), int(v)) for u, v in np.asarray(edges, dtype=int).reshape(-1, 2)]
    centers = [(float(cx), float(cy)) for cx, cy in np.asarray(centers, dtype=float).reshape(-1, 2)]
    radii = [float(r) for r in np.asarray(radii, dtype=float).reshape(-1)]
    truth = [bool(b) for b in np.asarray(truth).reshape(-1)]
    p = [float(v) for v in np.asarray(p, dtype=float).reshape(-1)]
    cost = [float(v) for v in np.asarray(cost, dtype=float).reshape(-1)]
    s, t = int(s), int(t)
    assert penalty_mode in ("edge", "crossing"), penalty_mode
    assert disambiguate_at in ("vertex", "contact"), disambiguate_at
    n_nodes = len(xy)
    k = len(centers)
    assert len(radii) == len(truth) == len(p) == len(cost) == k

    pairs = [(min(u, v), max(u, v)) for u, v in edges]
    assert all(u != v for u, v in pairs), "self-loops are not supported by the reference"
    assert len(set(pairs)) == len(pairs), "parallel edges are not supported by the reference"

    length = [math.hypot(xy[v][0] - xy[u][0], xy[v][1] - xy[u][1]) for u, v in edges]
    meets = brute_force_incidence(xy, edges, centers, radii)
    mult = None
    if penalty_mode == "crossing":
        mult = {
            (e, x): _ends_outside(xy[u], xy[v], centers[x], radii[x])
            for e, (u, v) in enumerate(edges)
            for x in meets[e]
        }
    edge_id = {}
    for e, (u, v) in enumerate(edges):
        edge_id[(u, v)] = e
        edge_id[(v, u)] = e

    state = [None] * k  # None: unresolved, True / False: disambiguated with that outcome
    u = s
    walk = [s]
    L = 0.0
    D = 0.0
    events = []
    n_queries = 0
    unique = True
    status = None

    while status is None:
        if u == t:
            status = "reached"
            break
        weights = [
            _edge_weight(e, length, meets, state, p, cost, penalty_factor, mult)
            for e in range(len(edges))
        ]
        path, path_unique = _shortest_path(n_nodes, edges, weights, u, t)
        n_queries += 1
        unique = unique and path_unique
        if path is None:
            status = "unreachable"
            break
        # Walk the plan until it reaches t or a disambiguation forces a reset.
        for a, b in zip(path[:-1], path[1:], strict=True):
            e = edge_id[(a, b)]
            unresolved = [x for x in meets[e] if state[x] is None]
            if unresolved:
                entries = [
                    (entry_distance(xy[a], xy[b], centers[x], radii[x]), x) for x in unresolved
                ]
                delta, x = min(entries)  # first disk entered from a; ties by smaller id
                D += cost[x]
                state[x] = truth[x]
                if disambiguate_at == "contact" and truth[x]:
                    L += 2.0 * delta  # walked to the disk and back to a
                events.append((a, x, truth[x], cost[x], L + D))
                u = a
                break  # reset: replan from a
            L += length[e]
            walk.append(b)
            u = b

    return {
        "status": status,
        "cost": L + D,
        "length": L,
        "disambiguation_cost": D,
        "n_disambiguations": len(events),
        "replans": max(n_queries - 1, 0),
        "walk": walk,
        "events": events,
        "unique": unique,
    }
