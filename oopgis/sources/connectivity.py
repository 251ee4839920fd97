"""Connectivity of a network: component labels and reachability along the allowed arcs."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import NetworkError
from ..network import Network

__all__ = ["check_connected", "components", "reaches"]


def components(network: Network, *, strong: bool | None = None) -> np.ndarray:
    """Connected-component label of every node (cached on the network).

    Parameters
    ----------
    network : Network
        The network.
    strong : bool, optional
        Strongly connected components (along the allowed arcs: each node of one reaches every
        other) rather than weakly connected ones; default: whether the network is directed.
        Undirected, both are the connected components.

    Returns
    -------
    numpy.ndarray
        ``(N,)`` int labels.
    """
    strong = network.directed if strong is None else bool(strong)
    key = "strong_components" if strong and network.directed else "components"
    labels = network.workspace.get(key)
    if labels is None:
        from scipy.sparse.csgraph import connected_components

        _, labels = connected_components(
            _arc_matrix(network), directed=key == "strong_components", connection="strong"
        )
        labels.setflags(write=False)
        network.workspace[key] = labels
    return labels


def _arc_matrix(network: Network) -> Any:
    """Return the allowed arcs as a sparse ``(N, N)`` matrix (both arcs of an undirected edge)."""
    from scipy.sparse import csr_matrix

    n = network.n_nodes
    data = np.ones(len(network.indices), dtype=np.int8)
    return csr_matrix((data, network.indices, network.indptr), shape=(n, n))


def reaches(network: Network, source: int, target: int) -> bool:
    """Whether ``target`` can be reached from ``source`` along the allowed arcs.

    Parameters
    ----------
    network : Network
        The network (one-way edges only forwards when it is directed).
    source, target : int
        Node indices.

    Returns
    -------
    bool
    """
    if not network.directed:
        labels = components(network)
        return bool(labels[source] == labels[target])
    from scipy.sparse.csgraph import breadth_first_order

    order = breadth_first_order(
        _arc_matrix(network), int(source), directed=True, return_predecessors=False
    )
    return bool(np.isin(int(target), order))


def check_connected(network: Network, source: int, target: int) -> None:
    """Raise :class:`~oopgis.errors.NetworkError` unless ``target`` is reachable from ``source``.

    On a directed network reachability follows the one-way streets (``source`` → ``target``
    only). The one-line message gives both components' sizes and the remedy.
    """
    if network.directed:
        if not reaches(network, source, target):
            msg = (
                f"target node {target} of network {network.name!r} cannot be reached from "
                f"source node {source} along its one-way streets; pick other endpoints (the "
                "default ones lie in the largest strongly connected component)"
            )
            raise NetworkError(msg)
        return
    labels = components(network)
    if labels[source] != labels[target]:
        sizes = np.bincount(labels)
        msg = (
            f"source node {source} and target node {target} of network {network.name!r} are "
            f"not connected (components of {sizes[labels[source]]} and "
            f"{sizes[labels[target]]} nodes); pick endpoints in one component or keep only "
            "the largest component"
        )
        raise NetworkError(msg)
