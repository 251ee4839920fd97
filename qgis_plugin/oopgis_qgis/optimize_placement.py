"""``oopgis:optimize_placement``: the costliest obstacle placement (``oopgis optimize``)."""

import json
import os

from qgis.core import (
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterString,
)

from . import registry, runner
from .base import LINE, POLYGON
from .route_inputs import RouteInputsAlgorithm

SAMPLERS = ["tpe", "random", "cmaes"]
#: the search settings: parameter, ``oopgis optimize`` option, label, default, minimum, help
SETTINGS = (
    ("TRIALS", "--trials", "Candidates to evaluate", 100, 1, "Placements the search tries."),
    ("BATCH", "--batch", "Candidates asked at once", 8, 1, "Evaluated together."),
    ("MIN_REPS", "--min-reps", "Replications of the first rung", 4, 1,
     "Successive halving: every candidate gets this many first."),
    ("MAX_REPS", "--max-reps", "Replications of a complete candidate", 36, 1,
     "The promising candidates go up to this many."),
    ("STARTUP", "--startup", "Random candidates first", 16, 0,
     "Before the sampler models the surface."),
    ("TOP", "--top", "Candidates re-evaluated", 5, 1, "The best ones, certified afresh."),
    ("CERTIFY_REPS", "--certify-reps", "Fresh replications of the certificate", 200, 1,
     "Common replications for the paired bootstrap intervals."),
    ("WORKERS", "--workers", "Processes", 1, 1, "The result is the same for any number."),
)  # fmt: skip
#: the layers of the best placement's worst case copied into sinks: parameter, layer, label
LAYERS = (
    ("OUTPUT_OBSTACLES", "obstacles", "Obstacles of the worst case", POLYGON),
    ("OUTPUT_ROUTE", "route", "Route of the worst case", LINE),
)


class OptimizePlacement(RouteInputsAlgorithm):
    """``oopgis:optimize_placement``: search a pattern's parameters, certify the best."""

    _name = "optimize_placement"
    _display = "Optimize placement (costliest obstacles)"

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help: what it does, its parameters, an example."""
        return self._help(
            self.tr("This algorithm searches a point process's parameters for the obstacle "
                    "placement that maximises the RD navigator's cost (optuna: batches, "
                    "successive halving over replications), then certifies the best on fresh "
                    "common replications: 95% paired bootstrap intervals, the difference to "
                    "the runner-up and to the uniform placement of the same counts. Without a "
                    "network it runs on the paper's 101 x 101 lattice."),
            [
                ("INPUT (or RASTER)", self.tr("the network, as for RD route (empty: the "
                                              "lattice)")),
                ("PATTERN, N_TRUE, N_FALSE, ...", self.tr("the family searched and its fixed "
                                                          "parameters")),
                ("SEARCH", self.tr("the searched parameters and their ranges, NAME=LOW:HIGH "
                                   "separated by spaces (':log' for a log scale)")),
                ("OBJECTIVE", self.tr("mean, a quantile qNN (e.g. q90), regret or "
                                      "unreachable")),
                ("TRIALS ... CERTIFY_REPS", self.tr("the search's size")),
                ("OUTPUT_OBSTACLES, OUTPUT_ROUTE", self.tr("the best placement's worst "
                                                           "replication, styled")),
                ("BEST_PARAMETERS, BEST_VALUE, JSON", self.tr("the certified best")),
            ],
            self.tr("Example: the interaction distance and parameter of the regular process "
                    "(SEARCH with both ranges), 100 candidates, on a street layer."),
        )  # fmt: skip

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the network, endpoints, pattern, search settings and outputs."""
        self._network_parameters()
        self._place_parameters()
        self._pattern_parameters("INPUT", default_radius=4.5, default_cost=5.0)
        self._penalty_parameter()
        p = QgsProcessingParameterString("SEARCH", self.tr("Searched parameters and ranges"))
        self._finish(p, self.tr("NAME=LOW:HIGH for each searched parameter of the pattern, "
                                "separated by spaces; ':log' after a range for a log scale. "
                                "A searched parameter is not also fixed."))  # fmt: skip
        p = QgsProcessingParameterString("OBJECTIVE", self.tr("Objective"), "mean")
        self._finish(p, self.tr("mean: RD cost over reached runs; qNN: a quantile (q90); "
                                "regret: RD minus clairvoyant cost; unreachable: share of "
                                "runs."), True)  # fmt: skip
        for key, _, label, default, minimum, text in SETTINGS:
            self._number(key, self.tr(label), default, integer=True, minimum=minimum,
                         help_text=self.tr(text), advanced=key not in ("TRIALS",))  # fmt: skip
        self._choice(
            "SAMPLER", self.tr("Sampler"), SAMPLERS, SAMPLERS[0],
            self.tr("tpe: tree-structured Parzen estimator; random; cmaes."), True,
        )  # fmt: skip
        self._outputs()

    def _outputs(self):
        """Declare the worst-case sinks, the files and the certificate outputs."""
        for key, _, label, kind in LAYERS:
            p = QgsProcessingParameterFeatureSink(
                key, self.tr(label), kind, optional=True, createByDefault=True
            )
            self._finish(p, self.tr("The best placement's costliest replication, styled."))
        self._gpkg_output(self.tr("oopgis GeoPackage of the worst case (every layer)"))
        for key, label, extensions in (
            ("OUTPUT_TRACE", "Search trace", "CSV files (*.csv)"),
            ("OUTPUT_FIGURE", "Explored surface", "PNG files (*.png)"),
        ):
            p = QgsProcessingParameterFileDestination(
                key, self.tr(label), self.tr(extensions), optional=True, createByDefault=False
            )
            self._finish(p, self.tr("Every candidate the search evaluated."), True)
        for key, label in (
            ("BEST_PARAMETERS", "Certified best parameters (JSON)"),
            ("OBJECTIVE_USED", "Objective"),
            ("JSON", "oopgis summary (JSON)"),
        ):
            self.addOutput(QgsProcessingOutputString(key, self.tr(label)))
        for key, label in (
            ("BEST_VALUE", "Objective of the best, certified"),
            ("BEST_LOW", "Objective of the best, 95% interval, low"),
            ("BEST_HIGH", "Objective of the best, 95% interval, high"),
            ("REACHED_SHARE", "Reached share of the best"),
            ("VS_UNIFORM", "Best minus the uniform placement"),
            ("WORST_COST", "Cost of the worst case"),
            ("EVALUATIONS", "Candidates evaluated"),
        ):
            self.addOutput(QgsProcessingOutputNumber(key, self.tr(label)))
        for spec in registry.parameters():
            label = self.tr("Best {0}").format(spec["name"])
            self.addOutput(QgsProcessingOutputNumber("BEST_" + spec["name"].upper(), label))

    # -- checks ----------------------------------------------------------------------------
    def _searched(self, parameters, context):
        """Return the names of the searched parameters (``d`` of ``d=0.5:15``)."""
        text = self.parameterAsString(parameters, "SEARCH", context)
        return {item.split("=")[0].strip().lower() for item in text.split() if "=" in item}

    def _check(self, parameters, context):
        """Refuse two networks, bad direction values, and unsearched required parameters."""
        if self._is_set(parameters, "INPUT") and self._is_set(parameters, "RASTER"):
            return False, self.tr("Give a vector network (INPUT) or a raster grid, not both.")
        if self._is_set(parameters, "RASTER") and not self._is_set(parameters, "PASSABLE"):
            return False, self.tr("A raster grid needs its passable values.")
        values = [k for k in ("VALUE_FORWARD", "VALUE_BACKWARD", "VALUE_BOTH")
                  if self._is_set(parameters, k)]  # fmt: skip
        if values and not self._is_set(parameters, "DIRECTION_FIELD"):
            return False, self.tr("{0} needs a direction field.").format(", ".join(values))
        searched = self._searched(parameters, context)
        if not searched:
            return False, self.tr("Give the searched parameters: NAME=LOW:HIGH ...")
        name = self.parameterAsEnumString(parameters, "PATTERN", context)
        spec = next((s for s in registry.patterns() if s["name"] == name), None)
        if spec is None:
            return False, self.tr("Unknown point process {0!r}.").format(name)
        own = {p["name"] for p in spec["parameters"]}
        if searched - own:
            return False, self.tr("The {0} process has no {1} to search.").format(
                name, self.tr(" or ").join(sorted(searched - own))
            )
        missing = [p["name"].upper() for p in spec["parameters"]
                   if p.get("required") and p["name"] not in searched
                   and not self._is_set(parameters, p["name"].upper())]  # fmt: skip
        if missing:
            return False, self.tr("The {0} process needs {1} (searched or given).").format(
                name, self.tr(" and ").join(missing)
            )
        fixed = sorted(n.upper() for n in searched if self._is_set(parameters, n.upper()))
        if fixed:
            return False, self.tr("{0} is both searched and fixed.").format(", ".join(fixed))
        return True, ""

    def _network_args(self, parameters, context, feedback, tmp):
        """Return the network's arguments; none (the paper's lattice) without a network."""
        if not (self._is_set(parameters, "INPUT") or self._is_set(parameters, "RASTER")):
            feedback.pushInfo(self.tr("No network: the paper's 101 x 101 lattice."))
            return [], None
        return super()._network_args(parameters, context, feedback, tmp)

    # -- run -------------------------------------------------------------------------------
    def _process(self, parameters, context, feedback):
        """Run ``oopgis optimize``; return the certified best and its worst case."""
        with self._folder() as tmp:
            args, metres = self._place_args(parameters, context, feedback, tmp)
            args = ["optimize", *args, *self._pattern_args(parameters, context, metres)]
            args += self._penalty_args(parameters, context)
            args += self._search_args(parameters, context)
            files = {}
            for key, option in (("OUTPUT_TRACE", "--trace"), ("OUTPUT_FIGURE", "--figure")):
                if self._is_set(parameters, key):
                    path = self.parameterAsFileOutput(parameters, key, context)
                    if path:
                        files[key] = path
                        args.append(f"{option}={path}")
            wanted = [k for k, _, _, _ in LAYERS if self._is_set(parameters, k)]
            gpkg = os.path.join(tmp, "worst_case.gpkg")
            if wanted or self._is_set(parameters, "OUTPUT_GPKG"):
                args.append(f"--out={gpkg}")
            text = self._run(args, feedback)
            summary = runner.parse_json(text)
            result = {"JSON": text, **files, **_certificate(summary)}
            if os.path.isfile(gpkg):
                for key, layer, _, _ in LAYERS:
                    dest, _ = self._gpkg_layer(gpkg, layer, parameters, key, context, feedback)
                    if dest is not None:
                        result[key] = dest
                kept = self._keep_file(gpkg, parameters, "OUTPUT_GPKG", context)
                if kept:
                    result["OUTPUT_GPKG"] = kept
        for line in _lines(self, summary):
            feedback.pushInfo(line)
        return result

    def _search_args(self, parameters, context):
        """Return ``--search`` and the search settings' options."""
        items = self.parameterAsString(parameters, "SEARCH", context).split()
        args = ["--search", *items]
        objective = self.parameterAsString(parameters, "OBJECTIVE", context).strip()
        if objective:
            args.append(f"--objective={objective}")
        for key, option, *_ in SETTINGS:
            args.append(f"{option}={self.parameterAsInt(parameters, key, context)}")
        args.append("--sampler=" + self.parameterAsEnumString(parameters, "SAMPLER", context))
        return args


def _certificate(summary):
    """Return the output values of the ``oopgis optimize`` summary."""
    cert = summary.get("certificate") or {}
    best = cert.get("best") or {}
    params = best.get("params") or {}
    low, high = (best.get("interval") or [None, None])[:2]
    result = {
        "BEST_PARAMETERS": json.dumps(params),
        "OBJECTIVE_USED": cert.get("objective"),
        "BEST_VALUE": best.get("value"),
        "BEST_LOW": low,
        "BEST_HIGH": high,
        "REACHED_SHARE": best.get("reached_share"),
        "VS_UNIFORM": (cert.get("vs_uniform") or {}).get("value"),
        "WORST_COST": (summary.get("worst_case") or {}).get("cost"),
        "EVALUATIONS": (summary.get("search") or {}).get("evaluations"),
    }
    if isinstance(params, dict):
        for name, value in params.items():
            result["BEST_" + name.upper()] = value
    return result


def _lines(alg, summary):
    """Return the log lines: the search, the certified best and its comparisons."""
    search = summary.get("search") or {}
    cert = summary.get("certificate") or {}
    best = cert.get("best") or {}
    lines = [
        alg.tr("searched {0} candidates in {1:.1f} s").format(
            search.get("evaluations"), search.get("seconds") or 0.0),
        alg.tr("best {0}: {1} {2} over {3} fresh replications, 95% interval {4}").format(
            json.dumps(best.get("params")), cert.get("objective"), best.get("value"),
            cert.get("reps"), best.get("interval")),
    ]  # fmt: skip
    for key, label in (("vs_runner_up", "minus the runner-up"), ("vs_uniform", "minus uniform")):
        entry = cert.get(key)
        if entry:
            lines.append(f"  {alg.tr(label)}: {entry.get('value')} {entry.get('interval')}")
    return lines
