"""The RD variant study: readings of the paper's RD on a reduced Strauss grid, paired trials."""

from __future__ import annotations

import json
import os
import time
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import HardCoreWarning, InvalidParameterError
from ..policies import Traversal
from .design import Design, load_design
from .sweep import TrialRunner
from .trials import traverse

__all__ = [
    "VARIANTS",
    "VARIANT_COMPOSITIONS",
    "VARIANT_DEFAULTS",
    "VARIANT_GRID",
    "VARIANT_SEED",
    "VariantStudy",
    "variant_design",
    "variant_study",
    "write_variant_study",
]


#: The options a variant may set and their defaults (the specification, docs/specification.md).
VARIANT_DEFAULTS: dict[str, Any] = {
    "penalty_factor": 0.5,
    "penalty_mode": "edge",
    "disambiguate_at": "vertex",
    "marks": "sampled",
}

#: Named variants: the options each changes from :data:`VARIANT_DEFAULTS`.
VARIANTS: dict[str, dict[str, Any]] = {
    "spec": {},
    "factor-1": {"penalty_factor": 1.0},
    "crossing": {"penalty_mode": "crossing"},
    "contact": {"disambiguate_at": "contact"},
    "mean-marks": {"marks": "mean"},
    "crossing+factor-1": {"penalty_mode": "crossing", "penalty_factor": 1.0},
    "mean-marks+factor-1": {"marks": "mean", "penalty_factor": 1.0},
}

#: Composition → the shipped design whose pattern, obstacles and lattice the study uses.
VARIANT_COMPOSITIONS = {"false": "strauss-false", "true": "strauss-true", "mixed": "strauss-mixed"}

#: The reduced grid: counts (n_F, n_T, or n of a 50/50 mixed pattern), d and γ.
VARIANT_GRID: dict[str, tuple[float, ...]] = {
    "n": (20, 60, 100),
    "d": (1.0, 4.0, 7.0, 10.0, 13.0),
    "gamma": (0.0, 0.5, 1.0),
}

#: Default root seed of the study (every variant and composition uses it: paired trials).
VARIANT_SEED = 20251218

#: The grid key that holds the count, per composition.
_COUNT_KEY = {"false": "n_false", "true": "n_true", "mixed": "n"}


def _options(name: str, options: Any) -> dict[str, Any]:
    """Return a variant's options with the defaults filled in, or raise naming the bad one."""
    if not isinstance(options, Mapping):
        msg = f"variant {name!r} must map options to values, got {type(options).__name__}"
        raise InvalidParameterError(msg)
    stray = sorted(set(options) - set(VARIANT_DEFAULTS))
    if stray:
        msg = (
            f"variant {name!r}: unknown option {stray[0]!r}; allowed: {', '.join(VARIANT_DEFAULTS)}"
        )
        raise InvalidParameterError(msg)
    return {**VARIANT_DEFAULTS, **options}


def variant_design(
    options: Mapping[str, Any],
    composition: str,
    *,
    grid: Mapping[str, Sequence[float]] | None = None,
    reps: int = 200,
    seed: int = VARIANT_SEED,
    name: str = "variant",
) -> Design:
    """Return the sweep design of one variant and composition on the reduced grid.

    The shipped design of :data:`VARIANT_COMPOSITIONS` (pattern, mixed mode and true share,
    obstacles, lattice) with the grid, replications and seed replaced, and the variant's
    options set where designs take them (``penalty_factor``, ``penalty_mode`` and
    ``disambiguate_at`` in the network table, ``marks`` in the obstacles table; defaults are
    left out, so the spec variant has the fingerprint of the plain reduced design).

    Parameters
    ----------
    options : Mapping
        Keys of :data:`VARIANT_DEFAULTS`.
    composition : {"false", "true", "mixed"}
        Which study.
    grid : Mapping, optional
        ``n`` (the count), ``d`` and ``gamma`` values; default :data:`VARIANT_GRID`.
    reps : int
        Replications per cell.
    seed : int
        Root seed.
    name : str
        The variant's name (in the design's name).

    Returns
    -------
    Design
    """
    if composition not in VARIANT_COMPOSITIONS:
        msg = f"composition must be one of {', '.join(VARIANT_COMPOSITIONS)}, got {composition!r}"
        raise InvalidParameterError(msg)
    opts = _options(name, options)
    grid = dict(VARIANT_GRID if grid is None else grid)
    if set(grid) != set(VARIANT_GRID):
        msg = f"grid must have exactly the keys n, d and gamma, got {sorted(grid)}"
        raise InvalidParameterError(msg)
    data = load_design(VARIANT_COMPOSITIONS[composition]).to_dict()
    data.update(
        name=f"variant-{name}-{composition}",
        description=f"RD variant {name!r}, {composition} obstacles, reduced Strauss grid",
        replications=reps,
        seed=seed,
        grid={
            _COUNT_KEY[composition]: [int(v) for v in grid["n"]],
            "d": [float(v) for v in grid["d"]],
            "gamma": [float(v) for v in grid["gamma"]],
        },
    )
    for key in ("penalty_factor", "penalty_mode", "disambiguate_at"):
        if opts[key] != VARIANT_DEFAULTS[key]:
            data["network"][key] = opts[key]
    if opts["marks"] != VARIANT_DEFAULTS["marks"]:
        data["obstacles"]["marks"] = opts["marks"]
    return Design.from_dict(data)


# -- running ---------------------------------------------------------------------------------------
_RUNNERS: dict[str, dict[str, dict[str, TrialRunner]]] = {}


def _runners(spec: dict) -> dict[str, dict[str, TrialRunner]]:
    """Return this process's runners, by composition then variant, built once per study."""
    key = json.dumps(spec, sort_keys=True)
    hit = _RUNNERS.get(key)
    if hit is None:
        _RUNNERS.clear()
        hit = {
            comp: {
                name: TrialRunner(
                    variant_design(
                        opts,
                        comp,
                        grid=spec["grid"],
                        reps=spec["reps"],
                        seed=spec["seed"],
                        name=name,
                    )  # fmt: skip
                )
                for name, opts in spec["variants"].items()
            }
            for comp in spec["compositions"]
        }
        _RUNNERS[key] = hit
    return hit


def _rep(
    runners: dict[str, TrialRunner], cell: int, rep: int
) -> tuple[dict[str, Traversal], tuple[int, int]]:
    """One replicate of a cell under every variant, on common random numbers.

    Each variant's trial is the one its own sweep would run (``trial_rng(seed, cell, rep)``,
    the same composition and obstacles); variants with the same marks see the same field, so
    it is sampled once per marks and traversed by each of them. Returns the traversals by
    variant and the realised ``(n_T, n_F)``.
    """
    fields: dict[str, Any] = {}
    out = {}
    for name, runner in runners.items():
        marks = runner.design.obstacles.marks
        opts = runner.design.rd_options
        if marks in fields:
            out[name] = traverse(runner.scenario, fields[marks], policy=runner.design.policy,
                                 **opts)  # fmt: skip
            continue
        real = runner.realize(cell, rep)  # the trial its own sweep runs
        fields[marks] = real.field
        out[name] = real.traversal
    field = next(iter(fields.values()))
    return out, (field.n_true, field.n_false)


def _cell_rows(spec: dict, composition: str, cell: int) -> list[dict[str, Any]]:
    """Run every replicate of one cell under every variant; one summary row per variant."""
    runners = _runners(spec)[composition]
    first = next(iter(runners.values()))
    params, _ = first.cell(cell)
    reps = first.design.replications
    acc: dict[str, list[Traversal]] = {name: [] for name in runners}
    counts = np.zeros((reps, 2))
    with warnings.catch_warnings():
        # unpackable hard cores are expected in parts of the paper's grid (as in the sweeps)
        warnings.simplefilter("ignore", HardCoreWarning)
        for rep in range(reps):
            travs, counts[rep] = _rep(runners, cell, rep)
            for name, trav in travs.items():
                acc[name].append(trav)
    base = _cell_columns(composition, cell, params, counts)
    return [
        {"variant": name, **base, **_options(name, spec["variants"][name]), **_stats(acc[name])}
        for name in runners
    ]


def _cell_columns(composition: str, cell: int, params: dict, counts: np.ndarray) -> dict[str, Any]:
    """Return the cell's parameters under the sweep's column names, for every composition.

    ``n_false``/``n_true`` are the grid counts (0 for the absent type), ``n`` their total,
    and ``n_F``/``n_T`` the mean realised counts (as the paper's mixed models use them).
    """
    n = int(params[_COUNT_KEY[composition]])
    if composition == "false":
        n_true, n_false = 0, n
    elif composition == "true":
        n_true, n_false = n, 0
    else:
        n_true = int(np.floor(params["true_share"] * n + 0.5))  # as cell_composition rounds
        n_false = n - n_true
    return {
        "composition": composition,
        "cell": cell,
        "n_false": n_false,
        "n_true": n_true,
        "n": n,
        "d": float(params["d"]),
        "gamma": float(params["gamma"]),
        "n_T": float(counts[:, 0].mean()),
        "n_F": float(counts[:, 1].mean()),
    }


def _stats(travs: list[Traversal]) -> dict[str, Any]:
    """Reps, reached count and share; mean and sd of C, L, N_dis over the reached runs."""
    reached = [t for t in travs if t.reached]
    out: dict[str, Any] = {"reps": len(travs), "reached": len(reached),
                           "reached_share": len(reached) / len(travs)}  # fmt: skip
    for key in ("cost", "length", "n_disambiguations"):
        x = np.array([getattr(t, key) for t in reached], dtype=np.float64)
        out[f"{key}_mean"] = float(x.mean()) if len(x) else np.nan
        out[f"{key}_sd"] = float(x.std(ddof=1)) if len(x) > 1 else (0.0 if len(x) else np.nan)
    unreached = [t.cost for t in travs if not t.reached]
    out["unreachable"] = len(unreached)
    out["unreachable_cost_mean"] = float(np.mean(unreached)) if unreached else np.nan
    return out


@dataclass(frozen=True)
class VariantStudy:
    """What :func:`variant_study` returns: one row per (variant, composition, cell), and how.

    Attributes
    ----------
    frame : pandas.DataFrame
        Columns ``variant``, ``composition``, ``cell``, the parameters (``n_false``,
        ``n_true``, ``n``, ``d``, ``gamma``; ``n_T``, ``n_F`` realised), the variant's options
        (``penalty_factor``, ``penalty_mode``, ``disambiguate_at``, ``marks``), ``reps``,
        ``reached``, ``reached_share``, ``cost_mean``/``cost_sd``, ``length_mean``/``_sd``,
        ``n_disambiguations_mean``/``_sd`` **over the reached runs** (NaN when none reached),
        ``unreachable`` and ``unreachable_cost_mean`` apart.
    manifest : dict
        Seed, reps, grid, variants, compositions, the designs' fingerprints, versions,
        workers and wall time.
    """

    frame: pd.DataFrame
    manifest: dict


def _check_study(variants: Any, compositions: Any, reps: Any, seed: Any, workers: Any) -> None:
    """Refuse empty or unknown variants and compositions, and bad counts."""
    if not isinstance(variants, Mapping) or not variants:
        msg = "variants must be a non-empty mapping of name -> options"
        raise InvalidParameterError(msg)
    for name, opts in variants.items():
        _options(name, opts)
    bad = [c for c in compositions if c not in VARIANT_COMPOSITIONS]
    if bad or not compositions:
        msg = (
            f"compositions must be some of {', '.join(VARIANT_COMPOSITIONS)}, got {compositions!r}"
        )
        raise InvalidParameterError(msg)
    for key, v, lo in (("reps", reps, 1), ("seed", seed, 0), ("workers", workers, 1)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            msg = f"{key} must be an integer >= {lo}, got {v!r}"
            raise InvalidParameterError(msg)


def variant_study(
    *,
    variants: Mapping[str, Mapping[str, Any]] | None = None,
    compositions: Iterable[str] = ("false", "true", "mixed"),
    grid: Mapping[str, Sequence[float]] | None = None,
    reps: int = 200,
    seed: int = VARIANT_SEED,
    workers: int = 1,
    progress: Callable[[int, int], None] | None = None,
) -> VariantStudy:
    """Run the RD variants on a reduced Strauss grid with common random numbers.

    For every composition (the designs of :data:`VARIANT_COMPOSITIONS`, their grid cut to
    ``grid``) and cell, replicate ``rep`` of every variant draws from
    ``trial_rng(seed, cell, rep)``: the same obstacle field (the same centres, truth and
    radii; ``marks="mean"`` replaces only the marks), so differences between variants are
    paired. Each variant's rows are the trials :func:`~oopgis.experiment.run_sweep` of its
    :func:`variant_design` would compute.

    Parameters
    ----------
    variants : Mapping, optional
        Name → options (keys of :data:`VARIANT_DEFAULTS`); default :data:`VARIANTS`.
    compositions : iterable of {"false", "true", "mixed"}
        The studies to run.
    grid : Mapping, optional
        ``n``, ``d`` and ``gamma`` values; default :data:`VARIANT_GRID`.
    reps : int
        Replications per cell.
    seed : int
        Root seed (shared by every variant and composition).
    workers : int
        Processes (1: in this process).
    progress : callable, optional
        ``progress(done, total)`` in cells, at the start and after each cell.

    Returns
    -------
    VariantStudy
    """
    variants = dict(VARIANTS if variants is None else variants)
    compositions = list(compositions)
    _check_study(variants, compositions, reps, seed, workers)
    grid = {k: list(v) for k, v in (VARIANT_GRID if grid is None else grid).items()}
    spec = {"variants": {k: dict(v) for k, v in variants.items()}, "compositions": compositions,
            "grid": grid, "reps": int(reps), "seed": int(seed)}  # fmt: skip
    t0 = time.perf_counter()
    runners = _runners(spec)  # builds and validates every design before any work
    n_cells = {comp: next(iter(runners[comp].values())).design.n_cells for comp in compositions}
    tasks = [(comp, c) for comp in compositions for c in range(n_cells[comp])]
    rows: list[dict[str, Any]] = []
    if progress is not None:
        progress(0, len(tasks))
    for done, part in enumerate(_execute(spec, tasks, int(workers)), start=1):
        rows.extend(part)
        if progress is not None:
            progress(done, len(tasks))
    frame = pd.DataFrame(rows)
    frame["_v"] = frame["variant"].map({name: i for i, name in enumerate(variants)})
    frame["_c"] = frame["composition"].map({c: i for i, c in enumerate(compositions)})
    frame = frame.sort_values(["_v", "_c", "cell"]).drop(columns=["_v", "_c"])
    manifest = _manifest(spec, runners, int(workers), time.perf_counter() - t0)
    return VariantStudy(frame.reset_index(drop=True), manifest)


def _init_worker(spec: dict) -> None:
    """Process-pool initializer: build and warm this process's runners once."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    for runners in _runners(spec).values():
        next(iter(runners.values())).warm()


def _execute(spec: dict, tasks: list[tuple[str, int]], workers: int) -> Iterable[list[dict]]:
    """Yield the rows of every task (composition, cell), in completion order."""
    if workers == 1:
        for comp, cell in tasks:
            yield _cell_rows(spec, comp, cell)
        return
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from .._interrupt import deferred, sigint_blocked, stop_workers

    ctx = mp.get_context("spawn")
    with deferred():  # locks and queues are not left half made by a Ctrl-C
        pool = ProcessPoolExecutor(workers, mp_context=ctx, initializer=_init_worker,
                                   initargs=(spec,))  # fmt: skip
    try:
        with sigint_blocked(), deferred():  # the workers never see Ctrl-C, even importing
            futures = [pool.submit(_cell_rows, spec, comp, cell) for comp, cell in tasks]
        for fut in as_completed(futures):
            yield fut.result()
    except (KeyboardInterrupt, GeneratorExit):
        stop_workers(pool)  # Ctrl-C: the rows in flight would be dropped, do not wait
        raise
    finally:
        with deferred():  # a Ctrl-C now waits: a pool half shut down outlives the process
            pool.shutdown(wait=True, cancel_futures=True)


def _manifest(spec: dict, runners: dict, workers: int, seconds: float) -> dict[str, Any]:
    """Return the manifest: seed, reps, grid, variants, designs, versions and wall time."""
    from .store import _versions, now

    return {
        "study": "rd-variants",
        "seed": spec["seed"],
        "reps": spec["reps"],
        "grid": spec["grid"],
        "compositions": {c: VARIANT_COMPOSITIONS[c] for c in spec["compositions"]},
        "variants": {k: _options(k, v) for k, v in spec["variants"].items()},
        "designs": {
            comp: {name: r.design.fingerprint for name, r in by_variant.items()}
            for comp, by_variant in runners.items()
        },
        "rng": "trial_rng(seed, cell, rep), the same for every variant (paired trials)",
        "over": "reached runs",
        "versions": _versions(),
        "workers": workers,
        "finished": now(),
        "seconds": round(seconds, 3),
    }


def write_variant_study(study: VariantStudy, out: str | os.PathLike) -> Path:
    """Write ``variants.parquet`` and ``manifest.json`` into the folder ``out`` (atomically).

    Parameters
    ----------
    study : VariantStudy
        What :func:`variant_study` returned.
    out : str or os.PathLike
        The folder (created).

    Returns
    -------
    pathlib.Path
        The folder.
    """
    from .._files import atomic_path, make_folder

    folder = make_folder(out)
    with atomic_path(folder / "variants.parquet") as tmp:
        study.frame.to_parquet(tmp, index=False)
    with atomic_path(folder / "manifest.json") as tmp:
        tmp.write_text(json.dumps(study.manifest, indent=1) + "\n", encoding="utf-8")
    return folder
