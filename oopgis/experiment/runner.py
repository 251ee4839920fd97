"""Trial runner: a design's scenario, per-cell compositions and rows, built once per process."""

from __future__ import annotations

import contextlib
import json
import os
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from .._interrupt import deferred
from ..errors import InvalidParameterError
from ..obstacles import Composition, SensorModel, mean_marks, sampled_arrays
from ..policies import REACHED, UNREACHABLE, LatticeRD
from ..processes import get_pattern
from ..scenarios import Scenario
from .design import Design
from .design_checks import INTEGER_KEYS, RD_OPTIONS
from .trials import Realization, realize, trial_rng

__all__ = [
    "TrialRunner",
    "cell_composition",
    "design_scenario",
    "run_chunk",
]

#: Result columns after the parameters; the realised counts are ``realised_*`` because count
#: parameters (``n_true``, ``n_false``) may be columns too, and differ for random-count patterns.
_RESULT_COLUMNS = (
    ("realised_n_true", "int64"),
    ("realised_n_false", "int64"),
    ("cost", "float64"),
    ("length", "float64"),
    ("disambiguation_cost", "float64"),
    ("n_disambiguations", "int64"),
    ("replans", "int64"),
    ("status", "string"),
)


def design_scenario(design: Design, *, network_cache: str | os.PathLike | None = None) -> Scenario:
    """Return the scenario of a design: its lattice, or the network of its scenario file.

    A lattice is :func:`~oopgis.scenarios.paper_scenario` with the design's keywords; a
    ``kind = "scenario"`` network is :func:`~oopgis.scenarios.load_scenario`'s (network,
    endpoints, window, penalty factor unless the design gives one) with the design's radius,
    cost and sensor. ``network_cache`` is the folder of built networks for a file-based
    scenario (:func:`~oopgis.scenarios.load_network`); the lattice needs none.
    """
    import dataclasses

    from ..scenarios import load_scenario, paper_scenario

    ob = design.obstacles
    sensor = SensorModel(true_beta=ob.true_beta, false_beta=ob.false_beta)
    net = design.network
    if net.get("kind") == "scenario":
        cache = None if network_cache is None else Path(network_cache)
        sc = load_scenario(net["scenario"], network_cache=cache).scenario
        factor = net.get("penalty_factor", sc.penalty_factor)
        return dataclasses.replace(
            sc, radius=ob.radius, cost=ob.cost, sensor=sensor, penalty_factor=factor
        )
    if network_cache is not None:
        msg = "a network cache is for scenario networks built from files; a lattice needs none"
        raise InvalidParameterError(msg)
    kw = {k: v for k, v in net.items() if k != "kind" and k not in RD_OPTIONS}
    return paper_scenario(radius=ob.radius, cost=ob.cost, sensor=sensor, **kw)


def cell_composition(design: Design, cell: dict, window) -> Composition:
    """Return the :class:`~oopgis.obstacles.Composition` of one cell's parameters."""
    from ..obstacles import Counts, build_composition

    spec = get_pattern(design.pattern)
    pat = {k: cell[k] for k in spec.parameter_names if k in cell}
    comp = design.composition
    if spec.kind == "cluster":
        share = {"false": 0.0, "true": 1.0}.get(comp, cell.get("true_share", 0.5))
        return build_composition(design.pattern, window, counts=Counts(true_share=share),
                                 params=pat)  # fmt: skip
    if comp in ("false", "true"):  # one pattern of one type
        if comp == "false":
            counts = Counts(n_true=0, n_false=cell["n_false"], mode="independent")
        else:
            counts = Counts(n_true=cell["n_true"], n_false=0, mode="independent")
        return build_composition(design.pattern, window, counts=counts, params=pat)
    if "n" in cell:
        n = cell["n"]
        n_true = cell.get("n_true")
        if n_true is None:
            n_true = int(np.floor(cell["true_share"] * n + 0.5))
        n_false = n - n_true
    else:
        n_true, n_false = cell["n_true"], cell["n_false"]
    counts = Counts(n_true=n_true, n_false=n_false, mode=design.mode)
    return build_composition(design.pattern, window, counts=counts, params=pat)


def _schema(design: Design):
    import pyarrow as pa

    fields = [pa.field("cell", pa.int64()), pa.field("rep", pa.int64())]
    fields += [
        pa.field(k, pa.int64() if k in INTEGER_KEYS else pa.float64()) for k in design.columns
    ]
    fields += [
        pa.field(k, pa.string() if t == "string" else pa.from_numpy_dtype(np.dtype(t)))
        for k, t in _RESULT_COLUMNS
    ]
    fields += [pa.field(k, pa.int64()) for k in get_pattern(design.pattern).diagnostics]
    fields.append(pa.field("runtime", pa.float64()))
    return pa.schema(fields)


class TrialRunner:
    """A design, its scenario and per-cell compositions, ready to run trials (one per process)."""

    def __init__(self, design: Design, *, network_cache: str | os.PathLike | None = None) -> None:
        from ..obstacles import RadiusSet

        self.design = design
        self.scenario = design_scenario(design, network_cache=network_cache)
        ob = design.obstacles
        # the design's validation pairs radii with costs; RadiusSet refuses a lone list
        self.radius_set = RadiusSet(ob.radii, ob.costs or ()) if ob.radii is not None else None
        self.schema = _schema(design)
        self._rd = design.rd_options
        self._comps: dict[int, tuple[dict, Composition]] = {}
        self._diagnostics = get_pattern(design.pattern).diagnostics
        self._lattice_rd = self._fast_path()

    def _fast_path(self) -> LatticeRD | None:
        """Return the lattice RD of the trials, when they may skip the field and traversal.

        That is on a lattice without a CRS, with RD's default options and no radius set.
        """
        sc, design = self.scenario, self.design
        net = sc.network
        if net.grid is None or not net.straight or design.policy != "rd":
            return None
        if self._rd["penalty_mode"] != "edge" or self._rd["disambiguate_at"] != "vertex":
            return None
        if self.radius_set is not None or design.obstacles.marks not in ("sampled", "mean"):
            return None
        if sc.window.crs is not None or net.crs is not None:
            return None  # the general path compares the CRSs
        return LatticeRD(net, sc.source, sc.target, penalty_factor=sc.penalty_factor)

    def cell(self, index: int) -> tuple[dict, Composition]:
        """Return cell ``index``'s parameters and composition (cached)."""
        hit = self._comps.get(index)
        if hit is None:
            if len(self._comps) > 4096:
                self._comps.clear()
            params = self.design.cell(index)
            hit = (params, cell_composition(self.design, params, self.scenario.window))
            self._comps[index] = hit
        return hit

    def trial(self, cell: int, rep: int) -> dict:
        """One trial's row; its only randomness is ``trial_rng(seed, cell, rep)``."""
        with _quiet_hard_core(), deferred():
            return self._trial(cell, rep)

    def realize(self, cell: int, rep: int, *, marks: str | None = None) -> Realization:
        """Trial ``(cell, rep)``'s field and traversal (``marks``: override the design's)."""
        params, comp = self.cell(cell)
        radius = self.radius_set if self.radius_set is not None else params.get("radius")
        return realize(
            self.scenario,
            comp,
            trial_rng(self.design.seed, cell, rep),
            policy=self.design.policy,
            radius=radius,
            cost=params.get("cost"),
            marks=self.design.obstacles.marks if marks is None else marks,
            penalty_mode=self._rd["penalty_mode"],
            disambiguate_at=self._rd["disambiguate_at"],
        )

    def _trial(self, cell: int, rep: int) -> dict:
        if self._lattice_rd is not None:
            row = self._lattice_trial(cell, rep)
            if row is not None:
                return row
        params, _ = self.cell(cell)
        real = self.realize(cell, rep)
        field = real.field
        return self._row(cell, rep, params, field.n_true, field.n_false,
                         real.traversal.summary(), field.meta.get("diagnostics", {}),
                         real.seconds)  # fmt: skip

    def _row(self, cell: int, rep: int, params: dict, n_true: int, n_false: int, summary: dict,
             diag: dict, seconds: float) -> dict:  # fmt: skip
        """One trial's row: its cell's parameters, realised counts, results and diagnostics."""
        row = {"cell": cell, "rep": rep, **params, "realised_n_true": n_true,
               "realised_n_false": n_false, **summary}  # fmt: skip
        for key in self._diagnostics:
            row[key] = int(sum(v for name, v in diag.items() if name.endswith(key)))
        row["runtime"] = seconds
        return row

    def _lattice_trial(self, cell: int, rep: int) -> dict | None:
        """Trial ``(cell, rep)``'s row as :meth:`realize` would give it, on the lattice path.

        The same draws in the same order as :func:`~oopgis.obstacles.sample_field` (centres
        and truth, marks), its checks, and the same RD kernel call, without the field and
        traversal objects (3-4 % of a trial's time, ``benchmarks/bench_trials.py``). Returns
        None where :func:`sample_field` would check or refuse the field in full (no obstacle,
        a non-finite centre, a bad radius or cost): the general path then runs the trial from
        its seed again and says what is wrong.
        """
        lattice_rd = self._lattice_rd
        if lattice_rd is None:
            return None
        params, comp = self.cell(cell)
        sc = self.scenario
        rng = trial_rng(self.design.seed, cell, rep)
        t0 = time.perf_counter()
        centers, truth, diag = comp.sample_centers(sc.window, rng)
        sensor = sc.sensor or SensorModel()
        p = sensor.sample(truth, rng)
        if self.design.obstacles.marks == "mean":
            p = mean_marks(sensor, truth)
        radius = params.get("radius")
        cost = params.get("cost")
        arrays = sampled_arrays(centers, sc.radius if radius is None else radius, truth,
                                 sc.cost if cost is None else cost, sc.window.crs,
                                 from_set=False)  # fmt: skip
        if arrays is None or not len(centers):
            return None
        reached, length, dis, n_dis, queries = lattice_rd(centers, arrays[0], p, arrays[1], truth)
        seconds = time.perf_counter() - t0
        n_true = int(truth.sum())
        summary = {"cost": length + dis, "length": length, "disambiguation_cost": dis,
                   "n_disambiguations": n_dis, "replans": max(queries - 1, 0),
                   "status": REACHED if reached else UNREACHABLE}  # fmt: skip
        return self._row(cell, rep, params, n_true, len(centers) - n_true, summary, diag, seconds)

    def run(self, start: int, stop: int):
        """Rows of trials ``[start, stop)`` (canonical order) as a :class:`pyarrow.Table`."""
        import pyarrow as pa

        reps = self.design.replications
        rows = []
        with _quiet_hard_core():
            for t in range(start, stop):
                with deferred():  # Ctrl-C stops between trials, never inside a kernel
                    rows.append(self._trial(*divmod(t, reps)))
        cols = {f.name: [r[f.name] for r in rows] for f in self.schema}
        return pa.Table.from_pydict(cols, schema=self.schema)

    def warm(self) -> None:
        """Compile or load every kernel a trial of this design uses (one trial of cell 0)."""
        self.trial(0, 0)


@contextlib.contextmanager
def _quiet_hard_core() -> Iterator[None]:
    """Ignore :class:`~oopgis.errors.HardCoreWarning` inside the block.

    An unpackable hard core is expected in parts of the paper's grid: the row keeps the
    residual close pairs (``close_pairs``) instead of a warning per trial.
    """
    import warnings

    from ..errors import HardCoreWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HardCoreWarning)
        yield


_WORKER: dict = {}


def _worker_runner(design_data: dict, network_cache: str | None = None) -> TrialRunner:
    """Return this process's runner for a design, built and warmed once per process."""
    key = json.dumps([design_data, network_cache], sort_keys=True)
    runner = _WORKER.get(key)
    if runner is None:
        _WORKER.clear()
        runner = TrialRunner(Design.from_dict(design_data), network_cache=network_cache)
        runner.warm()
        _WORKER[key] = runner
    return runner


def _init_worker(design_data: dict | None, network_cache: str | None = None,
                 parent: int | None = None) -> None:  # fmt: skip
    """Process-pool initializer: build and warm the runner before the first chunk arrives.

    A shared pool (:func:`~oopgis.experiment.backends.process_pool`) passes None: each
    design's runner is built by its first chunk. ``parent`` is the pid of the process that
    owns the pool: the worker exits when that process is gone (killed, say), instead of
    lingering as an orphan.
    """
    import signal

    # Ctrl-C goes to the whole process group; the parent handles it and stops the pool
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if parent is not None:
        _watch_parent(parent)
    if design_data is not None:
        _worker_runner(design_data, network_cache)


def _watch_parent(parent: int, interval: float = 1.0) -> None:
    """Exit this process once ``parent`` is no longer its parent (a daemon thread polls)."""
    import threading
    import time

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(interval)
        os._exit(1)  # orphaned: nobody is left to take the rows

    threading.Thread(target=watch, name="oopgis-parent-watch", daemon=True).start()


def run_chunk(design_data: dict, chunk: int, start: int, stop: int,
              network_cache: str | None = None):  # fmt: skip
    """Worker entry point: ``(chunk, rows of trials [start, stop))`` as a pyarrow Table."""
    return chunk, _worker_runner(design_data, network_cache).run(start, stop)
