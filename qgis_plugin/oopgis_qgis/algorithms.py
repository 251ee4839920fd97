"""The three algorithms: sample_obstacles, rd_route, what_if.

Each one writes its inputs where the oopgis command can read them (GeoPackages), runs it in
a temporary folder, and copies the layers it wrote into the algorithm's feature sinks. The
pattern choices and the per-pattern parameters come from the generated registry mirror
(:mod:`.registry`, ``patterns.json``).
"""

import os
import shutil
import tempfile
from pathlib import Path

from qgis.core import (
    Qgis,
    QgsCoordinateReferenceSystem,
    QgsDataProvider,
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsProcessing,
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterPoint,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
    QgsProcessingParameterVectorLayer,
    QgsVectorLayer,
    QgsWkbTypes,
)

from . import registry, runner


def _enum(scoped, legacy_owner, legacy_name):
    """Return the scoped enum member of newer QGIS (``Qgis.X.Y``), else the 3.22 unscoped one."""
    owner, _, member = scoped.partition(".")
    value = getattr(getattr(Qgis, owner, None), member, None)
    return value if value is not None else getattr(legacy_owner, legacy_name)


LINE = _enum("ProcessingSourceType.VectorLine", QgsProcessing, "TypeVectorLine")
POLYGON = _enum("ProcessingSourceType.VectorPolygon", QgsProcessing, "TypeVectorPolygon")
ANY_GEOMETRY = _enum(
    "ProcessingSourceType.VectorAnyGeometry", QgsProcessing, "TypeVectorAnyGeometry"
)
TABLE = _enum("ProcessingSourceType.Vector", QgsProcessing, "TypeVector")
DOUBLE = _enum("ProcessingNumberParameterType.Double", QgsProcessingParameterNumber, "Double")
INTEGER = _enum("ProcessingNumberParameterType.Integer", QgsProcessingParameterNumber, "Integer")
ADVANCED = _enum(
    "ProcessingParameterFlag.Advanced", QgsProcessingParameterDefinition, "FlagAdvanced"
)
OPTIONAL = _enum(
    "ProcessingParameterFlag.Optional", QgsProcessingParameterDefinition, "FlagOptional"
)
NO_GEOMETRY = _enum("WkbType.NoGeometry", QgsWkbTypes, "NoGeometry")
FAST_INSERT = getattr(QgsFeatureSink, "Flag", QgsFeatureSink).FastInsert

COMPOSITIONS = ["single", "independent"]  # the first is the default (the paper's mixed case)
POLICIES = ["rd", "optimistic", "clairvoyant"]
WGS84 = "EPSG:4326"


def _filled(value):
    """Whether ``value`` is a given parameter value (not None, '' or NaN)."""
    return value is not None and value != "" and not (isinstance(value, float) and value != value)


def _is_set(parameters, name, alg=None):
    """Whether parameter ``name`` has a value (given, or its definition's default)."""
    value = parameters.get(name)
    if value is None and alg is not None:
        definition = alg.parameterDefinition(name)
        value = definition.defaultValue() if definition is not None else None
    return _filled(value)


def _first_layer_name(path):
    """Name of the first vector layer of a multi-layer file (GeoPackage), or ''."""
    probe = QgsVectorLayer(path, "probe", "ogr")
    if not probe.isValid():
        return ""
    for sub in probe.dataProvider().subLayers():
        parts = sub.split(QgsDataProvider.sublayerSeparator())
        if len(parts) > 1 and parts[1]:
            return parts[1]
    return ""


class _OopgisAlgorithm(QgsProcessingAlgorithm):
    """Shared parameters (obstacle pattern, marks, seed) and helpers."""

    _name = ""
    _display = ""
    _help = ""

    def createInstance(self):  # noqa: N802
        """Return a new instance of this algorithm (QGIS runs each one on its own copy)."""
        return type(self)()

    def name(self):
        """Return the algorithm's id within the provider (``oopgis:<name>``)."""
        return self._name

    def displayName(self):  # noqa: N802
        """Return the algorithm's name as the Processing toolbox shows it."""
        return self._display

    def group(self):
        """Return the toolbox group the algorithm is listed in: ``oopgis``."""
        return "oopgis"

    def groupId(self):  # noqa: N802
        """Return the id of the toolbox group: ``oopgis``."""
        return "oopgis"

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help, the registry's pattern names filled in."""
        return self._help.replace("{patterns}", ", ".join(registry.names()))

    def flags(self):
        """Return QGIS's default flags: the work runs in a child process, safe in a thread."""
        return super().flags()

    # -- parameters ----------------------------------------------------------------------
    def _number(
        self,
        name,
        label,
        default=None,
        *,
        integer=False,
        optional=False,
        minimum=None,
        maximum=None,
        help_text="",
        advanced=False,
    ):
        """Add a number parameter (integer or real, optional range, help, advanced flag)."""
        p = QgsProcessingParameterNumber(
            name, label, INTEGER if integer else DOUBLE, defaultValue=default, optional=optional
        )
        if minimum is not None:
            p.setMinimum(minimum)
        if maximum is not None:
            p.setMaximum(maximum)
        self._finish(p, help_text, advanced)

    def _finish(self, p, help_text, advanced=False):
        """Set parameter ``p``'s help (QGIS >= 3.16) and advanced flag, and add it."""
        if help_text and hasattr(p, "setHelp"):
            p.setHelp(help_text)
        if advanced:
            p.setFlags(p.flags() | ADVANCED)
        self.addParameter(p)

    def _pattern_parameters(self, *, default_radius=25.0, default_cost=60.0):
        """Add the obstacle pattern, count, per-pattern, disk, mark and seed parameters."""
        self._pattern_choice()
        self._count_parameters()
        for spec in registry.parameters():
            self._registry_number(spec)
        self._disk_parameters(default_radius, default_cost)

    def _pattern_choice(self):
        """Add ``PATTERN``: the registry's patterns, in its order (0 is the first)."""
        choices = "; ".join(f"{s['name']} - {s['summary']}" for s in registry.patterns())
        p = QgsProcessingParameterEnum(
            "PATTERN", "Point process", options=registry.names(), defaultValue=0
        )
        self._finish(p, f"Point process placing the disk centres (--pattern). {choices}.")

    def _count_parameters(self):
        """Add the counts (``N_TRUE``, ``N_FALSE`` or ``N``), ``TRUE_SHARE``, ``COMPOSITION``."""
        cluster = ", ".join(registry.names("cluster"))
        self._number(
            "N_TRUE",
            "True (blocking) obstacles",
            10,
            integer=True,
            minimum=0,
            help_text="Number of true obstacles (--n-true; expected count for poisson; "
            f"not used by the cluster patterns {cluster}).",
        )
        self._number(
            "N_FALSE",
            "False alarms",
            10,
            integer=True,
            minimum=0,
            help_text="Number of false obstacles (--n-false; expected for poisson; "
            f"not used by {cluster}).",
        )
        self._number(
            "N",
            "Obstacles in one pattern (instead of true + false)",
            None,
            integer=True,
            optional=True,
            minimum=0,
            help_text=f"One pattern of N points, TRUE_SHARE of them true (--n; not {cluster}).",
            advanced=True,
        )
        self._number(
            "TRUE_SHARE",
            "Share of true obstacles",
            None,
            optional=True,
            minimum=0,
            maximum=1,
            advanced=True,
            help_text=f"Share of true obstacles in one pattern (--n, {cluster}; default 0.5).",
        )
        p = QgsProcessingParameterEnum(
            "COMPOSITION", "Composition", options=COMPOSITIONS, defaultValue=0
        )
        self._finish(
            p,
            "single (default, the paper's mixed case): one pattern of n-true + n-false points, "
            "n-true picked at random as true; independent: one pattern per type.",
        )

    def _registry_number(self, spec):
        """Add the optional number parameter of registry parameter ``spec`` (``d`` as ``D``)."""
        name, text = spec["name"], spec["help"]
        required = "; required" if spec.get("required") else ""
        label = text.split(" (")[0]  # "strauss: interaction distance"; details in the help
        self._number(
            name.upper(),
            f"{label[:1].upper()}{label[1:]} ({name})",
            None,  # the oopgis command applies the registry's default
            integer=bool(spec.get("integer")),
            optional=True,
            minimum=spec.get("minimum"),
            maximum=spec.get("maximum"),
            help_text=f"{text} ({registry.option(name)}{required}).",
        )

    def _disk_parameters(self, default_radius, default_cost):
        """Add ``RADIUS``, ``COST``, the Beta laws of the marks and ``SEED``."""
        self._number(
            "RADIUS",
            "Disk radius (m)",
            default_radius,
            minimum=0,
            help_text="Radius of every obstacle disk, in metres (--radius).",
        )
        self._number(
            "COST",
            "Disambiguation cost (m)",
            default_cost,
            minimum=0,
            help_text="Cost of disambiguating one disk, in metres of travel (--cost).",
        )
        p = QgsProcessingParameterString(
            "TRUE_BETA", "Beta law of true marks (a,b)", "6,2", optional=True
        )
        self._finish(p, "Sensor marks of true obstacles ~ Beta(a, b) (--true-beta).", True)
        p = QgsProcessingParameterString(
            "FALSE_BETA", "Beta law of false marks (a,b)", "2,6", optional=True
        )
        self._finish(p, "Sensor marks of false obstacles ~ Beta(a, b) (--false-beta).", True)
        self._number(
            "SEED",
            "Seed",
            0,
            integer=True,
            minimum=0,
            help_text="Random seed: the same seed reproduces the same field and route.",
        )

    def _pattern_args(self, parameters, context):
        """Return the oopgis options of the pattern, count, disk, mark and seed parameters."""
        pattern = registry.patterns()[self.parameterAsEnum(parameters, "PATTERN", context)]
        args = [
            "--pattern=" + pattern["name"],
            "--composition="
            + COMPOSITIONS[self.parameterAsEnum(parameters, "COMPOSITION", context)],
        ]
        if pattern.get("kind") != "cluster":  # cluster patterns have random counts
            args += self._count_args(parameters, context)
        numbers = [("true_share", False)]
        numbers += [(spec["name"], bool(spec.get("integer"))) for spec in registry.parameters()]
        numbers += [("radius", False), ("cost", False)]
        for name, integer in numbers:
            key = name.upper()
            if not _is_set(parameters, key, self):
                continue
            if integer:
                value = self.parameterAsInt(parameters, key, context)
            else:
                value = repr(self.parameterAsDouble(parameters, key, context))
            args.append(f"{registry.option(name)}={value}")
        for name, flag in (("TRUE_BETA", "true-beta"), ("FALSE_BETA", "false-beta")):
            text = self.parameterAsString(parameters, name, context).strip()
            if text:
                args.append(f"--{flag}={text.replace(' ', '')}")
        args.append(f"--seed={self.parameterAsInt(parameters, 'SEED', context)}")
        return args

    def _count_args(self, parameters, context):
        """Return ``--n`` if ``N`` is given, else ``--n-true`` and ``--n-false``."""
        if _is_set(parameters, "N", self):
            return [f"--n={self.parameterAsInt(parameters, 'N', context)}"]
        return [
            f"--n-true={self.parameterAsInt(parameters, 'N_TRUE', context)}",
            f"--n-false={self.parameterAsInt(parameters, 'N_FALSE', context)}",
        ]

    def _layer_file(self, parameters, name, context, feedback):
        """``(path, layer name)`` of an input vector layer as a file oopgis can read."""
        path, layer = self.parameterAsCompatibleSourceLayerPathAndLayerName(
            parameters, name, context, ["gpkg", "shp", "geojson", "fgb"], "gpkg", feedback
        )
        if not path:
            raise QgsProcessingException(f"Could not read the layer of {name}")
        if not layer and path.lower().endswith(".gpkg"):
            layer = _first_layer_name(path)
        return path, layer

    # -- outputs -------------------------------------------------------------------------
    def _copy_layer(self, source_uri, provider, parameters, name, context, feedback):
        """Copy a layer written by oopgis into the sink ``name``; returns (sink id, count)."""
        layer = QgsVectorLayer(source_uri, name, provider)
        if not layer.isValid():
            raise QgsProcessingException(f"oopgis wrote no readable layer {source_uri!r}")
        fields = QgsFields()
        keep = []
        for i, field in enumerate(layer.fields()):
            if field.name().lower() == "fid":
                continue
            fields.append(field)
            keep.append(i)
        crs = layer.crs() if layer.isSpatial() else QgsCoordinateReferenceSystem()
        wkb = layer.wkbType() if layer.isSpatial() else NO_GEOMETRY
        sink, dest = self.parameterAsSink(parameters, name, context, fields, wkb, crs)
        if sink is None:
            definition = self.parameterDefinition(name)
            if definition is not None and definition.flags() & OPTIONAL:
                return None, 0  # an optional output nobody asked for
            raise QgsProcessingException(self.invalidSinkError(parameters, name))
        count = 0
        for feature in layer.getFeatures():
            out = QgsFeature(fields)
            if layer.isSpatial():
                out.setGeometry(feature.geometry())
            attrs = feature.attributes()
            out.setAttributes([attrs[i] for i in keep])
            sink.addFeature(out, FAST_INSERT)
            count += 1
        del sink
        feedback.pushInfo(f"{name}: {count} features")
        return dest, count

    def _gpkg_layer(self, gpkg, layer, parameters, name, context, feedback):
        """Copy layer ``layer`` of the GeoPackage ``gpkg`` into the sink ``name``."""
        return self._copy_layer(
            f"{gpkg}|layername={layer}", "ogr", parameters, name, context, feedback
        )

    def _keep_file(self, path, parameters, name, context):
        """Copy ``path`` to the file destination ``name`` if one is given; return it or None."""
        if _is_set(parameters, name, self):
            target = self.parameterAsFileOutput(parameters, name, context)
            if target:
                shutil.copyfile(path, target)
                return target
        return None


class SampleObstacles(_OopgisAlgorithm):
    """``oopgis:sample_obstacles``: an obstacle field in a window polygon (``oopgis sample``)."""

    _name = "sample_obstacles"
    _display = "Sample obstacles"
    _help = (
        "Samples an obstacle field in a window polygon with a spatial point process "
        "({patterns}): each disk is true (blocking) or a false alarm and carries a Beta "
        "sensor mark p. Runs <i>oopgis sample --window-file</i>; the "
        "window is projected to its local UTM zone, so distances are in metres. The output "
        "layer (fields x, y, radius, truth, p, cost) can be the obstacles of <i>RD route</i>."
    )

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the window, the pattern parameters, the obstacle sink and the outputs."""
        p = QgsProcessingParameterVectorLayer("WINDOW", "Insertion window", [POLYGON])
        self._finish(p, "Polygon layer: the obstacle centres fall inside its polygons.")
        self._pattern_parameters(default_radius=25.0, default_cost=60.0)
        self.addParameter(
            QgsProcessingParameterFeatureSink(
                "OUTPUT",
                "Obstacles",
                _enum("ProcessingSourceType.VectorPolygon", QgsProcessing, "TypeVectorPolygon"),
            )
        )
        p = QgsProcessingParameterFileDestination(
            "GPKG",
            "oopgis GeoPackage (points, obstacles, window, run)",
            "GeoPackage (*.gpkg)",
            optional=True,
            createByDefault=False,
        )
        self._finish(p, "Optionally keep the whole GeoPackage oopgis sample wrote.", True)
        self.addOutput(QgsProcessingOutputNumber("COUNT", "Obstacles sampled"))
        self.addOutput(QgsProcessingOutputString("JSON", "oopgis JSON summary"))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        """Run ``oopgis sample`` and copy its obstacles layer into ``OUTPUT``."""
        window, window_layer = self._layer_file(parameters, "WINDOW", context, feedback)
        with tempfile.TemporaryDirectory(prefix="oopgis_qgis_") as tmp:
            out = os.path.join(tmp, "sample.gpkg")
            args = ["sample", f"--window-file={window}"]
            if window_layer:
                args.append(f"--window-layer={window_layer}")
            args += self._pattern_args(parameters, context)
            args += [f"--out={out}", "--json"]
            text = runner.run(args, feedback, progress=False)
            feedback.pushInfo(text)
            if feedback.isCanceled():
                return {}
            dest, count = self._gpkg_layer(
                out, "obstacles", parameters, "OUTPUT", context, feedback
            )
            result = {"OUTPUT": dest, "COUNT": count, "JSON": text}
            kept = self._keep_file(out, parameters, "GPKG", context)
            if kept:
                result["GPKG"] = kept
        return result


class _RouteInputs(_OopgisAlgorithm):
    """Network (lines or raster), endpoints, window, obstacles: shared by route and what-if."""

    def _route_parameters(self):
        """Add the network, endpoint, window, obstacle, pattern and policy parameters."""
        p = QgsProcessingParameterVectorLayer(
            "NETWORK", "Network line layer", [LINE], optional=True
        )
        self._finish(
            p,
            "Street/line layer (--lines): each feature an edge, endpoints within "
            "the snap tolerance merged into nodes. Give this or a raster.",
        )
        p = QgsProcessingParameterRasterLayer(
            "RASTER", "Raster grid (instead of lines)", optional=True
        )
        self._finish(p, "GeoTIFF grid (--raster): 8-adjacency of the passable cells.")
        p = QgsProcessingParameterString(
            "PASSABLE", "Passable raster values (V[,V...])", "", optional=True
        )
        self._finish(p, "Raster: cell values that can be crossed (--passable), e.g. 0.")
        self._number(
            "SNAP_TOLERANCE",
            "Line endpoint snapping tolerance (m)",
            None,
            optional=True,
            minimum=0,
            advanced=True,
            help_text="Lines: endpoints closer than this are one node (default 0.5).",
        )
        p = QgsProcessingParameterPoint("START", "Start point", optional=True)
        self._finish(
            p, "Start, snapped to the nearest node (default: the network's north-west corner)."
        )
        p = QgsProcessingParameterPoint("END", "End point", optional=True)
        self._finish(p, "Target, snapped to the nearest node (default: south-east corner).")
        p = QgsProcessingParameterVectorLayer(
            "WINDOW", "Insertion window", [POLYGON], optional=True
        )
        self._finish(
            p,
            "Polygons where sampled obstacles fall (--window-file; default: the "
            "network's extent as oopgis chooses it).",
        )
        p = QgsProcessingParameterBoolean("ON_NETWORK", "Obstacle centres on the network", False)
        self._finish(p, "Put sampled obstacle centres on the network's lines (--on-network).")
        self._number(
            "KEEP_CLEAR",
            "Keep obstacles away from the endpoints (m)",
            None,
            optional=True,
            minimum=0,
            advanced=True,
            help_text="--keep-clear: no obstacle centre this close to s or t.",
        )
        p = QgsProcessingParameterVectorLayer(
            "OBSTACLES", "Obstacles layer (instead of sampling)", [ANY_GEOMETRY], optional=True
        )
        self._finish(
            p,
            "A layer with the fields x, y, radius, truth, p, cost (e.g. the "
            "output of Sample obstacles); the pattern parameters are then ignored.",
        )
        self._pattern_parameters(default_radius=25.0, default_cost=60.0)
        p = QgsProcessingParameterEnum("POLICY", "Policy", options=POLICIES, defaultValue=0)
        self._finish(p, "rd: Reset Disambiguation; optimistic / clairvoyant baselines.", True)
        self._number(
            "PENALTY_FACTOR",
            "Risk penalty factor",
            None,
            optional=True,
            minimum=0,
            advanced=True,
            help_text="--penalty-factor of the risk-weighted costs.",
        )

    def _point_arg(self, parameters, name, context):
        """Return point parameter ``name`` as ``x,y`` (lon,lat when it has a CRS)."""
        crs = self.parameterAsPointCrs(parameters, name, context)
        if crs.isValid():
            point = self.parameterAsPoint(
                parameters, name, context, QgsCoordinateReferenceSystem(WGS84)
            )
        else:  # no CRS: passed as given (lon,lat, or x,y in the network's CRS)
            point = self.parameterAsPoint(parameters, name, context)
        return f"{point.x()!r},{point.y()!r}"

    def _route_args(self, parameters, context, feedback):
        """Return the ``oopgis route`` arguments of the parameters (without the outputs)."""
        return [
            "route",
            *self._network_args(parameters, context, feedback),
            *self._endpoint_args(parameters, context),
            *self._field_args(parameters, context, feedback),
            *self._obstacle_args(parameters, context, feedback),
            *self._policy_args(parameters, context),
        ]

    def _network_args(self, parameters, context, feedback):
        """Return ``--lines ...`` or ``--raster ...``: exactly one of the two must be given."""
        has_lines = _is_set(parameters, "NETWORK", self)
        if has_lines == _is_set(parameters, "RASTER", self):
            raise QgsProcessingException("Give either a network line layer or a raster grid.")
        if has_lines:
            return self._lines_args(parameters, context, feedback)
        return self._raster_args(parameters, context)

    def _lines_args(self, parameters, context, feedback):
        """Return ``--lines``, ``--lines-layer`` and ``--snap-tolerance`` of the line layer."""
        path, layer = self._layer_file(parameters, "NETWORK", context, feedback)
        args = [f"--lines={path}"]
        if layer:
            args.append(f"--lines-layer={layer}")
        if _is_set(parameters, "SNAP_TOLERANCE", self):
            tol = self.parameterAsDouble(parameters, "SNAP_TOLERANCE", context)
            args.append(f"--snap-tolerance={tol!r}")
        return args

    def _raster_args(self, parameters, context):
        """Return ``--raster`` (the raster layer's file) and ``--passable``."""
        raster = self.parameterAsRasterLayer(parameters, "RASTER", context)
        if raster is None:
            raise QgsProcessingException("Could not read the raster layer")
        source = raster.source().split("|")[0]
        if not os.path.isfile(source):
            raise QgsProcessingException(f"The raster must be a file (got {source!r})")
        args = [f"--raster={source}"]
        passable = self.parameterAsString(parameters, "PASSABLE", context).strip()
        if passable:
            args.append(f"--passable={passable.replace(' ', '')}")
        return args

    def _endpoint_args(self, parameters, context):
        """Return ``--from`` and ``--to`` of the start and end points that are given."""
        return [
            f"--{flag}={self._point_arg(parameters, name, context)}"
            for name, flag in (("START", "from"), ("END", "to"))
            if _is_set(parameters, name, self)
        ]

    def _field_args(self, parameters, context, feedback):
        """Return ``--window-file``, ``--on-network`` and ``--keep-clear``."""
        args = []
        if _is_set(parameters, "WINDOW", self):
            path, layer = self._layer_file(parameters, "WINDOW", context, feedback)
            args.append(f"--window-file={path}")
            if layer:
                feedback.pushInfo("note: oopgis route reads the first layer of the window file")
        if self.parameterAsBoolean(parameters, "ON_NETWORK", context):
            args.append("--on-network")
        if _is_set(parameters, "KEEP_CLEAR", self):
            clear = self.parameterAsDouble(parameters, "KEEP_CLEAR", context)
            args.append(f"--keep-clear={clear!r}")
        return args

    def _obstacle_args(self, parameters, context, feedback):
        """Return ``--obstacles`` with seed, radius and cost, or the sampled pattern's options."""
        if not _is_set(parameters, "OBSTACLES", self):
            return self._pattern_args(parameters, context)
        path, layer = self._layer_file(parameters, "OBSTACLES", context, feedback)
        args = [f"--obstacles={path}"]
        if layer:
            args.append(f"--obstacles-layer={layer}")
        args += [
            a
            for a in self._pattern_args(parameters, context)
            if a.startswith(("--seed=", "--radius=", "--cost="))
        ]
        return args

    def _policy_args(self, parameters, context):
        """Return ``--policy`` and ``--penalty-factor``."""
        args = ["--policy=" + POLICIES[self.parameterAsEnum(parameters, "POLICY", context)]]
        if _is_set(parameters, "PENALTY_FACTOR", self):
            f = self.parameterAsDouble(parameters, "PENALTY_FACTOR", context)
            args.append(f"--penalty-factor={f!r}")
        return args


class RdRoute(_RouteInputs):
    """``oopgis:rd_route``: one Reset Disambiguation route (``oopgis route --out``)."""

    _name = "rd_route"
    _display = "RD route"
    _help = (
        "Routes from a start to an end point across a street line layer or a raster grid with "
        "the Reset Disambiguation policy: plan on risk-weighted costs, disambiguate a disk "
        "before entering it, replan. Obstacles come from a layer or are sampled. Runs <i>oopgis "
        "route --out</i> and returns its route, route legs, obstacles and disambiguations "
        "layers (local UTM CRS); the JSON summary (cost, length, disambiguation cost, "
        "disambiguations, replans, status) is printed in the log."
    )

    LAYERS = (
        ("ROUTE", "route", "Route"),
        ("LEGS", "route_legs", "Route legs"),
        ("OBSTACLES_OUT", "obstacles", "Obstacles"),
        ("DISAMBIGUATIONS", "disambiguations", "Disambiguations"),
    )

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the route inputs, the four layer sinks, the GeoPackage and the summary."""
        self._route_parameters()
        for key, _layer, label in self.LAYERS:
            p = QgsProcessingParameterFeatureSink(
                key, label, optional=key != "ROUTE", createByDefault=True
            )
            self._finish(p, f"The {_layer} layer of the GeoPackage oopgis route writes.")
        p = QgsProcessingParameterFileDestination(
            "GPKG",
            "oopgis GeoPackage (every layer)",
            "GeoPackage (*.gpkg)",
            optional=True,
            createByDefault=False,
        )
        self._finish(p, "Optionally keep the whole GeoPackage oopgis route wrote.", True)
        for key, label in (
            ("COST", "Total cost"),
            ("LENGTH", "Length travelled"),
            ("DISAMBIGUATION_COST", "Disambiguation cost"),
            ("N_DISAMBIGUATIONS", "Disambiguations"),
            ("REPLANS", "Replans"),
        ):
            self.addOutput(QgsProcessingOutputNumber(key, label))
        self.addOutput(QgsProcessingOutputString("STATUS", "Status"))
        self.addOutput(QgsProcessingOutputString("JSON", "oopgis JSON summary"))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        """Run ``oopgis route --out`` and copy its layers and JSON summary into the outputs."""
        args = self._route_args(parameters, context, feedback)
        with tempfile.TemporaryDirectory(prefix="oopgis_qgis_") as tmp:
            out = os.path.join(tmp, "route.gpkg")
            text = runner.run([*args, f"--out={out}", "--json"], feedback)
            summary = runner.parse_json(text)
            feedback.pushInfo("oopgis summary: " + text.strip())
            result = {"JSON": text.strip()}
            for key in (
                "cost",
                "length",
                "disambiguation_cost",
                "n_disambiguations",
                "replans",
                "status",
            ):
                if key in summary:
                    result[key.upper()] = summary[key]
            for key, layer, _label in self.LAYERS:
                dest, _ = self._gpkg_layer(out, layer, parameters, key, context, feedback)
                if dest is not None:
                    result[key] = dest
            kept = self._keep_file(out, parameters, "GPKG", context)
            if kept:
                result["GPKG"] = kept
        return result


class WhatIf(_RouteInputs):
    """``oopgis:what_if``: N realizations of the route (``oopgis route --reps N --table``)."""

    _name = "what_if"
    _display = "What-if study (N realizations)"
    _help = (
        "Runs N independent realizations of the obstacle field (or N runs over a given "
        "obstacle layer) and the RD route for each: <i>oopgis route --reps N --table</i>. "
        "Returns a table with one row per realization (cost, length, disambiguation cost, "
        "disambiguations, replans, status) and the summary statistics (mean, sd, median, "
        "5% and 95% quantiles) over the realizations that reached the end point, with the "
        "unreachable count apart, as outputs and in the log. Cancelling stops the oopgis "
        "process; nothing is written."
    )

    STATS = ("mean", "sd", "median", "q05", "q95")

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the route inputs, ``REPS``, the table sink and the statistics outputs."""
        self._route_parameters()
        self._number(
            "REPS",
            "Realizations",
            100,
            integer=True,
            minimum=1,
            help_text="Number of independent realizations (--reps).",
        )
        self.addParameter(QgsProcessingParameterFeatureSink("OUTPUT", "What-if table", TABLE))
        for metric in ("cost", "length", "disambiguation_cost", "n_disambiguations"):
            for stat in self.STATS:
                self.addOutput(
                    QgsProcessingOutputNumber(f"{metric}_{stat}".upper(), f"{metric} {stat}")
                )
        self.addOutput(QgsProcessingOutputNumber("UNREACHABLE", "Unreachable realizations"))
        self.addOutput(QgsProcessingOutputNumber("REPS_DONE", "Realizations"))
        self.addOutput(QgsProcessingOutputString("JSON", "oopgis JSON summary"))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        """Run ``oopgis route --reps --table``; return its table and summary statistics."""
        args = self._route_args(parameters, context, feedback)
        reps = self.parameterAsInt(parameters, "REPS", context)
        with tempfile.TemporaryDirectory(prefix="oopgis_qgis_") as tmp:
            table = os.path.join(tmp, "whatif.csv")
            text = runner.run([*args, f"--reps={reps}", f"--table={table}", "--json"], feedback)
            summary = runner.parse_json(text)
            result = {
                "JSON": text.strip(),
                "REPS_DONE": summary.get("reps", reps),
                "UNREACHABLE": summary.get("unreachable", 0),
            }
            reached = summary.get("reached", reps - result["UNREACHABLE"])
            lines = [
                f"{reps} realizations, {reached} reached, {result['UNREACHABLE']} unreachable; "
                f"statistics over the {reached} reached runs"
            ]
            for metric in ("cost", "length", "disambiguation_cost", "n_disambiguations"):
                stats = summary.get(metric) or {}
                for stat in self.STATS:
                    if stat in stats:
                        result[f"{metric}_{stat}".upper()] = stats[stat]
                lines.append(
                    f"{metric}: "
                    + ", ".join(f"{s} {stats[s]:.6g}" for s in self.STATS if s in stats)
                )
            for line in lines:
                feedback.pushInfo(line)
            uri = Path(table).as_uri() + "?type=csv&delimiter=,&detectTypes=yes&geomType=none"
            result["OUTPUT"], _ = self._copy_layer(
                uri, "delimitedtext", parameters, "OUTPUT", context, feedback
            )
        return result
