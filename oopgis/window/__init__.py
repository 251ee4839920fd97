"""Insertion windows (validated polygons with a projected CRS) and line supports on a network.

:class:`Window` (the spatstat ``owin`` analogue) lives in :mod:`.polygon`, :class:`LineSupport`
(obstacle centres on the network's edges) and :func:`measure` in :mod:`.support`.
"""

from __future__ import annotations

from .polygon import Window, reproject
from .support import LineSupport, measure

__all__ = ["LineSupport", "Window", "measure", "reproject"]
