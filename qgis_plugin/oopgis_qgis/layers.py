"""Layers in and out: feature sources written for the oopgis command, outputs styled.

Inputs are feature sources (any provider QGIS reads: OGR files including OSM/PBF, SpatiaLite,
PostGIS, memory and delimited-text layers, with "selected features only" and layer filters
applied by QGIS). Each is written with ``QgsVectorFileWriter`` to a GeoPackage in the
algorithm's temporary folder under a layer name the algorithm chooses, so the oopgis command
never has to find a layer by its source name. Outputs get oopgis's default style
(``styles/<layer>.qml``, the QML oopgis also writes into its own GeoPackages): applied when
QGIS loads the output into the project, and stored as the default style of an output
GeoPackage so that opening the file later shows it styled too.
"""

import os
import re
from pathlib import Path

from qgis.core import (
    QgsFeature,
    QgsFields,
    QgsProcessingException,
    QgsProcessingLayerPostProcessorInterface,
    QgsVectorFileWriter,
    QgsVectorLayer,
)

#: The default QGIS styles of oopgis's layers (copied here by build_zip.py).
STYLES = Path(__file__).with_name("styles")


def write_source(alg, parameters, name, context, feedback, folder, layer, extra=None,
                 hasher=None, drop=()):  # fmt: skip
    """Write feature source ``name`` to ``folder/<layer>/<input layer name>.gpkg``, layer ``layer``.

    Parameters
    ----------
    alg : QgsProcessingAlgorithm
        The algorithm the parameter belongs to.
    parameters, context, feedback
        As ``processAlgorithm`` gets them.
    name : str
        A feature-source parameter.
    folder : str
        Where to write (the algorithm's temporary folder).
    layer : str
        The layer name to write (and pass to oopgis).
    extra : tuple, optional
        ``(fields, values)``: fields appended to the source's, and a function of a source
        feature returning their values.
    hasher : hashlib hash, optional
        Updated with what is written (layer name, CRS, fields, each feature's geometry WKB
        and values), so equal content gives an equal digest whatever the file's bytes.
    drop : tuple of str, optional
        Source fields (lower-case names) left out, e.g. those ``extra`` writes anew.

    Returns
    -------
    tuple
        ``(path, layer, feature count, source CRS)``.
    """
    source = alg.parameterAsSource(parameters, name, context)
    if source is None:
        raise QgsProcessingException(alg.invalidSourceError(parameters, name))
    fields, keep = QgsFields(), []
    for i, field in enumerate(source.fields()):
        if field.name().lower() in ("fid", "geom", *drop):  # the GeoPackage's own columns
            continue
        fields.append(field)
        keep.append(i)
    extra_fields, values = extra if extra is not None else ((), None)
    for field in extra_fields:
        fields.append(field)
    # the file is named after the input layer: oopgis names the network (in its messages)
    # after the file
    given = alg.parameterAsVectorLayer(parameters, name, context)
    stem = re.sub(r"[^\w-]+", "_", given.name() if given is not None else "").strip("_")
    os.makedirs(os.path.join(folder, layer), exist_ok=True)
    path = os.path.join(folder, layer, f"{stem or layer}.gpkg")
    options = QgsVectorFileWriter.SaveVectorOptions()
    options.driverName = "GPKG"
    options.layerName = layer
    options.fileEncoding = "UTF-8"
    writer = QgsVectorFileWriter.create(
        path, fields, source.wkbType(), source.sourceCrs(), context.transformContext(), options
    )
    if hasher is not None:
        head = [layer, stem, source.sourceCrs().toWkt(), int(source.wkbType())]
        head += [(f.name(), f.typeName()) for f in fields]
        hasher.update(repr(head).encode())
    if writer.hasError() != QgsVectorFileWriter.NoError:
        raise QgsProcessingException(
            alg.tr("Could not write {0} for oopgis: {1}").format(name, writer.errorMessage())
        )
    count = skipped = 0
    for feature in source.getFeatures():
        if feedback.isCanceled():
            break
        if not feature.hasGeometry():
            skipped += 1
            continue
        out = QgsFeature(fields)
        out.setGeometry(feature.geometry())
        attrs = feature.attributes()
        row = [attrs[i] for i in keep]
        if values is not None:
            row += values(feature)
        out.setAttributes(row)
        writer.addFeature(out)
        if hasher is not None:
            hasher.update(bytes(feature.geometry().asWkb()))
            hasher.update(repr(row).encode())
        count += 1
    del writer
    if skipped:
        feedback.pushWarning(
            alg.tr("{0}: {1} features without a geometry were left out.").format(name, skipped)
        )
    if count == 0 and not feedback.isCanceled():
        raise QgsProcessingException(
            alg.tr("{0} has no features with a geometry (check the selection or filter).").format(
                alg.parameterDefinition(name).description()
            )
        )
    return path, layer, count, source.sourceCrs()


#: Drawing order of oopgis's layers, top first: the endpoints and events above the walk, the
#: walk above the disks, everything above the window and the streets.
ORDER = ("endpoints", "disambiguations", "route_legs", "route", "points", "obstacles", "window",
         "network_nodes", "network_edges")  # fmt: skip
_RANK = "oopgis/draw_rank"


class _Styler(QgsProcessingLayerPostProcessorInterface):
    """Style an output layer when QGIS loads it, and put it in oopgis's drawing order."""

    def __init__(self, qml, style):
        super().__init__()
        self.qml, self.rank = qml, ORDER.index(style) if style in ORDER else len(ORDER)

    def postProcessLayer(self, layer, context, feedback):  # noqa: N802 (QGIS API)
        """Load the style into the freshly loaded layer and move it among its siblings."""
        if not isinstance(layer, QgsVectorLayer):
            return
        layer.loadNamedStyle(self.qml)
        layer.setCustomProperty(_RANK, self.rank)
        layer.triggerRepaint()
        project = context.project()
        if project is not None:
            _reorder(project.layerTreeRoot(), layer)


def _reorder(root, layer):
    """Move ``layer``'s tree node among oopgis's layers into the drawing order of :data:`ORDER`.

    Other layers keep their places; the node is cloned into place before the original is
    removed, so the layer stays in the project.
    """
    node = root.findLayer(layer.id())
    if node is None:
        return
    parent, rank = node.parent(), int(layer.customProperty(_RANK))
    children = parent.children()
    ranked = [(i, _rank_of(child)) for i, child in enumerate(children) if child is not node]
    ranked = [(i, r) for i, r in ranked if r is not None]
    if not ranked:
        return
    below = [i for i, r in ranked if r > rank]
    target = below[0] if below else max(i for i, _ in ranked) + 1
    current = children.index(node)
    if target in (current, current + 1):
        return
    parent.insertChildNode(target, node.clone())
    parent.removeChildNode(node)


def _rank_of(node):
    """Return the drawing rank of a tree node's layer (None for layers not from oopgis)."""
    layer = node.layer() if hasattr(node, "layer") else None
    value = layer.customProperty(_RANK) if layer is not None else None
    return None if value is None else int(value)


#: QGIS does not own post-processors: they must outlive the algorithm run.
_STYLERS = []


def style_output(dest, style, context):
    """Give output ``dest`` (a sink's id) oopgis's ``style`` (``route``, ``obstacles``...).

    When QGIS will load ``dest`` into the project, the style is applied then; when ``dest`` is
    a GeoPackage file, the style is also saved as its default (``layer_styles``), as oopgis does
    for its own GeoPackages.
    """
    qml = STYLES / f"{style}.qml"
    if dest is None or not qml.is_file():
        return
    if context.willLoadLayerOnCompletion(dest):
        styler = _Styler(str(qml), style)
        _STYLERS.append(styler)
        context.layerToLoadOnCompletionDetails(dest).setPostProcessor(styler)
    path = str(dest).split("|")[0]
    if path.lower().endswith(".gpkg") and os.path.isfile(path):
        layer = QgsVectorLayer(str(dest), style, "ogr")
        if layer.isValid() and layer.isSpatial():
            layer.loadNamedStyle(str(qml))
            layer.saveStyleToDatabase("oopgis", f"oopgis: {style}", True, "")
