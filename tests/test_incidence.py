"""Disk–edge incidence: every method against an independent brute force, entry distances.

Oracle: every (edge piece, disk) pair is tested in numpy with the clamped-projection
point–segment distance ``d² <= r²`` (closed disks). Pairs whose ``d²`` lies within 1e-9 of
``r²`` (exact tangency, where rounding decides) are re-decided in exact rational arithmetic
(:class:`fractions.Fraction`) on the same float inputs, so the oracle is exact. Curved edges are
also checked against ``shapely.distance``; entry distances against dense sampling.
"""

from __future__ import annotations

import math
import subprocess
import sys
from fractions import Fraction

import numpy as np
import pytest
import shapely
from scipy.spatial import Delaunay

import oopgis as og
from oopgis.errors import InvalidParameterError

#: methods that apply to every straight-edge network / only to ``og.lattice`` networks
STRAIGHT_METHODS = ["auto", "grid", "strtree"]
LATTICE_METHODS = STRAIGHT_METHODS + (["lattice"] if hasattr(og.Network, "grid") else [])


# -- oracle ---------------------------------------------------------------------------------------
def _exact_meets(a, b, c, r) -> bool:
    ax, ay, bx, by, cx, cy, rr = (Fraction(float(v)) for v in (*a, *b, *c, r))
    dx, dy = bx - ax, by - ay
    ll = dx * dx + dy * dy
    t = Fraction(0) if ll == 0 else ((cx - ax) * dx + (cy - ay) * dy) / ll
    t = min(max(t, Fraction(0)), Fraction(1))
    qx, qy = ax + t * dx - cx, ay + t * dy - cy
    return qx * qx + qy * qy <= rr * rr


def _segments_meet(a: np.ndarray, b: np.ndarray, centers: np.ndarray, radius: np.ndarray):
    """(S, k) bool: closed disk k meets segment a[s]–b[s] (exact at tangency)."""
    d = b - a
    ll = (d * d).sum(axis=1)
    out = np.zeros((len(a), len(centers)), dtype=bool)
    for o, (c, r) in enumerate(zip(centers, radius, strict=True)):
        p = c - a
        t = np.clip(np.divide((p * d).sum(axis=1), ll, out=np.zeros(len(a)), where=ll > 0), 0, 1)
        q = a + t[:, None] * d - c
        d2 = (q * q).sum(axis=1)
        r2 = r * r
        hit = d2 <= r2
        for s in np.flatnonzero(np.abs(d2 - r2) <= 1e-9 * max(r2, 1.0)):
            hit[s] = _exact_meets(a[s], b[s], c, r)
        out[:, o] = hit
    return out


def oracle_pairs(network: og.Network, field: og.ObstacleField) -> set[tuple[int, int]]:
    """All (edge, obstacle) pairs that meet, by brute force over every edge piece."""
    if len(field) == 0 or network.n_edges == 0:
        return set()
    if network.straight:
        a = network.xy[network.edges[:, 0]]
        b = network.xy[network.edges[:, 1]]
        piece_edge = np.arange(network.n_edges)
    else:
        coords, index = shapely.get_coordinates(network.geometry, return_index=True)
        same = index[:-1] == index[1:]
        a, b, piece_edge = coords[:-1][same], coords[1:][same], index[:-1][same]
    hit = _segments_meet(a, b, field.centers, field.radius)
    rows, cols = np.nonzero(hit)
    return {(int(piece_edge[s]), int(o)) for s, o in zip(rows, cols, strict=True)}


def got_pairs(inc: og.Incidence) -> set[tuple[int, int]]:
    pairs = inc.pairs()
    assert len(np.unique(pairs, axis=0)) == len(pairs)  # no duplicates
    return set(map(tuple, pairs.tolist()))


def _sorted_rows(a: np.ndarray) -> np.ndarray:
    return a[np.lexsort((a[:, 1], a[:, 0]))]


def check_structure(inc: og.Incidence, network: og.Network, field: og.ObstacleField) -> None:
    """CSR invariants: edge-major ascending ids, obstacle-major transpose, sparse matrix."""
    assert inc.n_edges == network.n_edges and inc.n_obstacles == len(field)
    assert inc.edge_ptr.shape == (network.n_edges + 1,) and inc.edge_ptr[0] == 0
    assert inc.obs_ptr.shape == (len(field) + 1,) and inc.obs_ptr[0] == 0
    assert inc.edge_ptr[-1] == inc.obs_ptr[-1] == inc.nnz
    assert (np.diff(inc.edge_ptr) >= 0).all() and (np.diff(inc.obs_ptr) >= 0).all()
    pairs = inc.pairs()
    assert (np.diff(pairs[:, 0]) >= 0).all()  # edge-major
    same_edge = pairs[1:, 0] == pairs[:-1, 0]
    assert (np.diff(pairs[:, 1])[same_edge] > 0).all()  # ascending ids within an edge
    owner = np.repeat(np.arange(len(field)), np.diff(inc.obs_ptr))
    transpose = np.column_stack([inc.obs_edge, owner])
    np.testing.assert_array_equal(_sorted_rows(transpose), pairs)
    m = inc.matrix.tocoo()
    assert m.shape == (network.n_edges, len(field)) and m.nnz == inc.nnz
    np.testing.assert_array_equal(_sorted_rows(np.column_stack([m.row, m.col])), pairs)


def _random_field(rng, lo, hi, k, rmin, rmax, *, snap=None):
    centers = rng.uniform(lo, hi, size=(k, 2))
    radius = rng.uniform(rmin, rmax, size=k)
    if snap is not None:  # half-grid centres and special radii: many exact tangencies
        origin, spacing = snap
        centers = origin + np.round((centers - origin) / spacing * 2) / 2 * spacing
        radius = spacing * rng.choice([0.5, 1.0, 1.5, 2.0, math.sqrt(0.5), math.sqrt(2), 4.5], k)
    truth = rng.random(k) < 0.5
    return og.ObstacleField(centers, radius, truth, rng.uniform(0, 0.99, k), 1.0)


def _delaunay(rng, n, side):
    xy = rng.uniform(0, side, size=(n, 2))
    pairs = set()
    for simplex in Delaunay(xy).simplices:
        for i, j in ((0, 1), (1, 2), (0, 2)):
            u, v = int(simplex[i]), int(simplex[j])
            pairs.add((min(u, v), max(u, v)))
    edges = np.array(sorted(pairs), dtype=np.int64)
    flip = rng.random(len(edges)) < 0.5  # both orientations
    edges[flip] = edges[flip][:, ::-1]
    return xy, edges


def _curved(rng, xy, edges):
    """Each edge as a 4-vertex polyline bent off the straight segment."""
    a, b = xy[edges[:, 0]], xy[edges[:, 1]]
    d = b - a
    perp = np.column_stack([-d[:, 1], d[:, 0]])
    off = rng.uniform(-0.5, 0.5, size=(len(edges), 1))
    m1 = a + d / 3 + off * perp
    m2 = a + 2 * d / 3 - 0.5 * off * perp
    lines = shapely.linestrings(np.stack([a, m1, m2, b], axis=1))
    return og.Network.from_arrays(xy, edges, geometry=lines)


# -- the paper lattice ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def paper():
    return og.paper_scenario()


@pytest.mark.parametrize("seed", range(2))
def test_paper_lattice_sampled_fields(paper, seed):
    rng = np.random.default_rng(seed)
    field = og.sample_field(paper.window, og.Composition.independent(30, 70), rng)
    want = oracle_pairs(paper.network, field)
    assert len(want) > 1000
    for method in LATTICE_METHODS:
        inc = og.incidence(paper.network, field, method=method)
        assert got_pairs(inc) == want, method
    check_structure(og.incidence(paper.network, field), paper.network, field)


@pytest.mark.parametrize("seed", range(2))
def test_paper_lattice_tangencies_and_edges_of_the_domain(paper, seed):
    rng = np.random.default_rng(100 + seed)
    snapped = _random_field(rng, -6, 106, 80, 0, 0, snap=(np.zeros(2), 1.0))
    free = _random_field(rng, -6, 106, 80, 0.05, 8.0)
    for field in (snapped, free):
        want = oracle_pairs(paper.network, field)
        for method in LATTICE_METHODS:
            assert got_pairs(og.incidence(paper.network, field, method=method)) == want, method


@pytest.mark.parametrize(
    "nx_, ny, spacing, origin, diagonal",
    [
        (11, 7, 2.5, (0.0, 0.0), True),
        (11, 7, 2.5, (3.0, -2.0), False),
        (1, 9, 1.0, (0.0, 0.0), True),
        (9, 1, 1.0, (0.0, 0.0), True),
        (2, 2, 0.5, (0.0, 0.0), True),
        (31, 17, 0.7, (-5.3, 100.1), True),
        (20, 20, 10.0, (500_000.0, 3_600_000.0), True),
    ],
)
def test_other_lattices(nx_, ny, spacing, origin, diagonal):
    net = og.lattice(nx_, ny, spacing=spacing, origin=origin, diagonal=diagonal)
    lo, hi = np.array(net.bounds()[:2]), np.array(net.bounds()[2:])
    rng = np.random.default_rng(nx_ * 1000 + ny)
    fields = [
        _random_field(rng, lo - 3 * spacing, hi + 3 * spacing, 60, 0.05 * spacing, 5 * spacing),
        _random_field(rng, lo - 3 * spacing, hi + 3 * spacing, 60, 0, 0, snap=(origin, spacing)),
        _random_field(rng, lo, hi, 5, 20 * spacing, 60 * spacing),  # disks covering everything
    ]
    for field in fields:
        want = oracle_pairs(net, field)
        for method in LATTICE_METHODS:
            inc = og.incidence(net, field, method=method)
            assert got_pairs(inc) == want, method
        check_structure(og.incidence(net, field), net, field)


# -- general straight-edge graphs -----------------------------------------------------------------
@pytest.mark.parametrize("seed", range(6))
def test_delaunay_graphs(seed):
    rng = np.random.default_rng(200 + seed)
    xy, edges = _delaunay(rng, int(rng.integers(20, 200)), 30.0)
    net = og.Network.from_arrays(xy, edges)
    field = _random_field(rng, -3, 33, 50, 0.1, 4.0)
    want = oracle_pairs(net, field)
    assert want
    for method in STRAIGHT_METHODS:
        assert got_pairs(og.incidence(net, field, method=method)) == want, method
    check_structure(og.incidence(net, field), net, field)
    # shapely's own distance agrees away from exact tangency
    dist = shapely.distance(shapely.points(field.centers)[None, :], net.edge_geometries()[:, None])
    clear = np.abs(dist - field.radius[None, :]) > 1e-9
    rows, cols = np.nonzero((dist <= field.radius[None, :]) & clear)
    assert {(int(e), int(o)) for e, o in zip(rows, cols, strict=True)} == {
        (e, o) for e, o in want if clear[e, o]
    }
    if "lattice" in LATTICE_METHODS:
        with pytest.raises(InvalidParameterError, match="lattice"):
            og.incidence(net, field, method="lattice")


def test_zero_length_edges():
    xy = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]])
    net = og.Network.from_arrays(xy, [[0, 1], [1, 2]])
    field = og.ObstacleField([[0.0, 0.5], [0.5, 0.5], [3.0, 0.0]], 0.5, False, 0.5, 1.0)
    want = oracle_pairs(net, field)
    assert want == {(0, 0), (1, 0), (1, 1)}  # tangent at (0, 0) and at (0.5, 0)
    for method in STRAIGHT_METHODS:
        assert got_pairs(og.incidence(net, field, method=method)) == want


# -- curved edges ---------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", range(5))
def test_curved_edges_strtree_matches_polyline_distance(seed):
    rng = np.random.default_rng(300 + seed)
    xy, edges = _delaunay(rng, int(rng.integers(20, 120)), 25.0)
    net = _curved(rng, xy, edges)
    assert not net.straight
    field = _random_field(rng, -3, 28, 50, 0.1, 3.0)
    want = oracle_pairs(net, field)
    assert want
    for method in ("auto", "strtree"):
        inc = og.incidence(net, field, method=method)
        assert got_pairs(inc) == want, method
    check_structure(og.incidence(net, field), net, field)
    dist = shapely.distance(shapely.points(field.centers)[None, :], net.geometry[:, None])
    clear = np.abs(dist - field.radius[None, :]) > 1e-9
    rows, cols = np.nonzero((dist <= field.radius[None, :]) & clear)
    assert {(int(e), int(o)) for e, o in zip(rows, cols, strict=True)} == {
        (e, o) for e, o in want if clear[e, o]
    }
    # the straight chord would give a different answer: the geometry is really used
    chord = oracle_pairs(og.Network.from_arrays(xy, edges), field)
    assert chord != want
    with pytest.raises(InvalidParameterError, match="straight"):
        og.incidence(net, field, method="grid")


def test_curved_edge_detour_is_seen_but_chord_is_not():
    # a U-shaped edge from (0, 0) to (2, 0) through (0, 10) and (2, 10)
    line = shapely.LineString([(0, 0), (0, 10), (2, 10), (2, 0)])
    net = og.Network.from_arrays([[0.0, 0.0], [2.0, 0.0]], [[0, 1]], geometry=[line])
    assert net.length.tolist() == [22.0]
    field = og.ObstacleField([[1.0, 10.5], [1.0, 0.0], [1.0, 5.0]], 0.5, False, 0.5, 1.0)
    # disk 0 touches the top (tangent), disk 1 sits on the chord only, disk 2 in the middle
    assert got_pairs(og.incidence(net, field)) == {(0, 0)}


# -- special cases --------------------------------------------------------------------------------
def test_empty_field_and_far_disks(paper):
    net = paper.network
    for field in (
        og.ObstacleField.empty(),
        og.ObstacleField([[-50.0, 50.0], [150.0, 150.0], [50.0, -10.0]], 4.5, True, 0.5, 5.0),
    ):
        for method in LATTICE_METHODS:
            inc = og.incidence(net, field, method=method)
            assert inc.nnz == 0
            assert inc.edge_ptr.tolist() == [0] * (net.n_edges + 1)
            assert inc.obs_ptr.tolist() == [0] * (len(field) + 1)
    empty_net = og.Network.from_arrays(np.zeros((3, 2)), np.zeros((0, 2), dtype=int))
    field = og.ObstacleField([[0.0, 0.0]], 1.0, True, 0.5, 5.0)
    for method in STRAIGHT_METHODS:
        assert og.incidence(empty_net, field, method=method).nnz == 0


def test_tangency_counts_closed_disk():
    net = og.lattice(3, 3)
    # centre (0.5, 1.5), r = 0.5 touches x = 0, x = 1 and y = 1 exactly; y = 2 exactly too
    tangent = og.ObstacleField([[0.5, 1.5]], 0.5, False, 0.5, 1.0)
    inside = og.ObstacleField([[0.5, 1.5]], 0.5 - 1e-12, False, 0.5, 1.0)
    edge = {(min(a, b), max(a, b)): e for e, (a, b) in enumerate(net.edges.tolist())}  # node j*3+i
    # axis edges meeting the closed disk: verticals (0,1)-(0,2), (1,1)-(1,2), horizontals
    # (0,1)-(1,1), (0,2)-(1,2); the diagonals (0,1)-(1,2) and (1,1)-(0,2) cross its centre
    want_tangent = {edge[k] for k in [(3, 6), (4, 7), (3, 4), (6, 7), (3, 7), (4, 6)]}
    want_inside = {edge[k] for k in [(3, 7), (4, 6)]}
    for method in LATTICE_METHODS:
        assert {e for e, _ in got_pairs(og.incidence(net, tangent, method=method))} == want_tangent
        assert {e for e, _ in got_pairs(og.incidence(net, inside, method=method))} == want_inside
    # a disk tangent to a diagonal at its midpoint: centre (1, 0), the diagonal (0,0)-(1,1)
    # is at distance √2/2; r² = 0.5 is exactly representable, so test with r = sqrt(0.5)
    # against the exact oracle rather than a hand answer
    diag = og.ObstacleField([[1.0, 0.0]], math.sqrt(0.5), False, 0.5, 1.0)
    for method in LATTICE_METHODS:
        assert got_pairs(og.incidence(net, diag, method=method)) == oracle_pairs(net, diag)


def test_bad_method():
    net = og.lattice(3)
    field = og.ObstacleField([[1.0, 1.0]], 0.5, False, 0.5, 1.0)
    with pytest.raises(InvalidParameterError, match="method"):
        og.incidence(net, field, method="quadtree")


def test_incidence_from_pairs_sorts_by_obstacle():
    inc = og.Incidence.from_pairs(3, 2, np.array([2, 0, 1]), np.array([1, 0, 1]))
    assert inc.pairs().tolist() == [[0, 0], [1, 1], [2, 1]]
    assert inc.obs_ptr.tolist() == [0, 1, 3]


# -- entry distances ------------------------------------------------------------------------------
def _sampled_entry(line: shapely.LineString, c, r, step) -> float:
    """Arc length of the first of densely spaced points along ``line`` inside the closed disk."""
    s = np.arange(0.0, line.length + step, step)
    s[-1] = min(s[-1], line.length)
    pts = shapely.get_coordinates(shapely.line_interpolate_point(line, s))
    inside = np.hypot(pts[:, 0] - c[0], pts[:, 1] - c[1]) <= r
    return float(s[np.argmax(inside)]) if inside.any() else math.inf


@pytest.mark.parametrize("curved", [False, True])
def test_entry_distances_match_dense_sampling(curved):
    rng = np.random.default_rng(400 + curved)
    xy, edges = _delaunay(rng, 60, 20.0)
    net = _curved(rng, xy, edges) if curved else og.Network.from_arrays(xy, edges)
    field = _random_field(rng, 0, 20, 25, 0.2, 2.5)
    inc = og.incidence(net, field)
    ea, eb = inc.entry_distances(net, field)
    assert ea.shape == eb.shape == (inc.nnz,)
    lines = net.edge_geometries()
    checked = 0
    for q, (e, o) in enumerate(inc.pairs().tolist()):
        line = lines[e]
        step = line.length / 4000
        c, r = field.centers[o], field.radius[o]
        fwd = _sampled_entry(line, c, r, step)
        bwd = _sampled_entry(line.reverse(), c, r, step)
        assert 0.0 <= ea[q] <= net.length[e] + 1e-9
        assert 0.0 <= eb[q] <= net.length[e] + 1e-9
        if math.isinf(fwd):  # touches so briefly that no sample falls inside: near-tangent
            assert shapely.distance(shapely.Point(c), line) == pytest.approx(r, abs=1e-6)
            continue
        # the true entry lies in (fwd - step, fwd]
        assert fwd - step - 1e-9 <= ea[q] <= fwd + 1e-9
        assert bwd - step - 1e-9 <= eb[q] <= bwd + 1e-9
        checked += 1
    assert checked > 50


def test_entry_distances_hand_cases():
    # one 10 m edge; disk A centred at 7 (r 2) and disk B at 3 (r 1) on it
    net = og.lattice(2, 1, spacing=10.0)
    field = og.ObstacleField(
        [[7.0, 0.0], [3.0, 0.0], [0.0, 0.0], [5.0, 3.0]], [2, 1, 1, 5], 0, 0.5, 1
    )
    inc = og.incidence(net, field)
    assert inc.pairs().tolist() == [[0, 0], [0, 1], [0, 2], [0, 3]]
    ea, eb = inc.entry_distances(net, field)
    # A: 7-2 = 5 from the start, 10-9 = 1 from the end; B: 2 and 6; C contains the start;
    # D (centre 3 m off the edge, r 5): half-chord 4 around x = 5
    np.testing.assert_allclose(ea, [5.0, 2.0, 0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(eb, [1.0, 6.0, 9.0, 1.0], atol=1e-12)
    # along the U-shaped polyline entry distances are arc lengths, not straight distances
    line = shapely.LineString([(0, 0), (0, 10), (2, 10), (2, 0)])
    cnet = og.Network.from_arrays([[0.0, 0.0], [2.0, 0.0]], [[0, 1]], geometry=[line])
    cfield = og.ObstacleField([[2.0, 1.0], [1.0, 10.0]], 0.5, False, 0.3, 1.0)
    ea, eb = og.incidence(cnet, cfield).entry_distances(cnet, cfield)
    np.testing.assert_allclose(ea, [20.5, 10.5], atol=1e-12)  # 10 + 2 + 8.5, 10 + 0.5
    np.testing.assert_allclose(eb, [0.5, 10.5], atol=1e-12)


# -- regressions -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "method, radius",
    [("lattice", 1e9), ("lattice", 1e19), ("grid", 1e20)],
)
def test_huge_radius_covers_every_edge(method, radius):
    if method not in LATTICE_METHODS:
        pytest.skip(f"no {method} method")
    net = og.lattice(11)
    field = og.ObstacleField([[5.0, 5.0]], radius, True, 0.5, 1.0)
    assert og.incidence(net, field, method="strtree").nnz == net.n_edges
    assert og.incidence(net, field, method=method).nnz == net.n_edges


MEMORY_SCRIPT = """
import resource
resource.setrlimit(resource.RLIMIT_AS, (4 * 2**30, 4 * 2**30))  # 4 GiB of address space
import oopgis as og
net = og.lattice(11)  # 420 edges
field = og.ObstacleField([[5.0, 5.0]], 1e4, True, 0.5, 1.0)
assert og.incidence(net, field).nnz == net.n_edges
tr = og.reset_disambiguation(net, field, 115, 5)
assert tr.status == "unreachable" and tr.n_disambiguations == 1
print("ok")
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS semantics")
def test_large_disk_on_small_lattice_needs_little_memory():
    proc = subprocess.run(
        [sys.executable, "-c", MEMORY_SCRIPT],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0 and proc.stdout.strip() == "ok", proc.stderr[-1500:]
