"""Shared checks of scalar parameters, raising oopgis errors that name the parameter."""

from __future__ import annotations

import numbers

import numpy as np

from .errors import InvalidParameterError


def count(name: str, value, *, maximum: int | None = None, error=InvalidParameterError) -> int:
    """Return ``value`` as a non-negative int, or raise ``error`` naming ``name``."""
    ok = isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))
    if not ok and isinstance(value, (float, np.floating)) and np.isfinite(value):
        ok = float(value).is_integer()
    if not ok or value < 0:
        msg = f"{name} must be a non-negative integer, got {value!r}"
        raise error(msg)
    if maximum is not None and value > maximum:
        msg = f"{name} = {value} exceeds the maximum of {maximum}"
        raise error(msg)
    return int(value)


def real(
    name: str,
    value,
    *,
    minimum: float | None = None,
    positive: bool = False,
    error=InvalidParameterError,
) -> float:
    """Return ``value`` as a finite float (optionally ``>= minimum`` or ``> 0``), else raise."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.floating)):
        msg = f"{name} must be a number, got {value!r}"
        raise error(msg)
    v = float(value)
    if not np.isfinite(v):
        msg = f"{name} must be finite, got {value!r}"
        raise error(msg)
    if positive and not v > 0:
        msg = f"{name} must be > 0, got {value!r}"
        raise error(msg)
    if minimum is not None and v < minimum:
        msg = f"{name} must be >= {minimum:g}, got {value!r}"
        raise error(msg)
    return v
