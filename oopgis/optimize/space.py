"""Search spaces: which pattern parameters an optimisation varies, and over which ranges."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import InvalidParameterError
from ..processes import get_pattern
from ..processes.registry import PARAMETERS, Parameter

__all__ = ["COUNT_SEARCH", "Range", "SearchSpace", "parse_search"]

#: Searchable composition keys besides the registry's pattern parameters: the true share (of
#: one pattern of ``n`` points, or of a cluster pattern) and the number of true points of ``n``.
COUNT_SEARCH: dict[str, Parameter] = {
    "true_share": Parameter("true_share", "share of true obstacles", maximum=1.0),
    "n_true": Parameter("n_true", "true obstacles among n", integer=True),
}

#: Parameters that are not placement parameters (the sampler's budget), never searched.
_NOT_SEARCHABLE = ("proposals",)


@dataclass(frozen=True)
class Range:
    """A closed search range ``[low, high]`` of one parameter.

    Attributes
    ----------
    name : str
        The parameter (a keyword of :func:`~oopgis.obstacles.build_composition`).
    low, high : float
        Bounds, ``low < high``.
    integer : bool
        Integer-valued (``n_true``).
    log : bool
        Searched on a log scale (``low > 0``).
    """

    name: str
    low: float
    high: float
    integer: bool = False
    log: bool = False

    def to_dict(self) -> dict[str, Any]:
        """Return the range as plain data."""
        return {"name": self.name, "low": self.low, "high": self.high,
                "integer": self.integer, "log": self.log}  # fmt: skip


@dataclass(frozen=True)
class SearchSpace:
    """The ranges of one pattern's searched parameters, in the order given.

    Attributes
    ----------
    pattern : str
        The registry's pattern name.
    ranges : tuple of Range
        One per searched parameter.
    """

    pattern: str
    ranges: tuple[Range, ...]

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the searched parameters."""
        return tuple(r.name for r in self.ranges)

    def to_dict(self) -> dict[str, Any]:
        """Return the space as plain data."""
        return {"pattern": self.pattern, "ranges": [r.to_dict() for r in self.ranges]}


def _parameter(pattern: str, name: str) -> Parameter:
    spec = get_pattern(pattern)
    if name in _NOT_SEARCHABLE:
        msg = f"{name} is the sampler's budget, not a placement parameter; it cannot be searched"
        raise InvalidParameterError(msg)
    if name in spec.parameter_names:
        return PARAMETERS.get(name) or next(p for p in spec.parameters if p.name == name)
    if name == "true_share" or (name == "n_true" and spec.kind == "count"):
        return COUNT_SEARCH[name]
    choices = [p for p in spec.parameter_names if p not in _NOT_SEARCHABLE]
    choices += ["true_share"] + (["n_true"] if spec.kind == "count" else [])
    msg = f"pattern {spec.name!r} has no searchable parameter {name!r}; choose from "
    msg += ", ".join(choices)
    raise InvalidParameterError(msg)


def _check_bounds(p: Parameter, low: float, high: float, text: str) -> None:
    if not (math.isfinite(low) and math.isfinite(high)) or not low < high:
        msg = f"search range {text!r} needs finite bounds with low < high"
        raise InvalidParameterError(msg)
    if p.minimum is not None and (low < p.minimum or (p.positive and low <= p.minimum)):
        op = ">" if p.positive else ">="
        msg = f"search range {text!r}: {p.name} must be {op} {p.minimum:g}"
        raise InvalidParameterError(msg)
    if p.maximum is not None and high > p.maximum:
        msg = f"search range {text!r}: {p.name} must be <= {p.maximum:g}"
        raise InvalidParameterError(msg)
    if p.integer and (low != int(low) or high != int(high)):
        msg = f"search range {text!r}: {p.name} is an integer, give integer bounds"
        raise InvalidParameterError(msg)


def _parse_one(pattern: str, text: str) -> Range:
    name, sep, rest = str(text).partition("=")
    parts = rest.split(":")
    if not sep or len(parts) not in (2, 3) or (len(parts) == 3 and parts[2] != "log"):
        msg = f"search range {text!r} is not of the form NAME=LOW:HIGH (or NAME=LOW:HIGH:log)"
        raise InvalidParameterError(msg)
    name = name.strip().replace("-", "_")
    p = _parameter(pattern, name)
    try:
        low, high = float(parts[0]), float(parts[1])
    except ValueError:
        msg = f"search range {text!r}: bounds must be numbers"
        raise InvalidParameterError(msg) from None
    _check_bounds(p, low, high, text)
    log = len(parts) == 3
    if log and low <= 0:
        msg = f"search range {text!r}: a log scale needs low > 0"
        raise InvalidParameterError(msg)
    return Range(name, low, high, integer=p.integer, log=log)


def parse_search(
    pattern: str, ranges: Iterable[str] | Mapping[str, tuple[float, float]]
) -> SearchSpace:
    """Parse ``NAME=LOW:HIGH`` ranges (``d=0.5:15 gamma=0:1``) of a pattern's parameters.

    Parameters
    ----------
    pattern : str
        A registry pattern (``strauss``, ``matern``, ``thomas``, ``uniform``...).
    ranges : iterable of str, or mapping
        ``"NAME=LOW:HIGH"`` (``":log"`` appended for a log scale), or ``{name: (low, high)}``.
        Names are the pattern's parameters (not ``proposals``), ``true_share``, and for
        counted patterns ``n_true`` (an integer; with a fixed ``n``).

    Returns
    -------
    SearchSpace

    Raises
    ------
    oopgis.errors.InvalidParameterError
        An unknown pattern or parameter, a malformed or out-of-range range, a repeated name,
        or no range at all.
    """
    spec = get_pattern(pattern)
    items = (
        [f"{k}={v[0]}:{v[1]}" for k, v in ranges.items()]
        if isinstance(ranges, Mapping)
        else list(ranges)
    )
    if not items:
        msg = "give at least one search range NAME=LOW:HIGH"
        raise InvalidParameterError(msg)
    parsed = [_parse_one(spec.name, t) for t in items]
    names = [r.name for r in parsed]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        msg = f"search parameter(s) {', '.join(dup)} given more than once"
        raise InvalidParameterError(msg)
    return SearchSpace(spec.name, tuple(parsed))
