"""The paper's lattice scenario (§2.2, §3.4): every value a keyword default, none a constant."""

from __future__ import annotations

from typing import Any

from .. import _validate
from ..errors import InvalidParameterError, WindowError
from ..obstacles import SensorModel
from ..sources.lattice import lattice
from ..window import Window
from .base import Scenario

__all__ = ["LatticeScenario", "paper_scenario"]


#: The paper's scenario is a :class:`~oopgis.scenarios.Scenario` on a lattice.
LatticeScenario = Scenario


def paper_scenario(
    *,
    size: int = 101,
    spacing: float = 1.0,
    source: tuple[float, float] = (50.0, 100.0),
    target: tuple[float, float] = (50.0, 1.0),
    window: tuple[float, float, float, float] | Window | None = None,
    radius: float = 4.5,
    cost: float = 5.0,
    sensor: SensorModel | None = None,
    penalty_factor: float = 0.5,
    crs: Any = None,
) -> Scenario:
    """Return the paper's lattice scenario (every value a default, none a constant).

    Parameters
    ----------
    size : int
        Grid points per side.
    spacing : float
        Grid spacing.
    source, target : tuple of float
        Endpoint coordinates; each must be a grid point.
    window : tuple or Window, optional
        Insertion window bounds ``(xmin, ymin, xmax, ymax)`` or any :class:`Window`; it must
        lie within the lattice's extent. Default: the middle 80 % of the extent on each axis
        (the paper's ``(10, 10, 90, 90)`` on the 101 x 101 unit lattice).
    radius, cost : float
        Obstacle radius and disambiguation cost.
    sensor : SensorModel, optional
        Sensor marks; default Beta(6, 2) for true and Beta(2, 6) for false obstacles.
    penalty_factor : float
        The ½ of eq. (2.1).
    crs : pyproj.CRS-like, optional
        Projected CRS for the lattice coordinates; default local.

    Returns
    -------
    Scenario
    """
    net = lattice(size, spacing=spacing, crs=crs)
    ends = []
    for name, (x, y) in (("source", source), ("target", target)):
        i, d = net.nearest_node(x, y)
        if d > 1e-9 * max(1.0, spacing):
            msg = f"{name} ({x}, {y}) is not a lattice point"
            raise InvalidParameterError(msg)
        ends.append(i)
    if window is None:
        xmin, ymin, xmax, ymax = net.bounds()
        dx, dy = 0.1 * (xmax - xmin), 0.1 * (ymax - ymin)
        window = (xmin + dx, ymin + dy, xmax - dx, ymax - dy)
    win = window if isinstance(window, Window) else Window.rectangle(*window, crs=net.crs)
    _check_inside(win, net.bounds(), spacing)
    radius = _validate.real("radius", radius, positive=True)
    cost = _validate.real("cost", cost, minimum=0.0)
    penalty_factor = _validate.real("penalty_factor", penalty_factor, minimum=0.0)
    return Scenario(
        network=net,
        source=ends[0],
        target=ends[1],
        window=win,
        radius=float(radius),
        cost=float(cost),
        sensor=sensor or SensorModel(),
        penalty_factor=float(penalty_factor),
    )


def _check_inside(win: Window, extent: tuple[float, float, float, float], spacing: float) -> None:
    """Raise WindowError unless the window lies within the lattice's extent."""
    xmin, ymin, xmax, ymax = win.bounds
    exmin, eymin, exmax, eymax = extent
    tol = 1e-9 * max(1.0, spacing)
    if xmin < exmin - tol or ymin < eymin - tol or xmax > exmax + tol or ymax > eymax + tol:
        msg = (
            f"window ({xmin:g}, {ymin:g}, {xmax:g}, {ymax:g}) does not lie within the lattice's "
            f"extent ({exmin:g}, {eymin:g}, {exmax:g}, {eymax:g})"
        )
        raise WindowError(msg)
