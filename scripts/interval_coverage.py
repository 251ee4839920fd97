"""Coverage of the what-if intervals of ``oopgis.experiment.intervals`` (why each one).

Simulates per-run values of known mean whose shapes the what-if quantities take — rare and
common disambiguation counts (Bernoulli, Poisson, negative binomial, zero-inflated Poisson),
disambiguation costs (a count times the costs of a radius set) and costs (a straight route plus
rare or common detours) — and counts how often each interval covers the mean: the Student-t
interval (what ``compare`` used), the bootstrap percentile interval
(:func:`~oopgis.experiment.intervals.bootstrap_mean_interval`), and for counts the exact
Poisson interval without and with the over-dispersion scaling
(:func:`~oopgis.experiment.intervals.count_mean_interval`). Prints one JSON object.

Run: ``.venv/bin/python scripts/interval_coverage.py --sims 1000`` (about a minute).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable

import numpy as np

from oopgis.experiment.intervals import (
    bootstrap_mean_interval,
    count_mean_interval,
    student_mean_interval,
)

_COSTS = np.array([3.0, 5.0, 7.0, 9.0])


def _radii(p: float) -> Callable[[np.random.Generator, int], np.ndarray]:
    """Disambiguation cost: 0, 1 or 2 disambiguations, each at a cost of the radius set."""

    def draw(rng: np.random.Generator, n: int) -> np.ndarray:
        k = (rng.random(n) < p).astype(int) + (rng.random(n) < 0.2 * p)
        return np.array([rng.choice(_COSTS, kk).sum() if kk else 0.0 for kk in k])

    return draw


#: name -> (kind, draw(rng, n), true mean)
CASES: dict[str, tuple[str, Callable[[np.random.Generator, int], np.ndarray], float]] = {
    "N_dis bernoulli 0.01": ("count", lambda g, n: (g.random(n) < 0.01) * 1.0, 0.01),
    "N_dis bernoulli 0.03": ("count", lambda g, n: (g.random(n) < 0.03) * 1.0, 0.03),
    "N_dis poisson 0.3": ("count", lambda g, n: g.poisson(0.3, n) * 1.0, 0.3),
    "N_dis neg. binomial mean 0.3, k 0.3": (
        "count", lambda g, n: g.negative_binomial(0.3, 0.5, n) * 1.0, 0.3),
    "N_dis zero-inflated poisson(2), 50 %": (
        "count", lambda g, n: (g.random(n) < 0.5) * g.poisson(2.0, n) * 1.0, 1.0),
    "N_dis neg. binomial mean 2, k 1": (
        "count", lambda g, n: g.negative_binomial(1, 1 / 3, n) * 1.0, 2.0),
    "disamb. cost 5 x bernoulli 0.03": ("value", lambda g, n: 5.0 * (g.random(n) < 0.03), 0.15),
    "disamb. cost radius set, 0.3": ("value", _radii(0.3), 1.2 * 0.3 * 6.0),
    "cost 99 + rare detours": (
        "value", lambda g, n: 99 + (g.random(n) < 0.03) * g.exponential(40.0, n), 99 + 1.2),
    "cost 99 + gamma(2, 4)": ("value", lambda g, n: 99 + g.gamma(2.0, 4.0, n), 107.0),
}  # fmt: skip


def _plain_poisson(x: np.ndarray) -> tuple[float, float]:
    """Garwood's interval without the dispersion scaling (the reference)."""
    from scipy.stats import chi2

    n, s = len(x), float(x.sum())
    lo = float(chi2.ppf(0.025, 2 * s)) / (2 * n) if s > 0 else 0.0
    return lo, float(chi2.ppf(0.975, 2 * s + 2)) / (2 * n)


def coverage(sims: int, sizes: list[int], resamples: int, seed: int) -> list[dict]:
    """Return one row per case and sample size: the share of samples each interval covers."""
    rng = np.random.default_rng(seed)
    rows = []
    for name, (kind, draw, mu) in CASES.items():
        for n in sizes:
            hits: dict[str, int] = {"student_t": 0, "bootstrap_percentile": 0}
            if kind == "count":
                hits |= {"poisson_exact": 0, "poisson_exact_scaled": 0}
            below = 0
            for _ in range(sims):
                x = draw(rng, n)
                _, lo, hi = student_mean_interval(x)
                hits["student_t"] += lo <= mu <= hi
                below += lo < 0
                blo, bhi = bootstrap_mean_interval(x, rng=rng, resamples=resamples)
                hits["bootstrap_percentile"] += blo[0] <= mu <= bhi[0]
                if kind == "count":
                    lo, hi = _plain_poisson(x)
                    hits["poisson_exact"] += lo <= mu <= hi
                    lo, hi = count_mean_interval(x)
                    hits["poisson_exact_scaled"] += lo <= mu <= hi
            rows.append({"case": name, "runs": n, "sims": sims,
                         **{k: round(v / sims, 3) for k, v in hits.items()},
                         "student_t_below_zero": round(below / sims, 3)})  # fmt: skip
    return rows


def main(argv: list[str] | None = None) -> int:
    """Run the simulation and print its JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sims", type=int, default=1000, help="samples per case and size")
    ap.add_argument("--sizes", default="100,1000", help="runs per sample")
    ap.add_argument("--resamples", type=int, default=1000, help="bootstrap resamples")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    sizes = [int(v) for v in args.sizes.split(",")]
    out = {
        "what": "coverage of 95 % intervals of a mean (share of samples whose interval holds it)",
        "resamples": args.resamples,
        "rows": coverage(args.sims, sizes, args.resamples, args.seed),
    }
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
