"""``oopgis:rd_route``: one Reset Disambiguation route (``oopgis route --out``)."""

import os

from qgis.core import (
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterFeatureSink,
)

from . import runner
from .route_inputs import RouteInputsAlgorithm


class RdRoute(RouteInputsAlgorithm):
    """``oopgis:rd_route``: one Reset Disambiguation route (``oopgis route --out``)."""

    _name = "rd_route"
    _display = "RD route (point to point)"

    LAYERS = (
        ("OUTPUT", "route", "Route"),
        ("OUTPUT_LEGS", "route_legs", "Route legs"),
        ("OUTPUT_OBSTACLES", "obstacles", "Obstacles"),
        ("OUTPUT_DISAMBIGUATIONS", "disambiguations", "Disambiguations"),
        ("OUTPUT_ENDPOINTS", "endpoints", "Start and end points"),
    )

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help: what it does, its parameters, an example."""
        return self._help(
            self.tr("This algorithm computes a route between given start and end points "
                    "across obstacle disks whose truth is unknown, with the Reset "
                    "Disambiguation policy: it plans on risk-weighted costs, senses a disk "
                    "before entering it (paying its cost), and replans from where it stands. "
                    "The disks are sampled with a point process or read from a layer. The "
                    "outputs are in the network's local UTM zone."),
            [
                ("INPUT", self.tr("the network lines (or RASTER, a grid)")),
                ("START_POINT, END_POINT", self.tr("projected onto their nearest lines, "
                                                   "the connectors walked")),
                ("STRATEGY, DIRECTION_FIELD, SPEED_FIELD", self.tr(
                    "as in the shortest path algorithms of Network analysis")),
                ("PATTERN, N_TRUE, N_FALSE, RADIUS, COST", self.tr("the sampled disks")),
                ("OBSTACLES", self.tr("disks from a layer instead")),
                ("OUTPUT, OUTPUT_LEGS", self.tr("the walk, and the walk split at each replan")),
                ("OUTPUT_OBSTACLES", self.tr("the disks: true ones red, false ones dashed, "
                                             "the sensed ones crossed")),
                ("TRAVEL_COST", self.tr("the total cost: length walked plus sensing costs")),
            ],
            self.tr("Example: 15 true and 15 false disks of radius 40 m on a city's streets, "
                    "each costing 60 m to sense."),
        )  # fmt: skip

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the route inputs, the layer sinks, the GeoPackage and the summary."""
        self._route_parameters()
        for key, layer, label in self.LAYERS:
            p = QgsProcessingParameterFeatureSink(
                key, self.tr(label), optional=key != "OUTPUT", createByDefault=True
            )
            self._finish(p, self.tr("The {0} layer, styled.").format(layer))
        self._gpkg_output(self.tr("oopgis GeoPackage (every layer)"))
        for key, label in (
            ("TRAVEL_COST", "Travel cost"),
            ("LENGTH", "Length travelled"),
            ("DISAMBIGUATION_COST", "Disambiguation cost"),
            ("N_DISAMBIGUATIONS", "Disks sensed"),
            ("REPLANS", "Replans"),
        ):
            self.addOutput(QgsProcessingOutputNumber(key, self.tr(label)))
        self.addOutput(QgsProcessingOutputString("STATUS", self.tr("Status")))
        self.addOutput(QgsProcessingOutputString("JSON", self.tr("oopgis summary (JSON)")))

    def _process(self, parameters, context, feedback):
        """Run ``oopgis route --out`` and copy its layers and JSON summary into the outputs."""
        with self._folder() as tmp:
            args = self._route_args(parameters, context, feedback, tmp)
            out = os.path.join(tmp, "route.gpkg")
            text = self._run([*args, f"--out={out}"], feedback)
            summary = runner.parse_json(text)
            feedback.pushInfo("oopgis summary: " + text)
            result = {"JSON": text, "TRAVEL_COST": summary.get("cost")}
            for key in ("length", "disambiguation_cost", "n_disambiguations", "replans",
                        "status"):  # fmt: skip
                if key in summary:
                    result[key.upper()] = summary[key]
            for key, layer, _label in self.LAYERS:
                dest, _ = self._gpkg_layer(out, layer, parameters, key, context, feedback)
                if dest is not None:
                    result[key] = dest
            kept = self._keep_file(out, parameters, "OUTPUT_GPKG", context)
            if kept:
                result["OUTPUT_GPKG"] = kept
        return result
