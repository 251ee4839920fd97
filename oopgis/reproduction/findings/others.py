"""Findings of the Matérn, true-share, composition and radius studies, and the unanswered."""

from __future__ import annotations

import numpy as np

from ...analysis.data import Study
from ...analysis.ordering import dominance_chain
from ._rows import (
    NEEDS_TRIALS,
    NOT_HERE,
    PAPER_RADIUS,
    _conjecture_prob,
    _enough,
    _finite,
    _means,
    _num_verdict,
    _row,
    _unavailable,
)

__all__ = ["radius_pairs"]


def _matern_rows(s: Study) -> list[dict]:
    """Return the rows of the clustering claims (abstract, §4.2, §6.4 (iii)) of a Matérn study."""
    rows = []
    m = _means(s, ["kappa", "r0"]).unstack("r0")
    red = ((1.0 - m[m.columns.min()] / m[m.columns.max()]) * 100).dropna()
    claim = "clustering lowers traversal cost by up to 25 % (vs uniform)"
    if len(red):
        rows.append(
            _row(
                "abstract",
                claim,
                "−25 %",
                f"tight (r0 = {m.columns.min():g}) vs dispersed (r0 = "
                f"{m.columns.max():g}) clusters, same κ: up to −{red.max():.1f} % at κ = "
                f"{red.idxmax():g}",
                _num_verdict(red.max(), 25.0, unit=" pp"),
                s.name,
                "baseline: the most dispersed clusters of the same study (no uniform study)",
            )
        )
    else:
        rows.append(_unavailable("abstract", claim, "−25 %", s.name,
                                 f"no κ has mean costs at both r0 = {m.columns.min():g} and "
                                 f"r0 = {m.columns.max():g}"))  # fmt: skip
    claim = f"{s.composition}, Matérn: larger r0, high κ (peak near κ ≈ 12, r0 ≈ 50)"
    st = m.stack().dropna()
    if len(st):
        k_opt, r_opt = st.idxmax()
        ok = k_opt == m.index.max() and r_opt >= np.median(m.columns)
        rows.append(
            _row(
                "Table optimal strategies; §4.2",
                claim,
                "κ ≈ 12, r0 ≈ 50",
                f"argmax C̄: κ = {k_opt:g}, r0 = {r_opt:g}",
                "agrees" if ok else f"differs (κ* = {k_opt:g}, r0* = {r_opt:g})",
                s.name,
            )
        )
    else:
        rows.append(_unavailable("Table optimal strategies; §4.2", claim, "κ ≈ 12, r0 ≈ 50",
                                 s.name, "no (κ, r0) cell has a mean cost"))  # fmt: skip
    lo, hi = m.columns.min(), m.columns.max()
    claim = "(iii) P(W^r0 ≤ W^r0') > 0.5 for r0 < r0'"
    if s.summary:
        rows.append(_row("§6.4 conjecture", claim, "> 0.5", NEEDS_TRIALS, NEEDS_TRIALS, s.name))
        return rows
    pl = _conjecture_prob(s.rows, "r0", "r0", lo, hi, claim, s.name)
    if isinstance(pl, dict):
        rows.append(pl)
        return rows
    rows.append(_row("§6.4 conjecture", claim,
                     "> 0.5", f"{pl.estimate:.3f} [{pl.low:.3f}, {pl.high:.3f}] "
                     f"(r0 = {lo:g} vs {hi:g}; ties {pl.p_tie:.3f})",
                     NOT_HERE if not _finite(pl.low) else "agrees" if pl.low > 0.5 else "differs",
                     s.name))  # fmt: skip
    return rows


def _matern_findings(mat: list[Study]) -> list[dict]:
    """Return the clustering rows of every Matérn study, or the claims no study answers."""
    if mat:
        return [row for s in mat for row in _matern_rows(s)]
    return [
        _row(
            "abstract",
            "clustering lowers traversal cost by up to 25 % (vs uniform)",
            "−25 %",
            NOT_HERE,
            NOT_HERE,
        ),
        _row(
            "Table optimal strategies",
            "Matérn (false/true/mixed): larger r0, high κ",
            "κ ≈ 12, r0 ≈ 50",
            NOT_HERE,
            NOT_HERE,
        ),
    ]


def _true_share_rows(s: Study) -> list[dict]:
    """Return the rows of the true-share claims (abstract, §6.2 Corollary) of one study.

    There are none unless the study has the true shares 0.3 and 0.7.
    """
    rows: list[dict] = []
    m = _means(s, ["true_share"])
    if 0.3 in m.index and 0.7 in m.index:
        f = m[0.7] / m[0.3]
        extra = (m[0.7] - 99.0) / (m[0.3] - 99.0)
        rows.append(_row("abstract", "raising the true share from 30 % to 70 % nearly "
                         "doubles the traversal cost", "×≈2",
                         f"C̄ ×{f:.2f} ({m[0.3]:.2f} → {m[0.7]:.2f}); the cost above the "
                         f"straight route (99) ×{extra:.2f}",
                         (NOT_HERE if not _finite(f) else
                          ("agrees" if 1.7 <= f <= 2.2 else "differs") + f" (×{f:.2f} vs ×2)"),
                         s.name))  # fmt: skip
        if s.summary:
            rows.append(_row("§6.2 Corollary", "W^ρ ≤st W^ρ' for ρ < ρ' (true share)",
                             "ordered", NEEDS_TRIALS, NEEDS_TRIALS, s.name))  # fmt: skip
            return rows
        samples = {f"share {v:g}": s.rows.loc[s.rows["true_share"] == v, "cost"].to_numpy()
                   for v in sorted(s.rows["true_share"].unique())}  # fmt: skip
        if not _enough(samples):
            rows.append(
                _unavailable(
                    "§6.2 Corollary",
                    "W^ρ ≤st W^ρ' for ρ < ρ' (true share)",
                    "ordered",
                    s.name,
                    "needs two reached trials per share",
                )
            )
            return rows
        ch = dominance_chain(samples)
        rows.append(
            _row(
                "§6.2 Corollary",
                "W^ρ ≤st W^ρ' for ρ < ρ' (true share)",
                "ordered",
                "; ".join(
                    f"{a}→{b}: {v}"
                    for a, b, v in zip(ch["a"], ch["b"], ch["verdict"], strict=False)
                ),
                "agrees" if ch["holds"].all() else "differs",
                s.name,
            )
        )
    return rows


def _true_share_findings(ratio: list[Study]) -> list[dict]:
    """Return the true-share rows of every study varying it, or the claim no study answers."""
    rows = [row for s in ratio for row in _true_share_rows(s)]
    if not rows:
        rows.append(
            _row(
                "abstract",
                "true share 30 % → 70 % nearly doubles the cost",
                "×≈2",
                NOT_HERE,
                NOT_HERE,
            )
        )
    return rows


def _composition_findings(studies: list[Study]) -> list[dict]:
    """Return the row of the ordering F ≤st M ≤st T of the first pattern with two compositions."""
    for pat in ("strauss", "matern", "uniform"):
        comps = {c: next((s for s in studies if s.pattern == pat and s.composition == c
                          and s.varying), None) for c in ("false", "mixed", "true")}  # fmt: skip
        have = {c: s for c, s in comps.items() if s is not None}
        if len(have) >= 2 and any(s.summary for s in have.values()):
            return [_row("§6.2 Prop.; §6.5", f"C^F ≤st C^M ≤st C^T ({pat})", "ordered",
                         NEEDS_TRIALS, NEEDS_TRIALS)]  # fmt: skip
        if len(have) >= 2:
            samples = {c: s.rows["cost"].to_numpy() for c, s in have.items()}
            if not _enough(samples):
                return [_unavailable("§6.2 Prop.; §6.5", f"C^F ≤st C^M ≤st C^T ({pat})",
                                     "ordered", ", ".join(s.name for s in have.values()),
                                     "needs two reached trials per composition")]  # fmt: skip
            ch = dominance_chain(samples)
            return [
                _row(
                    "§6.2 Prop.; §6.5",
                    f"C^F ≤st C^M ≤st C^T ({pat})",
                    "ordered",
                    "; ".join(
                        f"{a} vs {b}: {v}"
                        for a, b, v in zip(ch["a"], ch["b"], ch["verdict"], strict=False)
                    ),
                    "agrees" if ch["holds"].all() else "differs",
                    ", ".join(s.name for s in have.values()),
                )
            ]
    return [
        _row(
            "§6.2 Prop.; §6.5",
            "C^F ≤st C^M ≤st C^T",
            "ordered",
            NOT_HERE,
            NOT_HERE,
            note="needs false-only, mixed and true-only studies",
        )
    ]


def _unanswered_findings(
    mat: list[Study], mixed_strauss: Study | None, ratio: list[Study]
) -> list[dict]:
    """Return the remaining claims no study answers (they need a Matérn or a mixed study)."""
    rows = []
    if not mat:
        rows.append(
            _row(
                "§6.3",
                "Range(W^Mat) ≥ Range(W^Unif) ≥ Range(W^Str) for d ≤ 2r",
                "ordered",
                NOT_HERE,
                NOT_HERE,
                note="needs a Matérn study",
            )
        )
    if mixed_strauss is None and not ratio:
        rows.append(
            _row(
                "Table optimal strategies; §4.6",
                "mixed: prefer n_T > n_F",
                "n_T > n_F",
                NOT_HERE,
                NOT_HERE,
            )
        )
    return rows


def _mean_ci(x: np.ndarray) -> tuple[float, float, float]:
    """Mean and its t-based 95 % interval."""
    from scipy import stats

    m = float(np.mean(x))
    if len(x) < 2:
        return m, np.nan, np.nan
    h = float(stats.t.ppf(0.975, len(x) - 1) * np.std(x, ddof=1) / np.sqrt(len(x)))
    return m, m - h, m + h


def _summary_stats(s: Study) -> tuple[float, float, int]:
    """Mean, sd and count of C over a one-cell study's reached trials (rows or summary)."""
    if s.summary:
        r = s.rows.iloc[0]
        return float(r["cost"]), float(r["cost_sd"]), int(r["reached"])
    x = s.rows["cost"].to_numpy(np.float64)
    return float(x.mean()), float(x.std(ddof=1)) if len(x) > 1 else np.nan, len(x)


def _radius_record(fixed: Study, het: Study) -> dict:
    """Compare the fixed-radius and heterogeneous-radius studies (paired by rep when possible)."""
    from scipy import stats

    (mf, sf, nf), (mh, sh, nh) = _summary_stats(fixed), _summary_stats(het)
    rec: dict = {"fixed": fixed.name, "heterogeneous": het.name, "fixed_mean": mf,
                 "fixed_n": nf, "heterogeneous_mean": mh, "heterogeneous_n": nh}  # fmt: skip
    same_seed = fixed.design.get("seed") == het.design.get("seed")
    if not fixed.summary and not het.summary and same_seed:
        a = fixed.rows[["rep", "cost"]].merge(het.rows[["rep", "cost"]], on="rep")
        diff = (a["cost_y"] - a["cost_x"]).to_numpy(np.float64)
        m, lo, hi = _mean_ci(diff) if len(diff) else (np.nan, np.nan, np.nan)
        p = (np.nan if len(diff) < 2 else float(stats.wilcoxon(diff).pvalue)
             if np.any(diff != 0) else 1.0)  # fmt: skip
        rec.update(method="paired by rep (same seed)", pairs=len(diff), difference=m,
                   difference_lo=lo, difference_hi=hi, p=p,
                   test="Wilcoxon signed-rank")  # fmt: skip
    elif min(nf, nh) < 2 or not _finite(sf, sh):  # no spread of one side: no interval
        rec.update(
            method="two independent samples (Welch)",
            pairs=0,
            difference=mh - mf,
            difference_lo=np.nan,
            difference_hi=np.nan,
            p=np.nan,
            test="Welch t",
        )
    else:
        se = float(np.sqrt(sf**2 / nf + sh**2 / nh))
        dfree = se**4 / ((sf**2 / nf) ** 2 / (nf - 1) + (sh**2 / nh) ** 2 / (nh - 1))
        h = float(stats.t.ppf(0.975, dfree) * se)
        m = mh - mf
        p = float(2 * stats.t.sf(abs(m) / se, dfree)) if se > 0 else 1.0
        rec.update(method="two independent samples (Welch)", pairs=0, difference=m,
                   difference_lo=m - h, difference_hi=m + h, p=p, test="Welch t")  # fmt: skip
    return rec


def radius_pairs(studies: list[Study]) -> list[tuple[Study, Study, dict]]:
    """Pair each one-cell fixed-radius study with its heterogeneous-radius twin (paper §4.3).

    Two one-cell studies pair when they share pattern, composition and grid and one has a
    scalar ``radius`` while the other draws ``radii``. With trial rows and the same root seed
    (so the same point patterns and marks) the comparison is paired by replicate; otherwise it
    is a Welch two-sample comparison of the cell means.

    Parameters
    ----------
    studies : list of Study

    Returns
    -------
    list of (Study, Study, dict)
        The fixed and heterogeneous studies and the comparison's record: means, counts, the
        mean difference (heterogeneous − fixed) with its 95 % interval, the test and p-value.
    """
    single = [s for s in studies if not s.varying]
    out = []
    for f in single:
        if (f.design.get("obstacles") or {}).get("radius") is None:
            continue
        for h in single:
            ob = h.design.get("obstacles") or {}
            if ob.get("radii") is None or h is f:
                continue
            if (h.pattern, h.composition, h.grid) == (f.pattern, f.composition, f.grid):
                out.append((f, h, _radius_record(f, h)))
    return out


def _radius_findings(studies: list[Study]) -> list[dict]:
    """Return the §4.3 rows: fixed vs heterogeneous radii."""
    pairs = radius_pairs(studies)
    if not pairs:
        return [_row("§4.3", "heterogeneous radii raise the cost over fixed r = 4.5 "
                     "(114.63 vs 109.77)", "114.63 vs 109.77", NOT_HERE, NOT_HERE,
                     note="needs the strauss-radius-fixed and -heterogeneous designs")]  # fmt: skip
    rows = []
    pf, ph = PAPER_RADIUS["fixed"], PAPER_RADIUS["heterogeneous"]
    for f, h, r in pairs:
        label = f"{f.name}, {h.name}"
        rows.append(_row("§4.3 (Fig. radius comparison)", "fixed r = 4.5: total cost 109.77",
                         f"{pf:g}", f"C̄ = {r['fixed_mean']:.2f} over {r['fixed_n']} reached runs",
                         _num_verdict(r["fixed_mean"], pf), label,
                         "the paper's figure is one realization"))  # fmt: skip
        rows.append(_row("§4.3 (Fig. radius comparison)", "radii {3, 4.5, 6, 7.5}: total "
                         "cost 114.63", f"{ph:g}", f"C̄ = {r['heterogeneous_mean']:.2f} over "
                         f"{r['heterogeneous_n']} reached runs",
                         _num_verdict(r["heterogeneous_mean"], ph), label,
                         "the paper's figure is one realization"))  # fmt: skip
        claim = "heterogeneous radii raise the traversal cost over fixed radii"
        paper = f"+{ph - pf:.2f} (+{100 * (ph - pf) / pf:.1f} %)"
        if not _finite(r["difference"], r["difference_lo"], r["fixed_mean"]):
            rows.append(_unavailable("§4.3", claim, paper, label,
                                     f"the difference has no interval ({r['method']}: "
                                     "needs two reached runs on each side)"))  # fmt: skip
            continue
        up = r["difference_lo"] > 0
        rows.append(_row(
            "§4.3", claim, paper,
            f"{r['difference']:+.2f} [{r['difference_lo']:+.2f}, {r['difference_hi']:+.2f}] "
            f"({r['method']}; {r['test']} p = {r['p']:.2g})",
            ("agrees" if up else "differs")
            + f" ({100 * r['difference'] / r['fixed_mean']:+.1f} %)",
            label))  # fmt: skip
    return rows
