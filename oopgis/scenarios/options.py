"""Option objects of real-network scenarios: the insertion window (a plain frozen dataclass)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..window import Window

__all__ = ["WindowOptions"]


@dataclass(frozen=True)
class WindowOptions:
    """The insertion window of :func:`oopgis.scenarios.real_scenario`.

    The window is the first given of ``window``, ``window_file``, ``path_buffer`` and
    ``factor``; default the network's whole extent. It must meet the network. The values are
    checked when the scenario is built, in the order :func:`real_scenario` always used.

    Attributes
    ----------
    window : Window, optional
        A window in the network CRS.
    window_file : str or pathlib.Path, optional
        A vector file's polygons (any CRS, reprojected).
    make_valid : bool
        Repair invalid polygons of ``window_file`` (default: refuse them with the GEOS reason).
    factor : float, optional
        The network's extent scaled by this factor (default 1).
    path_buffer : float, optional
        The obstacle-free shortest path between the endpoints (connectors included), buffered
        by this many metres.
    on_network : bool
        Obstacle centres on the network lines inside the window (a
        :class:`~oopgis.window.LineSupport`) instead of anywhere in it.
    keep_clear : float, optional
        Remove the disks of this radius (metres) around both endpoints from the window, so no
        obstacle sits on top of the source or the target. ``keep_clear >= radius`` keeps every
        disk off them. The disks are centred where the endpoints meet the network: their
        projections (edge snaps) or nodes.
    """

    window: Window | None = None
    window_file: str | Path | None = None
    make_valid: bool = False
    factor: float | None = None
    path_buffer: float | None = None
    on_network: bool = False
    keep_clear: float | None = None
