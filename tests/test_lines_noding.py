"""Noded line layers give the street network osmnx builds from the same OSM extract."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from helpers import data_file

from oopgis.cli import main
from oopgis.sources import LinesOptions, lines, osm

PAIRS = 50
MAX_SNAP = 2.0  # metres: both networks put their junctions on the same OSM nodes


@pytest.fixture(scope="module", params=["aguascalientes.osm.bz2", "aguascalientes.osm.pbf"])
def osmnx_net(request):
    # osmnx's "all" filter: the ways with a highway tag (not areas, not proposed or razed)
    return osm.network_from_osm_file(data_file(f"osm/{request.param}"), network_type="all")


def _lines_net(node):
    pbf = data_file("osm/aguascalientes.osm.pbf")
    return lines.network_from_lines(
        pbf, options=LinesOptions(layer="lines", where="highway IS NOT NULL", node=node)
    )


def _relative_differences(ref, net, seed=20261215):
    """Shortest-path lengths of ``net`` against ``ref`` between nodes near random points.

    Each pair is the OSM nodes of ``ref`` nearest two random points of its extent, snapped into
    ``net``; pairs snapping farther than ``MAX_SNAP`` are skipped. Unreachable pairs give inf.
    """
    rng = np.random.default_rng(seed)
    osm_nodes = np.flatnonzero(ref.node_ids >= 0)  # not the midpoints of split parallel edges
    xmin, ymin, xmax, ymax = ref.bounds()
    G_ref, G_net = ref.to_networkx(), net.to_networkx()
    out = []
    for p, q in rng.uniform([xmin, ymin], [xmax, ymax], size=(PAIRS, 2, 2)):
        ends = [osm_nodes[np.argmin(np.hypot(*(ref.xy[osm_nodes] - pt).T))] for pt in (p, q)]
        snaps = [net.nearest_node(*ref.xy[e]) for e in ends]
        if ends[0] == ends[1] or max(d for _, d in snaps) > MAX_SNAP:
            continue
        a = nx.shortest_path_length(
            G_ref, ref.node_ids[ends[0]].item(), ref.node_ids[ends[1]].item(), weight="length"
        )
        try:
            b = nx.shortest_path_length(
                G_net, net.node_ids[snaps[0][0]].item(), net.node_ids[snaps[1][0]].item(),
                weight="length",
            )  # fmt: skip
        except nx.NetworkXNoPath:
            b = np.inf
        out.append(abs(b - a) / a)
    return np.array(out)


def test_noded_pbf_lines_match_osmnx_shortest_paths(osmnx_net):
    rel = _relative_differences(osmnx_net, _lines_net(node=True))
    assert len(rel) >= 40, f"only {len(rel)} of {PAIRS} pairs compared"
    assert rel.max() < 0.01, f"{len(rel)} pairs, max relative difference {rel.max():.4f}"


def test_without_noding_the_same_check_fails(osmnx_net):
    rel = _relative_differences(osmnx_net, _lines_net(node=False))
    assert len(rel) >= 20
    assert (rel >= 0.01).mean() > 0.5, f"{(rel >= 0.01).sum()} of {len(rel)} pairs differ"


def test_cli_reports_noding_in_one_line(capsys, tmp_path):
    pbf = data_file("osm/aguascalientes.osm.pbf")
    base = ["route", "--lines", pbf, "--lines-layer", "lines", "--lines-where",
            "highway IS NOT NULL", "--radius", "25", "--cost", "60", "--pattern", "uniform",
            "--n-true", "5", "--n-false", "5", "--seed", "1", "--json"]  # fmt: skip
    assert main([str(a) for a in base]) == 0
    err = capsys.readouterr().err
    notes = [line for line in err.splitlines() if "noding" in line]
    assert len(notes) == 1 and notes[0].startswith("oopgis: noding: 674 lines ->"), err
    assert "crossings kept apart (OSM bridge/tunnel/layer)" in notes[0]
    assert main([str(a) for a in [*base, "--no-node"]]) == 0
    err = capsys.readouterr().err
    assert "oopgis: noding off: 674 lines joined only at their end points" in err
    assert main([str(a) for a in [*base, "--level-field", "highway"]]) == 0
    assert "('highway' levels)" in capsys.readouterr().err
