"""The ``oopgis`` Processing provider and its setting (the path of the oopgis command)."""

import shutil

from qgis.core import QgsProcessingProvider

from . import runner

SETTING = runner.SETTING  # "OOPGIS_COMMAND"


def _config():
    """``(ProcessingConfig, Setting)`` of QGIS's Processing plugin, or ``(None, None)``."""
    try:
        from processing.core.ProcessingConfig import ProcessingConfig, Setting
    except ImportError:  # Processing plugin not available: environment variable / PATH only
        return None, None
    return ProcessingConfig, Setting


class OopgisProvider(QgsProcessingProvider):
    """Obstacle sampling, fitting, RD routing, what-if, compare and optimize studies."""

    def id(self):
        """Return the provider id, the prefix of its algorithms: ``oopgis``."""
        return "oopgis"

    def name(self):
        """Return the provider's short name as the toolbox shows it: ``oopgis``."""
        return "oopgis"

    def longName(self):  # noqa: N802
        """Return the provider's descriptive name."""
        return "oopgis (obstacle placement and Reset Disambiguation routing)"

    def icon(self):
        """Return the default Processing provider icon."""
        return QgsProcessingProvider.icon(self)

    def load(self):
        """Register the ``OOPGIS_COMMAND`` setting and load the algorithms."""
        config, setting = _config()
        if config is not None:
            config.settingIcons[self.name()] = self.icon()
            config.addSetting(
                setting(
                    self.name(),
                    SETTING,
                    "oopgis command (empty: found on PATH; the environment variable "
                    "OOPGIS_COMMAND takes precedence)",
                    shutil.which("oopgis") or "",
                    valuetype=setting.FILE,
                )
            )
            config.readSettings()
        self.refreshAlgorithms()
        return True

    def unload(self):
        """Remove the ``OOPGIS_COMMAND`` setting."""
        config, _ = _config()
        if config is not None:
            try:
                config.removeSetting(SETTING)
            except Exception:  # noqa: BLE001 (never registered)
                pass

    def loadAlgorithms(self):  # noqa: N802
        """Add the six algorithms: sampling, RD route, what-if, fit, compare and optimize."""
        from .compare_placements import ComparePlacements
        from .fit_obstacles import FitObstacles
        from .optimize_placement import OptimizePlacement
        from .rd_route import RdRoute
        from .sample_obstacles import SampleObstacles
        from .what_if import WhatIf

        for alg in (SampleObstacles(), RdRoute(), WhatIf(), FitObstacles(), ComparePlacements(),
                    OptimizePlacement()):  # fmt: skip
            self.addAlgorithm(alg)

    def versionInfo(self):  # noqa: N802
        """Return the version of the oopgis command (``oopgis --version``, asked once).

        QGIS logs it as ``oopgis version: ...`` before each run; the command's path shows in
        the command line the run logs.
        """
        return runner.version()
