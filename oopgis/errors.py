"""Exceptions and warnings raised by oopgis; every error names the input and what is wrong.

The hierarchy is rooted at :class:`OopgisError` (an :class:`Exception`); each class also
derives from the built-in exception that fits it, :class:`ValueError` for bad values,
:class:`OSError` for files, folders and services and :class:`ImportError` for an optional
dependency that is not installed, so ``except ValueError`` keeps working.
"""

from __future__ import annotations

__all__ = [
    "AnalysisError",
    "CRSError",
    "DesignError",
    "ExecutionError",
    "HardCoreError",
    "HardCoreWarning",
    "InputFileError",
    "InvalidParameterError",
    "MemoryLimitError",
    "MissingDependencyError",
    "NetworkError",
    "ObstacleError",
    "OopgisError",
    "OopgisWarning",
    "OutputError",
    "SourceUnavailableError",
    "WindowError",
]


class OopgisError(Exception):
    """Base class of every oopgis error (the CLI prints these in one line and exits 2)."""


class InvalidParameterError(OopgisError, ValueError):
    """A parameter has an invalid value (wrong sign, out of range, malformed)."""


class WindowError(OopgisError, ValueError):
    """An insertion window is invalid, empty, degenerate or in an unusable CRS."""


class CRSError(OopgisError, ValueError):
    """A coordinate reference system is missing, unknown or unsuitable (e.g. not metric)."""


class NetworkError(OopgisError, ValueError):
    """A network is malformed, or a requested node is not in it."""


class ObstacleError(OopgisError, ValueError):
    """An obstacle field is malformed (shapes, radii, marks or costs)."""


class HardCoreError(OopgisError, ValueError):
    """A hard-core (Strauss γ = 0) pattern could not be reached and ``strict=True`` was asked."""


class DesignError(OopgisError, ValueError):
    """A sweep design is invalid: unknown pattern or key, missing field, bad value, empty grid."""


class AnalysisError(OopgisError, ValueError):
    """Results cannot be analysed: not a sweep, no rows, or no predictors a model needs."""


class OutputError(OopgisError, OSError):
    """An output file or folder cannot be written where requested."""


class InputFileError(OopgisError, OSError):
    """An input file is missing, unreadable or lacks the expected layer or fields."""


class SourceUnavailableError(OopgisError, OSError):
    """An online data source (OpenStreetMap's Overpass or Nominatim) cannot be reached."""


class ExecutionError(OopgisError, OSError):
    """A computation could not finish: worker processes keep dying, a scheduler is lost."""


class MemoryLimitError(OopgisError, ValueError):
    """A request would need more memory than the limit allows (estimated before any work)."""


class MissingDependencyError(OopgisError, ImportError):
    """An optional dependency a feature needs is not installed (the message names the extra).

    Parameters
    ----------
    message : str
        The one line the CLI prints, e.g. ``"the HTML map (--html) needs folium: pip install
        'oopgis[web]'"``.
    package : str, optional
        The distribution to install (``"folium"``, ``"scikit-learn"``).
    extra : str, optional
        The oopgis extra that installs it (``"web"``).
    module : str, optional
        The module that could not be imported (:attr:`ImportError.name`).
    """

    def __init__(
        self, message: str, *, package: str = "", extra: str = "", module: str | None = None
    ) -> None:
        super().__init__(message, name=module)
        self.package = package
        self.extra = extra


class OopgisWarning(UserWarning):
    """Base class of oopgis warnings."""


class HardCoreWarning(OopgisWarning):
    """A hard-core pattern was returned with close pairs left (the window cannot be packed)."""
