"""Compositions (which types, how many, placed by which process) and sampling a field."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _validate
from ..errors import InvalidParameterError
from ..processes import (
    PointProcess,
    Uniform,
)
from ..window import Window
from .field import ObstacleField
from .marks import MARKS, RadiusSet, SensorModel, mean_marks

__all__ = ["Composition", "field_from_draws", "sample_field"]


@dataclass(frozen=True)
class Composition:
    """How many obstacles of each type, and which point process places them.

    Use the constructors :meth:`false_only`, :meth:`true_only`, :meth:`independent`
    (independent patterns per type) and :meth:`mixed_single` (one pattern, ``n_true`` of its
    points chosen uniformly at random as true: the paper's mixed case).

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
    def independent(
        cls, true_process: PointProcess | int, false_process: PointProcess | int
    ) -> Composition:
        """Build a composition of independent patterns for the true and the false obstacles.

        Not the paper's mixed case (one pattern, part of it true: :meth:`mixed_single`): for
        interacting or clustered processes the two differ a lot.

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
    def mixed(
        cls, true_process: PointProcess | int, false_process: PointProcess | int
    ) -> Composition:
        """Build independent patterns per type (deprecated name of :meth:`independent`).

        .. deprecated::
            ``mixed`` read as the paper's mixed case, which is :meth:`mixed_single`; use
            :meth:`independent` for independent patterns.

        Parameters
        ----------
        true_process, false_process : PointProcess or int
            The two point processes; an int ``n`` means ``Uniform(n)``.

        Returns
        -------
        Composition
        """
        msg = (
            "Composition.mixed builds independent patterns per type: call it "
            "Composition.independent; the paper's mixed case (one pattern, n_true of its "
            "points true) is Composition.mixed_single"
        )
        warnings.warn(msg, DeprecationWarning, stacklevel=2)
        return cls.independent(true_process, false_process)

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
    return field_from_draws(centers, truth, p, diag, window.crs, radius=radius, cost=cost, rng=rng)


def field_from_draws(
    centers: np.ndarray,
    truth: np.ndarray,
    p: np.ndarray,
    diag: dict,
    crs: Any,
    *,
    radius: float | np.ndarray | RadiusSet,
    cost: float | np.ndarray,
    rng: np.random.Generator,
) -> ObstacleField:
    """Build the field of sampled centres, truth and marks (the last step of :func:`sample_field`).

    A :class:`RadiusSet` draws each obstacle's radius and paired cost from ``rng``; the field
    then takes the few checks of :meth:`ObstacleField.from_samples`, or the full ones of
    :class:`ObstacleField` when those do not pass (which name what is wrong).

    Parameters
    ----------
    centers : numpy.ndarray
        ``(k, 2)`` centres, as a composition samples them.
    truth : numpy.ndarray
        ``(k,)`` bool.
    p : numpy.ndarray
        ``(k,)`` sensor marks.
    diag : dict
        The sampler's diagnostics, kept as ``meta["diagnostics"]``.
    crs : pyproj.CRS or None
        The centres' CRS.
    radius, cost : float or array, or RadiusSet
        As for :func:`sample_field`.
    rng : numpy.random.Generator
        The radii's stream (used only by a :class:`RadiusSet`).

    Returns
    -------
    ObstacleField
    """
    from_set = isinstance(radius, RadiusSet)
    if isinstance(radius, RadiusSet):
        radius, cost = radius.sample(len(centers), rng)
    meta = {"diagnostics": diag}
    field = ObstacleField.from_samples(centers, radius, truth, p, cost, crs, meta,
                                       from_set=from_set)  # fmt: skip
    if field is not None:
        return field
    return ObstacleField(
        centers=centers,
        radius=np.asarray(radius, dtype=np.float64),
        truth=truth,
        p=p,
        cost=np.asarray(cost, dtype=np.float64),
        crs=crs,
        meta={"diagnostics": diag},
    )
