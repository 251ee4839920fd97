"""Free placement: choose the ``n`` centres themselves, maximising the expected RD cost.

A stochastic combinatorial search on fixed search replications (phase 0 of
:func:`~oopgis.optimize.evaluate.rep_streams`: in a fixed placement only the truths and the
marks are random, and every candidate placement sees the same ones):

1. **greedy insertion** (unless a start is given): from no obstacle, add one at a time the spot
   of a candidate set (``spots`` points uniform in the window, or on the network's lines for a
   line support) that raises the objective most;
2. **local moves**: sweep over the points; for each, try ``proposals`` new positions (half
   uniform in the window, half jittered by ``N(0, radius²)`` around it and kept when inside the
   window) and keep the best when it beats the current placement.

Ties go to the lower index, and evaluations are told in order, so the same seed gives the same
placement for any worker count. The estimate on the search replications is optimistically
biased (the search selected on them): :func:`~oopgis.optimize.certify.certify_placement`
re-evaluates on fresh replications.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from .._execution import Execution
from .._validate import fold_legacy
from ..errors import InvalidParameterError
from ..processes.base import uniform_points
from .evaluate import Problem, objective_value
from .search import _evaluator

__all__ = ["FREE_METHODS", "FreeMoves", "FreeResult", "optimize_free", "pattern_start"]

#: Ways to start the local moves: greedy insertion, or the best of a pattern's realizations.
FREE_METHODS = ("greedy", "pattern")


@dataclass(frozen=True)
class FreeResult:
    """A free placement found on the search replications.

    Attributes
    ----------
    centres : numpy.ndarray
        ``(n, 2)`` centres.
    n_true : int
        True obstacles among them (chosen at random in each replication).
    value : float
        The objective on the search replications (optimistic: selected on them).
    trace : pandas.DataFrame
        ``stage`` (greedy / move), ``step``, ``value`` after each accepted change.
    evaluations : int
        Placements evaluated.
    replications : int
        RD runs (placements times search replications).
    seconds : float
        Wall time.
    """

    centres: np.ndarray
    n_true: int
    value: float
    trace: pd.DataFrame
    evaluations: int
    replications: int
    seconds: float

    def to_dict(self) -> dict[str, Any]:
        """Return the result as plain data."""
        return {"centres": self.centres.tolist(), "n_true": self.n_true, "value": self.value,
                "evaluations": self.evaluations, "replications": self.replications,
                "seconds": self.seconds}  # fmt: skip


def _check_int(name: str, value: Any, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        msg = f"{name} must be an integer >= {minimum}, got {value!r}"
        raise InvalidParameterError(msg)
    return int(value)


def _best(values: list[float]) -> int:
    v = np.nan_to_num(np.asarray(values, dtype=float), nan=-np.inf)
    return int(np.argmax(v))  # first of the ties


def _greedy(problem, ev, spots, n, n_true, reps, trace) -> tuple[np.ndarray, float, int]:
    chosen: list[int] = []
    value, evals = float("nan"), 0
    for step in range(n):
        free = [j for j in range(len(spots)) if j not in chosen]
        placements = [spots[[*chosen, j]] for j in free]
        nt = min(n_true, len(chosen) + 1)
        rows = ev.map_centres(placements, nt, reps)
        values = [objective_value(problem.objective, r) for r in rows]
        evals += len(placements)
        k = _best(values)
        chosen.append(free[k])
        value = values[k]
        trace.append({"stage": "greedy", "step": step, "value": value})
    return spots[chosen], value, evals


def _proposals(problem, rng, point, k) -> np.ndarray:
    window = problem.scenario.window
    uni = uniform_points(window, k - k // 2, rng)
    jit = point + rng.normal(0.0, float(problem.scenario.radius), size=(k // 2, 2))
    inside = np.asarray(window.contains(jit), dtype=bool) if len(jit) else np.zeros(0, bool)
    return np.concatenate([uni, jit[inside]])


def _moves(problem, ev, centres, value, n_true, reps, sweeps, proposals, rng, trace):
    evals = 0
    for sweep in range(sweeps):
        improved = False
        for i in range(len(centres)):
            cands = _proposals(problem, rng, centres[i], proposals)
            placements = []
            for c in cands:
                moved = centres.copy()
                moved[i] = c
                placements.append(moved)
            rows = ev.map_centres(placements, n_true, reps)
            values = [objective_value(problem.objective, r) for r in rows]
            evals += len(placements)
            k = _best(values)
            if values and values[k] > value:
                centres, value, improved = placements[k], values[k], True
                trace.append({"stage": "move", "step": sweep * len(centres) + i, "value": value})
        if not improved:
            break
    return centres, value, evals


@dataclass(frozen=True)
class FreeMoves:
    """How :func:`optimize_free` places and moves centres (checked there).

    Attributes
    ----------
    spots : int
        Candidate spots of the greedy insertion.
    sweeps, proposals : int
        Local moves: sweeps over the points, new positions tried per point.
    """

    spots: int = 120
    sweeps: int = 2
    proposals: int = 8


def optimize_free(
    problem: Problem,
    *,
    n: int,
    n_true: int = 0,
    reps: int = 16,
    moves: FreeMoves | None = None,
    start: np.ndarray | None = None,
    execution: Execution | None = None,
    **legacy: Any,
) -> FreeResult:
    """Place ``n`` centres directly to maximise the problem's objective.

    Parameters
    ----------
    problem : Problem
        Scenario, objective and seed (its pattern is not used).
    n : int
        Obstacles to place.
    n_true : int
        How many of them are true (a uniform random subset in each replication, as the
        paper's one-pattern mixed case).
    reps : int
        Search replications (phase 0; each evaluation uses all of them).
    moves : FreeMoves, optional
        The greedy insertion's candidate spots and the local moves (:class:`FreeMoves`);
        default ``FreeMoves()``.
    start : numpy.ndarray, optional
        A ``(n, 2)`` start (e.g. the best Strauss realization) instead of greedy insertion.
    execution : Execution, optional
        Where replications run (:class:`~oopgis.experiment.backends.Execution`; default 1
        worker, see :class:`~oopgis.optimize.search.Evaluator`); the result does not depend
        on it.
    **legacy
        Deprecated: the fields of ``moves`` and ``execution`` as keywords (a
        :class:`DeprecationWarning`).

    Returns
    -------
    FreeResult
    """
    t0 = time.perf_counter()
    moves, execution = fold_legacy(
        "optimize_free", legacy, ("moves", FreeMoves, moves), ("execution", Execution, execution)
    )
    n = _check_int("n", n, 1)
    n_true = _check_int("n_true", n_true, 0)
    if n_true > n:
        msg = f"n_true = {n_true} exceeds n = {n}"
        raise InvalidParameterError(msg)
    reps_ = range(_check_int("reps", reps, 1))
    n_spots = _check_int("spots", moves.spots, 1)
    if start is None and n_spots < n:
        msg = f"greedy insertion needs at least n = {n} spots, got {n_spots}"
        raise InvalidParameterError(msg)
    rng = np.random.default_rng(np.random.SeedSequence(int(problem.seed), spawn_key=(5,)))
    trace: list[dict] = []
    with _evaluator(problem, execution) as ev:
        if start is None:
            centres, value, evals = _greedy(
                problem, ev, uniform_points(problem.scenario.window, n_spots, rng), n, n_true,
                reps_, trace,
            )  # fmt: skip
        else:
            centres = np.asarray(start, dtype=np.float64).reshape(-1, 2)
            if len(centres) != n:
                msg = f"start has {len(centres)} centres, not n = {n}"
                raise InvalidParameterError(msg)
            value = objective_value(problem.objective, ev.map_centres([centres], n_true, reps_)[0])
            evals = 1
            trace.append({"stage": "start", "step": 0, "value": value})
        centres, value, more = _moves(
            problem, ev, centres, value, n_true, reps_, _check_int("sweeps", moves.sweeps, 0),
            _check_int("proposals", moves.proposals, 1), rng, trace,
        )  # fmt: skip
        replications = ev.replications
    return FreeResult(centres, n_true, float(value), pd.DataFrame(trace), evals + more,
                      replications, time.perf_counter() - t0)  # fmt: skip


def pattern_start(
    problem: Problem, params: dict[str, Any], *, tries: int = 16, reps: int = 16
) -> tuple[np.ndarray, int]:
    """Return the best of ``tries`` realizations of a pattern candidate as a fixed placement.

    Realization ``k`` is the candidate's phase-2 replication ``k`` (streams apart from the
    search and the certification); each is evaluated as a fixed placement on the search
    replications ``0..reps-1``, and the first of the best is returned, a start for
    :func:`optimize_free`.

    Parameters
    ----------
    problem : Problem
        The problem (its pattern and fixed counts).
    params : dict
        The candidate's parameters (e.g. the certified best).
    tries, reps : int
        Realizations tried, and the search replications each is evaluated on.

    Returns
    -------
    centres : numpy.ndarray
        ``(k, 2)`` centres.
    n_true : int
        True obstacles among them (the realization's count).
    """
    best, best_value, n_t = None, -np.inf, 0
    for k in range(_check_int("tries", tries, 1)):
        field, _ = problem.realize(params, 2, k)
        rows = problem.evaluate_centres(field.centers, field.n_true, range(reps))
        value = objective_value(problem.objective, rows)
        if best is None or value > best_value:
            best, best_value, n_t = field.centers, value, field.n_true
    assert best is not None  # tries >= 1
    return best, int(n_t)
