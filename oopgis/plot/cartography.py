"""Map furniture: scale bar, north arrow, CRS name, data credit and kilometre ticks."""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from .._optional import require
from ..errors import InputFileError
from ..network import OSM_ATTRIBUTION, Network
from ..obstacles import ObstacleField
from ..policies.base import Traversal
from ..window import Window

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["GIDS"]


#: ``gid`` of the map furniture on real-network maps, to find it in a figure's artists.
GIDS = {
    "scalebar": "oopgis-scalebar",
    "north_arrow": "oopgis-north-arrow",
    "crs": "oopgis-crs",
    "credit": "oopgis-credit",
}


def _credit(network: Network, credit: str | None) -> str:
    """Return the data credit: ``credit``, the network's attribution, or its sample's licence."""
    if credit is not None:
        return credit
    if network.attribution:
        return network.attribution
    from .. import datasets

    for name, description in datasets.samples().items():
        try:
            path = datasets.sample(name)
        except InputFileError:  # a sample missing from the installed data
            continue
        if path.name == network.name:  # e.g. a line layer read from a shipped extract
            return OSM_ATTRIBUTION if "OpenStreetMap" in description else f"Data: {description}"
    return ""


def _decorate_map(
    ax: Axes,
    crs: Any,
    extent: tuple[float, float, float, float],
    *,
    credit: str = "",
    north: bool = True,
    notes: bool = True,
    avoid: Any = None,
) -> None:
    """Add the scale bar, the north arrow, the CRS name and credit, and km axis ticks.

    The scale bar goes to the lower corner (right, else left) where it covers nothing of
    ``avoid`` (a shapely geometry of the data: routes, disks, window outline); when both
    would, the map's extent needs the strip of :func:`_scalebar_room` below the data.
    """
    where = _scalebar_place(extent, avoid, left_free=not notes)
    bar = _scalebar_class()(1.0, "m", location=where, length_fraction=0.25, box_alpha=0.85,
                   font_properties={"size": 8}, border_pad=0.6)  # fmt: skip
    bar.set_gid(GIDS["scalebar"])
    ax.add_artist(bar)
    if north:
        _north_arrow(ax, crs, extent)
    if notes:
        _map_notes(ax, crs, credit)
    _km_ticks(ax)


#: Share of a map's width and height the scale bar's box takes in a lower corner.
_SCALEBAR_BOX = (0.34, 0.13)


def _scalebar_corners(
    extent: tuple[float, float, float, float], *, left_free: bool
) -> list[tuple[str, Any]]:
    """Return the lower corners the scale bar may take, with the box it covers there."""
    x0, x1, y0, y1 = extent
    w, h = (x1 - x0) * _SCALEBAR_BOX[0], (y1 - y0) * _SCALEBAR_BOX[1]
    corners = [("lower right", shapely.box(x1 - w, y0, x1, y0 + h))]
    if left_free:  # the lower left holds the CRS name and the credit on a route map
        corners.append(("lower left", shapely.box(x0, y0, x0 + w, y0 + h)))
    return corners


def _scalebar_place(
    extent: tuple[float, float, float, float], avoid: Any, *, left_free: bool
) -> str:
    """Return the lower corner (matplotlib-scalebar's ``location``) clear of ``avoid``."""
    if avoid is None or shapely.is_empty(avoid):
        return "lower right"
    for where, box in _scalebar_corners(extent, left_free=left_free):
        if not shapely.intersects(box, avoid):
            return where
    return "lower right"


def _scalebar_room(
    extent: tuple[float, float, float, float], avoid: Any, *, left_free: bool
) -> tuple[float, float, float, float]:
    """Return ``extent``, grown downwards by a strip for the scale bar when no corner is clear.

    The strip holds the bar below the data (the context still drawn there), so it never
    sits on a route, a disk or the window outline.
    """
    if avoid is None or shapely.is_empty(avoid):
        return extent
    corners = _scalebar_corners(extent, left_free=left_free)
    if any(not shapely.intersects(box, avoid) for _, box in corners):
        return extent
    x0, x1, y0, y1 = extent
    grow = 1.1 * _SCALEBAR_BOX[1] / (1.0 - _SCALEBAR_BOX[1])
    return (x0, x1, y0 - grow * (y1 - y0), y1)


def _panel_data(
    network: Network, field: ObstacleField, traversal: Traversal, window: Window | None
) -> Any:
    """Return the data of one map panel as one geometry: the route, the disks, the window."""
    parts = [
        shapely.linestrings(network.walk_coordinates(traversal.walk))
        if len(traversal.walk) > 1
        else shapely.points(network.xy[int(traversal.source)])
    ]
    if len(field):
        parts.extend(shapely.buffer(shapely.points(field.centers), field.radius))
    if window is not None:
        parts.append(window.geometry.boundary)
    return shapely.union_all(parts)


def _north_arrow(ax: Axes, crs: Any, extent: tuple[float, float, float, float]) -> None:
    """Draw a north arrow (one artist: an "N" and its arrow) pointing to true north."""
    dx, dy = _north_direction(crs, (extent[0] + extent[1]) / 2, (extent[2] + extent[3]) / 2)
    length = 30.0  # points
    arrow = ax.annotate(
        "N",
        xy=(0.955, 0.93),
        xycoords="axes fraction",
        xytext=(-dx * length, -dy * length),
        textcoords="offset points",
        ha="center",
        va="top",
        fontsize=10,
        fontweight="bold",
        arrowprops=dict(
            arrowstyle="-|>,head_length=0.8,head_width=0.4",
            color="black",
            lw=1.6,
            shrinkA=1,
            shrinkB=0,
        ),  # fmt: skip
        zorder=9,
    )
    arrow.set_gid(GIDS["north_arrow"])


def _scalebar_class() -> type:
    """Return matplotlib-scalebar's ScaleBar, drawn inside a group carrying its gid (SVG id)."""
    # checked at every map, not cached: a package removed since the first map is still said
    scalebar = require(
        "matplotlib_scalebar.scalebar", extra="plot", feature="the scale bar of a map (--png)"
    )
    return _gid_scalebar(scalebar.ScaleBar)


@functools.cache
def _gid_scalebar(base: type) -> type:
    """Return the ScaleBar subclass (made once, so every map draws the same class)."""

    class _ScaleBar(base):
        """A ScaleBar whose gid reaches vector files (the SVG group's id)."""

        def draw(self, renderer: Any, *args: Any, **kwargs: Any) -> None:
            renderer.open_group("scalebar", gid=self.get_gid())
            super().draw(renderer, *args, **kwargs)
            renderer.close_group("scalebar")

    return _ScaleBar


def _north_direction(crs: Any, x: float, y: float) -> tuple[float, float]:
    """Return the unit vector of true north at ``(x, y)`` in ``crs`` (grid north if unknown)."""
    import pyproj

    try:
        if crs.is_geographic:
            return (0.0, 1.0)
        to_geo = pyproj.Transformer.from_crs(crs, crs.geodetic_crs, always_xy=True)
        from_geo = pyproj.Transformer.from_crs(crs.geodetic_crs, crs, always_xy=True)
        lon, lat = to_geo.transform(x, y)
        nx, ny = from_geo.transform(lon, min(lat + 0.01, 89.99))
    except (pyproj.exceptions.ProjError, AttributeError):  # pragma: no cover
        return (0.0, 1.0)
    v = np.array([nx - x, ny - y], dtype=np.float64)
    norm = float(np.hypot(*v))
    if not np.isfinite(norm) or norm == 0:  # pragma: no cover
        return (0.0, 1.0)
    return (float(v[0] / norm), float(v[1] / norm))


def _map_notes(ax: Axes, crs: Any, credit: str) -> None:
    """Write the CRS name and the data credit in the lower left corner of the map."""
    import textwrap

    box = dict(boxstyle="round,pad=0.25", facecolor="white", edgecolor="none", alpha=0.85)
    name = crs.name if crs is not None else "local frame"
    anchor: Any = ax.transAxes
    where = (0.012, 0.015)
    if credit:
        text = ax.text(*where, textwrap.fill(credit, 48), transform=ax.transAxes, fontsize=7,
                       ha="left", va="bottom", bbox=box, zorder=9)  # fmt: skip
        text.set_gid(GIDS["credit"])
        anchor, where = text, (0.0, 1.0)
    crs_text = ax.annotate(f"CRS: {name}", xy=where, xycoords=anchor, xytext=(0, 4),
                           textcoords="offset points", fontsize=7, ha="left", va="bottom",
                           bbox=box, zorder=9)  # fmt: skip
    crs_text.set_gid(GIDS["crs"])


@functools.cache
def _km_formatter_class() -> type:
    """Return a tick formatter writing metres as km, with as many decimals as the step needs."""
    from matplotlib.ticker import Formatter

    class _KmFormatter(Formatter):
        """Metres as kilometres: ``781500`` → ``781.5``; no offset, no scientific notation."""

        ticks: np.ndarray = np.zeros(0)

        def set_locs(self, locs: Any) -> None:
            self.ticks = np.sort(np.asarray(locs, dtype=np.float64))

        def __call__(self, x: float, pos: int | None = None) -> str:
            steps = np.diff(self.ticks)
            step = float(steps.min()) / 1000.0 if len(steps) and steps.min() > 0 else 1.0
            decimals = next(
                (d for d in range(7) if abs(step * 10**d - round(step * 10**d)) < 1e-6), 6
            )
            return f"{x / 1000.0:.{decimals}f}"

    return _KmFormatter


def _crs_name(network: Network) -> str:
    """Return the network CRS's name (``local frame`` without one)."""
    return network.crs.name if network.crs is not None else "local frame"


def _km_ticks(ax: Axes) -> None:
    """Label the axes in kilometres of easting and northing (the data stay in metres)."""
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
        axis.set_major_formatter(_km_formatter_class()())
    ax.set_xlabel("easting (km)", fontsize=9)
    ax.set_ylabel("northing (km)", fontsize=9)
    ax.tick_params(labelsize=8)
