"""Tests of the route maps: figures without pyplot, PNG output and its errors."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
import shapely
from helpers import run_with_both_outcomes

import oopgis as og
from oopgis.errors import InvalidParameterError, OutputError
from oopgis.plot import GIDS, plot_traversal, save_figure, save_png

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def lattice_run():
    """Paper lattice with a traversal that senses at least one true and one false obstacle."""
    return run_with_both_outcomes()


@pytest.fixture(scope="module")
def lattice_fig(lattice_run):
    sc, field, trav = lattice_run
    return plot_traversal(sc.network, field, trav, window=sc.window)


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == PNG_MAGIC
    assert data[12:16] == b"IHDR"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_png_written(lattice_fig, tmp_path):
    out = save_png(lattice_fig, tmp_path / "map.png", dpi=60)
    assert out == tmp_path / "map.png"
    data = out.read_bytes()
    w, h = _png_size(data)
    fw, fh = lattice_fig.get_size_inches()
    assert (w, h) == (round(fw * 60), round(fh * 60))
    assert len(data) > 10_000  # 40,200 edges, 100 disks: far from a blank image
    assert [p.name for p in tmp_path.iterdir()] == ["map.png"]


def test_figure_content(lattice_run, lattice_fig):
    sc, field, trav = lattice_run
    (ax,) = lattice_fig.axes
    title = ax.get_title()
    assert f"C = {trav.cost:.2f}" in title
    assert f"L = {trav.length:.2f}" in title
    assert f"N_dis = {trav.n_disambiguations}" in title
    assert f"{trav.disambiguation_cost:.2f}" in title
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    for label in ("route", "true obstacle", "false obstacle", "sensed: true", "sensed: false"):
        assert label in labels
    assert ax.get_aspect() == 1.0
    (edges,) = [c for c in ax.collections if len(c.get_paths()) == sc.network.n_edges]
    assert len(edges.get_paths()) == 40_200
    n_disks = sum(
        len(c.get_paths()) for c in ax.collections if type(c).__name__ == "PatchCollection"
    )
    assert n_disks == len(field)


def test_existing_png_replaced_and_kept_on_failure(lattice_fig, tmp_path, monkeypatch):
    dest = tmp_path / "map.png"
    dest.write_bytes(b"old")
    save_png(lattice_fig, dest, dpi=20)
    good = dest.read_bytes()
    assert good[:8] == PNG_MAGIC

    def boom(*args, **kwargs):
        raise RuntimeError("renderer crashed")

    monkeypatch.setattr(lattice_fig, "savefig", boom)
    with pytest.raises(RuntimeError, match="renderer crashed"):
        save_png(lattice_fig, dest)
    assert dest.read_bytes() == good
    assert [p.name for p in tmp_path.iterdir()] == ["map.png"]


def test_unwritable_paths(lattice_fig, tmp_path):
    with pytest.raises(OutputError, match="missing"):
        save_png(lattice_fig, tmp_path / "missing" / "map.png")
    with pytest.raises(OutputError, match=r"\.png"):
        save_png(lattice_fig, tmp_path / "map.jpg")
    (tmp_path / "dir.png").mkdir()
    with pytest.raises(OutputError, match="directory"):
        save_png(lattice_fig, tmp_path / "dir.png")
    with pytest.raises(InvalidParameterError):
        save_png(lattice_fig, tmp_path / "map.png", dpi=0)
    assert [p.name for p in tmp_path.iterdir()] == ["dir.png"]


def test_small_cases_into_given_axes(tmp_path):
    from matplotlib.figure import Figure

    xy = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0]])
    geometry = [
        shapely.LineString([(0, 0), (5, 5), (10, 0)]),
        shapely.LineString([(20, 0), (15, -3), (10, 0)]),
    ]
    net = og.Network.from_arrays(xy, np.array([[0, 1], [2, 1]]), geometry=geometry)
    empty = og.ObstacleField.empty()
    trav = og.reset_disambiguation(net, empty, 0, 2)
    fig = Figure()
    ax = fig.add_subplot(1, 2, 1)
    out = plot_traversal(net, empty, trav, ax=ax, title="curved", show_edges=False)
    assert out is fig
    assert ax.get_title().startswith("curved\n")
    (route,) = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 5]
    assert list(route.get_ydata()) == [0, 5, 0, -3, 0]
    still = og.reset_disambiguation(net, empty, 1, 1)
    plot_traversal(net, empty, still, ax=fig.add_subplot(1, 2, 2))
    data = save_png(fig, tmp_path / "small.png", dpi=40).read_bytes()
    assert _png_size(data) == (int(6.4 * 40), int(4.8 * 40))


def test_no_pyplot_needed():
    code = (
        "import sys, numpy as np, oopgis as og\n"
        "from oopgis.plot import plot_traversal\n"
        "sc = og.paper_scenario(size=11, window=(2., 2., 8., 8.), source=(5, 10), target=(5, 0))\n"
        "f = og.ObstacleField.empty()\n"
        "plot_traversal(sc.network, f, og.reset_disambiguation(sc.network, f, 0, 5))\n"
        "assert 'matplotlib.pyplot' not in sys.modules\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "MPLBACKEND")}
    res = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env
    )
    assert res.returncode == 0, res.stderr


def test_lattice_legend_lists_only_what_is_drawn():
    sc = og.paper_scenario()
    field = og.sample_field(sc.window, og.Composition.false_only(og.Uniform(30)),
                            np.random.default_rng(4), radius=sc.radius, cost=sc.cost)  # fmt: skip
    trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
    fig = plot_traversal(sc.network, field, trav, window=sc.window, show_edges=False)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "true obstacle" not in labels and "sensed: true" not in labels
    assert "false obstacle" in labels and "network" not in labels
    assert ("sensed: false" in labels) == bool(trav.n_disambiguations)
    assert not fig.findobj(lambda a: a.get_gid() in GIDS.values())  # no map furniture
    empty = og.ObstacleField.empty()
    bare = plot_traversal(sc.network, empty, og.reset_disambiguation(sc.network, empty, 0, 5))
    labels = [t.get_text() for t in bare.axes[0].get_legend().get_texts()]
    assert not any("obstacle" in label for label in labels)


@pytest.mark.parametrize(("suffix", "magic"), [(".svg", b"<?xml"), (".pdf", b"%PDF-")])
def test_save_figure_by_suffix(lattice_fig, tmp_path, suffix, magic):
    out = save_figure(lattice_fig, tmp_path / f"map{suffix.upper()}", dpi=40)
    assert out.read_bytes()[:5] == magic
    assert [p.name for p in tmp_path.iterdir()] == [out.name]
    with pytest.raises(OutputError, match=r"'\.png'"):
        save_png(lattice_fig, tmp_path / f"other{suffix}")  # save_png stays PNG-only
