"""Compact results: one row per sweep cell (counts, shares, means, spreads, quantiles).

A full sweep holds a row per trial (hundreds of thousands); its per-cell summary is a few
thousand rows that can live in a repository. Cost, length, disambiguation cost and N_dis are
summarised over the **reached** trials of each cell; unreachable trials are counted apart with
the mean of their partial costs; the reached share comes with its Wilson 95 % interval.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .._files import atomic_path, committed_together, make_folder
from .._validate import safe_name
from .._version import __version__
from ..errors import AnalysisError
from ..experiment.store import SweepStore
from ..experiment.trials import wilson_interval

__all__ = ["QUANTILES", "STATISTICS", "cell_summaries", "export_cells"]

#: Per-trial outcomes summarised per cell (over reached trials).
STATISTICS = ("cost", "length", "disambiguation_cost", "n_disambiguations")
#: Quantiles reported for each statistic.
QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
_META = ("cell", "rep", "status", "runtime", "replans", *STATISTICS)


def _store(path: str | os.PathLike) -> tuple[SweepStore, dict]:
    manifest = SweepStore.read_manifest(path)
    if manifest is None:
        msg = f"{str(path)!r} is not an oopgis sweep (no manifest.json)"
        raise AnalysisError(msg)
    return SweepStore(Path(path), manifest), manifest


def _cell_rows(rows: pd.DataFrame, params: list[str]) -> list[dict[str, Any]]:
    """One summary row per cell, from trial rows sorted by cell.

    Plain slices of the columns' arrays, one cell after another: a pandas group per cell was
    far slower (``benchmarks/RESULTS.md``, "Analysis"); the statistics are the same numpy
    calls on the same values.
    """
    cell = rows["cell"].to_numpy()
    starts = np.flatnonzero(np.r_[True, cell[1:] != cell[:-1]])
    ends = np.r_[starts[1:], len(cell)]
    reached_all = rows["status"].to_numpy() == "reached"
    par = {p: rows[p].to_numpy() for p in params}
    means = [c for c in rows.columns if c.startswith("realised_")]
    if "close_pairs" in rows.columns:
        means.append("close_pairs")
    mean_cols = {c: rows[c].to_numpy() for c in means}
    stats = {s: rows[s].to_numpy(dtype=np.float64) for s in STATISTICS}
    cost = stats["cost"]
    replans = rows["replans"].to_numpy()
    # quantiles of the cells whose trials all reached t and share the common count, in one
    # call per statistic (np.quantile along rows: the same values as cell by cell)
    sizes = ends - starts
    size = int(np.bincount(sizes).argmax()) if len(sizes) else 0
    full = (sizes == size) & (np.add.reduceat(reached_all, starts) == size) if size else sizes < 0
    slot = np.full(len(starts), -1)
    slot[full] = np.arange(int(full.sum()))
    idx = starts[full][:, None] + np.arange(max(size, 1))
    batch = (
        {s: np.quantile(v[idx], QUANTILES, axis=1) for s, v in stats.items()} if full.any() else {}
    )
    out = []
    for j, (a, b) in enumerate(zip(starts.tolist(), ends.tolist(), strict=True)):
        reached = reached_all[a:b]
        n, k = b - a, int(reached.sum())
        lo, hi = wilson_interval(k, n)
        row: dict[str, Any] = {"cell": int(cell[a]), **{p: v[a] for p, v in par.items()}}
        row.update(trials=n, reached=k, reached_share=k / n, reached_lo=lo, reached_hi=hi)
        for c, v in mean_cols.items():
            row[f"{c}_mean"] = float(v[a:b].mean())
        for stat, v in stats.items():
            x = v[a:b][reached]
            row[f"{stat}_mean"] = float(x.mean()) if k else np.nan
            row[f"{stat}_sd"] = float(x.std(ddof=1)) if k > 1 else np.nan
            if slot[j] >= 0:
                qs = batch[stat][:, slot[j]]
            else:
                qs = np.quantile(x, QUANTILES) if k else np.full(len(QUANTILES), np.nan)
            for q, val in zip(QUANTILES, qs, strict=True):
                row[f"{stat}_q{int(round(100 * q)):02d}"] = float(val)
        row["unreachable"] = n - k
        row["unreachable_cost_mean"] = float(cost[a:b][~reached].mean()) if n > k else np.nan
        row["replans_mean"] = float(replans[a:b].mean())
        out.append(row)
    return out


def cell_summaries(path: str | os.PathLike) -> pd.DataFrame:
    """Summarise a finished sweep per cell.

    Parameters
    ----------
    path : str or os.PathLike
        A sweep directory (``oopgis sweep --out``).

    Returns
    -------
    pandas.DataFrame
        One row per cell in cell order: the cell's parameters; ``trials``, ``reached``,
        ``reached_share`` with its Wilson interval (``reached_lo``, ``reached_hi``); means of
        the realised counts; for each of :data:`STATISTICS` the mean, sd and the quantiles of
        :data:`QUANTILES` over the reached trials (``cost_q50``...); ``unreachable`` and
        ``unreachable_cost_mean`` (partial costs); ``replans_mean`` over all trials.

    Raises
    ------
    oopgis.errors.AnalysisError
        Not a sweep, or a sweep with missing trials (rerun ``oopgis sweep`` to finish it).
    """
    store, manifest = _store(path)
    frames = [t.to_pandas() for t in store.iter_tables()]
    rows = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    if len(rows) != manifest["n_trials"]:
        msg = (
            f"sweep {str(path)!r} has {len(rows)} of its {manifest['n_trials']} trials; rerun "
            "`oopgis sweep` on it to finish the missing chunks before summarising"
        )
        raise AnalysisError(msg)
    skip = set(_META) | {c for c in rows.columns if c.startswith("realised_")} | {"close_pairs"}
    params = [c for c in rows.columns if c not in skip]
    if len(rows) and not rows["cell"].is_monotonic_increasing:
        rows = rows.sort_values("cell", kind="stable", ignore_index=True)
    return pd.DataFrame(_cell_rows(rows, params))


def export_cells(
    path: str | os.PathLike, out: str | os.PathLike, *, wall_seconds: float | None = None
) -> Path:
    """Write a sweep's per-cell summary and manifest into ``out/<design name>/``.

    Files: ``cells.parquet`` (:func:`cell_summaries`) and ``manifest.json`` (the design, its
    fingerprint, the seed, the versions the sweep ran with and the one writing the summary, the
    sweep's runs and their wall time), both written atomically.

    Parameters
    ----------
    path : str or os.PathLike
        A finished sweep directory.
    out : str or os.PathLike
        The results folder (``results/`` in the repository).
    wall_seconds : float, optional
        The sweep's wall time; default the sum of its runs' seconds in the manifest.

    Returns
    -------
    pathlib.Path
        The design's folder.
    """
    cells = cell_summaries(path)
    _, manifest = _store(path)
    # the name comes from a file on disk: it must stay one component of ``out``
    name = safe_name("the sweep's design name", manifest["design"].get("name"), error=AnalysisError)
    folder = make_folder(Path(out) / name, what="the results folder")
    meta = {
        "design": manifest["design"],
        "fingerprint": manifest["fingerprint"],
        "seed": manifest["seed"],
        "n_trials": manifest["n_trials"],
        "n_cells": len(cells),
        "sweep_versions": manifest.get("versions"),
        "summary_oopgis": __version__,
        "runs": manifest.get("runs"),
        "wall_seconds": wall_seconds
        if wall_seconds is not None
        else round(sum(float(r.get("seconds") or 0) for r in manifest.get("runs") or []), 3),
        "over": "cost, length, disambiguation cost and N_dis over reached trials per cell",
    }
    with committed_together():  # the summary and its manifest: both or neither (Ctrl-C)
        with atomic_path(folder / "cells.parquet") as tmp:
            cells.to_parquet(tmp, index=False)
        with atomic_path(folder / "manifest.json") as tmp:
            tmp.write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    return folder
