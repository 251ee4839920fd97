"""Interactive HTML maps: self-contained pages, WGS 84 layers, checked in headless Chromium."""

from __future__ import annotations

import base64
import io
import os
import re
import shutil
import subprocess
from pathlib import Path

import folium
import matplotlib.image as mpimg
import numpy as np
import pyproj
import pytest
import rasterio
import shapely
from helpers import data_file

from oopgis import webmap
from oopgis.cli import main
from oopgis.datasets import sample
from oopgis.errors import InvalidParameterError, OutputError
from oopgis.experiment import realize, trial_rng
from oopgis.experiment.compare import parse_placement
from oopgis.scenarios import load_scenario, paper_scenario
from oopgis.webmap import MAX_EDGES, compare_map, land_water, route_map, save_html

#: Colours the map draws with (oopgis.webmap): route, true disks, false disks, window, network.
ROUTE, TRUE, FALSE, WINDOW, STREET = "#1f4fd1", "#d62728", "#7f7f7f", "#1b7837", "#b0b0b0"
#: The land and water of a raster's image, its opacity, and the page's background under it.
LAND, WATER, LAND_WATER_OPACITY, BACKGROUND = "#cdbb8e", "#8fc1e3", 0.55, "#dddddd"


@pytest.fixture(scope="module")
def case():
    return load_scenario("aguascalientes")


@pytest.fixture(scope="module")
def busy_run(case):
    """The first replicate of the regular placement whose route disambiguates something."""
    comp = case.composition("regular")
    for rep in range(40):
        real = realize(case.scenario, comp, trial_rng(case.seed, rep))
        if real.traversal.n_disambiguations and real.traversal.reached:
            return real
    raise AssertionError("no replicate with a disambiguation in 40")  # pragma: no cover


@pytest.fixture(scope="module")
def bay():
    return load_scenario("mobile-bay-minefield")


@pytest.fixture(scope="module")
def bay_map(bay, tmp_path_factory):
    """The Mobile Bay map of the regular placement, its land and water from the shipped mask."""
    real = realize(bay.scenario, bay.composition("regular"), trial_rng(bay.seed, 0))
    land = land_water(sample("mobile-bay"), passable=0)
    m = route_map(bay.scenario.network, real.field, real.traversal, window=bay.scenario.window,
                  title="Mobile Bay", land=land)  # fmt: skip
    page = save_html(m, tmp_path_factory.mktemp("bay") / "bay.html")
    return real, m, page


def _geojson_layers(m):
    """Every folium.GeoJson of a map, with the name of its feature group."""
    out = []

    def walk(element, group):
        for child in element._children.values():
            if isinstance(child, folium.FeatureGroup):
                walk(child, child.layer_name)
            elif isinstance(child, folium.GeoJson):
                out.append((group or child.layer_name, child.data))
            else:
                walk(child, group)

    walk(m, None)
    return dict(out)


def _external_references(text: str) -> list[str]:
    """URLs the page would fetch (scripts, styles, images, fonts), not plain links."""
    found = re.findall(r"<script[^>]+src=[\"']([^\"']+)", text)
    found += re.findall(r"<link[^>]+href=[\"']([^\"']+)", text)
    found += [u for u in re.findall(r"url\(\s*[\"']?([^\"')]+)", text) if not u.startswith("data:")]
    found += [u for u in re.findall(r"@import\s+[\"']([^\"']+)", text)]
    found += [u for u in re.findall(r"L\.imageOverlay\(\s*\"([^\"]+)", text)
              if not u.startswith("data:")]  # fmt: skip
    return [u for u in found if not u.startswith("#")]  # "#default#VML": no fetch


def _image_overlays(text: str) -> list[tuple[np.ndarray, list]]:
    """The page's image overlays: (RGBA pixels as floats, [[south, west], [north, east]])."""
    found = re.findall(r"L\.imageOverlay\(\s*\"data:image/png;base64,([^\"]+)\",\s*(\[\[[^\]]+\]"
                       r",\s*\[[^\]]+\]\])", text)  # fmt: skip
    out = []
    for data, bounds in found:
        img = mpimg.imread(io.BytesIO(base64.b64decode(data)), format="png")
        out.append(
            (img, [[float(v) for v in c.split(",")] for c in re.findall(r"\[([^\[\]]+)\]", bounds)])
        )
    return out


def _image_pixels(img: np.ndarray, bounds: list, lon: np.ndarray, lat: np.ndarray) -> np.ndarray:
    """Rows and columns of an overlay's pixels under lon/lat points (linear in Web Mercator)."""
    to_merc = pyproj.Transformer.from_crs(4326, 3857, always_xy=True)
    (x0, x1), (y0, y1) = to_merc.transform(
        [bounds[0][1], bounds[1][1]], [bounds[0][0], bounds[1][0]]
    )
    x, y = to_merc.transform(lon, lat)
    h, w = img.shape[:2]
    col = np.floor((np.asarray(x) - x0) / (x1 - x0) * w).astype(int)
    row = np.floor((y1 - np.asarray(y)) / (y1 - y0) * h).astype(int)
    return row, col


def _rgb(colour: str) -> np.ndarray:
    return np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)]) / 255.0


def _network_midpoints_off(net, features, transform=None) -> float:
    """The largest distance (network units) from an edge's midpoint to the lines drawn."""
    drawn = [shapely.geometry.shape(f["geometry"]) for f in features]
    if transform is not None:
        drawn = [shapely.transform(g, transform) for g in drawn]
    parts = np.concatenate([shapely.get_parts(g) for g in drawn])
    mids = shapely.line_interpolate_point(net.edge_geometries(), 0.5, normalized=True)
    _, dist = shapely.STRtree(parts).query_nearest(mids, return_distance=True, all_matches=False)
    assert len(dist) == net.n_edges
    return float(dist.max())


# -- the page ----------------------------------------------------------------------------------


def test_route_map_is_self_contained_and_in_wgs84(case, busy_run, tmp_path):
    net = case.scenario.network
    m = route_map(net, busy_run.field, busy_run.traversal, window=case.scenario.window,
                  title="Aguascalientes")  # fmt: skip
    path = save_html(m, tmp_path / "map.html")
    text = path.read_text(encoding="utf-8")
    assert _external_references(text) == []
    assert "cdn.jsdelivr" not in text and "code.jquery" not in text
    assert "window.L" in text and ".leaflet-container" in text  # Leaflet inlined
    assert "$(" not in text  # no jQuery call (folium's HTML popups need it)
    assert "© OpenStreetMap contributors, ODbL 1.0" in text
    layers = _geojson_layers(m)
    assert {"network", "window", "obstacles", "route", "route legs", "disambiguations"} <= set(
        layers
    )
    # obstacle disks: centred on the field's centres transformed to WGS 84 (pyproj as oracle)
    to_wgs = pyproj.Transformer.from_crs(net.crs, 4326, always_xy=True)
    lon, lat = to_wgs.transform(busy_run.field.centers[:, 0], busy_run.field.centers[:, 1])
    feats = layers["obstacles"]["features"]
    assert len(feats) == len(busy_run.field)
    centroids = np.array([shapely.geometry.shape(f["geometry"]).centroid.coords[0] for f in feats])
    np.testing.assert_allclose(centroids, np.column_stack([lon, lat]), atol=2e-6)
    props = feats[0]["properties"]
    assert {"id", "truth", "p", "cost", "radius", "disambiguated", "outcome"} <= set(props)
    outcomes = {f["properties"]["id"]: f["properties"]["outcome"] for f in feats}
    for ob, true in zip(busy_run.traversal.event_obstacle, busy_run.traversal.event_true,
                        strict=True):  # fmt: skip
        assert outcomes[int(ob)] == ("true" if true else "false")
    assert "mark p" in text  # the popup's label of p
    route = layers["route"]["features"][0]
    assert route["properties"]["cost"] == pytest.approx(busy_run.traversal.cost, abs=1e-3)
    xs, ys = np.array(route["geometry"]["coordinates"]).T
    assert -102.3 < xs.min() < xs.max() < -102.2 and 21.8 < ys.min() < ys.max() < 21.9


def test_lattice_map_uses_the_local_frame_and_says_what_it_leaves_out(tmp_path):
    scen = paper_scenario()
    comp = parse_placement("uniform n_true=5 n_false=5", scen.window).composition
    real = realize(scen, comp, trial_rng(1, 0))
    m = route_map(scen.network, real.field, real.traversal, window=scen.window)
    text = save_html(m, tmp_path / "lattice.html").read_text(encoding="utf-8")
    assert "L.CRS.Simple" in text
    # too many edges to draw one by one: drawn simplified, and the note says so
    assert "network simplified for display: 40,200 edges drawn as 600 lines" in text
    layers = _geojson_layers(m)
    assert _network_midpoints_off(scen.network, layers["network"]["features"]) < 1e-9
    assert len(layers["network"]["features"]) <= 8  # one feature per direction
    xs, ys = np.array(layers["route"]["features"][0]["geometry"]["coordinates"]).T
    assert (xs.min(), ys.max()) == (pytest.approx(xs.min()), 100.0)  # lattice units, s at y=100
    with pytest.raises(InvalidParameterError, match="tiles need a network with a CRS"):
        route_map(scen.network, real.field, real.traversal, tiles="OpenStreetMap")
    land = land_water(sample("mobile-bay"), passable=0)
    with pytest.raises(InvalidParameterError, match="land and water need a network with a CRS"):
        route_map(scen.network, real.field, real.traversal, land=land)


def test_obstacles_are_circles_of_their_radius_with_their_popup(case, busy_run):
    """L.circle (SVG arcs, true circles at every zoom), not polygons Leaflet rounds to pixels."""
    net, field = case.scenario.network, busy_run.field
    m = route_map(net, field, busy_run.traversal)
    (layer,) = [c for c in _walk(m) if isinstance(c, folium.GeoJson) and c.data["features"]
                and "truth" in c.data["features"][0]["properties"]]  # fmt: skip
    assert isinstance(layer.marker, folium.Circle)
    feats = layer.data["features"]
    assert {f["geometry"]["type"] for f in feats} == {"Point"}
    styles = [layer.style_function(f) for f in feats]
    # metres on the ground: the field's radii (UTM metres)
    np.testing.assert_allclose([st["radius"] for st in styles], field.radius, rtol=1e-6)
    true = [st for st, t in zip(styles, field.truth, strict=True) if t]
    assert all(st["fill"] and st["color"] == TRUE and st["dashArray"] is None for st in true)
    false = [st for st, t in zip(styles, field.truth, strict=True) if not t]
    assert all(st["color"] == FALSE and st["dashArray"] == "4 3" for st in false)
    text = m.get_root().render()
    assert "new L.circle(latlng, opts)" in text


def _walk(element):
    for child in element._children.values():
        yield child
        yield from _walk(child)


def test_land_water_needs_a_rule(tmp_path):
    with pytest.raises(InvalidParameterError, match="passability rule"):
        land_water(sample("mobile-bay"))


# -- large networks and rasters (Mobile Bay) -------------------------------------------------------


def test_a_large_network_is_drawn_simplified_and_whole(bay, bay_map):
    net = bay.scenario.network
    _, m, page = bay_map
    assert net.n_edges > MAX_EDGES  # edge by edge it would be 5.8 MB
    text = page.read_text(encoding="utf-8")
    match = re.search(r"network simplified for display: ([\d,]+) edges drawn as ([\d,]+) lines "
                      r"of ([\d,]+) vertices \(within ([\d.]+) m\)", text)  # fmt: skip
    assert match, "the note says the network is simplified"
    assert int(match[1].replace(",", "")) == net.n_edges
    feats = _geojson_layers(m)["network"]["features"]
    assert len(feats) <= 8
    vertices = sum(len(shapely.get_coordinates(shapely.geometry.shape(f["geometry"])))
                   for f in feats)  # fmt: skip
    assert vertices == int(match[3].replace(",", "")) < 0.1 * 2 * net.n_edges
    # every edge is there: its midpoint within the tolerance of a line drawn (pyproj back to UTM)
    to_utm = pyproj.Transformer.from_crs(4326, net.crs, always_xy=True)

    def back(xy):
        return np.column_stack(to_utm.transform(xy[:, 0], xy[:, 1]))

    assert _network_midpoints_off(net, feats, back) <= float(match[4]) + 0.01


def test_raster_land_and_water_image_is_placed_cell_by_cell(bay_map):
    """Each cell centre of the mask falls on a pixel of its class (Web Mercator placement)."""
    _, _, page = bay_map
    text = page.read_text(encoding="utf-8")
    assert _external_references(text) == []  # the image is a data URI
    ((img, bounds),) = _image_overlays(text)
    with rasterio.open(data_file("rasters/mobile_bay_landmask.tif")) as src:
        mask = src.read(1)
        rows, cols = np.indices(mask.shape)
        lon, lat = src.xy(rows.ravel(), cols.ravel())
    row, col = _image_pixels(img, bounds, np.asarray(lon), np.asarray(lat))
    got = img[row, col]
    assert (got[:, 3] == 1.0).all()  # opaque pixels; the layer's opacity makes them see-through
    want = np.where((mask.ravel() == 0)[:, None], _rgb(WATER), _rgb(LAND))
    np.testing.assert_allclose(got[:, :3], want, atol=1 / 255)
    # the raster's corners, not the network's extent
    np.testing.assert_allclose(bounds, [[30.0, -88.5], [31.0, -87.5]], atol=1e-9)
    assert f"opacity&#58;{LAND_WATER_OPACITY}" in text or f"opacity:{LAND_WATER_OPACITY}" in text
    for words in ("land", "water (passable)", "land and water: mobile_bay_landmask.tif"):
        assert words in text


def test_the_mobile_bay_html_stays_small_from_the_cli(bay, tmp_path, capsys):
    page = tmp_path / "bay.html"
    code = main(["route", "--scenario", str(bay.path), "--seed", "3", "--html", str(page)])
    _, err = capsys.readouterr()
    assert code == 0, err
    text = page.read_text(encoding="utf-8")
    assert _external_references(text) == []
    assert f"network simplified for display: {bay.scenario.network.n_edges:,} edges" in text
    # 310 kB measured (Leaflet inlined: 150 kB); drawn edge by edge the page was 5.8 MB
    assert page.stat().st_size < 450_000
    # the endpoints of the PNG maps and QGIS: a green triangle and a purple star
    for symbol, colour in ((webmap.maps._TRIANGLE, "#2ca02c"), (webmap.maps._STAR, "#6a3d9a")):
        assert f'path d=\\"{symbol}\\" fill=\\"{colour}\\"' in text
    assert text.count("oopgis-endpoint") == 2
    # the raster the network records gives the land and water, as the API's land= does
    assert "land and water: mobile_bay_landmask.tif" in text
    assert text.count("data:image/png;base64") >= 1


def test_a_raster_network_records_its_raster_and_rule(bay, tmp_path):
    """route_map reads the land and water of the raster the network was built from."""
    from oopgis.sources.cache import read_network, write_network

    src = bay.scenario.network.provenance
    assert src["kind"] == "raster" and src["passable"] == [0.0] and not src["cost"]
    assert Path(src["path"]).name == "mobile_bay_landmask.tif"
    # kept through a network cache entry (JSON, no pickle)
    entry = tmp_path / "bay.npz"
    write_network(bay.scenario.network, entry)
    back, _ = read_network(entry)
    assert back.provenance == src
    real = realize(bay.scenario, bay.composition("regular"), trial_rng(bay.seed, 0))
    auto = route_map(back, real.field, real.traversal, window=bay.scenario.window)
    none = route_map(back, real.field, real.traversal, window=bay.scenario.window, land=False)
    auto_html = auto.get_root().render()
    assert "land and water: mobile_bay_landmask.tif" in auto_html
    assert "land and water" not in none.get_root().render()


def test_a_recorded_raster_that_is_gone_is_said(bay, tmp_path):
    import dataclasses

    src = dict(bay.scenario.network.provenance, path=str(tmp_path / "moved.tif"))
    net = dataclasses.replace(bay.scenario.network, provenance=src)
    real = realize(bay.scenario, bay.composition("regular"), trial_rng(bay.seed, 0))
    text = route_map(net, real.field, real.traversal).get_root().render()
    assert "land and water not drawn: the raster moved.tif is gone" in text


def test_a_network_too_large_even_simplified_is_drawn_as_an_image(case, busy_run, monkeypatch):
    net = case.scenario.network
    monkeypatch.setattr("oopgis.webmap.layers.MAX_VERTICES", 100)
    m = route_map(net, busy_run.field, busy_run.traversal, max_edges=0)
    text = m.get_root().render()
    assert f"network drawn as an image: {net.n_edges:,} edges" in text
    assert "network" not in _geojson_layers(m)
    ((img, bounds),) = _image_overlays(text)
    assert max(img.shape[:2]) == webmap.layers.MAX_IMAGE_SIDE
    # the pixel under every edge's midpoint (or one next to it) is burnt in the network colour
    mids = shapely.line_interpolate_point(net.edge_geometries(), 0.5, normalized=True)
    lon, lat = pyproj.Transformer.from_crs(net.crs, 4326, always_xy=True).transform(
        shapely.get_x(mids), shapely.get_y(mids)
    )
    row, col = _image_pixels(img, bounds, lon, lat)
    h, w = img.shape[:2]
    near = np.zeros(len(row), dtype=bool)
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            r, c = np.clip(row + dr, 0, h - 1), np.clip(col + dc, 0, w - 1)
            near |= (img[r, c, 3] == 1.0) & (np.abs(img[r, c, :3] - _rgb(STREET)).max(1) < 0.01)
    assert near.all()
    assert (img[..., 3] > 0).mean() < 0.2  # lines, not a filled block


def test_legs_take_the_palette_of_the_png_and_qgis(tmp_path):
    """Each leg its own colour, the same as route_legs.qml's categories and the PNG's."""
    import re

    from helpers import run_with_both_outcomes

    from oopgis._styles import LEG_COLORS, style_files

    scen, field, trav = run_with_both_outcomes()
    assert trav.replans >= 1  # two legs at least
    m = route_map(scen.network, field, trav, window=scen.window)
    text = save_html(m, tmp_path / "legs.html").read_text(encoding="utf-8")
    legs = _geojson_layers(m)["route legs"]["features"]
    assert len(legs) >= 2
    for colour in LEG_COLORS[:2]:
        assert colour in text
    # QGIS's categories, in order: the same colours (QML writes them as r,g,b,a)
    qml = style_files("route_legs")[0]
    rgb = ["#{:02x}{:02x}{:02x}".format(*map(int, c.split(",")[:3]))
           for c in re.findall(r'name="line_color" value="([0-9,]+)"', qml)]  # fmt: skip
    assert rgb == list(LEG_COLORS)


def test_save_html_refuses_other_suffixes(case, busy_run, tmp_path):
    m = route_map(case.scenario.network, busy_run.field, busy_run.traversal)
    with pytest.raises(OutputError, match=".html"):
        save_html(m, tmp_path / "map.png")
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(InvalidParameterError, match="at least one"):
        compare_map(case.scenario.network, {})


def test_route_html_option(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = main(["route", "--seed", "3", "--html", "lat.html"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "wrote lat.html" in out and (tmp_path / "lat.html").stat().st_size > 100_000
    for argv, words in (
        (["--html", "x.png"], ".html"),
        (["--tiles", "OpenStreetMap"], "--tiles is an option of --html"),
    ):
        code = main(["route", *argv])
        _, err = capsys.readouterr()
        assert code == 2 and err.count("\n") == 1 and words in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lat.html"]


# -- in a browser ------------------------------------------------------------------------------


def _chromium() -> str:
    """The headless browser; missing: a failure in CI, a skip elsewhere."""
    exe = next(
        (p for p in map(shutil.which, ("chromium", "chromium-browser", "google-chrome")) if p),
        None,
    )
    if exe is None:
        if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
            pytest.fail(
                "chromium is needed for the HTML map check in CI (apt-get install chromium)"
            )
        pytest.skip("chromium is not installed")
    return exe


def _browse(path, tmp_path, *options):
    """Open ``path`` in headless Chromium; return (stdout, console lines)."""
    cmd = [_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
           f"--user-data-dir={tmp_path / 'profile'}", "--enable-logging=stderr", "--v=0",
           "--window-size=1200,900", *options, path.as_uri()]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=180, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    console = [line for line in done.stderr.splitlines() if ":CONSOLE" in line]
    return done.stdout, console


def _strokes(dom: str) -> dict[str, int]:
    """Count the SVG paths Leaflet drew, by stroke colour."""
    counts: dict[str, int] = {}
    for tag in re.findall(r"<path [^>]*>", dom):
        m = re.search(r'stroke="(#[0-9a-fA-F]{6})"', tag)
        if m and "leaflet-interactive" in tag:
            counts[m.group(1).lower()] = counts.get(m.group(1).lower(), 0) + 1
    return counts


def _circles(dom: str, colour: str) -> np.ndarray:
    """Centres and radii (pixels) of the SVG circles (two arcs: L.circle) of one stroke colour."""
    out = []
    for tag in re.findall(r"<path [^>]*>", dom):
        if f'stroke="{colour}"' in tag:
            m = re.search(r'd="M([-\d.]+),([-\d.]+)a([\d.]+),([\d.]+) 0 1,0 ([\d.]+),0 a', tag)
            assert m, f"not a circle: {tag}"  # a polygon is M x y L x y ... z
            x, y, rx, ry = map(float, m.groups()[:4])
            out.append((x + rx, y, rx, ry))
    return np.array(out).reshape(-1, 4)


def _window_pixels(dom: str) -> tuple[float, float]:
    """Width and height (pixels) of the window's outline."""
    (tag,) = [t for t in re.findall(r"<path [^>]*>", dom) if f'stroke="{WINDOW}"' in t]
    xy = np.array(re.findall(r"([-\d.]+)[ ,]([-\d.]+)", re.search(r'd="([^"]+)"', tag)[1]), float)
    return float(np.ptp(xy[:, 0])), float(np.ptp(xy[:, 1]))


def _expected_radius_px(net, window, radius, dom) -> float:
    """A disk's radius in pixels, scaled like the window's outline (Web Mercator at its latitude).

    Leaflet's L.circle takes metres on a sphere of 6,371 km and draws them in Web Mercator
    (6,378,137 m), where a ground metre at latitude φ is sec φ Mercator metres.
    """
    width_px, _ = _window_pixels(dom)
    box = shapely.transform(window.geometry, lambda xy: np.column_stack(
        pyproj.Transformer.from_crs(net.crs, 3857, always_xy=True).transform(*xy.T)))  # fmt: skip
    x0, y0, x1, y1 = box.bounds
    lat = pyproj.Transformer.from_crs(3857, 4326, always_xy=True).transform(0, (y0 + y1) / 2)[1]
    return radius / np.cos(np.radians(lat)) * 6378137 / 6371000 * width_px / (x1 - x0)


def _pixels_near(img: np.ndarray, colour: str, tol: float = 0.06) -> int:
    rgb = np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)]) / 255.0
    return int((np.abs(img[..., :3] - rgb).max(axis=2) < tol).sum())


def test_the_browser_check_sees_console_errors(tmp_path):
    page = tmp_path / "broken.html"
    page.write_text("<html><body><script>undefinedFn();</script></body></html>", "utf-8")
    _, console = _browse(page, tmp_path, "--dump-dom")
    assert len(console) == 1 and "undefinedFn is not defined" in console[0]


def test_route_map_loads_without_console_errors_and_shows_the_layers(case, busy_run, tmp_path):
    field = busy_run.field
    m = route_map(case.scenario.network, field, busy_run.traversal, window=case.scenario.window)
    page = save_html(m, tmp_path / "route.html")
    dom, console = _browse(page, tmp_path, "--dump-dom")
    assert console == []  # no console error (or any message) while loading
    strokes = _strokes(dom)
    assert strokes.get(ROUTE) == 1 and strokes.get(WINDOW) == 1
    assert strokes.get(TRUE) == field.n_true and strokes.get(FALSE) == field.n_false
    assert strokes.get("#b0b0b0", 0) > 1000  # the streets, edge by edge
    # the disks are circles of their radius, to scale with the window
    want = _expected_radius_px(case.scenario.network, case.scenario.window, field.radius[0], dom)
    for colour in (TRUE, FALSE):
        circles = _circles(dom, colour)
        assert len(circles) and want > 4
        np.testing.assert_allclose(circles[:, 2:], want, rtol=0.02, atol=0.5)  # SVG: whole px
    assert "leaflet-control-layers" in dom and "ODbL" in dom
    shot = tmp_path / "route.png"
    _browse(page, tmp_path, f"--screenshot={shot}")
    img = mpimg.imread(shot)
    assert img.shape[:2] == (900, 1200)
    assert _pixels_near(img, ROUTE) > 300  # the route is on screen, drawn wide
    assert _pixels_near(img, TRUE) > 20  # true disks' outlines
    assert _pixels_near(img, WINDOW) > 300  # the window's outline


def test_mobile_bay_map_shows_network_land_water_and_circles(bay, bay_map, tmp_path):
    real, m, page = bay_map
    net, field = bay.scenario.network, real.field
    dom, console = _browse(page, tmp_path, "--dump-dom")
    assert console == []
    strokes = _strokes(dom)
    assert strokes.get(STREET) == len(_geojson_layers(m)["network"]["features"])
    assert strokes.get(ROUTE) == 1 and strokes.get(WINDOW) == 1
    want = _expected_radius_px(net, bay.scenario.window, field.radius[0], dom)
    assert [len(_circles(dom, c)) for c in (TRUE, FALSE)] == [field.n_true, field.n_false]
    np.testing.assert_allclose(np.vstack([_circles(dom, c) for c in (TRUE, FALSE)])[:, 2:],
                               want, rtol=0.02, atol=0.5)  # fmt: skip
    # the land and water image in its own pane, under the vectors' (z-index 400)
    assert re.search(r'class="leaflet-pane leaflet-land_water-pane" style="z-index: 350;', dom)
    assert re.search(r'leaflet-land_water-pane"[^>]*><img[^>]+src="data:image/png', dom)
    shot = tmp_path / "bay.png"
    _browse(page, tmp_path, f"--screenshot={shot}")
    img = mpimg.imread(shot)
    a = LAND_WATER_OPACITY
    for colour in (LAND, WATER):  # seen through, over the page's grey
        seen = "#" + "".join(f"{round(255 * v):02x}" for v in a * _rgb(colour)
                             + (1 - a) * _rgb(BACKGROUND))  # fmt: skip
        assert _pixels_near(img, seen, tol=0.03) > 50_000, colour
    assert _pixels_near(img, ROUTE) > 300 and _pixels_near(img, TRUE, tol=0.1) > 20


def test_lattice_map_in_the_browser_draws_circles_in_lattice_units(tmp_path):
    scen = paper_scenario()
    comp = parse_placement("uniform n_true=5 n_false=5", scen.window).composition
    real = realize(scen, comp, trial_rng(1, 0))
    page = save_html(route_map(scen.network, real.field, real.traversal, window=scen.window),
                     tmp_path / "lattice.html")  # fmt: skip
    dom, console = _browse(page, tmp_path, "--dump-dom")
    assert console == []
    width_px, height_px = _window_pixels(dom)
    assert width_px == pytest.approx(height_px, abs=1)  # CRS.Simple: a square stays square
    circles = np.vstack([_circles(dom, c) for c in (TRUE, FALSE)])
    assert len(circles) == 10
    # CRS.Simple: the radius in lattice units (Leaflet rounds it to whole pixels)
    np.testing.assert_allclose(circles[:, 2:], 4.5 * width_px / 80, atol=1.0)
    assert _strokes(dom).get(STREET) == 4  # rows, columns and two diagonals


def test_compare_map_from_the_cli_loads_in_the_browser(capsys, tmp_path):
    page = tmp_path / "compare.html"
    code = main(["compare", "--scenario", "aguascalientes-compare", "--reps", "1", "--seed",
                 "3", "--html", str(page), "--progress", "none"])  # fmt: skip
    _, err = capsys.readouterr()
    assert code == 0, err
    dom, console = _browse(page, tmp_path, "--dump-dom")
    assert console == []
    for label in ("baseline", "clustered", "regular"):
        assert f"{label}: route" in dom  # one layer group per placement in the control
    strokes = _strokes(dom)
    # one route per placement, each in its own colour (none of them an obstacle colour)
    assert [strokes.get(c) for c in ("#1f4fd1", "#c51b7d", "#01857f")] == [1, 1, 1]


def test_missing_chromium_fails_in_ci_and_skips_elsewhere(monkeypatch, tmp_path):
    monkeypatch.setenv("PATH", str(tmp_path))  # no browser on it
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="chromium is needed"):
        _chromium()
    monkeypatch.delenv("CI")
    with pytest.raises(pytest.skip.Exception):
        _chromium()
