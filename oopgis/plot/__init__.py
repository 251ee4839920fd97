"""Figures (matplotlib, off-screen): route maps, compare panels, what-if distributions, fields.

Route and obstacle maps live in :mod:`.maps`, placements side by side in :mod:`.compare`, a
what-if's cost distribution in :mod:`.whatif`, the map furniture (scale bar, north arrow, CRS
name, credit, km ticks) in :mod:`.cartography` and atomic saving in :mod:`.save`.
"""

from __future__ import annotations

from .cartography import GIDS
from .compare import plot_compare
from .maps import plot_obstacles, plot_traversal
from .save import FIGURE_SUFFIXES, save_figure, save_png
from .whatif import plot_reps

__all__ = [
    "FIGURE_SUFFIXES",
    "GIDS",
    "plot_compare",
    "plot_obstacles",
    "plot_reps",
    "plot_traversal",
    "save_figure",
    "save_png",
]
