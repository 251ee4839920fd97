"""Several placements on one network in one GeoPackage: shared layers, one layer group each."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from .._files import check_writable
from ..errors import InvalidParameterError
from ..network import Network
from ..obstacles import ObstacleField
from ..policies.base import Traversal
from ..window import Window
from ._layers import (
    _ENCODING_NOTE,
    _NAME_RE,
    _NO_INDEX_NOTE,
    _Batches,
    _check_crs,
    _edges_layer,
    _endpoints_layer,
    _has_source,
    _nodes_layer,
    _obstacles_layer,
    _window_layer,
    _window_type,
)
from .write import NODES_LAYER, RUN_TABLE, _extra_table, _run_table, _write_layers

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ..sources.endpoints import Snap

__all__ = ["COMPARE_LAYERS", "write_compare_gpkg"]


#: The per-placement layers of :func:`write_compare_gpkg`, each named ``<label>_<layer>``.
COMPARE_LAYERS = ("obstacles", "route", "route_legs", "disambiguations")


def write_compare_gpkg(
    path: str | os.PathLike,
    *,
    network: Network,
    runs: Mapping[str, tuple[ObstacleField, Traversal]],
    window: Window | None = None,
    run: Mapping[str, Any] | None = None,
    tables: Mapping[str, pd.DataFrame] | None = None,
    snaps: Sequence[Snap] | None = None,
) -> Path:
    """Write several placements on one network to a GeoPackage 1.3 file, atomically.

    The shared layers are those of :func:`.write_gpkg`: ``network_edges`` (and
    ``network_nodes`` for networks from a source), ``window`` and ``endpoints``; then, for
    each placement ``label``, a group of layers ``<label>_obstacles``, ``<label>_route``,
    ``<label>_route_legs`` and ``<label>_disambiguations`` with the fields of their
    :func:`.write_gpkg` namesakes; the ``run`` table, the extra ``tables`` and the default
    QGIS styles of every layer in ``layer_styles``.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.gpkg`` file; an existing file is replaced.
    network : Network
        The network every placement was routed on.
    runs : mapping of str to (ObstacleField, Traversal)
        Placement label (an identifier) → its field and traversal, in layer order; every
        traversal has the same source and target.
    window : Window, optional
        The insertion window shared by the placements.
    run : mapping, optional
        Items of the ``run`` table (as :func:`.write_gpkg`).
    tables : mapping of str to pandas.DataFrame, optional
        Extra attribute-only tables (e.g. the compare table).
    snaps : sequence of Snap, optional
        How the source and the target snapped (as :func:`.write_gpkg`).

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        ``path`` cannot be written (checked before any work) or writing fails.
    oopgis.errors.CRSError
        A field or the window in another CRS than the network's.
    oopgis.errors.InvalidParameterError
        No run, a label that is not an identifier, traversals with different endpoints or not
        fitting the network, or invalid ``run``/``tables``.
    """
    from .._styles import STYLED_LAYERS, styles_table

    dest = check_writable(path)
    crs = network.crs
    if not runs:
        msg = "write_compare_gpkg needs at least one placement in runs"
        raise InvalidParameterError(msg)
    if window is not None:
        _check_crs("window", window.crs, crs)
    ends = {(int(t.source), int(t.target)) for _, t in runs.values()}
    if len(ends) != 1:
        msg = f"the placements' traversals have different endpoints {sorted(ends)}"
        raise InvalidParameterError(msg)
    first = next(iter(runs.values()))[1]
    for node in ends.pop():
        if not 0 <= node < network.n_nodes:
            msg = f"traversal endpoint {node} is not a node of network {network.name!r}"
            raise InvalidParameterError(msg)
    edges_layer, edge_report = _edges_layer(network)
    layers: list[tuple[str, Any, str | None]] = [("network_edges", edges_layer, "LineString")]
    if _has_source(network):
        layers.append((NODES_LAYER, _nodes_layer(network), "Point"))
    layers += [
        ("window", _window_layer(window, crs), _window_type(window)),
        ("endpoints", _endpoints_layer(network, first, snaps), "Point"),
    ]
    styled = {name: name for name, _, _ in layers}
    for label, (fld, trav) in runs.items():
        if not isinstance(label, str) or not _NAME_RE.match(label):
            msg = f"placement labels must be identifiers (letters, digits, _), got {label!r}"
            raise InvalidParameterError(msg)
        _check_crs(f"obstacle field of {label!r}", fld.crs, crs)
        frames = trav.to_gdf(network)
        group = (
            ("obstacles", _obstacles_layer(fld, trav, crs), "Polygon"),
            ("route", frames.route, "LineString"),
            ("route_legs", frames.legs, "LineString"),
            ("disambiguations", frames.events, "Point"),
        )
        for base, frame, gtype in group:
            layers.append((f"{label}_{base}", frame, gtype))
            styled[f"{label}_{base}"] = base
    layers.append((RUN_TABLE, _run_table(run, network, edge_report), None))
    for name, df in (tables or {}).items():
        if name.lower() in {n.lower() for n in styled}:
            msg = f"table name {name!r} clashes with a layer of the compare file"
            raise InvalidParameterError(msg)
        layers.append((name, _extra_table(name, df), None))
    styles = styles_table(styled.values())  # one row per styled layer, in layer order
    styles["f_table_name"] = [n for n, base in styled.items() if base in STYLED_LAYERS]
    layers.append(("layer_styles", styles, None))
    attribution = network.attribution or ""
    descriptions = {}
    notes = [attribution, _ENCODING_NOTE if edge_report is not None else ""]
    if isinstance(edges_layer, _Batches):
        notes.append(_NO_INDEX_NOTE.format(batch=edges_layer.size, n=edges_layer.n))
    if any(notes[1:]):
        descriptions["network_edges"] = ". ".join(t for t in notes if t)
    _write_layers(dest, layers, crs, attribution, descriptions)
    return dest
