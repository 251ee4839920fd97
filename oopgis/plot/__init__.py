"""Figures (matplotlib, off-screen): route maps, compare panels, what-if distributions, fields."""

from __future__ import annotations

from .maps import (
    FIGURE_SUFFIXES,
    GIDS,
    plot_compare,
    plot_obstacles,
    plot_reps,
    plot_traversal,
    save_figure,
    save_png,
)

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
