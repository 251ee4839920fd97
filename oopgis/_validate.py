"""Shared checks of scalar parameters, raising oopgis errors that name the parameter."""

from __future__ import annotations

import dataclasses
import numbers
import re
import warnings
from collections.abc import Mapping
from typing import Any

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


def fold_legacy(
    func: str, legacy: Mapping[str, Any], *given: tuple[str, type, Any], stacklevel: int = 3
) -> list[Any]:
    """Return a loader's option objects with its deprecated flat keywords folded in.

    Parameters
    ----------
    func : str
        The loader's name (in the messages).
    legacy : mapping of str
        The flat keywords the loader took before its option objects.
    *given : tuple of (str, type, object or None)
        Each option keyword, its class and the object passed for it (``None``: the class's
        defaults).
    stacklevel : int
        Of the warning: 3 names the caller of the function calling this one.

    Returns
    -------
    list
        The option objects, in the order of ``given``.

    Raises
    ------
    TypeError
        A keyword no option object has, or one whose object was passed too.
    """
    out = [cls() if obj is None else obj for _, cls, obj in given]
    if not legacy:
        return out
    left = dict(legacy)
    hints = []
    for i, (keyword, cls, obj) in enumerate(given):
        mine = {f.name: left.pop(f.name) for f in dataclasses.fields(cls) if f.name in left}
        if not mine:
            continue
        if obj is not None:
            msg = f"{func}() got {keyword}= and its field(s) {', '.join(mine)} as keywords"
            raise TypeError(msg)
        out[i] = cls(**mine)
        hints.append(f"{keyword}={cls.__name__}({', '.join(f'{k}=...' for k in mine)})")
    if left:
        msg = f"{func}() got an unexpected keyword argument {next(iter(left))!r}"
        raise TypeError(msg)
    msg = f"{func}({', '.join(f'{k}=' for k in legacy)}) is deprecated: pass {', '.join(hints)}"
    warnings.warn(msg, DeprecationWarning, stacklevel=stacklevel)
    return out
