"""Behaviour pinned across refactors: sweep rows and RD costs computed on oopgis 0.1.0.

``tests/data/pinned.json`` holds, for six of the paper's designs (each cut to a small sub-grid
and three replications), every column of every row but ``runtime`` (floats as ``float.hex``),
and the ``--json`` output of five ``oopgis route`` runs (lattice, Aguascalientes, Mobile Bay).
It was computed on the code before the package was re-organised; the same seeds must give the
same rows, bit for bit. Regenerate it only for a deliberate, documented change of behaviour.

Two such changes touched the ``route`` pins (``cli``; the 0.1.0 outputs stay in ``cli_0.1.0``):
the what-if summary reports reached and unreachable runs apart, its statistics over reached
runs only, and ``--n-true/--n-false`` draw one pattern by default (``--composition single``),
with ``composition`` in the JSON. The tests below check that nothing else changed.

A third one touched the two real-network pins: endpoints are projected onto the nearest edge
by default (``--snap edge``, the edge split there, the connector from the given point walked
and counted, as QNEAT3 counts its entry cost) instead of moved to the nearest node. Their
outputs of before (node snapping) stay in ``cli_snap_node`` and ``--snap node`` must still give
them bit for bit; ``cli`` holds the new default's. Aguascalientes ``regular`` (seed 5) went from
2587.36 m to 2790.55 m: the walk now starts at the given points, and ``keep_clear`` keeps the
obstacle centres away from where the endpoints meet the streets (their projections, 12.3 m and
4.5 m away, rather than nodes 42.7 m and 78.9 m away), so the same seed draws another
pattern on the streets; its obstacle-free baseline went from 2587.36 m to 2566.43 m. Mobile
Bay (seed 6): 64497.51 m to 64498.85 m, its points lying on diagonals between water cells.
The lattice pins did not change.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import oopgis_json

from oopgis.experiment import Design, Execution, read_sweep, run_sweep

PINNED = json.loads((Path(__file__).parent / "data" / "pinned.json").read_text())
ROOT = Path(__file__).resolve().parents[1]


def _plain(v):
    v = v.item() if hasattr(v, "item") else v
    return float(v).hex() if isinstance(v, float) else v


@pytest.mark.parametrize("name", sorted(PINNED["sweeps"]))
def test_sweep_rows_unchanged(name, tmp_path):
    pinned = PINNED["sweeps"][name]
    run_sweep(
        Design.from_dict(pinned["design"]), tmp_path / "s", execution=Execution(backend="serial")
    )
    df = read_sweep(tmp_path / "s").drop(columns=["runtime"])
    rows = [{k: _plain(v) for k, v in r.items()} for r in df.to_dict("records")]
    assert len(rows) == len(pinned["rows"])
    for got, want in zip(rows, pinned["rows"], strict=True):
        assert got == want


ROUTE_ARGS = {
        "lattice-uniform": ["route", "--seed", "3"],
        "lattice-strauss-reps": ["route", "--pattern", "strauss", "--n", "60", "--d", "7",
                                 "--gamma", "0", "--reps", "5", "--seed", "11"],
        "lattice-matern-reps": ["route", "--pattern", "matern", "--kappa", "5", "--r0", "10",
                                "--reps", "5", "--seed", "12"],
        "aguascalientes-regular": ["route", "--scenario", "aguascalientes", "--placement",
                                   "regular", "--seed", "5"],
        "mobile-bay": ["route", "--scenario", "mobile_bay_minefield", "--seed", "6"],
}  # fmt: skip
#: Keys the what-if summary gained over 0.1.0 (the statistics themselves kept their names).
NEW_REPS_KEYS = {"reached", "reached_share", "reached_share_ci", "over", "unreachable_cost"}
STATS = ("cost", "length", "disambiguation_cost", "n_disambiguations")


def _route(*args):
    return oopgis_json(*args, cwd=ROOT)  # in this process, see helpers.run_oopgis


@pytest.mark.parametrize("case", sorted(PINNED["cli"]))
def test_route_costs_unchanged(case):
    assert _route(*ROUTE_ARGS[case]) == PINNED["cli"][case]


#: the pinned routes on real networks and the max_snap (m) their scenario files set
SCENARIO_CASES = {"aguascalientes-regular": 150.0, "mobile-bay": 1500.0}


@pytest.mark.parametrize("case", sorted(PINNED["cli_snap_node"]))
def test_node_snapping_reproduces_the_previous_real_pins(case):
    """``--snap node`` is the snapping of before the edge default, bit for bit."""
    assert _route(*ROUTE_ARGS[case], "--snap", "node") == PINNED["cli_snap_node"][case]


@pytest.mark.parametrize("case", sorted(PINNED["cli_snap_node"]))
def test_real_pins_snap_onto_edges_and_count_the_connectors(case):
    new, old = PINNED["cli"][case], PINNED["cli_snap_node"][case]
    assert set(new) == set(old) and new["composition"] == old["composition"]
    for role, snap in new["snaps"].items():
        assert snap["snap"] == "edge" and snap["connector_counted"], role
        # the projection is never farther than the nearest node
        assert snap["distance"] <= old["snaps"][role]["distance"] + 1e-9, role
        assert snap["point"] == old["snaps"][role]["point"], role


@pytest.mark.parametrize("case", sorted(PINNED["cli"]))
def test_route_pins_changed_only_as_intended(case):
    """Old and new pins differ only by the new keys; every 0.1.0 value is kept.

    On real networks, with the endpoints snapped to nodes as then (``cli_snap_node``).
    """
    old = PINNED["cli_0.1.0"][case]
    new = PINNED["cli_snap_node"].get(case, PINNED["cli"][case])
    assert new["composition"] == "single"  # the new default (one pattern)
    added = set(new) - set(old)
    assert set(old) <= set(new)
    if "reps" in old:
        assert added == NEW_REPS_KEYS | {"composition"}
        # (a) no unreachable run: the old all-run statistics are the new reached-only ones
        assert old["unreachable"] == new["unreachable"] == 0
        assert new["reached"] == new["reps"] == old["reps"] and new["reached_share"] == 1.0
        assert new["unreachable_cost"] is None and new["over"] == "reached runs"
    elif case in SCENARIO_CASES:
        # real networks also report where each endpoint snapped
        assert added == {"composition", "snaps"}
        assert all(s["distance"] <= SCENARIO_CASES[case] for s in new["snaps"].values())
    else:
        assert added == {"composition"}
    assert {k: new[k] for k in old} == old


@pytest.mark.parametrize("case", ["lattice-strauss-reps", "lattice-matern-reps"])
def test_reps_reached_mean_equals_all_run_mean_without_unreachable(case, tmp_path):
    """(a) recomputed: the per-rep table's all-run statistics (0.1.0's) equal the new ones."""
    import pandas as pd

    table = tmp_path / "reps.csv"
    res = _route(*ROUTE_ARGS[case], "--table", str(table))
    df = pd.read_csv(table)
    assert (df["status"] == "reached").all() and res["unreachable"] == 0
    for key in STATS:
        x = df[key].to_numpy(dtype=float)  # every run: the 0.1.0 definition
        assert res[key]["mean"] == pytest.approx(x.mean(), rel=1e-12)
        assert res[key]["median"] == pytest.approx(float(pd.Series(x).median()), rel=1e-12)
        assert res[key]["mean"] == PINNED["cli_0.1.0"][case][key]["mean"]


def test_lattice_uniform_independent_reproduces_0_1_0():
    """(b) the 0.1.0 default (two independent patterns) is ``--composition independent``."""
    res = _route(*ROUTE_ARGS["lattice-uniform"], "--composition", "independent")
    assert res.pop("composition") == "independent"
    assert res == PINNED["cli_0.1.0"]["lattice-uniform"]
