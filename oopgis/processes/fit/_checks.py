"""The checks every fit shares: a simple pattern of points inside its window, a level."""

from __future__ import annotations

from typing import Any

import numpy as np

from ... import _validate
from ...errors import InvalidParameterError, WindowError
from ...summaries import as_points
from ...window import Window

__all__ = []


def _pattern(points: Any, window: Window) -> np.ndarray:
    """Coordinates of at least 3 points, all inside ``window``, or raise."""
    if not isinstance(window, Window):
        msg = f"window must be an oopgis Window, got {type(window).__name__}"
        raise WindowError(msg)
    xy = as_points(points, window)
    if len(xy) < 3:
        msg = f"a pattern needs at least 3 points to be fitted, got {len(xy)}"
        raise InvalidParameterError(msg)
    repeated = duplicated_points(xy)
    if repeated:
        msg = (
            f"{repeated} of the {len(xy)} points repeat another point's coordinates; the models "
            "are fitted to simple patterns (no two points at one place): remove the duplicates "
            "(keep one point per location) and fit again"
        )
        raise InvalidParameterError(msg)
    return xy


def duplicated_points(xy: np.ndarray) -> int:
    """Count the points that repeat the coordinates of an earlier point (exactly).

    A Strauss fit is undefined on them: a pair at distance 0 is close at every radius, no
    process with ``γ < 1`` makes one, and the pseudo-likelihood's variance is singular.
    spatstat warns (``ppp``: "data contain duplicated points") and fits on; oopgis refuses.

    Parameters
    ----------
    xy : numpy.ndarray
        ``(n, 2)`` coordinates.

    Returns
    -------
    int
        ``n`` minus the number of distinct locations.
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    return len(xy) - len(np.unique(xy + 0.0, axis=0))  # + 0.0: -0.0 and 0.0 are one place


def _level(level: float) -> float:
    level = _validate.real("level", level, positive=True)
    if not level < 1:
        msg = f"level must lie in (0, 1), got {level!r}"
        raise InvalidParameterError(msg)
    return level
