"""Loading sweep results for analysis: rows, design metadata, predictors and the paper's names."""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from .._files import read_json
from ..errors import AnalysisError
from ..processes import CLUSTER_PATTERNS

__all__ = [
    "NEEDS_ROWS",
    "SHAPE_PARAMETERS",
    "SYMBOLS",
    "Study",
    "check_varying",
    "load_study",
    "make_study",
    "require",
    "subsample",
    "symbol",
]


#: Sweep columns → the paper's symbols (for tables and figure labels).
SYMBOLS = {
    "gamma": "γ",
    "d": "d",
    "n_false": "n_F",
    "n_true": "n_T",
    "n": "n_o",
    "true_share": "true share",
    "kappa": "κ",
    "r0": "r0",
    "sigma": "σ",
    "mu": "μ",
    "radius": "r",
    "cost": "C",
    "n_disambiguations": "N_dis",
    "realised_n_false": "n_F",
    "realised_n_true": "n_T",
}
#: Parameters that shape the pattern (as opposed to obstacle counts).
SHAPE_PARAMETERS = ("gamma", "d", "kappa", "r0", "sigma", "mu", "radius")
_REQUIRED = ("cell", "rep", "cost", "n_disambiguations", "status")
#: What the analysis can only do with trial rows (not with per-cell summaries).
NEEDS_ROWS = (
    "the robust regressions",
    "the random forests",
    "the ZINB of N_dis",
    "the ECDF orderings",
)
#: Per-cell summary columns → the trial columns they stand for in summary mode.
_SUMMARY_COLUMNS = {
    "cost_mean": "cost",
    "length_mean": "length",
    "disambiguation_cost_mean": "disambiguation_cost",
    "n_disambiguations_mean": "n_disambiguations",
    "realised_n_false_mean": "n_F",
    "realised_n_true_mean": "n_T",
}


def symbol(name: str) -> str:
    """Return the paper's symbol for a column (the column name itself when it has none).

    Parameters
    ----------
    name : str
        A sweep column, e.g. ``gamma``.

    Returns
    -------
    str
        Its symbol in :data:`SYMBOLS`, e.g. ``γ``, or ``name``.
    """
    return SYMBOLS.get(name, name)


@dataclass(frozen=True)
class Study:
    """The trial rows of one sweep with what the analysis needs to know about its design.

    Attributes
    ----------
    name : str
        Design name.
    pattern : str
        Point process (``strauss``, ``matern``, ``uniform``, ...).
    composition : str
        ``false``, ``true`` or ``mixed``.
    rows : pandas.DataFrame
        One row per trial that reached the target (as :func:`oopgis.experiment.read_sweep`
        returns them), with the derived count columns ``n_F``, ``n_T`` and ``n_o`` (realised
        counts). Unreachable trials are set aside: their partial costs are not comparable.
    grid : dict
        The design's grid (parameter → levels).
    radius : float or None
        Scalar obstacle radius of the design, when it has one.
    source : str
        The results directory.
    unreachable : int
        Trials set aside before the models because they ended ``unreachable``.
    summary : bool
        ``True`` when the study was read from per-cell summaries (``cells.parquet``) instead of
        trial rows: then :attr:`rows` holds one row per cell, ``cost`` and
        ``n_disambiguations`` are the cell means over its reached trials, and the models and
        tests that need the trials themselves (:data:`NEEDS_ROWS`) are not run.
    design : dict
        The design as the sweep's manifest records it (obstacles, seed, ...).
    """

    name: str
    pattern: str
    composition: str
    rows: pd.DataFrame
    grid: dict = field(default_factory=dict)
    radius: float | None = None
    source: str = ""
    unreachable: int = 0
    summary: bool = False
    design: dict = field(default_factory=dict)

    @property
    def notes(self) -> list[str]:
        """What was set aside before the models (empty when nothing was)."""
        if self.summary:
            return [
                f"{self.name}: read from per-cell summaries ({len(self.rows)} cells; "
                f"{self.unreachable} unreachable trials set aside inside them): figures and "
                "findings average cell means with equal weight per cell; "
                f"{', '.join(NEEDS_ROWS)} need the trial rows (rerun the sweep: "
                "see results/README.md)"
            ]
        if not self.unreachable:
            return []
        total = len(self.rows) + self.unreachable
        return [
            f"{self.name}: {self.unreachable} of {total} trials ended unreachable and are set "
            f"aside; every model, table and figure is over the {len(self.rows)} reached trials"
        ]

    @property
    def varying(self) -> list[str]:
        """Grid parameters with more than one level, in grid order."""
        return [k for k, v in self.grid.items() if len(v) > 1 and k in self.rows]

    @property
    def count_column(self) -> str:
        """The column holding the obstacle count the paper uses for this composition."""
        if self.composition == "false":
            return "n_false" if "n_false" in self.grid else "n_F"
        if self.composition == "true":
            return "n_true" if "n_true" in self.grid else "n_T"
        return "n" if "n" in self.grid else "n_o"

    def regression_predictors(self) -> list[str]:
        """Return the predictors of the paper's cost models.

        They are the varying grid parameters except ``true_share``; for mixed studies in which
        neither ``n_false`` nor ``n_true`` varies, also the realised false count ``n_F`` when it
        varies (paper eq. A9: n_o and n_F).

        Returns
        -------
        list of str
        """
        preds = [k for k in self.varying if k != "true_share"]
        if self.composition == "mixed" and "n_false" not in preds and "n_true" not in preds:
            if self.rows["n_F"].nunique() > 1:
                preds.append("n_F")
        # the paper's clustered false/true cost models use κ and r0 only (eqs. A7, A10)
        return preds

    def zinb_predictors(self) -> tuple[list[str], list[str]]:
        """Return the predictors of the paper's ZINB model of N_dis (§4.5.3, Appendix A1).

        The count part has the varying shape parameters of the pattern (plus ``n_F`` for
        mixed studies, when it varies); the zero-inflation part has the obstacle count
        (:attr:`count_column`; ``n_T`` for mixed cluster patterns), when it varies.

        Returns
        -------
        count, inflation : list of str
            Predictors of the count part and of the zero-inflation part.
        """
        count = [k for k in self.varying if k in SHAPE_PARAMETERS]
        infl_col = self.count_column
        if self.composition == "mixed":
            if self.rows["n_F"].nunique() > 1:
                count.append("n_F")
            if self.pattern in CLUSTER_PATTERNS:
                infl_col = "n_T"
        infl = [infl_col] if infl_col in self.rows and self.rows[infl_col].nunique() > 1 else []
        return count, infl


def _check_complete(root: Path, manifest: dict, n_rows: int, allow_incomplete: bool) -> None:
    """Refuse a sweep with missing chunks (or warn how many trials are missing)."""
    import warnings

    from ..experiment.store import SweepStore

    n_trials = manifest.get("n_trials")
    if not isinstance(n_trials, int) or n_rows >= n_trials:
        return
    lost = n_trials - n_rows
    if allow_incomplete:
        warnings.warn(
            f"{root}: analysing {n_rows} finished trials; {lost} of {n_trials} are missing",
            UserWarning,
            stacklevel=3,
        )
        return
    done = SweepStore(root, manifest).done()
    gone = [k for k in range(int(manifest.get("n_chunks", 0))) if k not in done]
    names = ", ".join(f"part-{k:06d}.parquet" for k in gone[:3]) + (" ..." if len(gone) > 3 else "")
    msg = (
        f"{root} is incomplete: {lost} of {n_trials} trials missing in {len(gone)} chunk(s) "
        f"({names}); rerun the same `oopgis sweep` command to compute them, or pass "
        "--allow-incomplete to analyse the finished ones"
    )
    raise AnalysisError(msg)


def load_study(path: str | os.PathLike, *, allow_incomplete: bool = False) -> Study:
    """Read a sweep directory as a :class:`Study`.

    Parameters
    ----------
    path : str or os.PathLike
        A results directory (``manifest.json`` and ``trials/part-*.parquet``).
    allow_incomplete : bool
        Analyse the finished chunks of a sweep with missing chunks (a warning says how many
        trials are missing). Default: refuse it, naming the missing chunks.

    Returns
    -------
    Study
        Its rows are the trials that reached the target; the unreachable ones are set aside
        and counted in :attr:`Study.unreachable`.

    Raises
    ------
    oopgis.errors.AnalysisError
        When ``path`` is not an oopgis sweep, holds no rows (or only unreachable ones), lacks
        the result columns, or misses chunks (without ``allow_incomplete``).
    """
    from ..errors import OutputError
    from ..experiment import read_sweep
    from ..experiment.store import SweepStore

    root = Path(path)
    if not root.is_dir():
        msg = f"{root} is not a directory (expected an oopgis sweep: manifest.json + trials/)"
        raise AnalysisError(msg)
    if (root / "cells.parquet").is_file() and not (root / "trials").is_dir():
        return load_summary(root)
    try:
        manifest = SweepStore.read_manifest(root)
    except OutputError as exc:
        raise AnalysisError(str(exc)) from None
    if manifest is None or not (root / "trials").is_dir():
        msg = f"{root} is not an oopgis sweep (no manifest.json and trials/)"
        raise AnalysisError(msg)
    try:
        rows = read_sweep(root, columns=_columns(root, manifest))
    except Exception as exc:  # unreadable parquet
        msg = f"cannot read the trials of {root}: {exc}"
        raise AnalysisError(msg) from None
    if len(rows) == 0:
        msg = f"{root} holds no finished trials yet; run the sweep first"
        raise AnalysisError(msg)
    _check_complete(root, manifest, len(rows), allow_incomplete)
    missing = [c for c in _REQUIRED if c not in rows]
    if missing:
        msg = f"{root} lacks the result column(s) {', '.join(missing)}"
        raise AnalysisError(msg)
    design = manifest.get("design", {})
    study = make_study(
        rows,
        name=design.get("name", root.name),
        pattern=design.get("pattern", "unknown"),
        composition=design.get("composition", "mixed"),
        grid=design.get("grid", {}),
        radius=(design.get("obstacles") or {}).get("radius"),
        source=str(root),
    )
    study = replace(study, design=design)
    if len(study.rows) == 0:
        msg = f"every one of the {study.unreachable} trials of {root} ended unreachable"
        raise AnalysisError(msg)
    return study


def _columns(root: Path, manifest: dict) -> list[str] | None:
    """Columns the analysis reads (the rest of a trial row stays on disk)."""
    import pyarrow.parquet as pq

    parts = sorted((root / "trials").glob("part-*.parquet"))
    if not parts:
        return None
    try:
        names = pq.read_schema(parts[0]).names
    except Exception:  # a damaged first chunk: let the reader name it
        return None
    grid = list((manifest.get("design") or {}).get("grid", {}))
    keep = {*_REQUIRED, "length", "disambiguation_cost", "realised_n_false", "realised_n_true"}
    keep |= {"n", "n_true", "n_false", "true_share", *SHAPE_PARAMETERS, *grid}
    return [c for c in names if c in keep]


def load_summary(path: str | os.PathLike) -> Study:
    """Read per-cell summaries (``cells.parquet`` + ``manifest.json``) as a :class:`Study`.

    Parameters
    ----------
    path : str or os.PathLike
        A directory written by ``oopgis sweep --cells`` (:func:`~oopgis.analysis.export_cells`).

    Returns
    -------
    Study
        With :attr:`Study.summary` set: one row per cell that has a reached trial, ``cost``
        and ``n_disambiguations`` the means over the cell's reached trials, ``n_F``/``n_T``/
        ``n_o`` the mean realised counts.

    Raises
    ------
    oopgis.errors.AnalysisError
        When the directory lacks its manifest or its summaries cannot be read.
    """
    root = Path(path)
    if not (root / "manifest.json").is_file():
        msg = f"{root} has cells.parquet but no manifest.json (rerun oopgis sweep --cells)"
        raise AnalysisError(msg)
    manifest = read_json(root / "manifest.json", what="manifest", error=AnalysisError)
    if not isinstance(manifest, dict):
        msg = f"manifest {str(root / 'manifest.json')!r} must hold a JSON object"
        raise AnalysisError(msg)
    try:
        cells = pd.read_parquet(root / "cells.parquet")
    except (ValueError, OSError) as exc:
        msg = f"cannot read the per-cell summaries of {root}: {exc}"
        raise AnalysisError(msg) from None
    need = ["cell", "trials", "reached", "cost_mean", "n_disambiguations_mean"]
    missing = [c for c in need if c not in cells]
    if missing:
        msg = f"{root}/cells.parquet lacks the column(s) {', '.join(missing)}"
        raise AnalysisError(msg)
    design = manifest.get("design", {})
    ok = cells["reached"].to_numpy() > 0
    rows = cells.loc[ok].rename(columns=_SUMMARY_COLUMNS).reset_index(drop=True)
    if "n_F" in rows and "n_T" in rows:
        rows["n_o"] = rows["n_F"] + rows["n_T"]
    if len(rows) == 0:
        msg = f"no cell of {root} has a reached trial"
        raise AnalysisError(msg)
    return Study(
        design.get("name", root.name),
        design.get("pattern", "unknown"),
        design.get("composition", "mixed"),
        rows,
        dict(design.get("grid", {})),
        (design.get("obstacles") or {}).get("radius"),
        str(root),
        int(cells["trials"].sum() - cells["reached"].sum()),
        summary=True,
        design=design,
    )


def make_study(
    rows: pd.DataFrame,
    *,
    name: str = "study",
    pattern: str = "strauss",
    composition: str = "false",
    grid: dict | None = None,
    radius: float | None = 4.5,
    source: str = "",
) -> Study:
    """Make a :class:`Study` from trial rows in memory.

    Parameters
    ----------
    rows : pandas.DataFrame
        One row per trial, with at least ``cost`` (cast to float). When it has
        ``realised_n_false`` and ``realised_n_true``, the realised counts ``n_F``, ``n_T``
        and ``n_o = n_F + n_T`` are added. When it has ``status``, the ``unreachable`` rows
        are set aside (counted in :attr:`Study.unreachable`). The frame is copied, not
        modified.
    name, pattern, composition : str
        Design name, point process and composition (``false``, ``true`` or ``mixed``).
    grid : dict, optional
        Parameter → levels; defaults to the distinct values of the known parameter columns
        (counts, ``true_share`` and the shape parameters) present in ``rows``.
    radius : float or None
        Scalar obstacle radius (default 4.5, the paper's).
    source : str
        Where the rows come from.

    Returns
    -------
    Study
    """
    unreachable = 0
    if "status" in rows:
        keep = (rows["status"] != "unreachable").to_numpy()
        unreachable = int((~keep).sum())
        rows = rows.loc[keep].reset_index(drop=True)
    else:
        rows = rows.copy()
    if "realised_n_false" in rows:
        rows["n_F"] = rows["realised_n_false"].astype(np.int64)
        rows["n_T"] = rows["realised_n_true"].astype(np.int64)
        rows["n_o"] = rows["n_F"] + rows["n_T"]
    if grid is None:
        grid = {
            k: sorted(rows[k].unique().tolist())
            for k in ("n", "n_true", "n_false", "true_share", *SHAPE_PARAMETERS)
            if k in rows
        }
    rows["cost"] = rows["cost"].astype(np.float64)
    return Study(name, pattern, composition, rows, dict(grid), radius, source, unreachable)


def require(study: Study, columns: list[str], *, what: str) -> None:
    """Raise :class:`AnalysisError` unless ``columns`` exist and vary in the study.

    Parameters
    ----------
    study : Study
        The study whose rows are checked (its source or name starts the message).
    columns : list of str
        Columns that must be present and take at least two values; an empty list fails.
    what : str
        What needs them, for the message (e.g. ``"the regression of C"``).

    Raises
    ------
    oopgis.errors.AnalysisError
        When ``columns`` is empty or a column is missing or constant.
    """
    if not columns:
        msg = (
            f"{study.source or study.name}: {what} needs at least one predictor that varies "
            f"across the design (this sweep has {study.rows['cell'].nunique()} cell(s) and no "
            "varying parameter)"
        )
        raise AnalysisError(msg)
    for c in columns:
        if c not in study.rows:
            msg = f"{study.source or study.name}: {what} needs the column {c!r}, which is missing"
            raise AnalysisError(msg)
        if study.rows[c].nunique() < 2:
            msg = f"{study.source or study.name}: {what} needs {c!r} to vary, it is constant"
            raise AnalysisError(msg)


def check_varying(frame: pd.DataFrame, predictors: list[str], *, what: str) -> None:
    """Raise :class:`AnalysisError` unless ``predictors`` is non-empty and each one varies.

    Parameters
    ----------
    frame : pandas.DataFrame
        Rows holding every predictor column.
    predictors : list of str
        Columns that must take at least two values.
    what : str
        What needs them, for the message (e.g. ``"robust regression"``).

    Raises
    ------
    oopgis.errors.AnalysisError
        When ``predictors`` is empty or one is constant.
    """
    if not predictors:
        msg = f"{what} needs at least one varying predictor"
        raise AnalysisError(msg)
    for c in predictors:
        if frame[c].nunique() < 2:
            msg = f"{what} needs {c!r} to vary, it is constant"
            raise AnalysisError(msg)


def subsample(
    frame: pd.DataFrame, max_rows: int | None, seed: int
) -> tuple[pd.DataFrame, list[str]]:
    """Draw a seeded uniform subsample of at most ``max_rows`` rows, keeping the row order.

    Parameters
    ----------
    frame : pandas.DataFrame
        Rows to sample.
    max_rows : int or None
        Most rows kept; ``None``: no cap.
    seed : int
        Seed of the draw (without replacement).

    Returns
    -------
    sample : pandas.DataFrame
        The subsample, or ``frame`` itself when it has at most ``max_rows`` rows.
    notes : list of str
        One note saying how the subsample was drawn, or none when ``frame`` is returned.
    """
    n_total = len(frame)
    if max_rows is None or n_total <= max_rows:
        return frame, []
    idx = np.random.default_rng(seed).choice(n_total, size=max_rows, replace=False)
    note = f"fitted on a uniform subsample of {max_rows} of {n_total} rows (seed {seed})"
    return frame.iloc[np.sort(idx)], [note]
