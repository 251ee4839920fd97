"""Insertion windows: shapes, validation, CRS handling and reprojection.

Oracles: closed-form areas, shapely predicates evaluated here, and geodesic areas from
:class:`pyproj.Geod` (independent of any projection).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pyproj
import pytest
import shapely

import oopgis as og
from oopgis.errors import CRSError, InputFileError, WindowError

GEOD = pyproj.Geod(ellps="WGS84")


def _geodesic_area(geom) -> float:
    """Area (m²) of a lon/lat (Multi)Polygon on the WGS 84 ellipsoid, holes subtracted."""
    area, _ = GEOD.geometry_area_perimeter(shapely.geometry.polygon.orient(geom, 1.0))
    return abs(area)


# -- shapes ---------------------------------------------------------------------------------------
def test_rectangle():
    w = og.Window.rectangle(10, 20, 90, 50)
    assert w.bounds == (10.0, 20.0, 90.0, 50.0)
    assert w.area == 80 * 30
    assert w.crs is None
    inside = w.contains([[10, 20], [50, 30], [90, 50], [9.999, 30], [50, 50.001]])
    assert inside.tolist() == [True, True, True, False, False]  # closed window


def test_polygon_with_hole():
    outer = [(0, 0), (10, 0), (10, 10), (0, 10)]
    hole = [(4, 4), (6, 4), (6, 6), (4, 6)]
    w = og.Window.from_geometry(shapely.Polygon(outer, [hole]))
    assert w.area == 100 - 4
    assert w.contains([[5, 5], [1, 1], [4.5, 8]]).tolist() == [False, True, True]


def test_multipolygon():
    mp = shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(5, 5, 7, 8)])
    w = og.Window.from_geometry(mp)
    assert w.geometry.geom_type == "MultiPolygon"
    assert w.area == 1 + 6
    assert w.contains([[0.5, 0.5], [6, 6], [3, 3]]).tolist() == [True, True, False]


def test_annulus():
    w = og.Window.annulus((50, 50), 10, 30)
    # polygonal approximations of the circles (64 segments per quarter): within 0.1 %
    assert w.area == pytest.approx(math.pi * (30**2 - 10**2), rel=1e-3)
    assert w.contains([[50, 50], [50, 70], [50, 79.9], [50, 81]]).tolist() == [
        False,
        True,
        True,
        False,
    ]
    disk = og.Window.annulus((0, 0), 0, 2)
    assert disk.geometry.geom_type == "Polygon" and not disk.geometry.interiors
    assert disk.area == pytest.approx(4 * math.pi, rel=1e-3)


def test_homothetic():
    w = og.Window.homothetic((0, 0, 100, 100), 0.8)
    assert w.bounds == pytest.approx((10, 10, 90, 90), abs=1e-12)  # the paper's window
    assert w.area == pytest.approx(6400.0, rel=1e-12)
    tri = shapely.Polygon([(0, 0), (6, 0), (0, 6)])
    half = og.Window.homothetic(tri, 0.5)
    assert half.area == pytest.approx(tri.area / 4, rel=1e-12)
    c0, c1 = tri.centroid, half.geometry.centroid
    assert (c1.x, c1.y) == pytest.approx((c0.x, c0.y), abs=1e-12)
    assert og.Window.homothetic((0, 0, 4, 2), 1.0).area == 8.0


def test_dilate():
    w = og.Window.rectangle(0, 0, 10, 10).dilate(1.0)
    assert w.area == pytest.approx(100 + 40 + math.pi, rel=1e-3)


# -- validation -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "geometry, words",
    [
        (shapely.Polygon([(0, 0), (1, 1), (1, 0), (0, 1)]), "invalid.*Self-intersection"),
        (shapely.Polygon(), "empty"),
        (shapely.MultiPolygon(), "empty"),
        (shapely.Polygon([(0, 0), (1, 0), (2, 0)]), "invalid"),  # zero area (collinear ring)
        (shapely.Point(0, 0), "Polygon or MultiPolygon.*Point"),
        (shapely.LineString([(0, 0), (1, 1)]), "Polygon or MultiPolygon.*LineString"),
    ],
)
def test_invalid_geometries_raise_window_error(geometry, words):
    with pytest.raises(WindowError, match=words):
        og.Window.from_geometry(geometry)


@pytest.mark.parametrize(
    "bounds",
    [(0, 0, 0, 1), (0, 0, 1, 0), (1, 0, 0, 1), (0, 0, np.nan, 1), (0, 0, np.inf, 1)],
)
def test_degenerate_rectangles_raise(bounds):
    with pytest.raises(WindowError, match="xmin < xmax"):
        og.Window.rectangle(*bounds)


@pytest.mark.parametrize(
    "args, words",
    [
        (((0, 0), 2, 1), "r_inner < r_outer"),
        (((0, 0), -1, 1), "0 <= r_inner"),
        (((0, 0), 1, 1), "r_inner < r_outer"),
    ],
)
def test_bad_annulus_raises(args, words):
    with pytest.raises(WindowError, match=words):
        og.Window.annulus(*args)


@pytest.mark.parametrize("factor", [0.0, -0.5, 1.5])
def test_bad_homothetic_factor_raises(factor):
    with pytest.raises(WindowError, match="factor"):
        og.Window.homothetic((0, 0, 1, 1), factor)


@pytest.mark.parametrize("crs", ["EPSG:4326", "EPSG:4269", pyproj.CRS.from_epsg(4326)])
def test_geographic_crs_raises_crs_error(crs):
    with pytest.raises(CRSError, match="geographic"):
        og.Window.rectangle(0, 0, 1, 1, crs=crs)
    with pytest.raises(CRSError, match="geographic"):
        og.Window.from_geometry(shapely.box(0, 0, 1, 1), crs=crs)


def test_unknown_crs_raises_crs_error():
    with pytest.raises(CRSError, match="EPSG:999999"):
        og.Window.rectangle(0, 0, 1, 1, crs="EPSG:999999")


def test_reprojection_needs_crs_on_both_sides():
    with pytest.raises(CRSError):
        og.Window.rectangle(0, 0, 1, 1).to_crs("EPSG:32616")
    w = og.Window.rectangle(500_000, 3_600_000, 501_000, 3_601_000, crs="EPSG:32616")
    with pytest.raises(CRSError, match="geographic"):
        w.to_crs("EPSG:4326")


def test_window_geometry_is_prepared_and_frozen():
    w = og.Window.rectangle(0, 0, 1, 1)
    with pytest.raises(AttributeError):
        w.crs = "EPSG:32616"


# -- projection -----------------------------------------------------------------------------------
AUBURN = shapely.box(-85.50, 32.59, -85.46, 32.62)  # around Toomer's Corner (−85.4808, 32.6066)


def test_project_geographic_polygon_to_utm():
    w = og.Window.from_geometry(AUBURN, crs="EPSG:4326", project=True)
    assert w.crs.to_epsg() == 32616  # WGS 84 / UTM zone 16N (lon −90…−84, north)
    assert not w.crs.is_geographic
    assert w.area == pytest.approx(_geodesic_area(AUBURN), rel=0.01)
    # the projected window contains the projection of Toomer's Corner
    tr = pyproj.Transformer.from_crs("EPSG:4326", w.crs, always_xy=True)
    x, y = tr.transform(-85.4808, 32.6066)
    assert w.contains([[x, y]]).tolist() == [True]


@pytest.mark.parametrize(
    "lon, lat, epsg",
    [(-85.48, 32.61, 32616), (24.94, 60.17, 32635), (-102.27, 21.87, 32613), (151.2, -33.9, 32756)],
)
def test_project_picks_the_local_utm_zone(lon, lat, epsg):
    poly = shapely.box(lon - 0.01, lat - 0.01, lon + 0.01, lat + 0.01)
    w = og.Window.from_geometry(poly, crs="EPSG:4326", project=True)
    assert w.crs.to_epsg() == epsg
    assert w.area == pytest.approx(_geodesic_area(poly), rel=0.01)


def test_project_polygon_with_hole_keeps_the_hole():
    outer = shapely.box(-85.50, 32.59, -85.46, 32.62)
    poly = shapely.Polygon(
        outer.exterior.coords, [shapely.box(-85.49, 32.60, -85.47, 32.61).exterior.coords]
    )
    w = og.Window.from_geometry(poly, crs="EPSG:4326", project=True)
    assert len(w.geometry.interiors) == 1
    assert w.area == pytest.approx(_geodesic_area(poly), rel=0.01)


def test_projected_window_reprojects_back_and_forth():
    w = og.Window.from_geometry(AUBURN, crs="EPSG:4326", project=True)
    w2 = w.to_crs("EPSG:26916")  # NAD83 / UTM 16N: nearly the same plane
    assert w2.crs.to_epsg() == 26916
    assert w2.area == pytest.approx(w.area, rel=1e-3)


def test_project_does_not_hide_invalid_geometry():
    bowtie = shapely.Polygon([(-85.50, 32.59), (-85.46, 32.62), (-85.46, 32.59), (-85.50, 32.62)])
    with pytest.raises(WindowError, match="invalid"):
        og.Window.from_geometry(bowtie, crs="EPSG:4326", project=True)


def test_methods_suggested_by_the_crs_error_exist():
    with pytest.raises(CRSError) as info:
        og.Window.rectangle(0, 0, 1, 1, crs="EPSG:4326")
    suggested = re.findall(r"Window\.(\w+)\(", str(info.value))
    assert suggested  # the message points the user somewhere
    missing = [name for name in suggested if not hasattr(og.Window, name)]
    assert not missing, f"the message suggests missing methods {missing}: {info.value}"


def test_homothetic_accepts_list_bounds():
    assert og.Window.homothetic([0, 0, 100, 100], 0.8).area == pytest.approx(6400.0)


# -- files ----------------------------------------------------------------------------------------
def test_from_file_lee_county(lee_county):
    import pyogrio

    w = og.Window.from_file(lee_county)
    assert w.crs is not None and not w.crs.is_geographic
    assert w.crs.to_epsg() == 32616
    df = pyogrio.read_dataframe(lee_county)
    geodesic = sum(_geodesic_area(g) for g in df.geometry)
    assert w.area == pytest.approx(geodesic, rel=0.01)
    # Lee County, AL: about 1,595 km² (US Census total area 616 sq mi)
    assert 1.55e9 < w.area < 1.65e9
    tr = pyproj.Transformer.from_crs("EPSG:4326", w.crs, always_xy=True)
    x, y = tr.transform(-85.4808, 32.6066)  # Toomer's Corner, Auburn
    assert w.contains([[x, y]]).tolist() == [True]
    x, y = tr.transform(-86.3, 32.37)  # Montgomery: outside
    assert w.contains([[x, y]]).tolist() == [False]


def test_from_file_to_crs(lee_county):
    w = og.Window.from_file(lee_county, to_crs="EPSG:26916")
    assert w.crs.to_epsg() == 26916
    assert 1.55e9 < w.area < 1.65e9
    with pytest.raises(CRSError, match="geographic"):
        og.Window.from_file(lee_county, to_crs="EPSG:4269")


def test_from_file_missing_raises(tmp_path):
    with pytest.raises(InputFileError, match="does not exist"):
        og.Window.from_file(tmp_path / "nope.geojson")
    bad = tmp_path / "bad.geojson"
    bad.write_text("this is not geojson")
    with pytest.raises(InputFileError, match="cannot read"):
        og.Window.from_file(bad)


def test_from_file_without_polygons_raises(tmp_path):
    path = tmp_path / "points.geojson"
    path.write_text(
        '{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, '
        '"geometry": {"type": "Point", "coordinates": [-85.48, 32.6]}}]}'
    )
    with pytest.raises(InputFileError, match="no polygon"):
        og.Window.from_file(path)
