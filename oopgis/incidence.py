"""Disk–edge incidence: which closed obstacle disks meet which network edges, and where.

Three paths give identical sets: an analytic path for the lattice, a compiled grid scan for
straight edges, and a shapely STRtree (built once per network) for curved edges. The compiled
kernels are public here because the policies call them directly.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ._kernels import kernel
from .errors import InvalidParameterError
from .network import Network
from .obstacles import ObstacleField

#: The compiled entry points (``oopgis._kernels``): ahead-of-time built, else numba.
entry_distance = kernel("entry_distance")
grid_incidence = kernel("grid_incidence")
lattice_capacity = kernel("lattice_capacity")
lattice_incidence = kernel("lattice_incidence")
lattice_pairs = kernel("lattice_pairs")
_assemble_k = kernel("assemble")
_polyline_hits = kernel("polyline_hits")

__all__ = [
    "Incidence",
    "edge_coords",
    "edge_grid",
    "edge_tree",
    "entry_distance",
    "grid_incidence",
    "incidence",
    "lattice_capacity",
    "lattice_incidence",
    "lattice_pairs",
]


@dataclass(frozen=True, eq=False)
class Incidence:
    """Which closed disks meet which edges.

    Edge-major CSR: the obstacles meeting edge ``e`` are ``obstacle[edge_ptr[e]:edge_ptr[e+1]]``
    in ascending id. ``obs_ptr``/``obs_edge`` is the obstacle-major transpose (edge order within
    an obstacle unspecified). Entry distances are computed on demand (:meth:`entry_distances`),
    since a traversal needs them only for the few edges where it disambiguates.
    """

    n_edges: int
    n_obstacles: int
    edge_ptr: np.ndarray
    obstacle: np.ndarray
    obs_ptr: np.ndarray
    obs_edge: np.ndarray

    @property
    def nnz(self) -> int:
        """Number of (edge, disk) pairs that meet."""
        return len(self.obstacle)

    @property
    def matrix(self):
        """Boolean ``scipy.sparse.csr_matrix`` of shape ``(n_edges, n_obstacles)``."""
        from scipy import sparse

        data = np.ones(self.nnz, dtype=bool)
        return sparse.csr_matrix(
            (data, self.obstacle, self.edge_ptr), shape=(self.n_edges, self.n_obstacles)
        )

    def pairs(self) -> np.ndarray:
        """``(nnz, 2)`` array of (edge, obstacle) pairs, edge-major, ascending."""
        edge = np.repeat(np.arange(self.n_edges), np.diff(self.edge_ptr))
        return np.column_stack([edge, self.obstacle])

    def entry_distances(self, network: Network, field: ObstacleField):
        """Return, per pair (edge-major order), the entry distances from both ends.

        The distances along the edge from ``edges[e, 0]`` and from ``edges[e, 1]`` to the
        first point of the disk (0 when that end is inside it).
        """
        coords, offsets = edge_coords(network)
        pairs = self.pairs()
        ea = np.empty(self.nnz)
        eb = np.empty(self.nnz)
        for q, (e, o) in enumerate(pairs):
            c = field.centers[o]
            r2 = field.radius[o] ** 2
            ea[q] = entry_distance(coords, offsets, e, False, c[0], c[1], r2)
            eb[q] = entry_distance(coords, offsets, e, True, c[0], c[1], r2)
        return ea, eb

    @classmethod
    def from_pairs(
        cls, n_edges: int, n_obstacles: int, edge: np.ndarray, obstacle: np.ndarray
    ) -> Incidence:
        """Assemble from (edge, obstacle) pairs listed in ascending obstacle order."""
        edge = np.ascontiguousarray(edge, dtype=np.int64)
        obstacle = np.ascontiguousarray(obstacle, dtype=np.int64)
        if len(obstacle) > 1 and np.any(np.diff(obstacle) < 0):
            order = np.argsort(obstacle, kind="stable")
            edge, obstacle = edge[order], obstacle[order]
        edge_ptr, obs_sorted, obs_ptr = _assemble_k(n_edges, n_obstacles, edge, obstacle)
        return cls(n_edges, n_obstacles, edge_ptr, obs_sorted, obs_ptr, edge)


def edge_coords(network: Network) -> tuple[np.ndarray, np.ndarray]:
    """Flattened edge polylines (oriented ``edges[:, 0]`` → ``edges[:, 1]``) and offsets."""
    cached = network.workspace.get("edge_coords")
    if cached is None:
        if network.straight:
            coords = np.empty((2 * network.n_edges, 2))
            coords[0::2] = network.xy[network.edges[:, 0]]
            coords[1::2] = network.xy[network.edges[:, 1]]
            offsets = np.arange(0, 2 * network.n_edges + 1, 2, dtype=np.int64)
        else:
            import shapely

            coords, index = shapely.get_coordinates(network.geometry, return_index=True)
            offsets = np.zeros(network.n_edges + 1, dtype=np.int64)
            np.cumsum(np.bincount(index, minlength=network.n_edges), out=offsets[1:])
        cached = (np.ascontiguousarray(coords, dtype=np.float64), offsets)
        network.workspace["edge_coords"] = cached
    return cached


def edge_grid(network: Network) -> tuple:
    """Uniform grid of straight-edge midpoints (cell = the longest edge), cached on the network.

    The endpoints' connectors (:attr:`Network.connector`) are left out: no disk acts on them.
    """
    cached = network.workspace.get("edge_grid")
    if cached is not None:
        return cached
    xy = network.xy
    kept = _obstacle_edges(network)
    a = xy[network.edges[kept, 0]]
    b = xy[network.edges[kept, 1]]
    d = b - a
    ll = (d * d).sum(axis=1)
    seglen = np.sqrt(ll)
    h = float(seglen.max()) if len(seglen) and seglen.max() > 0 else 1.0
    mid = 0.5 * (a + b)
    lo = mid.min(axis=0) if len(mid) else np.zeros(2)
    x0, y0 = float(lo[0]) - 1e-9, float(lo[1]) - 1e-9
    span = mid.max(axis=0) - (x0, y0) if len(mid) else np.ones(2)
    ncx, ncy = (np.floor(span / h).astype(np.int64) + 1).tolist()
    ci = np.minimum(((mid[:, 0] - x0) // h).astype(np.int64), ncx - 1)
    cj = np.minimum(((mid[:, 1] - y0) // h).astype(np.int64), ncy - 1)
    cell = cj * ncx + ci
    order = np.argsort(cell, kind="stable").astype(np.int64)
    edge_ids = np.ascontiguousarray(kept[order])
    cell_ptr = np.zeros(ncx * ncy + 1, dtype=np.int64)
    np.cumsum(np.bincount(cell, minlength=ncx * ncy), out=cell_ptr[1:])

    def c(v):
        return np.ascontiguousarray(v[order])

    grid = (
        c(a[:, 0]),
        c(a[:, 1]),
        c(d[:, 0]),
        c(d[:, 1]),
        c(ll),
        c(mid[:, 0]),
        c(mid[:, 1]),
        c(seglen / 2),
        cell_ptr,
        edge_ids,
        x0,
        y0,
        h,
        ncx,
        ncy,
        h / 2,
    )
    network.workspace["edge_grid"] = grid
    return grid


def _obstacle_edges(network: Network) -> np.ndarray:
    """Return the ids of the edges obstacles act on: all but the endpoints' connectors."""
    if network.connector is None:
        return np.arange(network.n_edges, dtype=np.int64)
    return np.flatnonzero(~network.connector).astype(np.int64)


def edge_tree(network: Network) -> Any:
    """Return the shapely STRtree of the network's edge geometries (built once, cached)."""
    return network.edge_tree()


def incidence(network: Network, field: ObstacleField, *, method: str = "auto") -> Incidence:
    """Disk–edge incidence: which closed disks meet which edges.

    A disk ``D(x)`` meets edge ``e`` when the squared distance from its centre to the edge's
    geometry (any of its straight pieces) is at most ``r(x)²``. The endpoints' connectors
    (:attr:`Network.connector`) are off the network: no disk meets them.

    Parameters
    ----------
    network : Network
        The network; its spatial indexes are built once and cached on it.
    field : ObstacleField
        The obstacles.
    method : {"auto", "lattice", "grid", "strtree"}
        ``"lattice"``: analytic candidates on :func:`~oopgis.sources.lattice` networks;
        ``"grid"``: compiled scan of a uniform grid of straight edges (fast path);
        ``"strtree"``: shapely STRtree candidates, then the same exact test on each piece of the
        real edge geometry (general path). ``"auto"`` picks the grid for straight-edge
        networks (``"lattice"`` for lattices). All give identical incidence where they apply.

    Returns
    -------
    Incidence
    """
    if method == "auto":
        if network.grid is not None and network.straight:
            method = "lattice"
        else:
            method = "grid" if network.straight else "strtree"
    k = len(field)
    centers = np.ascontiguousarray(field.centers, dtype=np.float64)
    radius = np.ascontiguousarray(field.radius, dtype=np.float64)
    empty = k == 0 or network.n_edges == 0
    if method == "lattice":
        if network.grid is None or not network.straight:
            msg = "the lattice incidence path needs a network built by oopgis.lattice()"
            raise InvalidParameterError(msg)
        if empty:
            e = o = np.zeros(0, np.int64)
        else:
            nx_, ny_, diag = network.grid
            e, o = lattice_incidence(network.xy, nx_, ny_, diag, network.spacing, centers, radius)
    elif method == "grid":
        if not network.straight:
            msg = "the grid incidence path needs straight edges; use method='strtree'"
            raise InvalidParameterError(msg)
        if empty:
            e = o = np.zeros(0, np.int64)
        else:
            e, o = grid_incidence(*edge_grid(network), centers, radius)
    elif method == "strtree":
        if empty:
            e = o = np.zeros(0, np.int64)
        else:
            import shapely

            tree = edge_tree(network)
            coords, offsets = edge_coords(network)
            # the tree only prunes (slightly inflated); the exact test below decides
            o, e = tree.query(
                shapely.points(centers), predicate="dwithin", distance=radius * (1 + 1e-9) + 1e-9
            )
            o = o.astype(np.int64)
            e = e.astype(np.int64)
            hit = _polyline_hits(coords, offsets, e, o, centers, radius)
            e, o = e[hit], o[hit]
    else:
        msg = f"incidence method must be auto, lattice, grid or strtree, got {method!r}"
        raise InvalidParameterError(msg)
    if network.connector is not None and len(e):
        off = network.connector[e]  # the grid path leaves them out already
        e, o = e[~off], o[~off]
    return Incidence.from_pairs(network.n_edges, k, e, o)
