"""osmnx's settings and way filters as the array reader applies them; its two signals."""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass

# osmnx 2.1's defaults (osmnx.settings), used when osmnx is not imported; when it is, its
# current settings are read instead, so both engines follow the same ones
_USEFUL_TAGS_WAY = (
    "access", "area", "bridge", "est_width", "highway", "junction", "landuse", "lanes",
    "maxspeed", "name", "oneway", "ref", "service", "tunnel", "width",
)  # fmt: skip
_DEFAULT_ACCESS = '["access"!~"private"]'
_BIDIRECTIONAL = ("walk",)
_DEFAULT_CRS = "epsg:4326"
# osmnx graph._add_paths
_ONEWAY_VALUES = frozenset({"yes", "true", "1", "-1", "reverse", "T", "F"})
_REVERSED_VALUES = frozenset({"-1", "reverse", "T"})
# coordinates with more than 7 decimals: libosmium rounds them, osmnx's XML reader does not
_FINE_COORDINATE = re.compile(rb"""\b(?:lat|lon)\s*=\s*["'][-+]?\d*\.\d{8}""")
_FILTER = re.compile(r'\["([^"]+)"(?:(!?~)"([^"]*)")?\]')


class Unsupported(Exception):  # noqa: N818 - a signal to fall back, not an error shown as such
    """The input holds a pattern this reader does not reproduce; use osmnx."""


class Unreadable(Exception):  # noqa: N818 - turned into an InputFileError by the caller
    """libosmium (or bz2) cannot read the file, or it holds no OSM data."""


@dataclass(frozen=True)
class _Settings:
    tags: tuple[str, ...]  # way tags kept as attributes, in order
    all_oneway: bool
    bidirectional: tuple[str, ...]
    default_access: str
    crs: str
    filter: str | None


def network_filter(network_type: str, access: str) -> str:
    """Return osmnx 2's Overpass way filter of a network type, oopgis's own copy of its table.

    osmnx builds it in a private function (``osmnx._overpass._get_network_filter``), which
    oopgis does not call; ``tests/test_osm_fast.py`` checks the copy against it.

    Parameters
    ----------
    network_type : str
        One of ``oopgis.sources.osm.NETWORK_TYPES``.
    access : str
        The access clause osmnx puts in every filter but ``all``
        (``osmnx.settings.default_access``).

    Returns
    -------
    str
        The filter, e.g. ``'["highway"]["area"!~"yes"]["access"!~"private"]...'``.
    """
    hwy = (
        "abandoned|bridleway|bus_guideway|construction|corridor|cycleway|elevator|escalator|"
        "footway|no|path|pedestrian|planned|platform|proposed|raceway|razed|rest_area|"
    )
    filters = {
        "drive": f'["highway"]["area"!~"yes"]{access}["highway"!~"{hwy}service|services|steps|'
        'track"]["motor_vehicle"!~"no"]["motorcar"!~"no"]'
        '["service"!~"alley|driveway|emergency_access|parking|parking_aisle|private"]',
        "drive_service": f'["highway"]["area"!~"yes"]{access}["highway"!~"{hwy}services|steps|'
        'track"]["motor_vehicle"!~"no"]["motorcar"!~"no"]'
        '["service"!~"emergency_access|parking|parking_aisle|private"]',
        "walk": f'["highway"]["area"!~"yes"]{access}["highway"!~"abandoned|bus_guideway|'
        "construction|cycleway|motor|no|planned|platform|proposed|raceway|razed|rest_area|"
        'services"]["foot"!~"no"]["service"!~"private"]["sidewalk"!~"separate"]'
        '["sidewalk:both"!~"separate"]["sidewalk:left"!~"separate"]'
        '["sidewalk:right"!~"separate"]',
        "bike": f'["highway"]["area"!~"yes"]{access}["highway"!~"abandoned|bus_guideway|'
        "construction|corridor|elevator|escalator|footway|motor|no|planned|platform|proposed|"
        'raceway|razed|rest_area|services|steps"]["bicycle"!~"no"]["service"!~"private"]',
        "all_public": f'["highway"]["area"!~"yes"]{access}["highway"!~"abandoned|construction|'
        'no|planned|platform|proposed|raceway|razed|rest_area|services"]["service"!~"private"]',
        "all": '["highway"]["area"!~"yes"]["highway"!~"abandoned|construction|no|planned|'
        'platform|proposed|raceway|razed|rest_area|services"]',
    }
    return filters[network_type]


def _settings(network_type: str | None) -> _Settings:
    """Return osmnx's settings: its live ones when it is imported, else its defaults."""
    ox = sys.modules.get("osmnx")
    if ox is not None and hasattr(ox, "settings"):
        s = ox.settings
        tags = tuple(s.useful_tags_way)
        flt = None if network_type is None else network_filter(network_type, s.default_access)
        setting = _Settings(tags, bool(s.all_oneway), tuple(s.bidirectional_network_types),
                            s.default_access, s.default_crs, flt)  # fmt: skip
    else:
        flt = None if network_type is None else network_filter(network_type, _DEFAULT_ACCESS)
        setting = _Settings(_USEFUL_TAGS_WAY, False, _BIDIRECTIONAL, _DEFAULT_ACCESS,
                            _DEFAULT_CRS, flt)  # fmt: skip
    if flt is not None:
        # oopgis.sources.osm keeps the filter's keys too, sorted with osmnx's own
        keys = {k for k, _, _ in _parse_filter(flt)}
        setting = _Settings(
            tuple(sorted(keys | set(setting.tags))), *list(vars(setting).values())[1:]
        )
    return setting


def _parse_filter(text: str) -> list[tuple[str, str | None, re.Pattern | None]]:
    return [(k, op or None, re.compile(rx) if op else None) for k, op, rx in _FILTER.findall(text)]


def _keep(tags: dict, flt: list) -> bool:
    """Overpass semantics of ``oopgis.sources.osm._keep`` on a way's (string) tags."""
    for key, op, rx in flt:
        value = tags.get(key)
        if op is None:
            if value is None:
                return False
        elif op == "!~":
            if value is not None and rx.search(value):
                return False
        elif value is None or not rx.search(value):
            return False
    return True
