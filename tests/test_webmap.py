"""Interactive HTML maps: self-contained pages, WGS 84 layers, checked in headless Chromium."""

from __future__ import annotations

import os
import re
import shutil
import subprocess

import folium
import matplotlib.image as mpimg
import numpy as np
import pyproj
import pytest
import shapely

from oopgis.cli import main
from oopgis.errors import InvalidParameterError, OutputError
from oopgis.experiment import realize, trial_rng
from oopgis.experiment.compare import parse_placement
from oopgis.scenarios import load_scenario, paper_scenario
from oopgis.webmap import compare_map, route_map, save_html

#: Colours the map draws with (oopgis.webmap): route, true disks, false disks, window.
ROUTE, TRUE, FALSE, WINDOW = "#1f4fd1", "#d62728", "#7f7f7f", "#1b7837"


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
    return [u for u in found if not u.startswith("#")]  # "#default#VML": no fetch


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
    assert "network not drawn: 40,200 edges" in text  # too many edges: said, not silent
    layers = _geojson_layers(m)
    assert "network" not in layers
    xs, ys = np.array(layers["route"]["features"][0]["geometry"]["coordinates"]).T
    assert (xs.min(), ys.max()) == (pytest.approx(xs.min()), 100.0)  # lattice units, s at y=100
    with pytest.raises(InvalidParameterError, match="tiles need a network with a CRS"):
        route_map(scen.network, real.field, real.traversal, tiles="OpenStreetMap")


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
    assert strokes.get("#b0b0b0", 0) > 1000  # the streets
    assert "leaflet-control-layers" in dom and "ODbL" in dom
    shot = tmp_path / "route.png"
    _browse(page, tmp_path, f"--screenshot={shot}")
    img = mpimg.imread(shot)
    assert img.shape[:2] == (900, 1200)
    assert _pixels_near(img, ROUTE) > 300  # the route is on screen, drawn wide
    assert _pixels_near(img, TRUE) > 20  # true disks' outlines
    assert _pixels_near(img, WINDOW) > 300  # the window's outline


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
