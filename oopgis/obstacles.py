"""Obstacle fields: disk centres, radii, truth, sensor marks and costs; compositions and sensors."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pyproj
from numba import njit

from . import _validate
from .errors import InvalidParameterError, ObstacleError
from .network import Network, _as_crs
from .processes import PointProcess, Uniform
from .window import Window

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
        object.__setattr__(self, "crs", _as_crs(self.crs))

    @classmethod
    def empty(cls, *, crs: Any = None) -> ObstacleField:
        """Return a field with no obstacles."""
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
        """Return the disks as shapely polygons (for display and output only; routing is exact)."""
        import shapely

        pts = shapely.points(self.centers)
        return shapely.buffer(pts, self.radius, quad_segs=quad_segs)

    def to_frame(self):
        """Return the field as a :class:`pandas.DataFrame` (one row per obstacle)."""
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
        """Draw a mark for each obstacle, in id order (one Beta draw per obstacle)."""
        truth = np.asarray(truth, dtype=bool)
        a = np.where(truth, self.true_beta[0], self.false_beta[0])
        b = np.where(truth, self.true_beta[1], self.false_beta[1])
        return rng.beta(a, b) if len(truth) else np.zeros(0)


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
        """Draw ``k`` (radius, cost) pairs uniformly from the set (one integer draw per obstacle,
        in id order); returns ``(radius, cost)`` arrays."""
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
        """Only false alarms, placed by ``process`` (an int ``n`` means ``Uniform(n)``)."""
        return cls(mode="independent", false_process=_proc(process))

    @classmethod
    def true_only(cls, process: PointProcess | int) -> Composition:
        """Only true obstacles, placed by ``process`` (an int ``n`` means ``Uniform(n)``)."""
        return cls(mode="independent", true_process=_proc(process))

    @classmethod
    def mixed(
        cls, true_process: PointProcess | int, false_process: PointProcess | int
    ) -> Composition:
        """Independent patterns for the true and the false obstacles."""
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
        """One pattern; exactly ``n_true`` (or ``true_fraction`` of) its points are true."""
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
        """Sample centres and truth; returns ``(centers, truth, diagnostics)``.

        Independent mode draws the true pattern, then the false one; ids list the true obstacles
        first. Single mode draws the pattern, then a uniform random subset of ``n_true`` points.
        """
        diag: dict = {}
        if self.mode == "independent":
            parts, truth = [], []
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
        if self.mode == "single":
            pts = self.process.sample(window, rng)
            diag.update(getattr(pts, "info", {}))
            pts = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
            k = len(pts)
            # round half up: a 0.25 share of 10 points gives 3 true ones
            n_t = self.n_true
            if n_t is None:
                n_t = int(np.floor(self.true_fraction * k + 0.5))
            if n_t > k:
                msg = f"n_true = {n_t} exceeds the {k} points of the pattern"
                raise InvalidParameterError(msg)
            truth = np.zeros(k, dtype=bool)
            truth[rng.choice(k, size=n_t, replace=False)] = True
            return pts, truth, diag
        msg = f"composition mode must be 'independent' or 'single', got {self.mode!r}"
        raise InvalidParameterError(msg)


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

    Returns
    -------
    ObstacleField
    """
    if not isinstance(rng, np.random.Generator):
        msg = f"rng must be a numpy.random.Generator, got {type(rng).__name__}"
        raise InvalidParameterError(msg)
    sensor = sensor or SensorModel()
    centers, truth, diag = composition.sample_centers(window, rng)
    p = sensor.sample(truth, rng)
    if isinstance(radius, RadiusSet):
        radius, cost = radius.sample(len(centers), rng)
    return ObstacleField(
        centers=centers,
        radius=radius,
        truth=truth,
        p=p,
        cost=cost,
        crs=window.crs,
        meta={"diagnostics": diag},
    )


# -- disk–edge incidence --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Incidence:
    """Which closed disks meet which edges.

    Edge-major CSR: the obstacles meeting edge ``e`` are ``obstacle[edge_ptr[e]:edge_ptr[e+1]]``
    in ascending id. ``obs_ptr``/``obs_edge`` is the obstacle-major transpose (edge order within
    an obstacle unspecified). Entry distances are computed on demand (:meth:`entry_distances`),
    since a traversal needs them only for the few edges where it disambiguates.
    """

    n_edges: int
    n_obstacles: int
    edge_ptr: np.ndarray
    obstacle: np.ndarray
    obs_ptr: np.ndarray
    obs_edge: np.ndarray

    @property
    def nnz(self) -> int:
        """Number of (edge, disk) pairs that meet."""
        return len(self.obstacle)

    @property
    def matrix(self):
        """Boolean ``scipy.sparse.csr_matrix`` of shape ``(n_edges, n_obstacles)``."""
        from scipy import sparse

        data = np.ones(self.nnz, dtype=bool)
        return sparse.csr_matrix(
            (data, self.obstacle, self.edge_ptr), shape=(self.n_edges, self.n_obstacles)
        )

    def pairs(self) -> np.ndarray:
        """``(nnz, 2)`` array of (edge, obstacle) pairs, edge-major, ascending."""
        edge = np.repeat(np.arange(self.n_edges), np.diff(self.edge_ptr))
        return np.column_stack([edge, self.obstacle])

    def entry_distances(self, network: Network, field: ObstacleField):
        """Per pair (edge-major order): distances along the edge from ``edges[e, 0]`` and from
        ``edges[e, 1]`` to the first point of the disk (0 when that end is inside it)."""
        coords, offsets = _edge_coords(network)
        pairs = self.pairs()
        ea = np.empty(self.nnz)
        eb = np.empty(self.nnz)
        for q, (e, o) in enumerate(pairs):
            c = field.centers[o]
            r2 = field.radius[o] ** 2
            ea[q] = _entry_distance(coords, offsets, e, False, c[0], c[1], r2)
            eb[q] = _entry_distance(coords, offsets, e, True, c[0], c[1], r2)
        return ea, eb

    @classmethod
    def from_pairs(
        cls, n_edges: int, n_obstacles: int, edge: np.ndarray, obstacle: np.ndarray
    ) -> Incidence:
        """Assemble from (edge, obstacle) pairs listed in ascending obstacle order."""
        edge = np.ascontiguousarray(edge, dtype=np.int64)
        obstacle = np.ascontiguousarray(obstacle, dtype=np.int64)
        if len(obstacle) > 1 and np.any(np.diff(obstacle) < 0):
            order = np.argsort(obstacle, kind="stable")
            edge, obstacle = edge[order], obstacle[order]
        edge_ptr, obs_sorted, obs_ptr = _assemble(n_edges, n_obstacles, edge, obstacle)
        return cls(n_edges, n_obstacles, edge_ptr, obs_sorted, obs_ptr, edge)


@njit(cache=True)
def _assemble(n_edges, n_obstacles, edge, obstacle):
    """Stable counting sort of obstacle-ordered pairs by edge (ids stay ascending per edge)."""
    edge_ptr = np.zeros(n_edges + 1, np.int64)
    for e in edge:
        edge_ptr[e + 1] += 1
    for i in range(n_edges):
        edge_ptr[i + 1] += edge_ptr[i]
    fill = edge_ptr[:-1].copy()
    out = np.empty(len(edge), np.int64)
    for q in range(len(edge)):
        e = edge[q]
        out[fill[e]] = obstacle[q]
        fill[e] += 1
    obs_ptr = np.zeros(n_obstacles + 1, np.int64)
    for o in obstacle:
        obs_ptr[o + 1] += 1
    for i in range(n_obstacles):
        obs_ptr[i + 1] += obs_ptr[i]
    return edge_ptr, out, obs_ptr


@njit(cache=True, inline="always")
def _seg_meets(ax, ay, dx, dy, ll, cx, cy, r2):
    """Closed disk (centre ``c``, squared radius ``r2``) meets segment ``a + t·d``, t ∈ [0, 1]?

    Either end inside decides at once; otherwise the squared distance from ``c`` to the
    segment's closest point ``a + clamp((c−a)·d / |d|², 0, 1)·d`` is compared with ``r2``.
    """
    px = cx - ax
    py = cy - ay
    if px * px + py * py <= r2:
        return True
    qx = px - dx
    qy = py - dy
    if qx * qx + qy * qy <= r2:
        return True
    if ll <= 0.0:
        return False
    tt = (px * dx + py * dy) / ll
    if tt <= 0.0 or tt >= 1.0:
        return False
    qx = tt * dx - px
    qy = tt * dy - py
    return qx * qx + qy * qy <= r2


@njit(cache=True)
def _entry_distance(coords, offsets, e, reverse, cx, cy, r2):
    """Distance along edge ``e``'s polyline (from its start, or its end when ``reverse``) to the
    first point of the closed disk; ``inf`` when they do not meet."""
    s0 = offsets[e]
    s1 = offsets[e + 1]
    run = 0.0
    nseg = s1 - s0 - 1
    for k in range(nseg):
        if reverse:
            ax = coords[s1 - 1 - k, 0]
            ay = coords[s1 - 1 - k, 1]
            bx = coords[s1 - 2 - k, 0]
            by = coords[s1 - 2 - k, 1]
        else:
            ax = coords[s0 + k, 0]
            ay = coords[s0 + k, 1]
            bx = coords[s0 + k + 1, 0]
            by = coords[s0 + k + 1, 1]
        dx = bx - ax
        dy = by - ay
        ll = dx * dx + dy * dy
        seg = np.sqrt(ll)
        if _seg_meets(ax, ay, dx, dy, ll, cx, cy, r2):
            px = cx - ax
            py = cy - ay
            da2 = px * px + py * py
            if da2 <= r2 or seg == 0.0:
                return run
            proj = (px * dx + py * dy) / seg
            half = r2 - (da2 - proj * proj)
            half = np.sqrt(half) if half > 0.0 else 0.0
            ent = proj - half
            if ent < 0.0:
                ent = 0.0
            elif ent > seg:
                ent = seg
            return run + ent
        run += seg
    return np.inf


@njit(cache=True)
def _grid_incidence(
    ax, ay, dx, dy, ll, mx, my, half, cell_ptr, cell_edges, x0, y0, h, ncx, ncy, hm, centers, radius
):
    """Straight-edge fast path: scan the grid cells of each disk's bounding box.

    Per-edge arrays are stored in cell order (position ``q`` holds edge ``cell_edges[q]``) so
    that a row of cells is one sequential run of memory.
    """
    k = len(centers)
    bbox = np.empty((k, 4), np.int64)
    cap = 0
    for o in range(k):
        reach = radius[o] + hm
        i0 = max(_fl((centers[o, 0] - reach - x0) / h, -1, ncx), 0)
        i1 = min(_fl((centers[o, 0] + reach - x0) / h, -1, ncx), ncx - 1)
        j0 = max(_fl((centers[o, 1] - reach - y0) / h, -1, ncy), 0)
        j1 = min(_fl((centers[o, 1] + reach - y0) / h, -1, ncy), ncy - 1)
        bbox[o, 0] = i0
        bbox[o, 1] = i1
        bbox[o, 2] = j0
        bbox[o, 3] = j1
        if i1 >= i0:
            for j in range(j0, j1 + 1):
                cap += cell_ptr[j * ncx + i1 + 1] - cell_ptr[j * ncx + i0]
    out_e = np.empty(cap, np.int64)
    out_o = np.empty(cap, np.int64)
    m = 0
    for o in range(k):
        cx = centers[o, 0]
        cy = centers[o, 1]
        r = radius[o]
        r2 = r * r
        if bbox[o, 1] < bbox[o, 0]:
            continue
        for j in range(bbox[o, 2], bbox[o, 3] + 1):
            q0 = cell_ptr[j * ncx + bbox[o, 0]]
            q1 = cell_ptr[j * ncx + bbox[o, 1] + 1]
            for q in range(q0, q1):
                ex = mx[q] - cx
                ey = my[q] - cy
                lim = r + half[q]
                if ex * ex + ey * ey > lim * lim * (1.0 + 1e-9):
                    continue
                if _seg_meets(ax[q], ay[q], dx[q], dy[q], ll[q], cx, cy, r2):
                    out_e[m] = cell_edges[q]
                    out_o[m] = o
                    m += 1
    return out_e[:m], out_o[:m]


@njit(cache=True, inline="always")
def _fl(v, lo, hi):
    """``floor(v)`` as an int, clamped to ``[lo, hi]`` before conversion (no overflow)."""
    if v < lo:
        return lo
    if v > hi:
        return hi
    return int(np.floor(v))


@njit(cache=True)
def _lattice_incidence(xy, nx, ny, diagonal, spacing, centers, radius):
    """Lattice fast path: each disk's chord on every grid row, column and diagonal line gives
    the few candidate edges analytically (widened by one edge at each end); each candidate is
    then decided by the same exact test as every other path, so results are identical.

    Edge ids follow :func:`oopgis.sources.lattice`: east, north, north-east, north-west blocks.
    """
    k = len(centers)
    e0 = ny * (nx - 1)
    e1 = (ny - 1) * nx
    e2 = (ny - 1) * (nx - 1)
    x0 = xy[0, 0]
    y0 = xy[0, 1]
    ne = e0 + e1 + (2 * e2 if diagonal else 0)
    cap = 0
    for o in range(k):
        span = min(2.0 * radius[o] / spacing + 6.0, float(nx + ny + 6))
        cap += min(int((4.0 if diagonal else 2.0) * span * span), ne)
    out_e = np.empty(cap, np.int64)
    out_o = np.empty(cap, np.int64)
    m = 0
    root2 = np.sqrt(2.0)
    for o in range(k):
        cx = centers[o, 0]
        cy = centers[o, 1]
        r2 = radius[o] * radius[o]
        fx = (cx - x0) / spacing
        fy = (cy - y0) / spacing
        rr = radius[o] / spacing
        # east edges (i, j) -> (i + 1, j), row by row
        for j in range(max(_fl(fy - rr, -2, ny) - 1, 0), min(_fl(fy + rr, -2, ny) + 2, ny)):
            d = j - fy
            w = rr * rr - d * d
            w = np.sqrt(w) if w > 0.0 else 0.0
            lo = max(_fl(fx - w, -2, nx) - 1, 0)
            hi = min(_fl(fx + w, -2, nx) + 1, nx - 2)
            for i in range(lo, hi + 1):
                a = j * nx + i
                b = a + 1
                dx = xy[b, 0] - xy[a, 0]
                dy = xy[b, 1] - xy[a, 1]
                if _seg_meets(xy[a, 0], xy[a, 1], dx, dy, dx * dx + dy * dy, cx, cy, r2):
                    out_e[m] = j * (nx - 1) + i
                    out_o[m] = o
                    m += 1
        # north edges (i, j) -> (i, j + 1), column by column
        for i in range(max(_fl(fx - rr, -2, nx) - 1, 0), min(_fl(fx + rr, -2, nx) + 2, nx)):
            d = i - fx
            w = rr * rr - d * d
            w = np.sqrt(w) if w > 0.0 else 0.0
            lo = max(_fl(fy - w, -2, ny) - 1, 0)
            hi = min(_fl(fy + w, -2, ny) + 1, ny - 2)
            for j in range(lo, hi + 1):
                a = j * nx + i
                b = a + nx
                dx = xy[b, 0] - xy[a, 0]
                dy = xy[b, 1] - xy[a, 1]
                if _seg_meets(xy[a, 0], xy[a, 1], dx, dy, dx * dx + dy * dy, cx, cy, r2):
                    out_e[m] = e0 + j * nx + i
                    out_o[m] = o
                    m += 1
        if not diagonal:
            continue
        reach = rr * root2
        # north-east edges (i, j) -> (i + 1, j + 1) on the lines i - j = q
        big = nx + ny + 4
        q0 = max(_fl(fx - fy - reach, -big, big) - 1, -(ny - 1))
        q1 = min(_fl(fx - fy + reach, -big, big) + 2, nx - 1)
        for q in range(q0, q1):
            mc = 0.5 * (fx + fy - q)
            perp = fx - fy - q
            w = 0.5 * (rr * rr - 0.5 * perp * perp)
            w = np.sqrt(w) if w > 0.0 else 0.0
            lo = max(_fl(mc - w, -big, big) - 1, 0, -q)
            hi = min(_fl(mc + w, -big, big) + 1, ny - 2, nx - 2 - q)
            for j in range(lo, hi + 1):
                i = j + q
                a = j * nx + i
                b = a + nx + 1
                dx = xy[b, 0] - xy[a, 0]
                dy = xy[b, 1] - xy[a, 1]
                if _seg_meets(xy[a, 0], xy[a, 1], dx, dy, dx * dx + dy * dy, cx, cy, r2):
                    out_e[m] = e0 + e1 + j * (nx - 1) + i
                    out_o[m] = o
                    m += 1
        # north-west edges (i + 1, j) -> (i, j + 1) on the lines (i + 1) + j = q
        q0 = max(_fl(fx + fy - reach, -big, 2 * big) - 1, 1)
        q1 = min(_fl(fx + fy + reach, -big, 2 * big) + 2, nx + ny - 1)
        for q in range(q0, q1):
            mc = 0.5 * (q - fx + fy)
            perp = q - fx - fy
            w = 0.5 * (rr * rr - 0.5 * perp * perp)
            w = np.sqrt(w) if w > 0.0 else 0.0
            lo = max(_fl(mc - w, -big, 2 * big) - 1, 0, q - nx + 1)
            hi = min(_fl(mc + w, -big, 2 * big) + 1, ny - 2, q - 1)
            for j in range(lo, hi + 1):
                i = q - j - 1
                a = j * nx + i + 1
                b = (j + 1) * nx + i
                dx = xy[b, 0] - xy[a, 0]
                dy = xy[b, 1] - xy[a, 1]
                if _seg_meets(xy[a, 0], xy[a, 1], dx, dy, dx * dx + dy * dy, cx, cy, r2):
                    out_e[m] = e0 + e1 + e2 + j * (nx - 1) + i
                    out_o[m] = o
                    m += 1
    return out_e[:m], out_o[:m]


@njit(cache=True)
def _polyline_hits(coords, offsets, cand_e, cand_o, centers, radius):
    """Exact closed disk vs polyline for candidate pairs."""
    n = len(cand_e)
    hit = np.zeros(n, np.bool_)
    for q in range(n):
        e = cand_e[q]
        o = cand_o[q]
        cx = centers[o, 0]
        cy = centers[o, 1]
        r2 = radius[o] * radius[o]
        for v in range(offsets[e], offsets[e + 1] - 1):
            ax = coords[v, 0]
            ay = coords[v, 1]
            dx = coords[v + 1, 0] - ax
            dy = coords[v + 1, 1] - ay
            if _seg_meets(ax, ay, dx, dy, dx * dx + dy * dy, cx, cy, r2):
                hit[q] = True
                break
    return hit


def _edge_coords(network: Network) -> tuple[np.ndarray, np.ndarray]:
    """Flattened edge polylines (oriented ``edges[:, 0]`` → ``edges[:, 1]``) and offsets."""
    cached = network._cache.get("edge_coords")
    if cached is None:
        if network.straight:
            coords = np.empty((2 * network.n_edges, 2))
            coords[0::2] = network.xy[network.edges[:, 0]]
            coords[1::2] = network.xy[network.edges[:, 1]]
            offsets = np.arange(0, 2 * network.n_edges + 1, 2, dtype=np.int64)
        else:
            import shapely

            coords, index = shapely.get_coordinates(network.geometry, return_index=True)
            offsets = np.zeros(network.n_edges + 1, dtype=np.int64)
            np.cumsum(np.bincount(index, minlength=network.n_edges), out=offsets[1:])
        cached = (np.ascontiguousarray(coords, dtype=np.float64), offsets)
        network._cache["edge_coords"] = cached
    return cached


def _edge_grid(network: Network) -> tuple:
    """Uniform grid of straight-edge midpoints (cell = the longest edge), cached on the network."""
    cached = network._cache.get("edge_grid")
    if cached is not None:
        return cached
    xy = network.xy
    a = xy[network.edges[:, 0]]
    b = xy[network.edges[:, 1]]
    d = b - a
    ll = (d * d).sum(axis=1)
    seglen = np.sqrt(ll)
    h = float(seglen.max()) if len(seglen) and seglen.max() > 0 else 1.0
    mid = 0.5 * (a + b)
    lo = mid.min(axis=0) if len(mid) else np.zeros(2)
    x0, y0 = float(lo[0]) - 1e-9, float(lo[1]) - 1e-9
    span = mid.max(axis=0) - (x0, y0) if len(mid) else np.ones(2)
    ncx, ncy = (np.floor(span / h).astype(np.int64) + 1).tolist()
    ci = np.minimum(((mid[:, 0] - x0) // h).astype(np.int64), ncx - 1)
    cj = np.minimum(((mid[:, 1] - y0) // h).astype(np.int64), ncy - 1)
    cell = cj * ncx + ci
    order = np.argsort(cell, kind="stable").astype(np.int64)
    cell_ptr = np.zeros(ncx * ncy + 1, dtype=np.int64)
    np.cumsum(np.bincount(cell, minlength=ncx * ncy), out=cell_ptr[1:])

    def c(v):
        return np.ascontiguousarray(v[order])

    grid = (
        c(a[:, 0]),
        c(a[:, 1]),
        c(d[:, 0]),
        c(d[:, 1]),
        c(ll),
        c(mid[:, 0]),
        c(mid[:, 1]),
        c(seglen / 2),
        cell_ptr,
        order,
        x0,
        y0,
        h,
        ncx,
        ncy,
        h / 2,
    )
    network._cache["edge_grid"] = grid
    return grid


def _strtree(network: Network):
    tree = network._cache.get("strtree")
    if tree is None:
        import shapely

        tree = shapely.STRtree(network.edge_geometries())
        network._cache["strtree"] = tree
    return tree


def incidence(network: Network, field: ObstacleField, *, method: str = "auto") -> Incidence:
    """Disk–edge incidence: which closed disks meet which edges.

    A disk ``D(x)`` meets edge ``e`` when the squared distance from its centre to the edge's
    geometry (any of its straight pieces) is at most ``r(x)²``.

    Parameters
    ----------
    network : Network
        The network; its spatial indexes are built once and cached on it.
    field : ObstacleField
        The obstacles.
    method : {"auto", "lattice", "grid", "strtree"}
        ``"lattice"``: analytic candidates on :func:`~oopgis.sources.lattice` networks;
        ``"grid"``: compiled scan of a uniform grid of straight edges (fast path);
        ``"strtree"``: shapely STRtree candidates, then the same exact test on each piece of the
        real edge geometry (general path). ``"auto"`` picks the grid for straight-edge
        networks (``"lattice"`` for lattices). All give identical incidence where they apply.

    Returns
    -------
    Incidence
    """
    if method == "auto":
        if network.grid is not None and network.straight:
            method = "lattice"
        else:
            method = "grid" if network.straight else "strtree"
    k = len(field)
    centers = np.ascontiguousarray(field.centers, dtype=np.float64)
    radius = np.ascontiguousarray(field.radius, dtype=np.float64)
    empty = k == 0 or network.n_edges == 0
    if method == "lattice":
        if network.grid is None or not network.straight:
            msg = "the lattice incidence path needs a network built by oopgis.lattice()"
            raise InvalidParameterError(msg)
        if empty:
            e = o = np.zeros(0, np.int64)
        else:
            nx_, ny_, diag = network.grid
            e, o = _lattice_incidence(network.xy, nx_, ny_, diag, network.spacing, centers, radius)
    elif method == "grid":
        if not network.straight:
            msg = "the grid incidence path needs straight edges; use method='strtree'"
            raise InvalidParameterError(msg)
        if empty:
            e = o = np.zeros(0, np.int64)
        else:
            e, o = _grid_incidence(*_edge_grid(network), centers, radius)
    elif method == "strtree":
        if empty:
            e = o = np.zeros(0, np.int64)
        else:
            import shapely

            tree = _strtree(network)
            coords, offsets = _edge_coords(network)
            # the tree only prunes (slightly inflated); the exact test below decides
            o, e = tree.query(
                shapely.points(centers), predicate="dwithin", distance=radius * (1 + 1e-9) + 1e-9
            )
            o = o.astype(np.int64)
            e = e.astype(np.int64)
            hit = _polyline_hits(coords, offsets, e, o, centers, radius)
            e, o = e[hit], o[hit]
    else:
        msg = f"incidence method must be auto, lattice, grid or strtree, got {method!r}"
        raise InvalidParameterError(msg)
    return Incidence.from_pairs(network.n_edges, k, e, o)


# -- compositions from named parameters (the CLI, designs) --------------------------------------
COUNT_PATTERNS = ("uniform", "poisson", "strauss")
CLUSTER_PATTERNS = ("matern", "thomas")


def build_composition(
    pattern: str,
    window: Window,
    *,
    n_true: int | None = None,
    n_false: int | None = None,
    n: int | None = None,
    true_share: float | None = None,
    mode: str = "independent",
    d: float | None = None,
    gamma: float | None = None,
    proposals: int | None = None,
    kappa: float | None = None,
    r0: float | None = None,
    sigma: float | None = None,
    mu: float | None = None,
) -> Composition:
    """A composition from a pattern name and its parameters, as the command line gives them.

    Counted patterns (``uniform``, ``poisson`` — counts are expected counts —, ``strauss``):

    - ``n`` given: one pattern of ``n`` points, ``n_true`` of them true (default
      ``true_share`` = ½ of them, rounded half up);
    - else ``n_true`` and ``n_false`` (default 25 each): independent patterns per type
      (``mode="independent"``), or one pattern of ``n_true + n_false`` points with ``n_true``
      chosen at random as true (``mode="single"``).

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
    """
    from .processes import MaternCluster, Poisson, Strauss, Thomas, Uniform

    pattern = str(pattern).lower()
    given = {
        "d": d, "gamma": gamma, "proposals": proposals, "kappa": kappa, "r0": r0,
        "sigma": sigma, "mu": mu,
    }  # fmt: skip
    allowed = {
        "uniform": set(),
        "poisson": set(),
        "strauss": {"d", "gamma", "proposals"},
        "matern": {"kappa", "r0", "mu"},
        "thomas": {"kappa", "sigma", "mu"},
    }
    if pattern not in allowed:
        msg = f"unknown pattern {pattern!r}; choose one of {sorted(allowed)}"
        raise InvalidParameterError(msg)
    stray = sorted(k for k, v in given.items() if v is not None and k not in allowed[pattern])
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

    if pattern in CLUSTER_PATTERNS:
        if n is not None or n_true is not None or n_false is not None:
            msg = f"{pattern} patterns have random counts: give true_share, not n or n_true/n_false"
            raise InvalidParameterError(msg)
        if kappa is None:
            msg = f"pattern {pattern!r} needs kappa (expected parents in the window)"
            raise InvalidParameterError(msg)
        kappa = _validate.real("kappa", kappa, minimum=0.0)
        mu = 10.0 if mu is None else mu
        if pattern == "matern":
            if r0 is None:
                msg = "pattern 'matern' needs r0 (the cluster radius)"
                raise InvalidParameterError(msg)
            proc = MaternCluster(r0=r0, mu=mu, parents=kappa)
        else:
            if sigma is None:
                msg = "pattern 'thomas' needs sigma (the offspring standard deviation)"
                raise InvalidParameterError(msg)
            proc = Thomas(sigma=sigma, mu=mu, parents=kappa)
        share = 0.5 if true_share is None else true_share
        return Composition.mixed_single(proc, true_fraction=share)

    if pattern == "strauss" and (d is None or gamma is None):
        msg = "pattern 'strauss' needs d (interaction distance) and gamma (interaction, 0..1)"
        raise InvalidParameterError(msg)

    def proc_for(k: int):
        if pattern == "uniform":
            return Uniform(k)
        if pattern == "poisson":
            return Poisson.with_mean(k, window)
        return Strauss(k, d, gamma, proposals=proposals)

    if n is not None:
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
        if pattern == "poisson":
            share = n_true / n if n else 0.0
            return Composition.mixed_single(proc_for(n), true_fraction=share)
        return Composition.mixed_single(proc_for(n), n_true=n_true)
    if true_share is not None:
        msg = "true_share needs n (one pattern of n points)"
        raise InvalidParameterError(msg)
    n_true = _validate.count("n_true", 25 if n_true is None else n_true)
    n_false = _validate.count("n_false", 25 if n_false is None else n_false)
    if mode == "single":
        total = n_true + n_false
        if pattern == "poisson":
            share = n_true / total if total else 0.0
            return Composition.mixed_single(proc_for(total), true_fraction=share)
        return Composition.mixed_single(proc_for(total), n_true=n_true)
    if n_true and n_false:
        return Composition.mixed(proc_for(n_true), proc_for(n_false))
    if n_true:
        return Composition.true_only(proc_for(n_true))
    return Composition.false_only(proc_for(n_false))
