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

from .._files import atomic_path
from .._version import __version__
from ..errors import AnalysisError, OutputError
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


def _cell_row(cell: int, g: pd.DataFrame, params: list[str]) -> dict[str, Any]:
    reached = g["status"].to_numpy() == "reached"
    n, k = len(g), int(reached.sum())
    lo, hi = wilson_interval(k, n)
    row: dict[str, Any] = {"cell": cell, **{p: g[p].iloc[0] for p in params}}
    row.update(trials=n, reached=k, reached_share=k / n, reached_lo=lo, reached_hi=hi)
    for col in [c for c in g.columns if c.startswith("realised_")]:
        row[f"{col}_mean"] = float(g[col].mean())
    if "close_pairs" in g.columns:
        row["close_pairs_mean"] = float(g["close_pairs"].mean())
    ok = g[reached]
    for stat in STATISTICS:
        x = ok[stat].to_numpy(dtype=np.float64)
        row[f"{stat}_mean"] = float(x.mean()) if k else np.nan
        row[f"{stat}_sd"] = float(x.std(ddof=1)) if k > 1 else np.nan
        qs = np.quantile(x, QUANTILES) if k else np.full(len(QUANTILES), np.nan)
        for q, v in zip(QUANTILES, qs, strict=True):
            row[f"{stat}_q{int(round(100 * q)):02d}"] = float(v)
    part = g.loc[~reached, "cost"]
    row["unreachable"] = n - k
    row["unreachable_cost_mean"] = float(part.mean()) if n > k else np.nan
    row["replans_mean"] = float(g["replans"].mean())
    return row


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
    out = [_cell_row(int(c), g, params) for c, g in rows.groupby("cell", sort=True)]
    return pd.DataFrame(out)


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
    folder = Path(out) / manifest["design"]["name"]
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        msg = f"cannot create the results folder {str(folder)!r}: {exc.strerror or exc}"
        raise OutputError(msg) from None
    with atomic_path(folder / "cells.parquet") as tmp:
        cells.to_parquet(tmp, index=False)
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
    with atomic_path(folder / "manifest.json") as tmp:
        tmp.write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    return folder
