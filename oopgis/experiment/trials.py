"""Trials and seeding: one realization, what-if repetitions and their summaries."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from ..errors import CRSError, InvalidParameterError
from ..obstacles import Composition, ObstacleField, RadiusSet, SensorModel, sample_field
from ..policies import POLICIES, Traversal
from ..scenarios import Scenario

__all__ = [
    "Realization",
    "iter_reps",
    "realize",
    "rep_row",
    "summarize",
    "traverse",
    "trial_rng",
    "what_if",
]


def trial_rng(seed: int, *key: int) -> np.random.Generator:
    """Return the Generator of the trial ``key`` under root ``seed``.

    ``SeedSequence(seed, spawn_key=key)`` is what ``SeedSequence(seed).spawn`` would hand the
    trial, but computed from the key alone, so any trial can be recomputed in isolation, in any
    order, by any worker.
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        msg = f"seed must be a non-negative integer, got {seed!r}"
        raise InvalidParameterError(msg)
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=tuple(key)))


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

    Returns
    -------
    Realization
    """
    _check_policy(policy)
    t0 = time.perf_counter()
    field = sample_field(
        scenario.window,
        composition,
        rng,
        radius=scenario.radius if radius is None else radius,
        cost=scenario.cost if cost is None else cost,
        sensor=sensor or scenario.sensor,
    )
    trav = traverse(scenario, field, policy=policy)
    return Realization(field, trav, time.perf_counter() - t0)


def _check_policy(policy: str) -> None:
    if policy not in POLICIES:
        msg = f"unknown policy {policy!r}; choose one of {sorted(POLICIES)}"
        raise InvalidParameterError(msg)


def traverse(scenario: Scenario, field: ObstacleField, *, policy: str = "rd") -> Traversal:
    """Traverse a given obstacle field from the scenario's source to its target with ``policy``."""
    _check_policy(policy)
    if (field.crs is None) != (scenario.network.crs is None) or (
        field.crs is not None and not field.crs.equals(scenario.network.crs)
    ):
        name = field.crs.name if field.crs is not None else "no CRS (local frame)"
        net = scenario.network.crs.name if scenario.network.crs is not None else "a local frame"
        msg = f"obstacles are in {name} but the network is in {net}"
        raise CRSError(msg)
    kwargs: dict[str, Any] = {"penalty_factor": scenario.penalty_factor} if policy == "rd" else {}
    run = POLICIES[policy]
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
        yield (
            i,
            realize(
                scenario,
                composition,
                trial_rng(seed, i),
                policy=policy,
                sensor=sensor,
                radius=radius,
                cost=cost,
            ),
        )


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

    Columns: ``rep``, ``seed``, ``n_true``, ``n_false``, ``cost``, ``length``,
    ``disambiguation_cost``, ``n_disambiguations``, ``replans``, ``status``, ``policy``.
    ``progress(done, total)`` is called after each realization.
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


def _stats(x: np.ndarray) -> dict:
    x = np.asarray(x, dtype=np.float64)
    return {
        "mean": float(x.mean()),
        "sd": float(x.std(ddof=1)) if len(x) > 1 else 0.0,
        "median": float(np.median(x)),
        "q05": float(np.quantile(x, 0.05)),
        "q95": float(np.quantile(x, 0.95)),
    }


def summarize(table: pd.DataFrame) -> dict:
    """Summarise a what-if table.

    The summary holds ``reps``, the stats (mean, sd, median, q05, q95) of ``cost``,
    ``n_disambiguations``, ``length`` and ``disambiguation_cost``, and ``unreachable`` (count).

    Unreachable realizations count with their cost so far.
    """
    out: dict = {"reps": len(table)}
    for col in ("cost", "n_disambiguations", "length", "disambiguation_cost"):
        out[col] = _stats(table[col].to_numpy())
    out["unreachable"] = int((table["status"] == "unreachable").sum())
    return out
