"""What the sensor says of each disk (Beta marks) and the radii a disk may have."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameterError

__all__ = ["MARKS", "RadiusSet", "SensorModel", "mean_marks"]

#: How :func:`sample_field` gives marks: drawn from the Beta laws, or their means.
MARKS = ("sampled", "mean")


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
        # per-obstacle arrays; it skips the array path's checks (dear per field). Used when the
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


def mean_marks(sensor: SensorModel, truth: np.ndarray) -> np.ndarray:
    """Every true obstacle's mark at ``a_T / (a_T + b_T)``, every false one's at its mean."""
    (at, bt), (af, bf) = sensor.true_beta, sensor.false_beta
    return np.where(truth, at / (at + bt), af / (af + bf))
