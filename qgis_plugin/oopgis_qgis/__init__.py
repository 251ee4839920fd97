"""oopgis QGIS plugin: a Processing provider that runs the ``oopgis`` command out of process."""


def classFactory(iface):  # noqa: N802 (QGIS plugin entry point)
    """QGIS plugin entry point."""
    from .plugin import OopgisPlugin

    return OopgisPlugin(iface)
