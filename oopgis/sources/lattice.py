"""The paper's discretised domain: an 8-adjacency integer lattice (a :class:`Network`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _validate
from ..errors import InvalidParameterError, NetworkError
from ..network import Network

__all__ = [
    "lattice",
]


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
