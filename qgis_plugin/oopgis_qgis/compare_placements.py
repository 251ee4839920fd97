"""``oopgis:compare_placements``: placements side by side on one scenario (``oopgis compare``)."""

import json
import os
from pathlib import Path

from qgis.core import (
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterString,
)

from . import registry, runner
from .base import FOLDER, TABLE, OopgisAlgorithm

POLICIES = ["rd", "optimistic", "clairvoyant"]
#: the file outputs, the ``oopgis compare`` options that write them, label and filter
FILES = (
    ("OUTPUT_HTML", "--html", "Interactive map of the placements", "HTML files (*.html)"),
    ("OUTPUT_PNG", "--png", "Side-by-side maps of the placements", "PNG files (*.png)"),
    ("OUTPUT_RUNS", "--runs", "One row per run", "CSV files (*.csv)"),
)


class ComparePlacements(OopgisAlgorithm):
    """``oopgis:compare_placements``: several placements on one scenario (``oopgis compare``)."""

    _name = "compare_placements"
    _display = "Compare placements"

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help: what it does, its parameters, an example."""
        return self._help(
            self.tr("This algorithm runs several obstacle placements on the same network, "
                    "endpoints and window, replicate r of every placement drawing from the "
                    "same seeded streams (common random numbers), and tabulates the RD cost, "
                    "length, disambiguation cost, disks sensed and the reached share: means "
                    "over the reached runs with 95% intervals, and the paired difference to "
                    "the first placement."),
            [
                ("SCENARIO", self.tr("a shipped scenario or compare file by name (e.g. "
                                     "aguascalientes-compare) or a scenario file (.toml); "
                                     "empty: the paper's lattice")),
                ("PLACEMENTS", self.tr("the scenario's placements to compare, comma-separated")),
                ("PATTERNS", self.tr("more placements, one a line: [LABEL:]PATTERN key=value "
                                     "..., e.g. regular: followed by a pattern and its "
                                     "parameters; none is the obstacle-free baseline")),
                ("REPS, SEED", self.tr("replicates per placement and the root seed")),
                ("OUTPUT", self.tr("the compare table, one row per placement")),
                ("JSON, REFERENCE, COST_MEANS", self.tr("the summary")),
            ],
            self.tr("Example: the obstacle-free baseline against {0} disks of the first "
                    "pattern, 10 replicates on the paper's lattice (the defaults).").format(20),
        )  # fmt: skip

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the scenario, placements, obstacle defaults, runs and outputs."""
        p = QgsProcessingParameterString(
            "SCENARIO", self.tr("Scenario or compare file"), None, optional=True
        )
        self._finish(p, self.tr("A shipped scenario by name (see oopgis scenarios) or a "
                                "scenario file (.toml); its [compare] table gives the "
                                "placements, replicates and seed. Empty: the paper's "
                                "lattice."))  # fmt: skip
        p = QgsProcessingParameterString(
            "PLACEMENTS", self.tr("Placements of the scenario (comma-separated)"), None,
            optional=True,
        )  # fmt: skip
        self._finish(p, self.tr("Default: the file's [compare] placements, else all."))
        default = f"none\n{registry.names()[0]} n=20"
        p = QgsProcessingParameterString(
            "PATTERNS", self.tr("Placements to add (one a line)"), default, multiLine=True,
            optional=True,
        )  # fmt: skip
        self._finish(p, self.tr("[LABEL:]PATTERN key=value ... per line (keys n_true, "
                                "n_false, n, true_share, mode and the pattern's parameters); "
                                "none is the obstacle-free baseline."))  # fmt: skip
        for key, label, text in (
            ("RADIUS", self.tr("Disk radius"), self.tr("For every placement (default: the "
                                                       "scenario's).")),
            ("COST", self.tr("Disambiguation cost per disk"),
             self.tr("For every placement, in the unit of the route's cost (default: the "
                     "scenario's).")),
        ):  # fmt: skip
            self._number(key, label, None, optional=True, minimum=0, help_text=text)
        for key, label, default in (("TRUE_BETA", "true", "6,2"), ("FALSE_BETA", "false", "2,6")):
            p = QgsProcessingParameterString(
                key, self.tr("Beta law of the marks of {0} disks (a,b)").format(label), None,
                optional=True,
            )  # fmt: skip
            self._finish(p, self.tr("Sensor marks p of {0} disks follow Beta(a, b) (default "
                                    "{1}).").format(label, default), True)  # fmt: skip
        p = QgsProcessingParameterFile(
            "SENSOR", self.tr("Calibrated sensor (JSON)"), extension="json", optional=True
        )
        self._finish(p, self.tr("The Beta laws fitted by Fit a point process (calibrated "
                                "sensor), instead of the two Beta laws."), True)  # fmt: skip
        self._choice(
            "POLICY", self.tr("Policy"), POLICIES, POLICIES[0],
            self.tr("rd: Reset Disambiguation; optimistic and clairvoyant: baselines."), True,
        )  # fmt: skip
        self._number(
            "REPS", self.tr("Replicates per placement"), 10, integer=True, minimum=1,
            help_text=self.tr("Replicate r of every placement uses the same streams."),
        )  # fmt: skip
        self._number(
            "SEED", self.tr("Random seed"), None, integer=True, optional=True, minimum=0,
            help_text=self.tr("Root seed (default: the file's, else 0)."),
        )  # fmt: skip
        p = QgsProcessingParameterFile(
            "CACHE", self.tr("Network cache folder"), FOLDER, optional=True
        )
        self._finish(p, self.tr("Networks a scenario builds from files are kept here and "
                                "read back (empty: build afresh)."), True)  # fmt: skip
        self._outputs()

    def _outputs(self):
        """Declare the table sink, the optional files and the summary outputs."""
        p = QgsProcessingParameterFeatureSink("OUTPUT", self.tr("Compare table"), TABLE)
        self._finish(p, self.tr("One row per placement (save it as CSV to keep a file)."))
        for key, _, label, extensions in FILES:
            p = QgsProcessingParameterFileDestination(
                key, self.tr(label), self.tr(extensions), optional=True, createByDefault=False
            )
            self._finish(p, self.tr("Replicate 0 of each placement."), True)
        self._gpkg_output(self.tr("oopgis GeoPackage (network, window, every placement)"))
        for key, label in (
            ("REFERENCE", "Reference placement (the paired differences' baseline)"),
            ("PLACEMENTS_DONE", "Placements compared (comma-separated)"),
            ("COST_MEANS", "Mean cost of each placement (JSON)"),
            ("JSON", "oopgis summary (JSON)"),
        ):
            self.addOutput(QgsProcessingOutputString(key, self.tr(label)))
        for key, label in (("REPS_DONE", "Replicates per placement"), ("SEED_USED", "Seed")):
            self.addOutput(QgsProcessingOutputNumber(key, self.tr(label)))

    def _process(self, parameters, context, feedback):
        """Run ``oopgis compare --table``; return its table and summary."""
        with self._folder() as tmp:
            args = self._compare_args(parameters, context)
            table = os.path.join(tmp, "compare.csv")
            args.append(f"--table={table}")
            files = {}
            for key, option, _, _ in (*FILES, ("OUTPUT_GPKG", "--out", "", "")):
                if self._is_set(parameters, key):
                    path = self.parameterAsFileOutput(parameters, key, context)
                    if path:
                        files[key] = path
                        args.append(f"{option}={path}")
            text = self._run(args, feedback)
            summary = runner.parse_json(text)
            uri = Path(table).as_uri() + "?type=csv&delimiter=,&detectTypes=yes&geomType=none"
            dest, _ = self._copy_layer(
                uri, "delimitedtext", parameters, "OUTPUT", context, feedback
            )
        rows = summary.get("table") or []
        means = {str(r.get("placement")): r.get("cost_mean") for r in rows}
        result = {
            "OUTPUT": dest, "JSON": text, "REFERENCE": summary.get("reference"),
            "PLACEMENTS_DONE": ",".join(means), "COST_MEANS": json.dumps(means),
            "REPS_DONE": summary.get("reps"), "SEED_USED": summary.get("seed"), **files,
        }  # fmt: skip
        feedback.pushInfo(
            self.tr("{0}: {1} placements, {2} replicates, seed {3}; paired differences to "
                    "{4}").format(summary.get("scenario"), len(rows), summary.get("reps"),
                                  summary.get("seed"), summary.get("reference"))
        )  # fmt: skip
        for r in rows:
            feedback.pushInfo(_row_line(r))
        return result

    def _check(self, parameters, context):
        """Refuse the scenario's options without a scenario, and the sensor given twice."""
        if not self._is_set(parameters, "SCENARIO"):
            given = [k for k in ("PLACEMENTS",) if self._is_set(parameters, k)]
            if given:
                return False, self.tr("{0} chooses among a scenario's placements: give the "
                                      "SCENARIO.").format(given[0])  # fmt: skip
        if self._is_set(parameters, "SENSOR") and any(
            self._is_set(parameters, k) for k in ("TRUE_BETA", "FALSE_BETA")
        ):
            return False, self.tr("The calibrated sensor gives both Beta laws: leave TRUE_BETA "
                                  "and FALSE_BETA empty.")  # fmt: skip
        return True, ""

    def _compare_args(self, parameters, context):
        """Return the ``oopgis compare`` arguments of the parameters (no outputs)."""
        args = ["compare"]
        scenario = self.parameterAsString(parameters, "SCENARIO", context).strip()
        if scenario:  # the placements and the cache are options of a scenario
            args.append(f"--scenario={scenario}")
            chosen = self.parameterAsString(parameters, "PLACEMENTS", context).replace(" ", "")
            if chosen:
                args.append(f"--placements={chosen}")
            cache = self.parameterAsString(parameters, "CACHE", context).strip()
            if cache:
                args.append(f"--cache={cache}")
        patterns = self.parameterAsString(parameters, "PATTERNS", context)
        args += [f"--pattern={line.strip()}" for line in patterns.splitlines() if line.strip()]
        for key in ("RADIUS", "COST"):
            if self._is_set(parameters, key):
                value = self.parameterAsDouble(parameters, key, context)
                args.append(f"--{key.lower()}={value!r}")
        for key, flag in (("TRUE_BETA", "true-beta"), ("FALSE_BETA", "false-beta")):
            text = self.parameterAsString(parameters, key, context).strip()
            if text:
                args.append(f"--{flag}={text.replace(' ', '')}")
        sensor = self.parameterAsFile(parameters, "SENSOR", context)
        if sensor:
            args.append(f"--sensor={sensor}")
        args.append("--policy=" + self.parameterAsEnumString(parameters, "POLICY", context))
        args.append(f"--reps={self.parameterAsInt(parameters, 'REPS', context)}")
        if self._is_set(parameters, "SEED"):
            args.append(f"--seed={self.parameterAsInt(parameters, 'SEED', context)}")
        return args


def _row_line(row):
    """``label: reached k/n, cost mean [lo, hi], paired difference d``: one table row."""

    def num(key):
        value = row.get(key)
        return "-" if value is None else f"{value:.6g}"

    return (
        f"{row.get('placement')}: reached {row.get('reached')}/{row.get('reps')}, cost "
        f"{num('cost_mean')} [{num('cost_lo')}, {num('cost_hi')}], N_dis "
        f"{num('n_disambiguations_mean')}, minus the reference {num('diff_cost_mean')}"
    )
