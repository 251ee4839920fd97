"""Sensor calibration: Beta laws of the marks of true and false obstacles, by maximum likelihood."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import special

from ._files import read_json
from .errors import InputFileError, InvalidParameterError, ObstacleError
from .obstacles import ObstacleField, SensorModel

__all__ = ["BetaFit", "SensorCalibration", "calibrate_sensor", "fit_beta", "read_sensor"]

#: Largest sensor file read (1 MiB): one holds two Beta laws and their fits, a few KiB with a
#: whole ``oopgis fit --json`` summary.
SENSOR_MAX_BYTES = 2**20


@dataclass(frozen=True)
class BetaFit:
    """A Beta(a, b) law fitted by maximum likelihood.

    Attributes
    ----------
    a, b : float
        The estimates.
    se_a, se_b : float
        Standard errors from the inverse Fisher information at the estimate.
    a_ci, b_ci : tuple of float
        Wald intervals at ``level`` on the log scale (``exp(log â ± z se_a / â)``).
    n : int
        Marks fitted.
    level : float
        Interval level.
    """

    a: float
    b: float
    se_a: float
    se_b: float
    a_ci: tuple[float, float]
    b_ci: tuple[float, float]
    n: int
    level: float

    def to_dict(self) -> dict[str, Any]:
        """Plain values (for JSON)."""
        return {
            "a": self.a,
            "b": self.b,
            "se_a": self.se_a,
            "se_b": self.se_b,
            "a_ci": list(self.a_ci),
            "b_ci": list(self.b_ci),
            "n": self.n,
            "level": self.level,
        }


def fit_beta(p: Any, *, level: float = 0.95, what: str = "marks") -> BetaFit:
    """Fit Beta(a, b) to marks in (0, 1) by maximum likelihood (Newton on the score).

    The log-likelihood is ``n [(a − 1) m1 + (b − 1) m2 − log B(a, b)]`` with ``m1`` and ``m2`` the
    means of ``log p`` and ``log(1 − p)``; the start is the method-of-moments estimate.

    Parameters
    ----------
    p : array_like
        At least 2 marks strictly between 0 and 1, not all equal.
    level : float
        Level of the intervals.
    what : str
        Name of the marks in error messages.

    Returns
    -------
    BetaFit
    """
    x = np.asarray(p, dtype=np.float64).reshape(-1)
    if len(x) < 2:
        msg = f"fitting a Beta law to the {what} needs at least 2 of them, got {len(x)}"
        raise ObstacleError(msg)
    if not np.isfinite(x).all() or (x <= 0).any() or (x >= 1).any():
        msg = f"the {what} must lie strictly between 0 and 1 for a Beta fit"
        raise ObstacleError(msg)
    if not 0 < level < 1:
        msg = f"level must lie in (0, 1), got {level!r}"
        raise InvalidParameterError(msg)
    mean, var = float(x.mean()), float(x.var())
    if var <= 0:
        msg = f"the {what} are all equal; a Beta law cannot be fitted"
        raise ObstacleError(msg)
    common = max(mean * (1 - mean) / var - 1.0, 1e-3)
    th = np.log([mean * common, (1 - mean) * common])
    m1, m2 = float(np.log(x).mean()), float(np.log1p(-x).mean())
    for _ in range(200):  # Newton in (log a, log b), which keeps a, b > 0
        a, b = np.exp(th)
        g = np.array(
            [
                m1 - special.digamma(a) + special.digamma(a + b),
                m2 - special.digamma(b) + special.digamma(a + b),
            ]
        )
        t_ab = special.polygamma(1, a + b)
        info = np.array(
            [[special.polygamma(1, a) - t_ab, -t_ab], [-t_ab, special.polygamma(1, b) - t_ab]]
        )
        jac = info * np.outer([a, b], [a, b])  # d score / d log-params (minus the gradient terms)
        step = np.linalg.solve(jac - np.diag(g * [a, b]), g * [a, b])
        th = th + np.clip(step, -2.0, 2.0)
        if float(np.abs(step).max()) < 1e-12:
            break
    a, b = (float(v) for v in np.exp(th))
    t_ab = special.polygamma(1, a + b)
    info = len(x) * np.array(
        [[special.polygamma(1, a) - t_ab, -t_ab], [-t_ab, special.polygamma(1, b) - t_ab]]
    )
    cov = np.linalg.inv(info)
    se_a, se_b = math.sqrt(cov[0, 0]), math.sqrt(cov[1, 1])
    from scipy.stats import norm

    z = float(norm.ppf(0.5 + level / 2.0))
    a_ci = (a * math.exp(-z * se_a / a), a * math.exp(z * se_a / a))
    b_ci = (b * math.exp(-z * se_b / b), b * math.exp(z * se_b / b))
    return BetaFit(a, b, se_a, se_b, a_ci, b_ci, len(x), float(level))


@dataclass(frozen=True)
class SensorCalibration:
    """Beta laws of the marks of true and of false obstacles.

    Attributes
    ----------
    true, false : BetaFit
        The two fits.
    """

    true: BetaFit
    false: BetaFit

    def sensor(self) -> SensorModel:
        """Return the fitted :class:`~oopgis.obstacles.SensorModel` (for ``route``, ``compare``)."""
        return SensorModel((self.true.a, self.true.b), (self.false.a, self.false.b))

    def to_dict(self) -> dict[str, Any]:
        """Plain values (for JSON)."""
        return {
            "true": self.true.to_dict(),
            "false": self.false.to_dict(),
            "true_beta": [self.true.a, self.true.b],
            "false_beta": [self.false.a, self.false.b],
        }


def calibrate_sensor(
    field: ObstacleField | Any, *, truth: Any = None, level: float = 0.95
) -> SensorCalibration:
    """Fit the Beta laws of the sensor's marks of true and of false obstacles.

    Parameters
    ----------
    field : ObstacleField or array_like
        Obstacles whose truth became known (``truth`` and ``p``), or the marks ``p`` themselves
        with ``truth`` given.
    truth : array_like of bool, optional
        The true status, when ``field`` holds marks only.
    level : float
        Level of the intervals.

    Returns
    -------
    SensorCalibration
    """
    if isinstance(field, ObstacleField):
        p, tr = field.p, field.truth
    else:
        if truth is None:
            msg = "give truth with the marks (or an ObstacleField)"
            raise InvalidParameterError(msg)
        p = np.asarray(field, dtype=np.float64).reshape(-1)
        tr = np.asarray(truth, dtype=bool).reshape(-1)
        if len(tr) != len(p):
            msg = f"truth has {len(tr)} values for {len(p)} marks"
            raise ObstacleError(msg)
    return SensorCalibration(
        fit_beta(p[tr], level=level, what="marks of true obstacles"),
        fit_beta(p[~tr], level=level, what="marks of false obstacles"),
    )


def _beta_pair(path: str, data: dict[str, Any], key: str) -> tuple[float, float]:
    """Return the ``[a, b]`` of ``key`` in a sensor file, checked (two finite numbers > 0)."""
    if key not in data:
        msg = f"sensor file {path!r} has no {key!r} (give [a, b], as oopgis fit --calibrate writes)"
        raise InputFileError(msg)
    value = data[key]
    ok = isinstance(value, list) and len(value) == 2
    ok = ok and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    if not ok or not all(math.isfinite(v) and v > 0 for v in value):
        msg = f"sensor file {path!r}: {key} must be two finite numbers > 0 [a, b], got {value!r}"
        raise InputFileError(msg)
    return float(value[0]), float(value[1])


def read_sensor(path: str | os.PathLike[str]) -> SensorModel:
    """Read the Beta laws of a sensor from a JSON file (``oopgis fit --calibrate``'s).

    The file holds an object with ``true_beta`` and ``false_beta``, each ``[a, b]`` (what
    ``oopgis fit --calibrate --sensor-out FILE.json`` writes, :meth:`SensorCalibration.to_dict`);
    the whole ``oopgis fit --calibrate --json`` summary, with those under ``sensor``, is read too.

    Parameters
    ----------
    path : path-like
        The JSON file.

    Returns
    -------
    SensorModel

    Raises
    ------
    oopgis.errors.InputFileError
        The file is missing or unreadable, not JSON, or its Beta laws are missing or malformed
        (the message names the file and what is wrong).
    """
    name = os.fspath(path)
    data = read_json(name, what="sensor file", max_bytes=SENSOR_MAX_BYTES)
    if isinstance(data, dict) and "true_beta" not in data and isinstance(data.get("sensor"), dict):
        data = data["sensor"]  # a whole ``oopgis fit --json`` summary
    if not isinstance(data, dict):
        msg = f"sensor file {name!r} must hold a JSON object, got {type(data).__name__}"
        raise InputFileError(msg)
    return SensorModel(_beta_pair(name, data, "true_beta"), _beta_pair(name, data, "false_beta"))
