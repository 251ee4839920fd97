"""The context layers of an HTML map: a raster's land and water, the network, the window."""

from __future__ import annotations

import html
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._optional import require
from ..errors import InvalidParameterError
from ..network import LOCAL_UNIT, Network
from ..window import Window
from .page import _RASTER, _STREET, _WEB, _WINDOW, _geojson

if TYPE_CHECKING:
    import folium
    import geopandas as gpd
    import pyproj

__all__ = ["MAX_EDGES", "LandWater", "land_water"]

#: Networks with up to this many edges are drawn edge by edge; larger ones are drawn
#: simplified (edges merged into a few long lines), and the map says so.
MAX_EDGES = 20_000
#: Beyond this many vertices (about 40 bytes each in the page) the simplified network is drawn
#: as an image instead (street networks merge little: Aguascalientes' 1,375 edges give 2,101).
MAX_VERTICES = 150_000

#: Largest side (pixels) of the land/water and network images.
MAX_IMAGE_SIDE = 2048

#: Land and water of a raster network's background image, and its opacity.
_LAND, _WATER, _LAND_WATER_OPACITY = "#cdbb8e", "#8fc1e3", 0.55


@dataclass(frozen=True, eq=False)
class LandWater:
    """A raster's cells classified as land or water, the background of a raster network's map.

    Build it with :func:`.land_water`.

    Attributes
    ----------
    classes : numpy.ndarray
        ``(rows, cols)`` uint8: 0 no data, 1 land (not passable), 2 water (passable).
    transform : affine.Affine
        The raster's affine transform (cell → CRS coordinates).
    crs : pyproj.CRS
        The raster's CRS.
    name : str
        The raster's file name (in the map's note).
    """

    classes: np.ndarray
    transform: Any
    crs: pyproj.CRS
    name: str


def land_water(
    path: str | os.PathLike,
    *,
    band: int = 1,
    passable: Iterable[float] | float | None = None,
    below: float | None = None,
    above: float | None = None,
    crs: Any = None,
) -> LandWater:
    """Read a raster's land and water, by the passability rule its network was built with.

    Water is what :func:`oopgis.sources.raster.network_from_raster` makes passable with the
    same rule (every component, not only the largest), land the other valid cells; nodata
    and NaN cells are neither and stay transparent on the map.

    Parameters
    ----------
    path : str or os.PathLike
        The raster (any file GDAL reads, not a virtual source).
    band : int
        1-based band index.
    passable, below, above
        The passability rule, as :func:`~oopgis.sources.raster.network_from_raster`'s (a
        cost surface has no land and water).
    crs : pyproj.CRS-like, optional
        The raster's CRS when the file declares none.

    Returns
    -------
    LandWater
        For ``land=`` of :func:`.route_map` and :func:`.compare_map`.

    Raises
    ------
    oopgis.errors.InputFileError
        Missing or unreadable file, bad band.
    oopgis.errors.InvalidParameterError
        No passability rule.
    oopgis.errors.CRSError
        A raster without CRS and no ``crs``.
    """
    # the network's own reader and rule, so the map's water is the network's passable cells
    from ..sources.raster import raster_classes

    path = Path(path)
    classes, transform, src_crs = raster_classes(path, band=band, passable=passable, below=below,
                                                 above=above, crs=crs)  # fmt: skip
    return LandWater(classes=classes, transform=transform, crs=src_crs, name=path.name)


def _recorded_land(network: Network) -> tuple[LandWater | None, str]:
    """Return the land and water of the raster ``network`` records, or say why there is none."""
    src = network.provenance or {}
    if src.get("kind") != "raster" or src.get("cost") or network.crs is None:
        return None, ""
    path = Path(str(src.get("path", "")))
    if not path.is_file():
        return None, f"land and water not drawn: the raster {html.escape(path.name)} is gone"
    land = land_water(path, band=int(src.get("band", 1)), passable=src.get("passable"),
                      below=src.get("below"), above=src.get("above"),
                      crs=src.get("crs"))  # fmt: skip
    return land, ""


@dataclass(frozen=True)
class _Context:
    """What the context layers drew: legend items ``(symbol, text)`` and notes for the box."""

    legend: list[tuple[str, str]]
    notes: list[str]


def _add_context(
    m: folium.Map,
    network: Network,
    window: Window | None,
    max_edges: int,
    land: LandWater | bool | None,
) -> _Context:
    """Add the land and water (when given), the network and the window; say what was drawn."""
    require("folium", **_WEB)
    import folium
    import geopandas as gpd

    legend: list[tuple[str, str]] = []
    notes: list[str] = []
    if land is None or land is True:
        land, missing = _recorded_land(network)
        notes += [missing] if missing else []
    elif land is False:
        land = None
    if land is not None:
        if network.crs is None:
            msg = "land and water need a network with a CRS; this one is in a local frame"
            raise InvalidParameterError(msg)
        # a pane under the vectors' (400): an image in theirs would cover them once toggled
        folium.map.CustomPane("land_water", z_index=350).add_to(m)
        _land_water_overlay(land).add_to(m)
        for colour, text in ((_LAND, "land"), (_WATER, "water (passable)")):
            swatch = f'<span style="color:{colour};opacity:{_LAND_WATER_OPACITY}">&#9632;</span>'
            legend.append((swatch, text))
        notes.append(f"land and water: {html.escape(land.name)}")
    if network.n_edges:
        note = _add_network(m, network, max_edges)
        notes += [note] if note else []
        legend.append((f'<span style="color:{_STREET}">&#9473;</span>', "network"))
    if window is not None:
        win = gpd.GeoDataFrame({"area_m2": [window.area]}, geometry=[window.geometry],
                               crs=network.crs)  # fmt: skip
        win_style = {"color": _WINDOW, "weight": 2, "fillColor": _WINDOW, "fillOpacity": 0.04,
                     "dashArray": "6 4"}  # fmt: skip
        _geojson(
            win,
            name="window",
            style_function=lambda _: win_style,
            tooltip=folium.GeoJsonTooltip(["area_m2"], aliases=["window area"]),
        ).add_to(m)
    return _Context(legend=legend, notes=notes)


def _add_network(m: folium.Map, network: Network, max_edges: int) -> str | None:
    """Add the network: edge by edge, else simplified, else as an image; return the note."""
    require("folium", **_WEB)
    import folium
    import geopandas as gpd
    import shapely

    note = None
    if network.n_edges <= max_edges:
        edges = gpd.GeoDataFrame({"edge": np.arange(network.n_edges)},
                                 geometry=network.edge_geometries(), crs=network.crs)  # fmt: skip
    else:
        edges, tolerance = _simplified_edges(network)
        vertices = int(shapely.get_num_coordinates(edges.geometry.values).sum())
        if vertices > MAX_VERTICES:
            image, (h, w) = _network_image(network)
            folium.map.CustomPane("network_image", z_index=360).add_to(m)  # under the vectors
            image.add_to(m)
            return f"network drawn as an image: {network.n_edges:,} edges, {w:,} × {h:,} pixels"
        unit = "m" if network.crs is not None else LOCAL_UNIT
        note = (f"network simplified for display: {network.n_edges:,} edges drawn as "
                f"{int(edges['lines'].sum()):,} lines of {vertices:,} vertices "
                f"(within {tolerance:.2g} {unit})")  # fmt: skip
    layer = folium.FeatureGroup(name="network", show=True)
    style = {"color": _STREET, "weight": 1.2 if note is None else 1.0, "opacity": 0.8}
    _geojson(edges, style_function=lambda _: style).add_to(layer)
    layer.add_to(m)
    return note


#: Direction classes of the simplified network (edges of one class are merged into lines).
_DIRECTIONS = 8


def _simplified_edges(network: Network) -> tuple[gpd.GeoDataFrame, float]:
    """Return the edges merged into a few long lines (one feature per direction), and the tolerance.

    Edges are grouped by the direction of their chord (eight classes of 22.5°), so a grid's
    rows, columns and diagonals each become one straight line; within a class, edges that
    continue each other are merged (``line_merge``) and then simplified within 2 % of the
    median edge length, which removes the collinear vertices. Every edge stays within that
    tolerance of the lines drawn: the network is shown whole, in far fewer vertices.
    """
    import geopandas as gpd
    import shapely

    geoms = network.edge_geometries()
    ends = shapely.get_coordinates(shapely.get_point(geoms, -1))
    chord = ends - shapely.get_coordinates(shapely.get_point(geoms, 0))
    angle = np.mod(np.arctan2(chord[:, 1], chord[:, 0]), np.pi)
    group = np.rint(angle / (np.pi / _DIRECTIONS)).astype(np.int64) % _DIRECTIONS
    tolerance = 0.02 * float(np.median(shapely.length(geoms)))
    lines = []
    for k in np.unique(group):
        merged = shapely.line_merge(shapely.multilinestrings(geoms[group == k]))
        lines.append(shapely.simplify(merged, tolerance, preserve_topology=False))
    frame = gpd.GeoDataFrame({"lines": shapely.get_num_geometries(lines)}, geometry=lines,
                             crs=network.crs)  # fmt: skip
    return frame, tolerance


def _network_image(network: Network) -> tuple[folium.raster_layers.ImageOverlay, tuple]:
    """Return the edges burnt into an image (Web Mercator; the frame itself without CRS), its shape.

    For networks whose simplified lines would still weigh megabytes: the image's size is
    bounded (:data:`MAX_IMAGE_SIDE`), every edge touches at least one pixel of it.
    """
    require("folium", **_WEB)
    import folium
    import geopandas as gpd
    import pyproj

    require("rasterio", **_RASTER)
    from rasterio.features import rasterize

    edges = gpd.GeoSeries(network.edge_geometries(), crs=network.crs)
    if network.crs is not None:
        edges = edges.to_crs(3857)  # Leaflet stretches the image linearly in Web Mercator
    x0, y0, x1, y1 = edges.total_bounds
    # half a pixel of margin, so that the lines on the extent's border stay inside
    pad = 0.5 * max(x1 - x0, y1 - y0, 1e-9) / MAX_IMAGE_SIDE
    x0, y0, x1, y1 = x0 - pad, y0 - pad, x1 + pad, y1 + pad
    w, h, transform = _mercator_grid(x0, y0, x1, y1, MAX_IMAGE_SIDE)
    burnt = rasterize(((g, 1) for g in edges.values), out_shape=(h, w), all_touched=True,
                      transform=transform, dtype="uint8")  # fmt: skip
    palette = np.array([[0, 0, 0, 0], [*_rgb(_STREET), 255]], np.uint8)
    if network.crs is not None:
        to_ll = pyproj.Transformer.from_crs(3857, 4326, always_xy=True)
        (x0, x1), (y0, y1) = to_ll.transform([x0, x1], [y0, y1])
    image = folium.raster_layers.ImageOverlay(palette[burnt], bounds=[[y0, x0], [y1, x1]],
                                              opacity=0.8, name="network", interactive=False,
                                              pane="network_image", pixelated=False)  # fmt: skip
    return image, (h, w)


def _land_water_overlay(land: LandWater) -> folium.raster_layers.ImageOverlay:
    """Return the land and water as an image in Web Mercator, below the vectors.

    Leaflet stretches an image overlay linearly between its corners in Web Mercator, so the
    raster is warped (nearest cell) onto an EPSG:3857 grid, up to 4 pixels a cell and
    :data:`MAX_IMAGE_SIDE` pixels a side, and placed at that grid's corners in lat/lon.
    """
    require("folium", **_WEB)
    import folium
    import pyproj

    require("rasterio", **_RASTER)
    from rasterio.crs import CRS
    from rasterio.transform import array_bounds
    from rasterio.warp import Resampling, reproject, transform_bounds

    height, width = land.classes.shape
    src_crs = CRS.from_wkt(land.crs.to_wkt())
    x0, y0, x1, y1 = transform_bounds(src_crs, "EPSG:3857",
                                      *array_bounds(height, width, land.transform))  # fmt: skip
    out_w, out_h, dst = _mercator_grid(x0, y0, x1, y1, min(4 * max(width, height), MAX_IMAGE_SIDE))
    classes = np.zeros((out_h, out_w), dtype=np.uint8)
    reproject(land.classes, classes, src_transform=land.transform, src_crs=src_crs,
              dst_transform=dst, dst_crs="EPSG:3857", resampling=Resampling.nearest,
              src_nodata=0, dst_nodata=0)  # fmt: skip
    palette = np.array([[0, 0, 0, 0], [*_rgb(_LAND), 255], [*_rgb(_WATER), 255]], np.uint8)
    to_ll = pyproj.Transformer.from_crs(3857, 4326, always_xy=True)
    (west, east), (south, north) = to_ll.transform([x0, x1], [y0, y1])
    return folium.raster_layers.ImageOverlay(
        palette[classes],
        bounds=[[south, west], [north, east]],
        opacity=_LAND_WATER_OPACITY,
        name="land and water",
        interactive=False,
        pane="land_water",
        pixelated=True,
    )


def _mercator_grid(x0: float, y0: float, x1: float, y1: float, side: int) -> tuple[int, int, Any]:
    """Return ``(width, height, transform)`` of a north-up grid over a box, ``side`` pixels long."""
    from affine import Affine

    span = max(x1 - x0, y1 - y0, 1e-9)
    w, h = max(1, round(side * (x1 - x0) / span)), max(1, round(side * (y1 - y0) / span))
    # built directly: affine's products warn (rasterio's from_bounds uses them)
    return w, h, Affine((x1 - x0) / w, 0.0, x0, 0.0, -(y1 - y0) / h, y1)


def _rgb(colour: str) -> tuple[int, int, int]:
    """Return a ``#rrggbb`` colour's components."""
    return int(colour[1:3], 16), int(colour[3:5], 16), int(colour[5:7], 16)
