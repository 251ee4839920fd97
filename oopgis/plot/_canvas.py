"""Off-screen figures (Agg canvas, no pyplot) and their constrained layout."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure, SubFigure

__all__: list[str] = []


def _figure_and_axes(
    ax: Axes | None, figsize: tuple[float, float]
) -> tuple[Figure | SubFigure, Axes]:
    """Return ``ax``'s figure and ``ax``, or a new off-screen figure of ``figsize`` and its axes."""
    if ax is not None:
        return ax.figure, ax
    fig = _new_figure(figsize)
    return fig, fig.add_subplot()


def _new_figure(figsize: tuple[float, float]) -> Figure:
    """Return a new off-screen figure (Agg canvas, constrained layout; no pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _settle_layout(fig: Any) -> None:
    """Run the constrained layout once ahead of drawing.

    Equal-aspect map axes move when the layout runs; a layout that starts from where the
    previous one left them reserves the right margins on the first draw, so no axis label is
    cut off at the edge of the saved figure.
    """
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.execute(fig)
