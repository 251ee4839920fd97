"""Obstacle centres on the network: LineSupport and every point process on it."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from scipy import stats

import oopgis as og
from oopgis.errors import WindowError
from oopgis.obstacles import Counts, build_composition
from oopgis.processes import MaternCluster, Poisson, Strauss, Thomas, Uniform
from oopgis.window import LineSupport, Window


@pytest.fixture(scope="module")
def grid_support():
    net = og.lattice(21, spacing=5.0, diagonal=False)
    return net, LineSupport.from_network(net, Window.rectangle(10, 10, 90, 90))


def _segment_network(pieces):
    xy, edges = [], []
    for a, b in pieces:
        edges.append((len(xy), len(xy) + 1))
        xy += [a, b]
    return og.Network.from_arrays(np.array(xy, float), np.array(edges))


def test_support_is_the_clipped_lines(grid_support):
    net, sup = grid_support
    # 17 horizontal and 17 vertical grid lines of length 80 inside [10, 90]^2
    assert sup.length == pytest.approx(2 * 17 * 80)
    assert sup.area == pytest.approx(6400)
    assert isinstance(sup, Window) and not sup.is_rectangle
    pts = sup.sample_uniform(500, np.random.default_rng(0))
    assert sup.contains(pts).all()
    assert not sup.contains(np.array([[12.5, 12.5]])).any()  # inside the window, off the lines


def test_uniform_is_length_weighted():
    net = _segment_network([((0, 0), (100, 0)), ((0, 50), (300, 50))])
    sup = LineSupport.from_network(net)
    pts = Uniform(4000).sample(sup, np.random.default_rng(1))
    on_short = int((np.abs(pts[:, 1]) < 1e-9).sum())
    assert stats.binomtest(on_short, 4000, 0.25).pvalue > 1e-3
    assert sup.contains(pts).all()


def test_poisson_intensity_is_per_length(grid_support):
    _, sup = grid_support
    proc = Poisson.with_mean(40, sup)
    assert proc.intensity == pytest.approx(40 / sup.length)
    n = [len(proc.sample(sup, np.random.default_rng(i))) for i in range(300)]
    assert abs(np.mean(n) - 40) < 4 * np.sqrt(40 / 300)


@pytest.mark.parametrize("gamma", [0.0, 0.3])
def test_strauss_on_lines(grid_support, gamma):
    _, sup = grid_support
    pts = Strauss(25, 12.0, gamma).sample(sup, np.random.default_rng(3))
    assert len(pts) == 25 and sup.contains(pts).all()
    if gamma == 0.0:
        assert pts.info["hard_core_reached"] and pts.info["close_pairs"] == 0
    again = Strauss(25, 12.0, gamma).sample(sup, np.random.default_rng(3))
    np.testing.assert_array_equal(pts, again)


def test_strauss_on_a_segment_has_the_exact_pair_law():
    # two points on a segment of length L: the distance has density 2(L - x)/L^2 under CSR,
    # reweighted by gamma below d, so P(dist < d) = g F / (g F + 1 - F), F = 1 - (1 - d/L)^2
    L, d, g = 100.0, 30.0, 0.25
    sup = LineSupport.from_network(_segment_network([((0, 0), (L, 0))]))
    rng = np.random.default_rng(5)
    close = 0
    runs = 1500
    for _ in range(runs):
        p = Strauss(2, d, g, proposals=60).sample(sup, rng)
        close += abs(p[0, 0] - p[1, 0]) < d
    F = 1 - (1 - d / L) ** 2
    want = g * F / (g * F + 1 - F)
    assert stats.binomtest(close, runs, want).pvalue > 1e-3


@pytest.mark.parametrize("proc", [MaternCluster(r0=10.0, mu=6.0, parents=5.0),
                                  Thomas(sigma=4.0, mu=6.0, parents=5.0)])  # fmt: skip
def test_cluster_processes_on_lines(grid_support, proc):
    _, sup = grid_support
    rng = np.random.default_rng(7)
    counts = []
    for _ in range(60):
        pts = proc.sample(sup, rng)
        assert sup.contains(pts).all()
        counts.append(len(pts))
    # parents on the dilated support (edge correction): about parents * mu points, minus the
    # offspring falling outside the window
    assert 0.6 * 30 < np.mean(counts) < 1.2 * 30


def test_composition_and_field_on_lines(grid_support):
    _, sup = grid_support
    for pattern, kw in [("uniform", {}), ("poisson", {}), ("strauss", {"d": 8.0, "gamma": 0.0}),
                        ("matern", {"kappa": 3.0, "r0": 10.0}),
                        ("thomas", {"kappa": 3.0, "sigma": 4.0})]:  # fmt: skip
        counts = Counts() if pattern in ("matern", "thomas") else Counts(n_true=5, n_false=5)
        comp = build_composition(pattern, sup, counts=counts, params=kw)
        field = og.sample_field(sup, comp, np.random.default_rng(2), radius=2.0, cost=1.0)
        assert sup.contains(field.centers).all()


def test_window_must_meet_the_network(grid_support):
    net, _ = grid_support
    with pytest.raises(WindowError, match="does not meet"):
        LineSupport.from_network(net, Window.rectangle(500, 500, 600, 600))
    with pytest.raises(WindowError, match="CRS"):
        LineSupport.from_network(net, Window.rectangle(0, 0, 10, 10, crs="EPSG:32616"))


def test_dilated_support_reclips_the_source(grid_support):
    _, sup = grid_support
    big = sup.dilate(5.0)
    assert big.length > sup.length and big is sup.dilate(5.0)  # cached
    start, vec, ll = sup.pieces_in_disk((50.0, 50.0), 5.0)
    assert ll.sum() == pytest.approx(4 * 5.0)  # a grid crossing: four half-arms
    assert (
        shapely.Point(50, 50)
        .buffer(5.0 + 1e-9)
        .contains(shapely.MultiLineString([[s, s + v] for s, v in zip(start, vec, strict=True)]))
    )
