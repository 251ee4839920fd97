"""Saving figures atomically: PNG, SVG or PDF by the file's suffix."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._files import atomic_path, check_writable
from ..errors import InvalidParameterError, OutputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["FIGURE_SUFFIXES", "save_figure", "save_png"]


#: File suffixes :func:`save_figure` writes (the format follows the suffix).
FIGURE_SUFFIXES = (".png", ".svg", ".pdf")


def save_figure(fig: Figure, path: str | os.PathLike, *, dpi: int = 150) -> Path:
    """Save a figure as PNG, SVG or PDF by the file's suffix, atomically.

    The figure is written to a temporary file in the same directory, then renamed; a failure
    leaves any existing file as it was and no partial file.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (e.g. from :func:`~oopgis.plot.maps.plot_traversal`).
    path : str or os.PathLike
        Output file ending in ``.png``, ``.svg`` or ``.pdf`` (:data:`FIGURE_SUFFIXES`); an
        existing file is replaced.
    dpi : int
        Resolution in dots per inch (of the whole PNG; of the rasterized network context in
        SVG and PDF).

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        When ``path`` has another suffix, its directory is missing or not writable, or saving
        fails; no partial file is left.
    oopgis.errors.InvalidParameterError
        When ``dpi`` is not a positive number.
    """
    return _save(fig, path, FIGURE_SUFFIXES, dpi)


def save_png(fig: Figure, path: str | os.PathLike, *, dpi: int = 150) -> Path:
    """Save a figure as PNG, atomically (temporary file in the same directory, then rename).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (e.g. from :func:`~oopgis.plot.maps.plot_traversal`).
    path : str or os.PathLike
        Output ``.png`` file; an existing file is replaced (:func:`save_figure` also writes
        SVG and PDF).
    dpi : int
        Resolution in dots per inch.

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        When ``path`` does not end in ``.png``, its directory is missing or not writable, or
        saving fails; no partial file is left.
    oopgis.errors.InvalidParameterError
        When ``dpi`` is not a positive number.
    """
    return _save(fig, path, (".png",), dpi)


def _save(fig: Figure, path: str | os.PathLike, suffixes: Sequence[str], dpi: float) -> Path:
    """Check ``dpi`` and ``path``, then write ``fig`` in the suffix's format atomically."""
    if isinstance(dpi, bool) or not (
        isinstance(dpi, (int, float)) and np.isfinite(dpi) and dpi > 0
    ):
        msg = f"dpi must be a positive number, got {dpi!r}"
        raise InvalidParameterError(msg)
    dest = check_writable(path, suffixes=suffixes)
    fmt = dest.suffix.lower().lstrip(".")
    with atomic_path(dest) as tmp:
        try:
            with open(tmp, "wb") as fh:
                fig.savefig(fh, format=fmt, dpi=dpi)
        except OSError as exc:
            msg = f"cannot write {fmt.upper()} {str(dest)!r}: {exc}"
            raise OutputError(msg) from exc
    return dest
