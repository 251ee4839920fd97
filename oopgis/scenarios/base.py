"""A routing scenario: network, endpoints, insertion window and obstacle defaults."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..network import Network
from ..obstacles import SensorModel
from ..sources.endpoints import Snap
from ..window import Window

__all__ = ["Scenario"]


@dataclass(frozen=True)
class Scenario:
    """Everything a realization needs besides the obstacle pattern.

    The paper's lattice defaults come from :func:`oopgis.scenarios.paper_scenario`
    (101 × 101 8-adjacency grid, ``s = (50, 100)``, ``t = (50, 1)``, window [10, 90]²,
    ``r = 4.5``, ``c = 5``, marks Beta(6, 2) / Beta(2, 6), penalty factor ½); real networks
    build theirs with :func:`oopgis.scenarios.real_scenario`.

    Attributes
    ----------
    network : Network
        The network (metric CRS).
    source, target : int
        Node indices of the endpoints.
    window : Window
        Insertion window, in the network's CRS.
    radius, cost : float
        Default disk radius and disambiguation cost.
    sensor : SensorModel
        Beta sensor marks.
    penalty_factor : float
        The ½ of eq. (2.1).
    name : str
        Scenario name carried into outputs.
    snaps : tuple of Snap, optional
        Real networks (:func:`~oopgis.scenarios.real_scenario`): how the source and the
        target snapped onto the network (:class:`~oopgis.sources.endpoints.Snap`; an edge
        snap's ``node`` is ``source`` or ``target`` on :attr:`network`, the copy split at the
        projections; an endpoint given as a node index is that node, 0 m away); ``None`` on
        the paper's lattice.
    """

    network: Network
    source: int
    target: int
    window: Window
    radius: float = 4.5
    cost: float = 5.0
    sensor: SensorModel = field(default_factory=SensorModel)
    penalty_factor: float = 0.5
    name: str = "paper-lattice"
    snaps: tuple[Snap, Snap] | None = None
