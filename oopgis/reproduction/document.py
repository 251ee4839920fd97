"""The reproduction document: every table of the paper beside ours, from the committed results.

:func:`write_reproduction` reads a results folder — per-cell summaries and manifests of every
design (``<design>/cells.parquet``, ``<design>/manifest.json``, written by ``oopgis sweep
--cells``), the analysis of the trial rows (``analysis/``, an ``oopgis analyze`` report) and,
when present, the RD-variant study (``rd-variants/``) and the timing of the full run
(``run.json``) — and writes one Markdown file. Nothing is simulated here: the document
regenerates exactly from the folder.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .._files import atomic_path, read_json
from ..errors import AnalysisError
from .findings import NOT_HERE
from .paper import (
    AUBURN,
    HEADLINES,
    PAPER_FORESTS,
    PAPER_MODELS,
    PAPER_ZINB,
    STRATEGIES,
    PaperModel,
    term_key,
)

__all__ = ["level_table", "share_readings", "variance_floor", "write_reproduction"]

_ANALYSIS = "analysis"
_VARIANTS = "rd-variants"
_ND = "n_disambiguations"
_SYM = {"gamma": "γ", "n_false": "n_F", "n_true": "n_T", "n": "n_o", "kappa": "κ",
        "n_disambiguations": "N_dis", "(Intercept)": "intercept"}  # fmt: skip


def _sym(term: str) -> str:
    if term in _SYM:
        return _SYM[term]
    if term.endswith("^2"):
        return f"{_sym(term[:-2])}²"
    return "·".join(_sym(f) for f in term.split(":")) if ":" in term else term


def _md(header: list[str], rows: list[list[Any]]) -> str:
    """Return a Markdown table (``|`` in cells escaped)."""

    def cell(v: Any) -> str:
        if isinstance(v, float):
            v = "—" if not np.isfinite(v) else f"{v:.4g}"
        return str(v).replace("|", "\\|").replace("\n", " ")

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def _read_manifest(folder: Path) -> dict:
    """Return the ``manifest.json`` of a folder of cell summaries (one error if unreadable)."""
    man = read_json(folder / "manifest.json", what="manifest", error=AnalysisError)
    if not isinstance(man, dict):
        msg = f"manifest {str(folder / 'manifest.json')!r} must hold a JSON object"
        raise AnalysisError(msg)
    return man


def _read_designs(root: Path) -> dict[str, tuple[dict, pd.DataFrame]]:
    out = {}
    for folder in sorted(p for p in root.iterdir() if (p / "cells.parquet").is_file()):
        manifest = _read_manifest(folder)
        if "design" not in manifest:  # another study's summaries (e.g. the share variants)
            continue
        out[manifest["design"]["name"]] = (manifest, pd.read_parquet(folder / "cells.parquet"))
    if not out:
        msg = (
            f"{root} holds no per-cell summaries (<design>/cells.parquet): run oopgis sweep --cells"
        )
        raise AnalysisError(msg)
    return out


def _read_analysis(root: Path) -> tuple[dict, Path]:
    rep = root / _ANALYSIS
    try:
        meta = read_json(rep / "report.json", what="analysis report", error=AnalysisError)
    except (OSError, ValueError):
        msg = (
            f"{rep} holds no analysis of the trial rows (report.json): run `oopgis analyze "
            f"SWEEP_DIRS... --out {rep}` on the raw sweeps first (results/README.md)"
        )
        raise AnalysisError(msg) from None
    return meta, rep


def _table(rep: Path, stem: str) -> pd.DataFrame | None:
    p = rep / "tables" / f"{stem}.csv"
    return pd.read_csv(p) if p.is_file() else None


def _cell_frame(cells: pd.DataFrame) -> pd.DataFrame:
    """Cells with the paper models' predictor columns (realised means where not in the grid)."""
    f = cells.copy()
    if "realised_n_false_mean" in f:
        f["n_F"] = f["realised_n_false_mean"]
        f["n_T"] = f["realised_n_true_mean"]
    f[_ND] = f.get("n_disambiguations_mean")
    return f


def level_table(designs: dict[str, tuple[dict, pd.DataFrame]]) -> pd.DataFrame:
    """Hold each paper model of C (without N_dis) against our cell means over its design.

    Parameters
    ----------
    designs : dict
        Design name → (manifest, per-cell summaries).

    Returns
    -------
    pandas.DataFrame
        Per model: cells, our mean of cell means, the paper model's mean prediction over the
        same cells, their difference (bias), the RMSE of the cell-wise differences and the
        share of cells where the paper's prediction is below ours.
    """
    rows = []
    for key, model in PAPER_MODELS.items():
        if model.with_ndis or model.study not in designs:
            continue
        cells = _cell_frame(designs[model.study][1])
        ok = cells["reached"] > 0
        ours = cells.loc[ok, "cost_mean"].to_numpy()
        pred = model.predict(cells.loc[ok])
        diff = ours - pred
        rows.append({"model": key, "equation": model.equation, "cells": int(ok.sum()),
                     "ours": float(ours.mean()), "paper": float(pred.mean()),
                     "bias": float(diff.mean()), "rmse": float(np.sqrt(np.mean(diff**2))),
                     "share_ours_above": float(np.mean(diff > 0))})  # fmt: skip
    return pd.DataFrame(rows)


def share_readings(cells: pd.DataFrame) -> pd.DataFrame:
    """Read the true-share effect (30 % → 70 %) every way the paper's sentence allows.

    Parameters
    ----------
    cells : pandas.DataFrame
        Per-cell summaries of a design varying ``true_share`` over at least 0.3 and 0.7.

    Returns
    -------
    pandas.DataFrame
        One row per reading: what is compared, its value at 30 % and at 70 %, and the ratio.
    """
    c = cells
    if "true_share" not in c or not {0.3, 0.7} <= set(np.round(c["true_share"], 6)):
        msg = "the true-share readings need a design with true shares 0.3 and 0.7"
        raise AnalysisError(msg)

    def wmean(col: str, sub: pd.DataFrame) -> float:
        return float((sub[col] * sub["reached"]).sum() / sub["reached"].sum())

    def all_runs(sub: pd.DataFrame) -> float:
        part = sub["unreachable_cost_mean"].fillna(0.0) * sub["unreachable"]
        return float(((sub["cost_mean"].fillna(0.0) * sub["reached"]) + part).sum()
                     / sub["trials"].sum())  # fmt: skip

    lo, hi = c[np.isclose(c["true_share"], 0.3)], c[np.isclose(c["true_share"], 0.7)]
    count = next((k for k in ("n", "kappa") if k in c and c[k].nunique() > 1), None)
    rows = []

    def add(what: str, a: float, b: float) -> None:
        rows.append({"reading": what, "share_30": a, "share_70": b, "ratio": b / a})

    add("mean C over reached runs (the paper's wording)", wmean("cost_mean", lo),
        wmean("cost_mean", hi))  # fmt: skip
    add("mean C over all runs (unreachable with their partial cost)", all_runs(lo), all_runs(hi))
    add("mean C − 99 (cost above the obstacle-free route)", wmean("cost_mean", lo) - 99.0,
        wmean("cost_mean", hi) - 99.0)  # fmt: skip
    add("mean length walked − 99", wmean("length_mean", lo) - 99.0,
        wmean("length_mean", hi) - 99.0)  # fmt: skip
    add("mean disambiguation cost", wmean("disambiguation_cost_mean", lo),
        wmean("disambiguation_cost_mean", hi))  # fmt: skip
    add("mean replans", float(lo["replans_mean"].mean()), float(hi["replans_mean"].mean()))
    if count is not None:
        top = c[count].max()
        a, b = lo[lo[count] == top], hi[hi[count] == top]
        add(f"mean C − 99 at the largest {count} = {top:g}", wmean("cost_mean", a) - 99.0,
            wmean("cost_mean", b) - 99.0)  # fmt: skip
    keys = [k for k in c.columns if k in ("n", "d", "gamma", "kappa", "r0")]
    p = c.pivot_table(index=keys, columns="true_share", values="cost_mean")
    r = (p[0.7] - 99.0) / (p[0.3] - 99.0)
    at = dict(zip(keys, np.atleast_1d(r.idxmax()), strict=True))
    where = ", ".join(f"{k} = {v:g}" for k, v in at.items())
    best = r.idxmax()
    add(
        f"largest cell-wise ratio of C − 99 ({where})",
        float(p[0.3].loc[best] - 99.0),
        float(p[0.7].loc[best] - 99.0),
    )
    return pd.DataFrame(rows)


def _coef_rows(model: PaperModel, ours: pd.DataFrame | None, dropped: list[str]) -> list[list]:
    have = {}
    if ours is not None:
        have = {term_key(t): r for t, r in zip(ours["term"], ours.itertuples(), strict=True)}
    ours_dropped = {term_key(t) for t in dropped}
    keys = [term_key(t) for t in model.terms]
    keys += [k for k in have if k not in keys]
    keys += [term_key(t) for t in model.removed if term_key(t) not in keys]
    out = []
    for k in keys:
        name = next((t for t in model.terms if term_key(t) == k), None) or (
            "(Intercept)"
            if not k
            else (f"{k[0]}^2" if len(k) == 2 and k[0] == k[1] else ":".join(k))
        )
        paper = model.terms.get(name)
        r = have.get(k)
        if r is None:
            ours_s = "dropped" if k in ours_dropped else "not in our model"
            verdict = ("agrees (both drop it)" if paper is None else
                       "differs: we drop it" if k in ours_dropped else "—")  # fmt: skip
        else:
            est, se = float(r.estimate), float(r.se)
            ours_s = f"{est:.4g} ± {1.96 * se:.2g}"
            if paper is None:
                verdict = "differs: the paper drops it"
            elif not np.isfinite(est):  # no estimate: no verdict
                verdict = NOT_HERE
            elif np.isfinite(se) and abs(est - paper) <= 1.96 * se:
                verdict = "agrees (within 95 % CI)"
            elif np.sign(est) == np.sign(paper):
                verdict = "same sign, outside CI" if np.isfinite(se) else "same sign (no SE)"
            else:
                verdict = "differs (sign)"
        out.append([_sym(name), "—" if paper is None else f"{paper:g}", ours_s, verdict])
    return out


def _regression_section(meta: dict, rep: Path, names: set[str]) -> list[str]:
    parts = ["## Robust regressions of C (Huber M-estimation, backward elimination)", "",
             "Every coefficient of the paper's fitted models beside ours (estimate ± 1.96 SE, "
             "on the seeded subsample named in each model's `n`); a term the paper keeps and "
             "we drop, or the reverse, is marked. Residual standard errors are OLS → robust "
             "(normalised MAD scale).", ""]  # fmt: skip
    for key, model in PAPER_MODELS.items():
        if model.study not in names:
            continue
        part = "regression_ndis" if model.with_ndis else "regression"
        summ = (meta.get("models", {}).get(model.study) or {}).get(part)
        coefs = _table(rep, f"{model.study}_{part}")
        title = f"### `{key}` — {model.section} ({model.equation})"
        if summ is None:
            parts += [title, "", f"Not fitted: {model.study} has no `{part}` in the analysis.", ""]
            continue
        parts += [title, "", f"Ours: `{summ['equation']}` (n = {summ['n']:,} of "
                  f"{summ['n_total']:,} rows).", ""]  # fmt: skip
        parts.append(_md(["term", "paper", "ours", "verdict"],
                         _coef_rows(model, coefs, summ.get("dropped", []))))  # fmt: skip
        if model.rse_ols is not None:
            parts += ["", _md(["residual SE", "paper", "ours"], [
                ["OLS", f"{model.rse_ols:g}", f"{summ['ols_rse']:.3g}"],
                ["robust", f"{model.rse_robust:g}", f"{summ['robust_rse']:.3g}"]])]  # fmt: skip
        if model.note:
            parts += ["", f"Note: {model.note}."]
        parts.append("")
    return parts


def variance_floor(cells: pd.DataFrame) -> dict[str, float]:
    """Split the variance of C over a design's reached runs into within- and between-cell parts.

    No model of C on the design's parameters can have a mean squared residual below the pooled
    within-cell variance, nor explain more than ``1 − within / total`` of the variance.

    Parameters
    ----------
    cells : pandas.DataFrame
        Per-cell summaries (``reached``, ``cost_mean``, ``cost_sd``).

    Returns
    -------
    dict
        ``within`` (pooled within-cell variance), ``total`` (variance over all reached runs)
        and ``max_r2``.
    """
    c = cells[cells["reached"] > 1]
    k, m, sd = c["reached"].to_numpy(float), c["cost_mean"].to_numpy(), c["cost_sd"].to_numpy()
    ss_within = float(np.sum((k - 1) * sd**2))
    grand = float(np.sum(k * m) / k.sum())
    ss_between = float(np.sum(k * (m - grand) ** 2))
    within = ss_within / float(np.sum(k - 1))
    total = (ss_within + ss_between) / float(k.sum() - 1)
    return {"within": within, "total": total, "max_r2": 1.0 - within / total}


def _forest_section(meta: dict, names: set[str], designs: dict) -> list[str]:
    floor = []
    for pf in PAPER_FORESTS.values():
        if pf.with_ndis or pf.study not in names or pf.msr is None or pf.r2 is None:
            continue
        v = variance_floor(designs[pf.study][1])
        implied = pf.msr / (1.0 - pf.r2)
        floor.append([pf.study, f"{v['within']:.2f}", f"{v['total']:.2f}",
                      f"{100 * v['max_r2']:.1f} %", f"{implied:.2f}",
                      f"{implied / v['total']:.2f}"])  # fmt: skip
    rows = []
    for key, pf in PAPER_FORESTS.items():
        if pf.study not in names:
            continue
        ours = (meta.get("models", {}).get(pf.study) or {}).get(
            "forest_ndis" if pf.with_ndis else "forest"
        )
        if ours is None:
            continue
        rank = [_sym(p) for p in ours["ranking"]]
        prank = [_sym(p) for p in pf.importance]
        rows.append([key,
                     "—" if pf.r2 is None else f"{100 * pf.r2:.2f} %",
                     f"{100 * ours['oob_r2']:.2f} %",
                     "—" if pf.msr is None else f"{pf.msr:g}", f"{ours['mse']:.2f}",
                     ", ".join(prank), ", ".join(rank),
                     "agrees" if rank == prank else "differs"])  # fmt: skip
    return ["## Random forests (100 trees, mtry = 1, node size 5)", "",
            "R² is the out-of-bag variance explained, MSR the out-of-bag mean squared residual, "
            "the order is by permutation importance (R's %IncMSE analogue).", "",
            _md(["model", "R² paper", "R² ours", "MSR paper", "MSR ours", "order paper",
                 "order ours", "order verdict"], rows), "",
            "The mean squared residual of any model of C on the design's parameters is bounded "
            "below by the pooled within-cell variance of C, and its R² above by 1 − within / "
            "total. The paper's own pair (R², MSR) implies a total variance MSR / (1 − R²):",
            "",
            _md(["study", "within-cell variance (ours)", "total variance (ours)",
                 "largest attainable R² (ours)", "total variance implied by the paper",
                 "paper / ours"], floor), ""]  # fmt: skip


def _zinb_section(rep: Path, names: set[str]) -> list[str]:
    rows = []
    for study, pz in PAPER_ZINB.items():
        if study not in names:
            continue
        t = _table(rep, f"{study}_zinb")
        if t is None:
            continue
        for part, coefs in (("count", pz.count), ("zero", pz.zero)):
            for term, val in coefs.items():
                r = t[(t["part"] == part) & (t["term"] == term)]
                if not len(r):
                    rows.append([study, part, _sym(term), f"{val:g}", "not in our model", "—"])
                    continue
                est, se, p = (float(r[c].iloc[0]) for c in ("estimate", "se", "p"))
                ok = np.isfinite(se) and abs(est - val) <= 1.96 * se
                same = np.sign(est) == np.sign(val)
                verdict = (
                    NOT_HERE if not np.isfinite(est) else
                    "agrees (within 95 % CI)" if ok else "same sign" if same else "differs (sign)"
                )  # fmt: skip
                rows.append([study, part, _sym(term), f"{val:g}",
                             f"{est:.4g} ± {1.96 * se:.2g} (p = {p:.2g})", verdict])  # fmt: skip
        for term in pz.not_significant:
            r = t[(t["part"] == "count") & (t["term"] == term)]
            if len(r):
                p = float(r["p"].iloc[0])
                rows.append([study, "count", _sym(term), "not significant",
                             f"{float(r['estimate'].iloc[0]):.4g} (p = {p:.2g})",
                             NOT_HERE if not np.isfinite(p) else
                             "agrees" if p >= 0.05 else "differs (significant)"])  # fmt: skip
    return [
        "## Zero-inflated negative binomial models of N_dis",
        "",
        "Count part: log of the expected N_dis; zero part: logit of an excess zero.",
        "",
        _md(["study", "part", "term", "paper", "ours", "verdict"], rows),
        "",
    ]


def _findings_section(rep: Path, reasons: dict[str, str]) -> tuple[list[str], pd.DataFrame]:
    f = _table(rep, "findings")
    if f is None:
        msg = f"{rep}/tables/findings.csv is missing: rerun oopgis analyze on the sweeps"
        raise AnalysisError(msg)
    rows = []
    for r in f.itertuples():
        note = "" if pd.isna(r.note) else str(r.note)
        why = next((v for k, v in reasons.items() if k in str(r.claim)), "")
        if str(r.verdict).startswith("differs") and why:
            note = f"{note}; {why}" if note else why
        rows.append([r.source, r.claim, r.paper, r.ours, r.verdict,
                     "" if pd.isna(r.study) else r.study, note])  # fmt: skip
    return [
        "## Every claim of the findings",
        "",
        "Computed from the trial rows of every design (reached runs).",
        "",
        _md(["source", "claim", "paper", "ours", "verdict", "study", "note"], rows),
        "",
    ], f


def _variants_section(root: Path) -> list[str]:
    folder = root / _VARIANTS
    if not (folder / "variants.parquet").is_file():
        return ["## RD variants", "", f"No variant study in {folder} (run scripts/rd_variants.py).",
                ""]  # fmt: skip
    from .variants import variant_fit

    frame = pd.read_parquet(folder / "variants.parquet")
    fit = variant_fit(frame)
    man = {}
    if (folder / "manifest.json").is_file():
        man = _read_manifest(folder)
    cols = list(fit.columns)
    var = []
    for (comp, name), g in frame.groupby(["composition", "variant"], sort=False):
        v = variance_floor(g)
        var.append([comp, name, f"{v['within']:.2f}", f"{v['total']:.2f}",
                    f"{100 * v['max_r2']:.1f} %"])  # fmt: skip
    spread = ["", "Spread of C under each variant (the random-forest floor above): pooled "
              "within-cell and total variance over the reduced grid.", "",
              _md(["composition", "variant", "within-cell variance", "total variance",
                   "largest attainable R²"], var), ""]  # fmt: skip
    return ["## RD variants: which reading of the paper reproduces its fitted models", "",
            "Each variant runs the same seeds over a reduced Strauss grid (common random "
            "numbers); its cell means are held against the paper's fitted models (false-only "
            "eq. 4.2, true-only and mixed counterparts) over the same cells. "
            + (f"Study: {man.get('reps', '?')} reps per cell, seed {man.get('seed', '?')}."
               if man else ""), "",
            _md(cols, fit.to_numpy().tolist()), *spread]  # fmt: skip


def _share_variants_section(root: Path) -> list[str]:
    folder = root / "true-share-variants"
    if not (folder / "cells.parquet").is_file():
        return []
    c = pd.read_parquet(folder / "cells.parquet")
    man = _read_manifest(folder)
    rows = []
    for name, g in c.groupby("variant", sort=False):
        t = share_readings(g.drop(columns="variant")).set_index("reading")
        main = t.iloc[0]
        top = t[t.index.str.startswith("mean C − 99 at the largest")].iloc[0]
        rows.append([name, f"{main['share_30']:.2f}", f"{main['share_70']:.2f}",
                     f"×{main['ratio']:.3f}", f"×{t.iloc[2]['ratio']:.2f}",
                     f"×{top['ratio']:.2f}"])  # fmt: skip
    grid = ", ".join(
        f"{k} ∈ {{{', '.join(f'{v:g}' for v in vs)}}}" for k, vs in man["grid"].items()
    )
    return ["### The true share under each RD variant", "",
            f"`strauss-mixed-ratios` cut to {grid}, {man['reps']} reps per cell, the same seed "
            "for every variant (scripts/true_share_variants.py).", "",
            _md(["variant", "C̄ at 30 %", "C̄ at 70 %", "ratio of C̄", "ratio of C̄ − 99",
                 "ratio of C̄ − 99 at n = 100"], rows), ""]  # fmt: skip


def _runs_section(root: Path, designs: dict, meta: dict) -> list[str]:
    rows, total_t, total_s = [], 0, 0.0
    for name, (man, cells) in designs.items():
        total_t += int(man["n_trials"])
        total_s += float(man.get("wall_seconds") or 0.0)
        rows.append([f"`{name}`", f"{int(man['n_trials']):,}", f"{len(cells):,}", man["seed"],
                     f"{float(man.get('wall_seconds') or 0):.0f} s",
                     f"`{man['fingerprint'][:12]}`"])  # fmt: skip
    parts = ["## The runs", "", _md(["design", "trials", "cells", "seed",
                                     "sweep wall time (its manifest)", "fingerprint"], rows), "",
             f"All designs: {total_t:,} trials, {total_s:.0f} s of sweeps "
             f"({total_s / 60:.1f} min). The analysis of the trial rows took "
             f"{meta.get('seconds', float('nan')):.0f} s at a peak of "
             f"{meta.get('peak_rss_mb') or float('nan'):.0f} MiB resident memory."]  # fmt: skip
    run = root / "run.json"
    if run.is_file():
        r = read_json(run, what="run record", error=AnalysisError)
        parts.append(
            f"Measured end to end in one run ({r.get('machine', 'this machine')}): sweeps "
            f"{r['sweep_seconds']:.0f} s + analysis {r['analysis_seconds']:.0f} s = "
            f"{(r['sweep_seconds'] + r['analysis_seconds']) / 60:.1f} min; analysis peak "
            f"{r['analysis_peak_mb']:.0f} MiB (`results/run.json`"
            + (f"; {r['note']}" if r.get("note") else "")
            + ")."
        )
    return [*parts, ""]


def _headline_section(findings: pd.DataFrame, shares: list[tuple[str, pd.DataFrame]]) -> list[str]:
    rows = []
    for key, claim in HEADLINES.items():
        sub = findings[
            (findings["source"] == "abstract")
            & findings["claim"].str.contains(
                {"regular": "regular", "clustered": "cluster", "true_share": "true share"}[key]
            )
        ]
        for r in sub.itertuples():
            rows.append([claim, r.paper, r.ours, r.verdict, r.study])
    for name, t in shares:
        t = t[np.isfinite(t["ratio"].to_numpy(np.float64))]  # a reading without a ratio: none
        if not len(t):
            rows.append([HEADLINES["true_share"] + " — closest other reading", "×≈2", NOT_HERE,
                         NOT_HERE, name])  # fmt: skip
            continue
        best = t.iloc[(t["ratio"] - 2.0).abs().argmin()]
        rows.append([HEADLINES["true_share"] + " — closest other reading", "×≈2",
                     f"×{best['ratio']:.2f}: {best['reading']}",
                     "agrees" if 1.7 <= best["ratio"] <= 2.2 else "differs", name])  # fmt: skip
    return ["## Headline claims", "", _md(["claim", "paper", "ours", "verdict", "study"], rows),
            ""]  # fmt: skip


def _strategies_section(findings: pd.DataFrame) -> list[str]:
    rows = []
    for comp, (strauss, matern) in STRATEGIES.items():
        st = findings[findings["claim"].str.startswith(f"{comp} only, Strauss")]
        ma = findings[findings["claim"].str.startswith(f"{comp}, Matérn")]
        rows.append([comp, strauss, "; ".join(st["ours"]) or "—",
                     "; ".join(st["verdict"]) or "—", matern, "; ".join(ma["ours"]) or "—",
                     "; ".join(ma["verdict"]) or "—"])  # fmt: skip
    return ["## Table of optimal strategies", "",
            _md(["scenario", "Strauss (paper)", "Strauss (ours)", "verdict", "Matérn (paper)",
                 "Matérn (ours)", "verdict"], rows), ""]  # fmt: skip


def _figures_section(rep: Path, out: Path, meta: dict) -> list[str]:
    want = (
        "mean_vs_d_by_gamma",
        "contour_gamma_d",
        "corr_gamma_vs_d",
        "mean_vs_r0_by_kappa",
        "contour_kappa_r0",
        "ecdf_composition",
        "ecdf_true_share",
        "ecdf_gamma_near",
    )
    parts = ["## Figures", "", "Interaction plots, contour plots and ECDFs as in the paper, "
             "drawn from the trial rows.", ""]  # fmt: skip
    for f in meta.get("figures", []):
        stem = Path(f).stem
        if any(stem.endswith(w) for w in want):
            rel = os.path.relpath(rep / f, out.parent).replace(os.sep, "/")
            parts += [f"![{stem}]({rel})", ""]
    return parts


def write_reproduction(
    results: str | os.PathLike,
    out: str | os.PathLike,
    *,
    reasons: dict[str, str] | None = None,
) -> Path:
    """Write the reproduction document from a results folder.

    Parameters
    ----------
    results : str or os.PathLike
        The results folder (``results/`` in the repository): ``<design>/cells.parquet`` and
        ``manifest.json`` per design, ``analysis/`` (an ``oopgis analyze`` report of the raw
        sweeps), optionally ``rd-variants/`` and ``run.json``.
    out : str or os.PathLike
        The Markdown file (``docs/reproduction.md``), written atomically. Figures are linked
        relative to it.
    reasons : dict, optional
        Claim substring → one-line reason, added to the note of a claim that differs.

    Returns
    -------
    pathlib.Path
        ``out``.

    Raises
    ------
    oopgis.errors.AnalysisError
        When the folder lacks the summaries or the analysis.
    """
    root = Path(results)
    if not root.is_dir():
        msg = f"{root} is not a results folder"
        raise AnalysisError(msg)
    out = Path(os.path.abspath(out))
    designs = _read_designs(root)
    meta, rep = _read_analysis(root)
    names = set(designs)
    findings_md, findings = _findings_section(rep, {**DEFAULT_REASONS, **(reasons or {})})
    shares = [(n, share_readings(c)) for n, (_, c) in designs.items()
              if "true_share" in c and c["true_share"].nunique() > 2]  # fmt: skip
    parts = [
        "# Reproducing the paper",
        "",
        "Generated by `oopgis analyze --markdown docs/reproduction.md results` from the "
        "committed results; do not edit by hand. Paper = *Adversarial Obstacle Placement with "
        "Spatial Point Processes for Optimal Path Disruption*; ours = oopgis with the "
        "specification of docs/specification.md (RD as specified, penalty factor ½, marks drawn "
        "per realization). Means are over reached runs unless a row says otherwise.",
        "",
        *_runs_section(root, designs, meta),
        *_headline_section(findings, shares),
        *_strategies_section(findings),
        "## Level: the paper's fitted models against our cell means",
        "",
        "Bias = mean over the design's cells of (our cell mean − the paper model's "
        "prediction at that cell).",
        "",
        _md(
            ["model", "equation", "cells", "ours", "paper", "bias", "RMSE", "cells ours above"],
            level_table(designs).to_numpy().tolist(),
        ),  # fmt: skip
        "",
        *_regression_section(meta, rep, names),
        *_forest_section(meta, names, designs),
        *_zinb_section(rep, names),
    ]
    for name, t in shares:
        parts += [f"## The true share, read every way (`{name}`)", "",
                  _md(["reading", "share 30 %", "share 70 %", "ratio"],
                      t.to_numpy().tolist()), ""]  # fmt: skip
    parts += [
        *_share_variants_section(root),
        *_variants_section(root),
        *findings_md,
        "## Auburn, AL (requires network access)",
        "",
        "The paper's street-network case study downloads OpenStreetMap data; it cannot run "
        'offline, so it is not reproduced here. Run it with `oopgis compare --place "Auburn, '
        'AL" ...` (see README) when online.',
        "",
        _md(
            ["route", "paper (m)"],
            [
                ["shortest (no obstacles)", f"{AUBURN['shortest']:g}"],
                ["clustered (Matérn)", f"{AUBURN['clustered']:g}"],
                ["regular (Strauss)", f"{AUBURN['regular']:g}"],
            ],
        ),  # fmt: skip
        "",
        *_figures_section(rep, out, meta),
    ]
    text = "\n".join(parts).rstrip() + "\n"
    with atomic_path(out) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return out


#: One-line reasons for claims that differ, by claim substring (written from the full data).
DEFAULT_REASONS: dict[str, str] = {
    "raise traversal cost by up to 40 %": "true-only fields at γ = 0 and d ≈ 1.8 r leave no gap "
    "wider than a disk, so every crossing costs a detour; false-only and mixed agree with +40 %",
    "cost is maximised at moderate d": "the optimum sits at the interval's edge, d = 8 (1.8 r): "
    "true disks block, so the worst spacing is the one that closes the last gaps",
    "peaks at d ≈ 1.5 r": "true-only: the peak moves to the spacing that closes the gaps between "
    "blocking disks (d ≈ 1.8 r), as for the optimum",
    "nearly invariant to γ": "true-only: blocking disks keep γ relevant at d = 2r (a hard core "
    "there still shuts corridors that a uniform field leaves open)",
    "little impact on C̄": "true-only at small d: overlapping true disks already block, and "
    "regularity spreads the clumps; the spread (2.5 %) is small but over our 2 % threshold",
    "Range(W^Unif) ≥ Range(W^Str)": "not confirmed on the full rows: for d ≤ 2r disks overlap "
    "under both processes and the spread of C comes from how many disks meet the straight "
    "route, which a hard core at d ≤ 2r does not make less variable",
    "nearly doubles": "under the specification no reading doubles C (tables below); with the "
    "penalty charged once per disk crossed (variant `crossing`) the cost above the "
    "obstacle-free route doubles (×2.08), as does a far less cautious navigator (factor 0.1)",
    "mean squared residual": "the floor of any model's MSR is the within-cell variance of C "
    "(table below): our forest sits on it, and the paper's pair (R², MSR) implies a total "
    "variance half of ours — the spread the once-per-crossing variant gives",
    "explains 74.5 %": "with N_dis the forest still sits on the within-cell floor; see the MSR row",
    "gamma coefficient -0.062": "our estimate is within the 95 % CI of the paper's value but not "
    "significant on the fit's 60,000-row subsample: few runs of a false-only study disambiguate "
    "at all, and γ moves that share little",
    "C^F ≤st C^M ≤st C^T": "the mixed and true-only ECDFs cross (both one-sided KS tests "
    "reject): true-only has the far heavier upper tail (sd 33.3 vs 13.6 over the study) but "
    "not uniformly larger costs; false ≤st mixed and false ≤st true hold",
    "W^ρ ≤st W^ρ'": "the three shares differ by at most 1.3 in mean (×1.01): 4,200 runs per "
    "share cannot separate the ECDFs",
    "clustering lowers traversal cost by up to 25 %": "true-only: tight clusters of blocking "
    "disks leave whole corridors free, so the drop exceeds 25 %; false-only and mixed agree",
}
