"""Insertion windows: validated shapely (Multi)Polygons with a projected CRS."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyproj
import shapely
from shapely.geometry.base import BaseGeometry

from .._crs import as_crs, crs_name, same_crs, utm_crs_for
from ..datasets import check_plain_file
from ..errors import CRSError, InputFileError, WindowError

__all__ = ["Window", "reproject"]


@dataclass(frozen=True, eq=False)
class Window:
    """A polygonal insertion window in a projected (metric) CRS, spatstat's ``owin`` analogue.

    Attributes
    ----------
    geometry : shapely.Polygon or shapely.MultiPolygon
        The window; holes and several parts are allowed.
    crs : pyproj.CRS or None
        Its CRS; ``None`` is a local Cartesian frame in metres (the lattice). Geographic CRSs
        are refused: call :meth:`to_utm` (or :meth:`to_crs`) on a geographic window first, or
        build it with ``Window.from_geometry(..., project=True)``.
    """

    geometry: BaseGeometry
    crs: pyproj.CRS | None = None

    def __post_init__(self) -> None:
        geom = self.geometry
        _check_geometry(geom)
        crs = as_crs(self.crs)
        if crs is not None and crs.is_geographic:
            msg = (
                f"window CRS {crs.name!r} is geographic (degrees); sampling needs metres: "
                "build it with Window.from_geometry(..., project=True) to use the local UTM "
                "zone, or reproject it first"
            )
            raise CRSError(msg)
        object.__setattr__(self, "crs", crs)
        shapely.prepare(geom)

    # -- constructors -------------------------------------------------------------------------
    @classmethod
    def rectangle(
        cls, xmin: float, ymin: float, xmax: float, ymax: float, *, crs: Any = None
    ) -> Window:
        """Build the axis-aligned rectangle ``[xmin, xmax] × [ymin, ymax]``.

        Parameters
        ----------
        xmin, ymin, xmax, ymax : float
            Finite bounds with ``xmin < xmax`` and ``ymin < ymax``.
        crs : pyproj.CRS-like, optional
            Its CRS (projected); default a local frame.

        Returns
        -------
        Window

        Raises
        ------
        oopgis.errors.WindowError
            Non-finite or empty bounds.
        """
        if not (np.isfinite([xmin, ymin, xmax, ymax]).all() and xmax > xmin and ymax > ymin):
            msg = f"rectangle bounds ({xmin}, {ymin}, {xmax}, {ymax}) need xmin < xmax, ymin < ymax"
            raise WindowError(msg)
        return cls(shapely.box(xmin, ymin, xmax, ymax), crs=crs)

    @classmethod
    def from_geometry(
        cls, geometry: BaseGeometry, *, crs: Any = None, project: bool = False
    ) -> Window:
        """Build a window from any shapely (Multi)Polygon.

        Parameters
        ----------
        geometry : shapely.Polygon or shapely.MultiPolygon
            Window shape.
        crs : pyproj.CRS-like, optional
            Its CRS.
        project : bool
            When ``crs`` is geographic, project the window to its local UTM zone instead of
            raising :class:`~oopgis.errors.CRSError`.

        Returns
        -------
        Window

        Raises
        ------
        oopgis.errors.WindowError
            Not a valid (Multi)Polygon of positive area.
        oopgis.errors.CRSError
            A geographic ``crs`` without ``project``.
        """
        if _is_geopandas(geometry):
            own, crs = as_crs(geometry.crs), as_crs(crs)
            if own is not None and crs is not None and not same_crs(own, crs):
                msg = f"the geometries' CRS ({crs_name(own)}) differs from crs ({crs_name(crs)})"
                raise CRSError(msg)
            crs = crs if crs is not None else own
            geometry = _union_polygons(geometry.geometry, "the GeoSeries", WindowError)
        crs = as_crs(crs)
        if crs is not None and crs.is_geographic and project:
            _check_geometry(geometry)
            return _project_to_utm(geometry, crs)
        return cls(geometry, crs=crs)

    @classmethod
    def from_gdf(cls, gdf: Any, *, to_crs: Any = None, make_valid: bool = False) -> Window:
        """Build the window of the union of the polygons of a GeoDataFrame or GeoSeries.

        The same rules as :meth:`from_file`: in ``to_crs`` when given, else in the frame's CRS,
        or in its local UTM zone when that is geographic; a frame without CRS is a local frame.

        Parameters
        ----------
        gdf : geopandas.GeoDataFrame or geopandas.GeoSeries
            Polygons (other geometry types are ignored).
        to_crs : pyproj.CRS-like, optional
            Target (projected) CRS, e.g. the network's.
        make_valid : bool
            Repair invalid polygons with ``shapely.make_valid``. Default: refuse them with the
            GEOS reason, as :meth:`from_file` does.

        Returns
        -------
        Window

        Raises
        ------
        oopgis.errors.WindowError
            Not a GeoDataFrame or GeoSeries, no polygon in it, or an invalid polygon (without
            ``make_valid``).
        oopgis.errors.CRSError
            A geographic ``to_crs``, or a ``to_crs`` for a frame that declares no CRS.
        """
        if not _is_geopandas(gdf):
            msg = f"gdf must be a geopandas GeoDataFrame or GeoSeries, got {type(gdf).__name__}"
            raise WindowError(msg)
        return _from_polygons(
            gdf.geometry,
            as_crs(gdf.crs),
            to_crs,
            "the GeoDataFrame",
            WindowError,
            make_valid=make_valid,
        )

    @classmethod
    def annulus(
        cls,
        center: tuple[float, float],
        r_inner: float,
        r_outer: float,
        *,
        crs: Any = None,
        quad_segs: int = 64,
    ) -> Window:
        """Build the ring between radii ``r_inner`` (>= 0) and ``r_outer`` around ``center``.

        Parameters
        ----------
        center : tuple of float
            ``(x, y)`` centre.
        r_inner, r_outer : float
            Radii, ``0 <= r_inner < r_outer``; ``r_inner = 0`` gives a disk.
        crs : pyproj.CRS-like, optional
            Its CRS (projected); default a local frame.
        quad_segs : int
            Segments per quarter circle of the polygonal approximation.

        Returns
        -------
        Window

        Raises
        ------
        oopgis.errors.WindowError
            Bad radii.
        """
        if not (0 <= r_inner < r_outer and np.isfinite(r_outer)):
            msg = f"annulus needs 0 <= r_inner < r_outer, got {r_inner}, {r_outer}"
            raise WindowError(msg)
        c = shapely.Point(center)
        try:
            ring = c.buffer(r_outer, quad_segs=quad_segs)
            if r_inner > 0:
                ring = ring.difference(c.buffer(r_inner, quad_segs=quad_segs))
        except shapely.errors.GEOSException as exc:
            msg = f"annulus with radii {r_inner}, {r_outer} cannot be built: {exc}"
            raise WindowError(msg) from None
        return cls(ring, crs=crs)

    @classmethod
    def homothetic(
        cls,
        bounds: Sequence[float] | BaseGeometry,
        factor: float,
        *,
        crs: Any = None,
    ) -> Window:
        """Scale a region about its centroid by ``factor`` in (0, 1] (a homothetic subregion).

        Parameters
        ----------
        bounds : sequence of float or shapely geometry
            ``(xmin, ymin, xmax, ymax)`` or a polygon (e.g. a network's hull).
        factor : float
            Scale factor in (0, 1].
        crs : pyproj.CRS-like, optional
            Its CRS (projected); default a local frame.

        Returns
        -------
        Window

        Raises
        ------
        oopgis.errors.WindowError
            A factor outside (0, 1], or bad bounds.
        """
        if not 0 < factor <= 1:
            msg = f"homothetic factor must lie in (0, 1], got {factor}"
            raise WindowError(msg)
        if isinstance(bounds, BaseGeometry):
            geom = bounds
        else:
            try:
                xmin, ymin, xmax, ymax = (float(v) for v in bounds)
            except (TypeError, ValueError):
                msg = f"homothetic bounds must be (xmin, ymin, xmax, ymax) or a polygon: {bounds!r}"
                raise WindowError(msg) from None
            geom = Window.rectangle(xmin, ymin, xmax, ymax).geometry
        c = geom.centroid
        return cls(shapely.affinity.scale(geom, factor, factor, origin=c), crs=crs)

    @classmethod
    def from_file(
        cls,
        path: str | Path,
        *,
        layer: str | int | None = None,
        to_crs: Any = None,
        make_valid: bool = False,
        allow_virtual: bool = False,
    ) -> Window:
        """Read the union of the polygons of a vector layer, in ``to_crs`` (or local UTM).

        Parameters
        ----------
        path : str or pathlib.Path
            Any OGR vector file (GeoPackage, GeoJSON, shapefile...).
        layer : str or int, optional
            Layer name or index; default the first.
        to_crs : pyproj.CRS-like, optional
            Target CRS (e.g. the network's). Default: the layer's CRS, or its local UTM zone when
            that is geographic.
        make_valid : bool
            Repair invalid polygons with ``shapely.make_valid`` (a self-intersecting bow-tie
            becomes two triangles). Default: refuse them with the GEOS reason.
        allow_virtual : bool
            Read GDAL virtual sources too (a VRT, ``/vsi...`` paths, URLs, archives), which
            can make GDAL read other files (:func:`oopgis.datasets.check_plain_file`).
            Default: refuse them.

        Returns
        -------
        Window

        Raises
        ------
        oopgis.errors.InputFileError
            Missing or unreadable file, a virtual source (without ``allow_virtual``), no
            polygon features, or an invalid polygon (without ``make_valid``).
        oopgis.errors.CRSError
            A geographic ``to_crs``, or a ``to_crs`` for a layer that declares no CRS.
        """
        import pyogrio

        check_plain_file(path, what="window file", allow_virtual=allow_virtual)
        path = Path(path)
        if not path.exists():
            msg = f"window file {str(path)!r} does not exist"
            raise InputFileError(msg)
        try:
            df = pyogrio.read_dataframe(path, layer=layer)
        except Exception as exc:  # pyogrio raises several DataSource errors
            msg = f"cannot read window file {str(path)!r}: {exc}"
            raise InputFileError(msg) from None
        return _from_polygons(
            df.geometry,
            as_crs(df.crs),
            to_crs,
            f"window file {str(path)!r}",
            InputFileError,
            make_valid=make_valid,
        )

    # -- queries ------------------------------------------------------------------------------
    @property
    def is_rectangle(self) -> bool:
        """True when the window is an axis-aligned rectangle (its own bounding box)."""
        cached = self.__dict__.get("_is_rectangle")
        if cached is None:
            g = self.geometry
            cached = (
                isinstance(g, shapely.Polygon)
                and not g.interiors
                and (abs(shapely.box(*g.bounds).area - g.area) <= 1e-12 * g.area)
            )
            object.__setattr__(self, "_is_rectangle", cached)
        return cached

    @property
    def area(self) -> float:
        """Area in CRS units squared."""
        return float(self.geometry.area)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)``."""
        xmin, ymin, xmax, ymax = self.geometry.bounds
        return float(xmin), float(ymin), float(xmax), float(ymax)

    def contains(self, xy: np.ndarray) -> np.ndarray:
        """Return the boolean mask of the points ``xy`` inside the closed window.

        Parameters
        ----------
        xy : numpy.ndarray
            ``(k, 2)`` points.

        Returns
        -------
        numpy.ndarray
            ``(k,)`` bool.
        """
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        return shapely.intersects_xy(self.geometry, xy[:, 0], xy[:, 1])

    def dilate(self, distance: float) -> Window:
        """Grow the window by ``distance`` (spatstat ``dilation``).

        Parameters
        ----------
        distance : float
            Buffer distance in CRS units.

        Returns
        -------
        Window
        """
        return Window(self.geometry.buffer(distance), crs=self.crs)

    def to_crs(self, crs: Any) -> Window:
        """Reproject to ``crs`` (must be projected).

        Parameters
        ----------
        crs : pyproj.CRS-like or None
            Target CRS; ``None`` only for a window already without CRS.

        Returns
        -------
        Window

        Raises
        ------
        oopgis.errors.CRSError
            Reprojecting from or to no CRS, or to a geographic CRS.
        """
        target = as_crs(crs)
        if self.crs is None or target is None:
            if self.crs == target:
                return self
            msg = "cannot reproject a window without a CRS (or to no CRS)"
            raise CRSError(msg)
        return reproject(self.geometry, self.crs, target)

    def __repr__(self) -> str:
        crs = self.crs.to_string() if self.crs is not None else "local"
        return f"Window({self.geometry.geom_type}, area={self.area:.6g}, crs={crs})"


def _check_geometry(geom: Any) -> None:
    """Raise WindowError unless ``geom`` is a valid, non-empty (Multi)Polygon of positive area."""
    if not isinstance(geom, (shapely.Polygon, shapely.MultiPolygon)):
        kind = getattr(geom, "geom_type", type(geom).__name__)
        msg = f"window geometry must be a Polygon or MultiPolygon, got {kind}"
        raise WindowError(msg)
    if geom.is_empty:
        msg = "window geometry is empty"
        raise WindowError(msg)
    if not geom.is_valid:
        msg = f"window geometry is invalid: {shapely.is_valid_reason(geom)}"
        raise WindowError(msg)
    if not geom.area > 0:
        msg = "window has zero area"
        raise WindowError(msg)


def _is_geopandas(value: Any) -> bool:
    """Tell whether ``value`` is a geopandas GeoSeries or GeoDataFrame."""
    if "geopandas" not in sys.modules:
        return False
    import geopandas as gpd

    return isinstance(value, (gpd.GeoSeries, gpd.GeoDataFrame))


def _union_polygons(
    geoms: Any, what: str, error: type[Exception], *, make_valid: bool = True
) -> BaseGeometry:
    """Return the valid union of the (Multi)Polygons of a GeoSeries, or raise ``error``.

    Without ``make_valid`` an invalid polygon is refused with its GEOS reason.
    """
    polys = geoms[geoms.geom_type.isin(["Polygon", "MultiPolygon"])]
    if polys.empty:
        msg = f"{what} has no polygon features"
        raise error(msg)
    if not make_valid:
        for i, g in enumerate(polys.values):
            if not shapely.is_valid(g):
                msg = (
                    f"{what}: polygon {i} is invalid ({shapely.is_valid_reason(g)}); fix it, "
                    "or repair it with --make-valid (make_valid=True)"
                )
                raise error(msg)
    return _polygonal(shapely.make_valid(shapely.union_all(polys.values)))


def _from_polygons(
    geoms: Any,
    src: pyproj.CRS | None,
    to_crs: Any,
    what: str,
    error: type[Exception],
    *,
    make_valid: bool,
) -> Window:
    """Window of the union of polygons in ``src``: in ``to_crs``, ``src`` or local UTM."""
    geom = _union_polygons(geoms, what, error, make_valid=make_valid)
    if to_crs is not None:
        if src is not None and not src.is_geographic:
            return Window(geom, crs=src).to_crs(to_crs)
        dst = as_crs(to_crs)
        assert dst is not None  # as_crs maps only None to None
        _check_projected(dst)
        if src is None:
            msg = f"{what} declares no CRS, so it cannot be reprojected to {crs_name(dst)}"
            raise CRSError(msg)
        return reproject(geom, src, dst)
    if src is not None and src.is_geographic:
        return _project_to_utm(geom, src)
    return Window(geom, crs=src)


def _polygonal(geom: BaseGeometry) -> BaseGeometry:
    if isinstance(geom, shapely.GeometryCollection) and not isinstance(
        geom, (shapely.MultiPolygon,)
    ):
        parts = [g for g in geom.geoms if isinstance(g, (shapely.Polygon, shapely.MultiPolygon))]
        geom = shapely.union_all(parts)
    return geom


def reproject(geom: BaseGeometry, src: pyproj.CRS, dst: pyproj.CRS) -> Window:
    """Build a window from ``geom`` in ``src``, densified and reprojected to the projected ``dst``.

    Parameters
    ----------
    geom : shapely geometry
        A (Multi)Polygon in ``src`` coordinates.
    src, dst : pyproj.CRS
        Source CRS, and the projected target CRS.

    Returns
    -------
    Window

    Raises
    ------
    oopgis.errors.CRSError
        A geographic ``dst``.
    """
    _check_projected(dst)
    tr = pyproj.Transformer.from_crs(src, dst, always_xy=True)
    # densify first so straight edges in one CRS stay faithful in the other
    dens = shapely.segmentize(geom, max(geom.length / 1000.0, 1e-9))
    out = shapely.transform(dens, lambda xy: np.column_stack(tr.transform(xy[:, 0], xy[:, 1])))
    return Window(shapely.make_valid(out), crs=dst)


def _check_projected(dst: pyproj.CRS) -> None:
    """Raise CRSError when the target CRS ``dst`` is geographic."""
    if dst.is_geographic:
        msg = f"target CRS {dst.name!r} is geographic; windows need a projected CRS"
        raise CRSError(msg)


def _project_to_utm(geom: BaseGeometry, src: pyproj.CRS) -> Window:
    to_ll = pyproj.Transformer.from_crs(src, "EPSG:4326", always_xy=True)
    c = geom.centroid
    lon, lat = to_ll.transform(c.x, c.y)
    return reproject(geom, src, utm_crs_for(lon, lat))
