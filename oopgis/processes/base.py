"""Point-process base classes and the binomial (uniform) and Poisson processes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from ..errors import InvalidParameterError
from ..window import LineSupport, Window, measure

__all__ = [
    "MAX_POINTS",
    "Pattern",
    "PointProcess",
    "Poisson",
    "Uniform",
    "check_count",
    "poisson_count",
    "uniform_points",
]

#: Largest number of points one pattern may hold (guards against typos such as n=1e9).
MAX_POINTS = 1_000_000


class Pattern(np.ndarray):
    """A ``(k, 2)`` float array of points that also carries ``info`` (sampler diagnostics)."""

    info: dict

    def __new__(cls, xy: np.ndarray, info: dict | None = None) -> Pattern:
        """Return ``xy`` as a ``(k, 2)`` float pattern carrying ``info``."""
        obj = np.asarray(xy, dtype=np.float64).reshape(-1, 2).view(cls)
        obj.info = dict(info or {})
        return obj

    def __array_finalize__(self, obj) -> None:
        self.info = getattr(obj, "info", {})


class PointProcess:
    """Base class: a point process in a window's projected coordinates.

    :meth:`sample` checks its arguments once and dispatches to the private hook ``_sample``
    that every process implements (scipy.stats' shape), so no subclass repeats the checks.
    """

    name: str = "process"

    def sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        """Draw one pattern in ``window`` using ``rng`` only.

        Parameters
        ----------
        window : Window
            Insertion window (or a :class:`~oopgis.window.LineSupport`: points on its lines).
        rng : numpy.random.Generator
            The only source of randomness.

        Returns
        -------
        Pattern
            A ``(k, 2)`` array of points carrying the sampler's ``info``.
        """
        rng = _validate.generator("rng", rng)
        if not isinstance(window, Window):
            msg = f"window must be an oopgis Window, got {type(window).__name__}"
            raise InvalidParameterError(msg)
        return self._sample(window, rng)

    def _sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        raise NotImplementedError

    def params(self) -> dict:
        """Parameters as a flat dict (for output tables)."""
        return {k: v for k, v in self.__dict__.items() if not k.startswith("_")}


def check_count(name: str, n: int) -> int:
    """``n`` as a checked point count (a non-negative integer up to :data:`MAX_POINTS`)."""
    n = _validate.count(name, n)
    if n > MAX_POINTS:
        msg = f"{name} = {n} exceeds the maximum of {MAX_POINTS} points per pattern"
        raise InvalidParameterError(msg)
    return n


def uniform_points(window: Window, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` independent uniform points in ``window``.

    An axis-aligned rectangle is sampled directly; any other window by rejection from its
    bounding box; a :class:`~oopgis.window.LineSupport` uniformly by length on its lines.
    Batches are sized from the window's fill ratio so the loop runs a handful of times; the
    points are the first ``n`` accepted draws in draw order, so the result depends only on
    ``rng``'s state.
    """
    n = check_count("n", n)
    rng = _validate.generator("rng", rng)
    if n == 0:
        return np.zeros((0, 2))
    if isinstance(window, LineSupport):
        # on the network: uniform by length on the window's lines
        return window.sample_uniform(n, rng)
    xmin, ymin, xmax, ymax = window.bounds
    if window.is_rectangle:
        # axis-aligned rectangle (the paper's window): direct draws, nothing rejected
        return rng.uniform((xmin, ymin), (xmax, ymax), size=(n, 2))
    fill = window.area / ((xmax - xmin) * (ymax - ymin))
    if fill < 1e-6:
        msg = "window fills under 1e-6 of its bounding box; uniform sampling is not practical"
        raise InvalidParameterError(msg)
    out = np.empty((n, 2))
    have = 0
    while have < n:
        m = int(np.ceil((n - have) / fill * 1.1)) + 8
        xy = rng.uniform((xmin, ymin), (xmax, ymax), size=(m, 2))
        xy = xy[window.contains(xy)]
        take = min(len(xy), n - have)
        out[have : have + take] = xy[:take]
        have += take
    return out


@dataclass(frozen=True)
class Uniform(PointProcess):
    """Binomial process: exactly ``n`` independent uniform points in the window.

    Parameters
    ----------
    n : int
        Number of points.
    """

    n: int
    name = "uniform"

    def __post_init__(self) -> None:
        object.__setattr__(self, "n", check_count("n", self.n))

    def _sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        return Pattern(uniform_points(window, self.n, rng), {"n": self.n})


@dataclass(frozen=True)
class Poisson(PointProcess):
    """Homogeneous Poisson process with ``intensity`` points per unit area.

    On a :class:`~oopgis.window.LineSupport` (centres on the network) the intensity is per unit
    *length* of the lines and the points are uniform by length on them.

    Parameters
    ----------
    intensity : float
        Points per unit area (CRS units²), or per unit length on a line support. Use
        :meth:`with_mean` to give the expected count.
    """

    intensity: float
    name = "poisson"

    def __post_init__(self) -> None:
        lam = _validate.real("intensity", self.intensity, minimum=0.0)
        object.__setattr__(self, "intensity", lam)

    @classmethod
    def with_mean(cls, mean: float, window: Window) -> Poisson:
        """Poisson process with ``mean`` expected points in ``window``."""
        mean = _validate.real("expected count", mean, minimum=0.0)
        return cls(mean / measure(window))

    def _sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        mean = self.intensity * measure(window)
        if mean > MAX_POINTS:
            msg = f"expected count {mean:g} exceeds the maximum of {MAX_POINTS} points"
            raise InvalidParameterError(msg)
        n = int(rng.poisson(mean))
        return Pattern(uniform_points(window, n, rng), {"n": n, "mean": mean})


def poisson_count(mean: float, rng: np.random.Generator, what: str) -> int:
    """Draw a Poisson(``mean``) count of ``what``, refused above :data:`MAX_POINTS` expected."""
    if mean > MAX_POINTS:
        msg = f"expected {what} {mean:g} exceed the maximum of {MAX_POINTS}"
        raise InvalidParameterError(msg)
    return int(rng.poisson(mean))
