"""Reading run files back: their layers, obstacle fields and CRSs."""

from __future__ import annotations

import os
from pathlib import Path

import pyproj

from ..datasets import check_plain_file
from ..errors import InputFileError
from ..obstacles import ObstacleField

__all__ = ["read_crs", "read_layers", "read_obstacles"]

_OBSTACLE_FIELDS = ("x", "y", "radius", "truth", "p", "cost")


def read_layers(path: str | os.PathLike) -> list[str]:
    """Return the names of the layers and tables of a vector file (e.g. a run GeoPackage).

    Parameters
    ----------
    path : str or os.PathLike
        Any OGR-readable vector file.

    Returns
    -------
    list of str
    """
    import pyogrio

    src = _existing(path)
    try:
        return [str(name) for name in pyogrio.list_layers(src)[:, 0]]
    except Exception as exc:  # pyogrio raises several DataSource errors
        msg = f"cannot read layers of {str(src)!r}: {exc}"
        raise InputFileError(msg) from None


def read_obstacles(
    path: str | os.PathLike, *, layer: str = "obstacles", allow_virtual: bool = False
) -> ObstacleField:
    """Load an obstacle field written by :func:`.write_gpkg` (or any layer with the same fields).

    Centres come from the exact ``x``/``y`` fields (not the polygon outlines), with ``radius``,
    ``truth``, ``p`` and ``cost``; rows are ordered by ``id`` when that field exists. The CRS
    is the layer's; GeoPackage's undefined SRSs give ``None`` (a local frame).

    Parameters
    ----------
    path : str or os.PathLike
        The GeoPackage (or other vector file).
    layer : str
        Layer name.
    allow_virtual : bool
        Read GDAL virtual sources too (a VRT, ``/vsi...`` paths, URLs, archives), which can
        make GDAL read other files (:func:`oopgis.datasets.check_plain_file`). Default:
        refuse them.

    Returns
    -------
    ObstacleField

    Raises
    ------
    oopgis.errors.InputFileError
        When the file, the layer or one of the fields is missing, the values are invalid, or
        the file is a virtual source (without ``allow_virtual``).
    """
    import pyogrio

    check_plain_file(path, what="obstacles file", allow_virtual=allow_virtual)
    src = _existing(path)
    names = read_layers(src)
    if layer not in names:
        msg = f"{str(src)!r} has no layer {layer!r} (layers: {', '.join(names) or 'none'})"
        raise InputFileError(msg)
    try:
        info = pyogrio.read_info(src, layer=layer)
    except Exception as exc:
        msg = f"cannot read layer {layer!r} of {str(src)!r}: {exc}"
        raise InputFileError(msg) from None
    fields = [str(f) for f in info["fields"]]
    missing = [f for f in _OBSTACLE_FIELDS if f not in fields]
    if missing:
        msg = (
            f"layer {layer!r} of {str(src)!r} lacks the field(s) {', '.join(missing)} "
            f"(has: {', '.join(fields) or 'none'})"
        )
        raise InputFileError(msg)
    wanted = [*_OBSTACLE_FIELDS, *(["id"] if "id" in fields else [])]
    try:
        df = pyogrio.read_dataframe(src, layer=layer, columns=wanted, read_geometry=False)
    except Exception as exc:
        msg = f"cannot read layer {layer!r} of {str(src)!r}: {exc}"
        raise InputFileError(msg) from None
    try:
        return ObstacleField.from_gdf(df, crs=_read_crs(info.get("crs")))
    except Exception as exc:
        msg = f"layer {layer!r} of {str(src)!r} is not a valid obstacle field: {exc}"
        raise InputFileError(msg) from None


def read_crs(path: str | os.PathLike, *, layer: str = "network_edges") -> pyproj.CRS | None:
    """Return the CRS of a layer; ``None`` for GeoPackage's undefined (local) SRSs.

    Parameters
    ----------
    path : str or os.PathLike
        The GeoPackage.
    layer : str
        Layer name.

    Returns
    -------
    pyproj.CRS or None
    """
    import pyogrio

    src = _existing(path)
    try:
        info = pyogrio.read_info(src, layer=layer)
    except Exception as exc:
        msg = f"cannot read layer {layer!r} of {str(src)!r}: {exc}"
        raise InputFileError(msg) from None
    return _read_crs(info.get("crs"))


def _read_crs(text: str | None) -> pyproj.CRS | None:
    if not text:
        return None
    crs = pyproj.CRS.from_user_input(text)
    if crs.name.startswith("Undefined"):  # GPKG srs_id -1 / 0 / GDAL's 99999
        return None
    return crs


def _existing(path: str | os.PathLike) -> Path:
    src = Path(path).expanduser()
    if not src.is_file():
        what = "is a directory" if src.is_dir() else "does not exist"
        msg = f"input file {str(src)!r} {what}"
        raise InputFileError(msg)
    return src
