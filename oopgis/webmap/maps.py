"""The interactive maps of one traversal and of several placements, with their info box."""

from __future__ import annotations

import html
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .._optional import require
from .._styles import LEG_COLORS
from ..errors import InvalidParameterError
from ..network import Network
from ..obstacles import ObstacleField
from ..policies.base import Traversal
from ..window import Window
from .layers import MAX_EDGES, LandWater, _add_context
from .page import _END, _FALSE, _ROUTE, _START, _TRUE, _WEB, _WINDOW, _base_map, _geojson, _wgs84

if TYPE_CHECKING:
    import folium
    import geopandas as gpd
    import pyproj

__all__ = ["compare_map", "route_map"]

#: Pixels kept free at the bottom of the view for the info box (about its height).
_BOX_CLEARANCE = 150
#: Popup labels of the obstacle fields (id, truth, p, cost, radius, disambiguated, order, outcome).
_OBSTACLE_ALIASES = ["obstacle", "truth", "mark p", "cost", "radius", "disambiguated", "order",
                     "outcome"]  # fmt: skip
#: Route colours of the placements of a compare map, in order (none of the obstacles' colours).
_PLACEMENT_COLOURS = ("#1f4fd1", "#c51b7d", "#01857f", "#8c510a", "#6a6a00", "#000000")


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
        The land and water of the raster the network was built from (:func:`.land_water`),
        drawn under everything else. Default: read from the raster the network records
        (:attr:`Network.provenance <oopgis.network.Network.provenance>`), when it has one
        with a passability rule; ``False``: none.

    Returns
    -------
    folium.Map
        Write it with :func:`.save_html`.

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
