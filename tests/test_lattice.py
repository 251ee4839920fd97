"""The paper's lattice and the Network container: sizes, indexing, lengths, round trips, errors.

Oracles: closed-form counts and octile/Manhattan distances, networkx graphs built here from
scratch (not through :meth:`Network.to_networkx`), and hand-written expectations.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
import shapely

import oopgis as og
from oopgis.errors import (
    CRSError,
    InvalidParameterError,
    MemoryLimitError,
    NetworkError,
    OopgisError,
)

SQRT2 = math.sqrt(2.0)


def _nx_lattice(nx_: int, ny: int, spacing: float, diagonal: bool) -> nx.Graph:
    """Independent networkx lattice: node j*nx+i at spacing*(i, j), 8- or 4-adjacency."""
    G = nx.Graph()
    steps = [(1, 0), (0, 1)] + ([(1, 1), (-1, 1)] if diagonal else [])
    for j in range(ny):
        for i in range(nx_):
            G.add_node(j * nx_ + i)
            for di, dj in steps:
                a, b = i + di, j + dj
                if 0 <= a < nx_ and 0 <= b < ny:
                    G.add_edge(j * nx_ + i, b * nx_ + a, length=spacing * math.hypot(di, dj))
    return G


def _empty() -> og.ObstacleField:
    return og.ObstacleField.empty()


def _edge_set(net: og.Network) -> set[tuple[int, int]]:
    return {(min(a, b), max(a, b)) for a, b in net.edges.tolist()}


# -- the paper's default lattice ------------------------------------------------------------------
@pytest.fixture(scope="module")
def paper():
    return og.paper_scenario()


def test_default_lattice_counts(paper):
    net = paper.network
    assert net.n_nodes == 101 * 101 == 10_201
    # 2·101·100 axis edges + 2·100·100 diagonals
    assert net.n_edges == 2 * 101 * 100 + 2 * 100 * 100 == 40_200
    assert len(_edge_set(net)) == 40_200  # no duplicates
    assert net.heuristic == "octile"
    assert net.crs is None
    assert net.straight


def test_default_lattice_lengths_are_one_and_sqrt2(paper):
    net = paper.network
    vals, counts = np.unique(net.length, return_counts=True)
    assert vals.tolist() == [1.0, SQRT2]
    assert counts.tolist() == [20_200, 20_000]
    # every length equals the Euclidean distance between its end nodes
    d = np.hypot(*(net.xy[net.edges[:, 1]] - net.xy[net.edges[:, 0]]).T)
    np.testing.assert_allclose(net.length, d, rtol=0, atol=1e-15)


def test_node_index_is_j_nx_plus_i(paper):
    net = paper.network
    i, j = np.meshgrid(np.arange(101), np.arange(101))
    idx = (j * 101 + i).ravel()
    np.testing.assert_array_equal(net.xy[idx, 0], i.ravel().astype(float))
    np.testing.assert_array_equal(net.xy[idx, 1], j.ravel().astype(float))
    assert net.bounds() == (0.0, 0.0, 100.0, 100.0)


def test_paper_scenario_defaults(paper):
    assert paper.source == 100 * 101 + 50
    assert paper.target == 1 * 101 + 50
    assert paper.network.xy[paper.source].tolist() == [50.0, 100.0]
    assert paper.network.xy[paper.target].tolist() == [50.0, 1.0]
    assert paper.window.bounds == (10.0, 10.0, 90.0, 90.0)
    assert paper.window.area == 6400.0
    assert paper.radius == 4.5
    assert paper.cost == 5.0
    assert paper.penalty_factor == 0.5
    assert paper.sensor.true_beta == (6.0, 2.0)
    assert paper.sensor.false_beta == (2.0, 6.0)


def test_no_obstacles_costs_exactly_99(paper):
    tr = og.reset_disambiguation(paper.network, _empty(), paper.source, paper.target)
    assert tr.cost == 99.0  # exact: 99 unit edges summed in floating point
    assert tr.length == 99.0
    assert tr.disambiguation_cost == 0.0
    assert tr.status == "reached"
    assert tr.n_disambiguations == 0
    assert tr.replans == 0
    # the unique shortest path runs straight down column x = 50, rows 100 → 1
    assert tr.walk.tolist() == [j * 101 + 50 for j in range(100, 0, -1)]
    assert (paper.network.xy[tr.walk, 0] == 50.0).all()


def test_paper_scenario_is_parametric():
    sc = og.paper_scenario(size=21, spacing=0.5, source=(5.0, 10.0), target=(5.0, 0.5))
    assert sc.network.n_nodes == 441
    assert sc.network.xy[sc.source].tolist() == [5.0, 10.0]
    assert sc.network.xy[sc.target].tolist() == [5.0, 0.5]
    tr = og.reset_disambiguation(sc.network, _empty(), sc.source, sc.target)
    assert tr.cost == pytest.approx(9.5, rel=1e-12)


# -- other sizes, spacings and adjacencies vs networkx --------------------------------------------
@pytest.mark.parametrize(
    "nx_, ny, spacing, diagonal",
    [
        (11, 7, 2.5, True),
        (7, 11, 1.0, True),
        (11, 7, 2.5, False),
        (5, 5, 0.3, False),
        (1, 6, 2, True),
    ],
)
def test_lattice_matches_networkx(nx_, ny, spacing, diagonal):
    net = og.lattice(nx_, ny, spacing=spacing, diagonal=diagonal)
    G = _nx_lattice(nx_, ny, spacing, diagonal)
    assert net.n_nodes == G.number_of_nodes() == nx_ * ny
    assert _edge_set(net) == {(min(a, b), max(a, b)) for a, b in G.edges}
    expected_edges = (nx_ - 1) * ny + nx_ * (ny - 1) + (2 * (nx_ - 1) * (ny - 1) if diagonal else 0)
    assert net.n_edges == expected_edges
    for e, (a, b) in enumerate(net.edges.tolist()):
        assert net.length[e] == pytest.approx(G.edges[a, b]["length"], rel=1e-15)
    assert net.heuristic == ("octile" if diagonal else "euclidean")

    rng = np.random.default_rng(nx_ * 100 + ny)
    sources = rng.choice(net.n_nodes, size=4, replace=False)
    for s in sources:
        dist = nx.single_source_dijkstra_path_length(G, int(s), weight="length")
        for t in rng.choice(net.n_nodes, size=6, replace=False):
            tr = og.reset_disambiguation(net, _empty(), int(s), int(t))
            assert tr.status == "reached"
            assert tr.cost == pytest.approx(dist[int(t)], rel=1e-12, abs=1e-12)
            # closed form: octile (8-adjacency) or Manhattan (4-adjacency) distance
            di = abs(int(s) % nx_ - int(t) % nx_)
            dj = abs(int(s) // nx_ - int(t) // nx_)
            if diagonal:
                closed = spacing * (max(di, dj) + (SQRT2 - 1) * min(di, dj))
            else:
                closed = spacing * (di + dj)
            assert tr.cost == pytest.approx(closed, rel=1e-12, abs=1e-12)


def test_lattice_origin_and_projected_crs():
    net = og.lattice(3, 2, spacing=10.0, origin=(500_000.0, 3_600_000.0), crs="EPSG:32616")
    assert net.crs.to_epsg() == 32616
    assert net.xy[0].tolist() == [500_000.0, 3_600_000.0]
    assert net.xy[1 * 3 + 2].tolist() == [500_020.0, 3_600_010.0]


def test_csr_adjacency_matches_edges():
    net = og.lattice(6, 4)
    G = _nx_lattice(6, 4, 1.0, True)
    for u in range(net.n_nodes):
        lo, hi = net.indptr[u], net.indptr[u + 1]
        nbrs = net.indices[lo:hi].tolist()
        assert nbrs == sorted(G.neighbors(u))  # ascending: the documented scan order
        for v, e in zip(nbrs, net.adj_edge[lo:hi].tolist(), strict=True):
            assert {int(net.edges[e, 0]), int(net.edges[e, 1])} == {u, v}


def test_single_node_lattice():
    net = og.lattice(1)
    assert (net.n_nodes, net.n_edges) == (1, 0)
    tr = og.reset_disambiguation(net, _empty(), 0, 0)
    assert tr.status == "reached" and tr.cost == 0.0 and tr.walk.tolist() == [0]


# -- networkx round trip --------------------------------------------------------------------------
def test_to_networkx_from_networkx_round_trip():
    net = og.lattice(5, 4, spacing=2.0)
    G = net.to_networkx()
    assert sorted(G.nodes) == list(range(net.n_nodes))
    for i in range(net.n_nodes):
        assert (G.nodes[i]["x"], G.nodes[i]["y"]) == tuple(net.xy[i])
    assert G.number_of_edges() == net.n_edges
    for e, (a, b) in enumerate(net.edges.tolist()):
        assert G.edges[a, b]["length"] == net.length[e]
        assert G.edges[a, b]["edge"] == e
    back = og.Network.from_networkx(G)
    np.testing.assert_array_equal(back.xy, net.xy)
    want = {(min(a, b), max(a, b)): net.length[e] for e, (a, b) in enumerate(net.edges.tolist())}
    got = {(min(a, b), max(a, b)): back.length[e] for e, (a, b) in enumerate(back.edges.tolist())}
    assert got == want
    # shortest paths survive the round trip
    for s, t in [(0, 19), (3, 16), (7, 12)]:
        c1 = og.reset_disambiguation(net, _empty(), s, t).cost
        c2 = og.reset_disambiguation(back, _empty(), back.node_index(s), back.node_index(t)).cost
        assert c1 == pytest.approx(c2, rel=1e-15)
        assert c1 == pytest.approx(nx.shortest_path_length(G, s, t, weight="length"), rel=1e-12)


def test_from_networkx_multigraph_keeps_shortest_parallel_edge():
    M = nx.MultiGraph(name="multi")
    M.add_node("a", x=0.0, y=0.0)
    M.add_node("b", x=3.0, y=4.0)
    M.add_node("c", x=3.0, y=0.0)
    M.add_edge("a", "b", length=7.0)
    M.add_edge("a", "b", length=5.5)
    M.add_edge("b", "a", length=9.0)
    M.add_edge("a", "a", length=1.0)  # self-loop: dropped
    M.add_edge("b", "c")  # no length: straight-line distance 4
    net = og.Network.from_networkx(M)
    assert net.name == "multi"
    assert net.n_nodes == 3
    assert net.node_ids.tolist() == ["a", "b", "c"]
    lengths = {
        (net.node_ids[a], net.node_ids[b]): net.length[e]
        for e, (a, b) in enumerate(net.edges.tolist())
    }
    assert lengths == {("a", "b"): 5.5, ("b", "c"): 4.0}
    assert net.node_index("c") == 2
    with pytest.raises(NetworkError, match="'z'"):
        net.node_index("z")
    G = net.to_networkx()
    assert set(G.nodes) == {"a", "b", "c"}
    assert G.edges["a", "b"]["length"] == 5.5


def test_from_networkx_digraph_collapses_directions():
    D = nx.DiGraph()
    D.add_node(10, x=0.0, y=0.0)
    D.add_node(20, x=2.0, y=0.0)
    D.add_edge(10, 20, length=2.5)
    D.add_edge(20, 10, length=2.0)
    net = og.Network.from_networkx(D)
    assert net.n_edges == 1
    assert net.length.tolist() == [2.0]
    assert net.node_ids.tolist() == [10, 20]


def test_from_networkx_digraph_reverses_geometry_to_edge_orientation():
    G = nx.DiGraph()
    G.add_node(0, x=0.0, y=0.0)
    G.add_node(1, x=4.0, y=0.0)
    # geometry oriented 1 → 0 on the directed edge (1, 0): must be stored 0 → 1
    line = shapely.LineString([(4, 0), (2, 2), (0, 0)])
    G.add_edge(1, 0, geometry=line)
    net = og.Network.from_networkx(G)
    assert not net.straight
    assert net.edges.tolist() == [[0, 1]]
    coords = shapely.get_coordinates(net.geometry[0])
    assert coords[0].tolist() == [0.0, 0.0] and coords[-1].tolist() == [4.0, 0.0]
    assert net.length[0] == pytest.approx(2 * math.hypot(2, 2), rel=1e-15)


def test_from_networkx_undirected_geometry_is_oriented_by_its_end_points():
    G = nx.Graph()
    G.add_node(0, x=0.0, y=0.0)
    G.add_node(1, x=4.0, y=0.0)
    line = shapely.LineString([(4, 0), (2, 2), (0, 0)])  # drawn from node 1 to node 0
    G.add_edge(1, 0, geometry=line)
    net = og.Network.from_networkx(G)
    assert not net.straight
    assert net.edges.tolist() == [[0, 1]]
    coords = shapely.get_coordinates(net.geometry[0])
    assert coords[0].tolist() == [0.0, 0.0] and coords[-1].tolist() == [4.0, 0.0]
    assert net.length[0] == pytest.approx(2 * math.hypot(2, 2), rel=1e-15)


# -- bad input ------------------------------------------------------------------------------------
XY3 = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])


@pytest.mark.parametrize(
    "kwargs, exc, words",
    [
        ({"xy": np.zeros((3, 3)), "edges": [[0, 1]]}, NetworkError, "shape"),
        ({"xy": XY3, "edges": [[0, 3]]}, NetworkError, "outside"),
        ({"xy": XY3, "edges": [[-1, 0]]}, NetworkError, "outside"),
        ({"xy": XY3, "edges": [[0, 1]], "length": [-1.0]}, NetworkError, "non-negative"),
        ({"xy": XY3, "edges": [[0, 1]], "length": [np.nan]}, NetworkError, "finite"),
        ({"xy": XY3, "edges": [[0, 1]], "length": [1.0, 2.0]}, NetworkError, "2 values"),
        ({"xy": [[0, np.nan], [1, 0]], "edges": [[0, 1]]}, NetworkError, "non-finite"),
        ({"xy": XY3, "edges": [[0, 1]], "heuristic": "manhattan"}, NetworkError, "heuristic"),
        ({"xy": XY3, "edges": [[0, 1]], "crs": "EPSG:4326"}, CRSError, "geographic"),
        ({"xy": XY3, "edges": [[0, 1]], "crs": "not a crs"}, CRSError, "not a known"),
    ],
)
def test_from_arrays_rejects_bad_input(kwargs, exc, words):
    with pytest.raises(exc, match=words):
        og.Network.from_arrays(**kwargs)


@pytest.mark.parametrize(
    "args, kwargs, exc, words",
    [
        ((0,), {}, NetworkError, "nx must be a positive integer"),
        ((2.5,), {}, NetworkError, "nx must be a positive integer"),
        ((True,), {}, NetworkError, "nx must be a positive integer"),
        ((3, -1), {}, NetworkError, "ny must be a positive integer"),
        ((3,), {"spacing": 0.0}, NetworkError, "spacing"),
        ((3,), {"spacing": np.nan}, NetworkError, "spacing"),
        ((100_000,), {}, MemoryLimitError, "100000 x 100000 lattice needs about"),
        ((3,), {"crs": "EPSG:4326"}, CRSError, "geographic"),
    ],
)
def test_lattice_rejects_bad_input(args, kwargs, exc, words):
    with pytest.raises(exc, match=words):
        og.lattice(*args, **kwargs)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"source": (50.5, 100.0)}, "source"),
        ({"target": (50.0, 101.0)}, "target"),
        ({"radius": -1.0}, "radius"),
        ({"radius": 0.0}, "radius"),
        ({"cost": -1.0}, "cost"),
        ({"penalty_factor": -0.5}, "penalty_factor"),
    ],
)
def test_paper_scenario_rejects_bad_input(kwargs, words):
    with pytest.raises(InvalidParameterError, match=words):
        og.paper_scenario(**kwargs)


def test_from_networkx_rejects_bad_graphs():
    with pytest.raises(NetworkError, match="no nodes"):
        og.Network.from_networkx(nx.Graph())
    G = nx.Graph()
    G.add_node(0, x=0.0)
    with pytest.raises(NetworkError, match="'y'"):
        og.Network.from_networkx(G)


def test_node_index_rejects_unknown_nodes():
    net = og.lattice(3)
    assert net.node_index(8) == 8
    for bad in (9, -1, "a", 1.5):
        with pytest.raises(NetworkError):
            net.node_index(bad)


def test_network_arrays_are_read_only():
    net = og.lattice(3)
    with pytest.raises(ValueError):
        net.xy[0, 0] = 5.0
    with pytest.raises(ValueError):
        net.length[0] = 5.0


# -- regressions -----------------------------------------------------------------------------------
def test_from_arrays_rejects_edges_with_three_columns():
    xy = np.zeros((3, 2)) + np.arange(3)[:, None]
    with pytest.raises(NetworkError):
        og.Network.from_arrays(xy, [[0, 1, 2], [1, 2, 0]])  # becomes [[0,1],[2,1],[2,0]] today


def test_from_arrays_rejects_fractional_edge_indices():
    with pytest.raises(NetworkError):
        og.Network.from_arrays(XY3, [[0, 1.7]])


def test_lattice_nan_size_raises_network_error():
    with pytest.raises(NetworkError):
        og.lattice(float("nan"))


def test_errors_share_a_base_class():
    for exc in (CRSError, InvalidParameterError, NetworkError):
        assert issubclass(exc, OopgisError)


def test_error_hierarchy_mixes_in_the_builtin_that_fits():
    from oopgis import errors

    assert OopgisError.__mro__[1] is Exception
    for exc in (errors.InvalidParameterError, errors.WindowError, errors.CRSError,
                errors.NetworkError, errors.ObstacleError, errors.DesignError,
                errors.AnalysisError, errors.HardCoreError):  # fmt: skip
        assert issubclass(exc, OopgisError) and issubclass(exc, ValueError), exc
    for exc in (errors.OutputError, errors.InputFileError, errors.SourceUnavailableError,
                errors.ExecutionError):  # fmt: skip
        assert issubclass(exc, OopgisError) and issubclass(exc, OSError), exc
        assert str(exc("the message")) == "the message"
    assert issubclass(errors.HardCoreWarning, errors.OopgisWarning)
    assert set(errors.__all__) == {
        n for n in dir(errors) if isinstance(getattr(errors, n), type) and not n.startswith("_")
    }


def test_plain_shortest_path_takes_the_shorter_parallel_edge_and_matches_networkx():
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [5.0, 5.0]])
    # two parallel 0-1 edges (the second one long, like a curved street), then 1-2
    net = og.Network.from_arrays(xy, [[0, 1], [0, 1], [1, 2]], length=[1.0, 7.5, 1.0])
    walk = net.shortest_path(0, 2)
    assert walk.tolist() == [0, 1, 2]
    lat = og.lattice(21)
    walk = lat.shortest_path(0, lat.n_nodes - 1)
    length = lat.length[lat.walk_edges(walk)].sum()
    G = lat.to_networkx()
    assert length == pytest.approx(nx.shortest_path_length(G, 0, lat.n_nodes - 1, weight="length"))
    with pytest.raises(NetworkError, match="cannot be reached"):
        net.shortest_path(0, 3)
    with pytest.raises(NetworkError, match="not a node"):
        net.shortest_path(0, 9)
