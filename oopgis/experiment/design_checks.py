"""Design checks: the keys, kinds and ranges a sweep design accepts, and their validation."""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

import numpy as np

from .._validate import safe_name
from ..errors import DesignError
from ..obstacles import MARKS
from ..policies.rd import DISAMBIGUATE_AT, PENALTY_MODES
from ..processes.registry import CLUSTER_PATTERNS
from ..processes.registry import PATTERNS as _REGISTRY

__all__ = [
    "CLUSTER",
    "COMPOSITIONS",
    "COUNT_PARAMS",
    "INTEGER_KEYS",
    "MAX_TRIALS",
    "PATTERNS",
    "PATTERN_PARAMS",
    "RD_OPTIONS",
]


#: Pattern names a design may use (the registry's).
PATTERNS = tuple(_REGISTRY)
COMPOSITIONS = ("false", "true", "mixed")
CLUSTER = CLUSTER_PATTERNS

#: Parameters of each pattern (besides the counts), from the registry.
PATTERN_PARAMS = {name: spec.parameter_names for name, spec in _REGISTRY.items()}
#: Count parameters and the compositions they apply to (counted patterns).
COUNT_PARAMS = {
    "false": ("n_false",),
    "true": ("n_true",),
    "mixed": ("n", "n_true", "n_false", "true_share"),
}
#: Kind of every parameter: integer counts, and reals with their range.
INTEGER_KEYS = {"n", "n_true", "n_false", "proposals"}
_RANGE = {
    "d": (0.0, None, False),
    "gamma": (0.0, 1.0, False),
    "true_share": (0.0, 1.0, False),
    "kappa": (0.0, None, False),
    "r0": (0.0, None, True),
    "sigma": (0.0, None, True),
    "mu": (0.0, None, False),
    "radius": (0.0, None, True),
    "cost": (0.0, None, False),
}
_TOP_KEYS = {
    "name",
    "description",
    "pattern",
    "composition",
    "mode",
    "replications",
    "seed",
    "policy",
    "grid",
    "parameters",
    "obstacles",
    "network",
    "chunk_size",
}
_OBSTACLE_KEYS = {"radius", "cost", "radii", "costs", "true_beta", "false_beta", "marks"}
_NETWORK_KEYS = {"kind", "size", "spacing", "source", "target", "window", "penalty_factor",
                 "penalty_mode", "disambiguate_at", "scenario"}  # fmt: skip
#: Keys of the lattice only (a scenario network has its own endpoints and window).
_LATTICE_KEYS = ("size", "spacing", "source", "target", "window")
#: RD options of the network table, their values and defaults (dropped when default, so a
#: design spelling out a default keeps the fingerprint of one that leaves it out).
RD_OPTIONS = {"penalty_mode": (tuple(PENALTY_MODES), "edge"),
              "disambiguate_at": (tuple(DISAMBIGUATE_AT), "vertex")}  # fmt: skip
_POLICIES = ("rd", "optimistic", "clairvoyant")
#: Largest number of trials one design may ask for (a guard against typos).
MAX_TRIALS = 1_000_000_000


def _fail(key: str, what: str) -> DesignError:
    return DesignError(f"design key {key!r}: {what}")


def _is_int(v: Any) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, (bool, np.bool_))


def _is_real(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))


def _param_value(key: str, name: str, v: Any) -> int | float:
    """Check one value of parameter ``name`` (reported as design key ``key``)."""
    if name in INTEGER_KEYS:
        if isinstance(v, float) and v.is_integer():
            v = int(v)
        if not _is_int(v):
            raise _fail(key, f"must be an integer, got {v!r}")
        if v < 0:
            raise _fail(key, f"must be >= 0, got {v!r}")
        return int(v)
    if not _is_real(v) or not math.isfinite(float(v)):
        raise _fail(key, f"must be a finite number, got {v!r}")
    lo, hi, strict = _RANGE[name]
    v = float(v)
    if (strict and not v > lo) or v < lo:
        raise _fail(key, f"must be {'>' if strict else '>='} {lo:g}, got {v!r}")
    if hi is not None and v > hi:
        raise _fail(key, f"must be <= {hi:g}, got {v!r}")
    return v


def _pair(key: str, v: Any) -> tuple[float, float]:
    if not isinstance(v, (list, tuple)) or len(v) != 2 or not all(_is_real(x) for x in v):
        raise _fail(key, f"must be a pair of numbers [a, b], got {v!r}")
    a, b = float(v[0]), float(v[1])
    if not (a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)):
        raise _fail(key, f"Beta parameters must be finite and > 0, got {v!r}")
    return a, b


def _unknown(section: str, given: Mapping, allowed: set | tuple) -> None:
    stray = sorted(set(given) - set(allowed))
    if stray:
        key = f"{section}.{stray[0]}" if section else stray[0]
        raise _fail(key, f"unknown key; allowed: {', '.join(sorted(allowed))}")


def _validate(d: dict) -> dict:
    """Check a design's plain-data form; return normalised grid, parameters, obstacles, network.

    The obstacles are the fields of :class:`~oopgis.experiment.design.Obstacles` (a mapping).
    """
    pattern, comp = _check_choices(d)
    _check_run(d)
    grid, params = d["grid"], d["parameters"]
    _check_tables(grid, params)
    allowed = _allowed(pattern, comp)
    hint = f"{pattern} with composition {comp!r} takes {', '.join(allowed)}"
    out_grid = _check_grid(grid, allowed, hint)
    out_params = _check_parameters(params, allowed, hint, out_grid)
    _check_counts(pattern, comp, out_grid, out_params, d["replications"])
    given = set(out_grid) | set(out_params)
    network = _check_network(d["network"])
    for key in RD_OPTIONS:
        if key in network and d["policy"] != "rd":  # only non-default values are kept
            raise _fail(f"network.{key}", f"is an option of the rd policy, not {d['policy']!r}")
    return {
        "grid": out_grid,
        "parameters": out_params,
        "obstacles": _check_obstacles(d["obstacles"], given),
        "network": network,
    }


def _check_choices(d: dict) -> tuple[str, str]:
    """Check the pattern, composition, mode and policy; return the pattern and composition."""
    pattern = d["pattern"]
    if not isinstance(pattern, str) or pattern.lower() not in PATTERNS:
        raise _fail("pattern", f"unknown pattern {pattern!r}; choose one of {', '.join(PATTERNS)}")
    comp = d["composition"]
    if comp not in COMPOSITIONS:
        raise _fail("composition", f"must be one of {', '.join(COMPOSITIONS)}, got {comp!r}")
    if d["mode"] not in ("single", "independent"):
        raise _fail("mode", f"must be 'single' or 'independent', got {d['mode']!r}")
    if d["policy"] not in _POLICIES:
        raise _fail("policy", f"must be one of {', '.join(_POLICIES)}, got {d['policy']!r}")
    return pattern.lower(), comp


def _check_run(d: dict) -> None:
    """Check the replications, seed, chunk size and labels."""
    for key, lo in (("replications", 1), ("seed", 0)):
        v = d[key]
        if not _is_int(v) or v < lo:
            raise _fail(key, f"must be an integer >= {lo}, got {v!r}")
    if d.get("chunk_size") is not None and (not _is_int(d["chunk_size"]) or d["chunk_size"] < 1):
        raise _fail("chunk_size", f"must be an integer >= 1, got {d['chunk_size']!r}")
    for key in ("name", "description"):
        if not isinstance(d[key], str):
            raise _fail(key, f"must be a string, got {d[key]!r}")
    try:  # the name is a folder of --out with several designs, and names the manifest
        safe_name("name", d["name"], error=DesignError)
    except DesignError as exc:
        raise _fail("name", str(exc).removeprefix("name ")) from None


def _check_tables(grid: Any, params: Any) -> None:
    """Check that the grid and the fixed parameters are tables, and the grid is not empty."""
    if not isinstance(grid, Mapping):
        raise _fail("grid", "must be a table of parameter = [values]")
    if not isinstance(params, Mapping):
        raise _fail("parameters", "must be a table of parameter = value")
    if not grid:
        raise _fail("grid", "is empty; give at least one parameter with a list of values")


def _allowed(pattern: str, comp: str) -> tuple[str, ...]:
    """Return the parameters a design of ``pattern`` and composition ``comp`` may set."""
    counts = () if pattern in CLUSTER else COUNT_PARAMS[comp]
    if pattern in CLUSTER and comp == "mixed":
        counts = ("true_share",)
    return (*PATTERN_PARAMS[pattern], *counts, "radius", "cost")


def _check_grid(grid: Mapping, allowed: tuple[str, ...], hint: str) -> dict[str, tuple]:
    """Check the grid's keys and values; return it with a tuple of checked values per key."""
    out_grid = {}
    for k, vals in grid.items():
        if k not in allowed:
            raise _fail(f"grid.{k}", f"unknown parameter; {hint}")
        if isinstance(vals, (str, bytes, Mapping)) or not hasattr(vals, "__iter__"):
            # a lone value is most likely a forgotten list or a fixed parameter: say which
            raise _fail(
                f"grid.{k}",
                f"must be a list of values, e.g. {k} = [{vals!r}]; a fixed value goes in "
                "[parameters]",
            )
        vals = list(vals)
        if not vals:
            raise _fail(f"grid.{k}", "has no values")
        vals = [_param_value(f"grid.{k}", k, v) for v in vals]
        if len(set(vals)) != len(vals):
            raise _fail(f"grid.{k}", f"repeats a value: {vals}")
        out_grid[k] = tuple(vals)
    return out_grid


def _check_parameters(
    params: Mapping, allowed: tuple[str, ...], hint: str, out_grid: Mapping
) -> dict[str, int | float]:
    """Check the fixed parameters (none may also be a grid key); return their checked values."""
    out_params = {}
    for k, v in params.items():
        if k not in allowed:
            raise _fail(f"parameters.{k}", f"unknown parameter; {hint}")
        if k in out_grid:
            raise _fail(f"parameters.{k}", "is also a grid parameter")
        out_params[k] = _param_value(f"parameters.{k}", k, v)
    return out_params


def _check_counts(
    pattern: str, comp: str, out_grid: Mapping, out_params: Mapping, replications: int
) -> None:
    """Check the counts, the required parameters and the trial count of checked grid values."""
    given = set(out_grid) | set(out_params)
    if pattern not in CLUSTER:
        _check_composition_counts(comp, given)
    need = _REGISTRY[pattern].required
    for k in need:
        if k not in given:
            raise _fail(f"grid.{k}", f"missing: a {pattern} design needs {' and '.join(need)}")
    n_trials = math.prod(len(v) for v in out_grid.values()) * replications
    if n_trials > MAX_TRIALS:
        raise _fail("replications", f"the design has {n_trials} trials, over {MAX_TRIALS}")
    if "n" in given and "n_true" in given:
        _check_n_true(out_grid, out_params)


def _check_composition_counts(comp: str, given: set) -> None:
    """Check that a counted pattern's design gives exactly the counts its composition needs."""
    if comp == "false" and "n_false" not in given:
        raise _fail("grid.n_false", "missing: a false-only design needs n_false")
    if comp == "true" and "n_true" not in given:
        raise _fail("grid.n_true", "missing: a true-only design needs n_true")
    if comp == "mixed":
        ok = {
            frozenset({"n", "n_true"}),
            frozenset({"n", "true_share"}),
            frozenset({"n_true", "n_false"}),
        }
        have = frozenset(given & {"n", "n_true", "n_false", "true_share"})
        if have not in ok:
            raise _fail(
                "grid.n",
                "a mixed design needs n with n_true or true_share, or "
                f"n_true with n_false; got {sorted(have) or 'none'}",
            )


def _check_n_true(out_grid: Mapping, out_params: Mapping) -> None:
    """Check that no combination of ``n`` and ``n_true`` has ``n_true > n``."""
    where = "grid.n_true" if "n_true" in out_grid else "parameters.n_true"
    for n in out_grid.get("n", (out_params.get("n"),)):
        for nt in out_grid.get("n_true", (out_params.get("n_true"),)):
            if nt > n:
                raise _fail(where, f"n_true = {nt} exceeds n = {n}")


def _check_obstacles(ob: Mapping, given: set) -> dict[str, Any]:
    """Check the obstacles table against the parameters ``given``; return Obstacles' fields."""
    radius = _param_value("obstacles.radius", "radius", ob["radius"])
    cost = _param_value("obstacles.cost", "cost", ob["cost"])
    radii, costs = _check_radii(ob.get("radii"), ob.get("costs"), given)
    marks = ob.get("marks", "sampled")
    if marks not in MARKS:
        raise _fail("obstacles.marks", f"must be one of {', '.join(MARKS)}, got {marks!r}")
    return {
        "radius": radius,
        "cost": cost,
        "radii": radii,
        "costs": costs,
        "true_beta": _pair("obstacles.true_beta", ob["true_beta"]),
        "false_beta": _pair("obstacles.false_beta", ob["false_beta"]),
        "marks": marks,
    }


def _check_radii(
    radii: Any, costs: Any, given: set
) -> tuple[tuple[float, ...] | None, tuple[float, ...] | None]:
    """Check a radius set and its paired costs (both ``None``, or one cost per radius)."""
    if (radii is None) != (costs is None):
        raise _fail(
            "obstacles.costs" if costs is None else "obstacles.radii",
            "radii and costs go together (one cost per radius)",
        )
    if radii is None:
        return None, None
    if not isinstance(radii, (list, tuple)) or not radii:
        raise _fail("obstacles.radii", f"must be a non-empty list, got {radii!r}")
    if not isinstance(costs, (list, tuple)) or len(costs) != len(radii):
        raise _fail("obstacles.costs", f"must list one cost per radius ({len(radii)})")
    out_radii = tuple(_param_value("obstacles.radii", "radius", v) for v in radii)
    out_costs = tuple(_param_value("obstacles.costs", "cost", v) for v in costs)
    if "radius" in given or "cost" in given:
        raise _fail("obstacles.radii", "cannot be combined with a radius or cost parameter")
    return out_radii, out_costs


def _check_kind(net: dict) -> str:
    """Return the network's kind, refusing keys of the other kind."""
    kind = net.get("kind", "lattice")
    if kind not in ("lattice", "scenario"):
        raise _fail("network.kind", f"must be 'lattice' or 'scenario', got {kind!r}")
    if kind == "lattice":
        if "scenario" in net:
            raise _fail("network.scenario", "needs kind = 'scenario'")
        return kind
    name = net.get("scenario")
    if not isinstance(name, str) or not name.strip():
        raise _fail("network.scenario", "must name a scenario (oopgis scenarios) or a file")
    for key in _LATTICE_KEYS:
        if key in net:
            raise _fail(f"network.{key}", "is a lattice key; a scenario network has the "
                        "endpoints and window of its scenario")  # fmt: skip
    return kind


def _check_network(net: Any) -> dict:
    """Check the network table (a lattice and its keywords); return it normalised."""
    if not isinstance(net, Mapping):
        raise _fail("network", "must be a table")
    _unknown("network", net, _NETWORK_KEYS)
    net = dict(net)
    net["kind"] = _check_kind(net)
    for key, n in (("source", 2), ("target", 2), ("window", 4)):
        if key in net:
            v = net[key]
            if (
                not isinstance(v, (list, tuple))
                or len(v) != n
                or not all(_is_real(x) and math.isfinite(x) for x in v)
            ):
                raise _fail(f"network.{key}", f"must be a list of {n} finite numbers, got {v!r}")
            net[key] = tuple(float(x) for x in v)
    if "size" in net and (not _is_int(net["size"]) or net["size"] < 2):
        raise _fail("network.size", f"must be an integer >= 2, got {net['size']!r}")
    for key in ("spacing", "penalty_factor"):
        if key in net:
            if not _is_real(net[key]) or not 0 <= net[key] < math.inf:
                raise _fail(f"network.{key}", f"must be a finite number >= 0, got {net[key]!r}")
            net[key] = float(net[key])
    for key, (allowed, default) in RD_OPTIONS.items():
        if key in net:
            if net[key] not in allowed:
                raise _fail(f"network.{key}", f"must be one of {', '.join(allowed)}, got "
                            f"{net[key]!r}")  # fmt: skip
            if net[key] == default:
                del net[key]
    return net
