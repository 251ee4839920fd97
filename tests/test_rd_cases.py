"""Reset Disambiguation on hand-computed cases, its baselines, Traversal invariants and errors.

Every expected number is worked out in the comments (penalty q = factor · c / (1 − p) per
unresolved disk meeting an edge). Where a later shortest path has an exact tie, the test accepts
each tied walk and checks the cost, which is the same for all of them. Random instances are
checked against networkx (clairvoyant) and against invariants every traversal must satisfy.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
import shapely

import oopgis as og
from oopgis.errors import InvalidParameterError, NetworkError, ObstacleError

SQRT2 = math.sqrt(2.0)


def disks(*rows) -> og.ObstacleField:
    """rows of (cx, cy, r, truth, p, cost)."""
    a = np.array(rows, dtype=float).reshape(-1, 6)
    return og.ObstacleField(a[:, :2], a[:, 2], a[:, 3].astype(bool), a[:, 4], a[:, 5])


def node(net: og.Network, x: float, y: float) -> int:
    i, d = net.nearest_node(x, y)
    assert d == 0.0
    return i


_MEMO: dict = {}


def _memo(key: tuple, objects: tuple, make):
    """Cache ``make()`` per identity of ``objects`` (kept alive in the cache)."""
    hit = _MEMO.get(key)
    if hit is None:
        hit = _MEMO[key] = (objects, make())
    return hit[1]


def brute_meets(net: og.Network, field: og.ObstacleField) -> np.ndarray:
    """(E, k) bool: closed disk meets straight edge (clamped projection distance)."""
    return _memo(("meets", id(net), id(field)), (net, field), lambda: _brute_meets(net, field))


def _brute_meets(net: og.Network, field: og.ObstacleField) -> np.ndarray:
    a, b = net.xy[net.edges[:, 0]], net.xy[net.edges[:, 1]]
    d = b - a
    ll = (d * d).sum(axis=1)
    out = np.zeros((net.n_edges, len(field)), dtype=bool)
    for o in range(len(field)):
        c, r = field.centers[o], field.radius[o]
        t = np.clip(((c - a) * d).sum(axis=1) / ll, 0.0, 1.0)
        q = a + t[:, None] * d - c
        out[:, o] = (q * q).sum(axis=1) <= r * r
    return out


def nx_graph(net: og.Network) -> nx.Graph:
    """The network as a networkx graph built here (edge attribute ``edge``: the edge id)."""

    def make():
        G = nx.Graph()
        G.add_nodes_from(range(net.n_nodes))
        for e, (a, b) in enumerate(net.edges.tolist()):
            G.add_edge(a, b, length=float(net.length[e]), edge=e)
        return G

    return _memo(("graph", id(net)), (net,), make)


def nx_distance(net: og.Network, s: int, t: int, drop: np.ndarray | None = None) -> float:
    """networkx Dijkstra s→t without the edges flagged in ``drop`` (inf when disconnected)."""
    G = nx_graph(net)
    if drop is None:
        drop = np.zeros(net.n_edges, dtype=bool)

    def weight(u, v, d):
        return None if drop[d["edge"]] else d["length"]

    try:
        return nx.dijkstra_path_length(G, s, t, weight=weight)
    except nx.NetworkXNoPath:
        return math.inf


def edge_index(net: og.Network) -> dict[tuple[int, int], int]:
    """(a, b) and (b, a) -> edge id."""

    def make():
        out = {}
        for e, (a, b) in enumerate(net.edges.tolist()):
            out[(a, b)] = out[(b, a)] = e
        return out

    return _memo(("edges", id(net)), (net,), make)


def check_traversal(tr: og.Traversal, net: og.Network, field: og.ObstacleField) -> None:
    """Invariants of every traversal."""
    walk = tr.walk.tolist()
    assert walk[0] == tr.source
    if tr.status == "reached":
        assert walk[-1] == tr.target
    else:
        assert tr.status == "unreachable"
    edge_of = edge_index(net)
    walked = 0.0
    for a, b in zip(walk[:-1], walk[1:], strict=True):
        assert (a, b) in edge_of, f"{a} and {b} are not adjacent"
        walked += net.length[edge_of[(a, b)]]
    assert tr.length == pytest.approx(walked, rel=1e-12, abs=1e-12)
    assert tr.cost == tr.length + tr.disambiguation_cost
    assert tr.n_disambiguations == len(tr.event_obstacle)
    assert tr.disambiguation_cost == pytest.approx(float(np.sum(tr.event_cost)), abs=1e-12)
    np.testing.assert_array_equal(tr.event_cost, field.cost[tr.event_obstacle])
    np.testing.assert_array_equal(tr.event_true, field.truth[tr.event_obstacle])
    assert len(set(tr.event_obstacle.tolist())) == tr.n_disambiguations  # each at most once
    assert (field.p[tr.event_obstacle] < 1).all()  # p = 1 disks are never sensed
    np.testing.assert_array_equal(tr.walk[tr.event_step], tr.event_vertex)
    assert (np.diff(tr.event_step) >= 0).all()
    if tr.n_disambiguations:
        assert (np.diff(tr.event_cumulative) > 0).all() or (tr.event_cost == 0).any()
        assert (np.diff(tr.event_cumulative) >= 0).all()
        # cumulative = length walked up to the event + costs paid so far
        prefix = np.concatenate([[0.0], np.cumsum(
            [net.length[edge_of[(a, b)]] for a, b in zip(walk[:-1], walk[1:], strict=True)]
        )])  # fmt: skip
        expected = prefix[tr.event_step] + np.cumsum(tr.event_cost)
        np.testing.assert_allclose(tr.event_cumulative, expected, rtol=1e-12, atol=1e-12)
        assert tr.event_cumulative[-1] <= tr.cost + 1e-12
    # one replan (reset) per disambiguation
    assert tr.replans == tr.n_disambiguations
    # legs: start at 0, increase, and concatenate (sharing end points) back into the walk
    legs = tr.legs()
    if len(tr.leg_starts) == 0:  # no plan was ever walked
        assert walk == [tr.source] and tr.length == 0.0
    else:
        assert tr.leg_starts[0] == 0 and (np.diff(tr.leg_starts) > 0).all()
        joined = list(legs[0])
        for leg in legs[1:]:
            assert leg[0] == joined[-1]
            joined.extend(leg[1:].tolist())
        assert joined == walk
    if len(field) and net.straight:
        meets = brute_meets(net, field)
        resolved_false_at = {
            int(o): int(s)
            for o, s, t in zip(tr.event_obstacle, tr.event_step, tr.event_true, strict=True)
            if not t
        }
        for i, (a, b) in enumerate(zip(walk[:-1], walk[1:], strict=True)):
            met = np.flatnonzero(meets[edge_of[(a, b)]])
            # no policy ever walks through a true disk
            assert not field.truth[met].any(), f"walked {a}->{b} through a true disk"
            if tr.policy != "clairvoyant":
                # RD senses every disk an edge meets (false) before walking it
                for o in met.tolist():
                    assert o in resolved_false_at, f"walked {a}->{b} through unresolved disk {o}"
                    assert resolved_false_at[o] <= i
    s = tr.summary()
    assert s["cost"] == tr.cost and s["status"] == tr.status
    assert s["n_disambiguations"] == tr.n_disambiguations and s["replans"] == tr.replans


# -- (a) a false disk: detour when expensive, entered when cheap ----------------------------------
# lattice(2, 3): nodes j*2+i, i.e. 0 (0,0) 1 (1,0) 2 (0,1) 3 (1,1) 4 (0,2) 5 (1,2).
# s = 4 (0,2), t = 0 (0,0). A disk at (0, 0.5), r = 0.1 meets only the edge 2–0 (every other
# edge is at least 0.354 away). Straight path 4→2→0: ℓ = 2 plus q. The best detour avoiding
# 2–0 is 4→3→0 (two diagonals): 2√2 ≈ 2.828 (4→2→1→0 and 4→3→1→0 cost 2 + √2).
def test_false_disk_expensive_forces_detour():
    net = og.lattice(2, 3)
    # c = 5, p = 0.25: q = 0.5 · 5 / 0.75 = 3.333; 5.333 > 2.828 → detour, never sensed
    f = disks((0, 0.5, 0.1, 0, 0.25, 5.0))
    tr = og.reset_disambiguation(net, f, 4, 0)
    assert tr.status == "reached"
    assert tr.walk.tolist() == [4, 3, 0]
    assert tr.n_disambiguations == 0 and tr.replans == 0
    assert tr.cost == pytest.approx(2 * SQRT2, rel=1e-15)
    check_traversal(tr, net, f)


def test_false_disk_cheap_is_entered():
    net = og.lattice(2, 3)
    # c = 0.5, p = 0.25: q = 0.5 · 0.5 / 0.75 = 0.333; 2.333 < 2.828 → straight; at node 2,
    # before edge 2–0, sense the disk (pay 0.5, false), replan 2→0. C = 2 + 0.5 = 2.5
    f = disks((0, 0.5, 0.1, 0, 0.25, 0.5))
    tr = og.reset_disambiguation(net, f, 4, 0)
    assert tr.status == "reached"
    assert tr.walk.tolist() == [4, 2, 0]
    assert tr.cost == pytest.approx(2.5, rel=1e-15)
    assert tr.length == 2.0 and tr.disambiguation_cost == 0.5
    assert tr.event_vertex.tolist() == [2] and tr.event_step.tolist() == [1]
    assert tr.event_obstacle.tolist() == [0] and tr.event_true.tolist() == [False]
    assert tr.event_cumulative.tolist() == [1.5]  # 1 walked + 0.5 paid
    assert tr.replans == 1
    assert [leg.tolist() for leg in tr.legs()] == [[4, 2], [2, 0]]
    check_traversal(tr, net, f)


def test_penalty_factor_switches_the_decision():
    net = og.lattice(2, 3)
    f = disks((0, 0.5, 0.1, 0, 0.25, 5.0))
    # factor 0.1: q = 0.1 · 5 / 0.75 = 0.667; 2.667 < 2.828 → straight, pay 5: C = 7
    tr = og.reset_disambiguation(net, f, 4, 0, penalty_factor=0.1)
    assert tr.walk.tolist() == [4, 2, 0] and tr.cost == pytest.approx(7.0, rel=1e-15)
    # factor 0.2: q = 1.333; 3.333 > 2.828 → detour, C = 2√2
    tr = og.reset_disambiguation(net, f, 4, 0, penalty_factor=0.2)
    assert tr.walk.tolist() == [4, 3, 0] and tr.cost == pytest.approx(2 * SQRT2, rel=1e-15)


# -- (b) a true disk blocks the straight path -----------------------------------------------------
def test_true_disk_small_lattice():
    net = og.lattice(2, 3)
    # as the cheap case, but the disk is true: walk 4→2 (1), pay 0.5 at node 2; 2–0 is now
    # blocked; from 2 both 2→1→0 and 2→3→0 cost √2 + 1 (a tie). C = 1 + 0.5 + 1 + √2
    f = disks((0, 0.5, 0.1, 1, 0.25, 0.5))
    tr = og.reset_disambiguation(net, f, 4, 0)
    assert tr.status == "reached"
    assert tr.walk.tolist() in ([4, 2, 1, 0], [4, 2, 3, 0])
    assert tr.cost == pytest.approx(2.5 + SQRT2, rel=1e-15)
    assert tr.event_vertex.tolist() == [2] and tr.event_true.tolist() == [True]
    check_traversal(tr, net, f)


def test_true_disk_seven_by_nine():
    net = og.lattice(7, 9)
    s, t = node(net, 3, 8), node(net, 3, 0)
    # disk (3, 4), r = 0.5 meets exactly the 8 edges at node (3, 4) (others ≥ 0.707 away).
    # c = 0.2, p = 0.5: q = 0.5 · 0.2 / 0.5 = 0.2; straight 8 + 2q = 8.4 < detour 8 − 2 + 2√2 =
    # 8.83 → walk (3,8)→(3,5) (3 m), sense at (3,5) before (3,5)–(3,4): pay 0.2, true.
    # From (3,5) the rest is 2√2 + 3 (via (2,4) or (4,4)). C = 3 + 0.2 + 3 + 2√2
    f = disks((3, 4, 0.5, 1, 0.5, 0.2))
    tr = og.reset_disambiguation(net, f, s, t)
    at = node(net, 3, 5)
    assert tr.status == "reached"
    assert tr.walk[:4].tolist() == [s, node(net, 3, 7), node(net, 3, 6), at]
    assert tr.event_vertex.tolist() == [at] and tr.event_step.tolist() == [3]
    assert tr.event_cumulative.tolist() == [pytest.approx(3.2, rel=1e-15)]
    assert tr.cost == pytest.approx(6.2 + 2 * SQRT2, rel=1e-14)
    # the part after the disambiguation is a shortest path with the blocked edges removed
    rest = nx_distance(net, at, t, brute_meets(net, f)[:, 0])
    assert tr.length == pytest.approx(3.0 + rest, rel=1e-14)
    assert node(net, 3, 4) not in tr.walk.tolist()
    check_traversal(tr, net, f)
    # more expensive sensing (c = 1, p = 0.1: q = 0.556, 8 + 1.11 > 8.83): detour unsensed
    f = disks((3, 4, 0.5, 1, 0.1, 1.0))
    tr = og.reset_disambiguation(net, f, s, t)
    assert tr.n_disambiguations == 0
    assert tr.cost == pytest.approx(6 + 2 * SQRT2, rel=1e-14)


def test_true_disk_on_the_paper_lattice():
    sc = og.paper_scenario()
    net = sc.network
    # one true disk r = 4.5 at (50, 50) with p = 0.2, c = 5: q = 0.5 · 5 / 0.8 = 3.125 on each
    # edge it meets (10 on the straight column, 31.25 in all), far more than going around it,
    # so RD's least-weight path avoids the disk and nothing is sensed (asserted): RD then
    # coincides with the clairvoyant, the networkx shortest path without the disk's edges.
    f = disks((50, 50, 4.5, 1, 0.2, 5.0))
    tr = og.reset_disambiguation(net, f, sc.source, sc.target)
    cl = og.clairvoyant(net, f, sc.source, sc.target)
    assert tr.n_disambiguations == 0
    want = nx_distance(net, sc.source, sc.target, brute_meets(net, f)[:, 0])
    assert tr.cost == pytest.approx(want, rel=1e-12)
    assert cl.cost == pytest.approx(want, rel=1e-12)
    assert 99.0 < want < 99.0 + 5.0
    check_traversal(tr, net, f)


# -- (c) two disks on one edge: resolved in entering order ----------------------------------------
# lattice(2, 1, spacing=10): one edge 0 (0,0) – 1 (10,0). Disk 0 at 7 (r 2): entered at 5 from
# node 0, at 1 from node 1. Disk 1 at 3 (r 1): entered at 2 from node 0, at 6 from node 1.
# Both false, c0 = 1, c1 = 2. The only path is the edge: sense both, then walk 10.
def test_two_disks_resolved_in_entering_order_forward():
    net = og.lattice(2, 1, spacing=10.0)
    f = disks((7, 0, 2, 0, 0.3, 1.0), (3, 0, 1, 0, 0.3, 2.0))
    tr = og.reset_disambiguation(net, f, 0, 1)
    assert tr.event_obstacle.tolist() == [1, 0]  # disk 1 first although its id is larger
    assert tr.event_vertex.tolist() == [0, 0]
    assert tr.event_cumulative.tolist() == [2.0, 3.0]
    assert tr.walk.tolist() == [0, 1] and tr.cost == 13.0
    assert tr.replans == 2
    check_traversal(tr, net, f)


def test_two_disks_resolved_in_entering_order_backward():
    net = og.lattice(2, 1, spacing=10.0)
    f = disks((7, 0, 2, 0, 0.3, 1.0), (3, 0, 1, 0, 0.3, 2.0))
    tr = og.reset_disambiguation(net, f, 1, 0)
    assert tr.event_obstacle.tolist() == [0, 1]
    assert tr.event_vertex.tolist() == [1, 1]
    assert tr.event_cumulative.tolist() == [1.0, 3.0]
    assert tr.walk.tolist() == [1, 0] and tr.cost == 13.0
    check_traversal(tr, net, f)


def test_first_entered_true_disk_stops_the_edge():
    net = og.lattice(2, 1, spacing=10.0)
    # disk 1 (entered first from 0) is true: the edge is blocked, disk 0 is never sensed
    f = disks((7, 0, 2, 0, 0.3, 1.0), (3, 0, 1, 1, 0.3, 2.0))
    tr = og.reset_disambiguation(net, f, 0, 1)
    assert tr.status == "unreachable"
    assert tr.event_obstacle.tolist() == [1]
    assert tr.walk.tolist() == [0] and tr.cost == 2.0 and tr.length == 0.0


def test_entry_ties_broken_by_smaller_id():
    net = og.lattice(2, 1, spacing=4.0)
    # both disks contain node 0 (entry distance 0 for both): the smaller id goes first
    f = disks((0.4, 0, 0.5, 0, 0.3, 2.0), (0.1, 0, 0.5, 0, 0.3, 1.0))
    tr = og.reset_disambiguation(net, f, 0, 1)
    assert tr.event_obstacle.tolist() == [0, 1]
    # from node 1 disk 0 is entered first (at 4 − 0.9 = 3.1 versus 3.4)
    tr = og.reset_disambiguation(net, f, 1, 0)
    assert tr.event_obstacle.tolist() == [0, 1]


def test_entering_order_follows_the_curved_geometry():
    # U-shaped edge (0,0) → (0,10) → (2,10) → (2,0), length 22. Disk 0 at (2, 1) r 0.5 is 2.2 m
    # from node 0 as the crow flies but 20.5 m along the edge; disk 1 at (1, 10) is 10.5 m along.
    line = shapely.LineString([(0, 0), (0, 10), (2, 10), (2, 0)])
    net = og.Network.from_arrays([[0.0, 0.0], [2.0, 0.0]], [[0, 1]], geometry=[line])
    f = disks((2, 1, 0.5, 0, 0.3, 1.0), (1, 10, 0.5, 0, 0.3, 2.0))
    fwd = og.reset_disambiguation(net, f, 0, 1)
    assert fwd.event_obstacle.tolist() == [1, 0]
    assert fwd.cost == 25.0
    bwd = og.reset_disambiguation(net, f, 1, 0)
    assert bwd.event_obstacle.tolist() == [0, 1]  # 0.5 m from node 1 versus 10.5 m
    assert bwd.cost == 25.0


# -- (d) unreachable target -----------------------------------------------------------------------
def test_wall_of_true_disks_makes_target_unreachable():
    # lattice(2, 5): node j*2+i. s = 8 (0,4), t = 0 (0,0). True disks r 0.3 at (0,2) [id 0] and
    # (1,2) [id 1]: each meets only the edges at its node, and every s–t path passes one of
    # them. p = 0.1, c = 1: q = 0.556.
    # Plan 1: straight 8→6→4→2→0, 4 + 2q = 5.11 (through (1,2): 4.83 + 2q). Walk 8→6 (1 m),
    #   sense disk 0 at 6 before 6–4: pay 1 (true). cumulative 2.
    # Plan 2 from 6: through (1,2), 6→5 first (3.83 + 2q, best); sense disk 1 at 6: pay 1
    #   (true). cumulative 3. Plan 3: no path → unreachable with C = 1 + 2 = 3.
    net = og.lattice(2, 5)
    f = disks((0, 2, 0.3, 1, 0.1, 1.0), (1, 2, 0.3, 1, 0.1, 1.0))
    tr = og.reset_disambiguation(net, f, 8, 0)
    assert tr.status == "unreachable"
    assert not tr.reached
    assert tr.walk.tolist() == [8, 6]
    assert tr.length == 1.0 and tr.disambiguation_cost == 2.0 and tr.cost == 3.0
    assert tr.n_disambiguations == 2
    assert tr.event_obstacle.tolist() == [0, 1]
    assert tr.event_vertex.tolist() == [6, 6]
    assert tr.event_true.tolist() == [True, True]
    assert tr.event_cumulative.tolist() == [2.0, 3.0]
    assert tr.replans == 2
    check_traversal(tr, net, f)
    assert og.clairvoyant(net, f, 8, 0).status == "unreachable"


def test_wall_on_a_wider_lattice_senses_every_wall_disk():
    # 9 x 9 lattice, a true disk r 0.3 on every node of row 4: every top–bottom path passes row 4,
    # so RD must sense all nine before giving up (and never walks through row 4)
    net = og.lattice(9, 9)
    f = disks(*[(x, 4, 0.3, 1, 0.1, 1.0) for x in range(9)])
    tr = og.reset_disambiguation(net, f, node(net, 4, 8), node(net, 4, 0))
    assert tr.status == "unreachable"
    assert tr.n_disambiguations == 9
    assert sorted(tr.event_obstacle.tolist()) == list(range(9))
    assert tr.disambiguation_cost == 9.0
    assert (net.xy[tr.walk, 1] >= 5).all()
    check_traversal(tr, net, f)


def test_disconnected_target():
    net = og.Network.from_arrays([[0.0, 0.0], [1.0, 0.0], [5.0, 5.0]], [[0, 1]])
    tr = og.reset_disambiguation(net, og.ObstacleField.empty(), 0, 2)
    assert tr.status == "unreachable"
    assert tr.walk.tolist() == [0] and tr.cost == 0.0 and tr.replans == 0


# -- (e) p = 1 ------------------------------------------------------------------------------------
def test_p_one_blocks_without_sensing():
    net = og.lattice(2, 3)
    # p = 1 makes q infinite: edge 2–0 is unusable although the disk is false and cheap
    f = disks((0, 0.5, 0.1, 0, 1.0, 0.01))
    tr = og.reset_disambiguation(net, f, 4, 0)
    assert tr.walk.tolist() == [4, 3, 0] and tr.n_disambiguations == 0
    assert tr.cost == pytest.approx(2 * SQRT2, rel=1e-15)
    # the clairvoyant knows it is false and goes straight
    assert og.clairvoyant(net, f, 4, 0).cost == 2.0
    # as the only way, it makes the target unreachable without a single disambiguation
    line = og.lattice(2, 1)
    tr = og.reset_disambiguation(line, disks((0.5, 0, 0.1, 0, 1.0, 0.01)), 0, 1)
    assert tr.status == "unreachable" and tr.n_disambiguations == 0 and tr.cost == 0.0
    assert og.optimistic(line, disks((0.5, 0, 0.1, 0, 1.0, 0.01)), 0, 1).status == "unreachable"


# -- (f) s == t -----------------------------------------------------------------------------------
def test_source_equals_target():
    sc = og.paper_scenario()
    f = disks((50, 100, 4.5, 1, 0.5, 5.0))  # even inside a true disk
    for policy in (og.reset_disambiguation, og.optimistic, og.clairvoyant):
        tr = policy(sc.network, f, sc.source, sc.source)
        assert tr.status == "reached"
        assert tr.cost == 0.0 and tr.length == 0.0
        assert tr.walk.tolist() == [sc.source]
        assert tr.n_disambiguations == 0 and tr.replans == 0


# -- (g) baselines on random instances ------------------------------------------------------------
def _random_instances(n: int):
    sc = og.paper_scenario()
    for seed in range(n):
        rng = np.random.default_rng([7, seed])
        n_t, n_f = (int(v) for v in rng.integers(0, 60, size=2))
        comp = og.Composition.independent(n_t, n_f)
        f = og.sample_field(sc.window, comp, rng, radius=float(rng.uniform(2, 6)))
        yield sc, f


@pytest.fixture(scope="module")
def random_runs():
    runs = []
    for sc, f in _random_instances(12):
        runs.append(
            (
                sc,
                f,
                og.reset_disambiguation(sc.network, f, sc.source, sc.target),
                og.optimistic(sc.network, f, sc.source, sc.target),
                og.clairvoyant(sc.network, f, sc.source, sc.target),
            )
        )
    return runs


def test_clairvoyant_is_networkx_without_true_disks(random_runs):
    for sc, f, _, _, cl in random_runs:
        net = sc.network
        blocked = brute_meets(net, f)[:, f.truth].any(axis=1)
        want = nx_distance(net, sc.source, sc.target, blocked)
        if math.isfinite(want):
            assert cl.status == "reached"
            assert cl.cost == pytest.approx(want, rel=1e-12)
        else:
            assert cl.status == "unreachable"
        assert cl.n_disambiguations == 0 and cl.disambiguation_cost == 0.0
        check_traversal(cl, net, f)


def test_clairvoyant_bounds_rd_and_optimistic(random_runs):
    n_events = 0
    for sc, f, rd, opt, cl in random_runs:
        assert rd.status == cl.status == opt.status  # a route avoiding true disks exists or not
        if cl.status == "reached":
            assert cl.cost <= rd.cost + 1e-9
            assert cl.cost <= opt.cost + 1e-9
            assert cl.length <= rd.length + 1e-9
        for tr in (rd, opt):
            check_traversal(tr, sc.network, f)
        n_events += rd.n_disambiguations
    assert n_events > 0  # the instances exercise disambiguation


def test_optimistic_is_rd_with_zero_penalty(random_runs):
    for sc, f, _, opt, _ in random_runs:
        rd0 = og.reset_disambiguation(sc.network, f, sc.source, sc.target, penalty_factor=0.0)
        assert opt.policy == "optimistic" and rd0.policy == "rd"
        for name in ("walk", "leg_starts", "event_step", "event_vertex", "event_obstacle",
                     "event_true", "event_cost", "event_cumulative"):  # fmt: skip
            np.testing.assert_array_equal(getattr(opt, name), getattr(rd0, name))
        assert (opt.cost, opt.length, opt.replans, opt.status) == (
            rd0.cost,
            rd0.length,
            rd0.replans,
            rd0.status,
        )


def test_precomputed_incidence_gives_the_same_traversal(random_runs):
    for sc, f, rd, _, _ in random_runs[:4]:
        for method in ("grid", "strtree"):
            inc = og.incidence(sc.network, f, method=method)
            again = og.reset_disambiguation(sc.network, f, sc.source, sc.target, incidence=inc)
            np.testing.assert_array_equal(again.walk, rd.walk)
            np.testing.assert_array_equal(again.event_obstacle, rd.event_obstacle)
            assert again.cost == rd.cost


def test_random_delaunay_instances_respect_invariants():
    from scipy.spatial import Delaunay

    for seed in range(10):
        rng = np.random.default_rng([8, seed])
        xy = rng.uniform(0, 10, size=(60, 2))
        pairs = set()
        for simplex in Delaunay(xy).simplices:
            for i, j in ((0, 1), (1, 2), (0, 2)):
                pairs.add((min(simplex[i], simplex[j]), max(simplex[i], simplex[j])))
        net = og.Network.from_arrays(xy, np.array(sorted(pairs)))
        k = 15
        f = og.ObstacleField(
            rng.uniform(0, 10, (k, 2)), rng.uniform(0.3, 1.2, k), rng.random(k) < 0.4,
            rng.uniform(0, 0.95, k), rng.uniform(0.1, 2.0, k),
        )  # fmt: skip
        s, t = (int(v) for v in rng.choice(60, 2, replace=False))
        rd = og.reset_disambiguation(net, f, s, t)
        cl = og.clairvoyant(net, f, s, t)
        check_traversal(rd, net, f)
        check_traversal(cl, net, f)
        assert rd.status == cl.status
        if cl.reached:
            assert cl.cost <= rd.cost + 1e-9


# -- bad input ------------------------------------------------------------------------------------
@pytest.mark.parametrize("bad", [-1, 9, 100, 1.0, True, "0", None])
def test_bad_source_or_target(bad):
    net = og.lattice(3)
    f = og.ObstacleField.empty()
    for policy in (og.reset_disambiguation, og.optimistic, og.clairvoyant):
        with pytest.raises(NetworkError, match="source"):
            policy(net, f, bad, 0)
        with pytest.raises(NetworkError, match="target"):
            policy(net, f, 0, bad)


@pytest.mark.parametrize("factor", [-0.1, -np.inf, np.inf, np.nan])
def test_bad_penalty_factor(factor):
    net = og.lattice(3)
    with pytest.raises(InvalidParameterError, match="penalty_factor"):
        og.reset_disambiguation(net, og.ObstacleField.empty(), 0, 8, penalty_factor=factor)


def test_bad_network_field_or_incidence():
    net = og.lattice(3)
    f = disks((1, 1, 0.5, 1, 0.5, 1.0))
    with pytest.raises(NetworkError, match="Network"):
        og.reset_disambiguation(nx.Graph(), f, 0, 8)
    with pytest.raises(ObstacleError, match="ObstacleField"):
        og.reset_disambiguation(net, {"centers": []}, 0, 8)
    other = og.incidence(net, og.ObstacleField.empty())
    with pytest.raises(InvalidParameterError, match="incidence"):
        og.reset_disambiguation(net, f, 0, 8, incidence=other)


def test_numpy_integer_endpoints_are_accepted():
    net = og.lattice(3)
    tr = og.reset_disambiguation(net, og.ObstacleField.empty(), np.int64(0), np.int32(8))
    assert tr.cost == pytest.approx(2 * SQRT2, rel=1e-15)
    assert isinstance(tr.source, int) and isinstance(tr.target, int)


# -- regressions ---------------------------------------------------------------------------------
def test_rd_never_walks_through_a_huge_true_disk():
    net = og.lattice(11)
    f = disks((5, 5, 1e19, 1, 0.5, 1.0))  # covers every edge
    tr = og.reset_disambiguation(net, f, node(net, 5, 10), node(net, 5, 0))
    # the first edge meets the disk: sense it at the source (true) and stop
    assert tr.status == "unreachable"
    assert tr.n_disambiguations == 1 and tr.walk.tolist() == [node(net, 5, 10)]
