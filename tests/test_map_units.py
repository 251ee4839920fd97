"""Units and cartography of the maps: lattice units without CRS, one set of endpoint symbols,
scale bars clear of the data, and the route maps' furniture on ``sample --png``."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from helpers import run_oopgis, run_with_both_outcomes
from matplotlib.colors import to_hex

import oopgis as og
from oopgis import plot, webmap


@pytest.fixture(scope="module")
def lattice():
    return run_with_both_outcomes()


@pytest.fixture(scope="module")
def projected():
    return run_with_both_outcomes(crs="EPSG:32616")


def test_a_frame_without_crs_counts_in_lattice_units(lattice, projected):
    sc, _, _ = lattice
    assert sc.network.crs is None and sc.network.unit == "lattice units"
    assert projected[0].network.unit == "m"  # a metric CRS: metres


def test_html_map_of_the_lattice_never_says_metres(lattice):
    sc, field, trav = lattice
    page = webmap.route_map(sc.network, field, trav, window=sc.window).get_root().render()
    assert f"cost {trav.cost:,.1f} lattice units" in page
    assert f"cost {trav.cost:,.1f} m " not in page


def test_lattice_png_title_has_the_unit_and_the_shared_endpoint_symbols(lattice):
    sc, field, trav = lattice
    fig = plot.plot_traversal(sc.network, field, trav, window=sc.window)
    ax = fig.axes[0]
    assert f"C = {trav.cost:.2f} lattice units" in ax.get_title()
    labels = {h.get_label(): h for h in ax.get_legend().legend_handles}
    # the symbols QGIS (endpoints.qml) and the HTML maps draw: green triangle, purple star
    assert labels["source"].get_marker() == "^"
    assert to_hex(labels["source"].get_color()) == "#2ca02c"
    assert labels["target"].get_marker() == "*"
    assert to_hex(labels["target"].get_color()) == "#6a3d9a"


def test_route_cli_and_compare_print_lattice_units(tmp_path):
    # in this process (helpers.run_oopgis), in a scratch folder: what each writes stays there
    code, out, err = run_oopgis("route", "--progress=none", cwd=tmp_path)
    assert code == 0, err
    assert " lattice units = length " in out.splitlines()[0]
    code, out, err = run_oopgis("compare", "--pattern", "none", "--pattern",
                                "uniform n_true=6 n_false=6", "--reps", "2", "--progress=none",
                                cwd=tmp_path)  # fmt: skip
    assert code == 0, err
    assert "costs in lattice units" in out and "costs in m" not in out


def _scalebars(fig):
    return [a for ax in fig.axes for a in ax.artists if a.get_gid() == plot.GIDS["scalebar"]]


def test_compare_scale_bars_are_clear_of_the_data(projected):
    sc, field, trav = projected
    net, win = sc.network, sc.window
    panels = [("a", field, trav), ("b", field, trav)]
    fig = plot.plot_compare(panels, net, window=win)
    fig.canvas.draw()
    data = plot.cartography._panel_data(net, field, trav, win)
    maps = [ax for ax in fig.axes if _scalebars_of(ax)]
    assert len(maps) == 2
    for ax in maps:
        (bar,) = _scalebars_of(ax)
        box = bar.get_window_extent()
        (x0, y0), (x1, y1) = ax.transData.inverted().transform([[box.x0, box.y0],
                                                                [box.x1, box.y1]])  # fmt: skip
        assert not shapely.intersects(shapely.box(x0, y0, x1, y1), data)  # on the window frame


def _scalebars_of(ax):
    return [a for a in ax.artists if a.get_gid() == plot.GIDS["scalebar"]]


def test_sample_png_has_the_route_maps_cartography(projected):
    sc, field, _ = projected
    fig = plot.plot_obstacles(field, sc.window)
    ax = fig.axes[0]
    gids = {a.get_gid() for a in [*ax.artists, *ax.texts, *ax.get_children()]}
    assert {plot.GIDS["scalebar"], plot.GIDS["north_arrow"], plot.GIDS["crs"]} <= gids
    assert ax.get_xlabel() == "easting (km)" and ax.get_ylabel() == "northing (km)"
    fig.canvas.draw()
    ticks = [t.get_text() for t in ax.get_xticklabels() if t.get_text()]
    assert ticks and all(abs(float(t)) < 1e4 for t in ticks)  # km, not full metres
    # the lattice (no CRS) keeps its local axes, no map furniture
    lat = og.paper_scenario()
    fig = plot.plot_obstacles(field.__class__.from_gdf(field.to_gdf().set_crs(None,
                              allow_override=True)), lat.window)  # fmt: skip
    assert not _scalebars(fig)
    assert fig.axes[0].get_xlabel() == "x (local frame)"
    assert np.isfinite(fig.axes[0].get_xlim()).all()


def test_html_endpoints_are_the_triangle_and_the_star(lattice):
    sc, field, trav = lattice
    page = webmap.route_map(sc.network, field, trav).get_root().render()
    assert webmap.maps._TRIANGLE in page and webmap.maps._STAR in page  # not two circle markers
    assert "source" in page and "target" in page
