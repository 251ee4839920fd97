"""The plugin object: registers the oopgis Processing provider."""

from qgis.core import QgsApplication

from .provider import OopgisProvider


class OopgisPlugin:
    """Registers :class:`OopgisProvider` (also headless, through ``initProcessing``)."""

    def __init__(self, iface):
        self.iface = iface
        self.provider = None

    def initProcessing(self):  # noqa: N802
        if self.provider is None:
            self.provider = OopgisProvider()
            QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self):  # noqa: N802
        self.initProcessing()

    def unload(self):
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
