"""The Strauss process conditioned on n points (regular patterns; γ = 0 is a hard core)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .. import _validate
from .._interrupt import deferred
from .._kernels import BRUTE_MAX, kernel
from ..errors import HardCoreError, HardCoreWarning, InvalidParameterError
from ..window import LineSupport, Window
from .base import Pattern, PointProcess, check_count, uniform_points

__all__ = ["STRAUSS_SWEEPS", "STRAUSS_SWEEPS_HARD_CORE", "Strauss"]

#: Default Metropolis–Hastings proposals per point, for γ > 0 and for the hard core (γ = 0),
#: whose uniform shifts are rarely accepted when dense. Checked in the tests: close-pair counts
#: at d/2, d, 1.5d and 2d agree with ten times more proposals (spatstat's rmh needed 1e5
#: proposals, 1000 per point, to clear n = 100, d = 7 in [10, 90]²).
STRAUSS_SWEEPS = 300
STRAUSS_SWEEPS_HARD_CORE = 1000


@dataclass(frozen=True)
class Strauss(PointProcess):
    """Strauss process conditioned on ``n`` points: density ∝ γ^s(x), s = pairs closer than d.

    Sampled by Metropolis–Hastings with shift proposals, as spatstat's
    ``rmh(model, start=list(n.start=n), control=rmhcontrol(p=1))``: a uniformly chosen point
    moves to a uniform new spot of the window, accepted with probability
    ``min(1, γ^(t_new − t_old))`` (t: that point's close neighbours); with γ = 0 iff the new spot
    has no close neighbour, so γ = 0 is a hard core whenever one is reachable. The chain starts
    from random sequential adsorption (a hard-core start where one is quickly found; points
    that find no free spot start uniform), or from a uniform pattern when γ = 1.

    On a :class:`~oopgis.window.LineSupport` (centres on the network) the same chain runs with
    spots drawn uniformly by length on the lines (start, repair and proposals alike); distances
    stay Euclidean, so the law is ∝ γ^s(x) with respect to length measure on the lines.

    Where the window cannot be packed (e.g. n = 100, d = 15, γ = 0 in [10, 90]²) the sampler
    still returns after its proposal budget, as spatstat does: the pattern's ``info`` reports
    the residual close pairs and a :class:`~oopgis.errors.HardCoreWarning` is issued
    (``strict=True`` raises :class:`~oopgis.errors.HardCoreError` instead). It never hangs.

    Parameters
    ----------
    n : int
        Number of points.
    d : float
        Interaction distance (pairs strictly closer than ``d`` interact).
    gamma : float
        Interaction parameter in [0, 1]: 1 is a binomial (CSR) pattern, 0 a hard core.
    proposals : int, optional
        MH proposals (the burn-in: the pattern is the chain's last state). Default
        ``STRAUSS_SWEEPS · n`` = 300 n, or ``STRAUSS_SWEEPS_HARD_CORE · n`` = 1000 n for γ = 0;
        the tests check these against ten times more proposals (close-pair counts and the
        L function).
    strict : bool
        Raise instead of warning when a hard core (γ = 0) is not reached.
    thin : int, optional
        Record the close-pair count every ``thin`` proposals (default ``n``: once per sweep)
        in ``info["trace"]``, the mixing diagnostic.

    Notes
    -----
    ``info`` of the returned :class:`Pattern`: ``proposals``, ``accepted``, ``acceptance``,
    ``close_pairs``, ``hard_core_reached`` (γ = 0 only), ``start`` ("rsa" or "uniform"),
    ``start_failures`` and ``trace`` (close pairs at the start, after every ``thin`` proposals
    and at the end). Without interaction (γ = 1, d = 0 or n < 2) the binomial pattern is
    drawn directly: ``proposals`` is then 0 and ``trace`` empty.
    """

    n: int
    d: float
    gamma: float
    proposals: int | None = None
    strict: bool = False
    thin: int | None = None
    name = "strauss"

    def __post_init__(self) -> None:
        object.__setattr__(self, "n", check_count("n", self.n))
        object.__setattr__(self, "d", _validate.real("d", self.d, minimum=0.0))
        g = _validate.real("gamma", self.gamma, minimum=0.0)
        if g > 1:
            msg = f"gamma must lie in [0, 1], got {self.gamma!r}"
            raise InvalidParameterError(msg)
        object.__setattr__(self, "gamma", g)
        if self.proposals is not None:
            object.__setattr__(self, "proposals", _validate.count("proposals", self.proposals))
        if self.thin is not None:
            thin = _validate.count("thin", self.thin)
            if thin < 1:
                msg = f"thin must be >= 1, got {self.thin!r}"
                raise InvalidParameterError(msg)
            object.__setattr__(self, "thin", thin)

    def default_proposals(self, window: Window) -> int:
        """Return the default proposal budget for ``window``.

        It is ``STRAUSS_SWEEPS · n`` (``STRAUSS_SWEEPS_HARD_CORE · n`` when γ = 0); proposals
        always land inside the window, whatever its shape.
        """
        sweeps = STRAUSS_SWEEPS_HARD_CORE if self.gamma == 0.0 else STRAUSS_SWEEPS
        return sweeps * self.n

    def _sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        n, d, gamma = self.n, self.d, self.gamma
        n_prop = self.proposals if self.proposals is not None else self.default_proposals(window)
        if n_prop > 1_000_000_000:
            msg = f"proposals = {n_prop} is too many (at most 1e9)"
            raise InvalidParameterError(msg)
        xmin, ymin, xmax, ymax, area = _frame(window)
        sx, sy = xmax - xmin, ymax - ymin
        if gamma == 1.0 or d == 0.0 or n < 2:
            from ..summaries.estimators import close_pairs  # scipy.spatial, only here

            # no interaction: the chain's stationary law is the binomial pattern itself
            xy = uniform_points(window, n, rng)
            info = {"n": n, "proposals": 0, "accepted": 0, "acceptance": 0.0,
                    "close_pairs": close_pairs(xy, d), "start": "uniform",
                    "start_failures": 0, "trace": np.zeros(0, np.int64)}  # fmt: skip
            if gamma == 0.0:
                info["hard_core_reached"] = info["close_pairs"] == 0
            return Pattern(xy, info)
        lines = isinstance(window, LineSupport)
        if not lines and not window.is_rectangle and area / (sx * sy) < 1e-6:
            msg = "window fills under 1e-6 of its bounding box; uniform sampling is not practical"
            raise InvalidParameterError(msg)
        # cells at least d wide (neighbours lie in the 3 x 3 block), at most 64 per side
        h = max(d, sx / 64, sy / 64)
        ncx = int(sx / h) + 1
        ncy = int(sy / h) + 1
        seed = int(rng.integers(0, 2**63 - 1))  # the chain's only draw from rng
        # the hard-core raster pays when most spots are blocked (disks cover the window about
        # once or more); sparse patterns accept most moves and are cheaper without it
        raster = gamma == 0.0 and n * np.pi * d * d > area
        thin = self.thin or n
        with deferred():  # Ctrl-C waits for the compiled chain (see :mod:`oopgis._interrupt`)
            if isinstance(window, LineSupport):
                # on the network: proposals are uniform spots on the lines (a symmetric
                # proposal, so the chain targets γ^s with respect to length measure);
                # distances Euclidean
                xy, s, accepted, failed, trace = kernel("strauss_lines_kernel")(
                    n, d, gamma, n_prop, 20, 20 * n, seed, *window.pieces,
                    xmin, ymin, h, ncx, ncy, thin, n <= BRUTE_MAX,
                )  # fmt: skip
            else:
                coords, ring_ptr = _rings(window)
                xy, s, accepted, failed, trace = kernel("strauss_kernel")(
                    n, d, gamma, n_prop, 20, 20 * n, seed, xmin, ymin, sx, sy,
                    window.is_rectangle, coords, ring_ptr, h, ncx, ncy, thin, n <= BRUTE_MAX,
                    raster,
                )  # fmt: skip
        info = {
            "n": n,
            "proposals": int(n_prop),
            "accepted": int(accepted),
            "acceptance": float(accepted / n_prop) if n_prop else 0.0,
            "close_pairs": int(s),
            "start": "rsa",
            "start_failures": int(failed),
            "trace": trace,
        }
        if gamma == 0.0:
            info["hard_core_reached"] = bool(s == 0)
            if s:
                msg = (
                    f"Strauss(n={n}, d={d:g}, gamma=0): the hard core was not reached in "
                    f"{n_prop} proposals; {s} pairs remain closer than d (the window cannot be "
                    "packed, or not quickly): the pattern is returned as spatstat's rmh would"
                )
                if self.strict:
                    raise HardCoreError(msg)
                warnings.warn(msg, HardCoreWarning, stacklevel=3)
        return Pattern(xy, info)


def _rings(window: Window) -> tuple[np.ndarray, np.ndarray]:
    """Every ring (exteriors and holes) of the window, flattened for :func:`_pip` (cached)."""
    cached = window.__dict__.get("_rings")
    if cached is None:
        import shapely

        rings = shapely.get_rings(shapely.get_parts(window.geometry))
        coords, index = shapely.get_coordinates(rings, return_index=True)
        ring_ptr = np.zeros(len(rings) + 1, dtype=np.int64)
        np.cumsum(np.bincount(index, minlength=len(rings)), out=ring_ptr[1:])
        cached = (np.ascontiguousarray(coords, dtype=np.float64), ring_ptr)
        object.__setattr__(window, "_rings", cached)
    return cached


def _frame(window: Window) -> tuple[float, float, float, float, float]:
    """Return the window's bounds and area (its measure for a line support), cached on it."""
    cached = window.__dict__.get("_frame")
    if cached is None:
        cached = (*window.bounds, float(window.area))
        object.__setattr__(window, "_frame", cached)
    return cached
