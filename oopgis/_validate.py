"""Shared checks of scalar parameters, raising oopgis errors that name the parameter."""

from __future__ import annotations

import numbers
import re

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


#: One safe file-name component: letters, digits, ``.``, ``_``, ``+``, ``-``; no leading dot.
_SAFE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9._+-]{0,99}")


def safe_name(name: str, value, *, error=InvalidParameterError) -> str:
    """Return ``value`` if it can name a file or folder on its own, else raise ``error``.

    Names read from designs and manifests become folder names (``OUT/<name>``): one path
    component of at most 100 safe characters, so none can climb out (``..``), be absolute,
    hide (``.x``) or be empty.
    """
    if not isinstance(value, str) or not _SAFE_NAME.fullmatch(value):
        msg = (
            f"{name} must be one file-name component of letters, digits, '.', '_', '+' and "
            f"'-' (at most 100, not starting with '.' or '-'), got {value!r}"
        )
        raise error(msg)
    return value


def generator(name: str, value, *, error=InvalidParameterError) -> np.random.Generator:
    """Return ``value`` if it is a ``numpy.random.Generator`` (the only source of randomness)."""
    if not isinstance(value, np.random.Generator):
        msg = f"{name} must be a numpy.random.Generator, got {type(value).__name__}"
        raise error(msg)
    return value
