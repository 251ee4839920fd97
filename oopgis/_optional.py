"""Optional dependencies: import one where a feature needs it, or say which extra installs it.

The core install (``pip install oopgis``) routes on the lattice and on line layers and writes
GeoPackages and figures; OpenStreetMap, rasters, HTML maps, the placement search, the analysis
models, the map scale bar and the dask backend each need an extra (``pyproject.toml``). Every
lazy import of those packages goes through :func:`require`, so a missing one is a
:class:`~oopgis.errors.MissingDependencyError` whose one line names the feature, the package
and the extra (the CLI prints it as ``oopgis: error: ...`` and exits 2).
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType

from .errors import MissingDependencyError

__all__ = ["EXTRAS", "require", "require_installed"]

#: The extra that installs each optional top-level module, and its distribution's name.
EXTRAS: dict[str, tuple[str, str]] = {
    "osmnx": ("osm", "osmnx"),
    "osmium": ("osm", "osmium"),
    "rasterio": ("raster", "rasterio"),
    "matplotlib_scalebar": ("plot", "matplotlib-scalebar"),
    "folium": ("web", "folium"),
    "optuna": ("optimize", "optuna"),
    "cmaes": ("optimize", "cmaes"),
    "statsmodels": ("analysis", "statsmodels"),
    "sklearn": ("analysis", "scikit-learn"),
    "distributed": ("dask", "dask[distributed]"),
}


def _error(
    module: str, extra: str, feature: str, cause: ImportError | None
) -> MissingDependencyError:
    top = module.partition(".")[0]
    package = EXTRAS.get(top, (extra, top))[1]
    missing = None if cause is None else cause.name
    if missing is None or missing == top or missing.startswith(f"{top}."):
        what = package
    else:  # the package is there but one of its own dependencies is not
        what = f"{package}, which cannot be imported (no module {missing!r})"
    msg = f"{feature} needs {what}: pip install 'oopgis[{extra}]'"
    return MissingDependencyError(msg, package=package, extra=extra, module=module)


def require(module: str, *, extra: str, feature: str) -> ModuleType:
    """Import an optional module, or raise the one-line error naming the extra to install.

    Parameters
    ----------
    module : str
        The module to import, a top-level package of :data:`EXTRAS` or one of its
        submodules (``"optuna.trial"``).
    extra : str
        The oopgis extra that installs it (``"web"``), the one :data:`EXTRAS` lists.
    feature : str
        What needs it, as the user asked for it: ``"the HTML map (--html)"``.

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingDependencyError
        When the module (or a module it imports) is not installed: ``"the HTML map (--html)
        needs folium: pip install 'oopgis[web]'"``.
    """
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise _error(module, extra, feature, exc) from exc


def require_installed(module: str, *, extra: str, feature: str) -> None:
    """Check that an optional module is installed without importing it (a check before work).

    Parameters
    ----------
    module : str
        The top-level module (``"distributed"``).
    extra : str
        The oopgis extra that installs it.
    feature : str
        What needs it (see :func:`require`).

    Raises
    ------
    MissingDependencyError
        When the module is not installed.
    """
    try:
        found = importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):  # a finder refusing it; a module left half-imported
        found = False
    if not found:
        raise _error(module, extra, feature, None)
