"""Compositions from named parameters, as the CLI and the designs give them."""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from .. import _validate
from ..errors import InvalidParameterError
from ..processes import (
    CLUSTER_PATTERNS,
    MaternCluster,
    PointProcess,
    Poisson,
    Strauss,
    Thomas,
    Uniform,
    get_pattern,
)
from ..processes.registry import PARAMETERS
from ..window import Window
from .composition import Composition

__all__ = ["Counts", "build_composition", "composition_from_mapping"]


@dataclass(frozen=True)
class Counts:
    """How many obstacles of each type a composition has, and how they are drawn.

    Checked by :func:`build_composition` (which documents the rules).

    Attributes
    ----------
    n_true, n_false : int, optional
        True obstacles and false alarms (counted patterns; default 25 each).
    n : int, optional
        One pattern of ``n`` points, ``n_true`` of them true.
    true_share : float, optional
        Share of true points of a single pattern (``n``, cluster patterns; default ½).
    mode : {"single", "independent"}
        One pattern with ``n_true`` of its points true, or independent patterns per type.
    """

    n_true: int | None = None
    n_false: int | None = None
    n: int | None = None
    true_share: float | None = None
    mode: str = "single"


_COUNT_KEYS = tuple(f.name for f in fields(Counts))


def _split(spec: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """Split flat keywords into :class:`Counts` fields and pattern parameters."""
    counts, params = {}, {}
    for key, value in spec.items():
        if key in _COUNT_KEYS:
            counts[key] = value
        elif key in PARAMETERS:
            params[key] = value
        else:  # the message a keyword call of the flat build_composition gave, relayed by files
            msg = f"build_composition() got an unexpected keyword argument {key!r}"
            raise TypeError(msg)
    return counts, params


def composition_from_mapping(pattern: str, window: Window, spec: Mapping[str, Any]) -> Composition:
    """Build a composition from flat keywords: the fields of :class:`Counts` and parameters.

    The keys of a design cell, a scenario file's placement and a search problem's fixed
    values: ``n_true``, ``n_false``, ``n``, ``true_share``, ``mode`` and the pattern's
    parameters (see :func:`build_composition`).

    Parameters
    ----------
    pattern : str
        ``uniform``, ``poisson``, ``strauss``, ``matern`` or ``thomas``.
    window : Window
        The insertion window (for expected counts).
    spec : mapping of str
        The keywords.

    Returns
    -------
    Composition

    Raises
    ------
    TypeError
        An unknown key (``build_composition() got an unexpected keyword argument ...``).
    oopgis.errors.InvalidParameterError
        What :func:`build_composition` refuses.
    """
    counts, params = _split(spec)
    return build_composition(pattern, window, counts=Counts(**counts), params=params)


def build_composition(
    pattern: str,
    window: Window,
    *,
    counts: Counts | None = None,
    params: Mapping[str, Any] | None = None,
    **legacy: Any,
) -> Composition:
    """Build a composition from a pattern name and its parameters, as the command line gives them.

    Counted patterns (``uniform``, ``poisson`` — counts are expected counts —, ``strauss``):

    - ``n`` given: one pattern of ``n`` points, ``n_true`` of them true (default
      ``true_share`` = ½ of them, rounded half up);
    - else ``n_true`` and ``n_false`` (default 25 each): one pattern of ``n_true + n_false``
      points with ``n_true`` chosen uniformly at random as true (``mode="single"``, the
      default: the paper's mixed case), or independent patterns per type
      (``mode="independent"``, an explicit choice). For interacting or clustered processes
      the two differ (one Strauss(100, 7, 0) pattern is more regular than two independent
      ones of 50).

    Cluster patterns (``matern``, ``thomas``) have random counts: one pattern, a ``true_share``
    (default ½) of its points chosen as true. ``kappa`` is the paper's κ, the expected number
    of parents in the window.

    Parameters
    ----------
    pattern : str
        ``uniform``, ``poisson``, ``strauss``, ``matern`` or ``thomas``.
    window : Window
        The insertion window (for expected counts).
    counts : Counts, optional
        Counts and composition (:class:`Counts`: ``n_true``, ``n_false``, ``n``,
        ``true_share``, ``mode``), see above; default ``Counts()``.
    params : mapping of str, optional
        The pattern's parameters by name: Strauss ``d``, ``gamma`` and ``proposals``
        (interaction distance, interaction parameter and MH proposals); cluster ``kappa``,
        ``r0``, ``sigma`` and ``mu`` (expected parents in the window, Matérn cluster radius,
        Thomas offspring standard deviation, mean offspring per parent, default 10).
    **legacy
        Deprecated: the fields of ``counts`` and the parameters as keywords (a
        :class:`DeprecationWarning`; :func:`composition_from_mapping` takes them flat).

    Returns
    -------
    Composition

    Raises
    ------
    TypeError
        A parameter name no pattern has.
    oopgis.errors.InvalidParameterError
        An unknown pattern or mode, parameters the pattern does not take, a missing required
        parameter, bad values, or counts that do not add up.
    """
    if legacy:
        flat_counts, flat_params = _split(legacy)
        if (flat_counts and counts is not None) or (flat_params and params is not None):
            msg = "build_composition() got counts=/params= and their keys as keywords"
            raise TypeError(msg)
        hint = ", ".join(f"{k}=" for k in legacy)
        msg = f"build_composition({hint}) is deprecated: pass counts=Counts(...), params={{...}}"
        warnings.warn(msg, DeprecationWarning, stacklevel=2)
        counts = Counts(**flat_counts) if flat_counts else counts
        params = flat_params if flat_params else params
    c = Counts() if counts is None else counts
    n_true, n_false, n, true_share, mode = c.n_true, c.n_false, c.n, c.true_share, c.mode
    unknown = [k for k in (params or {}) if k not in PARAMETERS]
    if unknown:
        msg = f"build_composition() got an unexpected keyword argument {unknown[0]!r}"
        raise TypeError(msg)
    p = dict(params or {})
    d, gamma, proposals = p.get("d"), p.get("gamma"), p.get("proposals")
    kappa, r0, sigma, mu = p.get("kappa"), p.get("r0"), p.get("sigma"), p.get("mu")
    spec = get_pattern(pattern)
    pattern = spec.name
    given = {
        "d": d, "gamma": gamma, "proposals": proposals, "kappa": kappa, "r0": r0,
        "sigma": sigma, "mu": mu,
    }  # fmt: skip
    stray = sorted(k for k, v in given.items() if v is not None and k not in spec.parameter_names)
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
    missing = [k for k in spec.required if given[k] is None]

    if pattern in CLUSTER_PATTERNS:
        if n is not None or n_true is not None or n_false is not None:
            msg = f"{pattern} patterns have random counts: give true_share, not n or n_true/n_false"
            raise InvalidParameterError(msg)
        if missing:
            what = ", ".join(f"{k} ({PARAMETERS[k].help.split(': ', 1)[-1]})" for k in missing)
            msg = f"pattern {pattern!r} needs {what}"
            raise InvalidParameterError(msg)
        return _cluster_composition(pattern, kappa, r0, sigma, mu, true_share)

    if missing:
        msg = "pattern 'strauss' needs d (interaction distance) and gamma (interaction, 0..1)"
        raise InvalidParameterError(msg)
    proc_for = _counted_process(pattern, window, d, gamma, proposals)
    if n is not None:
        return _composition_of_n(proc_for, pattern, n, n_true, n_false, true_share)
    if true_share is not None:
        msg = "true_share needs n (one pattern of n points)"
        raise InvalidParameterError(msg)
    return _composition_by_type(proc_for, pattern, mode, n_true, n_false)


def _given(name: str, value: float | None) -> float:
    """Return a parameter that :func:`build_composition` has checked is given."""
    if value is None:  # not reached: the pattern registry's required parameters are checked
        msg = f"parameter {name} is missing"
        raise InvalidParameterError(msg)
    return value


def _cluster_composition(
    pattern: str,
    kappa: float | None,
    r0: float | None,
    sigma: float | None,
    mu: float | None,
    true_share: float | None,
) -> Composition:
    """One cluster pattern (``matern`` or ``thomas``), a ``true_share`` of its points true."""
    kappa = _validate.real("kappa", kappa, minimum=0.0)
    mu = _given("mu", PARAMETERS["mu"].default if mu is None else mu)
    if pattern == "matern":
        proc: PointProcess = MaternCluster(r0=_given("r0", r0), mu=mu, parents=kappa)
    else:
        proc = Thomas(sigma=_given("sigma", sigma), mu=mu, parents=kappa)
    share = 0.5 if true_share is None else true_share
    return Composition.mixed_single(proc, true_fraction=share)


def _counted_process(
    pattern: str, window: Window, d: float | None, gamma: float | None, proposals: int | None
) -> Callable[[int], PointProcess]:
    """Return the maker of a counted pattern (``uniform``, ``poisson``, ``strauss``) of k points."""

    def proc_for(k: int) -> PointProcess:
        if pattern == "uniform":
            return Uniform(k)
        if pattern == "poisson":
            return Poisson.with_mean(k, window)
        return Strauss(k, _given("d", d), _given("gamma", gamma), proposals=proposals)

    return proc_for


def _single_pattern(
    proc_for: Callable[[int], PointProcess], pattern: str, total: int, n_true: int
) -> Composition:
    """One pattern of ``total`` points, ``n_true`` of them true (a share of them for Poisson)."""
    if pattern == "poisson":
        share = n_true / total if total else 0.0
        return Composition.mixed_single(proc_for(total), true_fraction=share)
    return Composition.mixed_single(proc_for(total), n_true=n_true)


def _composition_of_n(
    proc_for: Callable[[int], PointProcess],
    pattern: str,
    n: int,
    n_true: int | None,
    n_false: int | None,
    true_share: float | None,
) -> Composition:
    """One pattern of ``n`` points: ``n_true`` given, or ``n - n_false``, or a share of ``n``."""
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
    return _single_pattern(proc_for, pattern, n, n_true)


def _composition_by_type(
    proc_for: Callable[[int], PointProcess],
    pattern: str,
    mode: str,
    n_true: int | None,
    n_false: int | None,
) -> Composition:
    """``n_true`` true and ``n_false`` false points (default 25 each), as ``mode`` says."""
    n_true = _validate.count("n_true", 25 if n_true is None else n_true)
    n_false = _validate.count("n_false", 25 if n_false is None else n_false)
    if mode == "single":
        return _single_pattern(proc_for, pattern, n_true + n_false, n_true)
    if n_true and n_false:
        return Composition.independent(proc_for(n_true), proc_for(n_false))
    if n_true:
        return Composition.true_only(proc_for(n_true))
    return Composition.false_only(proc_for(n_false))
