"""Findings of the Strauss studies: regularity, the optimum, peaks, spread and regressions."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...analysis.data import Study
from ._rows import (
    NEEDS_TRIALS,
    NOT_HERE,
    PAPER_A1,
    _conjecture_prob,
    _count_col,
    _finite,
    _means,
    _num_verdict,
    _row,
    _unavailable,
)

__all__ = []


def _strauss_rows(s: Study, label: str, radius: float) -> list[dict]:
    rows = []
    n_col = _count_col(s)
    m = _means(s, ["d", "gamma"]).unstack("gamma")
    g0, g1 = m.columns.min(), m.columns.max()
    rows.append(_regular_row(s, m, n_col, g0, g1, label))
    rows.append(_optimum_row(s, m, n_col, label))
    rows.append(_peak_row(m, g0, radius, label))
    rows.append(_corr_row(m, radius, label))
    # invariance to γ near d = 2r and at small d (cells without a mean give no spread)
    spread = ((m.max(axis=1) - m.min(axis=1)) / m.mean(axis=1) * 100).dropna()
    rows.append(_invariance_row(spread, radius, label))
    claim = "for small d, increased regularity has little impact on C̄"
    small = spread[spread.index <= 1.5]
    if len(small):
        rows.append(_row("§4.1", claim, "little impact",
                         f"range of C̄ over γ at d ≤ 1.5: at most {small.max():.1f} % of C̄",
                         "agrees" if small.max() < 2.0 else f"differs ({small.max():.1f} %)",
                         label))  # fmt: skip
    else:
        rows.append(_unavailable("§4.1", claim, "little impact", label,
                                 "needs cells with d ≤ 1.5"))  # fmt: skip
    far = m[m.index >= 10].mean(axis=0).dropna()
    if len(far):
        g_min = far.idxmin()
        at_g1 = f" vs {far[g1]:.2f} at γ = {g1:g}" if g1 in far.index else ""
        rows.append(
            _row(
                "§A1.1 (Fig. 5a)",
                "traversal is cheapest for d ≳ 10 at γ ≈ 0.15",
                "γ ≈ 0.15",
                f"argmin over γ of C̄ averaged over d ≥ 10: γ = {g_min:g} (C̄ = "
                f"{far.min():.2f}{at_g1})",
                "agrees" if abs(g_min - 0.15) <= 0.1 else f"differs (γ* = {g_min:g})",
                label,
            )
        )
    rows.append(_count_row(s, n_col, label))
    if s.summary:
        return rows + _summary_spread_rows(s, n_col, radius, g0, g1, label)
    return rows + _spread_rows(s, n_col, radius, g0, g1, label)


def _regular_row(s: Study, m: pd.DataFrame, n_col: str, g0, g1, label: str) -> dict:
    """Abstract: regular vs uniform placements ("up to 40 %"), cell by cell."""
    claim = "strongly regular placements raise traversal cost by up to 40 % (vs uniform)"
    cell = _means(s, [n_col, "d", "gamma"]).unstack("gamma")
    rel_cell = ((cell[g0] / cell[g1] - 1.0) * 100).dropna()
    rel_avg = ((m[g0] / m[g1] - 1.0) * 100).dropna()
    if not len(rel_cell):
        return _unavailable("abstract", claim, "+40 %", label,
                            f"no cell has both γ = {g0:g} and γ = {g1:g}")  # fmt: skip
    (n_star, d_star) = rel_cell.idxmax()
    ours = (f"max +{rel_cell.max():.1f} % at {n_col} = {n_star:g}, d = {d_star:g} "
            f"(γ = {g0:g} vs γ = {g1:g}, same n and d); averaged over counts max "
            f"+{rel_avg.max():.1f} % at d = {rel_avg.idxmax():g}")  # fmt: skip
    return _row("abstract", claim, "+40 %", ours, _num_verdict(rel_cell.max(), 40.0, unit=" pp"),
                label)  # fmt: skip


def _optimum_row(s: Study, m: pd.DataFrame, n_col: str, label: str) -> dict:
    """Table optimal strategies, §4.1, §A1.8: where C̄ peaks over (d, γ)."""
    gam_lim = "0.4" if s.composition == "true" else "0.1"
    claim = (f"{s.composition} only, Strauss: cost is maximised at "
             f"moderate d ∈ (6, 8) and low γ < {gam_lim}")  # fmt: skip
    paper = f"d ∈ (6, 8), γ < {gam_lim}"
    st = m.stack().dropna()
    if not len(st):
        return _unavailable("Table optimal strategies; §4.6", claim, paper, label,
                            "no (d, γ) cell has a mean cost")  # fmt: skip
    (d_opt, g_opt) = st.idxmax()
    ok = 6 < d_opt < 8 and g_opt < (0.1 if s.composition != "true" else 0.4)
    top_n = s.rows[n_col].max()
    mt = s.rows[s.rows[n_col] == top_n].groupby(["d", "gamma"])["cost"].mean()
    d_top, g_top = mt.idxmax()
    return _row(
        "Table optimal strategies; §4.6",
        claim,
        paper,
        f"argmax of C̄ (averaged over counts): d = {d_opt:g}, γ = {g_opt:g} (C̄ = "
        f"{st.max():.2f}); at {n_col} = {top_n:g}: d = {d_top:g}, γ = {g_top:g}",
        "agrees" if ok else f"differs (d* = {d_opt:g}, γ* = {g_opt:g})",
        label,
    )


def _peak_row(m: pd.DataFrame, g0, radius: float, label: str) -> dict:
    """§4.1, §6.4, §7: the peak of C̄ at d ≈ 1.5 r."""
    target = 1.5 * radius
    claim = "C̄ vs d is concave-down and peaks at d ≈ 1.5 r"
    paper = f"d ≈ {target:g} (1.5 r, r = {radius:g})"
    at_g0, avg = m[g0].dropna(), m.mean(axis=1).dropna()
    if len(at_g0) < 2:
        return _unavailable("§4.1, §6.4, §7", claim, paper, label,
                            f"needs mean costs at two d or more for γ = {g0:g}")  # fmt: skip
    d_peak, d_peak_all = at_g0.idxmax(), avg.idxmax()
    ok = abs(d_peak - target) <= 0.25 * radius
    return _row(
        "§4.1, §6.4, §7", claim, paper,
        f"peak at d = {d_peak:g} = {d_peak / radius:.2f} r for γ = {g0:g}; at d = "
        f"{d_peak_all:g} averaged over γ",
        ("agrees" if ok else "differs")
        + f" ({d_peak - target:+.2g} = {(d_peak - target) / radius:+.2f} r)",
        label)  # fmt: skip


def _corr_row(m: pd.DataFrame, radius: float, label: str) -> dict:
    """§4.1, §A1.1: the sign of Corr(C̄, γ) against d changes near d = 2r."""
    claim = ("Corr(C̄, γ) < 0 for small to moderate d and > 0 for "
             "d ≳ 2r (regularity helps below 2r, hurts above)")  # fmt: skip
    paper = f"sign change near d = 2r = {2 * radius:g}"
    lv = np.asarray(m.columns, float)
    corr = {}
    for d, r in zip(m.index, m.to_numpy(), strict=True):
        ok = np.isfinite(r)
        if ok.sum() > 1 and np.ptp(r[ok]) > 0:  # a correlation needs two distinct means
            corr[d] = float(np.corrcoef(lv[ok], r[ok])[0, 1])
    c = pd.Series(corr, dtype=float)
    if not len(c):
        return _unavailable("§4.1, §A1.1 (Fig. 3b)", claim, paper, label,
                            "no d has distinct mean costs at two γ")  # fmt: skip
    neg = c[c < 0].index
    pos_after = c[(c > 0) & (c.index > (neg.max() if len(neg) else 0))].index
    d_change = float(pos_after.min()) if len(pos_after) else np.nan
    if not np.isfinite(d_change) and c.index.max() < 1.75 * radius:
        return _unavailable("§4.1, §A1.1 (Fig. 3b)", claim, paper, label,
                            f"the grid's d stop at {c.index.max():g}, below 2r")  # fmt: skip
    below = (f"Corr < 0 for d ∈ [{c.index.min():g}, {neg.max():g}]" if len(neg)
             else "Corr < 0 at no d")  # fmt: skip
    above = f"> 0 from d = {d_change:g}" if np.isfinite(d_change) else "> 0 after it at no d"
    ok = np.isfinite(d_change) and abs(d_change - 2 * radius) <= 0.25 * radius
    how = (f"change at {d_change / radius:.2f} r" if np.isfinite(d_change)
           else f"no change up to d = {c.index.max():g}")  # fmt: skip
    return _row(
        "§4.1, §A1.1 (Fig. 3b)", claim, paper,
        f"{below} (min {c.min():.2f} at d = {c.idxmin():g}); {above} (max {c.max():.2f})",
        ("agrees" if ok else "differs") + f" ({how})",
        label)  # fmt: skip


def _invariance_row(spread: pd.Series, radius: float, label: str) -> dict:
    """§A1.1: around d = 2r, C̄ is nearly invariant to γ (against d near 1.5 r)."""
    claim = "around d = 2r, C̄ is nearly invariant to γ"
    if not len(spread):
        return _unavailable("§A1.1 (Fig. 5a)", claim, "nearly invariant", label,
                            "no d has mean costs over γ")  # fmt: skip
    d2r = spread.index[np.argmin(np.abs(spread.index - 2 * radius))]
    d_mid = spread.index[np.argmin(np.abs(spread.index - 1.5 * radius))]
    if d2r == d_mid:
        return _unavailable(
            "§A1.1 (Fig. 5a)",
            claim,
            "nearly invariant",
            label,
            f"needs a d near 2r apart from the one near 1.5r (both d = {d2r:g})",
        )
    return _row(
        "§A1.1 (Fig. 5a)", claim,
        "nearly invariant", f"range of C̄ over γ: {spread[d2r]:.1f} % of C̄ at d = {d2r:g} vs "
        f"{spread[d_mid]:.1f} % at d = {d_mid:g}; smallest ({spread.min():.1f} %) at d = "
        f"{spread.idxmin():g}",
        "agrees" if spread[d2r] < 0.5 * spread[d_mid] else
        f"differs (d = 2r still spans {spread[d2r]:.1f} %)", label)  # fmt: skip


def _count_row(s: Study, n_col: str, label: str) -> dict:
    """§4.1, §A1.1: more obstacles raise C̄ (needs two counts or more)."""
    claim = f"increasing the count ({n_col}) raises C̄"
    by_n = _means(s, [n_col]).dropna()
    if len(by_n) < 2:
        return _unavailable("§4.1 (OPA recommendations); §A1.1", claim, "increasing", label,
                            f"needs two values of {n_col} or more")  # fmt: skip
    inc = bool(np.all(np.diff(by_n.to_numpy()) > 0))
    return _row(
        "§4.1 (OPA recommendations); §A1.1",
        claim,
        "increasing",
        f"C̄ from {by_n.iloc[0]:.2f} ({n_col} = {by_n.index[0]:g}) to "
        f"{by_n.iloc[-1]:.2f} ({n_col} = {by_n.index[-1]:g})",
        "agrees" if inc else "differs (not monotone)",
        label,
    )


def _spread_rows(s: Study, n_col: str, radius: float, g0, g1, label: str) -> list[dict]:
    """Return the §6.4 and §6.3 rows from the trial rows."""
    rows = []
    # §6.4 conjectures (ii)-(a)/(b): P(W^γ' ≤ W^γ) for γ < γ'
    near = s.rows[s.rows["d"] <= 2 * radius]
    farr = s.rows[s.rows["d"] > 2 * radius]
    for sub, cond, a, b, conj in (
        (near, "d ≤ 2r", g1, g0, "(ii)-(a) P(W^γ' ≤ W^γ) > 0.5"),
        (farr, "d > 2r", g0, g1, "(ii)-(b) P(W^γ ≤ W^γ') > 0.5"),
    ):
        if not len(sub):
            continue
        claim = f"{conj} for γ = {g0:g} < γ' = {g1:g}, {cond}"
        pl = _conjecture_prob(sub, "gamma", "γ", a, b, claim, label)
        if isinstance(pl, dict):
            rows.append(pl)
            continue
        adj = pl.estimate - pl.p_tie / 2
        if not _finite(pl.low, adj):
            rows.append(_unavailable("§6.4 conjecture", claim, "> 0.5", label,
                                     "the probability has no interval"))  # fmt: skip
            continue
        rows.append(_row(
            "§6.4 conjecture", claim, "> 0.5",
            f"P(W_γ={a:g} ≤ W_γ={b:g}) = {pl.estimate:.3f} [{pl.low:.3f}, {pl.high:.3f}]; ties "
            f"{pl.p_tie:.3f}, tie-split {adj:.3f}",
            ("agrees" if pl.low > 0.5 else "differs") + f" (tie-split {adj - 0.5:+.3f} vs ½)",
            label))  # fmt: skip
    # §6.3 variability: Range/Var(uniform) ≥ Range/Var(regular) for d ≤ 2r
    claim = "Range(W^Unif) ≥ Range(W^Str) for d ≤ 2r, similarly for variances"
    nn = near.groupby([n_col, "d", "gamma"])["cost"].agg(["var", "max", "min"])
    pairs = pd.concat([nn.xs(g0, level="gamma"), nn.xs(g1, level="gamma")], axis=1,
                      keys=["g0", "g1"], join="inner").dropna() if len(nn) else nn  # fmt: skip
    if not len(pairs):
        rows.append(_unavailable("§6.3", claim, "uniform ≥ regular", label,
                                 f"needs cells with d ≤ 2r and two reached trials at γ = {g0:g} "
                                 f"and γ = {g1:g}"))  # fmt: skip
        return rows
    v0, v1 = pairs["g0"], pairs["g1"]
    frac_var = float(np.mean(v1["var"] >= v0["var"]))
    frac_rng = float(np.mean((v1["max"] - v1["min"]) >= (v0["max"] - v0["min"])))
    rows.append(
        _row(
            "§6.3",
            claim,
            "uniform ≥ regular",
            f"per (count, d ≤ 2r) cell, γ = {g1:g} vs {g0:g}: range ≥ in {100 * frac_rng:.0f} %, "
            f"variance ≥ in {100 * frac_var:.0f} % of cells",
            "agrees" if frac_var > 0.5 and frac_rng > 0.5 else "differs",
            label,
        )
    )
    return rows


def _summary_spread_rows(s: Study, n_col: str, radius: float, g0, g1, label: str) -> list[dict]:
    """Return the §6.4 and §6.3 rows from per-cell summaries (variances from the cell sd)."""
    rows = [_row("§6.4 conjecture", f"(ii)-(a)/(b) P(W^γ' ≤ W^γ) for γ = {g0:g} < γ' = {g1:g}",
                 "> 0.5", NEEDS_TRIALS, NEEDS_TRIALS, label)]  # fmt: skip
    claim = "Range(W^Unif) ≥ Range(W^Str) for d ≤ 2r, similarly for variances"
    near = s.rows[s.rows["d"] <= 2 * radius].set_index([n_col, "d", "gamma"])["cost_sd"]
    # a cell with one reached trial has no sd: it is left out, not counted against the claim
    pairs = (
        pd.concat(
            [near.xs(g0, level="gamma") ** 2, near.xs(g1, level="gamma") ** 2],
            axis=1,
            keys=["g0", "g1"],
            join="inner",
        ).dropna()
        if len(near)
        else near
    )
    if not len(pairs):
        rows.append(_unavailable("§6.3", claim, "uniform ≥ regular", label,
                                 f"needs cells with d ≤ 2r and an sd at γ = {g0:g} and "
                                 f"γ = {g1:g}"))  # fmt: skip
        return rows
    frac_var = float(np.mean(pairs["g1"] >= pairs["g0"]))
    rows.append(_row("§6.3", claim,
                     "uniform ≥ regular", f"per (count, d ≤ 2r) cell, γ = {g1:g} vs {g0:g}: "
                     f"variance ≥ in {100 * frac_var:.0f} % of cells (ranges need the trials)",
                     "agrees" if frac_var > 0.5 else "differs", label))  # fmt: skip
    return rows


def _regression_rows(s: Study, analyses: dict, label: str) -> list[dict]:
    rows = []
    reg = analyses.get("regression")
    if reg is not None and s.pattern == "strauss" and s.composition == "false":
        rows.append(_row("§4.5.1, §A1.1", "robust regression cuts the residual SE vs OLS",
                         "4.48 (OLS) → 3.78 (robust)",
                         f"{reg.ols_rse:.2f} (OLS) → {reg.robust_rse:.2f} (robust)",
                         (NOT_HERE if not _finite(reg.robust_rse, reg.ols_rse) else
                          "agrees that robust < OLS" if reg.robust_rse < reg.ols_rse else
                          "differs: robust ≥ OLS")
                         + f"; values: OLS {_num_verdict(reg.ols_rse, 4.48)}, robust "
                         f"{_num_verdict(reg.robust_rse, 3.78)}", label))  # fmt: skip
        co = dict(zip(reg.coefficients["term"], reg.coefficients["estimate"], strict=False))
        # a term our model dropped (or could not estimate) has no sign to compare
        have = {k: co[k] for k in PAPER_A1 if k in co and _finite(co[k])}
        same = [k for k, v in PAPER_A1.items() if k in have and np.sign(have[k]) == np.sign(v)]
        parts = [f"{k} {have[k]:.4g} ({v:g})" if k in have else f"{k} not in ours ({v:g})"
                 for k, v in PAPER_A1.items()]  # fmt: skip
        rows.append(
            _row(
                "§4.5.1 eq. (4.2)/(A1)",
                "second-order model of C (γ·n_F dropped)",
                "; ".join(f"{k} {v:g}" for k, v in PAPER_A1.items()),
                "ours (paper): " + "; ".join(parts) + f"; dropped: {reg.dropped or 'none'}",
                f"{len(same)}/{len(PAPER_A1)} signs agree"
                + (
                    f" ({len(PAPER_A1) - len(have)} not in ours)"
                    if len(have) < len(PAPER_A1)
                    else ""
                )
                + "; γ·n_F "
                + ("dropped" if "n_false:gamma" in reg.dropped else "kept (|t| ≥ 1.96)"),
                label,
            )
        )
    rf = analyses.get("forest")
    if rf is not None and s.pattern == "strauss" and s.composition == "false":
        rows.append(
            _row(
                "§4.5.2, §A1.1",
                "RF (C ~ n_F, d, γ) explains 66.86 % of the variance",
                "66.86 %",
                f"{100 * rf.oob_r2:.2f} % (OOB)",
                _num_verdict(100 * rf.oob_r2, 66.86, unit=" pp"),
                label,
            )
        )
        rows.append(
            _row(
                "§4.5.2, §A1.1",
                "RF mean squared residual 19.04",
                "19.04",
                f"{rf.mse:.2f} (OOB)",
                _num_verdict(rf.mse, 19.04),
                label,
            )
        )
        rank = [p for p in rf.ranking]
        rows.append(
            _row(
                "§4.5.2 Table RF",
                "RF importance order n_F, d, γ",
                "n_F, d, γ",
                ", ".join(rank),
                "agrees" if rank == ["n_false", "d", "gamma"] else "differs",
                label,
            )
        )
    rf2 = analyses.get("forest_ndis")
    if rf2 is not None and s.pattern == "strauss" and s.composition == "false":
        rows.append(
            _row(
                "§A1.1",
                "RF with N_dis explains 74.5 % (MSR 14.65); order N_dis, n_F, d, γ",
                "74.5 %, 14.65; N_dis, n_F, d, γ",
                f"{100 * rf2.oob_r2:.1f} %, {rf2.mse:.2f}; " + ", ".join(rf2.ranking),
                _num_verdict(100 * rf2.oob_r2, 74.5, unit=" pp")
                + "; order "
                + (
                    "agrees"
                    if rf2.ranking == ["n_disambiguations", "n_false", "d", "gamma"]
                    else "differs"
                ),
                label,
            )
        )
    zb = analyses.get("zinb")
    if zb is not None and s.pattern == "strauss" and s.composition == "false":
        for part, term, val in (("count", "gamma", -0.062), ("count", "d", -0.054),
                                ("zero", "n_false", -0.0925)):  # fmt: skip
            row = zb.coefficients[(zb.coefficients["part"] == part)
                                  & (zb.coefficients["term"] == term)]  # fmt: skip
            if not len(row):
                continue
            est, pv = float(row["estimate"].iloc[0]), float(row["p"].iloc[0])
            verdict = _num_verdict(est, val)
            if verdict != NOT_HERE:
                verdict += ("; no p-value" if not _finite(pv) else
                            "" if pv < 0.05 else "; not significant")  # fmt: skip
            rows.append(_row("§4.5.3, §A1.1", f"ZINB {part} part: {term} coefficient {val:g}, "
                             "significant", f"{val:g}", f"{est:.4f} (p = {pv:.2g})",
                             verdict, label))  # fmt: skip
        rows.append(
            _row(
                "§4.5.3",
                "ZINB beats the intercept-only model (χ² test)",
                "significant",
                f"LR = {zb.lr_stat:.1f} on {zb.lr_df} df, p = {zb.lr_p:.2g}",
                NOT_HERE if not _finite(zb.lr_p) else "agrees" if zb.lr_p < 0.05 else "differs",
                label,
            )
        )
    return rows


def _strauss_findings(strauss: dict[str, Study | None], analyses: dict[str, dict]) -> list[dict]:
    """Return the Strauss rows of each composition found, then the claims no study answers."""
    rows: list[dict] = []
    for s in strauss.values():
        if s is not None:
            rows += _strauss_rows(s, s.name, s.radius or 4.5)
            rows += _regression_rows(s, analyses.get(s.name, {}), s.name)
    if strauss["false"] is None:
        rows.append(
            _row(
                "abstract",
                "strongly regular placements raise cost up to 40 %",
                "+40 %",
                NOT_HERE,
                NOT_HERE,
            )
        )
    if strauss["true"] is None:
        rows.append(
            _row(
                "Table optimal strategies",
                "true only, Strauss: d ∈ (6, 8), γ < 0.4",
                "d ∈ (6, 8), γ < 0.4",
                NOT_HERE,
                NOT_HERE,
            )
        )
    return rows
