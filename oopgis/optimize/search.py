"""Parameter search with optuna: batches asked, replications in parallel, told in order.

One study is driven by one process. Each batch of ``batch`` candidates is asked from a sampler
seeded by ``(seed, batch index)``; the candidates' replications are evaluated (in parallel when
``workers > 1``) rung by rung — successive halving over replications through optuna's
:class:`~optuna.pruners.SuccessiveHalvingPruner` — and every report, pruning decision and tell
happens in the candidates' order. Suggestions and decisions therefore depend only on the
storage's finished trials and the seed, never on worker timing: 1 and 2 workers give the same
study. With a SQLite storage a killed run resumes: every outcome of a batch is recorded before
any of its trials is told, so a batch killed while being told is finished from the records, and
one killed while being evaluated is marked FAIL (ignored by sampler and pruner) and asked
again, getting the same candidates; the resumed study ends as an uninterrupted one.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from .._execution import Execution
from .._interrupt import deferred, sigint_blocked, stop_workers
from .._optional import require, require_installed
from .._validate import fold_legacy
from ..errors import InvalidParameterError
from .evaluate import Problem, column, objective_value
from .space import SearchSpace
from .storage import PROBLEM_ATTR, StudyStorage, open_storage, storage_url

#: optuna is the extra "optimize" (oopgis._optional.require's arguments)
_NEEDS = {"extra": "optimize", "feature": "the placement search (oopgis optimize)"}

__all__ = ["SAMPLERS", "SearchResult", "SearchSettings", "run_search", "storage_url"]

#: Samplers by name (``cmaes`` needs the ``cmaes`` package).
SAMPLERS = ("tpe", "random", "cmaes")

#: The study's user attribute holding the problem; a resume must match it.
_PROBLEM_ATTR = PROBLEM_ATTR


@dataclass(frozen=True)
class SearchSettings:
    """The settings of a :func:`run_search` study (recorded in it; a resume must match them).

    The values are checked by :func:`run_search`.

    Attributes
    ----------
    n_trials : int
        Candidates to evaluate in the study (complete, pruned, or failed for want of a
        reached run; a resumed study counts its earlier ones).
    batch : int
        Candidates asked at once (the unit of parallel evaluation; part of the result, unlike
        the workers).
    min_reps, max_reps, reduction_factor : int
        Successive halving over replications: a candidate runs ``min_reps`` replications,
        continues to ``min_reps·η``, ``min_reps·η²``… only while in the top ``1/η`` of the
        candidates that reached the same rung, and completes at ``max_reps``.
    sampler : {"tpe", "random", "cmaes"}
        optuna sampler (multivariate TPE with a constant liar by default).
    startup : int
        Random candidates before TPE or CMA-ES model the surface.
    """

    n_trials: int = 100
    batch: int = 8
    min_reps: int = 4
    max_reps: int = 36
    reduction_factor: int = 3
    sampler: str = "tpe"
    startup: int = 16


@dataclass(frozen=True)
class SearchResult:
    """What :func:`run_search` did.

    Attributes
    ----------
    trace : pandas.DataFrame
        One row per trial: ``number``, ``batch``, ``state``, the parameters, ``value`` (the
        objective over the trial's replications), ``reps``, ``reached_share``,
        ``close_pairs`` (mean residual Strauss close pairs) and ``reason``.
    settings : dict
        The search settings.
    evaluations : int
        Candidates evaluated: complete, pruned, or failed because none of their replications
        reached the target (the cost objectives are undefined there; ``--objective
        unreachable`` scores such placements).
    replications : int
        Replications run by this call (a resume does not count the earlier ones).
    abandoned : int
        Trials of an interrupted earlier run, marked FAIL and asked again.
    recovered : int
        Trials of an interrupted earlier run whose outcomes were recorded, told them.
    seconds : float
        Wall time of this call.
    """

    trace: pd.DataFrame
    settings: dict
    evaluations: int
    replications: int
    abandoned: int
    seconds: float
    recovered: int = 0

    def top(self, k: int) -> list[dict[str, Any]]:
        """Return the parameters of the ``k`` best complete trials (by value, then number)."""
        done = self.trace[self.trace["state"] == "COMPLETE"].dropna(subset=["value"])
        done = done.sort_values(["value", "number"], ascending=[False, True])
        names = self.settings["space"]["ranges"]
        return [{r["name"]: _native(row[r["name"]], r) for r in names}
                for _, row in done.head(k).iterrows()]  # fmt: skip


def _native(value: Any, rng: dict) -> Any:
    return int(value) if rng["integer"] else float(value)


def _rung_schedule(min_reps: int, max_reps: int, eta: int) -> list[int]:
    for name, v in (("min_reps", min_reps), ("max_reps", max_reps), ("reduction_factor", eta)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            msg = f"{name} must be a positive integer, got {v!r}"
            raise InvalidParameterError(msg)
    if eta < 2 or max_reps < min_reps:
        msg = f"need reduction_factor >= 2 and max_reps >= min_reps, got {eta}, {max_reps}, "
        msg += f"{min_reps}"
        raise InvalidParameterError(msg)
    steps, s = [], int(min_reps)
    while s < max_reps:
        steps.append(s)
        s *= eta
    return [*steps, int(max_reps)]


def _sampler(kind: str, seed: int, startup: int):
    optuna = require("optuna", **_NEEDS)

    if kind == "tpe":
        return optuna.samplers.TPESampler(
            seed=seed, n_startup_trials=startup, multivariate=True, constant_liar=True
        )
    if kind == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    require_installed("cmaes", extra="optimize", feature="the CMA-ES sampler (--sampler cmaes)")
    return optuna.samplers.CmaEsSampler(seed=seed, n_startup_trials=startup)


class _FinishedOnly:
    """A study seen without its FAIL trials (those of an interrupted run)."""

    def __init__(self, study: Any) -> None:
        self._study = study

    def __getattr__(self, name: str) -> Any:
        return getattr(self._study, name)

    def get_trials(self, deepcopy: bool = True, states: Any = None) -> list:
        TrialState = require("optuna.trial", **_NEEDS).TrialState

        trials = self._study.get_trials(deepcopy=deepcopy, states=states)
        return [t for t in trials if t.state != TrialState.FAIL]


def _pruner(min_reps: int, eta: int):
    optuna = require("optuna", **_NEEDS)

    inner = optuna.pruners.SuccessiveHalvingPruner(
        min_resource=int(min_reps), reduction_factor=int(eta), min_early_stopping_rate=0
    )

    base: Any = optuna.pruners.BasePruner  # a module imported at run time, not a type

    class IgnoreFailed(base):
        """Successive halving that ignores the FAIL trials of an interrupted run."""

        def prune(self, study, trial):  # noqa: D102 - optuna API
            return inner.prune(_FinishedOnly(study), trial)

    return IgnoreFailed()


def _distributions(space: SearchSpace) -> dict:
    distributions = require("optuna.distributions", **_NEEDS)
    FloatDistribution = distributions.FloatDistribution
    IntDistribution = distributions.IntDistribution

    return {
        r.name: IntDistribution(int(r.low), int(r.high), log=r.log)
        if r.integer
        else FloatDistribution(r.low, r.high, log=r.log)
        for r in space.ranges
    }


# -- parallel evaluation ---------------------------------------------------------------------------

_WORKER: dict[str, Problem] = {}


def _init_worker(problem: Problem) -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _WORKER["problem"] = problem


def _run_task(params: dict, start: int, stop: int, phase: int, policies: Any) -> np.ndarray:
    return _WORKER["problem"].evaluate(params, range(start, stop), phase=phase, policies=policies)


def _run_centres(
    centres: np.ndarray, n_true: int, start: int, stop: int, phase: int, policies: Any
) -> np.ndarray:
    pb = _WORKER["problem"]
    return pb.evaluate_centres(centres, n_true, range(start, stop), phase=phase, policies=policies)


def _dask_task(problem: Problem, kind: str, *args: Any) -> np.ndarray:
    if kind == "params":
        params, start, stop, phase, policies = args
        return problem.evaluate(params, range(start, stop), phase=phase, policies=policies)
    centres, n_true, start, stop, phase, policies = args
    return problem.evaluate_centres(
        centres, n_true, range(start, stop), phase=phase, policies=policies
    )


def _probe(address: str, timeout: float = 3.0) -> None:
    """Refuse a malformed or unreachable scheduler address within ``timeout`` seconds."""
    import socket
    from urllib.parse import urlsplit

    try:
        parts = urlsplit(address)
        scheme, host, port = parts.scheme, parts.hostname, parts.port
    except ValueError:
        scheme, host, port = "", None, None
    if scheme not in ("tcp", "tls") or not host or port is None:
        msg = f"scheduler address {address!r} is not of the form tcp://host:port"
        raise InvalidParameterError(msg)
    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError as exc:
        msg = f"cannot connect to the Dask scheduler {address} within {timeout:g} s: "
        msg += exc.strerror or type(exc).__name__
        raise InvalidParameterError(msg) from None


class Evaluator:
    """Evaluate replications of many candidates, serially, in a process pool or on Dask, in order.

    Parameters
    ----------
    problem : Problem
        The problem.
    workers : int
        1: in this process (unless ``backend="dask"``); more: a pool of spawned processes, or
        that many LocalCluster workers.
    backend : {"processes", "dask"}
        Local processes (default), or Dask distributed: the cluster at ``scheduler``, else a
        LocalCluster of ``workers`` single-threaded processes.
    scheduler : str, optional
        A running Dask scheduler's address (``tcp://host:port``).
    """

    def __init__(
        self,
        problem: Problem,
        *,
        workers: int = 1,
        backend: str = "processes",
        scheduler: str | None = None,
    ) -> None:
        if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
            msg = f"workers must be a positive integer, got {workers!r}"
            raise InvalidParameterError(msg)
        if backend not in ("processes", "dask"):
            msg = f"unknown backend {backend!r}; choose processes or dask"
            raise InvalidParameterError(msg)
        if scheduler is not None and backend != "dask":
            msg = f"a scheduler address needs the dask backend, not {backend!r}"
            raise InvalidParameterError(msg)
        self.problem = problem
        self.workers = int(workers)
        self.backend = backend
        self.scheduler = scheduler
        self._pool: Any = None
        self._client: Any = None
        self._cluster: Any = None
        self._problem_future: Any = None
        self.replications = 0

    def _open_dask(self) -> None:
        distributed = require("distributed", extra="dask", feature="the dask backend")
        Client, LocalCluster = distributed.Client, distributed.LocalCluster
        if self.scheduler is not None:
            _probe(self.scheduler)
        try:
            if self.scheduler is None:
                self._cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1,
                                             processes=True, dashboard_address=None)  # fmt: skip
                self._client = Client(self._cluster)
            else:
                self._client = Client(self.scheduler, timeout=30)
        except Exception as exc:  # noqa: BLE001 - refused, timed out, not a scheduler
            self.__exit__()
            msg = f"cannot connect to the Dask scheduler {self.scheduler or '(local)'}: {exc}"
            raise InvalidParameterError(msg) from None
        self.workers = max(1, sum(self._client.nthreads().values()))
        self._problem_future = self._client.scatter(self.problem, broadcast=True)

    def _submit(self, *args: Any) -> Any:
        if self._client is not None:
            return self._client.submit(_dask_task, self._problem_future, *args, pure=False)
        # a worker started here never sees Ctrl-C, even importing; the pool is never left
        # half-way through a submit
        with sigint_blocked(), deferred():
            if args[0] == "params":
                return self._pool.submit(_run_task, *args[1:])
            return self._pool.submit(_run_centres, *args[1:])

    def __enter__(self) -> Evaluator:
        if self.backend == "dask":
            self._open_dask()
        elif self.workers > 1:
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor

            with deferred():  # locks and queues are not left half made by a Ctrl-C
                self._pool = ProcessPoolExecutor(
                    max_workers=self.workers,
                    mp_context=mp.get_context("spawn"),
                    initializer=_init_worker,
                    initargs=(self.problem,),
                )
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._pool is not None:
            if exc and isinstance(exc[1], KeyboardInterrupt):
                stop_workers(self._pool)  # Ctrl-C: the tasks in flight would be dropped
            with deferred():  # a Ctrl-C now waits: a pool half shut down outlives the process
                self._pool.shutdown(wait=True, cancel_futures=True)
                self._pool = None
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    @property
    def _parallel(self) -> bool:
        return self._pool is not None or self._client is not None

    def map(
        self,
        tasks: list[tuple[dict, int, int]],
        *,
        phase: int = 0,
        policies: tuple[str, ...] | None = None,
    ) -> list[np.ndarray]:
        """Rows of each task ``(params, start, stop)``, in the tasks' order."""
        self.replications += sum(b - a for _, a, b in tasks)
        if not self._parallel:
            pb = self.problem
            return [pb.evaluate(p, range(a, b), phase=phase, policies=policies)
                    for p, a, b in tasks]  # fmt: skip
        futures = [self._submit("params", p, a, b, phase, policies) for p, a, b in tasks]
        return [f.result() for f in futures]

    def map_centres(
        self,
        placements: list[np.ndarray],
        n_true: int,
        reps: range,
        *,
        phase: int = 0,
        policies: tuple[str, ...] | None = None,
    ) -> list[np.ndarray]:
        """Rows of replications ``reps`` of each fixed placement, in the placements' order."""
        self.replications += len(reps) * len(placements)
        if not self._parallel:
            pb = self.problem
            return [pb.evaluate_centres(c, n_true, reps, phase=phase, policies=policies)
                    for c in placements]  # fmt: skip
        a, b = reps.start, reps.stop
        futures = [self._submit("centres", c, n_true, a, b, phase, policies)
                   for c in placements]  # fmt: skip
        return [f.result() for f in futures]


def _split(params: dict, start: int, stop: int, parts: int) -> list[tuple[dict, int, int]]:
    """Split replications ``[start, stop)`` into up to ``parts`` contiguous tasks."""
    edges = np.unique(np.linspace(start, stop, max(1, parts) + 1).round().astype(int))
    return [(params, int(a), int(b)) for a, b in zip(edges[:-1], edges[1:], strict=False)]


# -- the search ------------------------------------------------------------------------------------


def _open_study(
    problem: Problem, space: SearchSpace, settings: dict, storage: StudyStorage, name: str
):
    optuna = require("optuna", **_NEEDS)

    identity = json.dumps({"problem": problem.describe(), "space": space.to_dict(),
                           "settings": {k: v for k, v in settings.items() if k != "n_trials"}},
                          sort_keys=True, default=str)  # fmt: skip
    study = optuna.create_study(
        storage=storage.optuna, study_name=name, direction="maximize", load_if_exists=True
    )
    stored = study.user_attrs.get(_PROBLEM_ATTR)
    if stored is None:
        if study.trials:
            msg = f"study {name!r} in {storage.label} was not made by oopgis optimize"
            raise InvalidParameterError(msg)
        study.set_user_attr(_PROBLEM_ATTR, identity)
    elif stored != identity:
        old, new = json.loads(stored), json.loads(identity)
        diff = _first_difference(old, new)
        msg = f"study {name!r} in {storage.label} holds another search ({diff}); use another "
        msg += "--study-name or storage"
        raise InvalidParameterError(msg)
    return study


def _first_difference(old: Any, new: Any, path: str = "") -> str:
    if isinstance(old, dict) and isinstance(new, dict):
        for k in sorted(set(old) | set(new)):
            if old.get(k) != new.get(k):
                return _first_difference(old.get(k), new.get(k), f"{path}.{k}" if path else k)
    return f"{path}: stored {old!r}, asked {new!r}"


def _recover_running(study: Any) -> tuple[int, int]:
    """Finish the RUNNING trials of an interrupted run; return ``(told, abandoned)``.

    A batch whose outcomes were all recorded (the study's ``oopgis_decided`` lists its trials)
    was interrupted while being told: its remaining trials are told their recorded outcomes,
    as the run would have. Otherwise no trial of the batch was told yet: they are marked FAIL
    (ignored by sampler and pruner) and the batch is asked again from the same history.
    """
    TrialState = require("optuna.trial", **_NEEDS).TrialState

    running = study.get_trials(deepcopy=False, states=(TrialState.RUNNING,))
    decided = set(study.user_attrs.get("oopgis_decided", []))
    if running and all(t.number in decided and "oopgis" in t.user_attrs for t in running):
        for t in running:
            _tell(study, t.number, t.user_attrs["oopgis"])
        return len(running), 0
    for t in running:
        study.tell(t.number, state=TrialState.FAIL)
    return 0, len(running)


#: Why a trial failed when its objective was undefined (an interrupted one has no reason).
_NO_REACHED = "no replication reached the target"


def _finished(study: Any) -> int:
    """Count evaluated trials: complete, pruned, or failed for want of a reached run."""
    TrialState = require("optuna.trial", **_NEEDS).TrialState

    return sum(
        t.state in (TrialState.COMPLETE, TrialState.PRUNED)
        or (t.state == TrialState.FAIL and t.user_attrs.get("reason") == _NO_REACHED)
        for t in study.get_trials(deepcopy=False)
    )


def _batch_seed(seed: int, batch: int) -> int:
    return int(np.random.SeedSequence(int(seed), spawn_key=(7, batch)).generate_state(1)[0])


def _run_batch(study, problem, trials, schedule, evaluator) -> list[np.ndarray]:
    """Evaluate one batch rung by rung; report and prune in order; return each trial's rows."""
    rows = [np.zeros((0, 0))] * len(trials)
    alive = list(range(len(trials)))
    have = 0
    per = max(1, evaluator.workers)
    for step in schedule:
        tasks, owner = [], []
        for i in alive:
            parts = _split(trials[i].params, have, step, max(1, per // max(1, len(alive))))
            tasks += parts
            owner += [i] * len(parts)
        results = evaluator.map(tasks, phase=0)
        for i in alive:
            new = [r for r, o in zip(results, owner, strict=True) if o == i]
            rows[i] = np.concatenate([rows[i], *new]) if rows[i].size else np.concatenate(new)
        have = step
        if step == schedule[-1]:
            break
        for i in alive:
            value = objective_value(problem.objective, rows[i])
            trials[i].report(value, step)
        alive = [i for i in alive if not trials[i].should_prune()]
    return rows


def _decide(trial, rows, objective, batch, max_reps) -> None:
    """Record a trial's outcome in its user attributes (before any trial of its batch is told)."""
    value = objective_value(objective, rows)
    if math.isnan(value):
        state = "FAIL"
    else:
        state = "PRUNED" if len(rows) < max_reps else "COMPLETE"
    trial.set_user_attr("oopgis", {
        "state": state,
        "value": None if math.isnan(value) else value,
        "reps": len(rows),
        "batch": batch,
        "reached_share": float(column(rows, "reached").mean()),
        "close_pairs": float(column(rows, "close_pairs").mean()),
    })  # fmt: skip
    if state == "FAIL":
        trial.set_user_attr("reason", _NO_REACHED)


def _tell(study: Any, number: int, outcome: dict) -> None:
    """Tell a trial its recorded outcome."""
    TrialState = require("optuna.trial", **_NEEDS).TrialState

    if outcome["state"] == "FAIL":
        study.tell(number, state=TrialState.FAIL)
    elif outcome["state"] == "PRUNED":
        study.tell(number, state=TrialState.PRUNED)
    else:
        study.tell(number, outcome["value"])


def _evaluator(problem: Problem, execution: Execution) -> Evaluator:
    """Return an :class:`Evaluator` of ``problem`` where ``execution`` says (default 1 worker)."""
    workers = 1 if execution.workers is None else execution.workers
    return Evaluator(problem, workers=workers, backend=execution.backend,
                     scheduler=execution.scheduler)  # fmt: skip


def run_search(
    problem: Problem,
    space: SearchSpace,
    *,
    settings: SearchSettings | None = None,
    storage: str | os.PathLike | None = None,
    study_name: str = "oopgis",
    execution: Execution | None = None,
    progress: Callable[[int, int], None] | None = None,
    **legacy: Any,
) -> SearchResult:
    """Search the parameters of ``space`` maximising ``problem``'s objective.

    Parameters
    ----------
    problem : Problem
        Scenario, pattern, fixed counts, objective and seed.
    space : SearchSpace
        The searched parameters and their ranges (its pattern must be the problem's).
    settings : SearchSettings, optional
        The search's own settings (:class:`SearchSettings`: candidates, batches, successive
        halving, sampler), recorded in the study; default ``SearchSettings()``.
    storage : str or os.PathLike, optional
        SQLite file for a resumable study, created if absent; an existing file must be an
        oopgis study (see :mod:`oopgis.optimize.storage`), and it is locked for the run.
        A database server's optuna URL (``postgresql://…``) is used as it is. Default: in
        memory.
    study_name : str
        The study's name in the storage.
    execution : Execution, optional
        Where replications run (:class:`~oopgis.experiment.backends.Execution`): ``workers``
        processes (default 1), ``backend`` ``"processes"`` (default) or ``"dask"`` (a
        LocalCluster of ``workers``, or the cluster at ``scheduler``), see
        :class:`Evaluator`; the result does not depend on it.
    progress : callable, optional
        ``progress(finished, n_trials)`` after each batch.
    **legacy
        Deprecated: the fields of ``settings`` and ``execution`` as keywords (a
        :class:`DeprecationWarning`).

    Returns
    -------
    SearchResult

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Bad settings, a space of another pattern, or a storage holding another search.
    oopgis.errors.InputFileError
        A storage file that is not an oopgis study, is damaged or has another optuna schema.
    oopgis.errors.OutputError
        A storage that cannot be written: read-only, full disk, locked, or in use by another
        run.
    """
    import time

    optuna = require("optuna", **_NEEDS)

    t0 = time.perf_counter()
    settings, execution = fold_legacy(
        "run_search", legacy, ("settings", SearchSettings, settings),
        ("execution", Execution, execution),
    )  # fmt: skip
    n_trials, batch, sampler, startup = (settings.n_trials, settings.batch, settings.sampler,
                                         settings.startup)  # fmt: skip
    reduction_factor = settings.reduction_factor
    if space.pattern != problem.pattern:
        msg = f"search space is for {space.pattern!r} but the problem's pattern is "
        msg += f"{problem.pattern!r}"
        raise InvalidParameterError(msg)
    if sampler not in SAMPLERS:
        msg = f"unknown sampler {sampler!r}; choose one of {', '.join(SAMPLERS)}"
        raise InvalidParameterError(msg)
    for name, v in (("n_trials", n_trials), ("batch", batch), ("startup", startup)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < (name != "startup"):
            msg = f"{name} must be a positive integer, got {v!r}"
            raise InvalidParameterError(msg)
    schedule = _rung_schedule(settings.min_reps, settings.max_reps, reduction_factor)
    problem.composition({r.name: r.low for r in space.ranges})  # refuse what a trial would
    recorded = {"space": space.to_dict(), "n_trials": int(n_trials), "batch": int(batch),
                "schedule": schedule, "reduction_factor": int(reduction_factor),
                "sampler": sampler, "startup": int(startup)}  # fmt: skip
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    with warnings.catch_warnings(), open_storage(storage) as opened:
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        study = _open_study(problem, space, recorded, opened, study_name)
        recovered, abandoned = _recover_running(study)
        dists = _distributions(space)
        with _evaluator(problem, execution) as ev:
            while (done := _finished(study)) < n_trials:
                b = done // batch
                study = optuna.load_study(
                    study_name=study_name,
                    storage=opened.optuna,
                    sampler=_sampler(sampler, _batch_seed(problem.seed, b), startup),
                    pruner=_pruner(schedule[0], reduction_factor),
                )
                k = min(batch, n_trials - done)
                trials = [study.ask(dists) for _ in range(k)]
                rows = _run_batch(study, problem, trials, schedule, ev)
                for trial, r in zip(trials, rows, strict=True):
                    _decide(trial, r, problem.objective, b, schedule[-1])
                study.set_user_attr("oopgis_decided", [t.number for t in trials])
                for trial in trials:
                    _tell(study, trial.number, trial.user_attrs["oopgis"])
                if progress is not None:
                    progress(_finished(study), n_trials)
            replications = ev.replications
        trace = _trace(study, space)
        evaluations = _finished(study)
    return SearchResult(trace, recorded, evaluations, replications, abandoned,
                        time.perf_counter() - t0, recovered)  # fmt: skip


def _trace(study: Any, space: SearchSpace) -> pd.DataFrame:
    rows = []
    for t in study.get_trials(deepcopy=False):
        value = t.value
        if value is None and t.intermediate_values:
            value = t.intermediate_values[max(t.intermediate_values)]
        info = t.user_attrs.get("oopgis", {})
        rows.append({
            "number": t.number,
            "batch": info.get("batch"),
            "state": t.state.name,
            **{n: t.params.get(n) for n in space.names},
            "value": value,
            "reps": info.get("reps", 0),
            "reached_share": info.get("reached_share"),
            "close_pairs": info.get("close_pairs"),
            "reason": t.user_attrs.get("reason",
                                       "interrupted run" if t.state.name == "FAIL" else None),
        })  # fmt: skip
    return pd.DataFrame(rows)
