"""CRS helpers shared by every layer: parsing, comparison, names and UTM zones."""

from __future__ import annotations

from typing import Any

import pyproj

from .errors import CRSError

__all__ = [
    "LONLAT",
    "as_crs",
    "crs_label",
    "crs_name",
    "metric_target",
    "same_crs",
    "utm_crs_for",
]

#: WGS 84 longitude/latitude, the CRS of point endpoints given as ``lon,lat``.
LONLAT = pyproj.CRS.from_epsg(4326)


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
