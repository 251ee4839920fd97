"""Compare the fast Reset Disambiguation implementation with the pure-Python oracle.

The oracle is :func:`oopgis.testing.reference_rd` (networkx Dijkstra, brute-force incidence).
Random small instances (jittered 8-adjacency grids with deleted edges, Delaunay graphs, and
grids cut by a wall of disks) are drawn from fixed seeds; every instance on which each
shortest-path query of the oracle had a unique answer must give identical walks, events and
costs in both implementations.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
from scipy.spatial import Delaunay

from oopgis.network import Network
from oopgis.obstacles import ObstacleField
from oopgis.policies import reset_disambiguation
from oopgis.testing import reference_rd

SEED = 20240611
N_COMPARED = 300  # instances with a unique oracle run that must be compared
MAX_ATTEMPTS = 3000
RTOL = 1e-9
PENALTY = 0.5


# -- random instances ---------------------------------------------------------------------------
def _grid_graph(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Jittered nx-by-ny grid, spacing 1, 8-adjacency, 0-20 % of the edges deleted."""
    nx_, ny_ = (int(v) for v in rng.integers(5, 13, size=2))
    ii, jj = np.meshgrid(np.arange(nx_), np.arange(ny_), indexing="ij")
    xy = np.stack([ii.ravel(), jj.ravel()], axis=1).astype(float)
    xy += rng.uniform(-0.3, 0.3, size=xy.shape)

    def node(i: int, j: int) -> int:
        return i * ny_ + j

    edges = []
    for i in range(nx_):
        for j in range(ny_):
            for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
                a, b = i + di, j + dj
                if 0 <= a < nx_ and 0 <= b < ny_:
                    edges.append((node(i, j), node(a, b)))
    edges = np.array(edges, dtype=np.int64)
    keep = rng.random(len(edges)) >= rng.uniform(0.0, 0.2)
    return xy, edges[keep], nx_, ny_


def _delaunay_graph(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Delaunay triangulation of 15-80 uniform points (mean spacing about 1)."""
    n = int(rng.integers(15, 81))
    side = math.sqrt(n)
    xy = rng.uniform(0.0, side, size=(n, 2))
    tri = Delaunay(xy)
    pairs = set()
    for simplex in tri.simplices:
        for a, b in ((0, 1), (1, 2), (0, 2)):
            u, v = int(simplex[a]), int(simplex[b])
            pairs.add((min(u, v), max(u, v)))
    edges = np.array(sorted(pairs), dtype=np.int64)
    # Random orientation, so that edges are traversed against their stored direction too.
    flip = rng.random(len(edges)) < 0.5
    edges[flip] = edges[flip][:, ::-1]
    return xy, edges


def _random_disks(rng: np.random.Generator, xy: np.ndarray, k: int) -> dict:
    lo = xy.min(axis=0) - 0.5
    hi = xy.max(axis=0) + 0.5
    centers = rng.uniform(lo, hi, size=(k, 2))
    radii = rng.uniform(0.3, 1.6, size=k)
    truth = rng.random(k) < rng.uniform(0.1, 0.8)
    p = rng.uniform(0.0, 0.98, size=k)
    special = rng.random(k)
    p[special < 0.10] = 0.0
    p[special > 0.96] = 1.0
    cost = rng.uniform(0.1, 3.0, size=k)
    return {"centers": centers, "radii": radii, "truth": truth, "p": p, "cost": cost}


def _concat_disks(a: dict, b: dict) -> dict:
    return {key: np.concatenate([a[key], b[key]]) for key in a}


def make_instance(index: int) -> dict:
    """Draw instance ``index`` from ``np.random.default_rng([SEED, index])``."""
    rng = np.random.default_rng([SEED, index])
    kind = rng.choice(["grid", "delaunay", "wall"], p=[0.7, 0.15, 0.15])
    if kind == "delaunay":
        xy, edges = _delaunay_graph(rng)
        disks = _random_disks(rng, xy, int(rng.integers(0, 16)))
        s, t = (int(v) for v in rng.choice(len(xy), size=2, replace=False))
    elif kind == "grid":
        xy, edges, _, _ = _grid_graph(rng)
        disks = _random_disks(rng, xy, int(rng.integers(0, 16)))
        s, t = (int(v) for v in rng.choice(len(xy), size=2, replace=False))
    else:
        # A column of overlapping disks separating the left and right halves of a grid; mostly
        # true (so t often becomes unreachable), sometimes with one false gap.
        xy, edges, nx_, ny_ = _grid_graph(rng)
        col = nx_ / 2.0 - 0.5
        ys = np.arange(-1.0, ny_ + 1.0, 0.9)
        m = len(ys)
        wall = {
            "centers": np.stack([np.full(m, col), ys], axis=1) + rng.uniform(-0.1, 0.1, (m, 2)),
            "radii": rng.uniform(0.6, 0.8, size=m),
            "truth": np.ones(m, dtype=bool),
            "p": rng.uniform(0.0, 0.98, size=m),
            "cost": rng.uniform(0.1, 3.0, size=m),
        }
        if rng.random() < 0.4:
            wall["truth"][rng.integers(m)] = False
        extra = _random_disks(rng, xy, int(rng.integers(0, 6)))
        disks = _concat_disks(wall, extra)
        order = rng.permutation(len(disks["radii"]))  # mix the ids
        disks = {key: value[order] for key, value in disks.items()}
        left = np.flatnonzero(xy[:, 0] < col - 1.0)
        right = np.flatnonzero(xy[:, 0] > col + 1.0)
        s, t = int(rng.choice(left)), int(rng.choice(right))
        if rng.random() < 0.5:
            s, t = t, s
    return {"kind": str(kind), "xy": xy, "edges": edges, "s": s, "t": t, **disks}


def run_fast(inst: dict, penalty_factor: float = PENALTY):
    net = Network.from_arrays(inst["xy"], inst["edges"])
    field = ObstacleField(
        centers=inst["centers"].reshape(-1, 2),
        radius=inst["radii"],
        truth=inst["truth"],
        p=inst["p"],
        cost=inst["cost"],
    )
    return reset_disambiguation(net, field, inst["s"], inst["t"], penalty_factor=penalty_factor)


def run_reference(inst: dict, penalty_factor: float = PENALTY) -> dict:
    return reference_rd(
        inst["xy"],
        inst["edges"],
        inst["centers"].reshape(-1, 2),
        inst["radii"],
        inst["truth"],
        inst["p"],
        inst["cost"],
        inst["s"],
        inst["t"],
        penalty_factor=penalty_factor,
    )


def _close(a: float, b: float) -> bool:
    return math.isclose(float(a), float(b), rel_tol=RTOL, abs_tol=1e-12)


def compare(fast, ref: dict) -> list[str]:
    """Return the differences between a fast traversal and an oracle result (empty: equal)."""
    diffs = []
    if fast.status != ref["status"]:
        diffs.append(f"status {fast.status!r} != {ref['status']!r}")
    walk = [int(v) for v in np.asarray(fast.walk)]
    if walk != ref["walk"]:
        diffs.append(f"walk {walk} != {ref['walk']}")
    fast_events = [
        (int(v), int(x), bool(o))
        for v, x, o in zip(
            np.asarray(fast.event_vertex),
            np.asarray(fast.event_obstacle),
            np.asarray(fast.event_true),
            strict=True,
        )
    ]
    ref_events = [(v, x, o) for v, x, o, _, _ in ref["events"]]
    if fast_events != ref_events:
        diffs.append(f"events (vertex, obstacle, outcome) {fast_events} != {ref_events}")
    if int(fast.n_disambiguations) != ref["n_disambiguations"]:
        diffs.append(f"n_disambiguations {fast.n_disambiguations} != {ref['n_disambiguations']}")
    if int(fast.replans) != ref["replans"]:
        diffs.append(f"replans {fast.replans} != {ref['replans']}")
    for key in ("cost", "length", "disambiguation_cost"):
        if not _close(getattr(fast, key), ref[key]):
            diffs.append(f"{key} {float(getattr(fast, key))!r} != {ref[key]!r}")
    if fast_events == ref_events:
        for i, (_, _, _, c, cum) in enumerate(ref["events"]):
            if not _close(fast.event_cost[i], c):
                diffs.append(f"event {i} cost {float(fast.event_cost[i])!r} != {c!r}")
            if not _close(fast.event_cumulative[i], cum):
                diffs.append(f"event {i} cumulative {float(fast.event_cumulative[i])!r} != {cum!r}")
    return diffs


# -- the comparison -----------------------------------------------------------------------------
def test_fast_rd_matches_reference_on_random_instances():
    compared = 0
    with_events = 0
    unreachable = 0
    unreachable_after_events = 0
    failures = []
    attempts = 0
    while compared < N_COMPARED and attempts < MAX_ATTEMPTS:
        index = attempts
        attempts += 1
        inst = make_instance(index)
        ref = run_reference(inst)
        if not ref["unique"]:
            continue
        compared += 1
        with_events += ref["n_disambiguations"] > 0
        unreachable += ref["status"] == "unreachable"
        unreachable_after_events += ref["status"] == "unreachable" and ref["n_disambiguations"] > 0
        diffs = compare(run_fast(inst), ref)
        if diffs:
            failures.append(
                f"instance {index} (make_instance({index}), seed [{SEED}, {index}], "
                f"kind {inst['kind']}, s={inst['s']}, t={inst['t']}, "
                f"k={len(inst['radii'])}):\n    " + "\n    ".join(diffs)
            )
    assert compared >= N_COMPARED, (
        f"only {compared} of {attempts} instances had unique shortest paths (cap {MAX_ATTEMPTS})"
    )
    assert not failures, f"{len(failures)} of {compared} instances differ:\n" + "\n".join(
        failures[:10]
    )
    assert with_events >= 20, f"only {with_events} compared instances had a disambiguation"
    assert unreachable >= 5, f"only {unreachable} compared instances ended unreachable"
    assert unreachable_after_events >= 5, (
        f"only {unreachable_after_events} instances became unreachable through disambiguation"
    )


@pytest.mark.parametrize("penalty_factor", [0.0, 2.0])
def test_fast_rd_matches_reference_other_penalty_factors(penalty_factor):
    failures = []
    compared = 0
    for index in range(MAX_ATTEMPTS, MAX_ATTEMPTS + 60):
        inst = make_instance(index)
        ref = run_reference(inst, penalty_factor)
        if not ref["unique"]:
            continue
        compared += 1
        diffs = compare(run_fast(inst, penalty_factor), ref)
        if diffs:
            failures.append(f"instance {index} (seed [{SEED}, {index}]): " + "; ".join(diffs))
    assert compared >= 40
    assert not failures, "\n".join(failures[:10])


# -- sanity: no obstacles is a plain shortest path ---------------------------------------------
@pytest.mark.parametrize("index", range(20))
def test_no_obstacles_is_networkx_shortest_path(index):
    inst = make_instance(index)
    empty = np.zeros(0)
    inst.update(
        centers=np.zeros((0, 2)),
        radii=empty,
        truth=empty.astype(bool),
        p=empty,
        cost=empty,
    )
    G = nx.Graph()
    G.add_nodes_from(range(len(inst["xy"])))
    for u, v in inst["edges"]:
        G.add_edge(int(u), int(v), length=float(np.hypot(*(inst["xy"][v] - inst["xy"][u]))))
    fast = run_fast(inst)
    ref = run_reference(inst)
    assert fast.n_disambiguations == 0
    assert fast.replans == 0
    assert ref["n_disambiguations"] == 0
    if nx.has_path(G, inst["s"], inst["t"]):
        expected = nx.shortest_path_length(G, inst["s"], inst["t"], weight="length")
        assert fast.status == ref["status"] == "reached"
        assert fast.length == pytest.approx(expected, rel=RTOL)
        assert fast.cost == pytest.approx(expected, rel=RTOL)
        assert ref["length"] == pytest.approx(expected, rel=RTOL)
        walk = [int(v) for v in fast.walk]
        assert walk[0] == inst["s"] and walk[-1] == inst["t"]
        walked = sum(G.edges[a, b]["length"] for a, b in zip(walk[:-1], walk[1:], strict=True))
        assert walked == pytest.approx(expected, rel=RTOL)
    else:
        assert fast.status == ref["status"] == "unreachable"
        assert [int(v) for v in fast.walk] == ref["walk"] == [inst["s"]]
        assert fast.length == 0.0


# -- the oracle on hand-checked cases -----------------------------------------------------------
def _line(*points):
    xy = np.array(points, dtype=float)
    edges = np.array([(i, i + 1) for i in range(len(points) - 1)], dtype=np.int64)
    return xy, edges


def _disks(*rows):
    """rows of (cx, cy, r, truth, p, cost)."""
    arr = np.array(rows, dtype=float).reshape(-1, 6)
    return {
        "centers": arr[:, :2],
        "radii": arr[:, 2],
        "truth": arr[:, 3].astype(bool),
        "p": arr[:, 4],
        "cost": arr[:, 5],
    }


def _inst(xy, edges, disks, s, t):
    return {"kind": "hand", "xy": xy, "edges": edges, "s": s, "t": t, **disks}


def _hand_cases():
    xy, edges = _line((0, 0), (1, 0), (2, 0))
    yield (
        "false disk on second edge",
        _inst(xy, edges, _disks((1.5, 0, 0.2, 0, 0.5, 1.0)), 0, 2),
        {
            "status": "reached",
            "walk": [0, 1, 2],
            "events": [(1, 0, False, 1.0, 2.0)],
            "length": 2.0,
            "disambiguation_cost": 1.0,
            "replans": 1,
        },
    )
    yield (
        "true disk on second edge",
        _inst(xy, edges, _disks((1.5, 0, 0.2, 1, 0.5, 1.0)), 0, 2),
        {
            "status": "unreachable",
            "walk": [0, 1],
            "events": [(1, 0, True, 1.0, 2.0)],
            "length": 1.0,
            "disambiguation_cost": 1.0,
            "replans": 1,
        },
    )
    # Tangent disk: the closed disk meets the edge.
    yield (
        "tangent disk counts",
        _inst(xy, edges, _disks((0.5, 0.25, 0.25, 0, 0.0, 0.5)), 0, 2),
        {
            "status": "reached",
            "walk": [0, 1, 2],
            "events": [(0, 0, False, 0.5, 0.5)],
            "length": 2.0,
            "disambiguation_cost": 0.5,
            "replans": 1,
        },
    )
    xy, edges = _line((0, 0), (4, 0))
    both = _disks((3, 0, 0.5, 0, 0.3, 2.0), (1, 0, 0.5, 0, 0.3, 1.0))
    yield (
        "entry order from 0",
        _inst(xy, edges, both, 0, 1),
        {
            "status": "reached",
            "walk": [0, 1],
            "events": [(0, 1, False, 1.0, 1.0), (0, 0, False, 2.0, 3.0)],
            "length": 4.0,
            "disambiguation_cost": 3.0,
            "replans": 2,
        },
    )
    yield (
        "entry order from 1",
        _inst(xy, edges, both, 1, 0),
        {
            "status": "reached",
            "walk": [1, 0],
            "events": [(1, 0, False, 2.0, 2.0), (1, 1, False, 1.0, 3.0)],
            "length": 4.0,
            "disambiguation_cost": 3.0,
            "replans": 2,
        },
    )
    # Both disks contain the start node: entry distance 0 for both, tie by smaller id.
    inside = _disks((0.4, 0, 0.5, 0, 0.3, 2.0), (0.1, 0, 0.5, 0, 0.3, 1.0))
    yield (
        "entry tie by id",
        _inst(xy, edges, inside, 0, 1),
        {
            "status": "reached",
            "walk": [0, 1],
            "events": [(0, 0, False, 2.0, 2.0), (0, 1, False, 1.0, 3.0)],
            "length": 4.0,
            "disambiguation_cost": 3.0,
            "replans": 2,
        },
    )
    # Triangle: direct edge 0-1 of length 2, detour 0-2-1 of length 2*sqrt(2).
    xy = np.array([(0, 0), (2, 0), (1, 1)], dtype=float)
    edges = np.array([(0, 1), (0, 2), (2, 1)], dtype=np.int64)
    detour = 2 * math.sqrt(2)
    yield (
        "penalty forces detour",  # w = 2 + 0.5 * 1 / 0.5 = 3 > 2.83
        _inst(xy, edges, _disks((1, 0, 0.1, 1, 0.5, 1.0)), 0, 1),
        {
            "status": "reached",
            "walk": [0, 2, 1],
            "events": [],
            "length": detour,
            "disambiguation_cost": 0.0,
            "replans": 0,
        },
    )
    yield (
        "small penalty goes straight",  # w = 2 + 0.5 * 1 / 0.8 = 2.625 < 2.83
        _inst(xy, edges, _disks((1, 0, 0.1, 1, 0.2, 1.0)), 0, 1),
        {
            "status": "reached",
            "walk": [0, 2, 1],
            "events": [(0, 0, True, 1.0, 1.0)],
            "length": detour,
            "disambiguation_cost": 1.0,
            "replans": 1,
        },
    )
    yield (
        "p = 1 blocks without sensing",
        _inst(xy, edges, _disks((1, 0, 0.1, 0, 1.0, 1.0)), 0, 1),
        {
            "status": "reached",
            "walk": [0, 2, 1],
            "events": [],
            "length": detour,
            "disambiguation_cost": 0.0,
            "replans": 0,
        },
    )


HAND_CASES = list(_hand_cases())


@pytest.mark.parametrize("name, inst, expected", HAND_CASES, ids=[c[0] for c in HAND_CASES])
def test_reference_on_hand_checked_cases(name, inst, expected):
    ref = run_reference(inst)
    assert ref["unique"]
    assert ref["status"] == expected["status"]
    assert ref["walk"] == expected["walk"]
    assert ref["replans"] == expected["replans"]
    assert ref["n_disambiguations"] == len(expected["events"])
    assert len(ref["events"]) == len(expected["events"])
    for got, want in zip(ref["events"], expected["events"], strict=True):
        assert got[:3] == want[:3]
        assert got[3:] == pytest.approx(want[3:], rel=RTOL)
    assert ref["length"] == pytest.approx(expected["length"], rel=RTOL)
    assert ref["disambiguation_cost"] == pytest.approx(expected["disambiguation_cost"], rel=RTOL)
    assert ref["cost"] == pytest.approx(ref["length"] + ref["disambiguation_cost"], rel=RTOL)


@pytest.mark.parametrize("name, inst, expected", HAND_CASES, ids=[c[0] for c in HAND_CASES])
def test_fast_on_hand_checked_cases(name, inst, expected):
    diffs = compare(run_fast(inst), run_reference(inst))
    assert not diffs, f"{name}: " + "; ".join(diffs)


def test_reference_flags_ties():
    """A symmetric square has two equal shortest paths: the oracle must report non-unique."""
    xy = np.array([(0, 0), (1, 0), (1, 1), (0, 1)], dtype=float)
    edges = np.array([(0, 1), (1, 2), (2, 3), (3, 0)], dtype=np.int64)
    inst = _inst(xy, edges, _disks(), 0, 2)
    assert not run_reference(inst)["unique"]
    # A collinear shortcut tie (0-2 versus 0-1-2) is caught by the edge test.
    xy, _ = _line((0, 0), (1, 0), (2, 0))
    edges = np.array([(0, 1), (1, 2), (0, 2)], dtype=np.int64)
    inst = _inst(xy, edges, _disks(), 0, 2)
    assert not run_reference(inst)["unique"]
