"""The paper's discretised domain: an 8-adjacency integer lattice and its default scenario."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _validate
from ..errors import InvalidParameterError, NetworkError
from ..network import Network
from ..obstacles import SensorModel
from ..scenario import Scenario
from ..window import Window


def lattice(
    nx: int = 101,
    ny: int | None = None,
    *,
    spacing: float = 1.0,
    origin: tuple[float, float] = (0.0, 0.0),
    diagonal: bool = True,
    crs: Any = None,
) -> Network:
    """Build a rectangular lattice network (paper §2.2).

    Node ``(i, j)`` (column ``i``, row ``j``) sits at ``origin + spacing * (i, j)`` and has index
    ``j * nx + i``. Edges join horizontal and vertical neighbours (length ``spacing``) and, with
    ``diagonal``, the diagonal ones (length ``spacing * √2``): 8-adjacency.

    Parameters
    ----------
    nx, ny : int
        Number of columns and rows; ``ny`` defaults to ``nx``. The paper uses 101 × 101.
    spacing : float
        Distance between neighbouring grid points (metres).
    origin : tuple of float
        Coordinates of node ``(0, 0)``.
    diagonal : bool
        Include diagonal edges (8-adjacency); False gives 4-adjacency.
    crs : pyproj.CRS-like, optional
        Projected CRS to place the lattice in; default a local Cartesian frame.

    Returns
    -------
    Network
    """
    ny = nx if ny is None else ny
    for name, v in (("nx", nx), ("ny", ny)):
        try:
            ok = _validate.count(name, v) >= 1
        except InvalidParameterError:
            ok = False
        if not ok:
            msg = f"{name} must be a positive integer, got {v!r}"
            raise NetworkError(msg)
    nx, ny = int(nx), int(ny)
    if nx * ny > 50_000_000:
        msg = f"lattice of {nx} x {ny} nodes is too large"
        raise NetworkError(msg)
    spacing = _validate.real("spacing", spacing, positive=True, error=NetworkError)
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny))
    xy = np.column_stack([ii.ravel(), jj.ravel()]).astype(np.float64) * spacing
    xy += np.asarray(origin, dtype=np.float64)
    idx = np.arange(nx * ny).reshape(ny, nx)
    parts = [
        np.column_stack([idx[:, :-1].ravel(), idx[:, 1:].ravel()]),  # east
        np.column_stack([idx[:-1, :].ravel(), idx[1:, :].ravel()]),  # north
    ]
    lengths = [np.full(len(parts[0]), spacing), np.full(len(parts[1]), spacing)]
    if diagonal:
        parts.append(np.column_stack([idx[:-1, :-1].ravel(), idx[1:, 1:].ravel()]))  # north-east
        parts.append(np.column_stack([idx[:-1, 1:].ravel(), idx[1:, :-1].ravel()]))  # north-west
        d = spacing * np.sqrt(2.0)
        lengths += [np.full(len(parts[2]), d), np.full(len(parts[3]), d)]
    return Network.from_arrays(
        xy,
        np.concatenate(parts).astype(np.int64),
        length=np.concatenate(lengths),
        crs=crs,
        heuristic="octile" if diagonal else "euclidean",
        spacing=spacing,
        name=f"lattice {nx}x{ny}",
        grid=(nx, ny, bool(diagonal)),
    )


#: The paper's scenario is a :class:`~oopgis.scenario.Scenario` on a lattice.
LatticeScenario = Scenario


def paper_scenario(
    *,
    size: int = 101,
    spacing: float = 1.0,
    source: tuple[float, float] = (50.0, 100.0),
    target: tuple[float, float] = (50.0, 1.0),
    window: tuple[float, float, float, float] | Window = (10.0, 10.0, 90.0, 90.0),
    radius: float = 4.5,
    cost: float = 5.0,
    sensor: SensorModel | None = None,
    penalty_factor: float = 0.5,
    crs: Any = None,
) -> Scenario:
    """The paper's lattice scenario (every value a default, none a constant).

    Parameters
    ----------
    size : int
        Grid points per side.
    spacing : float
        Grid spacing.
    source, target : tuple of float
        Endpoint coordinates; each must be a grid point.
    window : tuple or Window
        Insertion window bounds ``(xmin, ymin, xmax, ymax)`` or any :class:`Window`.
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
    win = window if isinstance(window, Window) else Window.rectangle(*window, crs=net.crs)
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
