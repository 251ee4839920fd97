"""``oopgis analyze``: every model, table and figure of a set of sweeps.

They are written atomically as one report directory: ``report.html``, ``figures/*.png``,
``tables/*.csv`` and ``*.json``, and ``report.json``.
"""

from __future__ import annotations

import html
import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from .._files import atomic_dir, check_apart
from .._validate import fold_legacy
from ..errors import AnalysisError, OutputError
from . import figures as F
from .data import NEEDS_ROWS, Study, load_study, require, symbol
from .forest import random_forest
from .ordering import dominance_chain, prob_less, variability
from .regression import robust_regression
from .zinb import zinb

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "MARKER",
    "FindingsHook",
    "ModelOptions",
    "PairsHook",
    "analyse_study",
    "build_report",
]


MARKER = "report.json"

#: ``findings(studies, analyses)``: a table of claims held against the studies and their fitted
#: models (:func:`analyse_study`), shown first in the report and written as ``findings``.
FindingsHook = Callable[[list[Study], dict[str, dict]], pd.DataFrame]

#: ``pairs(studies)``: pairs of one-cell studies compared with each other, as
#: ``(first, second, record)``; the records are the ``radius_comparison`` table, and a paired
#: study needs no cost predictors of its own.
PairsHook = Callable[[list[Study]], list[tuple[Study, Study, dict]]]


@dataclass(frozen=True)
class ModelOptions:
    """How the paper's models are fitted (:func:`analyse_study`, :func:`build_report`).

    Attributes
    ----------
    log : bool
        Model log C instead of C in the robust regressions.
    max_rows : int or None
        Row cap of each model fit (seeded uniform subsample; ``None``: all rows; the ZINB is
        capped at 60,000).
    seed : int
        Seed of the subsamples and forests.
    """

    log: bool = False
    max_rows: int | None = 100_000
    seed: int = 0


def analyse_study(
    study: Study,
    *,
    models: ModelOptions | None = None,
    progress: Callable[[str], None] | None = None,
    **legacy: Any,
) -> dict:
    """Fit the paper's models to one study.

    Parameters
    ----------
    study : Study
        The study; its :meth:`~Study.regression_predictors` are the cost models' predictors.
    models : ModelOptions, optional
        Log C or C, the row cap and the seed of the fits (:class:`ModelOptions`); default
        ``ModelOptions()``.
    progress : callable, optional
        ``progress(message)`` before each fit.
    **legacy
        Deprecated: the fields of ``models`` as keywords (a :class:`DeprecationWarning`).

    Returns
    -------
    dict
        ``predictors`` (list of str) and the fitted models: ``regression`` (of C, or log C
        with ``ModelOptions(log=True)``) and ``forest``; ``regression_ndis`` and
        ``forest_ndis`` (with N_dis as a further predictor) when N_dis varies; ``zinb`` (of
        N_dis) when the study has ZINB predictors and N_dis has both zeros and positive counts.

    Raises
    ------
    oopgis.errors.AnalysisError
        When the study lacks the predictors a model needs.
    """
    (models,) = fold_legacy("analyse_study", legacy, ("models", ModelOptions, models))
    log, max_rows, seed = models.log, models.max_rows, models.seed
    say = progress or (lambda _m: None)
    preds = study.regression_predictors()
    if study.summary or not study.varying:
        # per-cell summaries carry no trial rows; a one-cell study has nothing to regress on
        why = "per-cell summaries" if study.summary else "one cell"
        return {"predictors": preds, "skipped": f"{', '.join(NEEDS_ROWS)} ({why})"}
    require(study, preds, what="the regression of C")
    out: dict = {"predictors": preds}
    rows = study.rows
    ndis = "n_disambiguations"
    say(f"{study.name}: robust regression ({len(rows)} rows)")
    out["regression"] = robust_regression(rows, preds, log=log, max_rows=max_rows, seed=seed)
    if rows[ndis].nunique() > 1:
        say(f"{study.name}: robust regression with N_dis")
        out["regression_ndis"] = robust_regression(
            rows, [*preds, ndis], log=log, max_rows=max_rows, seed=seed
        )
    say(f"{study.name}: random forest")
    out["forest"] = random_forest(rows, preds, max_rows=max_rows, seed=seed)
    if rows[ndis].nunique() > 1:
        say(f"{study.name}: random forest with N_dis")
        out["forest_ndis"] = random_forest(rows, [*preds, ndis], max_rows=max_rows, seed=seed)
    count, infl = study.zinb_predictors()
    if (count or infl) and (rows[ndis] == 0).any() and (rows[ndis] > 0).any():
        say(f"{study.name}: ZINB of N_dis")
        out["zinb"] = zinb(
            rows,
            count,
            infl,
            seed=seed,
            max_rows=None if max_rows is None else min(max_rows, 60_000),
        )
    return out


def _study_figures(study: Study) -> dict[str, Figure]:
    """Draw the paper's figures that this study's predictors allow, by file stem."""
    figs: dict[str, Figure] = {}
    r, v = study.rows, set(study.varying)
    n_col = study.count_column if study.count_column in r else None
    if {"gamma", "d"} <= v:
        figs["mean_vs_gamma_by_d"] = F.mean_vs(r, "gamma", "d")
        figs["mean_vs_d_by_gamma"] = F.mean_vs(r, "d", "gamma")
        figs["corr_gamma_vs_d"] = F.corr_vs(r, "d", "gamma", count=n_col)
        figs["contour_gamma_d"] = F.contour(r, "gamma", "d")
    if {"kappa", "r0"} <= v:
        figs["mean_vs_r0_by_kappa"] = F.mean_vs(r, "r0", "kappa")
        figs["contour_kappa_r0"] = F.contour(r, "kappa", "r0")
    if not figs:
        preds = study.regression_predictors()
        if len(preds) >= 2:
            figs[f"mean_vs_{preds[0]}_by_{preds[1]}"] = F.mean_vs(r, preds[0], preds[1])
    return figs


def _ordering(study: Study) -> tuple[dict[str, pd.DataFrame], dict[str, Figure]]:
    """Within-study ordering tables and ECDF figures (γ levels, true shares)."""
    tables: dict[str, pd.DataFrame] = {}
    figs: dict[str, Figure] = {}
    if study.summary:
        return tables, figs
    r = study.rows
    radius = study.radius or 4.5
    if "gamma" in study.varying and "d" in study.varying:
        g = sorted(r["gamma"].unique())
        pick = [g[0], g[len(g) // 2], g[-1]]
        rows, prob = [], []
        for band, sub in (("d ≤ 2r", r[r["d"] <= 2 * radius]), ("d > 2r", r[r["d"] > 2 * radius])):
            if not len(sub):
                continue
            samples = {f"γ={x:g}": sub.loc[sub["gamma"] == x, "cost"].to_numpy() for x in pick}
            ch = dominance_chain(samples)
            ch.insert(0, "band", band)
            rows.append(ch)
            var = variability({f"γ={x:g}": samples[f"γ={x:g}"] for x in pick[::-1]})
            var.insert(0, "band", band)
            tables[f"variability_gamma_{'near' if '≤' in band else 'far'}"] = var
            for d in sorted(sub["d"].unique()):
                cell = sub[sub["d"] == d]
                pl = prob_less(cell.loc[cell["gamma"] == g[-1], "cost"],
                               cell.loc[cell["gamma"] == g[0], "cost"],
                               labels=(f"γ={g[-1]:g}", f"γ={g[0]:g}"))  # fmt: skip
                prob.append({"d": d, **pl.as_dict()})
            if band == "d ≤ 2r":
                figs["ecdf_gamma_near"] = F.ecdfs(samples)
            else:
                figs["ecdf_gamma_far"] = F.ecdfs(samples)
        tables["dominance_gamma"] = pd.concat(rows, ignore_index=True)
        tables["prob_less_gamma_by_d"] = pd.DataFrame(prob)
    if "true_share" in study.varying:
        samples = {f"share {x:g}": r.loc[r["true_share"] == x, "cost"].to_numpy()
                   for x in sorted(r["true_share"].unique())}  # fmt: skip
        tables["dominance_true_share"] = dominance_chain(samples)
        figs["ecdf_true_share"] = F.ecdfs(samples)
    if "r0" in study.varying:
        lv = sorted(r["r0"].unique())
        samples = {f"r0={x:g}": r.loc[r["r0"] == x, "cost"].to_numpy() for x in lv}
        tables["variability_r0"] = variability(samples)
        figs["ecdf_r0"] = F.ecdfs({k: samples[k] for k in list(samples)[:: max(1, len(lv) // 4)]})
    return tables, figs


def _check_out(out: Path) -> None:
    if out.exists() and not out.is_dir():
        msg = f"--out {out} exists and is not a directory"
        raise OutputError(msg)
    if out.is_dir() and any(out.iterdir()) and not (out / MARKER).is_file():
        msg = f"--out {out} is a non-empty directory that is not an oopgis report"
        raise OutputError(msg)
    if not out.parent.is_dir():
        msg = f"cannot create {out}: the directory {out.parent} does not exist"
        raise OutputError(msg)
    if not os.access(out.parent, os.W_OK):
        msg = f"cannot write to {out.parent}"
        raise OutputError(msg)


def _json_default(v):
    if isinstance(v, (np.generic,)):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    return str(v)


class _Writer:
    def __init__(self, root: Path) -> None:
        self.root = root
        (root / "figures").mkdir()
        (root / "tables").mkdir()
        self.figures: list[tuple[str, str, str]] = []  # (section, file, caption)
        self.tables: list[tuple[str, str, pd.DataFrame]] = []

    def figure(self, section: str, stem: str, fig: Figure, caption: str = "") -> None:
        from ..plot import save_png

        name = f"figures/{stem}.png"
        save_png(fig, self.root / name, dpi=110)
        self.figures.append((section, name, caption or stem.replace("_", " ")))

    def table(self, section: str, stem: str, df: pd.DataFrame) -> None:
        df = df.reset_index(drop=True)
        df.to_csv(self.root / "tables" / f"{stem}.csv", index=False)
        text = df.to_json(orient="records", force_ascii=False, indent=1, default_handler=str)
        (self.root / "tables" / f"{stem}.json").write_text(text, encoding="utf-8")
        self.tables.append((section, stem, df))


def build_report(
    results: list[str | os.PathLike] | str | os.PathLike,
    out: str | os.PathLike,
    *,
    models: ModelOptions | None = None,
    progress: Callable[[str], None] | None = None,
    allow_incomplete: bool = False,
    findings: FindingsHook | None = None,
    pairs: PairsHook | None = None,
    **legacy: Any,
) -> Path:
    """Analyse one or more sweep directories and write the report directory ``out``.

    Parameters
    ----------
    results : path or list of paths
        Sweep directories (``manifest.json`` + ``trials/``). Several studies (e.g. false-only,
        mixed and true-only) add the cross-study comparisons (F ≤st M ≤st T).
    out : path
        Report directory: ``report.html``, ``figures/*.png``, ``tables/*.csv`` and
        ``tables/*.json``, ``report.json``. Built in a temporary sibling directory and renamed
        into place; an earlier oopgis report there is replaced.
    models : ModelOptions, optional
        How the models are fitted (:class:`ModelOptions`: log C or C, the row cap, the seed);
        default ``ModelOptions()``.
    progress : callable, optional
        ``progress(message)`` before each slow step.
    allow_incomplete : bool
        Analyse sweeps with missing chunks (their finished trials; see
        :func:`~oopgis.analysis.load_study`). Default: refuse them.
    findings : callable, optional
        ``findings(studies, analyses)`` returns a table of claims held against the studies,
        written as ``tables/findings.*`` and shown first, under "Paper findings" (``oopgis
        analyze`` passes :func:`oopgis.reproduction.findings_table`). Default: no such table.
    pairs : callable, optional
        ``pairs(studies)`` returns the one-cell studies compared pairwise, ``(first, second,
        record)``, written as ``tables/radius_comparison.*``; a paired study needs no cost
        predictors (``oopgis analyze`` passes :func:`oopgis.reproduction.radius_pairs`).
        Default: no pairs, and every study needs cost predictors.
    **legacy
        Deprecated: the fields of ``models`` as keywords (a :class:`DeprecationWarning`).

    Returns
    -------
    pathlib.Path
        The report directory.

    Raises
    ------
    oopgis.errors.AnalysisError
        A directory is not a sweep or lacks the predictors a model needs.
    oopgis.errors.OutputError
        ``out`` cannot be written.
    """
    (models,) = fold_legacy("build_report", legacy, ("models", ModelOptions, models))
    say = progress or (lambda _m: None)
    paths = [results] if isinstance(results, (str, os.PathLike)) else list(results)
    if not paths:
        msg = "give at least one results directory"
        raise AnalysisError(msg)
    out = Path(os.path.abspath(Path(out).expanduser()))
    # the report folder is replaced whole: it may neither be nor hold nor sit in a sweep read
    check_apart(out, [("a sweep to analyse", p) for p in paths])
    _check_out(out)
    t0 = time.perf_counter()
    pair = pairs or (lambda _studies: [])
    studies = _read_studies(paths, say, allow_incomplete, pair)
    with atomic_dir(out) as tmp:
        w = _Writer(tmp)
        analyses: dict[str, dict] = {}
        overview = []
        for s in studies:
            a = analyse_study(s, models=models, progress=say)
            analyses[s.name] = a
            overview.append(_overview_row(s, a))
            _write_study(w, s, a, say)
        w.table("Overview", "studies", pd.DataFrame(overview))
        _write_across_studies(w, studies, pair)
        table = None
        if findings is not None:
            say("findings table")
            table = findings(studies, analyses)
            w.table("Paper findings", "findings", table)
        meta = {
            "format": "oopgis-report/1",
            "studies": overview,
            "models": {s: {k: v.summary() for k, v in a.items() if hasattr(v, "summary")}
                       for s, a in analyses.items()},
            "options": {"log": models.log, "max_rows": models.max_rows, "seed": models.seed},
            "unreachable": {s.name: s.unreachable for s in studies},
            "notes": _notes(studies),
            "figures": [f for _, f, _ in w.figures],
            "tables": [t for _, t, _ in w.tables],
            "seconds": round(time.perf_counter() - t0, 2),
            "peak_rss_mb": _peak_rss_mb(),
        }  # fmt: skip
        _write_meta_and_html(tmp, w, meta, table)
    return out


def _read_studies(
    paths: list[str | os.PathLike],
    say: Callable[[str], None],
    allow_incomplete: bool,
    pairs: PairsHook,
) -> list[Study]:
    """Read every sweep, make the study names unique and check each unpaired has predictors."""
    studies = []
    for p in paths:
        say(f"reading {p}")
        studies.append(load_study(p, allow_incomplete=allow_incomplete))
    names = [s.name for s in studies]
    for i, s in enumerate(studies):  # unique names
        if names.count(s.name) > 1:
            studies[i] = replace(s, name=f"{s.name}-{i + 1}")
    paired = {id(x) for f, h, _ in pairs(studies) for x in (f, h)}
    for s in studies:
        if id(s) not in paired:  # one-cell studies enter only the two-sample comparisons
            require(s, s.regression_predictors(), what="the regression of C")
    return studies


def _peak_rss_mb() -> float | None:
    """Peak resident memory of this process so far, in MiB (``None`` where unknown)."""
    try:
        import resource
    except ImportError:  # not on Windows
        return None
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1)


def _notes(studies: list[Study]) -> list[str]:
    """Return the report's notes: what each study set aside before the models."""
    notes = [n for s in studies for n in s.notes]
    return notes or ["no trial ended unreachable: every model is over all the trials"]


def _overview_row(s: Study, a: dict) -> dict:
    """Return the study's row of the overview table (and of ``report.json``)."""
    return {
        "study": s.name, "pattern": s.pattern, "composition": s.composition,
        "rows": len(s.rows), "cells": int(s.rows["cell"].nunique()),
        "read_from": "cells" if s.summary else "trials",
        "predictors": ", ".join(symbol(p) for p in a["predictors"]),
        "mean_cost": float(s.rows["cost"].mean()),
        "mean_ndis": float(s.rows["n_disambiguations"].mean()),
        "over": "cell means (equal weight)" if s.summary else "reached runs",
        "unreachable": s.unreachable,
        "source": s.source,
    }  # fmt: skip


def _write_study(w: _Writer, s: Study, a: dict, say: Callable[[str], None]) -> None:
    """Write a study's model tables, figures and stochastic-ordering tables to its section."""
    sec = s.name
    for key in ("regression", "regression_ndis"):
        if key in a:
            w.table(sec, f"{s.name}_{key}", a[key].coefficients)
    w.table(sec, f"{s.name}_models", _models_table(a))
    for key in ("forest", "forest_ndis"):
        if key in a:
            w.table(sec, f"{s.name}_{key}_importance", a[key].importance)
            w.figure(
                sec,
                f"{s.name}_{key}_importance",
                F.importance(a[key]),
                f"RF importance, C ~ {', '.join(map(symbol, a[key].predictors))}",
            )
    if "zinb" in a:
        w.table(sec, f"{s.name}_zinb", a["zinb"].coefficients)
    say(f"{s.name}: figures and stochastic ordering")
    for stem, fig in _study_figures(s).items():
        w.figure(sec, f"{s.name}_{stem}", fig)
    tabs, figs = _ordering(s)
    for stem, df in tabs.items():
        w.table(sec, f"{s.name}_{stem}", df)
    for stem, fig in figs.items():
        w.figure(sec, f"{s.name}_{stem}", fig)


def _write_across_studies(w: _Writer, studies: list[Study], pairs: PairsHook) -> None:
    """Write the cross-study comparisons: the pairs, by composition (F ≤st M ≤st T), by pattern."""
    paired = pairs(studies)
    if paired:
        w.table("Across studies", "radius_comparison", pd.DataFrame([p for _, _, p in paired]))
    if any(s.summary for s in studies):
        return
    # the first pattern with two compositions, its first study of each (as the findings do)
    comps: dict[str, Study] = {}
    for pat in dict.fromkeys(s.pattern for s in studies):
        comps = {}
        for s in studies:
            if s.pattern == pat and s.varying and "true_share" not in s.varying:
                comps.setdefault(s.composition, s)
        if len(comps) >= 2:
            break
    if len(comps) >= 2:
        order = [c for c in ("false", "mixed", "true") if c in comps]
        samples: dict[str, np.ndarray] = {
            f"{c} ({comps[c].name})": comps[c].rows["cost"].to_numpy() for c in order
        }
        w.table("Across studies", "dominance_composition", dominance_chain(samples))
        w.figure(
            "Across studies", "ecdf_composition", F.ecdfs(samples), "ECDFs of C by composition"
        )
    pats = {s.pattern: s for s in studies if s.varying}
    if len(pats) >= 2:
        w.table(
            "Across studies",
            "variability_pattern",
            variability({p: s.rows["cost"].to_numpy() for p, s in pats.items()}),
        )


def _write_meta_and_html(tmp: Path, w: _Writer, meta: dict, findings: pd.DataFrame | None) -> None:
    """Write ``report.json`` (the marker) and ``report.html`` into the report directory."""
    (tmp / MARKER).write_text(json.dumps(meta, indent=1, default=_json_default,
                                         ensure_ascii=False), encoding="utf-8")  # fmt: skip
    (tmp / "report.html").write_text(_html(w, meta, findings), encoding="utf-8")


def _models_table(a: dict) -> pd.DataFrame:
    rows = []
    for key in ("regression", "regression_ndis"):
        if key in a:
            r = a[key]
            rows.append({"model": f"robust regression ({key})", "response": r.response,
                         "predictors": ", ".join(r.predictors), "n": r.n, "n_total": r.n_total,
                         "ols_rse": r.ols_rse, "robust_rse": r.robust_rse,
                         "dropped": ", ".join(r.dropped) or "none", "equation": r.equation(),
                         "notes": "; ".join([r.rule, *r.notes])})  # fmt: skip
    for key in ("forest", "forest_ndis"):
        if key in a:
            f = a[key]
            rows.append({"model": f"random forest ({key})", "response": "cost",
                         "predictors": ", ".join(f.predictors), "n": f.n_train,
                         "n_total": f.n_total, "oob_r2": f.oob_r2, "oob_mse": f.mse,
                         "ranking": ", ".join(f.ranking),
                         "notes": "100 trees, mtry = 1, leaf size 5; permutation importance "
                         f"on {f.n_test} held-out rows"})  # fmt: skip
    if "zinb" in a:
        z = a["zinb"]
        rows.append({"model": "ZINB (N_dis)", "response": "n_disambiguations",
                     "predictors": f"count: {', '.join(z.count)} | zero: {', '.join(z.inflation)}",
                     "n": z.n, "n_total": z.n_total, "lr_stat": z.lr_stat, "lr_df": z.lr_df,
                     "lr_p": z.lr_p, "converged": z.converged,
                     "notes": "; ".join(z.notes)})  # fmt: skip
    return pd.DataFrame(rows)


def _fmt_table(df: pd.DataFrame, max_rows: int = 60) -> str:
    shown = df.head(max_rows)
    body = shown.to_html(index=False, float_format=lambda v: f"{v:.4g}", border=0,
                         classes="t", na_rep="")  # fmt: skip
    if len(df) > max_rows:
        body += f"<p class='note'>first {max_rows} of {len(df)} rows; all in the CSV.</p>"
    return body


def _html(w: _Writer, meta: dict, findings: pd.DataFrame | None) -> str:
    e = html.escape
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>oopgis analysis</title>",
        "<style>body{font-family:sans-serif;max-width:1200px;margin:auto;padding:1em}"
        "table.t{border-collapse:collapse;font-size:12px;margin:.5em 0}"
        "table.t td,table.t th{border:1px solid #ccc;padding:2px 6px;vertical-align:top}"
        "img{max-width:560px;margin:4px;border:1px solid #eee}.note{color:#555;font-size:12px}"
        "figure{display:inline-block;margin:4px}figcaption{font-size:12px}</style></head><body>",
        "<h1>oopgis analysis report</h1>",
        f"<p class='note'>{len(meta['studies'])} study(ies); built in {meta['seconds']} s; "
        f"options {e(json.dumps(meta['options']))}. Every table is in <code>tables/</code> as "
        "CSV and JSON.</p>",
        *(f"<p class='note'>{e(n)}</p>" for n in meta["notes"]),
    ]
    if findings is not None:
        parts += [
            "<h2>Paper findings</h2>",
            "<p class='note'><a href='tables/findings.csv'>CSV</a> · "
            "<a href='tables/findings.json'>JSON</a></p>",
            _fmt_table(findings, max_rows=200),
        ]
    sections: list[str] = []
    for sec, _, _ in w.tables:
        if sec not in sections and sec != "Paper findings":
            sections.append(sec)
    for sec, _, _ in w.figures:
        if sec not in sections:
            sections.append(sec)
    for sec in sections:
        parts.append(f"<h2>{e(sec)}</h2>")
        for s2, f, cap in w.figures:
            if s2 == sec:
                parts.append(f"<figure><img src='{e(f)}' alt='{e(cap)}'>"
                             f"<figcaption>{e(cap)}</figcaption></figure>")  # fmt: skip
        for s2, stem, df in w.tables:
            if s2 == sec:
                parts.append(f"<h3>{e(stem)}</h3>")
                parts.append(f"<p class='note'><a href='tables/{e(stem)}.csv'>CSV</a> · "
                             f"<a href='tables/{e(stem)}.json'>JSON</a></p>")  # fmt: skip
                parts.append(_fmt_table(df))
    parts.append("</body></html>")
    return "\n".join(parts)
