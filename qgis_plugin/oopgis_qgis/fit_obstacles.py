"""``oopgis:fit_obstacles``: which point process fits observed obstacles (``oopgis fit``)."""

import json

from qgis.core import (
    QgsField,
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterDistance,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterString,
)

from . import layers, runner
from .base import ANY_FIELD, INT, NUMERIC, POINT, POLYGON, REAL, OopgisAlgorithm

TESTS = ["mad", "dclf"]
#: the file outputs and the ``oopgis fit`` options that write them
FILES = (("OUTPUT_PNG", "--png-l"), ("OUTPUT_PROFILE", "--png-profile"), ("OUTPUT_GPKG", "--out"),
         ("OUTPUT_SENSOR", "--sensor-out"))  # fmt: skip
#: what a truth field's text means "true" (other values, and NULL, are false)
TRUE_TEXT = ("1", "true", "t", "yes", "y")


class FitObstacles(OopgisAlgorithm):
    """``oopgis:fit_obstacles``: test for randomness, fit the models, say which fits."""

    _name = "fit_obstacles"
    _display = "Fit a point process to observed obstacles"

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help: what it does, its parameters, an example."""
        return self._help(
            self.tr("This algorithm tests observed obstacle positions for complete spatial "
                    "randomness with a global envelope test of Besag's L function, fits the "
                    "regular (Strauss, by maximum pseudo-likelihood) and clustered (Matérn "
                    "and Thomas, by minimum contrast) models, tests the fit of each, and says "
                    "which placement fits (the verdict) and which comes next. Geographic "
                    "coordinates are projected to the local UTM zone."),
            [
                ("INPUT", self.tr("the observed points (or disks: their centres)")),
                ("WINDOW", self.tr("the window the points were observed in; without it, "
                                   "their convex hull (or BUFFER around it), which makes "
                                   "the pattern look more regular near its edge")),
                ("NSIM, TEST", self.tr("simulations per envelope test (at least 19) and "
                                       "the test statistic")),
                ("CALIBRATE, TRUTH_FIELD, P_FIELD", self.tr("also fit the Beta laws of the "
                                                            "sensor marks of true and false "
                                                            "obstacles")),
                ("SCENARIO, REPS", self.tr("simulate the verdict and the runner-up there "
                                           "with RD and state the stance for the regime")),
                ("OUTPUT_PNG", self.tr("L(r) - r with the global envelopes")),
                ("VERDICT, RUNNER_UP, BEST_PARAMETERS, JSON", self.tr("the diagnosis")),
            ],
            self.tr("Example: the obstacles of Sample obstacles with their window, 99 "
                    "simulations: the verdict says whether the disks are random, regular or "
                    "clustered, with the fitted parameters."),
        )  # fmt: skip

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the points, window, fitting, calibration and recommendation parameters."""
        p = QgsProcessingParameterFeatureSource(
            "INPUT", self.tr("Observed obstacles"), [POINT, POLYGON]
        )
        self._finish(p, self.tr("Points, or disks whose centroids are taken."))
        p = QgsProcessingParameterFeatureSource(
            "WINDOW", self.tr("Observation window"), [POLYGON], optional=True
        )
        self._finish(p, self.tr("Polygons the points were observed in (default: the points' "
                                "convex hull, with a warning)."))  # fmt: skip
        p = QgsProcessingParameterDistance(
            "BUFFER", self.tr("Buffer of the convex hull (without a window)"),
            parentParameterName="INPUT", optional=True, minValue=0,
        )  # fmt: skip
        text = self.tr("The window is the points' convex hull buffered by this, in the "
                       "layer's units (metres when it is geographic).")  # fmt: skip
        self._finish(p, text, True)
        self._number(
            "NSIM", self.tr("Simulations per envelope test"), 99, integer=True, minimum=19,
            help_text=self.tr("99 is spatstat's; 19 is the fewest that can reject at 5%."),
        )  # fmt: skip
        self._choice(
            "TEST", self.tr("Test statistic"), TESTS, TESTS[0],
            self.tr("mad: maximum absolute deviation; dclf: Diggle-Cressie-Loosmore-Ford."),
            True,
        )  # fmt: skip
        p = QgsProcessingParameterString(
            "R_GRID", self.tr("Strauss radius grid (start,stop,count)"), None, optional=True
        )
        self._finish(p, self.tr("Radii profiled, in the layer's units (default: 1/80 to 1/8 "
                                "of the window's shorter side, 40 values)."), True)  # fmt: skip
        self._number(
            "NBOOT", self.tr("Bootstrap patterns for the intervals"), 0, integer=True, minimum=0,
            advanced=True, help_text=self.tr("0: no bootstrap intervals."),
        )  # fmt: skip
        self._calibration_parameters()
        p = QgsProcessingParameterString(
            "SCENARIO", self.tr("Scenario of the recommendation"), None, optional=True
        )
        self._finish(p, self.tr("'lattice' (the paper's), a shipped case study by name or a "
                                "scenario file: the verdict and the runner-up are simulated "
                                "there with RD (empty: no recommendation)."), True)  # fmt: skip
        self._number(
            "REPS", self.tr("Realizations per model (recommendation)"), 100, integer=True,
            minimum=1, advanced=True,
        )  # fmt: skip
        self._number(
            "TRUE_FRACTION", self.tr("Share of true obstacles (recommendation)"), 0.5,
            minimum=0, maximum=1, advanced=True,
        )  # fmt: skip
        self._number(
            "SEED", self.tr("Random seed"), 0, integer=True, minimum=0,
            help_text=self.tr("The same seed gives the same simulations and diagnosis."),
        )  # fmt: skip
        self._outputs()

    def _calibration_parameters(self):
        """Add ``CALIBRATE`` and the truth and mark fields it reads."""
        p = QgsProcessingParameterBoolean(
            "CALIBRATE", self.tr("Also calibrate the sensor (Beta laws of the marks)"), False
        )
        self._finish(p, self.tr("Fit the Beta laws of the marks p of true and false "
                                "obstacles, for the sensor of RD route and compare."))  # fmt: skip
        for key, label, kind, text in (
            ("TRUTH_FIELD", self.tr("Truth field"), ANY_FIELD,
             self.tr("Whether each obstacle was true: 1/true/yes, else false (default: the "
                     "field truth).")),
            ("P_FIELD", self.tr("Mark (probability) field"), NUMERIC,
             self.tr("The sensor's probability p that the obstacle is true (default: the "
                     "field p).")),
        ):  # fmt: skip
            p = QgsProcessingParameterField(key, label, None, "INPUT", kind, optional=True)
            self._finish(p, text, True)
        p = QgsProcessingParameterFileDestination(
            "OUTPUT_SENSOR", self.tr("Calibrated sensor"), self.tr("JSON files (*.json)"),
            optional=True, createByDefault=False,
        )  # fmt: skip
        self._finish(p, self.tr("The fitted Beta laws, for the SENSOR of Compare placements."),
                     True)  # fmt: skip

    def _outputs(self):
        """Declare the figures, the GeoPackage and the diagnosis outputs."""
        for key, label, text, default in (
            ("OUTPUT_PNG", self.tr("L function with envelopes"),
             self.tr("L(r) - r of the points, the global envelope of CSR and that of the "
                     "verdict."), True),
            ("OUTPUT_PROFILE", self.tr("Strauss profile pseudo-likelihood"),
             self.tr("The log pseudo-likelihood over the radius grid."), False),
        ):  # fmt: skip
            p = QgsProcessingParameterFileDestination(
                key, label, self.tr("PNG files (*.png)"), optional=True, createByDefault=default
            )
            self._finish(p, text, not default)
        self._gpkg_output(self.tr("oopgis GeoPackage (window, points, envelopes, profile)"))
        for key, label in (
            ("VERDICT", "Verdict: the model that fits"),
            ("RUNNER_UP", "Runner-up model"),
            ("CLARITY", "How clear the verdict is"),
            ("BEST_PARAMETERS", "Fitted parameters of the verdict (JSON)"),
            ("PARAMETERS", "Fitted parameters of every model (JSON)"),
            ("P_VALUES", "Goodness-of-fit p-values (JSON)"),
            ("JSON", "oopgis summary (JSON)"),
        ):
            self.addOutput(QgsProcessingOutputString(key, self.tr(label)))
        for key, label in (
            ("N", "Points fitted"),
            ("WINDOW_AREA", "Window area"),
            ("CSR_P_VALUE", "p-value of the test of complete spatial randomness"),
        ):
            self.addOutput(QgsProcessingOutputNumber(key, self.tr(label)))

    def _process(self, parameters, context, feedback):
        """Run ``oopgis fit``; return its diagnosis and the files it wrote."""
        with self._folder() as tmp:
            args = self._fit_args(parameters, context, feedback, tmp)
            files = {}
            for key, option in FILES:
                if self._is_set(parameters, key):
                    path = self.parameterAsFileOutput(parameters, key, context)
                    if path:
                        files[key] = path
                        args.append(f"{option}={path}")
            if "OUTPUT_SENSOR" in files and not self.parameterAsBoolean(
                parameters, "CALIBRATE", context
            ):
                feedback.pushWarning(self.tr("The calibrated sensor needs CALIBRATE: not "
                                             "written."))  # fmt: skip
                args = [a for a in args if not a.startswith("--sensor-out=")]
                del files["OUTPUT_SENSOR"]
            text = self._run(args, feedback)
        summary = runner.parse_json(text)
        result = _diagnosis(summary)
        result["JSON"] = text
        result.update(files)
        for line in _lines(self, summary):
            feedback.pushInfo(line)
        return result

    def _fit_args(self, parameters, context, feedback, tmp):
        """Return the ``oopgis fit`` arguments of the inputs and options (no outputs)."""
        extra, drop = self._mark_fields(parameters, context)
        path, layer, count, _ = layers.write_source(
            self, parameters, "INPUT", context, feedback, tmp, "observed", extra, drop=drop
        )
        feedback.pushInfo(self.tr("Observed obstacles: {0} features").format(count))
        args = ["fit", path, f"--layer={layer}"]
        if self._is_set(parameters, "WINDOW"):
            window, wlayer, _, _ = layers.write_source(
                self, parameters, "WINDOW", context, feedback, tmp, "window"
            )
            args += [f"--window={window}", f"--window-layer={wlayer}"]
        elif self._is_set(parameters, "BUFFER"):
            buffer = self.parameterAsDouble(parameters, "BUFFER", context)
            args.append(f"--buffer={buffer!r}")
        else:
            args.append("--hull")
        args.append(f"--nsim={self.parameterAsInt(parameters, 'NSIM', context)}")
        args.append("--test=" + self.parameterAsEnumString(parameters, "TEST", context))
        grid = self.parameterAsString(parameters, "R_GRID", context).replace(" ", "")
        if grid:
            args.append(f"--r-grid={grid}")
        args.append(f"--nboot={self.parameterAsInt(parameters, 'NBOOT', context)}")
        if self.parameterAsBoolean(parameters, "CALIBRATE", context):
            args.append("--calibrate")
        scenario = self.parameterAsString(parameters, "SCENARIO", context).strip()
        if scenario:
            share = self.parameterAsDouble(parameters, "TRUE_FRACTION", context)
            args += [
                f"--scenario={scenario}",
                f"--reps={self.parameterAsInt(parameters, 'REPS', context)}",
                f"--true-fraction={share!r}",
            ]
        args.append(f"--seed={self.parameterAsInt(parameters, 'SEED', context)}")
        return args

    def _mark_fields(self, parameters, context):
        """Return the ``truth`` and ``p`` fields written from the chosen fields, and drops.

        ``oopgis fit --calibrate`` reads the marks from fields named ``truth`` and ``p``; a
        chosen field of another name is written under that name (the source's own ``truth``
        or ``p`` left out), so any layer's fields can be calibrated.
        """
        truth = self.parameterAsString(parameters, "TRUTH_FIELD", context)
        mark = self.parameterAsString(parameters, "P_FIELD", context)
        if not self.parameterAsBoolean(parameters, "CALIBRATE", context) or not (truth or mark):
            return None, ()
        fields, getters, drop = [], [], []
        if truth:
            fields.append(QgsField("truth", INT))
            getters.append(lambda f, name=truth: int(_true(f[name])))
            drop.append("truth")
        if mark:
            fields.append(QgsField("p", REAL))
            getters.append(lambda f, name=mark: _number(f[name]))
            drop.append("p")
        return (fields, lambda feature: [get(feature) for get in getters]), tuple(drop)


def _true(value):
    """Whether a truth field's value means true (1, true, yes; NULL and others: false)."""
    if value is None or (hasattr(value, "isNull") and value.isNull()):
        return False
    if isinstance(value, (bool, int, float)):
        return bool(value)
    return str(value).strip().lower() in TRUE_TEXT


def _number(value):
    """Return a mark field's value as a float (None when it is not a number)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def _scalars(record):
    """Return the numbers and texts of a model's record (no lists, no nested records)."""
    return {
        k: v
        for k, v in record.items()
        if isinstance(v, (int, float, str)) and not isinstance(v, bool) and k != "form"
    }


def _diagnosis(summary):
    """Return the output values of the ``oopgis fit`` summary."""
    p_values = summary.get("p_values") or {}
    models = [m for m in p_values if isinstance(summary.get(m), dict)]
    parameters = {m: _scalars(summary[m]) for m in models}
    verdict = summary.get("verdict")
    n, area = summary.get("n"), summary.get("window_area")
    if verdict not in parameters and n is not None and area:  # CSR: its one parameter
        parameters[verdict] = {"intensity": n / area, "n": n}
    return {
        "VERDICT": verdict,
        "RUNNER_UP": summary.get("runner_up"),
        "CLARITY": summary.get("clarity"),
        "BEST_PARAMETERS": json.dumps(parameters.get(verdict, {})),
        "PARAMETERS": json.dumps(parameters),
        "P_VALUES": json.dumps(p_values),
        "N": n,
        "WINDOW_AREA": area,
        "CSR_P_VALUE": (summary.get("csr_test") or {}).get("p_value"),
    }


def _lines(alg, summary):
    """Return the log lines of the diagnosis: the test, the verdict and the fits."""
    csr = summary.get("csr_test") or {}
    lines = [
        alg.tr("{0} points, window area {1:.6g}; {2} test of CSR: p = {3:.3g} ({4} "
               "simulations)").format(summary.get("n"), summary.get("window_area") or 0.0,
                                      csr.get("test"), csr.get("p_value") or 0.0,
                                      csr.get("nsim")),
        alg.tr("verdict: {0}, runner-up: {1}; {2}").format(
            summary.get("verdict"), summary.get("runner_up"), summary.get("clarity")),
    ]  # fmt: skip
    for model, p in (summary.get("p_values") or {}).items():
        fitted = _scalars(summary.get(model) or {})
        numbers = ", ".join(f"{k} {v:.4g}" for k, v in fitted.items()
                            if isinstance(v, float))  # fmt: skip
        lines.append(f"{model}: p = {p:.3g}" + (f"; {numbers}" if numbers else ""))
    if "recommendation" in summary:
        rec = summary["recommendation"]
        lines.append(alg.tr("stance ({0}): {1}").format(rec.get("regime"), rec.get("strategy")))
    return lines
