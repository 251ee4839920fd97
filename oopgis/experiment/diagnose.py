"""The navigator's diagnosis: simulate the fitted placement on the network and state a stance."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidParameterError
from ..obstacles import Composition, SensorModel
from ..processes import PointProcess, Uniform
from ..scenarios import Scenario
from .intervals import INTERVAL_METHODS, bootstrap_mean_interval, interval_rng
from .trials import summarize, what_if

__all__ = ["REGIMES", "STRATEGIES", "Simulation", "paper_region", "recommend", "regime_of"]

#: The regime each fitted model stands for.
REGIMES = {"csr": "random", "strauss": "regular", "matern": "clustered", "thomas": "clustered"}

#: The paper's stance for the navigator in each regime (its section on the navigating agent,
#: next to the table of optimal placement strategies, ``tab:optimal-strategies``).
STRATEGIES = {
    "regular": (
        "Strauss regularity: treat the placement as adversarial and route wide - toward the "
        "periphery of the insertion window, probing selectively at high-leverage obstacles and "
        "avoiding blanket central zones"
    ),
    "clustered": (
        "Matern clustering: exploit the inter-cluster corridors - scout the low-density seams, "
        "delay disambiguations until bottlenecks are reached, align the path with the sparse "
        "axis of elongated clusters"
    ),
    "random": (
        "no evidence against complete spatial randomness: the uniform field is the reference; "
        "RD's default probing applies"
    ),
}


def regime_of(model: str) -> str:
    """Return the regime (``random``, ``regular``, ``clustered``) a fitted model stands for.

    Parameters
    ----------
    model : {"csr", "strauss", "matern", "thomas"}
        A model name as :func:`oopgis.processes.fit.compare_models` returns it.

    Returns
    -------
    str
    """
    if model not in REGIMES:
        msg = f"unknown model {model!r}; choose one of {', '.join(REGIMES)}"
        raise InvalidParameterError(msg)
    return REGIMES[model]


def paper_region(model: str, params: dict[str, float], *, composition: str = "mixed") -> str:
    """Say where fitted parameters sit in the paper's table of optimal placement strategies.

    The table (on the paper's lattice, window [10, 90]², disks of radius 4.5): Strauss
    placements cost most at moderate ``d ∈ (6, 8)`` and low ``γ`` (< 0.1 for false obstacles,
    < 0.4 for true ones; mixed as false, ``n_T > n_F`` worse); Matérn ones at larger ``r0`` and
    high ``κ`` (mixed as true).

    Parameters
    ----------
    model : str
        ``"strauss"``, ``"matern"`` or ``"thomas"`` (others have no row).
    params : dict
        ``d`` and ``gamma`` (Strauss) or ``parents`` and ``r0`` (cluster models; σ for
        Thomas).
    composition : {"false", "true", "mixed"}
        The obstacle types.

    Returns
    -------
    str
        One sentence with the numbers.
    """
    if model == "strauss":
        d, g = params["d"], params["gamma"]
        limit = 0.4 if composition == "true" else 0.1
        hit = 6.0 < d < 8.0 and g < limit
        where = "inside" if hit else "outside"
        return (
            f"fitted d = {d:.3g}, gamma = {g:.3g}: {where} the paper's worst-case Strauss region "
            f"for {composition} obstacles (d in (6, 8), gamma < {limit:g}, on its lattice scale)"
        )
    if model in ("matern", "thomas"):
        k, r0 = params["parents"], params["r0"]
        name = "r0" if model == "matern" else "sigma"
        return (
            f"fitted kappa = {k:.3g} parents in the window, {name} = {r0:.3g}: the paper's "
            "worst case for clustering is larger r0 and high kappa (its grid: kappa 2-12, "
            "r0 2.5-50, where large r0 approaches uniformity; lattice scale)"
        )
    return "complete spatial randomness has no row in the paper's table"


def _mean_ci(values: np.ndarray, seed: int, label: str) -> tuple[float, float, float]:
    """Mean and its 95 % bootstrap percentile interval, inside the costs' support.

    NaN bounds below two values, all NaN without any.
    """
    k = len(values)
    if k == 0:
        return math.nan, math.nan, math.nan
    lo, hi = bootstrap_mean_interval(values, rng=interval_rng(seed, label))
    return float(values.mean()), float(lo[0]), float(hi[0])


@dataclass(frozen=True)
class Simulation:
    """How :func:`recommend` simulates each model on the network.

    Attributes
    ----------
    true_fraction : float
        Share of true obstacles.
    reps : int
        Realizations per model.
    seed : int
        Root seed (each model's realizations are seeded from it alike).
    sensor : SensorModel, optional
        The user's (e.g. calibrated) sensor; default the scenario's.
    """

    true_fraction: float = 0.5
    reps: int = 100
    seed: int = 0
    sensor: SensorModel | None = None


def _run(
    scenario: Scenario,
    process: PointProcess,
    sim: Simulation,
    progress: Callable[[int, int], None] | None,
) -> dict[str, Any]:
    reps, seed = sim.reps, sim.seed
    comp = Composition.mixed_single(process, true_fraction=sim.true_fraction)
    table = what_if(scenario, comp, reps=reps, seed=seed, sensor=sim.sensor, progress=progress)
    reached = table.loc[table["status"] == "reached", "cost"].to_numpy(dtype=float)
    mean, lo, hi = _mean_ci(reached, seed, process.name)
    return {
        "summary": summarize(table),
        "cost_mean": mean,
        "cost_ci": [lo, hi],
        "cost_ci_method": INTERVAL_METHODS["cost"][0],
        "cost_over": f"{len(reached)} reached runs of {reps}",
        "costs": reached,
    }


def _offset(
    progress: Callable[[int, int], None] | None, before: int, total: int
) -> Callable[[int, int], None] | None:
    """``progress`` of one model's realizations, counted after the ``before`` done already."""
    if progress is None:
        return None

    def report(done: int, _: int) -> None:
        progress(before + done, total)

    return report


def recommend(
    scenario: Scenario,
    models: dict[str, PointProcess],
    verdict: str,
    runner_up: str,
    n: int,
    *,
    simulation: Simulation | None = None,
    params: dict[str, dict[str, float]] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """Simulate the fitted model and the runner-up on a network; compare with uniform.

    Each model places one pattern per realization in the scenario's window, ``true_fraction``
    of its points true (the paper's one-pattern mixed case), marks from ``sensor``; RD crosses
    ``scenario``'s source → target ``reps`` times (:func:`~oopgis.experiment.what_if`). The
    uniform field with the same count ``n`` is the reference. Costs are summarised over reached
    runs (mean and its 95 % bootstrap percentile interval, 2000 resamples seeded from ``seed``;
    the difference to uniform, which may be negative, with a symmetric Welch interval).

    Parameters
    ----------
    scenario : Scenario
        The user's network, endpoints and window.
    models : dict of str to PointProcess
        Fitted processes by model name (``strauss``, ``matern``, ``thomas``; ``csr`` is
        ``Uniform(n)``).
    verdict, runner_up : str
        The best-fitting model and the next one.
    n : int
        Observed count (of the uniform reference).
    simulation : Simulation, optional
        The share of true obstacles, realizations per model, root seed and sensor
        (:class:`Simulation`); default ``Simulation()``.
    params : dict, optional
        Fitted parameters per model for :func:`paper_region`.
    progress : callable, optional
        ``progress(done, total)`` per realization, over every model simulated (``total`` =
        ``simulation.reps`` times the number of distinct models among the verdict, the
        runner-up and
        uniform).

    Returns
    -------
    dict
        ``regime``, ``strategy`` (the paper's stance), ``paper_region``, and per simulated
        model (``verdict``, ``runner_up``, ``uniform``) the cost summary, plus the differences
        to uniform.
    """
    sim = Simulation() if simulation is None else simulation
    reps = sim.reps
    procs = dict(models)
    procs["csr"] = Uniform(n)
    for name in (verdict, runner_up):
        if name not in procs:
            msg = f"no fitted process for model {name!r}"
            raise InvalidParameterError(msg)
    runs: dict[str, dict[str, Any]] = {}
    done: dict[str, dict[str, Any]] = {}
    distinct = len({verdict, runner_up, "csr"})
    for label, name in (("verdict", verdict), ("runner_up", runner_up), ("uniform", "csr")):
        if name not in done:  # the same model is simulated once
            done[name] = _run(
                scenario, procs[name], sim, _offset(progress, len(done) * reps, distinct * reps)
            )
            done[name]["model"] = name
        runs[label] = done[name]
    base = runs["uniform"]["costs"]
    diffs = {}
    for label in ("verdict", "runner_up"):
        c = runs[label]["costs"]
        if len(c) > 1 and len(base) > 1:
            d = float(c.mean() - base.mean())
            se = math.sqrt(c.var(ddof=1) / len(c) + base.var(ddof=1) / len(base))
            diffs[label] = {
                "model": runs[label]["model"],
                "minus_uniform": d,
                "ci": [d - 1.96 * se, d + 1.96 * se],
            }
    regime = regime_of(verdict)
    region = paper_region(verdict, (params or {}).get(verdict, {})) if verdict != "csr" else ""
    out = {
        "regime": regime,
        "strategy": STRATEGIES[regime],
        "paper_region": region or paper_region("csr", {}),
        "true_fraction": sim.true_fraction,
        "reps": reps,
        "seed": sim.seed,
        "differences": diffs,
    }
    for label, run in runs.items():
        out[label] = {k: v for k, v in run.items() if k != "costs"}
    return out
