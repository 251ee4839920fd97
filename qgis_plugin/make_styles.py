"""Generate oopgis's default QGIS layer styles: ``/usr/bin/python3 qgis_plugin/make_styles.py``.

``make_styles.py OUT_DIR LAYER ...`` regenerates only the named layers' files.

Run with an interpreter that has QGIS's Python bindings (``python3-qgis``). Writes one QML and
one SLD file per styled layer of oopgis's GeoPackages into ``oopgis/styles/`` (``obstacles.qml``,
``obstacles.sld``, ...), which ``oopgis._styles`` stores in the ``layer_styles`` table of every
GeoPackage oopgis writes and ``build_zip.py`` copies into the plugin. oopgis itself never needs
QGIS: the files are generated here once and kept in the repository.

The styles (sizes in millimetres, so they read the same at any scale):

- ``network_edges``: thin light grey lines; ``network_nodes``: small grey dots;
- ``window``: an unfilled dark green outline;
- ``obstacles``: true disks filled red, false disks an unfilled dashed grey outline; the
  disambiguated ones (either kind) carry a black cross at their centre and a heavier outline;
- ``points`` (sampled centres): red dots for true, hollow grey circles for false;
  ``observed_points`` (``oopgis fit``'s pattern, no truth): dark blue dots;
- ``route``: a wide blue line on a white casing; ``route_legs``: categorized by leg, one
  colour per leg (the PNG maps' palette, repeating after six) with a dot where each leg
  starts, so the replans show on top of the route;
- ``disambiguations``: stars, red where the disk was true, grey where it was false;
- ``endpoints``: a green triangle labelled ``s`` and a purple star labelled ``t`` (the
  symbols of the PNG and HTML maps).
"""

import sys
from pathlib import Path

from qgis.core import (
    QgsApplication,
    QgsCategorizedSymbolRenderer,
    QgsCentroidFillSymbolLayer,
    QgsFillSymbol,
    QgsLineSymbol,
    QgsMarkerLineSymbolLayer,
    QgsMarkerSymbol,
    QgsPalLayerSettings,
    QgsRendererCategory,
    QgsRuleBasedRenderer,
    QgsSimpleLineSymbolLayer,
    QgsSingleSymbolRenderer,
    QgsTextBufferSettings,
    QgsTextFormat,
    QgsVectorLayer,
    QgsVectorLayerSimpleLabeling,
)
from qgis.PyQt.QtGui import QColor, QFont
from qgis.PyQt.QtXml import QDomDocument

OUT = Path(__file__).resolve().parents[1] / "oopgis" / "styles"
TRUE_RED = "227,26,28"
FALSE_GREY = "120,120,120"
#: The endpoints' colours, the same on the PNG and HTML maps (oopgis.plot, oopgis.webmap).
SOURCE_GREEN = "44,160,44,255"
TARGET_PURPLE = "106,61,154,255"


def _fill(color, outline, width, style="solid", fill_style="solid"):
    return QgsFillSymbol.createSimple(
        {
            "color": color,
            "style": fill_style,
            "outline_color": outline,
            "outline_width": str(width),
            "outline_width_unit": "MM",
            "outline_style": style,
        }
    )


def _cross(symbol, color="0,0,0"):
    """Add a cross at the centroid of a fill symbol (the 'disambiguated' mark)."""
    marker = QgsMarkerSymbol.createSimple(
        {
            "name": "cross2",
            "size": "3",
            "size_unit": "MM",
            "color": color,
            "outline_color": color,
            "outline_width": "0.5",
        }
    )
    layer = QgsCentroidFillSymbolLayer()
    layer.setSubSymbol(marker)
    symbol.appendSymbolLayer(layer)
    return symbol


def _rules(rules):
    root = QgsRuleBasedRenderer.Rule(None)
    for label, expression, symbol in rules:
        root.appendChild(QgsRuleBasedRenderer.Rule(symbol, 0, 0, expression, label))
    return QgsRuleBasedRenderer(root)


def obstacles():
    """Rule-based: true red, false dashed grey; disambiguated ones crossed and outlined."""
    dis = 'coalesce("disambiguated", false)'
    return _rules(
        [
            (
                "true, disambiguated",
                f'"truth" AND {dis}',
                _cross(_fill(f"{TRUE_RED},170", "140,0,0,255", 0.7)),
            ),
            (
                "true, not sensed",
                f'"truth" AND NOT {dis}',
                _fill(f"{TRUE_RED},120", "140,0,0,255", 0.3),
            ),
            (
                "false, disambiguated",
                f'NOT "truth" AND {dis}',
                _cross(_fill("0,0,0,0", f"{FALSE_GREY},255", 0.6, "dash", "no"), "80,80,80"),
            ),
            (
                "false, not sensed",
                f'NOT "truth" AND NOT {dis}',
                _fill("0,0,0,0", f"{FALSE_GREY},255", 0.35, "dash", "no"),
            ),
        ]
    )


def points():
    """Rule-based: sampled centres, true filled red, false hollow grey."""

    def dot(color, outline, style="solid"):
        return QgsMarkerSymbol.createSimple(
            {
                "name": "circle",
                "size": "2.4",
                "color": color,
                "outline_color": outline,
                "outline_width": "0.3",
                "outline_style": style,
            }
        )

    return _rules(
        [
            ("true", '"truth"', dot(f"{TRUE_RED},255", "140,0,0,255")),
            ("false", 'NOT "truth"', dot("0,0,0,0", f"{FALSE_GREY},255")),
        ]
    )


def route():
    """Single symbol: a 1.2 mm blue line on a 2 mm white casing."""
    symbol = QgsLineSymbol.createSimple(
        {
            "line_color": "255,255,255,230",
            "line_width": "2.0",
            "capstyle": "round",
            "joinstyle": "round",
        }
    )
    symbol.appendSymbolLayer(QgsSimpleLineSymbolLayer(QColor(31, 120, 180), 1.2))
    return QgsSingleSymbolRenderer(symbol)


#: Leg colours in walking order, those of the PNG maps (oopgis._styles.LEG_COLORS); they repeat
#: after the last, as on the PNG.
LEG_COLORS = ("31,95,209", "230,97,0", "123,44,191", "0,138,122", "194,24,91", "140,109,31")


def route_legs():
    """Categorized on ``leg`` modulo the palette: one colour per leg, as on the PNG maps.

    Each leg is a solid line in its colour on the route's blue and white casing, with a dot
    of the same colour where it starts, so the replans show where the colour changes.
    """

    def leg(color):
        symbol = QgsLineSymbol.createSimple(
            {
                "line_color": f"{color},255",
                "line_width": "1.0",
                "capstyle": "round",
                "joinstyle": "round",
            }
        )
        start = QgsMarkerLineSymbolLayer()
        start.setPlacement(QgsMarkerLineSymbolLayer.FirstVertex)
        start.setSubSymbol(
            QgsMarkerSymbol.createSimple(
                {
                    "name": "circle",
                    "size": "2.2",
                    "color": f"{color},255",
                    "outline_color": "255,255,255,255",
                    "outline_width": "0.4",
                }
            )
        )
        symbol.appendSymbolLayer(start)
        return symbol

    n = len(LEG_COLORS)
    cats = []
    for i, color in enumerate(LEG_COLORS):
        label = "first leg" if i == 0 else f"after replan {i}"
        cats.append(QgsRendererCategory(str(i), leg(color), f"{label} (legs {i}, {i + n}, ...)"))
    # text values: QGIS 3.22 matches no category to the number an expression returns
    return QgsCategorizedSymbolRenderer(f'to_string("leg" % {n})', cats)


def disambiguations():
    """Categorized on ``outcome``: red stars (true), grey stars (false)."""

    def star(color):
        return QgsMarkerSymbol.createSimple(
            {
                "name": "star",
                "size": "4",
                "color": color,
                "outline_color": "0,0,0,255",
                "outline_width": "0.3",
            }
        )

    cats = [
        QgsRendererCategory("true", star(f"{TRUE_RED},255"), "disk was true"),
        QgsRendererCategory("false", star("190,190,190,255"), "disk was false"),
    ]
    return QgsCategorizedSymbolRenderer("outcome", cats)


def endpoints():
    """Categorized on ``role``: source a green triangle, target a purple star (as PNG, HTML)."""

    def mark(name, color, size):
        return QgsMarkerSymbol.createSimple(
            {
                "name": name,
                "size": str(size),
                "color": color,
                "outline_color": "0,0,0,255",
                "outline_width": "0.4",
            }
        )

    cats = [
        QgsRendererCategory("source", mark("triangle", SOURCE_GREEN, 4.2), "source (s)"),
        QgsRendererCategory("target", mark("star", TARGET_PURPLE, 5.0), "target (t)"),
    ]
    return QgsCategorizedSymbolRenderer("role", cats)


def _endpoint_labels():
    settings = QgsPalLayerSettings()
    settings.fieldName = "CASE WHEN \"role\" = 'source' THEN 's' ELSE 't' END"
    settings.isExpression = True
    fmt = QgsTextFormat()
    font = QFont()
    font.setBold(True)
    fmt.setFont(font)
    fmt.setSize(11)
    buffer = QgsTextBufferSettings()
    buffer.setEnabled(True)
    buffer.setSize(1.0)
    fmt.setBuffer(buffer)
    settings.setFormat(fmt)
    settings.dist = 2.0
    return QgsVectorLayerSimpleLabeling(settings)


def network_edges():
    """Single symbol: thin light grey lines."""
    return QgsSingleSymbolRenderer(
        QgsLineSymbol.createSimple({"line_color": "150,150,150,255", "line_width": "0.3"})
    )


def network_nodes():
    """Single symbol: small grey dots."""
    return QgsSingleSymbolRenderer(
        QgsMarkerSymbol.createSimple(
            {
                "name": "circle",
                "size": "0.9",
                "color": "170,170,170,255",
                "outline_style": "no",
            }
        )
    )


def observed_points():
    """Single symbol: dark blue dots (an observed pattern: no truth yet)."""
    return QgsSingleSymbolRenderer(
        QgsMarkerSymbol.createSimple(
            {
                "name": "circle",
                "size": "2.2",
                "color": "33,64,154,255",
                "outline_color": "255,255,255,255",
                "outline_width": "0.3",
            }
        )
    )


def window():
    """Single symbol: an unfilled dark green outline."""
    return QgsSingleSymbolRenderer(_fill("0,0,0,0", "27,120,55,255", 0.7, "solid", "no"))


#: Legs the SLD of ``route_legs`` names one by one (SLD filters have no modulo); the SLD has no
#: rule for later legs (QGIS reads the QML, which has none of this limit).
SLD_LEGS = 60


def _sld_leg_filters(path):
    """Write the ``"leg" % n`` categories of an SLD as plain filters on ``leg`` (SLD has no %).

    QGIS exports a categorized expression as a property name, which no SLD reader takes; each
    category becomes an ``ogc:Or`` of the leg numbers it holds below :data:`SLD_LEGS`.
    """
    import re

    n = len(LEG_COLORS)
    pattern = re.compile(
        r"<ogc:PropertyIsEqualTo>\s*<ogc:PropertyName>to_string\(\"leg\" % (\d+)\)"
        r"</ogc:PropertyName>"
        r"\s*<ogc:Literal>(\d+)</ogc:Literal>\s*</ogc:PropertyIsEqualTo>"
    )

    def plain(match):
        assert int(match.group(1)) == n
        legs = range(int(match.group(2)), SLD_LEGS, n)
        equal = "".join(
            "<ogc:PropertyIsEqualTo><ogc:PropertyName>leg</ogc:PropertyName>"
            f"<ogc:Literal>{k}</ogc:Literal></ogc:PropertyIsEqualTo>"
            for k in legs
        )
        return f"<ogc:Or>{equal}</ogc:Or>"

    text, count = pattern.subn(plain, path.read_text(encoding="utf-8"))
    if count != n:
        raise SystemExit(f"{path}: expected {n} leg filters, found {count}")
    path.write_text(text, encoding="utf-8")


#: layer name -> (geometry of a scratch memory layer, renderer factory)
STYLES = {
    "network_edges": ("LineString", network_edges),
    "network_nodes": ("Point", network_nodes),
    "window": ("MultiPolygon", window),
    "obstacles": ("Polygon", obstacles),
    "points": ("Point", points),
    "observed_points": ("Point", observed_points),
    "route": ("LineString", route),
    "route_legs": ("LineString", route_legs),
    "disambiguations": ("Point", disambiguations),
    "endpoints": ("Point", endpoints),
}


def main(out=OUT, only=None):
    """Write ``<layer>.qml`` and ``<layer>.sld`` for the layers of :data:`STYLES` (or ``only``)."""
    out.mkdir(parents=True, exist_ok=True)
    for name, (geometry, renderer) in STYLES.items():
        if only and name not in only:
            continue
        layer = QgsVectorLayer(f"{geometry}?crs=EPSG:32613", name, "memory")
        layer.setRenderer(renderer())
        if name == "endpoints":
            layer.setLabeling(_endpoint_labels())
            layer.setLabelsEnabled(True)
        doc = QDomDocument()
        categories = QgsVectorLayer.Symbology | QgsVectorLayer.Labeling
        error = layer.exportNamedStyle(doc, categories=categories)
        if error:
            raise SystemExit(f"{name}: {error}")
        (out / f"{name}.qml").write_text(doc.toString(1), encoding="utf-8")
        message, ok = layer.saveSldStyle(str(out / f"{name}.sld"))
        if not ok:
            raise SystemExit(f"{name}: {message}")
        if name == "route_legs":
            _sld_leg_filters(out / f"{name}.sld")
        print(out / f"{name}.qml")


if __name__ == "__main__":
    app = QgsApplication([], False)
    app.initQgis()
    # make_styles.py [OUT_DIR] [LAYER ...]: regenerate every style, or only the layers named
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else OUT, only=set(sys.argv[2:]))
