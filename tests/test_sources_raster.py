"""Raster sources: the coastal rasters of data/rasters and small synthetic grids."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from helpers import data_file

import oopgis as og
from oopgis.errors import InputFileError, InvalidParameterError, NetworkError
from oopgis.sources import RasterOptions
from oopgis.sources.raster import network_from_raster, raster_components


@pytest.fixture(scope="module")
def mobile():
    return data_file("rasters/mobile_bay_landmask.tif")


@pytest.fixture(scope="module")
def salish():
    return data_file("rasters/salish_sea_topobathy.tif")


def _write(path, array, *, crs="EPSG:32616", transform=None, nodata=None):
    import rasterio
    from affine import Affine

    array = np.asarray(array)
    transform = transform or Affine(100.0, 0.0, 500000.0, 0.0, -100.0, 3400000.0)
    with rasterio.open(path, "w", driver="GTiff", height=array.shape[0], width=array.shape[1],
                       count=1, dtype=array.dtype, crs=crs, transform=transform,
                       nodata=nodata) as dst:  # fmt: skip
        dst.write(array, 1)
    return path


def test_mobile_bay_water_component(mobile):
    # data README: water cells form an 8-adjacency graph of 5,340 nodes, largest component 5,313
    net = network_from_raster(mobile, options=RasterOptions(passable=0))
    assert net.n_nodes == 5340
    assert raster_components(net)[0] == 5313
    assert net.crs.to_epsg() == 32616  # UTM 16N, projected cell centres
    big = network_from_raster(mobile, options=RasterOptions(passable=0), largest_component=True)
    assert big.n_nodes == 5313 and len(raster_components(big)) == 1
    # orthogonal steps: 30" of longitude (~800 m) and of latitude (~925 m) at 30.5 N
    short = np.sort(big.length)[: len(big.length) // 4]
    assert 700 < short.min() and short.max() < 1000
    assert big.heuristic == "euclidean" and big.straight


def test_salish_sea_water_component(salish):
    # data README: the water (z < 0) is one 8-connected component of 4,841 cells
    net = network_from_raster(salish, options=RasterOptions(below=0, corner_cutting=True))
    assert net.n_nodes == 4841 and raster_components(net).tolist() == [4841]
    # without corner cutting, one narrow channel (16 cells) hangs on a land corner
    strict = network_from_raster(salish, options=RasterOptions(below=0))
    assert raster_components(strict).tolist() == [4825, 16]
    deep = network_from_raster(salish, options=RasterOptions(below=-20.0))  # a 20 m draught
    assert deep.n_nodes < net.n_nodes


def test_corner_cutting_rule(tmp_path):
    path = _write(tmp_path / "c.tif", np.array([[0, 1], [1, 0]], dtype=np.uint8))
    assert network_from_raster(path, options=RasterOptions(passable=0)).n_edges == 0
    cut = network_from_raster(path, options=RasterOptions(passable=0, corner_cutting=True))
    assert cut.n_edges == 1
    assert cut.length[0] == pytest.approx(100 * np.sqrt(2))
    open_ = _write(tmp_path / "o.tif", np.array([[0, 0], [1, 0]], dtype=np.uint8))
    assert (
        network_from_raster(open_, options=RasterOptions(passable=0)).n_edges == 3
    )  # diagonal allowed: one side open


def test_nodata_is_never_passable(tmp_path):
    a = np.array([[0, 0, 0], [0, 255, 0]], dtype=np.uint8)
    path = _write(tmp_path / "n.tif", a, nodata=0)
    with pytest.raises(NetworkError, match="no passable cell"):
        network_from_raster(path, options=RasterOptions(passable=0))
    f = np.array([[1.0, np.nan, 3.0]], dtype=np.float32)
    fpath = _write(tmp_path / "f.tif", f)
    net = network_from_raster(fpath, options=RasterOptions(below=10))
    assert net.n_nodes == 2 and net.n_edges == 0
    assert net.node_ids.tolist() == [0, 2]


def test_cost_surface(tmp_path):
    a = np.array([[1.0, 3.0], [2.0, 2.0]], dtype=np.float32)
    net = network_from_raster(_write(tmp_path / "c.tif", a), options=RasterOptions(cost=True))
    G = net.to_networkx()
    assert G.edges[0, 1]["length"] == pytest.approx(100 * 2.0)  # mean cost 2 x 100 m
    assert G.edges[0, 3]["length"] == pytest.approx(100 * np.sqrt(2) * 1.5)
    assert net.heuristic == "euclidean"  # every cost >= 1
    cheap = network_from_raster(_write(tmp_path / "d.tif", a / 4), options=RasterOptions(cost=True))
    assert cheap.heuristic == "none"  # costs < 1: straight-line bound not admissible
    s, t = 0, 3
    trav = og.reset_disambiguation(cheap, og.ObstacleField.empty(crs=cheap.crs), s, t)
    ref = nx.shortest_path_length(cheap.to_networkx(), 0, 3, weight="length")
    assert trav.cost == pytest.approx(ref)


def test_bad_raster_input(tmp_path, mobile):
    with pytest.raises(NetworkError, match="no passable cell") as info:
        network_from_raster(mobile, options=RasterOptions(passable=7))
    assert "\n" not in str(info.value)
    with pytest.raises(InvalidParameterError):
        network_from_raster(mobile)
    with pytest.raises(InputFileError):
        network_from_raster(tmp_path / "none.tif", options=RasterOptions(passable=0))
    junk = tmp_path / "junk.tif"
    junk.write_bytes(b"II*\x00garbage")
    with pytest.raises(InputFileError):
        network_from_raster(junk, options=RasterOptions(passable=0))
    with pytest.raises(InputFileError, match="bands"):
        network_from_raster(mobile, options=RasterOptions(passable=0), band=2)


def test_rd_on_raster_equals_networkx(mobile):
    net = network_from_raster(mobile, options=RasterOptions(passable=0), largest_component=True)
    G = net.to_networkx()
    rng = np.random.default_rng(2)
    empty = og.ObstacleField.empty(crs=net.crs)
    for s, t in rng.choice(net.n_nodes, size=(5, 2)):
        trav = og.reset_disambiguation(net, empty, int(s), int(t))
        ref = nx.shortest_path_length(G, int(net.node_ids[s]), int(net.node_ids[t]),
                                      weight="length")  # fmt: skip
        assert trav.cost == pytest.approx(ref, rel=1e-12)
