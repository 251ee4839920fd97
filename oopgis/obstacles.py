"""Obstacle fields: disk centres, radii, truth, sensor marks and costs; compositions and sensors."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pyproj

from . import _validate
from ._crs import as_crs
from .errors import CRSError, InvalidParameterError, ObstacleError
from .processes import (
    CLUSTER_PATTERNS,
    MaternCluster,
    PointProcess,
    Poisson,
    Strauss,
    Thomas,
    Uniform,
    get_pattern,
)
from .processes.registry import PARAMETERS
from .window import Window

__all__ = [
    "MARKS",
    "MAX_OBSTACLES",
    "Composition",
    "ObstacleField",
    "RadiusSet",
    "SensorModel",
    "build_composition",
    "sample_field",
]


#: Upper bound on the number of obstacles in one field (memory guard for user input).
MAX_OBSTACLES = 1_000_000

#: How :func:`sample_field` gives marks: drawn from the Beta laws, or their means.
MARKS = ("sampled", "mean")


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


# -- sensor ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SensorModel:
    """Beta-distributed sensor marks: ``p ~ Beta(*true_beta)`` for true, ``Beta(*false_beta)`` else.

    Parameters
    ----------
    true_beta : tuple of float
        ``(a_T, b_T)``, default the paper's ``(6, 2)``.
    false_beta : tuple of float
        ``(a_F, b_F)``, default the paper's ``(2, 6)``.
    """

    true_beta: tuple[float, float] = (6.0, 2.0)
    false_beta: tuple[float, float] = (2.0, 6.0)

    def __post_init__(self) -> None:
        for name in ("true_beta", "false_beta"):
            value = getattr(self, name)
            try:
                a, b = (float(v) for v in value)
            except (TypeError, ValueError):
                msg = f"{name} must be a pair (a, b), got {value!r}"
                raise InvalidParameterError(msg) from None
            if not (np.isfinite(a) and np.isfinite(b) and a > 0 and b > 0):
                msg = f"{name} parameters must be finite and > 0, got ({a:g}, {b:g})"
                raise InvalidParameterError(msg)
            object.__setattr__(self, name, (a, b))

    def sample(self, truth: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Draw a mark for each obstacle, in id order (one Beta draw per obstacle).

        Parameters
        ----------
        truth : numpy.ndarray
            ``(k,)`` bool: the obstacles' true status.
        rng : numpy.random.Generator
            The source of randomness.

        Returns
        -------
        numpy.ndarray
            ``(k,)`` marks in [0, 1].
        """
        truth = np.asarray(truth, dtype=bool)
        k = len(truth)
        if k == 0:
            return np.zeros(0)
        # Beta draws are made one per obstacle in id order with that obstacle's parameters, so
        # a run of equal status drawn as one scalar-parameter call gives the same stream as the
        # per-obstacle arrays; it skips the array path's checks (20 µs a field). Used when the
        # status is in at most two runs (true then false, as independent patterns give).
        cuts = np.flatnonzero(truth[1:] != truth[:-1])
        if len(cuts) > 1:
            a = np.where(truth, self.true_beta[0], self.false_beta[0])
            b = np.where(truth, self.true_beta[1], self.false_beta[1])
            return rng.beta(a, b)
        bounds = (0, k) if len(cuts) == 0 else (0, int(cuts[0]) + 1, k)
        out = np.empty(k)
        for lo, hi in zip(bounds[:-1], bounds[1:], strict=False):
            ab = self.true_beta if truth[lo] else self.false_beta
            out[lo:hi] = rng.beta(ab[0], ab[1], size=hi - lo)
        return out


# -- heterogeneous radii --------------------------------------------------------------------------
@dataclass(frozen=True)
class RadiusSet:
    """Per-obstacle radii drawn uniformly from a set, each with its paired disambiguation cost.

    The paper's heterogeneous-radius comparison (§4.3) uses ``radii = (3, 4.5, 6, 7.5)`` with
    ``costs = (3, 5, 7, 9)``: a larger disk costs more to disambiguate.

    Parameters
    ----------
    radii : tuple of float
        Candidate radii (each > 0).
    costs : tuple of float
        The disambiguation cost paired with each radius (each >= 0), same length as ``radii``.
    """

    radii: tuple[float, ...]
    costs: tuple[float, ...]

    def __post_init__(self) -> None:
        try:
            radii = tuple(float(v) for v in self.radii)
            costs = tuple(float(v) for v in self.costs)
        except (TypeError, ValueError):
            msg = (
                f"radii and costs must be sequences of numbers, got {self.radii!r}, {self.costs!r}"
            )
            raise InvalidParameterError(msg) from None
        if not radii or len(radii) != len(costs):
            msg = f"radii and costs must be non-empty and of equal length, got {len(radii)} and "
            msg += f"{len(costs)}"
            raise InvalidParameterError(msg)
        if not all(np.isfinite(r) and r > 0 for r in radii):
            msg = f"radii must be finite and > 0, got {radii}"
            raise InvalidParameterError(msg)
        if not all(np.isfinite(c) and c >= 0 for c in costs):
            msg = f"costs must be finite and >= 0, got {costs}"
            raise InvalidParameterError(msg)
        object.__setattr__(self, "radii", radii)
        object.__setattr__(self, "costs", costs)

    def sample(self, k: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """Draw ``k`` (radius, cost) pairs uniformly from the set.

        Parameters
        ----------
        k : int
            Number of obstacles.
        rng : numpy.random.Generator
            The source of randomness: one integer draw per obstacle, in id order.

        Returns
        -------
        radius, cost : numpy.ndarray
            ``(k,)`` radii and their paired costs.
        """
        idx = rng.integers(0, len(self.radii), size=k)
        return np.asarray(self.radii)[idx], np.asarray(self.costs)[idx]


# -- compositions ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Composition:
    """How many obstacles of each type, and which point process places them.

    Use the constructors :meth:`false_only`, :meth:`true_only`, :meth:`mixed` (independent
    patterns per type) and :meth:`mixed_single` (one pattern, ``n_true`` of its points chosen
    uniformly at random as true, the paper's Strauss mixed case).

    Attributes
    ----------
    true_process, false_process : PointProcess or None
        Independent patterns per type (``mode == "independent"``).
    process : PointProcess or None
        The single pattern (``mode == "single"``).
    n_true : int or None
        Exact number of true points in the single pattern (or use ``true_fraction``).
    true_fraction : float or None
        Share of the single pattern's points chosen as true (rounded half up).
    """

    mode: str = "independent"
    true_process: PointProcess | None = None
    false_process: PointProcess | None = None
    process: PointProcess | None = None
    n_true: int | None = None
    true_fraction: float | None = None

    @classmethod
    def false_only(cls, process: PointProcess | int) -> Composition:
        """Build a composition of false alarms only.

        Parameters
        ----------
        process : PointProcess or int
            Their point process; an int ``n`` means ``Uniform(n)``.

        Returns
        -------
        Composition
        """
        return cls(mode="independent", false_process=_proc(process))

    @classmethod
    def true_only(cls, process: PointProcess | int) -> Composition:
        """Build a composition of true obstacles only.

        Parameters
        ----------
        process : PointProcess or int
            Their point process; an int ``n`` means ``Uniform(n)``.

        Returns
        -------
        Composition
        """
        return cls(mode="independent", true_process=_proc(process))

    @classmethod
    def mixed(
        cls, true_process: PointProcess | int, false_process: PointProcess | int
    ) -> Composition:
        """Build a composition of independent patterns for the true and the false obstacles.

        Parameters
        ----------
        true_process, false_process : PointProcess or int
            The two point processes; an int ``n`` means ``Uniform(n)``.

        Returns
        -------
        Composition
        """
        return cls(
            mode="independent", true_process=_proc(true_process), false_process=_proc(false_process)
        )

    @classmethod
    def mixed_single(
        cls,
        process: PointProcess | int,
        *,
        n_true: int | None = None,
        true_fraction: float | None = None,
    ) -> Composition:
        """Build a composition of one pattern, ``n_true`` (or ``true_fraction`` of) its points true.

        Parameters
        ----------
        process : PointProcess or int
            The point process; an int ``n`` means ``Uniform(n)``.
        n_true : int, optional
            Exact number of true points.
        true_fraction : float, optional
            Share of the points chosen as true, in [0, 1] (rounded half up).

        Returns
        -------
        Composition

        Raises
        ------
        oopgis.errors.InvalidParameterError
            Not exactly one of ``n_true`` and ``true_fraction``, or a bad value.
        """
        if (n_true is None) == (true_fraction is None):
            msg = "give exactly one of n_true and true_fraction"
            raise InvalidParameterError(msg)
        if n_true is not None:
            n_true = _validate.count("n_true", n_true)
        if true_fraction is not None:
            true_fraction = _validate.real("true_fraction", true_fraction, minimum=0.0)
            if true_fraction > 1:
                msg = f"true_fraction must lie in [0, 1], got {true_fraction!r}"
                raise InvalidParameterError(msg)
        return cls(
            mode="single",
            process=_proc(process),
            n_true=None if n_true is None else int(n_true),
            true_fraction=true_fraction,
        )

    def sample_centers(
        self, window: Window, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray, dict]:
        """Sample centres and truth.

        Independent mode draws the true pattern, then the false one; ids list the true obstacles
        first. Single mode draws the pattern, then a uniform random subset of ``n_true`` points.

        Parameters
        ----------
        window : Window
            Insertion window (or a :class:`~oopgis.window.LineSupport`).
        rng : numpy.random.Generator
            The only source of randomness.

        Returns
        -------
        centers : numpy.ndarray
            ``(k, 2)`` centres.
        truth : numpy.ndarray
            ``(k,)`` bool, True for the true obstacles.
        diagnostics : dict
            The samplers' ``info`` (prefixed ``true_`` / ``false_`` in independent mode).

        Raises
        ------
        oopgis.errors.InvalidParameterError
            An unknown mode, or more true points asked for than the pattern has.
        """
        if self.mode == "independent":
            return self._sample_independent(window, rng)
        if self.mode == "single":
            return self._sample_single(window, rng)
        msg = f"composition mode must be 'independent' or 'single', got {self.mode!r}"
        raise InvalidParameterError(msg)

    def _sample_independent(
        self, window: Window, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray, dict]:
        diag: dict = {}
        parts: list[np.ndarray] = []
        truth: list[np.ndarray] = []
        for label, proc, is_true in (
            ("true", self.true_process, True),
            ("false", self.false_process, False),
        ):
            if proc is None:
                continue
            pts = proc.sample(window, rng)
            diag.update({f"{label}_{k}": v for k, v in getattr(pts, "info", {}).items()})
            parts.append(np.asarray(pts, dtype=np.float64).reshape(-1, 2))
            truth.append(np.full(len(parts[-1]), is_true))
        if not parts:
            return np.zeros((0, 2)), np.zeros(0, dtype=bool), diag
        return np.concatenate(parts), np.concatenate(truth), diag

    def _sample_single(
        self, window: Window, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray, dict]:
        if self.process is None:
            msg = "a single-pattern composition needs a process: use Composition.mixed_single"
            raise InvalidParameterError(msg)
        diag: dict = {}
        pattern = self.process.sample(window, rng)
        diag.update(getattr(pattern, "info", {}))
        pts = np.asarray(pattern, dtype=np.float64).reshape(-1, 2)
        k = len(pts)
        # round half up: a 0.25 share of 10 points gives 3 true ones
        n_t = self.n_true
        if n_t is None:
            if self.true_fraction is None:
                msg = "give exactly one of n_true and true_fraction"
                raise InvalidParameterError(msg)
            n_t = int(np.floor(self.true_fraction * k + 0.5))
        if n_t > k:
            msg = f"n_true = {n_t} exceeds the {k} points of the pattern"
            raise InvalidParameterError(msg)
        truth = np.zeros(k, dtype=bool)
        truth[rng.choice(k, size=n_t, replace=False)] = True
        return pts, truth, diag


def _proc(process: PointProcess | int) -> PointProcess:
    if isinstance(process, PointProcess):
        return process
    if isinstance(process, (int, np.integer)) and not isinstance(process, bool):
        return Uniform(int(process))
    msg = f"expected a PointProcess or an obstacle count, got {process!r}"
    raise InvalidParameterError(msg)


def sample_field(
    window: Window,
    composition: Composition,
    rng: np.random.Generator,
    *,
    radius: float | np.ndarray | RadiusSet = 4.5,
    cost: float | np.ndarray = 5.0,
    sensor: SensorModel | None = None,
    marks: str = "sampled",
) -> ObstacleField:
    """Sample an obstacle field: centres and truth from ``composition``, then sensor marks.

    Parameters
    ----------
    window : Window
        Insertion window (projected CRS).
    composition : Composition
        Obstacle types, counts and point processes.
    rng : numpy.random.Generator
        The only source of randomness. Draw order: centres (true then false, or the single
        pattern then its true subset), then the marks in id order.
    radius, cost : float or array
        Disk radius and disambiguation cost, scalar or one per obstacle. ``radius`` may also be a
        :class:`RadiusSet`: each obstacle's radius is then drawn uniformly from the set, after
        the marks, and its paired cost replaces ``cost``.
    sensor : SensorModel, optional
        Beta sensor model; default the paper's Beta(6, 2) / Beta(2, 6).
    marks : {"sampled", "mean"}
        Each obstacle's mark drawn from its Beta law (default), or every true obstacle given
        ``a_T / (a_T + b_T)`` and every false one ``a_F / (a_F + b_F)``. The Beta draws are
        made and discarded either way, so the rest of the stream (radii) and hence the field
        but its marks are the same under both.

    Returns
    -------
    ObstacleField
    """
    if not isinstance(marks, str) or marks not in MARKS:
        msg = f"marks must be one of {', '.join(map(repr, MARKS))}, got {marks!r}"
        raise InvalidParameterError(msg)
    rng = _validate.generator("rng", rng)
    if not isinstance(composition, Composition):
        msg = f"composition must be a Composition, got {type(composition).__name__}"
        raise InvalidParameterError(msg)
    if not isinstance(window, Window):
        msg = f"window must be a Window, got {type(window).__name__}"
        raise InvalidParameterError(msg)
    sensor = sensor or SensorModel()
    centers, truth, diag = composition.sample_centers(window, rng)
    p = sensor.sample(truth, rng)
    if marks == "mean":
        p = mean_marks(sensor, truth)
    from_set = isinstance(radius, RadiusSet)
    if isinstance(radius, RadiusSet):
        radius, cost = radius.sample(len(centers), rng)
    meta = {"diagnostics": diag}
    field = _sampled_field(centers, radius, truth, p, cost, window.crs, meta, from_set=from_set)
    if field is not None:
        return field
    return ObstacleField(
        centers=centers,
        radius=np.asarray(radius, dtype=np.float64),
        truth=truth,
        p=p,
        cost=np.asarray(cost, dtype=np.float64),
        crs=window.crs,
        meta={"diagnostics": diag},
    )


def mean_marks(sensor: SensorModel, truth: np.ndarray) -> np.ndarray:
    """Every true obstacle's mark at ``a_T / (a_T + b_T)``, every false one's at its mean."""
    (at, bt), (af, bf) = sensor.true_beta, sensor.false_beta
    return np.where(truth, at / (at + bt), af / (af + bf))


def _sampled_field(centers, radius, truth, p, cost, crs, meta, *, from_set: bool
                   ) -> ObstacleField | None:  # fmt: skip
    """Return the sampled field with only the checks it needs, or None for the full ones.

    Truth and marks come from the composition and the sensor (bool, in [0, 1]); the centres
    are checked finite (a user's process could return anything), the caller's radius and cost
    when they are scalars. Arrays of a :class:`RadiusSet` (``from_set``) were checked when the
    set was built. Anything else goes through :class:`ObstacleField`, which names what is wrong.
    """
    arrays = sampled_arrays(centers, radius, truth, cost, crs, from_set=from_set)
    if arrays is None:
        return None
    return ObstacleField._unchecked(centers, arrays[0], truth.copy(), p, arrays[1], crs, meta)


def sampled_arrays(centers, radius, truth, cost, crs, *, from_set: bool
                    ) -> tuple[np.ndarray, np.ndarray] | None:  # fmt: skip
    """Run the checks of :func:`_sampled_field`; return ``(radius, cost)`` arrays, or None."""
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


# -- compositions from named parameters (the CLI, designs) --------------------------------------
def build_composition(
    pattern: str,
    window: Window,
    *,
    n_true: int | None = None,
    n_false: int | None = None,
    n: int | None = None,
    true_share: float | None = None,
    mode: str = "single",
    d: float | None = None,
    gamma: float | None = None,
    proposals: int | None = None,
    kappa: float | None = None,
    r0: float | None = None,
    sigma: float | None = None,
    mu: float | None = None,
) -> Composition:
    """Build a composition from a pattern name and its parameters, as the command line gives them.

    Counted patterns (``uniform``, ``poisson`` — counts are expected counts —, ``strauss``):

    - ``n`` given: one pattern of ``n`` points, ``n_true`` of them true (default
      ``true_share`` = ½ of them, rounded half up);
    - else ``n_true`` and ``n_false`` (default 25 each): one pattern of ``n_true + n_false``
      points with ``n_true`` chosen uniformly at random as true (``mode="single"``, the
      default: the paper's mixed case), or independent patterns per type
      (``mode="independent"``, an explicit choice). For interacting or clustered processes
      the two differ (one Strauss(100, 7, 0) pattern is more regular than two independent
      ones of 50).

    Cluster patterns (``matern``, ``thomas``) have random counts: one pattern, a ``true_share``
    (default ½) of its points chosen as true. ``kappa`` is the paper's κ, the expected number
    of parents in the window.

    Parameters
    ----------
    pattern : str
        ``uniform``, ``poisson``, ``strauss``, ``matern`` or ``thomas``.
    window : Window
        The insertion window (for expected counts).
    n_true, n_false, n, true_share, mode
        Counts and composition, see above.
    d, gamma, proposals
        Strauss interaction distance, interaction parameter and MH proposals.
    kappa, r0, sigma, mu
        Cluster parameters: expected parents in the window, Matérn cluster radius, Thomas
        offspring standard deviation, mean offspring per parent (default 10).

    Returns
    -------
    Composition

    Raises
    ------
    oopgis.errors.InvalidParameterError
        An unknown pattern or mode, parameters the pattern does not take, a missing required
        parameter, bad values, or counts that do not add up.
    """
    spec = get_pattern(pattern)
    pattern = spec.name
    given = {
        "d": d, "gamma": gamma, "proposals": proposals, "kappa": kappa, "r0": r0,
        "sigma": sigma, "mu": mu,
    }  # fmt: skip
    stray = sorted(k for k, v in given.items() if v is not None and k not in spec.parameter_names)
    if stray:
        msg = f"parameter(s) {', '.join(stray)} do not apply to pattern {pattern!r}"
        raise InvalidParameterError(msg)
    if mode not in ("independent", "single"):
        msg = f"composition mode must be 'independent' or 'single', got {mode!r}"
        raise InvalidParameterError(msg)
    if true_share is not None:
        true_share = _validate.real("true_share", true_share, minimum=0.0)
        if true_share > 1:
            msg = f"true_share must lie in [0, 1], got {true_share!r}"
            raise InvalidParameterError(msg)
    missing = [k for k in spec.required if given[k] is None]

    if pattern in CLUSTER_PATTERNS:
        if n is not None or n_true is not None or n_false is not None:
            msg = f"{pattern} patterns have random counts: give true_share, not n or n_true/n_false"
            raise InvalidParameterError(msg)
        if missing:
            what = ", ".join(f"{k} ({PARAMETERS[k].help.split(': ', 1)[-1]})" for k in missing)
            msg = f"pattern {pattern!r} needs {what}"
            raise InvalidParameterError(msg)
        return _cluster_composition(pattern, kappa, r0, sigma, mu, true_share)

    if missing:
        msg = "pattern 'strauss' needs d (interaction distance) and gamma (interaction, 0..1)"
        raise InvalidParameterError(msg)
    proc_for = _counted_process(pattern, window, d, gamma, proposals)
    if n is not None:
        return _composition_of_n(proc_for, pattern, n, n_true, n_false, true_share)
    if true_share is not None:
        msg = "true_share needs n (one pattern of n points)"
        raise InvalidParameterError(msg)
    return _composition_by_type(proc_for, pattern, mode, n_true, n_false)


def _given(name: str, value: float | None) -> float:
    """Return a parameter that :func:`build_composition` has checked is given."""
    if value is None:  # not reached: the pattern registry's required parameters are checked
        msg = f"parameter {name} is missing"
        raise InvalidParameterError(msg)
    return value


def _cluster_composition(
    pattern: str,
    kappa: float | None,
    r0: float | None,
    sigma: float | None,
    mu: float | None,
    true_share: float | None,
) -> Composition:
    """One cluster pattern (``matern`` or ``thomas``), a ``true_share`` of its points true."""
    kappa = _validate.real("kappa", kappa, minimum=0.0)
    mu = _given("mu", PARAMETERS["mu"].default if mu is None else mu)
    if pattern == "matern":
        proc: PointProcess = MaternCluster(r0=_given("r0", r0), mu=mu, parents=kappa)
    else:
        proc = Thomas(sigma=_given("sigma", sigma), mu=mu, parents=kappa)
    share = 0.5 if true_share is None else true_share
    return Composition.mixed_single(proc, true_fraction=share)


def _counted_process(
    pattern: str, window: Window, d: float | None, gamma: float | None, proposals: int | None
) -> Callable[[int], PointProcess]:
    """Return the maker of a counted pattern (``uniform``, ``poisson``, ``strauss``) of k points."""

    def proc_for(k: int) -> PointProcess:
        if pattern == "uniform":
            return Uniform(k)
        if pattern == "poisson":
            return Poisson.with_mean(k, window)
        return Strauss(k, _given("d", d), _given("gamma", gamma), proposals=proposals)

    return proc_for


def _single_pattern(
    proc_for: Callable[[int], PointProcess], pattern: str, total: int, n_true: int
) -> Composition:
    """One pattern of ``total`` points, ``n_true`` of them true (a share of them for Poisson)."""
    if pattern == "poisson":
        share = n_true / total if total else 0.0
        return Composition.mixed_single(proc_for(total), true_fraction=share)
    return Composition.mixed_single(proc_for(total), n_true=n_true)


def _composition_of_n(
    proc_for: Callable[[int], PointProcess],
    pattern: str,
    n: int,
    n_true: int | None,
    n_false: int | None,
    true_share: float | None,
) -> Composition:
    """One pattern of ``n`` points: ``n_true`` given, or ``n - n_false``, or a share of ``n``."""
    n = _validate.count("n", n)
    if n_true is None:
        if n_false is not None:
            n_true = n - _validate.count("n_false", n_false)
        else:
            n_true = int(np.floor((0.5 if true_share is None else true_share) * n + 0.5))
    n_true = _validate.count("n_true", n_true)
    if n_true > n or (n_false is not None and n_true + n_false != n):
        msg = f"n_true = {n_true} and n_false = {n_false} do not add up to n = {n}"
        raise InvalidParameterError(msg)
    return _single_pattern(proc_for, pattern, n, n_true)


def _composition_by_type(
    proc_for: Callable[[int], PointProcess],
    pattern: str,
    mode: str,
    n_true: int | None,
    n_false: int | None,
) -> Composition:
    """``n_true`` true and ``n_false`` false points (default 25 each), as ``mode`` says."""
    n_true = _validate.count("n_true", 25 if n_true is None else n_true)
    n_false = _validate.count("n_false", 25 if n_false is None else n_false)
    if mode == "single":
        return _single_pattern(proc_for, pattern, n_true + n_false, n_true)
    if n_true and n_false:
        return Composition.mixed(proc_for(n_true), proc_for(n_false))
    if n_true:
        return Composition.true_only(proc_for(n_true))
    return Composition.false_only(proc_for(n_false))
