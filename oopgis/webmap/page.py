"""The page of an HTML map: Leaflet inlined, no CDN links, GeoJSON layers, the palette, the file."""

from __future__ import annotations

import math
import os
from functools import cache
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._files import atomic_path, check_writable
from .._optional import require
from ..errors import InvalidParameterError, OutputError
from ..network import Network

if TYPE_CHECKING:
    import folium
    import geopandas as gpd

__all__ = ["save_html"]

#: folium and rasterio are the extras "web" and "raster" (oopgis._optional.require's arguments)
_WEB = {"extra": "web", "feature": "an HTML map (--html)"}
_RASTER = {"extra": "raster", "feature": "the image of a large network or raster in an HTML map"}

#: Colours: route, true and false obstacles, window, start and end, streets.
_ROUTE, _TRUE, _FALSE = "#1f4fd1", "#d62728", "#7f7f7f"
_WINDOW, _START, _END, _STREET = "#1b7837", "#2ca02c", "#6a3d9a", "#b0b0b0"


def save_html(m: folium.Map, path: str | os.PathLike) -> Path:
    """Write a map as one self-contained HTML file, atomically.

    Parameters
    ----------
    m : folium.Map
        A map of :func:`.route_map` or :func:`.compare_map`.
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
