"""Interactive maps: a self-contained Leaflet page (folium) of routes, legs, obstacles and window.

The page embeds everything it needs: the vector layers as GeoJSON in WGS 84 (or, for a network
without CRS such as the paper's lattice, in its own coordinates on Leaflet's ``CRS.Simple``),
and Leaflet's JavaScript and CSS, vendored in ``oopgis/_vendor/leaflet`` (BSD-2-Clause, see its
``LICENSE``) and inlined, so it opens from disk with no network. folium's default CDN links
(Leaflet, jQuery, Bootstrap, Font Awesome) are not written. Background tiles are off by
default; ``tiles=`` adds a tile layer under the vectors, which needs the network to show and
leaves the vectors visible without it. A raster network's land and water (:func:`.land_water`)
are drawn under the vectors as an image embedded in the page (a PNG data URI).

:func:`.route_map` and :func:`.compare_map` live in :mod:`.maps`, the context layers under the
runs (land and water, the network, the window) in :mod:`.layers`, the page itself (inlined
Leaflet, GeoJSON layers, :func:`.save_html`) in :mod:`.page`.
"""

from __future__ import annotations

from .layers import MAX_EDGES, LandWater, land_water
from .maps import compare_map, route_map
from .page import save_html

__all__ = ["MAX_EDGES", "LandWater", "compare_map", "land_water", "route_map", "save_html"]
