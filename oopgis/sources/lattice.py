"""The paper's discretised domain: an 8-adjacency integer lattice (a :class:`Network`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _validate
from .._memory import check_memory
from ..errors import InvalidParameterError, NetworkError
from ..network import Network

__all__ = [
    "lattice",
    "lattice_memory",
]

# Peak bytes per node of building an 8-adjacency lattice and routing RD on it, rounded up:
# measured 710-810 B per node with `oopgis route --size 501/1001`, about 1 kB with 1,000
# disks on 501 x 501 (benchmarks/bench_scale.py), 6.7 GiB in all at --size 3000.
# 4-adjacency has half the edges.
_BYTES_PER_NODE = {True: 1000, False: 600}
_BASE_BYTES = 350 * 2**20  # the interpreter, numpy, numba, geopandas and the kernels


def lattice_memory(nx: int, ny: int | None = None, *, diagonal: bool = True) -> int:
    """Estimate the peak memory (bytes) of building an ``nx`` x ``ny`` lattice and routing on it.

    Parameters
    ----------
    nx, ny : int
        Columns and rows (``ny`` defaults to ``nx``).
    diagonal : bool
        8-adjacency (else 4).

    Returns
    -------
    int
        Bytes, including the process's own baseline (about 300 MiB).
    """
    ny = nx if ny is None else ny
    return _BASE_BYTES + _BYTES_PER_NODE[bool(diagonal)] * int(nx) * int(ny)


def lattice(
    nx: int = 101,
    ny: int | None = None,
    *,
    spacing: float = 1.0,
    origin: tuple[float, float] = (0.0, 0.0),
    diagonal: bool = True,
    crs: Any = None,
    max_memory: int | None = None,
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
    max_memory : int, optional
        Memory limit in bytes for building and routing on the lattice (estimated by
        :func:`lattice_memory` before anything is allocated); default
        ``$OOPGIS_MAX_MEMORY`` or half the physical memory.

    Returns
    -------
    Network

    Raises
    ------
    oopgis.errors.NetworkError
        Non-positive sizes or spacing, non-finite origin.
    oopgis.errors.MemoryLimitError
        The estimate exceeds the memory limit (a 3000 x 3000 lattice needs about 8.7 GiB).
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
    check_memory(
        f"a {nx} x {ny} lattice", lattice_memory(nx, ny, diagonal=diagonal), limit=max_memory
    )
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
