"""Real-network maps on the shipped cases: files, furniture, framing, scale, compare and --reps.

The furniture (scale bar, north arrow, CRS name, data credit) is found through matplotlib's
object tree by the ``gid`` values of :data:`oopgis.plot.GIDS`, and in the SVG files by the
``id`` matplotlib writes for a gid; nothing here compares pixels.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pandas as pd
import pytest
from helpers import data_file

import oopgis as og
from oopgis.cli import main
from oopgis.errors import InvalidParameterError, OutputError
from oopgis.experiment import realize, rep_row, summarize, traverse, trial_rng
from oopgis.plot import GIDS, plot_compare, plot_reps, plot_traversal, save_figure

CASES = {
    # scenario name -> (data file, what its credit must say)
    "aguascalientes": ("osm/aguascalientes.osm.bz2", "© OpenStreetMap contributors, ODbL"),
    "mobile_bay_minefield": ("rasters/mobile_bay_landmask.tif", "NOAA NGDC GLOBE"),
}
DPI = 80


def _first_with_events(case, placement="regular", tries=40):
    """The first rep (seeded by the case's seed) whose traversal disambiguates, else rep 0."""
    sc = case.scenario
    comp = case.composition(placement)
    first = None
    for rep in range(tries):
        real = realize(sc, comp, trial_rng(case.seed, rep))
        first = first or real
        if real.traversal.n_disambiguations:
            return real
    return first


@pytest.fixture(scope="module", params=sorted(CASES))
def case_map(request):
    name = request.param
    data_file(CASES[name][0])
    case = og.load_scenario(name)
    real = _first_with_events(case)
    sc = case.scenario
    fig = plot_traversal(sc.network, real.field, real.traversal, window=sc.window,
                         snaps=case.snaps, title=case.name)  # fmt: skip
    return name, case, real, fig


def _by_gid(fig, key):
    return fig.findobj(lambda a: a.get_gid() == GIDS[key])


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_case_map_files(case_map, tmp_path, suffix):
    name, case, real, fig = case_map
    out = save_figure(fig, tmp_path / f"{name}{suffix}", dpi=DPI)
    assert [p.name for p in tmp_path.iterdir()] == [out.name]
    w_in, h_in = fig.get_size_inches()
    data = out.read_bytes()
    if suffix == ".png":
        # matplotlib's Agg canvas truncates the size in pixels (RendererAgg: int(width))
        assert _png_size(data) == (int(w_in * DPI), int(h_in * DPI))
        assert len(data) > 30_000  # a drawn map, not an empty canvas
        return
    root = ET.fromstring(data)
    assert root.tag.endswith("svg")
    assert float(root.get("width").removesuffix("pt")) == pytest.approx(w_in * 72, abs=1)
    assert float(root.get("height").removesuffix("pt")) == pytest.approx(h_in * 72, abs=1)
    ids = {el.get("id") for el in root.iter()}
    for key in ("scalebar", "north_arrow", "crs", "credit"):
        assert GIDS[key] in ids, f"no {key} in the SVG of {name}"
    assert 20_000 < len(data) < 3_000_000  # the network context is rasterized when large


def test_case_map_furniture(case_map):
    name, case, real, fig = case_map
    from matplotlib_scalebar.dimension import SILengthDimension
    from matplotlib_scalebar.scalebar import ScaleBar

    (ax,) = fig.axes
    (bar,) = _by_gid(fig, "scalebar")
    assert isinstance(bar, ScaleBar) and bar.axes is ax
    assert (bar.dx, bar.units) == (1.0, "m")  # one data unit is one metre
    assert isinstance(bar.dimension, SILengthDimension)
    arrow = _by_gid(fig, "north_arrow")
    assert "N" in [a.get_text() for a in arrow]
    (crs,) = _by_gid(fig, "crs")
    assert case.scenario.network.crs.name in crs.get_text()
    (credit,) = _by_gid(fig, "credit")
    assert CASES[name][1] in credit.get_text().replace("\n", " ")
    for artist in (bar, *arrow, crs, credit):
        assert artist.get_visible()


def test_case_map_frame_scale_and_order(case_map):
    name, case, real, fig = case_map
    sc, field, trav = case.scenario, real.field, real.traversal
    (ax,) = fig.axes
    fig.canvas.draw()
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    # framed on route, window, disks and endpoints, with a margin, not on the whole network
    route = sc.network.walk_coordinates(trav.walk)
    wx0, wy0, wx1, wy1 = sc.window.geometry.bounds
    lo = np.minimum(route.min(axis=0), [wx0, wy0])
    hi = np.maximum(route.max(axis=0), [wx1, wy1])
    if len(field):
        lo = np.minimum(lo, (field.centers - field.radius[:, None]).min(axis=0))
        hi = np.maximum(hi, (field.centers + field.radius[:, None]).max(axis=0))
    side = float((hi - lo).max())
    assert x0 < lo[0] and x1 > hi[0] and y0 < lo[1] and y1 > hi[1]
    assert max(lo[0] - x0, x1 - hi[0], lo[1] - y0, y1 - hi[1]) <= 0.5 * side
    nx0, ny0, nx1, ny1 = sc.network.bounds()
    # not the whole network (the frame may add a strip below the data for the scale bar)
    assert not (x0 <= nx0 and x1 >= nx1 and y0 <= ny0 and y1 >= ny1)
    # axes in km, without an offset or a scientific multiplier
    for axis, (lo_, hi_) in ((ax.xaxis, (x0, x1)), (ax.yaxis, (y0, y1))):
        ticks = [t for t in axis.get_major_ticks() if lo_ <= t.get_loc() <= hi_]
        assert len(ticks) >= 3
        for tick in ticks:  # every label is its position in km, exactly
            assert float(tick.label1.get_text()) == pytest.approx(tick.get_loc() / 1000, abs=1e-9)
    assert ax.xaxis.get_offset_text().get_text() == "" == ax.yaxis.get_offset_text().get_text()
    assert "km" in ax.get_xlabel() and "km" in ax.get_ylabel()
    # disks to scale: every path spans its centre +- radius, and is no dot on the page
    from matplotlib.collections import PatchCollection

    disks = [p for c in ax.collections if isinstance(c, PatchCollection) for p in c.get_paths()]
    assert len(disks) == len(field)
    spans = sorted((p.get_extents().x1 - p.get_extents().x0) / 2 for p in disks)
    np.testing.assert_allclose(spans, np.sort(field.radius), rtol=1e-6)
    px_per_m = ax.transData.transform([[1, 0]])[0, 0] - ax.transData.transform([[0, 0]])[0, 0]
    assert 2 * field.radius.min() * px_per_m * DPI / fig.dpi >= 5  # at least 5 px across
    # the route is drawn above the context (streets or cells) and the disks
    from matplotlib.collections import LineCollection

    route_z = min(ln.get_zorder() for ln in ax.get_lines() if ln.get_linewidth() > 2)
    below = [c for c in ax.collections if isinstance(c, (LineCollection, PatchCollection))]
    assert route_z > max(a.get_zorder() for a in [*below, *ax.patches])


def test_case_map_legend_lists_what_is_drawn(case_map):
    name, case, real, fig = case_map
    trav, field = real.traversal, real.field
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert ("true obstacle (to scale)" in labels) == bool(field.n_true)
    assert ("false obstacle (to scale)" in labels) == bool(field.n_false)
    assert ("sensed: true" in labels) == bool(trav.event_true.any())
    assert ("sensed: false" in labels) == bool((~trav.event_true).any())
    bounds = [*trav.leg_starts, len(trav.walk) - 1]
    moving = [i for i, (a, b) in enumerate(zip(bounds[:-1], bounds[1:], strict=True)) if b > a]
    legs = [lb for lb in labels if lb.startswith("route")]
    assert legs == [("route (first leg)" if i == 0 else f"route after replan {i}")
                    for i in moving[:6]]  # fmt: skip
    assert labels[0] == ("streets" if name == "aguascalientes" else "passable cells")
    moved = [s for s in case.snaps if s.distance > 0]
    assert any(lb.startswith("given point, snapped") for lb in labels) == bool(moved)


def test_map_without_true_obstacles_or_credit():
    case = og.load_scenario("aguascalientes")
    sc = case.scenario
    win = sc.window
    comp = og.Composition.false_only(og.Uniform(6))
    field = og.sample_field(win, comp, trial_rng(1, 0), radius=30.0, cost=75.0)
    trav = traverse(sc, field)
    fig = plot_traversal(sc.network, field, trav, window=win, credit="")
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert not any("true obstacle" in lb for lb in labels)
    assert "false obstacle (to scale)" in labels
    assert not _by_gid(fig, "credit") and _by_gid(fig, "crs")  # an empty credit is not drawn


@pytest.fixture(scope="module")
def aguas_runs():
    case = og.load_scenario("aguascalientes")
    sc = case.scenario
    panels = [("baseline", og.ObstacleField.empty(crs=sc.network.crs), None)]
    panels[0] = (panels[0][0], panels[0][1], traverse(sc, panels[0][1]))
    for placement in ("clustered", "regular"):
        real = realize(sc, case.composition(placement), trial_rng(case.seed, 0))
        panels.append((placement, real.field, real.traversal))
    return case, panels


def test_compare_same_extent_and_scale(aguas_runs, tmp_path):
    case, panels = aguas_runs
    sc = case.scenario
    fig = plot_compare(panels, sc.network, window=sc.window, title="three placements")
    maps = [ax for ax in fig.axes if ax.get_title()]
    assert len(maps) == 3
    fig.canvas.draw()
    assert len({ax.get_xlim() for ax in maps}) == 1 and len({ax.get_ylim() for ax in maps}) == 1
    widths = {round(ax.get_window_extent().width, 3) for ax in maps}
    assert len(widths) == 1  # same extent on axes of the same size: the same scale
    for ax, (label, _, trav) in zip(maps, panels, strict=True):
        assert ax.get_title().startswith(f"{label}: C = {trav.cost:,.0f} m")
        assert f"N_dis {trav.n_disambiguations}" in ax.get_title()
    assert len(_by_gid(fig, "scalebar")) == 3
    assert len(_by_gid(fig, "credit")) == 1 and len(_by_gid(fig, "crs")) == 1
    assert _by_gid(fig, "north_arrow")
    from matplotlib.legend import Legend

    (legend,) = fig.findobj(Legend)  # one legend for all panels
    labels = [t.get_text() for t in legend.get_texts()]
    assert len(labels) == len(set(labels)) and "streets" in labels
    assert fig.get_suptitle() == "three placements"
    assert save_figure(fig, tmp_path / "compare.pdf", dpi=DPI).read_bytes()[:5] == b"%PDF-"
    two = plot_compare(panels, sc.network, ncols=2)
    assert sum(ax.get_visible() and ax.axison for ax in two.axes) == 3


def test_compare_refuses_bad_panels(aguas_runs):
    case, panels = aguas_runs
    net = case.scenario.network
    with pytest.raises(InvalidParameterError, match="at least one panel"):
        plot_compare([], net)
    with pytest.raises(InvalidParameterError, match="panel 1"):
        plot_compare([panels[0], ("x", panels[0][1])], net)
    with pytest.raises(InvalidParameterError, match="ncols"):
        plot_compare(panels, net, ncols=0)


def _reps_table(case, placement, n):
    sc = case.scenario
    rows, events = [], []
    for i in range(n):
        real = realize(sc, case.composition(placement), trial_rng(case.seed, i))
        rows.append(rep_row(i, case.seed, real))
        events.append(sc.network.xy[real.traversal.event_vertex])
    return pd.DataFrame(rows), np.concatenate(events)


def test_reps_distribution(aguas_runs):
    case, _ = aguas_runs
    sc = case.scenario
    table, events = _reps_table(case, "regular", 40)
    table.loc[3, "status"] = "unreachable"  # one run apart, as RD reports a blocked target
    summary = summarize(table)
    fig = plot_reps(table, summary, events=events, network=sc.network, window=sc.window)
    ecdf_ax, hist_ax, dens_ax = fig.axes[:3]
    reached = np.sort(table.loc[table.status == "reached", "cost"].to_numpy())
    (step,) = [ln for ln in ecdf_ax.get_lines() if len(ln.get_xdata()) > 2]
    np.testing.assert_allclose(step.get_xdata()[1:], reached)
    np.testing.assert_allclose(step.get_ydata()[-1], 1.0)
    stats = summary["cost"]
    for ax in (ecdf_ax, hist_ax):
        vlines = {round(ln.get_xdata()[0], 6) for ln in ax.get_lines() if len(ln.get_xdata()) == 2}
        assert {round(stats["mean"], 6), round(stats["median"], 6)} <= vlines
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert f"q05–q95 [{stats['q05']:,.1f}, {stats['q95']:,.1f}]" in labels
    (bars,) = hist_ax.containers
    assert sum(p.get_height() for p in bars) == len(reached) == 39
    head = fig.get_suptitle()
    assert "39 of 40 realizations" in head and "over the 39 reached runs" in head
    assert "1 unreachable runs apart" in head
    (hexes,) = [c for c in dens_ax.collections if type(c).__name__ == "PolyCollection"]
    assert hexes.get_array().sum() == len(events) > 0
    assert _by_gid(fig, "scalebar") and "OpenStreetMap" in _by_gid(fig, "credit")[0].get_text()
    two = plot_reps(table, summary)
    assert len(two.axes) == 2
    with pytest.raises(InvalidParameterError, match="'status'"):
        plot_reps(table.drop(columns="status"), summary)
    with pytest.raises(InvalidParameterError, match="network"):
        plot_reps(table, summary, events=events)


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_route_figures(capsys, tmp_path):
    svg = tmp_path / "agu.svg"
    code, out, err = run(capsys, "route", "--scenario", "aguascalientes", "--png", svg)
    assert code == 0, err
    assert f"wrote {svg}" in out
    ids = {el.get("id") for el in ET.parse(svg).getroot().iter()}
    assert {GIDS["scalebar"], GIDS["north_arrow"], GIDS["crs"], GIDS["credit"]} <= ids
    pdf = tmp_path / "bay.pdf"
    code, out, err = run(capsys, "route", "--scenario", "mobile_bay_minefield", "--reps", "6",
                         "--png", pdf, "--progress", "none")  # fmt: skip
    assert code == 0, err
    assert pdf.read_bytes()[:5] == b"%PDF-"
    bad = tmp_path / "map.jpg"
    code, out, err = run(capsys, "route", "--png", bad)
    assert code == 2 and out == "" and not bad.exists()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oopgis: error:")
    assert "'.png' or '.svg' or '.pdf'" in lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["agu.svg", "bay.pdf"]


def test_save_figure_refuses_other_suffixes(case_map, tmp_path):
    fig = case_map[3]
    for name in ("map.jpg", "map.eps", "map"):
        with pytest.raises(OutputError, match=r"'\.png' or '\.svg' or '\.pdf'"):
            save_figure(fig, tmp_path / name)
    assert not list(tmp_path.iterdir())


def test_legs_keep_their_replan_number(aguas_runs):
    import dataclasses

    case, panels = aguas_runs
    sc = case.scenario
    _, field, trav = panels[0]
    assert len(trav.walk) > 6
    # replans 1 and 2 at the same vertex: leg 1 does not move and is not drawn
    twice = dataclasses.replace(trav, leg_starts=np.array([0, 3, 3, 5]))
    fig = plot_traversal(sc.network, field, twice, window=sc.window)
    labels = [t.get_text() for t in fig.legends[0].get_texts() if t.get_text().startswith("route")]
    assert labels == ["route (first leg)", "route after replan 2", "route after replan 3"]
    (ax,) = fig.axes
    drawn = [ln for ln in ax.get_lines() if ln.get_linewidth() > 2]
    assert [len(ln.get_xdata()) for ln in drawn][0] == len(
        sc.network.walk_coordinates(trav.walk[:4])
    )


def test_reps_with_no_reached_run():
    table = pd.DataFrame({"rep": [0, 1, 2], "cost": [10.0, 12.0, 11.0],
                          "length": [10.0, 12.0, 11.0], "disambiguation_cost": [0.0] * 3,
                          "n_disambiguations": [0] * 3, "replans": [0] * 3,
                          "status": ["unreachable"] * 3})  # fmt: skip
    summary = summarize(table)
    assert summary["cost"] is None
    fig = plot_reps(table, summary, unit="m")
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert texts.count("no run reached the target") == 2
    assert "0 of 3 realizations" in fig.get_suptitle()
    assert "3 unreachable runs apart (partial cost mean 11.0 m)" in fig.get_suptitle()
    assert not [ln for ax in fig.axes for ln in ax.get_lines()]  # no statistic is drawn


def _clipped_texts(fig):
    """The non-empty visible texts drawn (partly) outside the figure."""
    from matplotlib.text import Text

    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    hidden = set()  # labels of ticks beyond the axis limits, which are not drawn
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            for tick in axis.get_major_ticks():
                if not lo <= tick.get_loc() <= hi:
                    hidden |= {id(tick.label1), id(tick.label2)}
    out = []
    for text in fig.findobj(Text):
        if not text.get_visible() or not text.get_text().strip() or id(text) in hidden:
            continue
        ext = text.get_window_extent(renderer)
        if ext.width == 0:
            continue
        if ext.x0 < box.x0 - 1 or ext.y0 < box.y0 - 1 or ext.x1 > box.x1 + 1 or ext.y1 > box.y1 + 1:
            out.append(text.get_text())
    return out


def test_no_text_is_cut_off(case_map, aguas_runs):
    assert _clipped_texts(case_map[3]) == []
    case, panels = aguas_runs
    sc = case.scenario
    assert _clipped_texts(plot_compare(panels, sc.network, window=sc.window, title="t")) == []
    table, events = _reps_table(case, "regular", 10)
    reps = plot_reps(table, summarize(table), events=events, network=sc.network)
    assert _clipped_texts(reps) == []


def test_lines_map_is_not_cut_off():
    """A line layer's map (wide, with a tall legend): the axis labels stay on the figure."""
    from oopgis.scenarios import load_network, real_scenario
    from oopgis.sources import LinesOptions
    from oopgis.sources.endpoints import default_endpoints

    net = load_network("lines", data_file("osm/aguascalientes.osm.pbf"),
                       options=LinesOptions(layer="lines", where="highway IS NOT NULL"),
                       largest_component=True)  # fmt: skip
    src, dst = default_endpoints(net)
    sc = real_scenario(net, src, dst, radius=25.0, cost=60.0)
    real = realize(sc, og.Composition.mixed_single(og.Uniform(16), n_true=8), trial_rng(4, 0))
    fig = plot_traversal(net, real.field, real.traversal, window=sc.window, snaps=[src, dst])
    assert _clipped_texts(fig) == []
    (credit,) = _by_gid(fig, "credit")  # a shipped extract read as lines: OSM's credit
    assert credit.get_text() == "© OpenStreetMap contributors, ODbL 1.0"
