"""An OD matrix in one GeoPackage: pair lines graduated by cost ratio, origins, destinations."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from .._files import check_writable
from .._styles import GEOMETRY_COLUMN, STYLE_NAME, STYLES_TABLE, styles_table
from .write import _run_table_named, _write_layers

__all__ = ["OD_LAYERS", "RATIO_CLASSES", "od_lines_style", "write_od_gpkg"]

#: The layers of :func:`write_od_gpkg`, in the order they are written.
OD_LAYERS = ("od_lines", "od_origins", "od_destinations", "run")

#: Classes of the ``od_lines`` style: upper bound of ``ratio`` (mean cost over reached runs /
#: obstacle-free cost) and its colour, light (no detour) to dark red (twice the free cost).
RATIO_CLASSES = (
    (1.02, "255,255,178,255"),
    (1.10, "254,204,92,255"),
    (1.25, "253,141,60,255"),
    (1.50, "240,59,32,255"),
    (1e12, "189,0,38,255"),
)


def od_lines_style() -> tuple[str, str]:
    """Return the QML and SLD of the ``od_lines`` default style: graduated by ``ratio``.

    Pairs no run reached (``ratio`` NULL) fall in no class and are not drawn; they are the
    rows with ``reached = 0`` of the layer's table.

    Returns
    -------
    tuple of str
        ``(qml, sld)``.
    """
    ranges, symbols, rules = [], [], []
    lower = 0.0
    for i, (upper, rgba) in enumerate(RATIO_CLASSES):
        label = f"ratio > {lower:g}" if upper >= 1e11 else f"{lower:g} - {upper:g}"
        ranges.append(f'   <range lower="{lower}" upper="{upper}" symbol="{i}" label="{label}" '
                      'render="true"/>')  # fmt: skip
        symbols.append(
            f'   <symbol type="line" name="{i}" alpha="1" clip_to_extent="1" force_rhr="0">\n'
            '    <layer class="SimpleLine" enabled="1" locked="0" pass="0">\n'
            '     <Option type="Map">\n'
            f'      <Option type="QString" name="line_color" value="{rgba}"/>\n'
            f'      <Option type="QString" name="line_width" value="{0.6 + 0.3 * i:.1f}"/>\n'
            '      <Option type="QString" name="line_width_unit" value="MM"/>\n'
            '      <Option type="QString" name="capstyle" value="round"/>\n'
            "     </Option>\n    </layer>\n   </symbol>"
        )
        r, g, b, _ = (int(v) for v in rgba.split(","))
        rules.append(
            f"<se:Rule><se:Name>{label}</se:Name><ogc:Filter><ogc:And>"
            f"<ogc:PropertyIsGreaterThan><ogc:PropertyName>ratio</ogc:PropertyName>"
            f"<ogc:Literal>{lower}</ogc:Literal></ogc:PropertyIsGreaterThan>"
            f"<ogc:PropertyIsLessThanOrEqualTo><ogc:PropertyName>ratio</ogc:PropertyName>"
            f"<ogc:Literal>{upper}</ogc:Literal></ogc:PropertyIsLessThanOrEqualTo>"
            f"</ogc:And></ogc:Filter><se:LineSymbolizer><se:Stroke>"
            f'<se:SvgParameter name="stroke">#{r:02x}{g:02x}{b:02x}</se:SvgParameter>'
            f'<se:SvgParameter name="stroke-width">{2 + i}</se:SvgParameter>'
            "</se:Stroke></se:LineSymbolizer></se:Rule>"
        )
        lower = upper
    qml = (
        "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n"
        '<qgis styleCategories="Symbology" version="3.22">\n'
        ' <renderer-v2 type="graduatedSymbol" attr="ratio" graduatedMethod="GraduatedColor" '
        'symbollevels="0" enableorderby="0" forceraster="0">\n'
        "  <ranges>\n" + "\n".join(ranges) + "\n  </ranges>\n"
        "  <symbols>\n" + "\n".join(symbols) + "\n  </symbols>\n"
        " </renderer-v2>\n</qgis>\n"
    )
    sld = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<StyledLayerDescriptor xmlns="http://www.opengis.net/sld" '
        'xmlns:se="http://www.opengis.net/se" xmlns:ogc="http://www.opengis.net/ogc" '
        'version="1.1.0"><NamedLayer><se:Name>od_lines</se:Name><UserStyle>'
        "<se:Name>od_lines</se:Name><se:FeatureTypeStyle>" + "".join(rules) +
        "</se:FeatureTypeStyle></UserStyle></NamedLayer></StyledLayerDescriptor>\n"
    )  # fmt: skip
    return qml, sld


def _styles(names: Sequence[str]) -> pd.DataFrame:
    """Return the ``layer_styles`` rows: the shipped styles of ``names``, then ``od_lines``'."""
    table = styles_table(names)
    qml, sld = od_lines_style()
    row = {
        "f_table_catalog": "",
        "f_table_schema": "",
        "f_table_name": "od_lines",
        "f_geometry_column": GEOMETRY_COLUMN,
        "styleName": STYLE_NAME,
        "styleQML": qml,
        "styleSLD": sld,
        "useAsDefault": True,
        "description": "oopgis: OD pairs, graduated by mean cost over the obstacle-free cost",
        "owner": "",
        "ui": None,
        "update_time": pd.Timestamp.now(tz="UTC").floor("s").tz_localize(None),
    }
    out = pd.concat([table, pd.DataFrame([row])], ignore_index=True) if len(table) else (
        pd.DataFrame([row], columns=table.columns))  # fmt: skip
    out["useAsDefault"] = out["useAsDefault"].astype(bool)
    out["update_time"] = pd.to_datetime(out["update_time"])
    out["ui"] = out["ui"].astype(object)
    return out


def write_od_gpkg(
    path: str | os.PathLike,
    result: Any,
    *,
    inputs: Sequence[tuple[str, Any]] = (),
    attribution: str = "",
) -> Path:
    """Write an OD matrix to a GeoPackage 1.3 file, atomically.

    Layers (CRS = the network's; none for the lattice's local frame):

    - ``od_lines`` (LineString, origin node → destination node): the columns of
      :attr:`ODResult.table <oopgis.experiment.ODResult.table>`; default QGIS style
      graduated by ``ratio`` (:data:`RATIO_CLASSES`);
    - ``od_origins``, ``od_destinations`` (Point, at the nodes): ``id``, ``node``,
      ``snap_distance``, ``x``, ``y`` (the point as given);
    - ``run`` (table, one row): the parameters, ``oopgis_version``, ``created``,
      ``attribution``, ``crs``.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.gpkg``; an existing output is replaced (never half-written), an input never.
    result : ODResult
        The OD matrix (:func:`oopgis.experiment.od_matrix`).
    inputs : sequence of (str, path)
        The files the run read, by option: ``path`` may be none of them.
    attribution : str
        Data attribution, stored in every layer's description and the ``run`` table.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    oopgis.errors.OutputError
        ``path`` cannot be written or is an input; nothing is left behind.
    """
    dest = check_writable(path, inputs=inputs)
    run = {k: v for k, v in result.params.items() if not k.startswith("_")}
    run["_crs"] = result.crs
    layers: list[tuple[str, Any, str | None]] = [
        ("od_lines", result.to_gdf(), "LineString"),
        ("od_origins", result.points_gdf("origins"), "Point"),
        ("od_destinations", result.points_gdf("destinations"), "Point"),
        ("run", _run_table_named(run, attribution), None),
    ]
    layers.append((STYLES_TABLE, _styles([name for name, _, _ in layers]), None))
    _write_layers(dest, layers, result.crs, attribution)
    return dest
