"""``oopgis:what_if``: N realizations of the route (``oopgis route --reps N --table``)."""

import csv
import os
from pathlib import Path

from qgis.core import (
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFileDestination,
)

from . import runner
from .base import TABLE
from .route_inputs import RouteInputsAlgorithm


class WhatIf(RouteInputsAlgorithm):
    """``oopgis:what_if``: N realizations of the route (``oopgis route --reps N --table``)."""

    _name = "what_if"
    _display = "What-if study (N realizations)"

    STATS = ("mean", "sd", "median", "q05", "q95")
    METRICS = ("cost", "length", "disambiguation_cost", "n_disambiguations")

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help: what it does, its parameters, an example."""
        return self._help(
            self.tr("This algorithm repeats the RD route over independent obstacle fields "
                    "(or over one obstacle layer) and summarises the runs. Realization i is "
                    "seeded by (seed, i), so the study is reproducible. The statistics are "
                    "over the runs that reached the end point; the unreachable ones are "
                    "counted apart, and the reached share comes with its 95% Wilson "
                    "interval."),
            [
                ("INPUT ... COST", self.tr("as for RD route")),
                ("REPS", self.tr("number of realizations")),
                ("OUTPUT", self.tr("one row per realization: cost, length, disambiguation "
                                   "cost, disks sensed, replans, status")),
                ("OUTPUT_HTML", self.tr("the summary and a histogram of the costs")),
                ("REACHED_SHARE, COST_MEAN, COST_Q95, ...", self.tr("the summary")),
            ],
            self.tr("Example: 100 realizations of 15 true and 15 false disks on a street "
                    "network give the mean and 95% quantile of the cost over the reached "
                    "runs."),
        )  # fmt: skip

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the route inputs, ``REPS``, the table sink and the statistics outputs."""
        self._route_parameters()
        self._number(
            "REPS", self.tr("Realizations"), 100, integer=True, minimum=1,
            help_text=self.tr("Number of independent realizations."),
        )  # fmt: skip
        p = QgsProcessingParameterFeatureSink("OUTPUT", self.tr("What-if table"), TABLE)
        self._finish(p, self.tr("One row per realization."))
        p = QgsProcessingParameterFileDestination(
            "OUTPUT_HTML", self.tr("What-if summary"), self.tr("HTML files (*.html)"),
            optional=True, createByDefault=True,
        )  # fmt: skip
        self._finish(p, self.tr("The summary and a histogram of the costs."))
        for key, label in (
            ("REPS_DONE", "Realizations"),
            ("REACHED", "Realizations that reached the end point"),
            ("UNREACHABLE", "Realizations that could not reach it"),
            ("REACHED_SHARE", "Reached share"),
            ("REACHED_SHARE_LOW", "Reached share, 95% Wilson interval, low"),
            ("REACHED_SHARE_HIGH", "Reached share, 95% Wilson interval, high"),
        ):
            self.addOutput(QgsProcessingOutputNumber(key, self.tr(label)))
        for metric in self.METRICS:
            for stat in self.STATS:
                label = self.tr("{0} {1} (reached runs)").format(metric.replace("_", " "), stat)
                self.addOutput(QgsProcessingOutputNumber(f"{metric}_{stat}".upper(), label))
        self.addOutput(QgsProcessingOutputString("JSON", self.tr("oopgis summary (JSON)")))

    def _process(self, parameters, context, feedback):
        """Run ``oopgis route --reps --table``; return its table and summary statistics."""
        reps = self.parameterAsInt(parameters, "REPS", context)
        with self._folder() as tmp:
            args = self._route_args(parameters, context, feedback, tmp)
            table = os.path.join(tmp, "whatif.csv")
            text = self._run([*args, f"--reps={reps}", f"--table={table}"], feedback)
            summary = runner.parse_json(text)
            result = self._summary(summary, reps, feedback)
            result["JSON"] = text
            uri = Path(table).as_uri() + "?type=csv&delimiter=,&detectTypes=yes&geomType=none"
            result["OUTPUT"], _ = self._copy_layer(
                uri, "delimitedtext", parameters, "OUTPUT", context, feedback
            )
            if self._is_set(parameters, "OUTPUT_HTML"):
                html = self.parameterAsFileOutput(parameters, "OUTPUT_HTML", context)
                if html:
                    costs = _reached_costs(table)
                    Path(html).write_text(_report(self, result, costs), encoding="utf-8")
                    result["OUTPUT_HTML"] = html
        return result

    def _summary(self, summary, reps, feedback):
        """Return the summary outputs, and log them."""
        done = summary.get("reps", reps)
        unreachable = summary.get("unreachable", 0)
        reached = summary.get("reached", done - unreachable)
        low, high = (summary.get("reached_share_ci") or [None, None])[:2]
        result = {
            "REPS_DONE": done, "REACHED": reached, "UNREACHABLE": unreachable,
            "REACHED_SHARE": summary.get("reached_share", reached / done if done else None),
            "REACHED_SHARE_LOW": low, "REACHED_SHARE_HIGH": high,
        }  # fmt: skip
        lines = [
            self.tr("{0} realizations, {1} reached ({2}), {3} unreachable; statistics over "
                    "the {1} reached runs").format(done, reached, _share(result), unreachable)
        ]  # fmt: skip
        for metric in self.METRICS:
            stats = summary.get(metric) or {}
            for stat in self.STATS:
                if stats.get(stat) is not None:
                    result[f"{metric}_{stat}".upper()] = stats[stat]
            lines.append(
                f"{metric}: "
                + ", ".join(f"{s} {stats[s]:.6g}" for s in self.STATS if stats.get(s) is not None)
            )
        for line in lines:
            feedback.pushInfo(line)
        return result


def _share(result):
    """``"96.0%, 95% CI 86.5-98.9%"``: the reached share and its Wilson interval."""
    share, low, high = (result.get(k) for k in ("REACHED_SHARE", "REACHED_SHARE_LOW",
                                                 "REACHED_SHARE_HIGH"))  # fmt: skip
    if share is None:
        return "n/a"
    text = f"{100 * share:.1f}%"
    if low is not None and high is not None:
        text += f", 95% Wilson interval {100 * low:.1f}-{100 * high:.1f}%"
    return text


def _reached_costs(table):
    """Return the costs of the reached realizations of the what-if table (CSV)."""
    with open(table, newline="", encoding="utf-8") as fh:
        return [float(r["cost"]) for r in csv.DictReader(fh) if r.get("status") == "reached"]


def _report(alg, result, costs, bins=20):
    """Return the HTML summary of a what-if study with an SVG histogram of the costs."""
    rows = "".join(
        f"<tr><td>{key.lower()}</td><td>{value:.6g}</td></tr>"
        for key, value in result.items()
        if isinstance(value, (int, float)) and not isinstance(value, bool)
    )
    svg = ""
    if costs:
        lo, hi = min(costs), max(costs)
        width = (hi - lo) / bins or 1.0
        counts = [0] * bins
        for c in costs:
            counts[min(int((c - lo) / width), bins - 1)] += 1
        top = max(counts)
        caption = alg.tr("cost of the {0} reached runs, {1} bins").format(len(costs), bins)
        tallest = alg.tr("tallest bar: {0} runs").format(top)
        bars = "".join(
            f'<rect x="{40 + i * 20}" y="{210 - 180 * n / top:.1f}" width="18" '
            f'height="{180 * n / top:.1f}" fill="#1f78b4"><title>{lo + i * width:.6g}-'
            f"{lo + (i + 1) * width:.6g}: {n}</title></rect>"
            for i, n in enumerate(counts)
        )
        svg = (
            f'<svg xmlns="http://www.w3.org/2000/svg" width="{60 + 20 * bins}" height="250">'
            f'{bars}<line x1="38" y1="210" x2="{42 + 20 * bins}" y2="210" stroke="black"/>'
            f'<text x="40" y="228" font-size="12">{lo:.6g}</text>'
            f'<text x="{20 * bins}" y="228" font-size="12">{hi:.6g}</text>'
            f'<text x="40" y="246" font-size="12">{caption}</text>'
            f'<text x="40" y="20" font-size="12">{tallest}</text></svg>'
        )
    title = alg.tr("What-if study")
    return (
        f"<html><head><meta charset='utf-8'><title>{title}</title></head><body>"
        f"<h2>{title}</h2><p>{alg.tr('Reached share')}: {_share(result)}</p>"
        f"<p>{alg.tr('Statistics over the reached runs only.')}</p>{svg}"
        f"<table border='1' cellpadding='3'>{rows}</table></body></html>"
    )
