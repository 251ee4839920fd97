"""Obstacle fields: disk centres, radii, truth, sensor marks and costs; compositions and sensors.

:mod:`.field` holds :class:`ObstacleField`, :mod:`.marks` the sensor and radius models,
:mod:`.composition` the compositions and :func:`sample_field`, :mod:`.build` the compositions
built from named parameters (the CLI's and the designs').
"""

from __future__ import annotations

from .build import Counts, build_composition, composition_from_mapping
from .composition import Composition, field_from_draws, sample_field
from .field import MAX_OBSTACLES, ObstacleField, sampled_arrays
from .marks import MARKS, RadiusSet, SensorModel, mean_marks

__all__ = [
    "MARKS",
    "MAX_OBSTACLES",
    "Composition",
    "Counts",
    "ObstacleField",
    "RadiusSet",
    "SensorModel",
    "build_composition",
    "composition_from_mapping",
    "field_from_draws",
    "mean_marks",
    "sample_field",
    "sampled_arrays",
]
