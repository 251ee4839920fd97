"""Reset Disambiguation (RD) and its baselines, compiled with numba.

Shortest paths are A* searches (octile heuristic on square 8-adjacency lattices, Euclidean
elsewhere, both admissible because ``w(e) >= ℓ(e)``). **Tie-break rule** (documented, and the
same on every machine): the open list is a binary heap ordered by ``(f = g + h, node index)``;
a node's tentative distance and predecessor change only on a strict decrease; neighbours are
scanned in ascending node index. Among equal-weight paths this picks one deterministically, so
a seed reproduces a traversal bit for bit whatever the backend.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _validate
from .._kernels import kernel as _compiled
from ..errors import InvalidParameterError, NetworkError, ObstacleError
from ..incidence import Incidence, edge_coords, edge_grid, incidence, lattice_capacity
from ..network import Network
from ..obstacles import ObstacleField
from .base import REACHED, UNREACHABLE, Traversal

__all__ = [
    "DISAMBIGUATE_AT",
    "PENALTY_MODES",
    "LatticeRD",
    "clairvoyant",
    "optimistic",
    "reset_disambiguation",
]


_HEUR = {"none": 0, "euclidean": 1, "octile": 2}
# the compiled RD (oopgis._kernels.rd): ahead-of-time built, else numba
_rd_lattice = _compiled("rd_lattice")
_rd_lattice_summary = _compiled("rd_lattice_summary")
_rd_grid = _compiled("rd_grid")
_rd_kernel = _compiled("rd_kernel")
#: ``penalty_mode`` values and their kernel codes (see :func:`reset_disambiguation`).
PENALTY_MODES = {"edge": 0, "crossing": 1}
#: ``disambiguate_at`` values and their kernel flags (see :func:`reset_disambiguation`).
DISAMBIGUATE_AT = {"vertex": False, "contact": True}


# -- Python API -----------------------------------------------------------------------------------
def _edge_tails(network: Network) -> np.ndarray:
    eu = network.workspace.get("edge_tails")
    if eu is None:
        eu = np.ascontiguousarray(network.edges[:, 0])
        network.workspace["edge_tails"] = eu
    return eu


def _workspace(network: Network) -> tuple[np.ndarray, ...]:
    """Return the network's RD work arrays, allocated once and reset by each compiled call.

    Allocating them per call made the speed depend on the call history: glibc serves these
    sizes (hundreds of kB) by mmap or from the heap depending on its dynamic threshold, which
    earlier calls move (``benchmarks/RESULTS.md``, "RD kernel"). Sharing is safe: the
    kernels hold the GIL (no ``nogil``), so two threads never run in the same workspace.
    """
    ws = network.workspace.get("rd_workspace")
    if ws is None:
        n, ne = network.n_nodes, network.n_edges
        f8, i8 = np.float64, np.int64
        # acc, unres, w, head (edges); hv, g, pred, pred_e, stamp, hk, hn, pos (nodes); meta
        edge = (np.zeros(ne, f8), np.zeros(ne, np.int32), np.empty(ne, f8), np.empty(ne, i8))
        ix = _index_dtype(network)  # node and edge ids: 4 bytes when they fit
        kinds = (f8, f8, ix, ix, i8, f8, ix, ix)
        ws = (*edge, *(np.empty(n, k) for k in kinds), np.array([0, -1, -1], i8))
        network.workspace["rd_workspace"] = ws
    return ws


def _index_dtype(network: Network) -> type:
    """``int32`` for the searches' node and edge ids when every id fits, else ``int64``."""
    small = max(network.n_nodes, network.n_edges, len(network.indices)) < 2**31 - 1
    return np.int32 if small else np.int64


def _csr(network: Network) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the adjacency (``indptr``, ``indices``, ``adj_edge``) as :func:`_index_dtype` ids.

    The A* search reads these at every relaxation; 4-byte ids halve the memory it streams
    (faster, the same paths: ``benchmarks/RESULTS.md``).
    """
    csr = network.workspace.get("rd_csr")
    if csr is None:
        ix = _index_dtype(network)
        csr = tuple(np.ascontiguousarray(a, dtype=ix)
                    for a in (network.indptr, network.indices, network.adj_edge))  # fmt: skip
        network.workspace["rd_csr"] = csr
    return csr


def _pair_buffers(network: Network, size: int) -> tuple[np.ndarray, np.ndarray]:
    """Return the network's (edge, disk) pair buffers, at least ``size`` long (grown by 2x)."""
    bufs = network.workspace.get("rd_pairs")
    if bufs is None or len(bufs[0]) < size:
        n = max(size, 2 * len(bufs[0])) if bufs is not None else size
        # edge ids as the search's (4 bytes when they fit), disk ids (< MAX_OBSTACLES) in 4
        bufs = (np.empty(n, _index_dtype(network)), np.empty(n, np.int32))
        network.workspace["rd_pairs"] = bufs
    return bufs


def _common(network: Network) -> tuple:
    """Return the network arrays every RD kernel takes (adjacency, coordinates, lengths)."""
    coords, offsets = edge_coords(network)
    return (*_csr(network), network.xy, network.length, _edge_tails(network), coords, offsets)


def _lattice_call(network: Network, common: tuple, obstacles: tuple, tail: tuple, *,
                  kernel: Any = None) -> tuple:  # fmt: skip
    """Run :func:`_rd_lattice` (or ``kernel``, the same arguments) on a lattice network."""
    grid = network.grid
    if grid is None:  # the callers check; still a clear error, not an unpacking one
        msg = f"{network.name!r} is not a lattice network"
        raise NetworkError(msg)
    nx_, ny_, diag = grid
    bufs = _pair_buffers(network, lattice_capacity(nx_, ny_, diag, network.spacing, obstacles[1]))
    run = _rd_lattice if kernel is None else kernel
    return run(nx_, ny_, diag, network.spacing, *common, *obstacles, *tail, *bufs)


class LatticeRD:
    """RD with the default options on a lattice network, for obstacles given as arrays.

    The per-trial path of sweeps: the network, endpoints and penalty factor are checked once,
    and each call runs the compiled kernel of :func:`reset_disambiguation` on the arrays
    (the same call, so the same walk), without building an
    :class:`~oopgis.obstacles.ObstacleField` or a :class:`~oopgis.policies.Traversal`.

    Parameters
    ----------
    network : Network
        A lattice (``network.grid`` set, straight edges).
    source, target : int
        Node indices.
    penalty_factor : float
        The ½ of eq. (2.1).

    Raises
    ------
    oopgis.errors.NetworkError
        Not a lattice network, or an endpoint that is not one of its nodes.
    """

    def __init__(self, network: Network, source: int, target: int, *,
                 penalty_factor: float = 0.5) -> None:  # fmt: skip
        if not isinstance(network, Network) or network.grid is None or not network.straight:
            msg = "LatticeRD needs a lattice network (oopgis.lattice)"
            raise NetworkError(msg)
        s = _check_node(network, "source", source)
        t = _check_node(network, "target", target)
        factor = _validate.real("penalty_factor", penalty_factor, minimum=0.0)
        self.network = network
        self._common = _common(network)
        self._tail = (s, t, factor, _HEUR[network.heuristic], True, 0, False, _workspace(network))

    def __call__(self, centers: np.ndarray, radius: np.ndarray, p: np.ndarray, cost: np.ndarray,
                 truth: np.ndarray) -> tuple[bool, float, float, int, int]:  # fmt: skip
        """Traverse the obstacles (at least one; float64 ``(k, 2)`` centres, ``(k,)`` arrays).

        Returns
        -------
        reached, length, disambiguation_cost, n_disambiguations, queries
            As the :class:`~oopgis.policies.Traversal` of :func:`reset_disambiguation` would
            give them (``queries`` = replans + 1).
        """
        out = _lattice_call(self.network, self._common, (centers, radius, p, cost, truth),
                            self._tail, kernel=_rd_lattice_summary)  # fmt: skip
        return bool(out[0]), float(out[1]), float(out[2]), int(out[3]), int(out[4])


def _check_node(network: Network, name: str, v: int) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
        msg = f"{name} must be a node index (int), got {v!r}"
        raise NetworkError(msg)
    if not 0 <= int(v) < network.n_nodes:
        msg = f"{name} = {v} is not a node of {network.name!r} (0..{network.n_nodes - 1})"
        raise NetworkError(msg)
    return int(v)


def _choice(name: str, value: object, options: dict) -> object:
    """Return ``options[value]``, or raise naming the option and its allowed values."""
    if not isinstance(value, str) or value not in options:
        msg = f"{name} must be one of {', '.join(map(repr, options))}, got {value!r}"
        raise InvalidParameterError(msg)
    return options[value]


def _run(network, field, source, target, *, penalty_factor, inc, sense, policy,
         penalty_mode="edge", disambiguate_at="vertex") -> Traversal:  # fmt: skip
    if not isinstance(network, Network):
        msg = f"network must be an oopgis Network, got {type(network).__name__}"
        raise NetworkError(msg)
    if not isinstance(field, ObstacleField):
        msg = f"field must be an ObstacleField, got {type(field).__name__}"
        raise ObstacleError(msg)
    s = _check_node(network, "source", source)
    t = _check_node(network, "target", target)
    factor = _validate.real("penalty_factor", penalty_factor, minimum=0.0)
    mode = _choice("penalty_mode", penalty_mode, PENALTY_MODES)
    contact = _choice("disambiguate_at", disambiguate_at, DISAMBIGUATE_AT)
    common = _common(network)
    obstacles = (field.centers, field.radius, field.p, field.cost, field.truth)
    tail = (s, t, factor, _HEUR[network.heuristic], sense, mode, contact, _workspace(network))
    if inc is None and network.straight and len(field):
        if network.grid is not None:
            out = _lattice_call(network, common, obstacles, tail)
        else:
            out = _rd_grid(*edge_grid(network), *common, *obstacles, *tail)
    else:
        if inc is None:
            inc = incidence(network, field)
        elif inc.n_edges != network.n_edges or inc.n_obstacles != len(field):
            msg = "incidence was computed for another network or obstacle field"
            raise InvalidParameterError(msg)
        pair_o = np.repeat(np.arange(inc.n_obstacles, dtype=np.int64), np.diff(inc.obs_ptr))
        out = _rd_kernel(*common, inc.obs_edge, pair_o, *obstacles, *tail)
    reached, length, dis, walk, legs, st, vx, ob, tr, co, cu, queries = out
    return Traversal(
        policy=policy,
        status=REACHED if reached else UNREACHABLE,
        source=s,
        target=t,
        walk=walk,
        length=float(length),
        disambiguation_cost=float(dis),
        replans=max(int(queries) - 1, 0),
        leg_starts=legs,
        event_step=st,
        event_vertex=vx,
        event_obstacle=ob,
        event_true=tr,
        event_cost=co,
        event_cumulative=cu,
    )


def reset_disambiguation(
    network: Network,
    field: ObstacleField,
    source: int,
    target: int,
    *,
    penalty_factor: float = 0.5,
    penalty_mode: str = "edge",
    disambiguate_at: str = "vertex",
    incidence: Incidence | None = None,
) -> Traversal:
    """Traverse with the Reset Disambiguation policy (docs/specification.md, paper §2.2).

    At the current vertex ``u`` (first ``source``) RD plans the least-weight ``u→target`` path
    under ``w(e) = ℓ(e) + penalty_factor·Σ c(x)/(1−p(x))`` over unresolved disks meeting ``e``
    (``∞`` for edges meeting a disk known to be true, or one with ``p = 1``). It walks the path;
    before an edge that meets unresolved disks it disambiguates exactly one — the disk the edge
    enters first from ``u`` (ties by smaller id) — pays its cost, and replans from ``u``. The
    walk ends at ``target`` (``"reached"``) or when no finite path is left (``"unreachable"``,
    with the costs so far).

    The defaults are the specification (docs/specification.md). Two readings of the paper
    that differ from it are options:

    * ``penalty_mode="crossing"``: "the penalty once per disk on the path", in edge-additive
      form. An edge meeting disk ``x`` pays ``penalty_factor·k(e, x)·c(x)/(1−p(x))``, ``k`` the
      number of the edge's two ends strictly outside the closed disk (0, 1 or 2). With factor
      ½ a path crossing a disk pays one ``c/(1−p)`` per crossing however many edges it walks
      inside it (½ entering, ½ leaving; an edge passing through with both ends outside pays
      1). Weights stay ``>= ℓ(e)``, so the A* heuristic stays admissible.
    * ``disambiguate_at="contact"``: the agent walks along the edge from ``u`` to the disk's
      first point (distance ``δ`` along the edge) and senses there; a true disk sends it back
      to ``u`` (``L += 2δ``, not part of :attr:`~Traversal.walk`), a false one lets it go on
      (no extra length). It replans from ``u`` either way, as the specification does; the
      event's cumulative cost includes the walk back. ``δ = 0`` (``u`` in the disk) changes
      nothing. After a false disk the new plan rarely leaves ``u`` by an edge that misses the
      disk; the walk back is not charged then either.

    Parameters
    ----------
    network : Network
        The network (metric CRS).
    field : ObstacleField
        The obstacles, with truth, marks and costs.
    source, target : int
        Node indices.
    penalty_factor : float
        The ½ of eq. (2.1).
    penalty_mode : {"edge", "crossing"}
        Every edge meeting an unresolved disk pays its penalty (default, eq. 2.1), or each
        crossing of a disk pays it once (see above).
    disambiguate_at : {"vertex", "contact"}
        Sense from ``u`` (default) or at the disk's first point on the edge (see above).
    incidence : Incidence, optional
        Precomputed disk–edge incidence of ``field`` on ``network``.

    Returns
    -------
    Traversal

    Raises
    ------
    oopgis.errors.InvalidParameterError
        A negative or non-finite ``penalty_factor``, or an unknown ``penalty_mode`` or
        ``disambiguate_at``.
    """
    return _run(
        network,
        field,
        source,
        target,
        penalty_factor=penalty_factor,
        inc=incidence,
        sense=True,
        policy="rd",
        penalty_mode=penalty_mode,
        disambiguate_at=disambiguate_at,
    )


def optimistic(
    network: Network,
    field: ObstacleField,
    source: int,
    target: int,
    *,
    incidence: Incidence | None = None,
) -> Traversal:
    """Baseline that plans as if every unresolved disk were passable (RD with factor 0).

    It still disambiguates each disk before entering it and replans when one is true.
    """
    return _run(
        network,
        field,
        source,
        target,
        penalty_factor=0.0,
        inc=incidence,
        sense=True,
        policy="optimistic",
    )


def clairvoyant(
    network: Network,
    field: ObstacleField,
    source: int,
    target: int,
    *,
    incidence: Incidence | None = None,
) -> Traversal:
    """Lower bound: the shortest path avoiding the true disks, with every status known for free."""
    return _run(
        network,
        field,
        source,
        target,
        penalty_factor=0.0,
        inc=incidence,
        sense=False,
        policy="clairvoyant",
    )
