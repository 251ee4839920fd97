"""Where a sweep's trials or a search's replications run (below both, so both can take it)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Execution"]


@dataclass(frozen=True)
class Execution:
    """Where a sweep's trials or a search's replications run; results never depend on it.

    The values are checked by the function that runs them (:func:`~oopgis.experiment.run_sweep`
    takes every backend, the optimisers ``"processes"`` and ``"dask"``).

    Attributes
    ----------
    backend : {"serial", "processes", "dask"}
        In-process loop, a local process pool (default), or Dask distributed.
    workers : int, optional
        Processes (or LocalCluster workers). Default: all cores for a sweep, 1 (in this
        process) for the optimisers.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:port``); dask backend only. Without
        it the dask backend starts a LocalCluster.
    """

    backend: str = "processes"
    workers: int | None = None
    scheduler: str | None = None


# documented (and imported by users) as oopgis.experiment.Execution
Execution.__module__ = "oopgis.experiment"
