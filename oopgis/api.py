"""The front door: one realization of a scenario, as GeoDataFrames or a GeoPackage.

In the osmnx manner, a notebook goes from a network to layers in a few lines::

    import oopgis as og

    scenario = og.paper_scenario()                    # or og.load_scenario("aguascalientes")
    composition = og.Composition.mixed_single(og.Strauss(50, 9, 0.0), n_true=25)
    result = og.run(scenario, composition, seed=3)    # sample the disks, walk RD
    layers = result.to_gdfs()                         # {"route": GeoDataFrame, ...}

:func:`run` draws its randomness as ``oopgis route --seed`` does (the trial ``(seed, rep)``
of :func:`oopgis.experiment.trial_rng`), so the same seed gives the same field and walk from
Python and from the command line.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .errors import InvalidParameterError
from .experiment import realize, trial_rng
from .obstacles import Composition, ObstacleField
from .policies import Traversal
from .scenarios import Scenario
from .scenarios.assemble import ScenarioRequest, assemble

if TYPE_CHECKING:
    import geopandas as gpd

__all__ = ["RunResult", "run"]


@dataclass(frozen=True)
class RunResult:
    """One realization: the scenario, the sampled field and the traversal.

    Attributes
    ----------
    scenario : Scenario
        The scenario walked (network, endpoints, window, defaults).
    field : ObstacleField
        The sampled obstacles.
    traversal : Traversal
        The walk, its events and costs.
    seconds : float
        Time to sample and traverse.
    """

    scenario: Scenario
    field: ObstacleField
    traversal: Traversal
    seconds: float

    @property
    def cost(self) -> float:
        """Return the traversal's cost ``C = L + Σ c(x)`` (in the network's unit)."""
        return float(self.traversal.cost)

    @property
    def reached(self) -> bool:
        """Tell whether the walk reached the target."""
        return bool(self.traversal.reached)

    def to_gdfs(self) -> dict[str, gpd.GeoDataFrame]:
        """Return the run's layers as GeoDataFrames, by the GeoPackage's layer names.

        ``network_nodes`` and ``network_edges`` are the network in osmnx's ``graph_to_gdfs``
        form (:meth:`Network.to_gdfs <oopgis.network.Network.to_gdfs>`); ``window``,
        ``obstacles`` (disk polygons), ``route``, ``route_legs`` and ``disambiguations`` have
        the columns of the GeoPackage layers. All are in the network's CRS.

        Returns
        -------
        dict of str to geopandas.GeoDataFrame
        """
        import geopandas as gpd

        network = self.scenario.network
        nodes, edges = network.to_gdfs()
        window = self.scenario.window
        frames = self.traversal.to_gdf(network)
        return {
            "network_nodes": nodes,
            "network_edges": edges,
            "window": gpd.GeoDataFrame(
                {"area": [window.area]}, geometry=[window.geometry], crs=network.crs
            ),  # fmt: skip
            "obstacles": self.field.to_gdf(),
            "route": frames.route,
            "route_legs": frames.legs,
            "disambiguations": frames.events,
        }

    def to_gpkg(self, path: str | os.PathLike) -> Path:
        """Write the run to a GeoPackage, as ``oopgis route --out`` does (atomically).

        Parameters
        ----------
        path : str or os.PathLike
            The ``.gpkg`` file; an existing file is never replaced by a half-written one.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        from .io import write_gpkg

        sc = self.scenario
        return write_gpkg(path, network=sc.network, field=self.field, traversal=self.traversal,
                          window=sc.window, snaps=sc.snaps)  # fmt: skip


def run(
    scenario: Scenario | str | os.PathLike,
    composition: Composition | str | None = None,
    *,
    seed: int = 0,
    rep: int = 0,
    policy: str = "rd",
    **options: Any,
) -> RunResult:
    """Sample an obstacle field in the scenario's window and walk it (RD by default).

    Parameters
    ----------
    scenario : Scenario, str or os.PathLike
        A scenario (:func:`~oopgis.scenarios.paper_scenario`,
        :func:`~oopgis.scenarios.real_scenario`), or a shipped scenario's name or a scenario
        file (:func:`~oopgis.scenarios.load_scenario`).
    composition : Composition or str, optional
        The obstacles (:class:`~oopgis.obstacles.Composition`). With a scenario name or
        file, a named placement of it instead (default: its ``regular`` placement, else its
        first with obstacles); required with a :class:`Scenario`.
    seed, rep : int
        The trial ``(seed, rep)``: rep 0 of seed ``s`` is ``oopgis route --seed s``.
    policy : {"rd", "optimistic", "clairvoyant"}
        The navigating policy.
    **options
        Passed to :func:`oopgis.experiment.realize` (``sensor``, ``radius``, ``cost``,
        ``marks``, ``penalty_mode``, ``disambiguate_at``).

    Returns
    -------
    RunResult

    Raises
    ------
    oopgis.errors.InvalidParameterError
        No composition for a :class:`Scenario`, or a placement name without a scenario file.
    """
    if not isinstance(scenario, Scenario):
        if composition is not None and not isinstance(composition, (str, Composition)):
            msg = f"composition must be a Composition or a placement name, got {composition!r}"
            raise InvalidParameterError(msg)
        name = composition if isinstance(composition, str) else None
        built = assemble(ScenarioRequest(scenario=scenario, placement=name))
        scenario = built.scenario
        composition = composition if isinstance(composition, Composition) else built.placement
    elif not isinstance(composition, Composition):
        msg = (
            "give the obstacles' Composition (e.g. og.Composition.mixed_single(og.Strauss(50, "
            "9, 0.0), n_true=25)); placement names belong to scenario files"
        )
        raise InvalidParameterError(msg)
    if composition is None:
        msg = "the scenario file has no placement with obstacles; give a Composition"
        raise InvalidParameterError(msg)
    real = realize(scenario, composition, trial_rng(seed, rep), policy=policy, **options)
    return RunResult(scenario, real.field, real.traversal, real.seconds)
