"""Trials and seeding: one realization, what-if repetitions and their summaries."""

from __future__ import annotations

import functools
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from .._interrupt import deferred
from .._kernels import kernel
from ..errors import CRSError, InvalidParameterError
from ..obstacles import Composition, ObstacleField, RadiusSet, SensorModel, sample_field
from ..policies import POLICIES, Traversal
from ..scenarios import Scenario

__all__ = [
    "Realization",
    "iter_reps",
    "realize",
    "rep_row",
    "SUMMARY_COLUMNS",
    "SUMMARY_OVER",
    "summarize",
    "traverse",
    "trial_rng",
    "what_if",
    "wilson_interval",
]


def trial_rng(seed: int, *key: int) -> np.random.Generator:
    """Return the Generator of the trial ``key`` under root ``seed``.

    ``SeedSequence(seed, spawn_key=key)`` is what ``SeedSequence(seed).spawn`` would hand the
    trial, but computed from the key alone, so any trial can be recomputed in isolation, in any
    order, by any worker. The Generator is numpy's ``default_rng`` of that SeedSequence, draw
    for draw; its seed sequence is a :class:`TrialSeed`, which computes the same state words
    compiled, several times faster than numpy's (``benchmarks/bench_seeding.py``).
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        msg = f"seed must be a non-negative integer, got {seed!r}"
        raise InvalidParameterError(msg)
    if not all(type(k) is int and k >= 0 for k in key):  # numpy's own checks and errors
        return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=tuple(key)))
    # PCG64 takes any ISeedSequence (numpy's stubs name only SeedSequence)
    return np.random.Generator(np.random.PCG64(TrialSeed(int(seed), key)))  # type: ignore[arg-type]


def _words(v: int) -> list[int]:
    """``v`` as little-endian 32-bit words (numpy's ``_coerce_to_uint32_array``; 0 is [0])."""
    if v < 0:
        msg = f"expected a non-negative integer, got {v}"
        raise ValueError(msg)
    if v < 1 << 32:
        return [v]
    out = []
    while v:
        out.append(v & 0xFFFFFFFF)
        v >>= 32
    return out


class TrialSeed(np.random.bit_generator.ISpawnableSeedSequence):
    """numpy's ``SeedSequence(entropy, spawn_key=key)``, its state words computed compiled.

    ``generate_state`` returns exactly the SeedSequence's words (checked against numpy in the
    tests); ``spawn`` is the real SeedSequence's, made on first use.
    """

    __slots__ = ("_entropy_words", "_real", "entropy", "spawn_key")
    pool_size = 4

    def __init__(self, entropy: int, spawn_key: tuple[int, ...] = ()) -> None:
        self.entropy = int(entropy)
        self.spawn_key = tuple([int(k) for k in spawn_key])
        words = _words(self.entropy)
        if self.spawn_key:
            words += [0] * (self.pool_size - len(words))  # the run's words pad the pool
            for k in self.spawn_key:
                words += _words(k)
        self._entropy_words = np.array(words, dtype=np.uint64)
        self._real: np.random.SeedSequence | None = None

    def generate_state(self, n_words: int, dtype: Any = np.uint32) -> np.ndarray:
        """Return ``n_words`` words of state, as ``SeedSequence.generate_state`` does."""
        dt = dtype if dtype is np.uint64 or dtype is np.uint32 else np.dtype(dtype)
        if dt == np.uint32:
            return kernel("seed_state")(self._entropy_words, int(n_words))
        if dt == np.uint64:
            out = kernel("seed_state")(self._entropy_words, 2 * int(n_words))
            if sys.byteorder == "big":
                out = out.byteswap()
            return out.view(np.uint64)
        msg = "only support uint32 or uint64"
        raise ValueError(msg)

    def spawn(self, n_children: int) -> list[np.random.SeedSequence]:
        """Spawn child sequences, as the SeedSequence does (it counts its children)."""
        if self._real is None:
            self._real = np.random.SeedSequence(self.entropy, spawn_key=self.spawn_key)
        return self._real.spawn(n_children)


@dataclass(frozen=True)
class Realization:
    """One sampled obstacle field and its traversal."""

    field: ObstacleField
    traversal: Traversal
    seconds: float


def realize(
    scenario: Scenario,
    composition: Composition,
    rng: np.random.Generator,
    *,
    policy: str = "rd",
    sensor: SensorModel | None = None,
    radius: float | RadiusSet | None = None,
    cost: float | None = None,
    marks: str = "sampled",
    penalty_mode: str = "edge",
    disambiguate_at: str = "vertex",
) -> Realization:
    """Sample a field in the scenario's window and traverse it with ``policy``.

    Parameters
    ----------
    scenario : Scenario
        Network, endpoints, window and defaults (radius, cost, sensor, penalty factor).
    composition : Composition
        Obstacle types, counts and processes.
    rng : numpy.random.Generator
        The realization's only source of randomness.
    policy : {"rd", "optimistic", "clairvoyant"}
        Traversal policy.
    sensor, radius, cost : optional
        Overrides of the scenario's defaults.
    marks : {"sampled", "mean"}
        Marks drawn from the sensor's Beta laws, or their means
        (:func:`~oopgis.obstacles.sample_field`; the random stream is the same).
    penalty_mode, disambiguate_at : str
        RD options (:func:`~oopgis.policies.reset_disambiguation`); the defaults are the
        specification, and other values need ``policy="rd"``.

    Returns
    -------
    Realization
    """
    _check_policy(policy)
    _check_rd_options(policy, penalty_mode, disambiguate_at)
    t0 = time.perf_counter()
    with deferred():  # Ctrl-C stops between realizations, never inside a compiled kernel
        field = sample_field(
            scenario.window,
            composition,
            rng,
            radius=scenario.radius if radius is None else radius,
            cost=scenario.cost if cost is None else cost,
            sensor=sensor or scenario.sensor,
            marks=marks,
        )
        trav = traverse(
            scenario,
            field,
            policy=policy,
            penalty_mode=penalty_mode,
            disambiguate_at=disambiguate_at,
        )
    return Realization(field, trav, time.perf_counter() - t0)


def _check_policy(policy: str) -> None:
    if policy not in POLICIES:
        msg = f"unknown policy {policy!r}; choose one of {sorted(POLICIES)}"
        raise InvalidParameterError(msg)


def _check_rd_options(policy: str, penalty_mode: str, disambiguate_at: str) -> None:
    """Refuse RD options other than the defaults with another policy."""
    if policy == "rd":
        return
    for name, value, default in (
        ("penalty_mode", penalty_mode, "edge"),
        ("disambiguate_at", disambiguate_at, "vertex"),
    ):
        if value != default:
            msg = f"{name}={value!r} is an option of the rd policy, not of {policy!r}"
            raise InvalidParameterError(msg)


def traverse(
    scenario: Scenario,
    field: ObstacleField,
    *,
    policy: str = "rd",
    penalty_mode: str = "edge",
    disambiguate_at: str = "vertex",
) -> Traversal:
    """Traverse a given obstacle field from the scenario's source to its target with ``policy``.

    ``penalty_mode`` and ``disambiguate_at`` are RD options
    (:func:`~oopgis.policies.reset_disambiguation`); other policies take only the defaults.
    """
    _check_policy(policy)
    _check_rd_options(policy, penalty_mode, disambiguate_at)
    if (field.crs is None) != (scenario.network.crs is None) or (
        field.crs is not None and not field.crs.equals(scenario.network.crs)
    ):
        name = field.crs.name if field.crs is not None else "no CRS (local frame)"
        net = scenario.network.crs.name if scenario.network.crs is not None else "a local frame"
        msg = f"obstacles are in {name} but the network is in {net}"
        raise CRSError(msg)
    kwargs: dict[str, Any] = {}
    if policy == "rd":
        kwargs = {"penalty_factor": scenario.penalty_factor}
        if penalty_mode != "edge" or disambiguate_at != "vertex":
            kwargs.update(penalty_mode=penalty_mode, disambiguate_at=disambiguate_at)
    run = POLICIES[policy]
    with deferred():  # the compiled traversal runs to its end (see :mod:`oopgis._interrupt`)
        return run(scenario.network, field, scenario.source, scenario.target, **kwargs)


def iter_reps(
    scenario: Scenario,
    composition: Composition,
    *,
    reps: int,
    seed: int,
    policy: str = "rd",
    sensor: SensorModel | None = None,
    radius: float | None = None,
    cost: float | None = None,
) -> Iterator[tuple[int, Realization]]:
    """Yield ``(rep, Realization)`` for ``rep = 0..reps-1``, seeded by ``trial_rng(seed, rep)``."""
    if isinstance(reps, bool) or int(reps) != reps or reps < 1:
        msg = f"reps must be a positive integer, got {reps!r}"
        raise InvalidParameterError(msg)
    for i in range(int(reps)):
        with deferred():  # the seeding kernel too; never across the yield
            real = realize(
                scenario,
                composition,
                trial_rng(seed, i),
                policy=policy,
                sensor=sensor,
                radius=radius,
                cost=cost,
            )
        yield i, real


def rep_row(rep: int, seed: int, real: Realization) -> dict:
    """One what-if table row (deterministic columns only)."""
    row: dict[str, Any] = {"rep": rep, "seed": seed, "n_true": real.field.n_true,
                           "n_false": real.field.n_false}  # fmt: skip
    row.update(real.traversal.summary())
    row["policy"] = real.traversal.policy
    return row


def what_if(
    scenario: Scenario,
    composition: Composition,
    *,
    reps: int,
    seed: int,
    policy: str = "rd",
    sensor: SensorModel | None = None,
    radius: float | None = None,
    cost: float | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """Run ``reps`` independent realizations; one row per realization.

    Parameters
    ----------
    scenario : Scenario
        Network, endpoints, window and defaults.
    composition : Composition
        Obstacle types, counts and processes.
    reps : int
        Number of realizations; realization ``i`` is seeded by ``trial_rng(seed, i)``.
    seed : int
        Root seed.
    policy : {"rd", "optimistic", "clairvoyant"}
        Traversal policy.
    sensor, radius, cost : optional
        Overrides of the scenario's defaults.
    progress : callable, optional
        ``progress(done, total)``, called after each realization.

    Returns
    -------
    pandas.DataFrame
        Columns ``rep``, ``seed``, ``n_true``, ``n_false``, ``cost``, ``length``,
        ``disambiguation_cost``, ``n_disambiguations``, ``replans``, ``status``, ``policy``.
        Every row is one realization, reached or not: an unreachable one keeps its partial
        cost (paid until the target became unreachable) with ``status == "unreachable"``.
        :func:`summarize` gives statistics over the reached rows and reports the unreachable
        ones apart.
    """
    rows = []
    for i, real in iter_reps(
        scenario,
        composition,
        reps=reps,
        seed=seed,
        policy=policy,
        sensor=sensor,
        radius=radius,
        cost=cost,
    ):
        rows.append(rep_row(i, seed, real))
        if progress is not None:
            progress(i + 1, reps)
    return pd.DataFrame(rows)


#: The result columns :func:`summarize` describes, over reached runs only.
SUMMARY_COLUMNS = ("cost", "length", "disambiguation_cost", "n_disambiguations")

#: What the statistics of :func:`summarize` are computed over (said in every summary).
SUMMARY_OVER = "reached runs"


@functools.lru_cache(maxsize=16)
def _z(level: float) -> float:
    """Return the ``(1 + level) / 2`` normal quantile (cached: scipy's ``ppf`` is dear a call)."""
    from scipy.stats import norm

    return float(norm.ppf(0.5 + level / 2.0))


def wilson_interval(successes: int, trials: int, *, level: float = 0.95) -> tuple[float, float]:
    """Return the Wilson score interval of a binomial proportion.

    ``(p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n)`` with ``p̂ = successes / trials``
    and ``z`` the ``(1 + level) / 2`` normal quantile; it stays inside [0, 1] and is not
    degenerate at 0 or ``trials`` successes (as statsmodels'
    ``proportion_confint(method="wilson")``).

    Parameters
    ----------
    successes : int
        Number of successes, ``0 <= successes <= trials``.
    trials : int
        Number of trials, ``>= 1``.
    level : float
        Confidence level in (0, 1) (default 0.95).

    Returns
    -------
    lo, hi : float
        The interval's bounds.

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Counts that are not integers with ``0 <= successes <= trials >= 1``, or a level
        outside (0, 1).
    """
    counts = (successes, trials)
    ok = all(not isinstance(v, bool) and isinstance(v, (int, np.integer)) for v in counts)
    if not ok or trials < 1 or not 0 <= successes <= trials:
        msg = f"need integers 0 <= successes <= trials >= 1, got {successes!r} of {trials!r}"
        raise InvalidParameterError(msg)
    if not 0.0 < float(level) < 1.0:
        msg = f"level must lie in (0, 1), got {level!r}"
        raise InvalidParameterError(msg)
    n = float(trials)
    phat = successes / n
    z = _z(float(level))
    z2 = z * z
    centre = (phat + z2 / (2.0 * n)) / (1.0 + z2 / n)
    half = z * np.sqrt(phat * (1.0 - phat) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n)
    lo = 0.0 if successes == 0 else max(0.0, float(centre - half))  # exact at the ends
    hi = 1.0 if successes == trials else min(1.0, float(centre + half))
    return lo, hi


def _stats(x: np.ndarray) -> dict | None:
    """Mean, sd (ddof 1; 0 for one value), median, 5 % and 95 % quantiles; None when empty."""
    x = np.asarray(x, dtype=np.float64)
    if len(x) == 0:
        return None
    return {
        "mean": float(x.mean()),
        "sd": float(x.std(ddof=1)) if len(x) > 1 else 0.0,
        "median": float(np.median(x)),
        "q05": float(np.quantile(x, 0.05)),
        "q95": float(np.quantile(x, 0.95)),
    }


def summarize(table: pd.DataFrame) -> dict:
    """Summarise a what-if table, reached and unreachable runs apart.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per run, with ``status`` and the :data:`SUMMARY_COLUMNS` (as
        :func:`what_if` returns it), at least one row.

    Returns
    -------
    dict
        - ``reps``: the number of runs;
        - ``reached``: runs that reached the target, ``reached_share`` = reached / reps, and
          ``reached_share_ci``: its Wilson 95 % score interval ``[lo, hi]``;
        - ``over``: ``"reached runs"``, what the statistics below are over;
        - ``cost``, ``length``, ``disambiguation_cost``, ``n_disambiguations``: each a dict
          of ``mean``, ``sd`` (ddof 1; 0 for one run), ``median``, ``q05`` and ``q95``
          (linear quantiles) **over the reached runs only**; ``None`` when no run reached;
        - ``unreachable``: runs that ended with status ``unreachable``, and
          ``unreachable_cost``: the same statistics of their partial costs (the cost paid
          until the target became unreachable), ``None`` when there is none.

        Partial costs of unreachable runs are never averaged with the costs of reached runs.

    Raises
    ------
    oopgis.errors.InvalidParameterError
        An empty table.
    """
    if len(table) == 0:
        msg = "cannot summarise an empty what-if table"
        raise InvalidParameterError(msg)
    status = table["status"].to_numpy()
    reached = status == "reached"
    unreachable = status == "unreachable"
    k, n = int(reached.sum()), len(table)
    lo, hi = wilson_interval(k, n)
    out: dict = {
        "reps": n,
        "reached": k,
        "reached_share": k / n,
        "reached_share_ci": [lo, hi],
        "over": SUMMARY_OVER,
    }
    for col in SUMMARY_COLUMNS:
        out[col] = _stats(table[col].to_numpy()[reached])
    out["unreachable"] = int(unreachable.sum())
    out["unreachable_cost"] = _stats(table["cost"].to_numpy()[unreachable])
    return out
