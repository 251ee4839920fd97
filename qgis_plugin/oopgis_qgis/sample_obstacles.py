"""``oopgis:sample_obstacles``: an obstacle field in a window polygon (``oopgis sample``)."""

import os

from qgis.core import (
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
)

from . import layers, registry
from .base import POLYGON, OopgisAlgorithm


class SampleObstacles(OopgisAlgorithm):
    """``oopgis:sample_obstacles``: an obstacle field in a window polygon (``oopgis sample``)."""

    _name = "sample_obstacles"
    _display = "Sample obstacles"

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help: what it does, its parameters, an example."""
        return self._help(
            self.tr("This algorithm samples a field of obstacle disks inside the polygons of "
                    "a layer with a spatial point process ({0}). Each disk is true (it "
                    "blocks) or a false alarm, and carries a sensor mark p drawn from a Beta "
                    "law. The window is projected to its local UTM zone, so the output is in "
                    "metres.").format(", ".join(registry.names())),
            [
                ("INPUT", self.tr("polygon layer: the insertion window")),
                ("PATTERN", self.tr("the point process, with its own parameters (D and GAMMA "
                                    "for strauss, KAPPA and R0 for matern...)")),
                ("N_TRUE, N_FALSE", self.tr("how many true and false disks")),
                ("RADIUS, COST", self.tr("disk radius and cost of sensing a disk")),
                ("OUTPUT", self.tr("the disks (fields x, y, radius, truth, p, cost), the "
                                   "obstacles of the RD route algorithm")),
            ],
            self.tr("Example: 20 true and 20 false disks of radius 500 m, at least 2 km apart "
                    "(PATTERN strauss, D 2000, GAMMA 0), in a county boundary."),
        )  # fmt: skip

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the window, the pattern parameters, the obstacle sink and the outputs."""
        p = QgsProcessingParameterFeatureSource("INPUT", self.tr("Insertion window"), [POLYGON])
        self._finish(p, self.tr("The disk centres fall inside its polygons."))
        self._pattern_parameters("INPUT", default_radius=25.0, default_cost=60.0)
        p = QgsProcessingParameterFeatureSink("OUTPUT", self.tr("Obstacles"), POLYGON)
        self._finish(p, self.tr("The sampled disks."))
        self._gpkg_output(self.tr("oopgis GeoPackage (centres, disks, window, run)"))
        self.addOutput(QgsProcessingOutputNumber("COUNT", self.tr("Disks sampled")))
        self.addOutput(QgsProcessingOutputString("JSON", self.tr("oopgis summary (JSON)")))

    def _process(self, parameters, context, feedback):
        """Run ``oopgis sample`` and copy its obstacles layer into ``OUTPUT``."""
        with self._folder() as tmp:
            window, layer, _, crs = layers.write_source(
                self, parameters, "INPUT", context, feedback, tmp, "window"
            )
            metres = self._metres(parameters, context, crs, feedback)
            out = os.path.join(tmp, "sample.gpkg")
            args = ["sample", f"--window-file={window}", f"--window-layer={layer}"]
            args += self._pattern_args(parameters, context, metres)
            args.append(f"--out={out}")
            text = self._run(args, feedback, progress=False)
            feedback.pushInfo(text)
            dest, count = self._gpkg_layer(
                out, "obstacles", parameters, "OUTPUT", context, feedback
            )
            result = {"OUTPUT": dest, "COUNT": count, "JSON": text}
            kept = self._keep_file(out, parameters, "OUTPUT_GPKG", context)
            if kept:
                result["OUTPUT_GPKG"] = kept
        return result
