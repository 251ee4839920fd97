"""Origin–destination matrices under uncertain obstacles, with common random numbers.

Realization ``r`` samples one obstacle field from ``trial_rng(seed, r)`` — the field
``oopgis route --seed S`` samples as rep ``r`` — computes its disk–edge incidence once, and
walks every origin–destination pair across that same field with the policy (RD by
default). Each pair's walk is the one :func:`~oopgis.experiment.realize` gives for a scenario
with that source and target, bit for bit; only the field and its incidence are shared.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from .._interrupt import deferred, sigint_blocked, stop_workers
from ..errors import CRSError, InvalidParameterError, NetworkError
from ..incidence import incidence
from ..obstacles import Composition, sample_field
from ..policies import POLICIES
from ..scenarios import Scenario
from ..sources.endpoints import snap_point
from .intervals import bootstrap_mean_interval, count_mean_interval, interval_rng
from .trials import _check_policy, _check_rd_options, trial_rng, wilson_interval

if TYPE_CHECKING:
    import geopandas as gpd

__all__ = [
    "MAX_RUNS",
    "OD_PAIRS",
    "ODEndpoints",
    "ODOptions",
    "ODResult",
    "free_costs",
    "od_endpoints",
    "od_matrix",
]

#: How origins and destinations form pairs.
OD_PAIRS = ("all", "one-to-one")

#: Most runs (pairs x realizations) of one matrix: each run's row is kept in memory (~100 B).
MAX_RUNS = 20_000_000

#: Per-run quantities recorded for every (pair, realization), in :attr:`ODResult.runs` order.
_RUN_COLUMNS = ("cost", "length", "disambiguation_cost", "n_disambiguations", "replans")


@dataclass(frozen=True)
class ODOptions:
    """How an OD matrix is walked, where its points snap, and how it runs.

    Attributes
    ----------
    policy : {"rd", "optimistic", "clairvoyant"}
        Traversal policy.
    penalty_mode, disambiguate_at : str
        RD options (:func:`~oopgis.policies.reset_disambiguation`); other values than the
        defaults need ``policy="rd"``.
    marks : {"sampled", "mean"}
        Sensor marks drawn or set to their means (:func:`~oopgis.obstacles.sample_field`).
    max_snap : float, optional
        Largest distance from a given point to its node (default
        :func:`~oopgis.sources.endpoints.default_max_snap` of the network).
    id_field : str, optional
        Column of a GeoDataFrame of points holding their ids (default: its index).
    workers : int, optional
        Processes over realizations (default 1: in this process); results never depend on it.
    progress : callable, optional
        ``progress(done, total)`` after each realization (after each chunk with workers).
    """

    policy: str = "rd"
    penalty_mode: str = "edge"
    disambiguate_at: str = "vertex"
    marks: str = "sampled"
    max_snap: float | None = None
    id_field: str | None = None
    workers: int | None = None
    progress: Callable[[int, int], None] | None = field(default=None, compare=False)


@dataclass(frozen=True)
class ODEndpoints:
    """Origins or destinations resolved to nodes of a network.

    Attributes
    ----------
    ids : numpy.ndarray
        The points' ids (node indices, row numbers or the ``id_field`` values).
    nodes : numpy.ndarray
        Their nodes (int64).
    distance : numpy.ndarray
        Distance from each given point to its node (0 for node indices), network units.
    xy : numpy.ndarray
        ``(k, 2)`` coordinates of the points as given, in the network's CRS.
    """

    ids: np.ndarray
    nodes: np.ndarray
    distance: np.ndarray
    xy: np.ndarray

    def __len__(self) -> int:
        """Return the number of points."""
        return len(self.nodes)


@dataclass(frozen=True)
class ODResult:
    """An OD matrix under uncertain obstacles: one row per pair, one run per (pair, realization).

    Attributes
    ----------
    table : pandas.DataFrame
        One row per pair: ``origin_id``, ``destination_id``, ``origin_node``,
        ``destination_node``, ``free_cost`` (obstacle-free shortest path), ``reps``,
        ``reached``, ``reached_share`` with its Wilson 95 % interval (``_lo``, ``_hi``);
        **over the reached runs**: ``cost_mean`` with its bootstrap percentile interval
        (``cost_lo``, ``cost_hi``), ``cost_median``, ``cost_q95``, ``length_mean``,
        ``disambiguation_cost_mean``, ``n_disambiguations_mean`` with its exact Poisson
        interval (``_lo``, ``_hi``), ``ratio`` = ``cost_mean / free_cost``; apart,
        ``unreachable`` and ``unreachable_cost_mean`` (their partial costs). NaN where a
        statistic has no run.
    runs : pandas.DataFrame
        One row per (pair, realization): ``pair``, ``rep``, ``origin_id``,
        ``destination_id``, ``cost``, ``length``, ``disambiguation_cost``,
        ``n_disambiguations``, ``replans``, ``status``.
    origins, destinations : ODEndpoints
        The resolved points.
    params : dict
        What was run: ``scenario``, ``network``, ``reps``, ``seed``, ``pairs``, ``policy``,
        ``penalty_mode``, ``disambiguate_at``, ``marks``, ``max_snap``, ``rng``, ``unit``.
    crs : pyproj.CRS or None
        The network's CRS (of every layer).
    node_xy : numpy.ndarray
        The network's node coordinates (where the lines and points are drawn).
    """

    table: pd.DataFrame
    runs: pd.DataFrame
    origins: ODEndpoints
    destinations: ODEndpoints
    params: dict
    crs: Any = None
    node_xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)), repr=False)

    def to_gdf(self) -> gpd.GeoDataFrame:
        """Return the pairs as straight LineStrings origin node → destination node.

        Returns
        -------
        geopandas.GeoDataFrame
            The columns of :attr:`table`, in the network's CRS.
        """
        import geopandas as gpd
        import shapely

        xy = self.node_xy
        a = xy[self.table["origin_node"].to_numpy()]
        b = xy[self.table["destination_node"].to_numpy()]
        lines = shapely.linestrings(np.stack([a, b], axis=1)) if len(a) else []
        return gpd.GeoDataFrame(self.table.copy(), geometry=lines, crs=self.crs)

    def points_gdf(self, role: str) -> gpd.GeoDataFrame:
        """Return the origins or destinations as points at their nodes.

        Parameters
        ----------
        role : {"origins", "destinations"}
            Which points.

        Returns
        -------
        geopandas.GeoDataFrame
            ``id``, ``node``, ``snap_distance`` (from the given point to the node), ``x``,
            ``y`` (the point as given), in the network's CRS.
        """
        import geopandas as gpd
        import shapely

        if role not in ("origins", "destinations"):
            msg = f"role must be 'origins' or 'destinations', got {role!r}"
            raise InvalidParameterError(msg)
        ends: ODEndpoints = getattr(self, role)
        at = self.node_xy[ends.nodes]
        return gpd.GeoDataFrame(
            {"id": ends.ids, "node": ends.nodes, "snap_distance": ends.distance,
             "x": ends.xy[:, 0], "y": ends.xy[:, 1]},
            geometry=shapely.points(at) if len(at) else [],
            crs=self.crs,
        )  # fmt: skip

    def layers(self) -> dict[str, Any]:
        """Return the GeoPackage layers: ``od_lines``, ``od_origins``, ``od_destinations``, ``run``.

        ``run`` is a one-row table of :attr:`params` (lists as JSON text). The writer is
        :func:`oopgis.io.od.write_od_gpkg` (``oopgis od --out``).

        Returns
        -------
        dict of str to DataFrame
        """
        import json

        run = {k: (json.dumps(v) if isinstance(v, (list, tuple, dict)) else v)
               for k, v in self.params.items() if not k.startswith("_")}  # fmt: skip
        return {
            "od_lines": self.to_gdf(),
            "od_origins": self.points_gdf("origins"),
            "od_destinations": self.points_gdf("destinations"),
            "run": pd.DataFrame({k: [v] for k, v in run.items()}),
        }


# -- endpoints ------------------------------------------------------------------------------------
def od_endpoints(
    scenario: Scenario,
    points: Any,
    *,
    role: str = "origin",
    max_snap: float | None = None,
    id_field: str | None = None,
) -> ODEndpoints:
    """Resolve origins or destinations to nodes of the scenario's network.

    Parameters
    ----------
    scenario : Scenario
        The scenario (its network).
    points : sequence of int, array, GeoDataFrame or ODEndpoints
        Node indices (1-d integers); ``(k, 2)`` coordinates in the network's CRS; or a
        GeoDataFrame of points in any CRS (reprojected to the network's). Points snap to the
        nearest node of the largest connected component, as given endpoints do, within
        ``max_snap`` (:func:`~oopgis.sources.endpoints.snap_point`). :class:`ODEndpoints`
        are returned as they are.
    role : str
        How the points are named in messages (``"origin"``, ``"destination"``).
    max_snap : float, optional
        Largest snap distance (default: the network's default).
    id_field : str, optional
        GeoDataFrame column of the ids (default: the index).

    Returns
    -------
    ODEndpoints

    Raises
    ------
    oopgis.errors.NetworkError
        A point farther than ``max_snap`` from the network (the message names it and the
        distance), or a node index outside the network.
    oopgis.errors.InvalidParameterError, oopgis.errors.CRSError
        Points that are none of the above, or a GeoDataFrame without CRS on a network with one.
    """
    network = scenario.network
    if isinstance(points, ODEndpoints):  # resolved already (the command checks them first)
        return points
    if _is_frame(points):
        return _frame_endpoints(scenario, points, role, max_snap, id_field)
    if id_field is not None:
        msg = f"id_field={id_field!r} names a column of a GeoDataFrame of {role}s"
        raise InvalidParameterError(msg)
    arr = np.asarray(points)
    if arr.ndim == 1 and (arr.dtype.kind in "iu" or len(arr) == 0):
        nodes = arr.astype(np.int64)
        bad = (nodes < 0) | (nodes >= network.n_nodes)
        if bad.any():
            msg = (f"{role} node {int(nodes[bad][0])} is not a node of {network.name!r} "
                   f"(0..{network.n_nodes - 1})")  # fmt: skip
            raise NetworkError(msg)
        return ODEndpoints(nodes.copy(), nodes, np.zeros(len(nodes)), network.xy[nodes].copy())
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.dtype.kind not in "iuf":
        msg = (f"{role}s must be node indices, (k, 2) coordinates in the network's CRS or a "
               f"GeoDataFrame of points, got an array of shape {arr.shape}")  # fmt: skip
        raise InvalidParameterError(msg)
    xy = arr.astype(np.float64)
    ids = np.arange(len(xy), dtype=np.int64)
    return _snap_all(scenario, ids, xy, role, max_snap)


def _is_frame(points: Any) -> bool:
    return hasattr(points, "geometry") and hasattr(points, "crs") and hasattr(points, "columns")


def _frame_endpoints(scenario: Scenario, gdf: Any, role: str, max_snap: float | None,
                     id_field: str | None) -> ODEndpoints:  # fmt: skip
    """Reproject a GeoDataFrame of points to the network's CRS and snap them."""
    network = scenario.network
    geom = gdf.geometry
    if len(geom) and not (geom.geom_type == "Point").all():
        kinds = sorted(set(geom.geom_type.dropna()) - {"Point"})
        msg = f"{role}s must be points, got {', '.join(kinds) or 'empty geometries'}"
        raise InvalidParameterError(msg)
    if gdf.crs is None and network.crs is not None:
        msg = f"the {role}s have no CRS; the network is in {network.crs.name}: set one"
        raise CRSError(msg)
    if gdf.crs is not None and network.crs is None:
        msg = f"the {role}s are in {gdf.crs.name} but the network has no CRS (a local frame)"
        raise CRSError(msg)
    if gdf.crs is not None and not gdf.crs.equals(network.crs):
        gdf = gdf.to_crs(network.crs)
    if id_field is not None and id_field not in gdf.columns:
        have = ", ".join(map(str, gdf.columns))
        msg = f"id_field {id_field!r} is not a column of the {role}s ({have})"
        raise InvalidParameterError(msg)
    ids = (gdf[id_field] if id_field is not None else gdf.index).to_numpy()
    xy = (
        np.column_stack([gdf.geometry.x.to_numpy(), gdf.geometry.y.to_numpy()])
        if len(gdf)
        else np.zeros((0, 2))
    )
    return _snap_all(scenario, ids, xy, role, max_snap)


def _snap_all(scenario: Scenario, ids: np.ndarray, xy: np.ndarray, role: str,
              max_snap: float | None) -> ODEndpoints:  # fmt: skip
    """Snap each point to its nearest node (largest component) within ``max_snap``."""
    network = scenario.network
    nodes = np.empty(len(xy), np.int64)
    dist = np.empty(len(xy))
    for i, (x, y) in enumerate(xy):
        # crs=None: the coordinates are in the network's CRS (or its local frame)
        snap = snap_point(network, (float(x), float(y)), crs=None, max_distance=max_snap,
                          largest_only=True, name=f"{role} {ids[i]}", onto="node")  # fmt: skip
        nodes[i], dist[i] = snap.node, snap.distance
    return ODEndpoints(np.asarray(ids), nodes, dist, np.asarray(xy, dtype=np.float64))


def _pairs(origins: ODEndpoints, destinations: ODEndpoints, pairs: str) -> np.ndarray:
    """Return ``(m, 2)`` indices into origins and destinations."""
    if pairs == "all":
        o, d = np.meshgrid(np.arange(len(origins)), np.arange(len(destinations)), indexing="ij")
        out = np.column_stack([o.ravel(), d.ravel()])
        keep = origins.nodes[out[:, 0]] != destinations.nodes[out[:, 1]]  # no trip to itself
        return out[keep]
    if pairs == "one-to-one":
        if len(origins) != len(destinations):
            msg = (f"pairs='one-to-one' needs as many origins as destinations, got "
                   f"{len(origins)} and {len(destinations)}")  # fmt: skip
            raise InvalidParameterError(msg)
        idx = np.arange(len(origins))
        return np.column_stack([idx, idx])
    msg = f"pairs must be one of {', '.join(map(repr, OD_PAIRS))}, got {pairs!r}"
    raise InvalidParameterError(msg)


def free_costs(network: Any, sources: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Obstacle-free least cost of each ``sources[i] → targets[i]`` (one Dijkstra per source).

    Weights are the network's :attr:`~oopgis.network.Network.length` along the allowed arcs
    (the shortest of parallel edges), as :meth:`~oopgis.network.Network.shortest_path`; ``inf``
    when a target cannot be reached.
    """
    from scipy.sparse.csgraph import dijkstra

    graph = network.length_graph()
    out = np.full(len(sources), np.inf)
    for s in np.unique(sources):
        rows = np.flatnonzero(sources == s)
        dist = dijkstra(graph, directed=True, indices=int(s))
        out[rows] = dist[targets[rows]]
    return out


# -- the runs -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Job:
    """Everything a worker needs to run realizations (pickled once per worker)."""

    scenario: Scenario
    composition: Composition
    sources: np.ndarray
    targets: np.ndarray
    seed: int
    options: ODOptions


def _run_reps(job: _Job, start: int, stop: int) -> tuple[np.ndarray, np.ndarray]:
    """Walk every pair in realizations ``start..stop-1``.

    Returns ``values`` ``(stop - start, pairs, 5)`` (:data:`_RUN_COLUMNS`) and ``reached``
    ``(stop - start, pairs)``.
    """
    sc, opt = job.scenario, job.options
    run = POLICIES[opt.policy]
    kwargs: dict[str, Any] = {}
    if opt.policy == "rd":  # as :func:`~oopgis.experiment.trials.traverse` passes them
        kwargs = {"penalty_factor": sc.penalty_factor}
        if opt.penalty_mode != "edge" or opt.disambiguate_at != "vertex":
            kwargs.update(penalty_mode=opt.penalty_mode, disambiguate_at=opt.disambiguate_at)
    m = len(job.sources)
    values = np.empty((stop - start, m, len(_RUN_COLUMNS)))
    reached = np.empty((stop - start, m), dtype=bool)
    for i, r in enumerate(range(start, stop)):
        with deferred():  # Ctrl-C stops between realizations, never inside a kernel
            f = sample_field(sc.window, job.composition, trial_rng(job.seed, r), radius=sc.radius,
                             cost=sc.cost, sensor=sc.sensor, marks=opt.marks)  # fmt: skip
            inc = incidence(sc.network, f)  # once per realization, shared by every pair
            for j in range(m):
                t = run(sc.network, f, int(job.sources[j]), int(job.targets[j]), incidence=inc,
                        **kwargs)  # fmt: skip
                values[i, j] = (t.cost, t.length, t.disambiguation_cost, t.n_disambiguations,
                                t.replans)  # fmt: skip
                reached[i, j] = t.reached
    return values, reached


_WORKER_JOB: _Job | None = None


def _init_od_worker(job: _Job, parent: int) -> None:
    """Process-pool initializer: keep the job; ignore Ctrl-C (the parent stops the pool).

    The job comes as the pool's own initializer argument, as every oopgis pool's does. Its
    arrays arrive writeable, which the ahead-of-time kernels take (``oopgis._kernels``).
    """
    from .runner import _init_worker

    global _WORKER_JOB
    _init_worker(None, None, parent)
    _WORKER_JOB = job


def _worker_reps(start: int, stop: int) -> tuple[int, np.ndarray, np.ndarray]:
    assert _WORKER_JOB is not None  # set by the initializer
    return (start, *_run_reps(_WORKER_JOB, start, stop))


def _run_all(job: _Job, reps: int, workers: int, progress: Any) -> tuple[np.ndarray, np.ndarray]:
    """Run realizations ``0..reps-1`` serially or on ``workers`` processes (same results)."""
    m = len(job.sources)
    values = np.empty((reps, m, len(_RUN_COLUMNS)))
    reached = np.empty((reps, m), dtype=bool)
    if workers <= 1 or reps == 1:
        for r in range(reps):
            values[r : r + 1], reached[r : r + 1] = _run_reps(job, r, r + 1)
            if progress is not None:
                progress(r + 1, reps)
        return values, reached
    import multiprocessing as mp
    from concurrent.futures import as_completed

    size = max(1, math.ceil(reps / (4 * workers)))
    with deferred():  # locks and queues are not left half made by a Ctrl-C
        pool = ProcessPoolExecutor(
            max_workers=workers,
            mp_context=mp.get_context("spawn"),
            initializer=_init_od_worker,
            initargs=(job, os.getpid()),
        )
    done = 0
    try:
        with sigint_blocked(), deferred():  # workers never see Ctrl-C, even starting
            futures = [pool.submit(_worker_reps, a, min(reps, a + size))
                       for a in range(0, reps, size)]  # fmt: skip
        for fut in as_completed(futures):
            start, vals, hit = fut.result()
            values[start : start + len(vals)], reached[start : start + len(vals)] = vals, hit
            done += len(vals)
            if progress is not None:
                progress(done, reps)
    except KeyboardInterrupt:
        stop_workers(pool)
        raise
    finally:
        with deferred():
            pool.shutdown(wait=True, cancel_futures=True)
    return values, reached


def od_matrix(
    scenario: Scenario,
    composition: Composition,
    origins: Any,
    destinations: Any,
    *,
    reps: int = 100,
    seed: int = 0,
    pairs: str = "all",
    options: ODOptions | None = None,
) -> ODResult:
    """Walk every origin–destination pair across ``reps`` shared obstacle fields.

    Realization ``r`` samples its field once from ``trial_rng(seed, r)`` (the field of
    ``oopgis route --seed seed`` rep ``r``) and computes its incidence once; every pair is
    walked on it (common random numbers), as :func:`~oopgis.experiment.realize` would walk it
    with that pair as source and target. Statistics are over each pair's reached runs, the
    unreachable ones apart (docs/specification.md, What-if statistics).

    Parameters
    ----------
    scenario : Scenario
        Network, window and obstacle defaults (its own source and target are not used).
    composition : Composition
        Obstacle types, counts and processes.
    origins, destinations : sequence of int, array or GeoDataFrame
        Node indices, ``(k, 2)`` coordinates in the network's CRS, or a GeoDataFrame of points
        in any CRS (:func:`od_endpoints`).
    reps : int
        Realizations, ``>= 1``.
    seed : int
        Root seed.
    pairs : {"all", "one-to-one"}
        Every origin with every destination (pairs of one node skipped), or the i-th origin
        with the i-th destination (as many of each).
    options : ODOptions, optional
        Policy and RD options, marks, snapping, workers and progress.

    Returns
    -------
    ODResult

    Raises
    ------
    oopgis.errors.OopgisError
        Bad points (beyond ``max_snap``, not nodes), pairs, reps, seed or options.
    """
    opt = options or ODOptions()
    _check_policy(opt.policy)
    _check_rd_options(opt.policy, opt.penalty_mode, opt.disambiguate_at)
    if isinstance(reps, bool) or not isinstance(reps, (int, np.integer)) or reps < 1:
        msg = f"reps must be a positive integer, got {reps!r}"
        raise InvalidParameterError(msg)
    trial_rng(seed)  # checks the seed
    workers = _check_workers(opt.workers)
    if pairs not in OD_PAIRS:  # before any snapping
        msg = f"pairs must be one of {', '.join(map(repr, OD_PAIRS))}, got {pairs!r}"
        raise InvalidParameterError(msg)
    o = od_endpoints(scenario, origins, role="origin", max_snap=opt.max_snap, id_field=opt.id_field)
    d = od_endpoints(scenario, destinations, role="destination", max_snap=opt.max_snap,
                     id_field=opt.id_field)  # fmt: skip
    idx = _pairs(o, d, pairs)
    if len(idx) * int(reps) > MAX_RUNS:  # every run's row is kept in memory
        msg = (
            f"{len(idx):,} pairs x {int(reps):,} realizations is {len(idx) * int(reps):,} runs, "
            f"more than the {MAX_RUNS:,} kept in memory; use fewer pairs or realizations"
        )
        raise InvalidParameterError(msg)
    sources, targets = o.nodes[idx[:, 0]], d.nodes[idx[:, 1]]
    free = free_costs(scenario.network, sources, targets)
    # the callback stays here: workers get everything else
    job = _Job(
        scenario, composition, sources, targets, int(seed), dataclasses.replace(opt, progress=None)
    )
    values, reached = _run_all(job, int(reps), workers, opt.progress)
    ids = (o.ids[idx[:, 0]], d.ids[idx[:, 1]])
    table = _table(ids, sources, targets, free, values, reached, int(seed))
    runs = _runs(ids, values, reached)
    params = {
        "scenario": scenario.name, "network": scenario.network.name, "reps": int(reps),
        "seed": int(seed), "pairs": pairs, "n_pairs": len(idx), "policy": opt.policy,
        "penalty_mode": opt.penalty_mode, "disambiguate_at": opt.disambiguate_at,
        "marks": opt.marks, "max_snap": opt.max_snap, "radius": scenario.radius,
        "cost": scenario.cost, "penalty_factor": scenario.penalty_factor,
        "rng": "realization r: SeedSequence(seed, spawn_key=(r,)), shared by every pair",
        "stats_over": "reached runs", "unit": scenario.network.unit,
    }  # fmt: skip
    return ODResult(table, runs, o, d, params, scenario.network.crs, scenario.network.xy)


def _check_workers(workers: int | None) -> int:
    if workers is None:
        return 1
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        msg = f"workers must be a positive integer, got {workers!r}"
        raise InvalidParameterError(msg)
    return int(workers)


# -- statistics -----------------------------------------------------------------------------------
def _table(ids: tuple, sources: np.ndarray, targets: np.ndarray, free: np.ndarray,
           values: np.ndarray, reached: np.ndarray, seed: int) -> pd.DataFrame:  # fmt: skip
    """One row per pair: reached share (Wilson), statistics over reached runs, the rest apart."""
    rows = []
    reps = values.shape[0]
    for j in range(len(sources)):
        hit = reached[:, j]
        k = int(hit.sum())
        lo, hi = wilson_interval(k, reps)
        row: dict[str, Any] = {
            "origin_id": ids[0][j], "destination_id": ids[1][j],
            "origin_node": int(sources[j]), "destination_node": int(targets[j]),
            "free_cost": float(free[j]), "reps": reps, "reached": k,
            "reached_share": k / reps, "reached_share_lo": lo, "reached_share_hi": hi,
        }  # fmt: skip
        row.update(_reached_stats(values[hit, j], seed, f"{ids[0][j]}->{ids[1][j]}"))
        mean = row["cost_mean"]
        ok = k > 0 and math.isfinite(free[j]) and free[j] > 0
        row["ratio"] = mean / float(free[j]) if ok else math.nan
        miss = ~hit
        row["unreachable"] = int(miss.sum())
        row["unreachable_cost_mean"] = float(values[miss, j, 0].mean()) if miss.any() else math.nan
        rows.append(row)
    return pd.DataFrame(rows, columns=_TABLE_COLUMNS)


_TABLE_COLUMNS = [
    "origin_id", "destination_id", "origin_node", "destination_node", "free_cost", "reps",
    "reached", "reached_share", "reached_share_lo", "reached_share_hi", "cost_mean", "cost_lo",
    "cost_hi", "cost_median", "cost_q95", "length_mean", "disambiguation_cost_mean",
    "n_disambiguations_mean", "n_disambiguations_lo", "n_disambiguations_hi", "ratio",
    "unreachable", "unreachable_cost_mean",
]  # fmt: skip


def _reached_stats(v: np.ndarray, seed: int, label: str) -> dict[str, float]:
    """Statistics of one pair's reached runs ``v`` (``(k, 5)``); NaN without a run."""
    nan = math.nan
    if len(v) == 0:
        keys = ("cost_mean", "cost_lo", "cost_hi", "cost_median", "cost_q95", "length_mean",
                "disambiguation_cost_mean", "n_disambiguations_mean", "n_disambiguations_lo",
                "n_disambiguations_hi")  # fmt: skip
        return dict.fromkeys(keys, nan)
    cost = v[:, 0]
    lo, hi = bootstrap_mean_interval(cost, rng=interval_rng(seed, label))
    nlo, nhi = count_mean_interval(v[:, 3])
    return {
        "cost_mean": float(cost.mean()), "cost_lo": float(lo[0]), "cost_hi": float(hi[0]),
        "cost_median": float(np.median(cost)), "cost_q95": float(np.quantile(cost, 0.95)),
        "length_mean": float(v[:, 1].mean()), "disambiguation_cost_mean": float(v[:, 2].mean()),
        "n_disambiguations_mean": float(v[:, 3].mean()), "n_disambiguations_lo": nlo,
        "n_disambiguations_hi": nhi,
    }  # fmt: skip


def _runs(ids: tuple, values: np.ndarray, reached: np.ndarray) -> pd.DataFrame:
    """One row per (pair, realization), pair-major."""
    reps, m = reached.shape
    pair = np.repeat(np.arange(m), reps)
    rep = np.tile(np.arange(reps), m)
    out = pd.DataFrame({"pair": pair, "rep": rep, "origin_id": np.repeat(ids[0], reps),
                        "destination_id": np.repeat(ids[1], reps)})  # fmt: skip
    v = values.transpose(1, 0, 2).reshape(m * reps, -1)
    for c, name in enumerate(_RUN_COLUMNS):
        out[name] = (
            v[:, c].astype(np.int64) if name in ("n_disambiguations", "replans") else v[:, c]
        )
    out["status"] = np.where(reached.T.reshape(-1), "reached", "unreachable")
    return out
