"""The inputs ``rd_route`` and ``what_if`` share: network, endpoints, window, obstacles, policy.

Parameter names, types and wording follow QGIS's own network-analysis algorithms
(``native:shortestpathpointtopoint``): ``INPUT`` is the network, ``START_POINT`` and
``END_POINT`` the endpoints, ``STRATEGY`` shortest or fastest, ``DIRECTION_FIELD`` with
``VALUE_FORWARD``/``VALUE_BACKWARD``/``VALUE_BOTH`` and ``DEFAULT_DIRECTION``,
``SPEED_FIELD``/``DEFAULT_SPEED``, ``TOLERANCE`` and ``OUTPUT``. The network may also be a
raster grid (``RASTER``, ``PASSABLE``); the obstacles are sampled with a point process (the
parameters of :mod:`.base`) or read from a layer (``OBSTACLES``).
"""

import hashlib
import math
import os

from qgis.core import (
    QgsApplication,
    QgsCoordinateReferenceSystem,
    QgsField,
    QgsProcessingException,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFile,
    QgsProcessingParameterPoint,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
)

from . import cache as input_cache
from . import layers
from .base import (
    ANY_FIELD,
    ANY_GEOMETRY,
    FOLDER,
    LINE,
    NUMERIC,
    POLYGON,
    REAL,
    STRING,
    OopgisAlgorithm,
)

POLICIES = ["rd", "optimistic", "clairvoyant"]
WGS84 = "EPSG:4326"
#: oopgis's one-way values of QGIS's forward / backward / both directions (--oneway-field)
ONEWAY = ("yes", "-1", "no")
#: fields the algorithm adds to the network it writes for oopgis
ONEWAY_FIELD = "oopgis_oneway"
SPEED_FIELD = "oopgis_speed_kmh"


class RouteInputsAlgorithm(OopgisAlgorithm):
    """Network (lines or raster), endpoints, window, obstacles: shared by route and what-if."""

    def _route_parameters(self):
        """Add the network, endpoint, window, obstacle, pattern and policy parameters."""
        self._network_parameters()
        self._place_parameters()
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
        self._penalty_parameter()

    def _penalty_parameter(self):
        """Add ``PENALTY_FACTOR``: the factor of RD's risk term (advanced)."""
        self._number(
            "PENALTY_FACTOR", self.tr("Risk penalty factor"), None, optional=True, minimum=0,
            advanced=True, help_text=self.tr("Factor of the risk term of the edge weights "
                                             "(default 0.5)."),
        )  # fmt: skip

    def _place_parameters(self):
        """Add the endpoints, ``MAX_SNAP``, the window, ``ON_NETWORK`` and ``KEEP_CLEAR``."""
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

    def _check(self, parameters, context):
        """Also refuse a network given twice or not at all, and direction values alone."""
        ok, message = super()._check(parameters, context)
        if not ok:
            return ok, message
        if self._is_set(parameters, "INPUT") == self._is_set(parameters, "RASTER"):
            return False, self.tr("Give either a vector network (INPUT) or a raster grid.")
        values = [k for k in ("VALUE_FORWARD", "VALUE_BACKWARD", "VALUE_BOTH")
                  if self._is_set(parameters, k)]  # fmt: skip
        if values and not self._is_set(parameters, "DIRECTION_FIELD"):
            return False, self.tr("{0} needs a direction field.").format(", ".join(values))
        if self._is_set(parameters, "RASTER") and not any(
            self._is_set(parameters, k) for k in ("PASSABLE",)
        ):
            return False, self.tr("A raster grid needs its passable values.")
        return True, ""

    def _uses_given_obstacles(self, parameters):
        return self._is_set(parameters, "OBSTACLES")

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
        args, metres = self._place_args(parameters, context, feedback, tmp)
        args = ["route", *args]
        args += self._obstacle_args(parameters, context, feedback, tmp, metres)
        args.append("--policy=" + self.parameterAsEnumString(parameters, "POLICY", context))
        return args + self._penalty_args(parameters, context)

    def _penalty_args(self, parameters, context):
        """Return ``--penalty-factor`` when ``PENALTY_FACTOR`` is given."""
        if not self._is_set(parameters, "PENALTY_FACTOR"):
            return []
        factor = self.parameterAsDouble(parameters, "PENALTY_FACTOR", context)
        return [f"--penalty-factor={factor!r}"]

    def _place_args(self, parameters, context, feedback, tmp):
        """Return the network, snapping, endpoint and window arguments, and the metres reader.

        What ``oopgis route`` and ``oopgis optimize`` share: the network (written for oopgis),
        the snap options, ``--from``/``--to``, ``--window-file`` and ``--on-network``.
        """
        network, crs = self._network_args(parameters, context, feedback, tmp)
        metres = self._metres(parameters, context, crs, feedback)
        args = list(network)
        for key, option in (("TOLERANCE", "--snap-tolerance"), ("MAX_SNAP", "--max-snap"),
                            ("KEEP_CLEAR", "--keep-clear")):  # fmt: skip
            if key == "TOLERANCE" and not self._is_set(parameters, "INPUT"):
                continue  # it joins line ends; oopgis refuses it for a raster
            value = metres(key)
            if value is not None:
                args.append(f"{option}={value!r}")
        args += [
            f"--{flag}={self._point_arg(parameters, name, context)}"
            for name, flag in (("START_POINT", "from"), ("END_POINT", "to"))
            if self._is_set(parameters, name)
        ]
        if self._is_set(parameters, "WINDOW"):
            path, _, _, _ = layers.write_source(
                self, parameters, "WINDOW", context, feedback, tmp, "window"
            )
            args.append(f"--window-file={path}")
        if self.parameterAsBoolean(parameters, "ON_NETWORK", context):
            args.append("--on-network")
        return args, metres

    def _network_args(self, parameters, context, feedback, tmp):
        """Return ``(--lines ... or --raster ..., the network's CRS or None)``.

        With a cache folder the lines are kept under ``CACHE/inputs/<digest of the written
        features>/``: the same lines and fields give the very same file, whose built network
        ``oopgis --cache`` then reads back instead of noding the lines again.
        """
        cache = self.parameterAsString(parameters, "CACHE", context).strip()
        if not self._is_set(parameters, "INPUT"):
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
        if self._is_set(parameters, "COST_FIELD"):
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
        if not self._is_set(parameters, "OBSTACLES"):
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
