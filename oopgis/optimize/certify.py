"""Certified answers: the top candidates re-evaluated on fresh, common replications.

Every candidate (and the uniform baseline) is evaluated on the same fresh replications
(phase 1 of :func:`~oopgis.optimize.evaluate.rep_streams`), so differences are paired. Intervals
are 95 % percentile intervals of a paired bootstrap over replications (a resample of the
replication indices, the same for every candidate in a difference; seeded from the problem's
seed). The best candidate is the one with the largest estimate on these replications: its
interval does not correct for that selection among the top candidates (with several close
candidates it is optimistic by up to their spread).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._execution import Execution
from .._validate import fold_legacy
from ..errors import InvalidParameterError
from ..processes.base import uniform_points
from .evaluate import COLUMNS, Problem, column, crn_field, objective_value, rep_streams
from .search import Evaluator, _evaluator

__all__ = [
    "Certificate",
    "bootstrap_interval",
    "certify",
    "certify_placement",
    "navigator_regret",
    "paired_difference",
    "uniform_rows",
]

#: Bootstrap resamples of every interval.
BOOTSTRAP = 2000


def bootstrap_interval(
    stat: Callable[[np.ndarray], float],
    n: int,
    *,
    seed: int,
    level: float = 0.95,
    resamples: int = BOOTSTRAP,
) -> tuple[float, float]:
    """Percentile interval of ``stat(idx)`` over bootstrap resamples ``idx`` of ``range(n)``.

    Parameters
    ----------
    stat : callable
        ``stat(idx) -> float`` of an index array (resampled replications); NaNs are skipped.
    n : int
        Number of replications.
    seed : int
        Seed of the resamples (the same seed gives the same resamples, so two intervals of a
        certificate use the same ones).
    level : float
        Confidence level.
    resamples : int
        Number of resamples.

    Returns
    -------
    lo, hi : float
    """
    rng = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(9,)))
    values = np.array([stat(rng.integers(0, n, n)) for _ in range(int(resamples))])
    values = values[~np.isnan(values)]
    if len(values) == 0:
        return float("nan"), float("nan")
    a = (1.0 - level) / 2.0
    lo, hi = np.quantile(values, [a, 1.0 - a])
    return float(lo), float(hi)


def uniform_rows(
    problem: Problem,
    counts: np.ndarray,
    n_true: np.ndarray,
    reps: range,
    *,
    phase: int = 1,
) -> np.ndarray:
    """Rows of the uniform baseline: in replication ``r``, ``counts[r]`` uniform centres.

    The centres come from stream 0 (as a binomial candidate's), the truths (``n_true[r]``)
    and marks from streams 2 and 3, so the baseline is paired with every candidate; for a
    counted pattern the counts are its fixed ``n``, for a cluster pattern those the best
    candidate realised in each replication.
    """
    out = np.empty((len(reps), len(COLUMNS)))
    for i, r in enumerate(reps):
        streams = rep_streams(problem.seed, phase, r)
        centres = uniform_points(problem.scenario.window, int(counts[i]), streams[0])
        field = crn_field(problem.scenario, centres, int(n_true[i]), streams)
        out[i] = problem.row(field, 0, problem.needs)
    return out


@dataclass(frozen=True)
class Certificate:
    """A certified optimum.

    Attributes
    ----------
    objective : str
        The objective (statistics of costs are over reached runs).
    reps : int
        Fresh replications per candidate.
    candidates : list of dict
        Each re-evaluated candidate: ``params``, ``value``, ``interval``, ``reached_share``.
    best : dict
        The best candidate's entry.
    vs_runner_up, vs_uniform : dict or None
        Paired differences ``best − other`` (``value`` and ``interval``), ``other``.
    rows : dict
        Replication rows per candidate index and ``"uniform"`` (for the worst case and
        the navigator's side).
    worst_rep : int
        The best candidate's replication with the highest RD cost among reached ones (the
        first unreachable one for the ``unreachable`` objective).
    """

    objective: str
    reps: int
    candidates: list[dict]
    best: dict
    vs_runner_up: dict | None
    vs_uniform: dict | None
    rows: dict
    worst_rep: int
    level: float = 0.95

    def to_dict(self) -> dict[str, Any]:
        """Return the certificate as plain data (without the replication rows)."""
        return {
            "objective": self.objective,
            "reps": self.reps,
            "level": self.level,
            "interval": f"paired bootstrap percentile over replications, {BOOTSTRAP} resamples",
            "best": self.best,
            "vs_runner_up": self.vs_runner_up,
            "vs_uniform": self.vs_uniform,
            "candidates": self.candidates,
            "worst_rep": self.worst_rep,
        }


def _entry(problem: Problem, params: Any, rows: np.ndarray, level: float) -> dict:
    obj = problem.objective
    lo, hi = bootstrap_interval(
        lambda idx: objective_value(obj, rows[idx]), len(rows), seed=problem.seed, level=level
    )
    reached = column(rows, "reached")
    return {
        "params": params,
        "value": objective_value(obj, rows),
        "interval": [lo, hi],
        "reached_share": float(reached.mean()),
        "over": "all runs" if obj == "unreachable" else "reached runs",
    }


def paired_difference(
    problem: Problem, a: np.ndarray, b: np.ndarray, *, level: float = 0.95
) -> dict:
    """Objective of ``a`` minus objective of ``b`` on the same replications, with its interval."""
    obj = problem.objective
    lo, hi = bootstrap_interval(
        lambda idx: objective_value(obj, a[idx]) - objective_value(obj, b[idx]),
        len(a),
        seed=problem.seed,
        level=level,
    )
    return {"value": objective_value(obj, a) - objective_value(obj, b), "interval": [lo, hi],
            "excludes_zero": bool(lo > 0 or hi < 0)}  # fmt: skip


def _worst(objective: str, rows: np.ndarray) -> int:
    reached = column(rows, "reached") > 0.5
    if objective == "unreachable" and (~reached).any():
        return int(np.flatnonzero(~reached)[0])
    if not reached.any():
        return 0
    cost = np.where(reached, column(rows, "cost"), -np.inf)
    return int(np.argmax(cost))


def _rep_edges(reps: int, workers: int) -> np.ndarray:
    """Return the bounds of ``reps`` replications cut into one slice per worker."""
    return np.unique(np.linspace(0, reps, max(1, workers) + 1).round().astype(int))


def certify(
    problem: Problem,
    candidates: list[dict],
    *,
    reps: int = 200,
    baseline: bool = True,
    level: float = 0.95,
    evaluator: Evaluator | None = None,
    execution: Execution | None = None,
    **legacy: Any,
) -> Certificate:
    """Re-evaluate candidates on ``reps`` fresh common replications and certify the best.

    Parameters
    ----------
    problem : Problem
        The problem searched.
    candidates : list of dict
        Parameter sets (e.g. :meth:`SearchResult.top`), at least one.
    reps : int
        Fresh replications per candidate (phase 1 streams, shared by all).
    baseline : bool
        Also evaluate the uniform placement of the same counts (paired).
    level : float
        Confidence level of the intervals.
    evaluator : Evaluator, optional
        An open evaluator to reuse (else one is opened where ``execution`` says).
    execution : Execution, optional
        Where replications run (:class:`~oopgis.experiment.backends.Execution`; default 1
        worker, see :class:`~oopgis.optimize.search.Evaluator`); the result does not depend
        on it.
    **legacy
        Deprecated: the fields of ``execution`` as keywords (a :class:`DeprecationWarning`).

    Returns
    -------
    Certificate
    """
    if not candidates:
        msg = "certify needs at least one candidate (did every search trial fail?)"
        raise InvalidParameterError(msg)
    if isinstance(reps, bool) or not isinstance(reps, (int, np.integer)) or reps < 2:
        msg = f"reps must be an integer >= 2, got {reps!r}"
        raise InvalidParameterError(msg)
    (execution,) = fold_legacy("certify", legacy, ("execution", Execution, execution))
    policies = ("clairvoyant", "optimistic")
    if evaluator is None:
        with _evaluator(problem, execution) as ev:
            return certify(problem, candidates, reps=reps, baseline=baseline, level=level,
                           evaluator=ev)  # fmt: skip
    tasks, owner = [], []
    for i, c in enumerate(candidates):
        edges = _rep_edges(reps, evaluator.workers)
        for a, b in zip(edges[:-1], edges[1:], strict=False):
            tasks.append((c, int(a), int(b)))
            owner.append(i)
    results = evaluator.map(tasks, phase=1, policies=policies)
    rows: dict[Any, np.ndarray] = {
        i: np.concatenate([r for r, o in zip(results, owner, strict=True) if o == i])
        for i in range(len(candidates))
    }
    entries = [_entry(problem, c, rows[i], level) for i, c in enumerate(candidates)]
    values = np.array([e["value"] for e in entries], dtype=float)
    order = sorted(range(len(values)), key=lambda i: (-np.nan_to_num(values[i], nan=-np.inf), i))
    best = order[0]
    runner = None
    if len(order) > 1:
        diff = paired_difference(problem, rows[best], rows[order[1]], level=level)
        runner = {"other": candidates[order[1]], **diff}
    uni = None
    if baseline:
        b_rows = rows[best]
        rows["uniform"] = uniform_rows(
            problem, column(b_rows, "n_obstacles"), column(b_rows, "n_true"), range(reps)
        )
        uni = {"other": "uniform (same counts in each replication)",
               **paired_difference(problem, b_rows, rows["uniform"], level=level),
               "uniform": _entry(problem, "uniform", rows["uniform"], level)}  # fmt: skip
    return Certificate(
        objective=problem.objective,
        reps=int(reps),
        candidates=entries,
        best=entries[best],
        vs_runner_up=runner,
        vs_uniform=uni,
        rows={"best": rows[best], **rows},
        worst_rep=_worst(problem.objective, rows[best]),
        level=level,
    )


def navigator_regret(
    problem: Problem,
    rows: np.ndarray,
    *,
    params: dict | None = None,
    centres: np.ndarray | None = None,
    n_true: int | None = None,
    penalty_factors: tuple[float, ...] = (0.25, 1.0, 2.0),
    level: float = 0.95,
) -> dict[str, Any]:
    """Compute the navigator's side: RD's regret over other policies, on certified replications.

    Parameters
    ----------
    problem : Problem
        The problem (its scenario's penalty factor is RD's).
    rows : numpy.ndarray
        The certified placement's phase-1 rows, with the clairvoyant and optimistic costs.
    params : dict, optional
        The placement's parameters (a pattern candidate), or
    centres, n_true : optional
        a fixed placement; either is re-run with each other penalty factor.
    penalty_factors : tuple of float
        Other RD penalty factors to compare with.
    level : float
        Confidence level.

    Returns
    -------
    dict
        For ``clairvoyant``, ``optimistic`` and ``rd_factor_<f>``: the mean over replications
        where both reached of ``C_RD − C_other`` (``value``), its paired bootstrap interval,
        and ``reps`` (how many replications both reached). Positive: RD pays more.
    """
    reps = range(len(rows))
    rd = column(rows, "cost")
    reached = column(rows, "reached") > 0.5
    others: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for pol in ("clairvoyant", "optimistic"):
        c = column(rows, pol)
        others[pol] = (c, reached & np.isfinite(c))
    for f in penalty_factors:
        if f == problem.scenario.penalty_factor:
            continue
        sc = dataclasses.replace(problem.scenario, penalty_factor=float(f))
        pb = dataclasses.replace(problem, scenario=sc)
        if centres is not None:
            r = pb.evaluate_centres(centres, int(n_true or 0), reps, phase=1, policies=())
        else:
            r = pb.evaluate(params or {}, reps, phase=1, policies=())
        others[f"rd_factor_{f:g}"] = (column(r, "cost"), reached & (column(r, "reached") > 0.5))
    out: dict[str, Any] = {"rd_penalty_factor": problem.scenario.penalty_factor}
    for name, (cost, both) in others.items():
        d = np.where(both, rd - cost, np.nan)

        def stat(idx: np.ndarray, d: np.ndarray = d) -> float:
            x = d[idx]
            x = x[~np.isnan(x)]
            return float(x.mean()) if len(x) else float("nan")

        lo, hi = bootstrap_interval(stat, len(d), seed=problem.seed, level=level)
        out[name] = {"value": stat(np.arange(len(d))), "interval": [lo, hi],
                     "reps": int(both.sum()), "over": "runs both reached"}  # fmt: skip
    return out


def certify_placement(
    problem: Problem,
    centres: np.ndarray,
    n_true: int,
    *,
    reps: int = 200,
    against: np.ndarray | None = None,
    level: float = 0.95,
    execution: Execution | None = None,
    **legacy: Any,
) -> dict[str, Any]:
    """Re-evaluate a fixed placement on fresh replications, paired with a certified pattern.

    Parameters
    ----------
    problem : Problem
        The problem.
    centres : numpy.ndarray
        ``(n, 2)`` centres (e.g. :attr:`FreeResult.centres`).
    n_true : int
        True obstacles among them.
    reps : int
        Fresh replications (phase 1, the ones :func:`certify` uses: truths and marks are
        shared with the certified pattern's replications of the same size).
    against : numpy.ndarray, optional
        Phase-1 rows of another placement (e.g. ``Certificate.rows["best"]``) for the paired
        difference ``placement − other``; it must have ``reps`` rows.
    level : float
        Confidence level.
    execution : Execution, optional
        Where replications run, as in :func:`certify`.
    **legacy
        Deprecated: the fields of ``execution`` as keywords (a :class:`DeprecationWarning`).

    Returns
    -------
    dict
        ``placement`` (value, interval, reached share), ``vs`` (the paired difference, or
        None) and ``rows`` (the replication rows).
    """
    if against is not None and len(against) != reps:
        msg = f"the rows to compare with have {len(against)} replications, not reps = {reps}"
        raise InvalidParameterError(msg)
    (execution,) = fold_legacy("certify_placement", legacy, ("execution", Execution, execution))
    with _evaluator(problem, execution) as ev:
        edges = _rep_edges(reps, ev.workers)
        parts = [ev.map_centres([centres], int(n_true), range(int(a), int(b)), phase=1,
                                policies=("clairvoyant", "optimistic"))[0]
                 for a, b in zip(edges[:-1], edges[1:], strict=False)]  # fmt: skip
    rows = np.concatenate(parts)
    vs = None if against is None else paired_difference(problem, rows, against, level=level)
    return {"placement": _entry(problem, "free", rows, level), "vs": vs, "rows": rows}
