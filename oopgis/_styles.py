"""Default QGIS styles (QML and SLD) of oopgis's GeoPackage layers, as a ``layer_styles`` table.

QGIS looks for a layer's default style in the ``layer_styles`` table of its GeoPackage (the
table QGIS itself creates with *Save as Default* / *Save Style in Database*): the row of the
layer's table and geometry column with ``useAsDefault`` set is applied when the layer is
opened, whether by drag-and-drop, the browser, a Processing algorithm or ``qgis_process``.
The styles are the files in ``oopgis/styles/`` (generated with QGIS by
``qgis_plugin/make_styles.py``; oopgis itself never imports QGIS). :func:`styles_table` returns
the table's rows for the layers a writer is about to write, so the table is written inside
the same atomic write as the layers and a GeoPackage is never seen half-styled.
"""

from __future__ import annotations

from collections.abc import Iterable
from datetime import datetime, timezone
from functools import cache
from importlib import resources
from typing import Any

import pandas as pd

__all__ = [
    "LEG_COLORS",
    "STYLED_LAYERS",
    "STYLES_TABLE",
    "style_files",
    "styles_layer",
    "styles_table",
]

#: One colour per route leg, repeating (PNG maps, HTML maps and route_legs.qml/.sld alike).
LEG_COLORS = ("#1f5fd1", "#e66100", "#7b2cbf", "#008a7a", "#c2185b", "#8c6d1f")

#: Name of the table QGIS reads default styles from (fixed by QGIS).
STYLES_TABLE = "layer_styles"
#: Geometry column of the layers oopgis writes (GDAL's GeoPackage default).
GEOMETRY_COLUMN = "geom"
#: Name of every oopgis style in the table (QGIS lists it in the layer's style menu).
STYLE_NAME = "oopgis"
#: The layers that have a default style.
STYLED_LAYERS = (
    "network_edges",
    "network_nodes",
    "window",
    "obstacles",
    "points",
    "observed_points",
    "route",
    "route_legs",
    "disambiguations",
    "endpoints",
)
_DESCRIPTIONS = {
    "network_edges": "oopgis: streets or grid edges, thin grey",
    "network_nodes": "oopgis: network nodes, small grey dots",
    "window": "oopgis: insertion window, dark green outline",
    "obstacles": "oopgis: true disks red, false disks dashed grey, disambiguated ones crossed",
    "points": "oopgis: disk centres, true red, false hollow grey",
    "observed_points": "oopgis: an observed pattern (oopgis fit), dark blue dots",
    "route": "oopgis: the walk, wide blue line",
    "route_legs": "oopgis: the walk between replans, one colour per leg, a dot at each leg's start",
    "disambiguations": "oopgis: disambiguation events, red star true, grey star false",
    "endpoints": "oopgis: source s (green triangle) and target t (purple star)",
}


@cache
def style_files(layer: str) -> tuple[str, str]:
    """Return the QML and SLD text of ``layer``'s default style.

    Parameters
    ----------
    layer : str
        One of :data:`STYLED_LAYERS`.

    Returns
    -------
    tuple of str
        ``(qml, sld)``.
    """
    folder = resources.files("oopgis").joinpath("styles")
    qml = folder.joinpath(f"{layer}.qml").read_text(encoding="utf-8")
    sld = folder.joinpath(f"{layer}.sld").read_text(encoding="utf-8")
    return qml, sld


def styles_table(layers: Iterable[str], *, created: datetime | None = None) -> pd.DataFrame:
    """Return the ``layer_styles`` rows of the styled ones among ``layers``.

    The columns are those of the table QGIS creates (``f_table_catalog``, ``f_table_schema``,
    ``f_table_name``, ``f_geometry_column``, ``styleName``, ``styleQML``, ``styleSLD``,
    ``useAsDefault``, ``description``, ``owner``, ``ui``, ``update_time``); every row is its
    layer's default style.

    Parameters
    ----------
    layers : iterable of str
        The names of the layers being written; those not in :data:`STYLED_LAYERS` (tables such
        as ``run``) get no row.
    created : datetime, optional
        The rows' ``update_time`` (default: now, UTC).

    Returns
    -------
    pandas.DataFrame
        One row per styled layer, in the order of ``layers``.
    """
    names = [name for name in layers if name in STYLED_LAYERS]
    stamp = (created or datetime.now(timezone.utc)).replace(microsecond=0, tzinfo=None)
    rows: list[dict[str, Any]] = []
    for name in names:
        qml, sld = style_files(name)
        rows.append(
            {
                "f_table_catalog": "",
                "f_table_schema": "",
                "f_table_name": name,
                "f_geometry_column": GEOMETRY_COLUMN,
                "styleName": STYLE_NAME,
                "styleQML": qml,
                "styleSLD": sld,
                "useAsDefault": True,
                "description": _DESCRIPTIONS[name],
                "owner": "",
                "ui": None,
                "update_time": stamp,
            }
        )
    table = pd.DataFrame(rows, columns=_COLUMNS)
    table["useAsDefault"] = table["useAsDefault"].astype(bool)
    table["update_time"] = pd.to_datetime(table["update_time"])
    table["ui"] = table["ui"].astype(object)
    return table


_COLUMNS = [
    "f_table_catalog",
    "f_table_schema",
    "f_table_name",
    "f_geometry_column",
    "styleName",
    "styleQML",
    "styleSLD",
    "useAsDefault",
    "description",
    "owner",
    "ui",
    "update_time",
]


def styles_layer(layers: Iterable[tuple[Any, ...]]) -> tuple[str, pd.DataFrame, None]:
    """Return the ``(name, frame, None)`` entry of ``layer_styles`` for a list of layers.

    Parameters
    ----------
    layers : iterable of tuple
        A GeoPackage writer's ``(name, frame, geometry type)`` entries.

    Returns
    -------
    tuple
        ``("layer_styles", table, None)``: an attribute-only table to write with the layers.
    """
    return (STYLES_TABLE, styles_table(entry[0] for entry in layers), None)
