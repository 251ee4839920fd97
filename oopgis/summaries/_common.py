"""Shared input handling of the summaries: points, distances, the default r grid."""

from __future__ import annotations

import math
import numbers
import sys
from typing import Any

import numpy as np
import shapely

from .._crs import as_crs, crs_name
from ..errors import CRSError, InvalidParameterError
from ..window import Window

__all__ = ["MAX_EDGE_WEIGHT", "N_R", "as_points", "rmax_rule"]

#: Number of distance values in the default ``r`` grid (spatstat's default).
N_R = 513

#: Largest translation edge-correction weight; larger weights are clipped (spatstat's
#: ``spatstat.options("maxedgewt")`` default).
MAX_EDGE_WEIGHT = 100.0


# -- helpers ------------------------------------------------------------------------------------
def _scalar_or_array(values: np.ndarray) -> float | np.ndarray:
    return float(values) if values.ndim == 0 else values


def _distances(name: str, values: Any) -> np.ndarray:
    """``values`` as a float array of finite distances >= 0, or raise."""
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        msg = f"{name} must be a number or an array of numbers, got {values!r}"
        raise InvalidParameterError(msg) from None
    if not np.isfinite(arr).all() or (arr < 0).any():
        msg = f"{name} must hold finite distances >= 0"
        raise InvalidParameterError(msg)
    return arr


def _geometry_points(points: Any, window: Window | None) -> np.ndarray | None:
    """Coordinates of point geometries (geopandas or shapely), ``None`` for anything else.

    A GeoSeries or GeoDataFrame with a CRS must be in the window's CRS.
    """
    if "geopandas" in sys.modules:
        import geopandas as gpd

        if isinstance(points, (gpd.GeoSeries, gpd.GeoDataFrame)):
            crs = as_crs(points.crs)
            if crs is not None and crs.name.startswith("Undefined"):  # GeoPackage's local SRS
                crs = None
            wcrs = getattr(window, "crs", None)
            if window is not None and crs is not None and not _same(crs, wcrs):
                msg = (
                    f"the points' CRS ({crs_name(crs)}) differs from the window's CRS "
                    f"({crs_name(wcrs)}); bring the points into the window's CRS first"
                )
                raise CRSError(msg)
            points = points.geometry.to_numpy()
            if len(points) and shapely.is_missing(points).any():
                msg = "the points GeoSeries has missing (None) geometries"
                raise InvalidParameterError(msg)
    if isinstance(points, shapely.Geometry):
        points = np.array([points], dtype=object)
    if not (isinstance(points, np.ndarray) and points.dtype == object and points.size):
        return None
    if not all(isinstance(g, shapely.Geometry) for g in points.flat):
        return None
    geoms = points.reshape(-1)
    kinds = shapely.get_type_id(geoms)
    if shapely.is_empty(geoms).any() or not np.isin(kinds, (0, 4)).all():
        msg = "point geometries must be non-empty Points or MultiPoints"
        raise InvalidParameterError(msg)
    return shapely.get_coordinates(geoms).reshape(-1, 2)


def _same(a: Any, b: Any) -> bool:
    return b is not None and bool(a.equals(b))


def as_points(points: Any, window: Window | None) -> np.ndarray:
    """Return ``points`` as an ``(n, 2)`` float array of finite coordinates (inside ``window``).

    Parameters
    ----------
    points : array_like, geopandas.GeoSeries, geopandas.GeoDataFrame or shapely geometry
        Coordinates or point geometries; a GeoSeries or GeoDataFrame with a CRS must be in the
        window's CRS.
    window : Window or None
        When given, every point must lie in it (the closed polygon).

    Returns
    -------
    numpy.ndarray
        ``(n, 2)`` coordinates.

    Raises
    ------
    InvalidParameterError
        Not coordinates, not finite, or outside the window.
    CRSError
        Point geometries in another CRS than the window's.
    """
    geo = _geometry_points(points, window)
    if geo is not None:
        points = geo
    try:
        xy = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
        msg = f"points must be an (n, 2) array of coordinates, got {type(points).__name__}"
        raise InvalidParameterError(msg) from None
    if xy.size == 0:
        xy = xy.reshape(0, 2)
    if xy.ndim != 2 or xy.shape[1] != 2:
        msg = f"points must be an (n, 2) array of coordinates, got shape {xy.shape}"
        raise InvalidParameterError(msg)
    if not np.isfinite(xy).all():
        msg = "points must have finite coordinates"
        raise InvalidParameterError(msg)
    if window is not None:
        if not isinstance(window, Window):
            msg = f"window must be an oopgis Window, got {type(window).__name__}"
            raise InvalidParameterError(msg)
        outside = int(np.count_nonzero(~window.contains(xy)))
        if outside:
            msg = f"{outside} of {len(xy)} points lie outside the window"
            raise InvalidParameterError(msg)
    return xy


def _r_values(r: Any, window: Window, n: int | None) -> np.ndarray:
    """Return the given distances (validated) or the default grid for ``window`` and ``n``."""
    if r is None:
        return np.linspace(0.0, rmax_rule(window, n), N_R)
    if isinstance(r, numbers.Real):
        r = [r]
    rr = _distances("r", r)
    if rr.ndim != 1 or rr.size == 0:
        msg = f"r must be a non-empty 1-D array of distances, got shape {rr.shape}"
        raise InvalidParameterError(msg)
    if (np.diff(rr) <= 0).any():
        msg = "r must be strictly increasing"
        raise InvalidParameterError(msg)
    return rr


def rmax_rule(window: Window, n: int | None) -> float:
    """Return spatstat's ``rmax.rule("K")``: the default largest distance of a K estimate.

    A quarter of the shorter side of the window's bounding box, capped at
    ``sqrt(1000 / (π λ))`` (the distance holding about 1000 neighbours) for a pattern of ``n``
    points (no cap when ``n`` is 0 or None).

    Parameters
    ----------
    window : Window
        The observation window.
    n : int or None
        The number of points of the pattern.

    Returns
    -------
    float
        The largest distance.
    """
    xmin, ymin, xmax, ymax = window.bounds
    rmax = min(xmax - xmin, ymax - ymin) / 4.0
    if n:
        rmax = min(rmax, math.sqrt(1000.0 / (math.pi * n / window.area)))
    return rmax
