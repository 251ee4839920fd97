"""Exceptions raised by oopgis for bad input; every one names the input and what is wrong."""

from __future__ import annotations


class OopgisError(ValueError):
    """Base class of every user-facing oopgis error."""


class InvalidParameterError(OopgisError):
    """A parameter has an invalid value (wrong sign, out of range, malformed)."""


class WindowError(OopgisError):
    """An insertion window is invalid, empty, degenerate or in an unusable CRS."""


class CRSError(OopgisError):
    """A coordinate reference system is missing, unknown or unsuitable (e.g. not metric)."""


class NetworkError(OopgisError):
    """A network is malformed, or a requested node is not in it."""


class ObstacleError(OopgisError):
    """An obstacle field is malformed (shapes, radii, marks or costs)."""


class OutputError(OopgisError):
    """An output file cannot be written where requested."""


class InputFileError(OopgisError):
    """An input file is missing, unreadable or lacks the expected layer or fields."""


class HardCoreError(OopgisError):
    """A hard-core (Strauss γ = 0) pattern could not be reached and ``strict=True`` was asked."""


class HardCoreWarning(UserWarning):
    """A hard-core pattern was returned with close pairs left (the window cannot be packed)."""


class DesignError(OopgisError):
    """A sweep design is invalid: unknown pattern or key, missing field, bad value, empty grid."""


class SourceUnavailableError(OopgisError):
    """An online data source (OpenStreetMap's Overpass or Nominatim) cannot be reached."""


class AnalysisError(OopgisError):
    """Results cannot be analysed: not a sweep, no rows, or no predictors a model needs."""
