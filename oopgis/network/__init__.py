"""Networks as plain arrays in a metric CRS: coordinates, edges, lengths, CSR adjacency.

:class:`Network` (and its routing helpers) lives in :mod:`.core`; its conversions to and from
networkx and osmnx graphs in :mod:`.graphs`, to and from GeoDataFrames in :mod:`.frames`
(each also a method of :class:`Network`).
"""

from __future__ import annotations

from .core import HEURISTICS, LOCAL_UNIT, OSM_ATTRIBUTION, WEIGHTS, Network, oneway_flags

__all__ = ["HEURISTICS", "LOCAL_UNIT", "OSM_ATTRIBUTION", "WEIGHTS", "Network", "oneway_flags"]
