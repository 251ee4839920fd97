"""Interactive maps: a self-contained Leaflet page (folium) of routes, legs, obstacles and window.

The page embeds everything it needs: the vector layers as GeoJSON in WGS 84 (or, for a network
without CRS such as the paper's lattice, in its own coordinates on Leaflet's ``CRS.Simple``),
and Leaflet's JavaScript and CSS, vendored in ``oopgis/_vendor/leaflet`` (BSD-2-Clause, see its
``LICENSE``) and inlined, so it opens from disk with no network. folium's default CDN links
(Leaflet, jQuery, Bootstrap, Font Awesome) are not written. Background tiles are off by
default; ``tiles=`` adds a tile layer under the vectors, which needs the network to show and
leaves the vectors visible without it. A raster network's land and water (:func:`land_water`)
are drawn under the vectors as an image embedded in the page (a PNG data URI).
"""

from __future__ import annotations

import html
import math
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._files import atomic_path, check_writable
from ._optional import require
from ._styles import LEG_COLORS
from .errors import InvalidParameterError, OutputError
from .network import LOCAL_UNIT, Network
from .obstacles import ObstacleField
from .policies.base import Traversal
from .window import Window

if TYPE_CHECKING:
    import folium
    import geopandas as gpd
    import pyproj

__all__ = ["MAX_EDGES", "LandWater", "compare_map", "land_water", "route_map", "save_html"]

#: folium and rasterio are the extras "web" and "raster" (oopgis._optional.require's arguments)
_WEB = {"extra": "web", "feature": "an HTML map (--html)"}
_RASTER = {"extra": "raster", "feature": "the image of a large network or raster in an HTML map"}

#: Networks with up to this many edges are drawn edge by edge; larger ones are drawn
#: simplified (edges merged into a few long lines), and the map says so.
MAX_EDGES = 20_000
#: Beyond this many vertices (about 40 bytes each in the page) the simplified network is drawn
#: as an image instead (street networks merge little: Aguascalientes' 1,375 edges give 2,101).
MAX_VERTICES = 150_000
#: Pixels kept free at the bottom of the view for the info box (about its height).
_BOX_CLEARANCE = 150

#: Largest side (pixels) of the land/water and network images.
MAX_IMAGE_SIDE = 2048

#: Colours: route, true and false obstacles, window, start and end, streets.
_ROUTE, _TRUE, _FALSE = "#1f4fd1", "#d62728", "#7f7f7f"
_WINDOW, _START, _END, _STREET = "#1b7837", "#2ca02c", "#6a3d9a", "#b0b0b0"
#: Popup labels of the obstacle fields (id, truth, p, cost, radius, disambiguated, order, outcome).
_OBSTACLE_ALIASES = ["obstacle", "truth", "mark p", "cost", "radius", "disambiguated", "order",
                     "outcome"]  # fmt: skip
#: Land and water of a raster network's background image, and its opacity.
_LAND, _WATER, _LAND_WATER_OPACITY = "#cdbb8e", "#8fc1e3", 0.55
#: Route colours of the placements of a compare map, in order (none of the obstacles' colours).
_PLACEMENT_COLOURS = ("#1f4fd1", "#c51b7d", "#01857f", "#8c510a", "#6a6a00", "#000000")


# -- public API ------------------------------------------------------------------------------------


def route_map(
    network: Network,
    field: ObstacleField,
    traversal: Traversal,
    *,
    window: Window | None = None,
    title: str | None = None,
    tiles: str | None = None,
    max_edges: int = MAX_EDGES,
    land: LandWater | bool | None = None,
) -> folium.Map:
    """Build the interactive map of one traversal.

    Layers (each can be switched off in the layer control): a raster's land and water
    (``land``), the network's edges as quiet context (edge by edge up to ``max_edges``,
    beyond that merged into a few long lines, which the map's note says), the window, the
    obstacles (circles of their radius; true filled red, false dashed grey; popup: id,
    truth, mark p, cost, radius, disambiguated, order, outcome), the route (popup: status,
    cost, length, disambiguation cost, N_dis, replans), its legs (popup: leg, length), the
    disambiguation events and the endpoints. A box in the corner holds the title, the
    costs, the legend, the CRS, what was simplified and the data attribution.

    Parameters
    ----------
    network : Network
        The network walked.
    field : ObstacleField
        The obstacles (the network's CRS).
    traversal : Traversal
        The traversal of ``network`` among ``field``.
    window : Window, optional
        The insertion window.
    title : str, optional
        Title of the info box (default: the network's name).
    tiles : str, optional
        A folium tile layer name or URL template drawn under the vectors (default: none; tiles
        need the network, the vectors do not). Refused for a network without CRS.
    max_edges : int
        Draw the network edge by edge up to this many edges, simplified beyond.
    land : LandWater or bool, optional
        The land and water of the raster the network was built from (:func:`land_water`),
        drawn under everything else. Default: read from the raster the network records
        (:attr:`Network.provenance <oopgis.network.Network.provenance>`), when it has one
        with a passability rule; ``False``: none.

    Returns
    -------
    folium.Map
        Write it with :func:`save_html`.

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Tiles or ``land`` on a network without CRS, or a traversal that does not fit the
        network/field.
    """
    m = _base_map(network, tiles)
    context = _add_context(m, network, window, max_edges, land)
    _add_run(m, network, field, traversal, name="", colour=_ROUTE, show=True, detail=True)
    _add_endpoints(m, network, traversal)
    bounds = _bounds(network, [(field, traversal)], window)
    lines = [_summary_line(traversal, network.unit),
             _legend([(field, traversal)], window, context=context.legend)]  # fmt: skip
    _finish(m, network, bounds, title or network.name or "oopgis route", lines, context.notes)
    return m


def compare_map(
    network: Network,
    runs: Mapping[str, tuple[ObstacleField, Traversal]],
    *,
    window: Window | None = None,
    title: str | None = None,
    tiles: str | None = None,
    max_edges: int = MAX_EDGES,
    land: LandWater | bool | None = None,
) -> folium.Map:
    """Build the interactive map of several placements on one network (one layer group each).

    Every placement gets its obstacles, route, legs and events as layers named after its
    label. Every route is shown, each in its placement's colour (earlier ones wider, so
    routes that coincide stay visible); the obstacles and events of the first placement
    with obstacles are shown, the others' are listed in the layer control, switched off.
    Otherwise as :func:`route_map`.

    Parameters
    ----------
    network : Network
        The network every placement was routed on.
    runs : mapping of str to (ObstacleField, Traversal)
        Placement label → its field and traversal, in order.
    window : Window, optional
        The insertion window.
    title : str, optional
        Title of the info box.
    tiles : str, optional
        As :func:`route_map`.
    max_edges, land
        As :func:`route_map`.

    Returns
    -------
    folium.Map

    Raises
    ------
    oopgis.errors.InvalidParameterError
        No placement, or as :func:`route_map`.
    """
    if not runs:
        msg = "compare_map needs at least one placement"
        raise InvalidParameterError(msg)
    m = _base_map(network, tiles)
    context = _add_context(m, network, window, max_edges, land)
    lines = []
    shown = next((lab for lab, (fld, _) in runs.items() if len(fld)), None)
    for i, (label, (fld, trav)) in enumerate(runs.items()):
        colour = _PLACEMENT_COLOURS[i % len(_PLACEMENT_COLOURS)]
        weight = max(8.0 - 2.0 * i, 2.5)  # earlier routes wider, so overlaps stay visible
        _add_run(m, network, fld, trav, name=f"{label}: ", colour=colour, show=True,
                 detail=label == shown, weight=weight, legs=False)  # fmt: skip
        swatch = f'<span style="color:{colour}">&#9632;</span>'
        lines.append(f"{swatch} <b>{html.escape(label)}</b>: {_summary_line(trav, network.unit)}")
    _add_endpoints(m, network, next(iter(runs.values()))[1])
    lines.append(_legend([runs[shown]] if shown else [], window, route=False, legs=False,
                         context=context.legend))  # fmt: skip
    bounds = _bounds(network, list(runs.values()), window)
    _finish(m, network, bounds, title or "oopgis compare", lines, context.notes)
    return m


def save_html(m: folium.Map, path: str | os.PathLike) -> Path:
    """Write a map as one self-contained HTML file, atomically.

    Parameters
    ----------
    m : folium.Map
        A map of :func:`route_map` or :func:`compare_map`.
    path : str or os.PathLike
        Output ``.html`` (or ``.htm``) file; an existing file is replaced.

    Returns
    -------
    pathlib.Path
        The absolute path written.

    Raises
    ------
    oopgis.errors.OutputError
        The file cannot be written (checked before rendering); no partial file is left.
    """
    dest = check_writable(path, suffixes=(".html", ".htm"))
    text = m.get_root().render()
    try:
        with atomic_path(dest) as tmp:
            tmp.write_text(text, encoding="utf-8")
    except OSError as exc:
        msg = f"cannot write {str(dest)!r}: {exc}"
        raise OutputError(msg) from exc
    return dest


@dataclass(frozen=True, eq=False)
class LandWater:
    """A raster's cells classified as land or water, the background of a raster network's map.

    Build it with :func:`land_water`.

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
        For ``land=`` of :func:`route_map` and :func:`compare_map`.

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
    from .sources.raster import raster_classes

    path = Path(path)
    classes, transform, src_crs = raster_classes(path, band=band, passable=passable, below=below,
                                                 above=above, crs=crs)  # fmt: skip
    return LandWater(classes=classes, transform=transform, crs=src_crs, name=path.name)


# -- building blocks -------------------------------------------------------------------------------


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


@cache
def _vendored(name: str) -> str:
    """Return a vendored Leaflet file's text."""
    return resources.files("oopgis").joinpath(f"_vendor/leaflet/{name}").read_text("utf-8")


def _base_map(network: Network, tiles: str | None) -> folium.Map:
    """Return an empty map with Leaflet inlined and no CDN links (tiles only when asked)."""
    require("folium", **_WEB)
    import folium
    from branca.element import Element

    local = network.crs is None
    if local and tiles is not None:
        msg = "tiles need a network with a CRS; this one is in a local frame (e.g. the lattice)"
        raise InvalidParameterError(msg)
    m = folium.Map(
        tiles=None,
        crs="Simple" if local else "EPSG3857",
        control_scale=not local,
        zoom_start=1,
        zoom_snap=0.25,  # fit the extent closely, not to the nearest integer zoom
    )
    m.default_js = []  # no CDN: Leaflet is inlined below; jQuery/Bootstrap are not used
    m.default_css = []
    m.glyphicons_css = ""  # folium's marker icon font (fetched from a CDN); no icons are used
    root: Any = m.get_root()  # a branca Figure: header, html and script sections
    header = root.header
    header.add_child(Element(f"<style>{_vendored('leaflet.css')}</style>"), name="leaflet_css")
    header.add_child(Element(f"<script>{_vendored('leaflet.js')}</script>"), name="leaflet_js")
    if tiles is not None:
        folium.TileLayer(tiles, name="background tiles", control=True).add_to(m)
    return m


def _wgs84(gdf: gpd.GeoDataFrame) -> gpd.GeoDataFrame:
    """Reproject to WGS 84 (a frame without CRS stays in its coordinates, for CRS.Simple)."""
    return gdf if gdf.crs is None else gdf.to_crs(4326)


def _geojson(gdf: gpd.GeoDataFrame, **kwargs: Any) -> folium.GeoJson:
    """Return a folium GeoJson layer of a frame, its non-finite numbers as null."""
    require("folium", **_WEB)
    import folium

    frame = _wgs84(gdf).copy()
    for col in frame.columns:
        if col != frame.geometry.name and frame[col].dtype.kind == "f":
            frame[col] = [None if not math.isfinite(v) else round(float(v), 3) for v in frame[col]]
    return folium.GeoJson(frame.__geo_interface__, **kwargs)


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


def _obstacle_frame(field: ObstacleField, traversal: Traversal) -> gpd.GeoDataFrame:
    """Return the obstacles (their centres) with their outcome under the traversal."""
    import shapely

    ev = np.asarray(traversal.event_obstacle, dtype=np.int64)
    k = len(field)
    if len(ev) and (ev.min() < 0 or ev.max() >= k):
        msg = f"the traversal disambiguates obstacle {int(ev.max())} of a field of {k}"
        raise InvalidParameterError(msg)
    gdf = field.to_gdf()
    order = np.full(k, -1, dtype=np.int64)
    order[ev] = np.arange(len(ev))
    outcome = np.full(k, "not disambiguated", dtype=object)
    outcome[ev] = np.where(np.asarray(traversal.event_true, bool), "true", "false")
    gdf["truth"] = np.where(field.truth, "true", "false")
    gdf["disambiguated"] = np.where(order >= 0, "yes", "no")
    gdf["order"] = [int(o) if o >= 0 else None for o in order]
    gdf["outcome"] = outcome
    # drawn as circles of their radius (_add_run), not as polygons: Leaflet rounds a polygon's
    # vertices to whole pixels, which makes small disks octagons
    return gdf.set_geometry(shapely.points(field.centers))


def _obstacle_style(feature: dict, *, metres: float) -> dict:
    """Style true disks filled red, false ones dashed grey; disambiguated ones bolder.

    ``radius`` is the circle's (``L.circle``): metres on the ground, or map units on a map
    without CRS; ``metres`` is the length of one unit of the network's CRS in those.
    """
    props = feature["properties"]
    true = props["truth"] == "true"
    done = props["disambiguated"] == "yes"
    return {
        "radius": float(props["radius"]) * metres,
        "fill": True,
        "color": _TRUE if true else _FALSE,
        "weight": 2.5 if done else 1.2,
        "fillColor": _TRUE if true else _FALSE,
        "fillOpacity": 0.35 if true else 0.08,
        "dashArray": None if true else "4 3",
    }


def _add_run(
    m: folium.Map,
    network: Network,
    field: ObstacleField,
    traversal: Traversal,
    *,
    name: str,
    colour: str,
    show: bool,
    detail: bool,
    weight: float = 5.0,
    legs: bool = True,
) -> None:
    """Add one placement's obstacles, route, legs and events (feature groups named ``name``).

    ``show``: the route is shown; ``detail``: its obstacles, legs and events are shown too
    (else listed in the layer control, switched off); ``legs``: its legs are shown with them.
    """
    require("folium", **_WEB)
    import folium

    frames = traversal.to_gdf(network)
    group = folium.FeatureGroup(name=f"{name}obstacles", show=detail)
    if len(field):
        fields = ["id", "truth", "p", "cost", "radius", "disambiguated", "order", "outcome"]
        metres = _unit_metres(network.crs)
        _geojson(
            _obstacle_frame(field, traversal),
            marker=folium.Circle(),  # true circles (SVG arcs), the radius from the style
            style_function=lambda f: _obstacle_style(f, metres=metres),
            popup=folium.GeoJsonPopup(fields, aliases=_OBSTACLE_ALIASES),
        ).add_to(group)
    group.add_to(m)
    leg_group = folium.FeatureGroup(name=f"{name}route legs", show=detail and legs)
    _geojson(
        frames.legs,
        # one colour per leg, as on the PNG maps and in QGIS (route_legs.qml)
        style_function=lambda f: {
            "color": _leg_colour(f["properties"].get("leg")),
            "weight": 3,
            "opacity": 0.95,
        },  # fmt: skip
        popup=folium.GeoJsonPopup(["leg", "start_vertex", "end_vertex", "length"]),
    ).add_to(leg_group)
    route = folium.FeatureGroup(name=f"{name}route", show=show)
    cols = ["status", "cost", "length", "disambiguation_cost", "n_disambiguations", "replans"]
    _geojson(
        frames.route,
        style_function=lambda _: {"color": colour, "weight": weight + 1, "opacity": 1.0},
        popup=folium.GeoJsonPopup(cols, aliases=["status", "cost C", "length L",
                                                 "disambiguation cost", "N_dis", "replans"]),
    ).add_to(route)  # fmt: skip
    route.add_to(m)
    leg_group.add_to(m)
    if traversal.n_disambiguations:
        events = folium.FeatureGroup(name=f"{name}disambiguations", show=detail)
        fields = ["order", "obstacle", "outcome", "cost", "cumulative_cost"]
        _geojson(
            frames.events,
            marker=folium.CircleMarker(radius=6, color="black", weight=1, fill=True,
                                       fill_opacity=1.0),
            style_function=lambda f: {"fillColor": _TRUE if f["properties"]["outcome"] == "true"
                                      else "white"},
            popup=folium.GeoJsonPopup(fields, aliases=["disambiguation", "obstacle", "outcome",
                                                       "cost", "cumulative cost"]),
        ).add_to(events)  # fmt: skip
        events.add_to(m)


def _unit_metres(crs: pyproj.CRS | None) -> float:
    """Return the length in metres of one unit of a projected CRS (1 for a local frame).

    Leaflet's ``L.circle`` takes its radius in metres on the ground under Web Mercator (and
    in map units on ``CRS.Simple``); a projected CRS's metre is the ground's within its scale
    factor (UTM: 0.04 %-0.1 %), well under a pixel for a disk on screen.
    """
    if crs is None or not crs.axis_info:
        return 1.0
    factor = crs.axis_info[0].unit_conversion_factor
    return float(factor) if factor else 1.0


def _leg_colour(leg: Any) -> str:
    """Return leg ``leg``'s colour (the PNG's and QGIS's palette, repeating)."""
    try:
        return LEG_COLORS[int(leg) % len(LEG_COLORS)]
    except (TypeError, ValueError):
        return LEG_COLORS[0]


#: The endpoints' symbols, as in QGIS (endpoints.qml) and on the PNG maps: inline SVG paths.
_TRIANGLE = "M12 2 L22 21 L2 21 Z"
_STAR = ("M12 1.5 L14.6 8.6 L22.2 8.9 L16.2 13.6 L18.3 20.9 L12 16.7 L5.7 20.9 L7.8 13.6 "
         "L1.8 8.9 L9.4 8.6 Z")  # fmt: skip


def _endpoint_icon(path: str, colour: str, size: int) -> Any:
    """Return a folium DivIcon drawing ``path`` (a 24 x 24 SVG path) filled in ``colour``."""
    require("folium", **_WEB)
    import folium

    svg = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{size}" height="{size}" '
           f'viewBox="0 0 24 24"><path d="{path}" fill="{colour}" stroke="black" '
           'stroke-width="1.3" stroke-linejoin="round"/></svg>')  # fmt: skip
    return folium.DivIcon(html=svg, icon_size=(size, size), icon_anchor=(size // 2, size // 2),
                          class_name="oopgis-endpoint")  # fmt: skip


def _add_endpoints(m: folium.Map, network: Network, traversal: Traversal) -> None:
    """Add the source (green triangle) and the target (purple star), as QGIS and PNG draw them."""
    require("folium", **_WEB)
    import folium
    import geopandas as gpd
    import shapely

    nodes = [int(traversal.source), int(traversal.target)]
    pts = _wgs84(gpd.GeoDataFrame(geometry=shapely.points(network.xy[nodes]), crs=network.crs))
    group = folium.FeatureGroup(name="endpoints", show=True)
    marks = (("source s", _TRIANGLE, _START, 28), ("target t", _STAR, _END, 32))
    for (role, path, colour, size), pt in zip(marks, pts.geometry, strict=True):
        folium.Marker([pt.y, pt.x], icon=_endpoint_icon(path, colour, size),
                      tooltip=role).add_to(group)  # fmt: skip
    group.add_to(m)


def _bounds(network: Network, runs: list[tuple[ObstacleField, Traversal]], window: Window | None):
    """Return the extent of the routes, obstacles and window, in the map's coordinates."""
    import geopandas as gpd
    import shapely

    geoms = [shapely.multipoints(network.xy[np.asarray(t.walk, dtype=np.int64)])
             for _, t in runs if len(t.walk)]  # fmt: skip
    geoms += [shapely.box(*(f.centers.min(0) - f.radius.max()), *(f.centers.max(0) +
              f.radius.max())) for f, _ in runs if len(f)]  # fmt: skip
    if window is not None:
        geoms.append(window.geometry)
    if not geoms:
        geoms = [shapely.multipoints(network.xy)]
    frame = _wgs84(gpd.GeoDataFrame(geometry=geoms, crs=network.crs))
    x0, y0, x1, y1 = frame.total_bounds
    return [[float(y0), float(x0)], [float(y1), float(x1)]]


def _legend(
    runs: list[tuple[ObstacleField, Traversal]],
    window: Window | None,
    *,
    route: bool = True,
    legs: bool = True,
    context: Iterable[tuple[str, str]] = (),
) -> str:
    """One line of symbols, listing only what the map shows when it opens."""
    fields = [f for f, _ in runs]
    items = list(context)
    if route:
        items.append((f'<span style="color:{_ROUTE}">&#9473;</span>', "route"))
    if legs:
        dashes = "".join(f'<span style="color:{c}">&#9473;</span>' for c in LEG_COLORS[:3])
        items.append((dashes, "legs (one colour each)"))
    if any(f.n_true for f in fields):
        items.append((f'<span style="color:{_TRUE}">&#11044;</span>', "true obstacle"))
    if any(f.n_false for f in fields):
        items.append((f'<span style="color:{_FALSE}">&#9711;</span>', "false obstacle (dashed)"))
    if any(t.n_disambiguations for _, t in runs):
        items.append(("&#9673;", "disambiguation (red: true)"))
    items.append((f'<span style="color:{_START}">&#9650;</span>', "source"))
    items.append((f'<span style="color:{_END}">&#9733;</span>', "target"))
    if window is not None:
        items.append((f'<span style="color:{_WINDOW}">&#9633;</span>', "window"))
    return " &nbsp;".join(f"{sym} {text}" for sym, text in items)


def _summary_line(traversal: Traversal, unit: str) -> str:
    """One line: status, cost = length + disambiguation, N_dis."""
    return (
        f"{traversal.status}: cost {traversal.cost:,.1f} {unit} = length {traversal.length:,.1f}"
        f" + disambiguation {traversal.disambiguation_cost:,.1f} "
        f"({traversal.n_disambiguations} disambiguation"
        f"{'' if traversal.n_disambiguations == 1 else 's'})"
    )


def _finish(
    m: folium.Map,
    network: Network,
    bounds: list,
    title: str,
    lines: list[str],
    context_notes: list[str],
) -> None:
    """Fit the view, add the layer control and the info box (title, costs, CRS, notes, credit)."""
    require("folium", **_WEB)
    import folium
    from branca.element import Element

    # the info box holds the bottom right corner: keep the data above it
    m.fit_bounds(bounds, padding_top_left=(20, 20), padding_bottom_right=(20, _BOX_CLEARANCE))
    folium.LayerControl(collapsed=False).add_to(m)
    crs = network.crs.name if network.crs is not None else "local frame (no CRS)"
    notes = [f"coordinates: WGS 84, from {html.escape(crs)}" if network.crs is not None
             else "coordinates: local frame (no CRS)"]  # fmt: skip
    notes += context_notes
    if network.attribution:
        notes.append(html.escape(network.attribution))
    body = "<br>".join(lines + [f'<span style="color:#555">{n}</span>' for n in notes])
    box = (
        '<div style="position:fixed;bottom:22px;right:10px;z-index:9999;background:white;'
        "padding:6px 9px;border:1px solid #999;border-radius:4px;font:12px sans-serif;"
        f'max-width:46%;opacity:0.92"><b>{html.escape(title)}</b><br>{body}</div>'
    )
    root: Any = m.get_root()
    root.html.add_child(Element(box))
