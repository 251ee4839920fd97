"""The obstacle field: disk centres, radii, truth, sensor marks and costs, and its frames."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pyproj

from .._crs import as_crs
from ..errors import CRSError, ObstacleError

__all__ = ["MAX_OBSTACLES", "ObstacleField", "sampled_arrays"]

#: Upper bound on the number of obstacles in one field (memory guard for user input).
MAX_OBSTACLES = 1_000_000


def _broadcast(name: str, value: Any, k: int) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 0:
        return np.full(k, float(arr))
    arr = arr.reshape(-1)
    if len(arr) != k:
        msg = f"{name} has {len(arr)} values for {k} obstacles"
        raise ObstacleError(msg)
    return arr.copy()


@dataclass(frozen=True, eq=False)
class ObstacleField:
    """Disk obstacles with their true status and the sensor's probability marks.

    Attributes
    ----------
    centers : numpy.ndarray
        ``(k, 2)`` disk centres in the network's CRS.
    radius : numpy.ndarray
        ``(k,)`` disk radii (> 0).
    truth : numpy.ndarray
        ``(k,)`` bool, True for a truly blocking obstacle, False for a false alarm.
    p : numpy.ndarray
        ``(k,)`` sensor marks in [0, 1]: the probability the sensor gives to "true".
    cost : numpy.ndarray
        ``(k,)`` disambiguation costs ``c(x)`` (>= 0).
    crs : pyproj.CRS or None
        CRS of the centres.
    """

    centers: np.ndarray
    radius: np.ndarray
    truth: np.ndarray
    p: np.ndarray
    cost: np.ndarray
    crs: pyproj.CRS | None = None
    meta: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        centers = np.asarray(self.centers, dtype=np.float64)
        if centers.size == 0:
            centers = centers.reshape(0, 2)
        if centers.ndim != 2 or centers.shape[1] != 2:
            msg = f"obstacle centers must have shape (k, 2), got {centers.shape}"
            raise ObstacleError(msg)
        k = len(centers)
        if k > MAX_OBSTACLES:
            msg = f"obstacle count {k} exceeds the maximum of {MAX_OBSTACLES}"
            raise ObstacleError(msg)
        if not np.isfinite(centers).all():
            msg = "obstacle centers must be finite"
            raise ObstacleError(msg)
        radius = _broadcast("radius", self.radius, k)
        p = _broadcast("p", self.p, k)
        cost = _broadcast("cost", self.cost, k)
        truth = np.asarray(self.truth)
        if truth.ndim == 0 and truth.dtype != bool and truth.item() not in (0, 1):
            msg = f"truth must be boolean (or 0/1), got {truth.item()!r}"
            raise ObstacleError(msg)
        truth = np.full(k, bool(truth)) if truth.ndim == 0 else truth.reshape(-1)
        if len(truth) != k:
            msg = f"truth has {len(truth)} values for {k} obstacles"
            raise ObstacleError(msg)
        if truth.dtype != bool:
            if not np.isin(truth, (0, 1)).all():
                msg = "truth must be boolean (or 0/1)"
                raise ObstacleError(msg)
            truth = truth.astype(bool)
        if k and not (np.isfinite(radius).all() and radius.min() > 0):
            msg = f"radius must be finite and > 0, got min {radius.min():g}"
            raise ObstacleError(msg)
        if k and not (np.isfinite(p).all() and p.min() >= 0 and p.max() <= 1):
            msg = f"sensor marks p must lie in [0, 1], got range [{p.min():g}, {p.max():g}]"
            raise ObstacleError(msg)
        if k and not (np.isfinite(cost).all() and cost.min() >= 0):
            msg = f"disambiguation cost must be finite and >= 0, got min {cost.min():g}"
            raise ObstacleError(msg)
        for name, value in (
            ("centers", centers),
            ("radius", radius),
            ("truth", truth.copy()),
            ("p", p),
            ("cost", cost),
        ):
            value = np.ascontiguousarray(value)
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "crs", as_crs(self.crs))

    @classmethod
    def _unchecked(cls, centers, radius, truth, p, cost, crs, meta) -> ObstacleField:
        """Build a field from arrays valid by construction (the samplers'), skipping the checks.

        The arrays must already be what ``__post_init__`` would store: float64 ``(k, 2)``
        centres, ``(k,)`` float64 radius/p/cost and bool truth (all finite and in range), and
        ``crs`` a :class:`pyproj.CRS` or None. They are made read-only in place.
        """
        self = object.__new__(cls)
        for name, value in (("centers", centers), ("radius", radius), ("truth", truth),
                            ("p", p), ("cost", cost)):  # fmt: skip
            value = np.ascontiguousarray(value)
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "crs", crs)
        object.__setattr__(self, "meta", meta)
        return self

    @classmethod
    def from_samples(cls, centers, radius, truth, p, cost, crs, meta, *, from_set: bool
                     ) -> ObstacleField | None:  # fmt: skip
        """Return a sampled field with only the checks it needs, or None for the full ones.

        Truth and marks come from the composition and the sensor (bool, in [0, 1]); the
        centres are checked finite (a user's process could return anything), the caller's
        radius and cost when they are scalars. Arrays of a :class:`RadiusSet` (``from_set``)
        were checked when the set was built. On None, build the field with
        :class:`ObstacleField` itself, which names what is wrong.

        Parameters
        ----------
        centers : numpy.ndarray
            ``(k, 2)`` float64 centres.
        radius, cost : float or numpy.ndarray
            Scalars, or ``(k,)`` arrays.
        truth : numpy.ndarray
            ``(k,)`` bool.
        p : numpy.ndarray
            ``(k,)`` marks in [0, 1].
        crs : pyproj.CRS or None
            The centres' CRS.
        meta : dict
            The field's metadata.
        from_set : bool
            The radius and cost arrays come from a :class:`RadiusSet`.

        Returns
        -------
        ObstacleField or None
        """
        arrays = sampled_arrays(centers, radius, truth, cost, crs, from_set=from_set)
        if arrays is None:
            return None
        return cls._unchecked(centers, arrays[0], truth.copy(), p, arrays[1], crs, meta)

    @classmethod
    def empty(cls, *, crs: Any = None) -> ObstacleField:
        """Return a field with no obstacles.

        Parameters
        ----------
        crs : pyproj.CRS-like, optional
            CRS of the (absent) centres.

        Returns
        -------
        ObstacleField
        """
        z = np.zeros(0)
        return cls(np.zeros((0, 2)), z, z.astype(bool), z, z, crs=crs)

    def __len__(self) -> int:
        return len(self.centers)

    @property
    def marks(self) -> np.ndarray:
        """Alias of :attr:`p`, the sensor marks."""
        return self.p

    @property
    def n_true(self) -> int:
        """Number of truly blocking obstacles."""
        return int(self.truth.sum())

    @property
    def n_false(self) -> int:
        """Number of false alarms."""
        return len(self) - self.n_true

    def disks(self, *, quad_segs: int = 16) -> np.ndarray:
        """Return the disks as shapely polygons (for display and output only; routing is exact).

        Parameters
        ----------
        quad_segs : int
            Segments per quarter circle of each polygon.

        Returns
        -------
        numpy.ndarray
            ``(k,)`` shapely Polygons, in id order.
        """
        import shapely

        pts = shapely.points(self.centers)
        return shapely.buffer(pts, self.radius, quad_segs=quad_segs)

    def to_frame(self):
        """Return the field as a :class:`pandas.DataFrame` (one row per obstacle).

        Returns
        -------
        pandas.DataFrame
            Columns ``id``, ``x``, ``y``, ``radius``, ``truth``, ``p`` and ``cost``.
        """
        import pandas as pd

        return pd.DataFrame(
            {
                "id": np.arange(len(self), dtype=np.int64),
                "x": self.centers[:, 0],
                "y": self.centers[:, 1],
                "radius": self.radius,
                "truth": self.truth,
                "p": self.p,
                "cost": self.cost,
            }
        )

    def to_gdf(self, *, quad_segs: int = 16):
        """Return the field as a GeoDataFrame of disk polygons in its CRS.

        Parameters
        ----------
        quad_segs : int
            Segments per quarter circle of each disk polygon (display only; the exact centres
            and radii are the columns).

        Returns
        -------
        geopandas.GeoDataFrame
            Columns ``id``, ``x``, ``y``, ``radius``, ``truth``, ``p``, ``cost`` and the disk
            ``geometry``, one row per obstacle in id order; :meth:`from_gdf` reads it back.
        """
        import geopandas as gpd

        cols = self.to_frame()
        cols["truth"] = self.truth.astype(bool)
        disks = self.disks(quad_segs=quad_segs) if len(self) else np.zeros(0, dtype=object)
        geom = gpd.GeoSeries(np.asarray(disks, dtype=object), crs=self.crs)
        return gpd.GeoDataFrame(cols, geometry=geom, crs=self.crs)

    @classmethod
    def from_gdf(
        cls,
        gdf: Any,
        *,
        radius: Any = None,
        truth: Any = None,
        p: Any = None,
        cost: Any = None,
        crs: Any = None,
    ) -> ObstacleField:
        """Build a field from a (Geo)DataFrame: points, disk polygons or ``x``/``y`` columns.

        Centres are the ``x``/``y`` columns when present (exact, as :meth:`to_gdf` and the
        GeoPackage layers write them), else the point geometries, else the polygons' centroids.
        Each of ``radius``, ``truth``, ``p`` and ``cost`` is the argument when given (a scalar
        or one value per row), else the column of that name; a missing ``radius`` of disk
        polygons is their circumradius (exact for :meth:`disks`' polygons). Rows are ordered
        by ``id`` when that column exists.

        Parameters
        ----------
        gdf : geopandas.GeoDataFrame or pandas.DataFrame
            The obstacles, one row each.
        radius, truth, p, cost : scalar or array_like, optional
            Values overriding (or standing in for) the columns.
        crs : pyproj.CRS-like, optional
            CRS of a plain DataFrame; a GeoDataFrame's own CRS must agree with it.

        Returns
        -------
        ObstacleField

        Raises
        ------
        oopgis.errors.ObstacleError
            A missing column, empty (NULL) values, or invalid values.
        oopgis.errors.CRSError
            When ``crs`` differs from the GeoDataFrame's CRS.
        """
        import pandas as pd

        if not isinstance(gdf, pd.DataFrame):
            msg = f"obstacles must be a GeoDataFrame or DataFrame, got {type(gdf).__name__}"
            raise ObstacleError(msg)
        crs = _frame_crs(gdf, crs)
        if "id" in gdf.columns:
            gdf = gdf.sort_values("id", kind="stable")
        centers, circumradius = _frame_centers(gdf)
        given = {"radius": radius, "truth": truth, "p": p, "cost": cost}
        if given["radius"] is None and "radius" not in gdf.columns:
            given["radius"] = circumradius
        values: dict[str, Any] = {}
        missing = []
        for name, value in given.items():
            if value is not None:
                values[name] = value
            elif name in gdf.columns:
                values[name] = _frame_column(gdf, name)
            else:
                missing.append(name)
        if missing:
            have = ", ".join(str(c) for c in gdf.columns) or "none"
            msg = f"obstacles lack the column(s) {', '.join(missing)} (has: {have})"
            raise ObstacleError(msg)
        return cls(centers=centers, crs=crs, **values)


# -- frames ---------------------------------------------------------------------------------------
def _frame_crs(frame: Any, crs: Any) -> pyproj.CRS | None:
    """Return the CRS of an obstacle frame: ``crs``, or the GeoDataFrame's (they must agree)."""
    own = as_crs(getattr(frame, "crs", None)) if hasattr(frame, "geometry") else None
    if own is not None and own.name.startswith("Undefined"):  # GeoPackage's local SRS
        own = None
    given = as_crs(crs)
    if given is not None and own is not None and not given.equals(own):
        msg = f"the obstacles' CRS ({own.name}) differs from crs ({given.name})"
        raise CRSError(msg)
    return given if given is not None else own


def _frame_column(frame: Any, name: str) -> np.ndarray:
    col = frame[name]
    if col.isna().any():
        msg = f"column {name!r} of the obstacles has empty (NULL) values"
        raise ObstacleError(msg)
    return col.to_numpy()


def _frame_centers(frame: Any) -> tuple[np.ndarray, np.ndarray | None]:
    """Return the centres of an obstacle frame and, for disk polygons, their circumradii."""
    import shapely

    if {"x", "y"} <= set(frame.columns):
        xy = np.column_stack([_frame_column(frame, "x"), _frame_column(frame, "y")])
        return xy.astype(np.float64), None
    geom = getattr(frame, "geometry", None) if hasattr(frame, "geometry") else None
    if geom is None:
        msg = "obstacles need x/y columns or point or polygon geometries"
        raise ObstacleError(msg)
    geom = np.asarray(geom.to_numpy(), dtype=object)
    if len(geom) and (shapely.is_missing(geom) | shapely.is_empty(geom)).any():
        msg = "obstacles have empty geometries"
        raise ObstacleError(msg)
    kinds = shapely.get_type_id(geom)
    if (kinds == 0).all():
        return shapely.get_coordinates(geom).reshape(-1, 2), None
    if (kinds == 3).all():
        centres = shapely.get_coordinates(shapely.centroid(geom)).reshape(-1, 2)
        return centres, shapely.minimum_bounding_radius(geom)
    msg = "obstacle geometries must all be points or all (disk) polygons"
    raise ObstacleError(msg)


def sampled_arrays(centers, radius, truth, cost, crs, *, from_set: bool
                    ) -> tuple[np.ndarray, np.ndarray] | None:  # fmt: skip
    """Run the checks of :meth:`ObstacleField.from_samples`; return ``(radius, cost)``, or None."""
    k = len(centers)
    r, c = np.asarray(radius), np.asarray(cost)
    if r.ndim == 0 and c.ndim == 0:
        rv, cv = float(r), float(c)
        if not (math.isfinite(rv) and rv > 0 and math.isfinite(cv) and cv >= 0):
            return None
        r, c = np.full(k, rv), np.full(k, cv)
    elif not (from_set and r.shape == c.shape == (k,) and r.dtype == c.dtype == np.float64):
        return None
    if not (centers.dtype == np.float64 and centers.shape == (k, 2) and truth.dtype == bool):
        return None
    if k > MAX_OBSTACLES or not isinstance(crs, (pyproj.CRS, type(None))):
        return None
    if k and not np.isfinite(centers).all():
        return None
    return r, c
