"""The shared base of the oopgis algorithms, as ``GdalAlgorithm`` is of QGIS's GDAL ones.

Each algorithm (one module apiece: :mod:`.sample_obstacles`, :mod:`.rd_route`,
:mod:`.what_if`, :mod:`.fit_obstacles`, :mod:`.compare_placements`,
:mod:`.optimize_placement`) writes its inputs for the oopgis command (:mod:`.layers`), runs
it in a temporary folder (:mod:`.runner`) and copies the layers it wrote into its feature
sinks, styled. Here: the QGIS enums of every version, the empty-value handling, the pattern
parameters (from the generated registry mirror, :mod:`.registry`), the command run and the
sinks.
"""

import math
import shutil
import tempfile

from qgis.core import (
    Qgis,
    QgsCoordinateReferenceSystem,
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsProcessing,
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterDistance,
    QgsProcessingParameterEnum,
    QgsProcessingParameterField,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterString,
    QgsUnitTypes,
    QgsVectorLayer,
    QgsWkbTypes,
)
from qgis.PyQt.QtCore import QCoreApplication, QMetaType, QVariant

from . import layers, registry, runner


def _enum(scoped, legacy_owner, legacy_name):
    """Return the scoped enum member of newer QGIS (``Qgis.X.Y``), else the 3.22 unscoped one."""
    owner, _, member = scoped.partition(".")
    value = getattr(getattr(Qgis, owner, None), member, None)
    return value if value is not None else getattr(legacy_owner, legacy_name)


POINT = _enum("ProcessingSourceType.VectorPoint", QgsProcessing, "TypeVectorPoint")
LINE = _enum("ProcessingSourceType.VectorLine", QgsProcessing, "TypeVectorLine")
POLYGON = _enum("ProcessingSourceType.VectorPolygon", QgsProcessing, "TypeVectorPolygon")
ANY_GEOMETRY = _enum(
    "ProcessingSourceType.VectorAnyGeometry", QgsProcessing, "TypeVectorAnyGeometry"
)
TABLE = _enum("ProcessingSourceType.Vector", QgsProcessing, "TypeVector")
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
    STRING, REAL, INT = QMetaType.Type.QString, QMetaType.Type.Double, QMetaType.Type.Int
else:
    STRING, REAL, INT = QVariant.String, QVariant.Double, QVariant.Int

COMPOSITIONS = ["single", "independent"]  # the first is the default (the paper's mixed case)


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


class OopgisAlgorithm(QgsProcessingAlgorithm):
    """Shared parameters (obstacle pattern, marks, seed), checks, the command run and sinks.

    A subclass sets ``_name`` and ``_display``, declares its parameters in ``initAlgorithm``
    and implements ``_process`` (and may extend ``_check``): both receive the parameters
    without their empty values.
    """

    _name = ""
    _display = ""

    def tr(self, text):
        """Translate ``text`` (Qt's ``tr``, in the plugin's context ``oopgis``)."""
        return QCoreApplication.translate("oopgis", text)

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

    def _is_set(self, parameters, name):
        """Whether parameter ``name`` has a value (given, or its definition's default)."""
        value = parameters.get(name)
        if value is None:
            definition = self.parameterDefinition(name)
            value = definition.defaultValue() if definition is not None else None
        return _filled(value)

    def _help(self, summary, parameters, example):
        """Return a help text in QGIS's manner: a summary, the parameters, an example."""
        items = "".join(f"<li><b>{name}</b>: {text}</li>" for name, text in parameters)
        head = self.tr("Parameters")
        return f"<p>{summary}</p><h3>{head}</h3><ul>{items}</ul><p>{example}</p>"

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

    @staticmethod
    def _folder():
        """Return a temporary folder (context manager) for the command's inputs and outputs."""
        return tempfile.TemporaryDirectory(prefix="oopgis_qgis_")

    @staticmethod
    def _run(args, feedback, *, progress=True):
        """Run ``oopgis ARGS --json`` through :mod:`.runner`; return its stdout, stripped."""
        return runner.run([*args, "--json"], feedback, progress=progress).strip()

    def checkParameterValues(self, parameters, context):  # noqa: N802
        """Check the given parameters (empty values count as left out): QGIS's checks first."""
        parameters = _given(parameters)
        ok, message = super().checkParameterValues(parameters, context)
        if not ok:
            return ok, message
        return self._check(parameters, context)

    def _check(self, parameters, context):
        """Refuse a pattern without its required parameters (Strauss without D, GAMMA...)."""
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
            if p.get("required") and not self._is_set(parameters, p["name"].upper())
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
            if not self._is_set(parameters, key.upper()):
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
        if self._is_set(parameters, "N"):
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
            if not self._is_set(parameters, name):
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
        if self._is_set(parameters, name):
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
