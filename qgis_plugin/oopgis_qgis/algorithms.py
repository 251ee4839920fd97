"""The three algorithms: sample_obstacles, rd_route, what_if.

Parameter names, types and wording follow QGIS's own network-analysis algorithms
(``native:shortestpathpointtopoint``): ``INPUT`` is the network, ``START_POINT`` and
``END_POINT`` the endpoints, ``STRATEGY`` shortest or fastest, ``DIRECTION_FIELD`` with
``VALUE_FORWARD``/``VALUE_BACKWARD``/``VALUE_BOTH`` and ``DEFAULT_DIRECTION``,
``SPEED_FIELD``/``DEFAULT_SPEED``, ``TOLERANCE`` and ``OUTPUT``. Each algorithm writes its
inputs for the oopgis command (:mod:`.layers`), runs it in a temporary folder (:mod:`.runner`)
and copies the layers it wrote into its feature sinks, styled. The pattern choices and the
per-pattern parameters come from the generated registry mirror (:mod:`.registry`).
"""

import hashlib
import math
import os
import shutil
import tempfile
from pathlib import Path

from qgis.core import (
    Qgis,
    QgsApplication,
    QgsCoordinateReferenceSystem,
    QgsFeature,
    QgsFeatureSink,
    QgsField,
    QgsFields,
    QgsProcessing,
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterDistance,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterPoint,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
    QgsUnitTypes,
    QgsVectorLayer,
    QgsWkbTypes,
)
from qgis.PyQt.QtCore import QCoreApplication, QMetaType, QVariant

from . import cache as input_cache
from . import layers, registry, runner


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
POINT = _enum("ProcessingSourceType.VectorPoint", QgsProcessing, "TypeVectorPoint")
DOUBLE = _enum("ProcessingNumberParameterType.Double", QgsProcessingParameterNumber, "Double")
INTEGER = _enum("ProcessingNumberParameterType.Integer", QgsProcessingParameterNumber, "Integer")
NUMERIC = _enum("ProcessingFieldParameterDataType.Numeric", QgsProcessingParameterField, "Numeric")
ANY_FIELD = _enum("ProcessingFieldParameterDataType.Any", QgsProcessingParameterField, "Any")
ADVANCED = _enum(
    "ProcessingParameterFlag.Advanced", QgsProcessingParameterDefinition, "FlagAdvanced"
)
OPTIONAL = _enum(
    "ProcessingParameterFlag.Optional", QgsProcessingParameterDefinition, "FlagOptional"
)
NO_GEOMETRY = _enum("WkbType.NoGeometry", QgsWkbTypes, "NoGeometry")
FAST_INSERT = getattr(QgsFeatureSink, "Flag", QgsFeatureSink).FastInsert
METERS = _enum("DistanceUnit.Meters", QgsUnitTypes, "DistanceMeters")
FOLDER = _enum("ProcessingFileParameterBehavior.Folder", QgsProcessingParameterFile, "Folder")
if Qgis.QGIS_VERSION_INT >= 33800:  # QgsField takes QMetaType types from QGIS 3.38 on
    STRING, REAL = QMetaType.Type.QString, QMetaType.Type.Double
else:
    STRING, REAL = QVariant.String, QVariant.Double

COMPOSITIONS = ["single", "independent"]  # the first is the default (the paper's mixed case)
POLICIES = ["rd", "optimistic", "clairvoyant"]
WGS84 = "EPSG:4326"
#: oopgis's one-way values of QGIS's forward / backward / both directions (--oneway-field)
ONEWAY = ("yes", "-1", "no")
#: fields the algorithm adds to the network it writes for oopgis
ONEWAY_FIELD = "oopgis_oneway"
SPEED_FIELD = "oopgis_speed_kmh"


def _tr(text):
    """Translate ``text`` in the plugin's context (``oopgis``)."""
    return QCoreApplication.translate("oopgis", text)


#: parameters whose empty text is a value of its own: no cache folder (build afresh)
EMPTY_IS_A_VALUE = ("CACHE",)


def _filled(value):
    """Whether ``value`` is a given parameter value.

    Not given: None, blank text, NaN, an empty list, and a NULL ``QVariant`` (what
    ``qgis_process run ... PARAM=`` and some dialog widgets send for an empty parameter).
    """
    if value is None:
        return False
    if isinstance(value, QVariant):
        return not value.isNull() and _filled(value.value())
    if isinstance(value, str):
        return value.strip() != ""
    if isinstance(value, float):
        return not math.isnan(value)
    if isinstance(value, (list, tuple)):
        return len(value) > 0
    return True


def _given(parameters):
    """Return ``parameters`` without its empty values, so that QGIS reads them as left out.

    Dialogs send every parameter, the ones left alone included, and scripts pass None, '' or
    NaN: each such value then means the parameter's default, as if it were not given, and no
    empty option reaches the oopgis command. The parameters of :data:`EMPTY_IS_A_VALUE` keep
    an empty text (not None) as an empty text.
    """
    given = {}
    for name, value in parameters.items():
        if _filled(value):
            given[name] = value
        elif name in EMPTY_IS_A_VALUE and value is not None:
            given[name] = ""
    return given


def _is_set(parameters, name, alg=None):
    """Whether parameter ``name`` has a value (given, or its definition's default)."""
    value = parameters.get(name)
    if value is None and alg is not None:
        definition = alg.parameterDefinition(name)
        value = definition.defaultValue() if definition is not None else None
    return _filled(value)


def _help(summary, parameters, example):
    """Return a help text in QGIS's manner: a summary, the parameters, an example."""
    items = "".join(f"<li><b>{name}</b>: {text}</li>" for name, text in parameters)
    return f"<p>{summary}</p><h3>{_tr('Parameters')}</h3><ul>{items}</ul><p>{example}</p>"


class _OopgisAlgorithm(QgsProcessingAlgorithm):
    """Shared parameters (obstacle pattern, marks, seed) and helpers."""

    _name = ""
    _display = ""

    def tr(self, text):
        """Translate ``text`` (Qt's ``tr``, in the plugin's context)."""
        return _tr(text)

    def createInstance(self):  # noqa: N802
        """Return a new instance of this algorithm (QGIS runs each one on its own copy)."""
        return type(self)()

    def name(self):
        """Return the algorithm's id within the provider (``oopgis:<name>``)."""
        return self._name

    def displayName(self):  # noqa: N802
        """Return the algorithm's name as the Processing toolbox shows it."""
        return self.tr(self._display)

    def group(self):
        """Return the toolbox group the algorithm is listed in."""
        return self.tr("Obstacles and routing")

    def groupId(self):  # noqa: N802
        """Return the id of the toolbox group: ``routing``."""
        return "routing"

    # -- parameters ----------------------------------------------------------------------
    def _number(self, name, label, default=None, *, integer=False, optional=False,
                minimum=None, maximum=None, help_text="", advanced=False):  # fmt: skip
        """Add a number parameter (integer or real, optional range, help, advanced flag)."""
        p = QgsProcessingParameterNumber(
            name, label, INTEGER if integer else DOUBLE, defaultValue=default, optional=optional
        )
        if minimum is not None:
            p.setMinimum(minimum)
        if maximum is not None:
            p.setMaximum(maximum)
        self._finish(p, help_text, advanced)

    def _distance(self, name, label, parent, default=None, *, help_text="", advanced=False):
        """Add a distance parameter in the units of ``parent``'s CRS (metres by default)."""
        p = QgsProcessingParameterDistance(
            name, label, defaultValue=default, parentParameterName=parent,
            optional=default is None, minValue=0,
        )  # fmt: skip
        p.setDefaultUnit(METERS)
        self._finish(p, help_text, advanced)

    def _choice(self, name, label, options, default, help_text, advanced=False):
        """Add an enum parameter whose values are its option names (``PATTERN=strauss``)."""
        p = QgsProcessingParameterEnum(name, label, options=options, defaultValue=default)
        p.setUsesStaticStrings(True)
        self._finish(p, help_text, advanced)

    def _finish(self, p, help_text, advanced=False):
        """Set parameter ``p``'s help and advanced flag, and add it."""
        if help_text:
            p.setHelp(help_text)
        if advanced:
            p.setFlags(p.flags() | ADVANCED)
        self.addParameter(p)

    def _pattern_parameters(self, parent, *, default_radius=25.0, default_cost=60.0):
        """Add the obstacle pattern, count, per-pattern, disk, mark and seed parameters."""
        choices = "; ".join(f"{s['name']}: {s['summary']}" for s in registry.patterns())
        self._choice(
            "PATTERN", self.tr("Point process"), registry.names(), registry.names()[0],
            self.tr("Spatial point process placing the disk centres. {0}.").format(choices),
        )  # fmt: skip
        self._count_parameters()
        for spec in registry.parameters():
            self._registry_number(spec)
        self._distance(
            "RADIUS", self.tr("Disk radius"), parent, default_radius,
            help_text=self.tr("Radius of every obstacle disk."),
        )  # fmt: skip
        self._number(
            "COST", self.tr("Disambiguation cost per disk"), default_cost, minimum=0,
            help_text=self.tr("Cost of sensing one disk, in the unit of the route's cost "
                              "(metres, or seconds with the fastest path type)."),
        )  # fmt: skip
        for key, label, default in (("TRUE_BETA", "true", "6,2"), ("FALSE_BETA", "false", "2,6")):
            p = QgsProcessingParameterString(
                key, self.tr("Beta law of the marks of {0} disks (a,b)").format(label), default,
                optional=True,
            )  # fmt: skip
            self._finish(
                p, self.tr("Sensor marks p of {0} disks follow Beta(a, b).").format(label), True
            )
        self._number(
            "SEED", self.tr("Random seed"), 0, integer=True, minimum=0,
            help_text=self.tr("The same seed reproduces the same obstacle field and route."),
        )  # fmt: skip

    def _count_parameters(self):
        """Add the counts (``N_TRUE``, ``N_FALSE`` or ``N``), ``TRUE_SHARE``, ``COMPOSITION``."""
        cluster = ", ".join(registry.names("cluster"))
        not_cluster = self.tr("not used by the cluster processes ({0})").format(cluster)
        self._number(
            "N_TRUE", self.tr("Number of true (blocking) disks"), 10, integer=True, minimum=0,
            help_text=self.tr("Expected count for poisson; {0}.").format(not_cluster),
        )  # fmt: skip
        self._number(
            "N_FALSE", self.tr("Number of false alarms"), 10, integer=True, minimum=0,
            help_text=self.tr("Expected count for poisson; {0}.").format(not_cluster),
        )  # fmt: skip
        self._number(
            "N", self.tr("Disks in one pattern (instead of true and false counts)"), None,
            integer=True, optional=True, minimum=0, advanced=True,
            help_text=self.tr("One pattern of N disks, a share of them true; {0}.").format(
                not_cluster),
        )  # fmt: skip
        self._number(
            "TRUE_SHARE", self.tr("Share of true disks"), None, optional=True, minimum=0,
            maximum=1, advanced=True,
            help_text=self.tr("With N or a cluster process (default 0.5)."),
        )  # fmt: skip
        self._choice(
            "COMPOSITION", self.tr("Composition"), COMPOSITIONS, COMPOSITIONS[0],
            self.tr("single: one pattern of all disks, the true ones picked at random (the "
                    "paper's mixed case); independent: one pattern per kind."), True,
        )  # fmt: skip

    def _registry_number(self, spec):
        """Add the optional number parameter of registry parameter ``spec`` (``d`` as ``D``)."""
        name, text = spec["name"], spec["help"]
        label = text.split(" (")[0]  # "strauss: interaction distance"; details in the help
        required = self.tr("; required by {0}").format(", ".join(spec["patterns"])) if spec.get(
            "required") else ""  # fmt: skip
        self._number(
            name.upper(), f"{label[:1].upper()}{label[1:]}", None,
            integer=bool(spec.get("integer")), optional=True, minimum=spec.get("minimum"),
            maximum=spec.get("maximum"), help_text=f"{text}{required}.",
        )  # fmt: skip

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        """Run the algorithm on its given parameters (empty values count as left out)."""
        return self._process(_given(parameters), context, feedback)

    def _process(self, parameters, context, feedback):
        """Run the algorithm; ``parameters`` holds no empty values."""
        raise NotImplementedError

    def checkParameterValues(self, parameters, context):  # noqa: N802
        """Refuse a pattern without its required parameters (Strauss without D, GAMMA...)."""
        parameters = _given(parameters)
        ok, message = super().checkParameterValues(parameters, context)
        if not ok:
            return ok, message
        if "PATTERN" not in {p.name() for p in self.parameterDefinitions()}:
            return True, ""
        if self._uses_given_obstacles(parameters):
            return True, ""
        name = self.parameterAsEnumString(parameters, "PATTERN", context)
        spec = next((s for s in registry.patterns() if s["name"] == name), None)
        if spec is None:
            return False, self.tr("Unknown point process {0!r}.").format(name)
        missing = [
            p["name"].upper()
            for p in spec["parameters"]
            if p.get("required") and not _is_set(parameters, p["name"].upper(), self)
        ]
        if missing:
            return False, self.tr("The {0} process needs {1}.").format(
                name, self.tr(" and ").join(missing)
            )
        return True, ""

    def _uses_given_obstacles(self, parameters):
        """Whether the obstacles come from a layer (no pattern is sampled)."""
        return False

    def _pattern_args(self, parameters, context, metres):
        """Return the oopgis options of the pattern, count, disk, mark and seed parameters."""
        name = self.parameterAsEnumString(parameters, "PATTERN", context)
        pattern = next(s for s in registry.patterns() if s["name"] == name)
        args = [
            "--pattern=" + name,
            "--composition=" + self.parameterAsEnumString(parameters, "COMPOSITION", context),
        ]
        if pattern.get("kind") != "cluster":  # cluster patterns have random counts
            args += self._count_args(parameters, context)
        numbers = [("true_share", False)]
        numbers += [(spec["name"], bool(spec.get("integer"))) for spec in registry.parameters()]
        numbers += [("cost", False)]
        for key, integer in numbers:
            if not _is_set(parameters, key.upper(), self):
                continue
            if integer:
                value = self.parameterAsInt(parameters, key.upper(), context)
            else:
                value = repr(self.parameterAsDouble(parameters, key.upper(), context))
            args.append(f"{registry.option(key)}={value}")
        args.append(f"--radius={metres('RADIUS')!r}")
        for key, flag in (("TRUE_BETA", "true-beta"), ("FALSE_BETA", "false-beta")):
            text = self.parameterAsString(parameters, key, context).strip()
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

    def _metres(self, parameters, context, crs, feedback):
        """Return a function reading a distance parameter in metres (None when not set).

        Distances are in the units of the parent layer's CRS, as for every QGIS distance
        parameter, converted to metres for oopgis. In a geographic CRS (degrees) oopgis works
        in the network's UTM zone, so the values are taken as metres, and the log says so.
        """
        factor = 1.0
        if crs is not None and crs.isValid():
            if crs.isGeographic():
                feedback.pushInfo(
                    self.tr("{0} is in degrees: distances are read as metres (oopgis works "
                            "in the local UTM zone).").format(crs.authid())
                )  # fmt: skip
            else:
                factor = QgsUnitTypes.fromUnitToUnitFactor(crs.mapUnits(), METERS)

        def metres(name):
            if not _is_set(parameters, name, self):
                return None
            return self.parameterAsDouble(parameters, name, context) * factor

        return metres

    # -- outputs -------------------------------------------------------------------------
    def _copy_layer(self, source_uri, provider, parameters, name, context, feedback,
                    style=None):  # fmt: skip
        """Copy a layer written by oopgis into the sink ``name``; returns (sink id, count)."""
        layer = QgsVectorLayer(source_uri, name, provider)
        if not layer.isValid():
            raise QgsProcessingException(
                self.tr("oopgis wrote no readable layer {0}").format(source_uri)
            )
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
        if style:
            layers.style_output(dest, style, context)
        feedback.pushInfo(self.tr("{0}: {1} features").format(name, count))
        return dest, count

    def _gpkg_layer(self, gpkg, layer, parameters, name, context, feedback):
        """Copy layer ``layer`` of the GeoPackage ``gpkg`` into the sink ``name``, styled."""
        return self._copy_layer(
            f"{gpkg}|layername={layer}", "ogr", parameters, name, context, feedback, layer
        )

    def _keep_file(self, path, parameters, name, context):
        """Copy ``path`` to the file destination ``name`` if one is given; return it or None."""
        if _is_set(parameters, name, self):
            target = self.parameterAsFileOutput(parameters, name, context)
            if target:
                shutil.copyfile(path, target)
                return target
        return None

    def _gpkg_output(self, label):
        """Add ``OUTPUT_GPKG``: optionally keep the whole GeoPackage oopgis wrote (styled)."""
        p = QgsProcessingParameterFileDestination(
            "OUTPUT_GPKG", label, self.tr("GeoPackage (*.gpkg)"), optional=True,
            createByDefault=False,
        )  # fmt: skip
        self._finish(
            p, self.tr("The GeoPackage oopgis wrote, every layer with its default style."), True
        )


class SampleObstacles(_OopgisAlgorithm):
    """``oopgis:sample_obstacles``: an obstacle field in a window polygon (``oopgis sample``)."""

    _name = "sample_obstacles"
    _display = "Sample obstacles"

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help: what it does, its parameters, an example."""
        return _help(
            self.tr("This algorithm samples a field of obstacle disks inside the polygons of "
                    "a layer with a spatial point process ({0}). Each disk is true (it "
                    "blocks) or a false alarm, and carries a sensor mark p drawn from a Beta "
                    "law. The window is projected to its local UTM zone, so the output is in "
                    "metres.").format(", ".join(registry.names())),
            [
                ("INPUT", self.tr("polygon layer: the insertion window")),
                ("PATTERN", self.tr("the point process, with its own parameters (D and GAMMA "
                                    "for strauss, KAPPA and R0 for matern...)")),
                ("N_TRUE, N_FALSE", self.tr("how many true and false disks")),
                ("RADIUS, COST", self.tr("disk radius and cost of sensing a disk")),
                ("OUTPUT", self.tr("the disks (fields x, y, radius, truth, p, cost), the "
                                   "obstacles of the RD route algorithm")),
            ],
            self.tr("Example: 20 true and 20 false disks of radius 500 m, at least 2 km apart "
                    "(PATTERN strauss, D 2000, GAMMA 0), in a county boundary."),
        )  # fmt: skip

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the window, the pattern parameters, the obstacle sink and the outputs."""
        p = QgsProcessingParameterFeatureSource("INPUT", self.tr("Insertion window"), [POLYGON])
        self._finish(p, self.tr("The disk centres fall inside its polygons."))
        self._pattern_parameters("INPUT", default_radius=25.0, default_cost=60.0)
        p = QgsProcessingParameterFeatureSink("OUTPUT", self.tr("Obstacles"), POLYGON)
        self._finish(p, self.tr("The sampled disks."))
        self._gpkg_output(self.tr("oopgis GeoPackage (centres, disks, window, run)"))
        self.addOutput(QgsProcessingOutputNumber("COUNT", self.tr("Disks sampled")))
        self.addOutput(QgsProcessingOutputString("JSON", self.tr("oopgis summary (JSON)")))

    def _process(self, parameters, context, feedback):
        """Run ``oopgis sample`` and copy its obstacles layer into ``OUTPUT``."""
        with tempfile.TemporaryDirectory(prefix="oopgis_qgis_") as tmp:
            window, layer, _, crs = layers.write_source(
                self, parameters, "INPUT", context, feedback, tmp, "window"
            )
            metres = self._metres(parameters, context, crs, feedback)
            out = os.path.join(tmp, "sample.gpkg")
            args = ["sample", f"--window-file={window}", f"--window-layer={layer}"]
            args += self._pattern_args(parameters, context, metres)
            args += [f"--out={out}", "--json"]
            text = runner.run(args, feedback, progress=False)
            feedback.pushInfo(text)
            dest, count = self._gpkg_layer(
                out, "obstacles", parameters, "OUTPUT", context, feedback
            )
            result = {"OUTPUT": dest, "COUNT": count, "JSON": text}
            kept = self._keep_file(out, parameters, "OUTPUT_GPKG", context)
            if kept:
                result["OUTPUT_GPKG"] = kept
        return result


class _RouteInputs(_OopgisAlgorithm):
    """Network (lines or raster), endpoints, window, obstacles: shared by route and what-if."""

    def _route_parameters(self):
        """Add the network, endpoint, window, obstacle, pattern and policy parameters."""
        self._network_parameters()
        p = QgsProcessingParameterPoint("START_POINT", self.tr("Start point"), optional=True)
        self._finish(p, self.tr("Projected onto the nearest line, as the native algorithms "
                                "do; the walk starts at the point, the connector counted "
                                "(default: the node nearest the network's north-west "
                                "corner)."))  # fmt: skip
        p = QgsProcessingParameterPoint("END_POINT", self.tr("End point"), optional=True)
        self._finish(p, self.tr("Projected onto the nearest line; the walk ends at the point "
                                "(default: the node nearest the south-east corner)."))  # fmt: skip
        self._distance(
            "MAX_SNAP", self.tr("Largest distance from a point to the network"), "INPUT",
            help_text=self.tr("Farther endpoints are refused (default 250 m on streets)."),
            advanced=True,
        )  # fmt: skip
        p = QgsProcessingParameterFeatureSource(
            "WINDOW", self.tr("Insertion window"), [POLYGON], optional=True
        )
        self._finish(p, self.tr("Polygons the sampled disk centres fall in (default: the "
                                "network's extent)."))  # fmt: skip
        p = QgsProcessingParameterBoolean(
            "ON_NETWORK", self.tr("Place the disk centres on the network"), False
        )
        self._finish(p, self.tr("Centres on the network's lines, length-weighted."))
        self._distance(
            "KEEP_CLEAR", self.tr("Keep disk centres away from the endpoints"), "INPUT",
            help_text=self.tr("No disk centre this close to the start or end point."),
            advanced=True,
        )  # fmt: skip
        p = QgsProcessingParameterFeatureSource(
            "OBSTACLES", self.tr("Obstacle layer (instead of sampling)"), [ANY_GEOMETRY],
            optional=True,
        )  # fmt: skip
        self._finish(p, self.tr("A layer with the fields x, y, radius, truth, p, cost, e.g. "
                                "the output of Sample obstacles; the point-process parameters "
                                "are then not used."))  # fmt: skip
        self._pattern_parameters("INPUT", default_radius=25.0, default_cost=60.0)
        self._choice(
            "POLICY", self.tr("Policy"), POLICIES, POLICIES[0],
            self.tr("rd: Reset Disambiguation; optimistic and clairvoyant: baselines."), True,
        )  # fmt: skip
        self._number(
            "PENALTY_FACTOR", self.tr("Risk penalty factor"), None, optional=True, minimum=0,
            advanced=True, help_text=self.tr("Factor of the risk term of the edge weights "
                                             "(default 0.5)."),
        )  # fmt: skip

    def _network_parameters(self):
        """Add ``INPUT`` (or ``RASTER``) and the native direction, speed and cost fields."""
        p = QgsProcessingParameterFeatureSource(
            "INPUT", self.tr("Vector layer representing network"), [LINE], optional=True
        )
        self._finish(p, self.tr("Street or path lines; lines are joined where they cross or "
                                "touch. Give this or a raster grid."))  # fmt: skip
        p = QgsProcessingParameterEnum(
            "STRATEGY", self.tr("Path type to calculate"),
            options=[self.tr("Shortest"), self.tr("Fastest")], defaultValue=0,
        )  # fmt: skip
        self._finish(p, self.tr("Shortest: costs in metres; fastest: travel time in seconds "
                                "from the speed field."))  # fmt: skip
        self._field("DIRECTION_FIELD", self.tr("Direction field"), ANY_FIELD)
        for key, label in (
            ("VALUE_FORWARD", self.tr("Value for forward direction")),
            ("VALUE_BACKWARD", self.tr("Value for backward direction")),
            ("VALUE_BOTH", self.tr("Value for both directions")),
        ):
            p = QgsProcessingParameterString(key, label, None, optional=True)
            self._finish(p, self.tr("A value of the direction field."), True)
        p = QgsProcessingParameterEnum(
            "DEFAULT_DIRECTION", self.tr("Default direction"),
            options=[self.tr("Forward direction"), self.tr("Backward direction"),
                     self.tr("Both directions")], defaultValue=2,
        )  # fmt: skip
        self._finish(p, self.tr("Direction of lines whose direction field matches no value."),
                     True)  # fmt: skip
        self._field("SPEED_FIELD", self.tr("Speed field"), NUMERIC)
        self._number(
            "DEFAULT_SPEED", self.tr("Default speed (km/h)"), 50, minimum=0, advanced=True,
            help_text=self.tr("Speed of lines without a speed value (fastest path)."),
        )  # fmt: skip
        self._distance(
            "TOLERANCE", self.tr("Topology tolerance"), "INPUT", advanced=True,
            help_text=self.tr("Line ends closer than this are one node (default 0.5 m)."),
        )  # fmt: skip
        self._field("COST_FIELD", self.tr("Cost field (instead of the length)"), NUMERIC)
        p = QgsProcessingParameterRasterLayer(
            "RASTER", self.tr("Raster grid (instead of a vector network)"), optional=True
        )
        self._finish(p, self.tr("A grid whose passable cells are joined to their 8 "
                                "neighbours."))  # fmt: skip
        p = QgsProcessingParameterString(
            "PASSABLE", self.tr("Passable raster values (comma-separated)"), "", optional=True
        )
        self._finish(p, self.tr("Raster cell values that can be crossed, e.g. 0."))
        self._cache_parameter()

    def _field(self, key, label, kind):
        """Add an optional, advanced field parameter of ``INPUT``."""
        p = QgsProcessingParameterField(key, label, None, "INPUT", kind, optional=True)
        self._finish(p, self._field_help(key), True)

    def _field_help(self, key):
        return {
            "DIRECTION_FIELD": self.tr("Lines are one-way forward, one-way backward or "
                                       "two-way by its value; a disk still blocks a street in "
                                       "both directions."),
            "SPEED_FIELD": self.tr("Speed in km/h, for the fastest path."),
            "COST_FIELD": self.tr("A numeric field whose value is the line's cost."),
        }[key]  # fmt: skip

    def checkParameterValues(self, parameters, context):  # noqa: N802
        """Also refuse a network given twice or not at all, and direction values alone."""
        parameters = _given(parameters)
        ok, message = super().checkParameterValues(parameters, context)
        if not ok:
            return ok, message
        if _is_set(parameters, "INPUT", self) == _is_set(parameters, "RASTER", self):
            return False, self.tr("Give either a vector network (INPUT) or a raster grid.")
        values = [k for k in ("VALUE_FORWARD", "VALUE_BACKWARD", "VALUE_BOTH")
                  if _is_set(parameters, k, self)]  # fmt: skip
        if values and not _is_set(parameters, "DIRECTION_FIELD", self):
            return False, self.tr("{0} needs a direction field.").format(", ".join(values))
        if _is_set(parameters, "RASTER", self) and not any(
            _is_set(parameters, k, self) for k in ("PASSABLE",)
        ):
            return False, self.tr("A raster grid needs its passable values.")
        return True, ""

    def _uses_given_obstacles(self, parameters):
        return _is_set(parameters, "OBSTACLES", self)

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

    def _route_args(self, parameters, context, feedback, tmp):
        """Return the ``oopgis route`` arguments of the parameters (without the outputs)."""
        network, crs = self._network_args(parameters, context, feedback, tmp)
        metres = self._metres(parameters, context, crs, feedback)
        args = ["route", *network]
        for key, option in (("TOLERANCE", "--snap-tolerance"), ("MAX_SNAP", "--max-snap"),
                            ("KEEP_CLEAR", "--keep-clear")):  # fmt: skip
            if key == "TOLERANCE" and not _is_set(parameters, "INPUT", self):
                continue  # it joins line ends; oopgis refuses it for a raster
            value = metres(key)
            if value is not None:
                args.append(f"{option}={value!r}")
        args += [
            f"--{flag}={self._point_arg(parameters, name, context)}"
            for name, flag in (("START_POINT", "from"), ("END_POINT", "to"))
            if _is_set(parameters, name, self)
        ]
        if _is_set(parameters, "WINDOW", self):
            path, _, _, _ = layers.write_source(
                self, parameters, "WINDOW", context, feedback, tmp, "window"
            )
            args.append(f"--window-file={path}")
        if self.parameterAsBoolean(parameters, "ON_NETWORK", context):
            args.append("--on-network")
        args += self._obstacle_args(parameters, context, feedback, tmp, metres)
        args.append("--policy=" + self.parameterAsEnumString(parameters, "POLICY", context))
        if _is_set(parameters, "PENALTY_FACTOR", self):
            factor = self.parameterAsDouble(parameters, "PENALTY_FACTOR", context)
            args.append(f"--penalty-factor={factor!r}")
        return args

    def _network_args(self, parameters, context, feedback, tmp):
        """Return ``(--lines ... or --raster ..., the network's CRS or None)``.

        With a cache folder the lines are kept under ``CACHE/inputs/<digest of the written
        features>/``: the same lines and fields give the very same file, whose built network
        ``oopgis --cache`` then reads back instead of noding the lines again.
        """
        cache = self.parameterAsString(parameters, "CACHE", context).strip()
        if not _is_set(parameters, "INPUT", self):
            args = self._raster_args(parameters, context)
            return ([*args, f"--cache={cache}"] if cache else args), None
        extra, args = self._derived_fields(parameters, context)
        hasher = hashlib.sha256() if cache else None
        path, layer, count, crs = layers.write_source(
            self, parameters, "INPUT", context, feedback, tmp, "network", extra, hasher
        )
        feedback.pushInfo(self.tr("Network: {0} lines").format(count))
        if cache:
            kept = os.path.join(cache, "inputs", hasher.hexdigest()[:32])
            path = input_cache.keep_input(path, kept)
            args.append(f"--cache={cache}")
        args = [f"--lines={path}", f"--lines-layer={layer}", *args]
        if _is_set(parameters, "COST_FIELD", self):
            field = self.parameterAsString(parameters, "COST_FIELD", context)
            args.append(f"--cost-field={field}")
        return args, crs

    def _cache_parameter(self):
        """Add ``CACHE``: the folder of built networks (default in the QGIS profile)."""
        default = os.path.join(QgsApplication.qgisSettingsDirPath(), "oopgis", "network-cache")
        p = QgsProcessingParameterFile(
            "CACHE", self.tr("Network cache folder"), FOLDER, defaultValue=default, optional=True
        )
        text = self.tr("Networks built from the lines (or the raster) are kept here and read "
                       "back while the lines, their fields and the network options are "
                       "unchanged (the 16 most recently used inputs are kept); empty: build "
                       "afresh every run.")  # fmt: skip
        self._finish(p, text, True)

    def _derived_fields(self, parameters, context):
        """Return the one-way and speed fields added to the network, and their options.

        QGIS's direction convention (a field, its forward/backward/both values and a default
        direction) becomes oopgis's one-way field (``yes``, ``-1``, ``no``) with
        ``--directed``; the fastest path type becomes ``--weight travel_time`` over a speed
        field in km/h (the layer's speed field, the default speed where it has none).
        """
        fields, getters, args = [], [], []
        direction = self.parameterAsString(parameters, "DIRECTION_FIELD", context)
        default = self.parameterAsEnum(parameters, "DEFAULT_DIRECTION", context)
        if direction or default != 2:
            values = [self.parameterAsString(parameters, k, context)
                      for k in ("VALUE_FORWARD", "VALUE_BACKWARD", "VALUE_BOTH")]  # fmt: skip

            def oneway(feature, field=direction, values=values, default=default):
                value = str(feature[field]) if field else None
                for i, given in enumerate(values):
                    if given and value == given:
                        return ONEWAY[i]
                return ONEWAY[default]

            fields.append(QgsField(ONEWAY_FIELD, STRING))
            getters.append(oneway)
            args += [f"--oneway-field={ONEWAY_FIELD}", "--directed"]
        if self.parameterAsEnum(parameters, "STRATEGY", context) == 1:
            speed = self.parameterAsString(parameters, "SPEED_FIELD", context)
            fallback = self.parameterAsDouble(parameters, "DEFAULT_SPEED", context)

            def kmh(feature, field=speed, fallback=fallback):
                value = feature[field] if field else None
                try:
                    value = float(value)
                except (TypeError, ValueError):
                    return fallback
                return value if value > 0 and math.isfinite(value) else fallback

            fields.append(QgsField(SPEED_FIELD, REAL))
            getters.append(kmh)
            args += ["--weight=travel_time", f"--speed-field={SPEED_FIELD}"]
        if not fields:
            return None, args
        return (fields, lambda feature: [get(feature) for get in getters]), args

    def _raster_args(self, parameters, context):
        """Return ``--raster`` (the raster layer's file) and ``--passable``."""
        raster = self.parameterAsRasterLayer(parameters, "RASTER", context)
        if raster is None:
            raise QgsProcessingException(self.invalidRasterError(parameters, "RASTER"))
        source = raster.source().split("|")[0]
        if not os.path.isfile(source):
            raise QgsProcessingException(
                self.tr("The raster must be a file (got {0}).").format(source)
            )
        passable = self.parameterAsString(parameters, "PASSABLE", context).strip()
        return [f"--raster={source}", f"--passable={passable.replace(' ', '')}"]

    def _obstacle_args(self, parameters, context, feedback, tmp, metres):
        """Return ``--obstacles`` with seed, radius and cost, or the sampled pattern's options."""
        if not _is_set(parameters, "OBSTACLES", self):
            return self._pattern_args(parameters, context, metres)
        path, layer, _, _ = layers.write_source(
            self, parameters, "OBSTACLES", context, feedback, tmp, "obstacles"
        )
        args = [f"--obstacles={path}", f"--obstacles-layer={layer}"]
        args += [
            a
            for a in self._pattern_args(parameters, context, metres)
            if a.startswith(("--seed=", "--radius=", "--cost="))
        ]
        return args


class RdRoute(_RouteInputs):
    """``oopgis:rd_route``: one Reset Disambiguation route (``oopgis route --out``)."""

    _name = "rd_route"
    _display = "RD route (point to point)"

    LAYERS = (
        ("OUTPUT", "route", "Route"),
        ("OUTPUT_LEGS", "route_legs", "Route legs"),
        ("OUTPUT_OBSTACLES", "obstacles", "Obstacles"),
        ("OUTPUT_DISAMBIGUATIONS", "disambiguations", "Disambiguations"),
        ("OUTPUT_ENDPOINTS", "endpoints", "Start and end points"),
    )

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help: what it does, its parameters, an example."""
        return _help(
            self.tr("This algorithm computes a route between given start and end points "
                    "across obstacle disks whose truth is unknown, with the Reset "
                    "Disambiguation policy: it plans on risk-weighted costs, senses a disk "
                    "before entering it (paying its cost), and replans from where it stands. "
                    "The disks are sampled with a point process or read from a layer. The "
                    "outputs are in the network's local UTM zone."),
            [
                ("INPUT", self.tr("the network lines (or RASTER, a grid)")),
                ("START_POINT, END_POINT", self.tr("projected onto their nearest lines, "
                                                   "the connectors walked")),
                ("STRATEGY, DIRECTION_FIELD, SPEED_FIELD", self.tr(
                    "as in the shortest path algorithms of Network analysis")),
                ("PATTERN, N_TRUE, N_FALSE, RADIUS, COST", self.tr("the sampled disks")),
                ("OBSTACLES", self.tr("disks from a layer instead")),
                ("OUTPUT, OUTPUT_LEGS", self.tr("the walk, and the walk split at each replan")),
                ("OUTPUT_OBSTACLES", self.tr("the disks: true ones red, false ones dashed, "
                                             "the sensed ones crossed")),
                ("TRAVEL_COST", self.tr("the total cost: length walked plus sensing costs")),
            ],
            self.tr("Example: 15 true and 15 false disks of radius 40 m on a city's streets, "
                    "each costing 60 m to sense."),
        )  # fmt: skip

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the route inputs, the layer sinks, the GeoPackage and the summary."""
        self._route_parameters()
        for key, layer, label in self.LAYERS:
            p = QgsProcessingParameterFeatureSink(
                key, self.tr(label), optional=key != "OUTPUT", createByDefault=True
            )
            self._finish(p, self.tr("The {0} layer, styled.").format(layer))
        self._gpkg_output(self.tr("oopgis GeoPackage (every layer)"))
        for key, label in (
            ("TRAVEL_COST", "Travel cost"),
            ("LENGTH", "Length travelled"),
            ("DISAMBIGUATION_COST", "Disambiguation cost"),
            ("N_DISAMBIGUATIONS", "Disks sensed"),
            ("REPLANS", "Replans"),
        ):
            self.addOutput(QgsProcessingOutputNumber(key, self.tr(label)))
        self.addOutput(QgsProcessingOutputString("STATUS", self.tr("Status")))
        self.addOutput(QgsProcessingOutputString("JSON", self.tr("oopgis summary (JSON)")))

    def _process(self, parameters, context, feedback):
        """Run ``oopgis route --out`` and copy its layers and JSON summary into the outputs."""
        with tempfile.TemporaryDirectory(prefix="oopgis_qgis_") as tmp:
            args = self._route_args(parameters, context, feedback, tmp)
            out = os.path.join(tmp, "route.gpkg")
            text = runner.run([*args, f"--out={out}", "--json"], feedback)
            summary = runner.parse_json(text)
            feedback.pushInfo("oopgis summary: " + text.strip())
            result = {"JSON": text.strip(), "TRAVEL_COST": summary.get("cost")}
            for key in ("length", "disambiguation_cost", "n_disambiguations", "replans",
                        "status"):  # fmt: skip
                if key in summary:
                    result[key.upper()] = summary[key]
            for key, layer, _label in self.LAYERS:
                dest, _ = self._gpkg_layer(out, layer, parameters, key, context, feedback)
                if dest is not None:
                    result[key] = dest
            kept = self._keep_file(out, parameters, "OUTPUT_GPKG", context)
            if kept:
                result["OUTPUT_GPKG"] = kept
        return result


class WhatIf(_RouteInputs):
    """``oopgis:what_if``: N realizations of the route (``oopgis route --reps N --table``)."""

    _name = "what_if"
    _display = "What-if study (N realizations)"

    STATS = ("mean", "sd", "median", "q05", "q95")
    METRICS = ("cost", "length", "disambiguation_cost", "n_disambiguations")

    def shortHelpString(self):  # noqa: N802
        """Return the algorithm's help: what it does, its parameters, an example."""
        return _help(
            self.tr("This algorithm repeats the RD route over independent obstacle fields "
                    "(or over one obstacle layer) and summarises the runs. Realization i is "
                    "seeded by (seed, i), so the study is reproducible. The statistics are "
                    "over the runs that reached the end point; the unreachable ones are "
                    "counted apart, and the reached share comes with its 95% Wilson "
                    "interval."),
            [
                ("INPUT ... COST", self.tr("as for RD route")),
                ("REPS", self.tr("number of realizations")),
                ("OUTPUT", self.tr("one row per realization: cost, length, disambiguation "
                                   "cost, disks sensed, replans, status")),
                ("OUTPUT_HTML", self.tr("the summary and a histogram of the costs")),
                ("REACHED_SHARE, COST_MEAN, COST_Q95, ...", self.tr("the summary")),
            ],
            self.tr("Example: 100 realizations of 15 true and 15 false disks on a street "
                    "network give the mean and 95% quantile of the cost over the reached "
                    "runs."),
        )  # fmt: skip

    def initAlgorithm(self, config=None):  # noqa: N802
        """Declare the route inputs, ``REPS``, the table sink and the statistics outputs."""
        self._route_parameters()
        self._number(
            "REPS", self.tr("Realizations"), 100, integer=True, minimum=1,
            help_text=self.tr("Number of independent realizations."),
        )  # fmt: skip
        p = QgsProcessingParameterFeatureSink("OUTPUT", self.tr("What-if table"), TABLE)
        self._finish(p, self.tr("One row per realization."))
        p = QgsProcessingParameterFileDestination(
            "OUTPUT_HTML", self.tr("What-if summary"), self.tr("HTML files (*.html)"),
            optional=True, createByDefault=True,
        )  # fmt: skip
        self._finish(p, self.tr("The summary and a histogram of the costs."))
        for key, label in (
            ("REPS_DONE", "Realizations"),
            ("REACHED", "Realizations that reached the end point"),
            ("UNREACHABLE", "Realizations that could not reach it"),
            ("REACHED_SHARE", "Reached share"),
            ("REACHED_SHARE_LOW", "Reached share, 95% Wilson interval, low"),
            ("REACHED_SHARE_HIGH", "Reached share, 95% Wilson interval, high"),
        ):
            self.addOutput(QgsProcessingOutputNumber(key, self.tr(label)))
        for metric in self.METRICS:
            for stat in self.STATS:
                label = self.tr("{0} {1} (reached runs)").format(metric.replace("_", " "), stat)
                self.addOutput(QgsProcessingOutputNumber(f"{metric}_{stat}".upper(), label))
        self.addOutput(QgsProcessingOutputString("JSON", self.tr("oopgis summary (JSON)")))

    def _process(self, parameters, context, feedback):
        """Run ``oopgis route --reps --table``; return its table and summary statistics."""
        reps = self.parameterAsInt(parameters, "REPS", context)
        with tempfile.TemporaryDirectory(prefix="oopgis_qgis_") as tmp:
            args = self._route_args(parameters, context, feedback, tmp)
            table = os.path.join(tmp, "whatif.csv")
            text = runner.run([*args, f"--reps={reps}", f"--table={table}", "--json"], feedback)
            summary = runner.parse_json(text)
            result = self._summary(summary, reps, feedback)
            result["JSON"] = text.strip()
            uri = Path(table).as_uri() + "?type=csv&delimiter=,&detectTypes=yes&geomType=none"
            result["OUTPUT"], _ = self._copy_layer(
                uri, "delimitedtext", parameters, "OUTPUT", context, feedback
            )
            if _is_set(parameters, "OUTPUT_HTML", self):
                html = self.parameterAsFileOutput(parameters, "OUTPUT_HTML", context)
                if html:
                    costs = _reached_costs(table)
                    Path(html).write_text(_report(self, result, costs), encoding="utf-8")
                    result["OUTPUT_HTML"] = html
        return result

    def _summary(self, summary, reps, feedback):
        """Return the summary outputs, and log them."""
        done = summary.get("reps", reps)
        unreachable = summary.get("unreachable", 0)
        reached = summary.get("reached", done - unreachable)
        low, high = (summary.get("reached_share_ci") or [None, None])[:2]
        result = {
            "REPS_DONE": done, "REACHED": reached, "UNREACHABLE": unreachable,
            "REACHED_SHARE": summary.get("reached_share", reached / done if done else None),
            "REACHED_SHARE_LOW": low, "REACHED_SHARE_HIGH": high,
        }  # fmt: skip
        lines = [
            self.tr("{0} realizations, {1} reached ({2}), {3} unreachable; statistics over "
                    "the {1} reached runs").format(done, reached, _share(result), unreachable)
        ]  # fmt: skip
        for metric in self.METRICS:
            stats = summary.get(metric) or {}
            for stat in self.STATS:
                if stats.get(stat) is not None:
                    result[f"{metric}_{stat}".upper()] = stats[stat]
            lines.append(
                f"{metric}: "
                + ", ".join(f"{s} {stats[s]:.6g}" for s in self.STATS if stats.get(s) is not None)
            )
        for line in lines:
            feedback.pushInfo(line)
        return result


def _share(result):
    """``"96.0%, 95% CI 86.5-98.9%"``: the reached share and its Wilson interval."""
    share, low, high = (result.get(k) for k in ("REACHED_SHARE", "REACHED_SHARE_LOW",
                                                 "REACHED_SHARE_HIGH"))  # fmt: skip
    if share is None:
        return "n/a"
    text = f"{100 * share:.1f}%"
    if low is not None and high is not None:
        text += f", 95% Wilson interval {100 * low:.1f}-{100 * high:.1f}%"
    return text


def _reached_costs(table):
    """Return the costs of the reached realizations of the what-if table (CSV)."""
    import csv

    with open(table, newline="", encoding="utf-8") as fh:
        return [float(r["cost"]) for r in csv.DictReader(fh) if r.get("status") == "reached"]


def _report(alg, result, costs, bins=20):
    """Return the HTML summary of a what-if study with an SVG histogram of the costs."""
    rows = "".join(
        f"<tr><td>{key.lower()}</td><td>{value:.6g}</td></tr>"
        for key, value in result.items()
        if isinstance(value, (int, float)) and not isinstance(value, bool)
    )
    svg = ""
    if costs:
        lo, hi = min(costs), max(costs)
        width = (hi - lo) / bins or 1.0
        counts = [0] * bins
        for c in costs:
            counts[min(int((c - lo) / width), bins - 1)] += 1
        top = max(counts)
        caption = alg.tr("cost of the {0} reached runs, {1} bins").format(len(costs), bins)
        tallest = alg.tr("tallest bar: {0} runs").format(top)
        bars = "".join(
            f'<rect x="{40 + i * 20}" y="{210 - 180 * n / top:.1f}" width="18" '
            f'height="{180 * n / top:.1f}" fill="#1f78b4"><title>{lo + i * width:.6g}-'
            f"{lo + (i + 1) * width:.6g}: {n}</title></rect>"
            for i, n in enumerate(counts)
        )
        svg = (
            f'<svg xmlns="http://www.w3.org/2000/svg" width="{60 + 20 * bins}" height="250">'
            f'{bars}<line x1="38" y1="210" x2="{42 + 20 * bins}" y2="210" stroke="black"/>'
            f'<text x="40" y="228" font-size="12">{lo:.6g}</text>'
            f'<text x="{20 * bins}" y="228" font-size="12">{hi:.6g}</text>'
            f'<text x="40" y="246" font-size="12">{caption}</text>'
            f'<text x="40" y="20" font-size="12">{tallest}</text></svg>'
        )
    title = alg.tr("What-if study")
    return (
        f"<html><head><meta charset='utf-8'><title>{title}</title></head><body>"
        f"<h2>{title}</h2><p>{alg.tr('Reached share')}: {_share(result)}</p>"
        f"<p>{alg.tr('Statistics over the reached runs only.')}</p>{svg}"
        f"<table border='1' cellpadding='3'>{rows}</table></body></html>"
    )
