"""The plugin object: registers the oopgis Processing provider."""

from qgis.core import QgsApplication

from .provider import OopgisProvider


class OopgisPlugin:
    """Registers :class:`OopgisProvider` (also headless, through ``initProcessing``)."""

    def __init__(self, iface):
        self.iface = iface
        self.provider = None

    def initProcessing(self):  # noqa: N802
        """Register the oopgis provider with QGIS's Processing registry (once)."""
        if self.provider is None:
            self.provider = OopgisProvider()
            QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self):  # noqa: N802
        """Register the provider: the plugin adds no menus or toolbars of its own."""
        self.initProcessing()

    def unload(self):
        """Remove the provider from the Processing registry."""
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
