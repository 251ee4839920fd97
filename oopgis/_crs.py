"""CRS helpers shared by every layer: parsing, comparison, names and UTM zones."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pyproj

from .errors import CRSError

__all__ = [
    "LONLAT",
    "as_crs",
    "crs_label",
    "crs_name",
    "metric_target",
    "same_crs",
    "utm_crs_around",
    "utm_crs_for",
]

#: WGS 84 longitude/latitude, the CRS of point endpoints given as ``lon,lat``.
LONLAT = pyproj.CRS.from_epsg(4326)

#: Largest relative distance error :func:`utm_crs_around` accepts from its zone on the data (1 %:
#: points up to about 8° of longitude from the zone's central meridian at the equator).
MAX_UTM_SCALE_ERROR = 0.01


def as_crs(crs: Any) -> pyproj.CRS | None:
    """Return ``crs`` as a :class:`pyproj.CRS`; ``None`` stays ``None`` (local Cartesian frame).

    Parameters
    ----------
    crs : pyproj.CRS-like or None
        Anything :meth:`pyproj.CRS.from_user_input` accepts.

    Returns
    -------
    pyproj.CRS or None

    Raises
    ------
    oopgis.errors.CRSError
        When ``crs`` names no known coordinate reference system.
    """
    if crs is None or isinstance(crs, pyproj.CRS):
        return crs
    try:
        return pyproj.CRS.from_user_input(crs)
    except pyproj.exceptions.CRSError as exc:
        msg = f"crs {crs!r} is not a known coordinate reference system: {exc}"
        raise CRSError(msg) from None


def same_crs(a: pyproj.CRS | None, b: pyproj.CRS | None) -> bool:
    """Whether two CRSs are equal (two local frames are equal; a local frame equals no CRS)."""
    if a is None or b is None:
        return a is None and b is None
    return bool(a.equals(b))


def crs_name(crs: pyproj.CRS | None) -> str:
    """Return the CRS's name for messages (``"local frame"`` for ``None``)."""
    return crs.name if crs is not None else "local frame"


def crs_label(crs: pyproj.CRS | None) -> str:
    """Return the CRS's short label for messages, e.g. ``EPSG:32613`` (``"a local frame"``)."""
    return crs.to_string() if crs is not None else "a local frame"


def utm_crs_for(lon: float, lat: float) -> pyproj.CRS:
    """Return the WGS 84 / UTM zone CRS containing ``(lon, lat)``.

    Parameters
    ----------
    lon, lat : float
        A point in degrees.

    Returns
    -------
    pyproj.CRS
    """
    from pyproj.aoi import AreaOfInterest
    from pyproj.database import query_utm_crs_info

    info = query_utm_crs_info(
        datum_name="WGS 84", area_of_interest=AreaOfInterest(lon, lat, lon, lat)
    )
    if not info:
        msg = f"no UTM zone found for lon={lon}, lat={lat}"
        raise CRSError(msg)
    return pyproj.CRS.from_epsg(info[0].code)


def utm_crs_around(lon: Any, lat: Any, *, what: str = "the points") -> pyproj.CRS:
    """Return the UTM zone for data at ``lon``/``lat`` degrees, centred on them on the sphere.

    The centre's longitude is the circular mean of the longitudes, so data across the
    antimeridian (179.9° and -179.9°) get the zone there, not the one at 0° that the mean of
    the numbers (or a bounding box's middle) points to. Data spread so wide that the zone would
    distort distances by more than :data:`MAX_UTM_SCALE_ERROR` are refused.

    Parameters
    ----------
    lon, lat : array_like
        Longitudes and latitudes in degrees (at least one finite pair).
    what : str
        What the data are, for the message.

    Returns
    -------
    pyproj.CRS

    Raises
    ------
    oopgis.errors.CRSError
        No finite coordinates, no UTM zone (beyond 84° N or 80° S), or a spread too wide for
        one zone.
    """
    lon = np.asarray(lon, dtype=np.float64).ravel()
    lat = np.asarray(lat, dtype=np.float64).ravel()
    ok = np.isfinite(lon) & np.isfinite(lat)
    lon, lat = lon[ok], lat[ok]
    if not len(lon):
        msg = f"{what} have no finite longitude and latitude to choose a UTM zone from"
        raise CRSError(msg)
    rad = np.radians(lon)
    c, s = float(np.cos(rad).mean()), float(np.sin(rad).mean())
    centre = math.degrees(math.atan2(s, c))
    off = (lon - centre + 180.0) % 360.0 - 180.0  # signed, across the antimeridian
    span = float(off.max() - off.min())
    if math.hypot(c, s) < 1e-6 or span >= 180.0:
        msg = f"{what} span {span:.1f}° of longitude: too wide for one UTM zone; project them "
        msg += "to a metric CRS made for the area first"
        raise CRSError(msg)
    crs = utm_crs_for(centre, 0.5 * (float(lat.min()) + float(lat.max())))
    lon0 = -183.0 + 6.0 * int(str(crs.utm_zone)[:-1])  # the zone's central meridian
    b = np.cos(np.radians(lat)) * np.sin(np.radians((lon - lon0 + 180.0) % 360.0 - 180.0))
    k = 0.9996 / np.sqrt(np.maximum(1.0 - b * b, 1e-12))  # transverse Mercator scale factor
    worst = float(np.abs(k - 1.0).max())
    if worst > MAX_UTM_SCALE_ERROR:
        msg = (
            f"{what} span {span:.1f}° of longitude around {centre:.1f}°: {crs.name} would "
            f"distort their distances by up to {100 * worst:.0f} % (at most "
            f"{100 * MAX_UTM_SCALE_ERROR:.0f} % is accepted); project them to a metric CRS "
            "made for the area first"
        )
        raise CRSError(msg)
    return crs


def metric_target(src: pyproj.CRS, to_crs: Any) -> pyproj.CRS | None:
    """Return the metric CRS a source network goes to, or ``None`` for its local UTM zone.

    ``to_crs`` when given (it must be projected), else ``src`` when it is projected; ``None``
    means ``src`` is geographic and the caller picks the UTM zone of its data's centre.

    Parameters
    ----------
    src : pyproj.CRS
        The data's CRS.
    to_crs : pyproj.CRS-like or None
        The requested CRS.

    Returns
    -------
    pyproj.CRS or None

    Raises
    ------
    oopgis.errors.CRSError
        A geographic ``to_crs``.
    """
    if to_crs is not None:
        target = as_crs(to_crs)
        assert target is not None  # as_crs maps only None to None
        if target.is_geographic:
            msg = f"target CRS {target.name!r} is geographic; networks need a metric CRS"
            raise CRSError(msg)
        return target
    return None if src.is_geographic else src
