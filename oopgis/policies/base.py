"""The result of a traversal policy: walk, legs, disambiguation events and costs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "REACHED",
    "UNREACHABLE",
    "Traversal",
]


REACHED = "reached"
UNREACHABLE = "unreachable"


@dataclass(frozen=True, eq=False)
class Traversal:
    """One traversal of a network from ``source`` to ``target``.

    Attributes
    ----------
    policy : str
        Name of the policy that produced it (``"rd"``, ``"optimistic"``, ``"clairvoyant"``).
    status : str
        ``"reached"``, or ``"unreachable"`` when the target became unreachable (costs so far).
    source, target : int
        Node indices.
    walk : numpy.ndarray
        Vertex sequence actually walked, starting at ``source``.
    length : float
        ``L``: length walked along the network.
    disambiguation_cost : float
        Sum of ``c(x)`` over disambiguated obstacles.
    cost : float
        ``C = L + disambiguation_cost``.
    replans : int
        Shortest-path recomputations after the first plan (one per reset).
    leg_starts : numpy.ndarray
        Index into ``walk`` where each leg (plan) begins; leg ``i`` spans
        ``walk[leg_starts[i] : leg_starts[i + 1] + 1]``.
    event_step, event_vertex, event_obstacle : numpy.ndarray
        For each disambiguation: the index into ``walk`` and the vertex where it happened, and
        the obstacle id.
    event_true : numpy.ndarray
        bool outcome of each disambiguation (True: the obstacle is truly blocking).
    event_cost, event_cumulative : numpy.ndarray
        The cost paid, and ``L + disambiguation cost`` so far after paying it.
    """

    policy: str
    status: str
    source: int
    target: int
    walk: np.ndarray
    length: float
    disambiguation_cost: float
    replans: int
    leg_starts: np.ndarray
    event_step: np.ndarray
    event_vertex: np.ndarray
    event_obstacle: np.ndarray
    event_true: np.ndarray
    event_cost: np.ndarray
    event_cumulative: np.ndarray

    @property
    def cost(self) -> float:
        """Total traversal cost ``C = L + Σ c(x)``."""
        return self.length + self.disambiguation_cost

    @property
    def n_disambiguations(self) -> int:
        """Number of disambiguations ``N_dis``."""
        return len(self.event_obstacle)

    @property
    def reached(self) -> bool:
        """True when the walk ended at the target."""
        return self.status == REACHED

    def legs(self) -> list[np.ndarray]:
        """Return the walk split at each replan: one vertex array per leg."""
        bounds = list(self.leg_starts) + [len(self.walk) - 1]
        return [self.walk[a : b + 1] for a, b in zip(bounds[:-1], bounds[1:], strict=True)]

    @property
    def events(self):
        """The disambiguation events as a :class:`pandas.DataFrame`."""
        import pandas as pd

        return pd.DataFrame(
            {
                "order": np.arange(self.n_disambiguations, dtype=np.int64),
                "step": self.event_step,
                "vertex": self.event_vertex,
                "obstacle": self.event_obstacle,
                "outcome": np.where(self.event_true, "true", "false"),
                "cost": self.event_cost,
                "cumulative_cost": self.event_cumulative,
            }
        )

    def summary(self) -> dict:
        """Return the JSON summary of the traversal.

        Its keys: ``cost``, ``length``, ``disambiguation_cost``, ``n_disambiguations``,
        ``replans``, ``status``.
        """
        return {
            "cost": float(self.cost),
            "length": float(self.length),
            "disambiguation_cost": float(self.disambiguation_cost),
            "n_disambiguations": int(self.n_disambiguations),
            "replans": int(self.replans),
            "status": self.status,
        }
