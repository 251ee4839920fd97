"""GeoPackage output of a run, of sampled obstacles and of any layers, written atomically.

Every GeoPackage carries the default QGIS styles of its layers (``layer_styles``), written in
the same atomic step; :func:`write_table` writes plain tables (Parquet, CSV).
"""

from __future__ import annotations

import os
import sqlite3
import warnings
from collections.abc import Iterable, Mapping
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import pyproj
import shapely

from .._files import atomic_path, check_writable
from .._styles import styles_layer
from ..errors import InvalidParameterError, OutputError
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
    _crs_text,
    _edges_layer,
    _endpoints_layer,
    _gdf,
    _has_source,
    _nodes_layer,
    _obstacles_layer,
    _scalar,
    _window_layer,
    _window_type,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ..sources.endpoints import Snap

__all__ = [
    "LAYERS",
    "NODES_LAYER",
    "RUN_RESERVED",
    "RUN_TABLE",
    "SPATIAL_LAYERS",
    "UNDEFINED_SRS",
    "write_gpkg",
    "write_layers",
    "write_obstacles",
    "write_table",
]


#: The spatial layers of a run file, in the order they are written.
SPATIAL_LAYERS = (
    "network_edges",
    "window",
    "obstacles",
    "route",
    "route_legs",
    "disambiguations",
    "endpoints",
)
#: The attribute-only table holding the run's parameters and provenance.
RUN_TABLE = "run"
#: Every layer :func:`write_gpkg` always writes (extra ``tables`` come after these).
LAYERS = (*SPATIAL_LAYERS, RUN_TABLE)
#: The nodes layer, written (after ``network_edges``) for networks from a source: those with
#: node ids or edge attributes (OSM, line layers, rasters), not lattices.
NODES_LAYER = "network_nodes"
#: Columns of the ``run`` table that :func:`write_gpkg` fills itself (``edge_attributes`` only
#: for networks with source attributes).
RUN_RESERVED = ("oopgis_version", "created", "attribution", "crs", "edge_attributes")

_GPKG_VERSION = "1.3"


def _run_table(
    run: Mapping | None, network: Network | None, edge_attributes: str | None = None
) -> pd.DataFrame:
    from .._version import __version__

    run = dict(run or {})
    reserved = {name.lower() for name in (*RUN_RESERVED, "fid")}
    seen: set[str] = set()
    for key in run:
        if not isinstance(key, str) or not _NAME_RE.match(key):
            msg = f"run keys must be identifiers (letters, digits, _), got {key!r}"
            raise InvalidParameterError(msg)
        if key.lower() in reserved:
            msg = f"run key {key!r} is reserved; write_gpkg fills {', '.join(RUN_RESERVED)}"
            raise InvalidParameterError(msg)
        if key.lower() in seen:
            msg = f"run key {key!r} repeats another key up to case (GeoPackage fields ignore case)"
            raise InvalidParameterError(msg)
        seen.add(key.lower())
    row = {key: _scalar(value) for key, value in run.items()}
    row.update(
        oopgis_version=__version__,
        created=datetime.now(timezone.utc).isoformat(timespec="seconds"),
        attribution=(network.attribution or "") if network is not None else "",
        crs=_crs_text(network.crs if network is not None else run.pop("_crs", None)),
    )
    if edge_attributes is not None:
        row["edge_attributes"] = edge_attributes
    if network is not None and "unit" not in {key.lower() for key in row}:
        row["unit"] = network.unit  # of the costs and lengths: m, s or lattice units
    # a lone None has no type: store it as a NULL text field
    return pd.DataFrame(
        {k: pd.array([v], dtype="string") if v is None else [v] for k, v in row.items()}
    )


def _extra_table(name: Any, df: Any) -> pd.DataFrame:
    taken = {n.lower() for n in (*LAYERS, NODES_LAYER)}
    if not isinstance(name, str) or not _NAME_RE.match(name):
        msg = f"table names must be identifiers (letters, digits, _), got {name!r}"
        raise InvalidParameterError(msg)
    if name.lower() in taken:
        msg = (
            f"table name {name!r} clashes with a layer of the run file "
            f"({', '.join((*LAYERS, NODES_LAYER))})"
        )
        raise InvalidParameterError(msg)
    if not isinstance(df, pd.DataFrame):
        msg = f"table {name!r} must be a pandas.DataFrame, got {type(df).__name__}"
        raise InvalidParameterError(msg)
    out = df.copy()
    for col in out.columns:
        if out[col].dtype == object:
            out[col] = [_scalar(v) for v in out[col]]
    return out


# -- public API -----------------------------------------------------------------------------------
def write_gpkg(
    path: str | os.PathLike,
    *,
    network: Network,
    field: ObstacleField,
    traversal: Traversal,
    window: Window | None = None,
    run: Mapping[str, Any] | None = None,
    tables: Mapping[str, pd.DataFrame] | None = None,
    snaps: Sequence[Snap] | None = None,
) -> Path:
    """Write one run to a GeoPackage 1.3 file, atomically.

    Layers (CRS = ``network.crs``; a network without CRS is written with no CRS, the
    "Undefined SRS" record :data:`UNDEFINED_SRS`, ``srs_id = 99999``):

    - ``network_edges`` (LineString): ``edge`` (the row of ``network.edges``), ``u``, ``v``
      (node indices, the ``node`` of ``network_nodes``), ``length``, ``connector`` (for a
      network split at its endpoints: the edge joins a given point to the network, off it;
      source attributes NULL); then, for a network with
      source attributes (:attr:`Network.edge_data`: OSM ``osmid``, ``name``, ``highway``,
      ``oneway``, ``maxspeed``...; a line layer's fields), one field per attribute. Numbers,
      booleans and text keep their type (empty values are NULL); list and dict values (OSM
      ``osmid`` lists after simplification) are JSON text, and in a column holding such values
      or mixing text with other values the non-text values are JSON text too (text stays as
      it is: ``"Avenida"`` and ``'["Avenida", "Calle 5"]'``). The layer description says so.
      An attribute named like one of the fields above (or ``fid``/``geom``/``geometry``, or
      repeating another up to case) is written as ``source_<name>``; the ``run`` table's
      ``edge_attributes`` says what was written, renamed or, if its values cannot be
      converted, left out.
    - ``network_nodes`` (Point), for networks from a source (with node ids or edge
      attributes: OSM, line layers, rasters; not lattices): ``node`` (index into
      ``network.xy``), on OpenStreetMap networks ``osmid`` (the OSM node id, the key of
      osmnx's graphs; NULL for the nodes oopgis made: midpoints splitting parallel edges,
      the split points and given points of edge snaps;
      :meth:`Network.osm_node_ids`), ``source_id`` (:attr:`Network.node_ids`, every node's
      key in :meth:`Network.to_osmnx` including oopgis's own negative ones: the OSM node
      id, raster cell id...; ``node`` when the source has none), ``x``, ``y``, ``degree``
      (incident edges). Line layers, rasters and lattices have no ``osmid`` column.
    - ``window`` (Polygon/MultiPolygon): the insertion window and its ``area``; created empty
      when ``window`` is None, so every run file has the same layers.
    - ``obstacles`` (Polygon, disks with 16 segments per quarter circle; the exact centres are
      the fields): ``id``, ``x``, ``y``, ``radius``, ``truth``, ``p``, ``cost``,
      ``disambiguated``, ``order`` (position in the disambiguation sequence from 0, **NULL**
      when not disambiguated) and ``outcome`` (``"true"``/``"false"``, NULL when not
      disambiguated).
    - ``route`` (LineString, one feature): the walk, with ``policy``, ``status``, ``cost`` (C),
      ``length`` (L), ``disambiguation_cost``, ``n_disambiguations``, ``replans``, ``source``,
      ``target`` (node indices; on OpenStreetMap networks each followed by its OSM id,
      ``source_osmid``, ``target_osmid``, NULL for a node oopgis made). A walk of a single
      vertex (source = target, or stuck at the source) is written as a degenerate two-point
      line on that vertex, so the layer always has its row.
    - ``route_legs`` (LineString): one feature per leg of :meth:`Traversal.legs`, with ``leg``,
      ``start_vertex``, ``end_vertex`` (on OSM networks with ``start_osmid``, ``end_osmid``),
      ``length`` (sum of the walked edges' lengths); a single-vertex leg is a degenerate
      two-point line like the route.
    - ``disambiguations`` (Point, at the event vertex): ``order``, ``step``, ``vertex`` (on
      OSM networks with ``vertex_osmid``), ``obstacle``, ``outcome``, ``cost``,
      ``cumulative_cost``; created empty (with its fields) when nothing was disambiguated.
    - ``endpoints`` (Point, at the endpoint nodes: the given points when their connectors
      are walked): ``role`` (``"source"``/``"target"``), ``node``, ``snap`` (``"edge"``,
      ``"node"`` or ``"default"``), ``connector`` (metres from the given point to where it
      meets the network) and ``counted`` (the connector is in L and C); the last three from
      ``snaps``, or a connector edge at the node, else NULL. On OpenStreetMap networks also
      ``osmid`` after ``node`` (the node's OSM id; NULL for an edge snap's given point or
      split point, which is no OSM node) and ``edge_osmid`` last (edge snaps: the OSM way id
      of the edge snapped onto, as ``network_edges`` has it in ``osmid``, JSON text where
      that column holds merged ways' lists, so the two join; NULL for node and default
      snaps).
    - ``run`` (attribute-only table, one row): the ``run`` items plus ``oopgis_version``,
      ``created`` (UTC, ISO 8601), ``attribution``, ``crs`` (WKT, or ``"local"``) and, for
      a network with source attributes, ``edge_attributes``. Non-scalar values are
      JSON-encoded.
    - one attribute-only table per item of ``tables``.

    When straight edges are replaced by real geometries (OSM, rasters) the route and legs follow
    those shapes. A non-empty ``network.attribution`` is stored as every layer's description
    (``gpkg_contents.description``; ``network_edges`` adds the attribute encoding) and in the
    ``run`` table.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.gpkg`` file; an existing file is replaced.
    network : Network
        The network routed on.
    field : ObstacleField
        The obstacles (same CRS as the network, or none).
    traversal : Traversal
        A traversal of ``network`` among ``field``.
    window : Window, optional
        The insertion window (same CRS as the network, or none).
    run : mapping, optional
        Parameters and provenance for the ``run`` table (seed, composition, ...); keys must be
        identifiers and may not be one of :data:`RUN_RESERVED`.
    tables : mapping of str to pandas.DataFrame, optional
        Extra attribute-only tables (e.g. a per-realization ``reps`` table).
    snaps : sequence of Snap, optional
        How the source and the target snapped onto the network
        (:attr:`Scenario.snaps <oopgis.scenarios.Scenario.snaps>`), for the ``endpoints``
        layer.

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        When ``path`` cannot be written (checked before any work) or writing fails; no partial
        file is left and an existing file at ``path`` is kept.
    oopgis.errors.CRSError
        When the field or window CRS differs from the network's.
    oopgis.errors.InvalidParameterError
        When the traversal does not fit the network or field, or ``run``/``tables`` are invalid.
    """
    dest = check_writable(path)
    crs = network.crs
    _check_crs("obstacle field", field.crs, crs)
    if window is not None:
        _check_crs("window", window.crs, crs)
    for role in ("source", "target"):
        node = int(getattr(traversal, role))
        if not 0 <= node < network.n_nodes:
            msg = f"traversal {role} {node} is not a node of network {network.name!r}"
            raise InvalidParameterError(msg)
    edges_layer, edge_report = _edges_layer(network)
    window_layer = _window_layer(window, crs)
    obstacles_layer = _obstacles_layer(field, traversal, crs)
    frames = traversal.to_gdf(network)
    attribution = network.attribution or ""
    layers: list[tuple[str, Any, str | None]] = [("network_edges", edges_layer, "LineString")]
    if _has_source(network):
        layers.append((NODES_LAYER, _nodes_layer(network), "Point"))
    layers += [
        ("window", window_layer, _window_type(window)),
        ("obstacles", obstacles_layer, "Polygon"),
        ("route", frames.route, "LineString"),
        ("route_legs", frames.legs, "LineString"),
        ("disambiguations", frames.events, "Point"),
        ("endpoints", _endpoints_layer(network, traversal, snaps), "Point"),
        (RUN_TABLE, _run_table(run, network, edge_report), None),
    ]
    for name, df in (tables or {}).items():
        layers.append((name, _extra_table(name, df), None))
    descriptions = {}
    notes = [attribution, _ENCODING_NOTE if edge_report is not None else ""]
    if isinstance(edges_layer, _Batches):
        notes.append(_NO_INDEX_NOTE.format(batch=edges_layer.size, n=edges_layer.n))
    if any(notes[1:]):
        descriptions["network_edges"] = ". ".join(t for t in notes if t)
    layers.append(styles_layer(layers))  # default QGIS styles, in the same atomic write
    _write_layers(dest, layers, crs, attribution, descriptions)
    return dest


def _write_layers(
    dest: Path,
    layers: list,
    crs: pyproj.CRS | None,
    description: str,
    descriptions: Mapping[str, str] | None = None,
) -> None:
    """Write ``(name, frame, geometry type or None)`` layers to ``dest`` atomically.

    Every layer gets ``description`` unless ``descriptions`` names its own.
    """
    import pyogrio

    spatial_opts = {"SRID": "-1"} if crs is None and _gdal_at_least(3, 9) else {}
    with atomic_path(dest) as tmp:
        try:
            for i, (name, df, gtype) in enumerate(layers):
                text = (descriptions or {}).get(name, description)
                opts = {"DESCRIPTION": text} if text else {}
                kwargs: dict[str, Any] = {}
                if gtype is not None:
                    opts.update(spatial_opts)
                    kwargs["geometry_type"] = gtype
                batches = df if isinstance(df, _Batches) else (df,)
                if isinstance(df, _Batches):
                    opts["SPATIAL_INDEX"] = "NO"
                for j, batch in enumerate(batches):
                    with warnings.catch_warnings():
                        # pyogrio warns for every layer without CRS: the local frame here
                        warnings.filterwarnings(
                            "ignore", message=".*crs.*not provided", category=UserWarning
                        )
                        pyogrio.write_dataframe(
                            batch,
                            str(tmp),
                            layer=name,
                            driver="GPKG",
                            dataset_options={"VERSION": _GPKG_VERSION} if i == j == 0 else None,
                            layer_options=(opts or None) if j == 0 else None,
                            append=j > 0,
                            **kwargs,
                        )
            if crs is None:
                _mark_undefined_srs(tmp)
        except (
            OSError,
            sqlite3.Error,
            pyogrio.errors.DataSourceError,
            pyogrio.errors.DataLayerError,
        ) as exc:
            msg = f"cannot write GeoPackage {str(dest)!r}: {exc}"
            raise OutputError(msg) from exc


#: The ``gpkg_spatial_ref_sys`` row of the layers of a network without CRS (the lattice's
#: local frame): GDAL's own "Undefined SRS" record (``srs_id`` 99999), with GeoPackage's
#: ``undefined`` definition. GDAL >= 3.9 reads it as no CRS by its name, and QGIS then draws
#: the layers as they are, marked "no CRS". An engineering CRS (GeoPackage's ``srs_id = -1``,
#: GDAL's own 99999 record with a WKT, or any explicit ``ENGCRS``) becomes the project's CRS in
#: QGIS 3.22, which then fails to transform it to WGS 84 and to its ellipsoid's CRS and puts
#: "No transform available between ..." in the message bar; ``srs_id = 0`` is GeoPackage's
#: undefined *geographic* SRS, which would read the lattice as degrees.
UNDEFINED_SRS = {
    "srs_name": "Undefined SRS",
    "srs_id": 99999,
    "organization": "GDAL",
    "organization_coordsys_id": 99999,
    "definition": "undefined",
    "description": "undefined Cartesian frame: no CRS, coordinates in the network's own units",
}


def _mark_undefined_srs(path: Path) -> None:
    """Give the feature tables of ``path`` the :data:`UNDEFINED_SRS` record (no CRS)."""
    row = UNDEFINED_SRS
    con = sqlite3.connect(path)
    try:
        with con:
            # GDAL < 3.9 wrote its own record there (a WKT that reads as an engineering CRS)
            con.execute("DELETE FROM gpkg_spatial_ref_sys WHERE srs_id = ?", (row["srs_id"],))
            con.execute(
                "INSERT INTO gpkg_spatial_ref_sys (srs_name, srs_id, organization, "
                "organization_coordsys_id, definition, description) VALUES (?, ?, ?, ?, ?, ?)",
                tuple(row[k] for k in (
                    "srs_name", "srs_id", "organization", "organization_coordsys_id",
                    "definition", "description",
                )),
            )  # fmt: skip
            features = "SELECT table_name FROM gpkg_contents WHERE data_type = 'features'"
            for table in ("gpkg_contents", "gpkg_geometry_columns"):
                con.execute(
                    f"UPDATE {table} SET srs_id = ? WHERE table_name IN ({features})",
                    (row["srs_id"],),
                )
    finally:
        con.close()


def write_layers(
    path: str | os.PathLike,
    layers: Iterable[tuple[str, Any, str | None]],
    *,
    crs: pyproj.CRS | None,
    description: str = "",
) -> Path:
    """Write ``(name, frame, geometry type or None)`` layers to a GeoPackage, atomically.

    The general writer behind :func:`write_gpkg` (for outputs with their own layers, such as
    ``oopgis fit``): the same atomic write (temporary file, then rename), GeoPackage version
    and CRS handling, and the default QGIS styles of the layers :mod:`oopgis._styles` knows.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.gpkg`` file; an existing file is replaced.
    layers : iterable of tuple
        ``(name, GeoDataFrame or DataFrame, geometry type)``; ``None`` for attribute tables.
    crs : pyproj.CRS or None
        The layers' CRS (``None``: no CRS, the :data:`UNDEFINED_SRS` record).
    description : str
        Every layer's description (``gpkg_contents.description``).

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    oopgis.errors.OutputError
        ``path`` cannot be written; no partial file is left.
    """
    dest = check_writable(path)
    entries = list(layers)
    entries.append(styles_layer(entries))
    _write_layers(dest, entries, crs, description)
    return dest


def write_obstacles(
    path: str | os.PathLike,
    *,
    field: ObstacleField,
    window: Window | None = None,
    run: Mapping[str, Any] | None = None,
    attribution: str = "",
) -> Path:
    """Write a sampled obstacle field (no traversal) to a GeoPackage 1.3 file, atomically.

    Layers (CRS = the field's): ``points`` (the disk centres as points, with ``id``,
    ``truth``, ``p``, ``cost``, ``radius``), ``obstacles`` (the disks, the fields of
    :func:`write_gpkg`'s layer, which :func:`.read_obstacles` and ``oopgis route --obstacles``
    read back), ``window`` and the ``run`` table.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.gpkg`` file; an existing file is replaced.
    field : ObstacleField
        The obstacles.
    window : Window, optional
        The window they were sampled in (same CRS).
    run : mapping, optional
        Parameters and diagnostics for the ``run`` table.
    attribution : str
        Data attribution stored in every layer's description.

    Returns
    -------
    pathlib.Path
    """
    dest = check_writable(path)
    crs = field.crs
    if window is not None:
        _check_crs("window", window.crs, crs)
    k = len(field)
    points = _gdf(
        {
            "id": np.arange(k, dtype=np.int64),
            "truth": field.truth.astype(bool),
            "p": field.p,
            "cost": field.cost,
            "radius": field.radius,
        },
        shapely.points(field.centers) if k else np.zeros(0, dtype=object),
        crs,
    )
    run = dict(run or {})
    run["_crs"] = crs
    layers = [
        ("points", points, "Point"),
        ("obstacles", _obstacles_layer(field, None, crs), "Polygon"),
        ("window", _window_layer(window, crs), _window_type(window)),
        (RUN_TABLE, _run_table_named(run, attribution), None),
    ]
    layers.append(styles_layer(layers))  # default QGIS styles, in the same atomic write
    _write_layers(dest, layers, crs, attribution)
    return dest


def _run_table_named(run: dict, attribution: str) -> pd.DataFrame:
    crs = run.pop("_crs", None)
    table = _run_table(run, None)
    table["attribution"] = attribution
    table["crs"] = _crs_text(crs)
    return table


def _gdal_at_least(major: int, minor: int) -> bool:
    import pyogrio

    return tuple(pyogrio.__gdal_version__[:2]) >= (major, minor)


def write_table(table: pd.DataFrame, path: str | os.PathLike) -> Path:
    """Write a plain table (e.g. per-realization results) to Parquet or CSV, atomically.

    Parameters
    ----------
    table : pandas.DataFrame
        The table; its index is not written.
    path : str or os.PathLike
        Output file ending in ``.parquet`` or ``.csv``; an existing file is replaced.

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        When ``path`` cannot be written; no partial file is left.
    """
    if not isinstance(table, pd.DataFrame):
        msg = f"table must be a pandas.DataFrame, got {type(table).__name__}"
        raise InvalidParameterError(msg)
    dest = check_writable(path, suffixes=(".parquet", ".csv"))
    with atomic_path(dest) as tmp:
        try:
            if dest.suffix.lower() == ".csv":
                table.to_csv(tmp, index=False)
            else:
                table.to_parquet(tmp, index=False)
        except OSError as exc:
            msg = f"cannot write table {str(dest)!r}: {exc}"
            raise OutputError(msg) from exc
    return dest
