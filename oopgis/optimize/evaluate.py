"""Placement problems and their replications under common random numbers.

A replication ``r`` of a candidate placement draws its randomness from four streams,
``SeedSequence(seed, spawn_key=(phase, r, s))``, that do not depend on the candidate:

- ``s = 0``: the process's driving randomness for the one pattern (or the true pattern);
- ``s = 1``: the false pattern (independent patterns per type only);
- ``s = 2``: which of the pattern's points are true (a uniform permutation; the first ``n_T``);
- ``s = 3``: the sensor marks, as uniforms ``u_i`` turned into ``p_i = F⁻¹(u_i)`` by the
  inverse Beta CDF of obstacle ``i``'s type.

``phase`` is ``0`` for the search and ``1`` for the certifying re-evaluation, so certified
replications are fresh. What this shares between two candidates in the same replication:
the marks' uniforms (obstacle ``i`` gets the same ``u_i``, so the same mark when its type is
the same) and the truth permutation, whenever both have the same number of points; the Strauss
chain's seed (its only draw from the stream), so for a fixed ``n`` two Strauss candidates run
their Metropolis–Hastings chains on the same proposals (a Strauss candidate without
interaction, γ = 1 or d = 0, draws its binomial pattern directly instead); the uniform draws of
a binomial pattern of the same ``n``. What it does not share: cluster patterns (Matérn, Thomas)
draw a Poisson parent count first, so their streams agree only in their first draws and
candidates with different κ or radius are, after that, effectively independent; and patterns
of different sizes share marks only for their common first points.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._interrupt import deferred
from ..errors import HardCoreWarning, InvalidParameterError
from ..obstacles import Composition, ObstacleField, composition_from_mapping
from ..policies import POLICIES, Traversal
from ..scenarios import Scenario

__all__ = [
    "COLUMNS",
    "OBJECTIVES",
    "Problem",
    "column",
    "crn_field",
    "objective_value",
    "parse_objective",
    "rep_streams",
]

#: Columns of the arrays :meth:`Problem.evaluate` returns, one row per replication.
COLUMNS = ("cost", "reached", "n_obstacles", "n_true", "close_pairs", "length", "n_dis",
           "clairvoyant", "optimistic")  # fmt: skip
_C = {name: i for i, name in enumerate(COLUMNS)}

#: Objectives (``qNN`` is any quantile from q1 to q99).
OBJECTIVES = ("mean", "qNN", "regret", "unreachable")


def parse_objective(text: str) -> tuple[str, float | None]:
    """Return ``(kind, level)`` of an objective name.

    Parameters
    ----------
    text : str
        ``mean`` (mean RD cost over reached runs, the default), ``qNN`` (the NN % quantile of
        the RD cost over reached runs, e.g. ``q90``), ``regret`` (mean over reached runs of
        the RD cost minus the clairvoyant cost of the same realization), or ``unreachable``
        (share of runs whose target became unreachable).

    Returns
    -------
    tuple
        The kind (``mean``, ``quantile``, ``regret``, ``unreachable``) and the quantile level
        (``None`` unless a quantile).

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Any other name.
    """
    t = str(text).strip().lower()
    if t in ("mean", "regret", "unreachable"):
        return t, None
    if t.startswith("q") and t[1:].isdigit() and 1 <= int(t[1:]) <= 99:
        return "quantile", int(t[1:]) / 100.0
    msg = f"unknown objective {text!r}; choose mean, q1..q99 (e.g. q90), regret or unreachable"
    raise InvalidParameterError(msg)


def objective_value(objective: str, rows: np.ndarray) -> float:
    """Return an objective estimated over replication rows (NaN when undefined).

    Parameters
    ----------
    objective : str
        See :func:`parse_objective`.
    rows : numpy.ndarray
        ``(reps, len(COLUMNS))`` rows of :meth:`Problem.evaluate`.

    Returns
    -------
    float
        Cost statistics are over the reached runs only (NaN when none reached); the
        unreachable share is over all runs.
    """
    kind, level = parse_objective(objective)
    rows = np.asarray(rows, dtype=np.float64).reshape(-1, len(COLUMNS))
    reached = rows[:, _C["reached"]] > 0.5
    if kind == "unreachable":
        return float(1.0 - reached.mean()) if len(rows) else float("nan")
    if not reached.any():
        return float("nan")
    cost = rows[reached, _C["cost"]]
    if kind == "mean":
        return float(cost.mean())
    if kind == "quantile" and level is not None:
        return float(np.quantile(cost, level))
    return float((cost - rows[reached, _C["clairvoyant"]]).mean())


def rep_streams(seed: int, phase: int, rep: int) -> list[np.random.Generator]:
    """Return the four generators of replication ``rep`` in ``phase`` (see the module doc)."""
    return [
        np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(phase, rep, s)))
        for s in range(4)
    ]


def _pattern_points(proc: Any, window: Any, rng: np.random.Generator) -> tuple[np.ndarray, int]:
    pts = proc.sample(window, rng)
    close = int(getattr(pts, "info", {}).get("close_pairs", 0))
    return np.asarray(pts, dtype=np.float64).reshape(-1, 2), close


def _centres(comp: Composition, window: Any, streams: list) -> tuple[np.ndarray, int, int]:
    """Centres, the number of true points (true ones first when independent), close pairs."""
    if comp.mode == "single":
        pts, close = _pattern_points(comp.process, window, streams[0])
        k = len(pts)
        n_t = comp.n_true
        if n_t is None:
            n_t = int(np.floor((comp.true_fraction or 0.0) * k + 0.5))
        if n_t > k:
            msg = f"n_true = {n_t} exceeds the {k} points of the pattern"
            raise InvalidParameterError(msg)
        return pts, n_t, close
    parts, close, n_t = [], 0, 0
    for proc, stream, is_true in ((comp.true_process, streams[0], True),
                                  (comp.false_process, streams[1], False)):  # fmt: skip
        if proc is None:
            parts.append(np.zeros((0, 2)))
            continue
        pts, c = _pattern_points(proc, window, stream)
        parts.append(pts)
        close += c
        n_t += len(pts) if is_true else 0
    return np.concatenate(parts), n_t, close


def crn_field(
    scenario: Scenario,
    centres: np.ndarray,
    n_true: int,
    streams: list[np.random.Generator],
    *,
    true_first: bool = False,
) -> ObstacleField:
    """Build an obstacle field on given centres: truths from stream 2, marks from stream 3.

    Parameters
    ----------
    scenario : Scenario
        Radius, cost, sensor and CRS.
    centres : numpy.ndarray
        ``(k, 2)`` centres.
    n_true : int
        Number of true obstacles.
    streams : list of numpy.random.Generator
        :func:`rep_streams` of the replication.
    true_first : bool
        The first ``n_true`` centres are the true ones (independent patterns); else a uniform
        permutation of stream 2 picks them.

    Returns
    -------
    ObstacleField
    """
    from scipy.special import betaincinv

    k = len(centres)
    truth = np.zeros(k, dtype=bool)
    if true_first:
        truth[:n_true] = True
    else:
        truth[streams[2].permutation(k)[:n_true]] = True
    u = streams[3].random(k)
    s = scenario.sensor
    a = np.where(truth, s.true_beta[0], s.false_beta[0])
    b = np.where(truth, s.true_beta[1], s.false_beta[1])
    p = betaincinv(a, b, u) if k else np.zeros(0)
    return ObstacleField(
        centers=np.asarray(centres, dtype=np.float64).reshape(-1, 2),
        radius=np.asarray(scenario.radius, dtype=np.float64),
        truth=truth,
        p=np.asarray(p, dtype=np.float64),
        cost=np.asarray(scenario.cost, dtype=np.float64),
        crs=scenario.window.crs,
    )


@dataclass(frozen=True)
class Problem:
    """What an optimisation maximises: a scenario, a pattern family, fixed counts, an objective.

    Attributes
    ----------
    scenario : Scenario
        Network, endpoints, window (or line support), radius, cost, sensor, penalty factor.
    pattern : str
        The registry's pattern (``strauss``, ``matern``, ``thomas``, ``uniform``...).
    fixed : dict
        Keys of :func:`~oopgis.obstacles.composition_from_mapping` held fixed: counts (``n``,
        ``n_true``, ``n_false``, ``true_share``), ``mode`` and unsearched parameters.
    objective : str
        See :func:`parse_objective` (default ``mean``).
    seed : int
        Root seed of every replication's streams.
    """

    scenario: Scenario
    pattern: str
    fixed: dict = field(default_factory=dict)
    objective: str = "mean"
    seed: int = 0

    def __post_init__(self) -> None:
        parse_objective(self.objective)
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)):
            msg = f"seed must be a non-negative integer, got {self.seed!r}"
            raise InvalidParameterError(msg)
        if self.seed < 0:
            msg = f"seed must be a non-negative integer, got {self.seed!r}"
            raise InvalidParameterError(msg)

    @property
    def needs(self) -> tuple[str, ...]:
        """The baseline policies the objective needs besides RD."""
        return ("clairvoyant",) if parse_objective(self.objective)[0] == "regret" else ()

    def composition(self, params: dict[str, Any]) -> Composition:
        """Return the composition of candidate ``params`` (with the fixed keywords)."""
        kw = {**self.fixed, **params}
        if "n_true" in params:
            kw["n_true"] = int(round(params["n_true"]))
        return composition_from_mapping(self.pattern, self.scenario.window, kw)

    def realize(self, params: dict[str, Any], phase: int, rep: int) -> tuple[ObstacleField, int]:
        """Sample replication ``rep`` of candidate ``params``: its field and close pairs."""
        comp = self.composition(params)
        streams = rep_streams(self.seed, phase, rep)
        # Ctrl-C waits for the compiled sampler (see :mod:`oopgis._interrupt`)
        with warnings.catch_warnings(), deferred():
            # an unpackable hard core is part of the space: the close pairs are recorded
            warnings.simplefilter("ignore", HardCoreWarning)
            centres, n_t, close = _centres(comp, self.scenario.window, streams)
        field_ = crn_field(
            self.scenario, centres, n_t, streams, true_first=comp.mode == "independent"
        )
        return field_, close

    def traverse(self, field_: ObstacleField, policy: str = "rd") -> Traversal:
        """Traverse a field with ``policy`` from the scenario's source to its target."""
        sc = self.scenario
        kw: dict[str, Any] = {"penalty_factor": sc.penalty_factor} if policy == "rd" else {}
        with deferred():  # the compiled traversal runs to its end (see :mod:`oopgis._interrupt`)
            return POLICIES[policy](sc.network, field_, sc.source, sc.target, **kw)

    def row(self, field_: ObstacleField, close: int, policies: tuple[str, ...]) -> np.ndarray:
        """One replication's row of :data:`COLUMNS` (NaN for the policies not run)."""
        t = self.traverse(field_)
        row = np.full(len(COLUMNS), np.nan)
        row[[_C["cost"], _C["reached"], _C["n_obstacles"], _C["n_true"], _C["close_pairs"],
             _C["length"], _C["n_dis"]]] = (t.cost, float(t.reached), len(field_),
                                            field_.n_true, close, t.length,
                                            t.n_disambiguations)  # fmt: skip
        for pol in policies:
            row[_C[pol]] = self.traverse(field_, pol).cost
        return row

    def evaluate(
        self,
        params: dict[str, Any],
        reps: range,
        *,
        phase: int = 0,
        policies: tuple[str, ...] | None = None,
    ) -> np.ndarray:
        """Rows of replications ``reps`` of candidate ``params`` (see :data:`COLUMNS`).

        Parameters
        ----------
        params : dict
            The searched parameters' values.
        reps : range
            Replication indices.
        phase : int
            0 for the search, 1 for the certification (fresh streams).
        policies : tuple of str, optional
            Baselines to run as well (default: what the objective needs).

        Returns
        -------
        numpy.ndarray
            ``(len(reps), len(COLUMNS))``.
        """
        pols = self.needs if policies is None else tuple(policies)
        out = np.empty((len(reps), len(COLUMNS)))
        for i, r in enumerate(reps):
            out[i] = self.row(*self.realize(params, phase, r), pols)
        return out

    def evaluate_centres(
        self,
        centres: np.ndarray,
        n_true: int,
        reps: range,
        *,
        phase: int = 0,
        policies: tuple[str, ...] | None = None,
    ) -> np.ndarray:
        """Rows of replications of a fixed placement: only truths and marks are random."""
        pols = self.needs if policies is None else tuple(policies)
        out = np.empty((len(reps), len(COLUMNS)))
        for i, r in enumerate(reps):
            streams = rep_streams(self.seed, phase, r)
            out[i] = self.row(crn_field(self.scenario, centres, n_true, streams), 0, pols)
        return out

    def describe(self) -> dict[str, Any]:
        """Plain data identifying the problem (stored with a study; a resume must match it)."""
        sc = self.scenario
        return {
            "scenario": sc.name,
            "network": getattr(sc.network, "name", None),
            "nodes": int(len(sc.network.xy)),
            "source": int(sc.source),
            "target": int(sc.target),
            "window_bounds": [float(v) for v in sc.window.bounds],
            "radius": float(sc.radius),
            "cost": float(sc.cost),
            "true_beta": list(sc.sensor.true_beta),
            "false_beta": list(sc.sensor.false_beta),
            "penalty_factor": float(sc.penalty_factor),
            "pattern": self.pattern,
            "fixed": {k: v for k, v in sorted(self.fixed.items())},
            "objective": self.objective,
            "seed": int(self.seed),
        }


def column(rows: np.ndarray, name: str) -> np.ndarray:
    """Return one column of replication rows by name."""
    return np.asarray(rows)[:, _C[name]]
