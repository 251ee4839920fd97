"""The result of a traversal policy: walk, legs, disambiguation events and costs."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import shapely

if TYPE_CHECKING:
    import geopandas as gpd
    import pyproj

    from ..network import Network

__all__ = [
    "REACHED",
    "UNREACHABLE",
    "Traversal",
    "TraversalFrames",
]


REACHED = "reached"
UNREACHABLE = "unreachable"


class TraversalFrames(NamedTuple):
    """The GeoDataFrames of a traversal (:meth:`Traversal.to_gdf`).

    Attributes
    ----------
    route : geopandas.GeoDataFrame
        The walk: one LineString with its costs (the GeoPackage layer ``route``).
    legs : geopandas.GeoDataFrame
        The walk split at each replan (layer ``route_legs``).
    events : geopandas.GeoDataFrame
        The disambiguations, points at their vertices (layer ``disambiguations``).
    """

    route: gpd.GeoDataFrame
    legs: gpd.GeoDataFrame
    events: gpd.GeoDataFrame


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

    def to_gdf(self, network: Network) -> TraversalFrames:
        """Return the walk, its legs and its events as GeoDataFrames in the network's CRS.

        The same content as the GeoPackage layers ``route``, ``route_legs`` and
        ``disambiguations`` of :func:`oopgis.io.write_gpkg` (which writes these frames):

        - ``route``: one LineString following the real edge shapes, with ``policy``,
          ``status``, ``cost`` (C), ``length`` (L), ``disambiguation_cost``,
          ``n_disambiguations``, ``replans``, ``source`` and ``target``; a walk of a single
          vertex is a degenerate two-point line on that vertex.
        - ``legs``: one LineString per leg of :meth:`legs`, with ``leg``, ``start_vertex``,
          ``end_vertex`` and ``length``.
        - ``events``: one point per disambiguation at its vertex, the columns of
          :attr:`events`.

        On OpenStreetMap networks each node index (``source``, ``target``, ``start_vertex``,
        ``end_vertex``, ``vertex``) is followed by the node's OSM id (``source_osmid``,
        ``target_osmid``, ``start_osmid``, ``end_osmid``, ``vertex_osmid``; NA for the nodes
        oopgis made, such as the split point of an edge snap:
        :meth:`Network.osm_node_ids <oopgis.network.Network.osm_node_ids>`); other networks
        have no such column.

        Parameters
        ----------
        network : Network
            The network the traversal walked.

        Returns
        -------
        TraversalFrames
            ``(route, legs, events)``, a named tuple.

        Raises
        ------
        oopgis.errors.InvalidParameterError
            When the walk does not follow edges of ``network``.
        """
        return TraversalFrames(
            route=_route_frame(network, self),
            legs=_legs_frame(network, self),
            events=_events_frame(network, self),
        )


# -- GeoDataFrame builders (shared with the GeoPackage layers of oopgis.io) -----------------------
def _frame(columns: dict, geometry: Any, crs: pyproj.CRS | None) -> gpd.GeoDataFrame:
    import geopandas as gpd

    geom = gpd.GeoSeries(np.asarray(geometry, dtype=object), crs=crs)
    return gpd.GeoDataFrame(columns, geometry=geom, crs=crs)


def _line(coords: np.ndarray) -> shapely.LineString:
    return shapely.linestrings(np.asarray(coords, dtype=np.float64).reshape(-1, 2))


def _with_osmids(network: Network, cols: dict, names: dict[str, str]) -> dict:
    """Insert the OSM node id column ``names[c]`` after each node index column ``c``.

    Only on OpenStreetMap networks (:meth:`Network.osm_node_ids`): the ids osmnx keys its
    nodes by, for joining; ``cols`` as it is elsewhere.
    """
    osmid = network.osm_node_ids()
    if osmid is None:
        return cols
    out = {}
    for key, value in cols.items():
        out[key] = value
        if key in names:
            out[names[key]] = osmid[np.asarray(value, dtype=np.int64)]
    return out


def _route_frame(network: Network, traversal: Traversal) -> gpd.GeoDataFrame:
    coords = network.walk_coordinates(traversal.walk)
    names = {"source": "source_osmid", "target": "target_osmid"}
    return _frame(
        _with_osmids(
            network,
            {
                "policy": [str(traversal.policy)],
                "status": [str(traversal.status)],
                "cost": [float(traversal.cost)],
                "length": [float(traversal.length)],
                "disambiguation_cost": [float(traversal.disambiguation_cost)],
                "n_disambiguations": np.array([traversal.n_disambiguations], dtype=np.int64),
                "replans": np.array([traversal.replans], dtype=np.int64),
                "source": np.array([traversal.source], dtype=np.int64),
                "target": np.array([traversal.target], dtype=np.int64),
            },
            names,
        ),  # fmt: skip
        np.array([_line(coords)], dtype=object),
        network.crs,
    )


def _legs_frame(network: Network, traversal: Traversal) -> gpd.GeoDataFrame:
    legs = traversal.legs()
    geoms = np.array([_line(network.walk_coordinates(leg)) for leg in legs], dtype=object)
    lengths = [float(network.length[network.walk_edges(leg)].sum()) for leg in legs]
    names = {"start_vertex": "start_osmid", "end_vertex": "end_osmid"}
    return _frame(
        _with_osmids(
            network,
            {
                "leg": np.arange(len(legs), dtype=np.int64),
                "start_vertex": np.array([int(leg[0]) for leg in legs], dtype=np.int64),
                "end_vertex": np.array([int(leg[-1]) for leg in legs], dtype=np.int64),
                "length": np.array(lengths, dtype=np.float64),
            },
            names,
        ),  # fmt: skip
        geoms,
        network.crs,
    )


def _events_frame(network: Network, traversal: Traversal) -> gpd.GeoDataFrame:
    ev = traversal.events
    cols = {
        "order": ev["order"].to_numpy(np.int64),
        "step": ev["step"].to_numpy(np.int64),
        "vertex": ev["vertex"].to_numpy(np.int64),
        "obstacle": ev["obstacle"].to_numpy(np.int64),
        "outcome": ev["outcome"].to_numpy(object),
        "cost": ev["cost"].to_numpy(np.float64),
        "cumulative_cost": ev["cumulative_cost"].to_numpy(np.float64),
    }
    where = shapely.points(network.xy[cols["vertex"]])
    return _frame(_with_osmids(network, cols, {"vertex": "vertex_osmid"}), where, network.crs)
