"""The sweeps' lattice path gives the rows of the general path (fields and traversals built)."""

from __future__ import annotations

import dataclasses
import warnings
from pathlib import Path

import numpy as np
import pytest

import oopgis as og
from oopgis.errors import HardCoreWarning, NetworkError
from oopgis.experiment import load_design, trial_rng
from oopgis.experiment.sweep import TrialRunner
from oopgis.policies import LatticeRD

DESIGNS = sorted((Path(__file__).parents[1] / "data" / "designs").glob("*.toml"))


def _general(design) -> TrialRunner:
    runner = TrialRunner(design)
    runner._lattice_rd = None  # the general path: realize(), ObstacleField, Traversal
    return runner


@pytest.mark.parametrize("path", DESIGNS, ids=lambda p: p.stem)
def test_every_shipped_design_gives_the_general_rows(path):
    design = load_design(path)
    fast, slow = TrialRunner(design), _general(design)
    # every lattice design with scalar radii takes the path; the radius set does not
    assert (fast._lattice_rd is None) == (design.obstacles.radii is not None)
    total = design.n_cells * design.replications
    for start in np.linspace(0, total - 12, 6).astype(int):
        a = fast.run(int(start), int(start) + 12)
        b = slow.run(int(start), int(start) + 12)
        assert a.drop_columns(["runtime"]).equals(b.drop_columns(["runtime"])), start
        assert min(a.column("runtime").to_pylist()) > 0


def test_options_off_the_path_take_the_general_one():
    base = load_design(DESIGNS[0])
    for change in (
        {"policy": "clairvoyant"},
        {"network": {**base.network, "penalty_mode": "crossing"}},
        {"network": {**base.network, "disambiguate_at": "contact"}},
    ):
        design = dataclasses.replace(base, **change)
        runner = TrialRunner(design)
        assert runner._lattice_rd is None
        assert runner.run(0, 3).num_rows == 3


def test_marks_at_their_mean_match():
    design = load_design(DESIGNS[0])
    design = dataclasses.replace(
        design, obstacles=dataclasses.replace(design.obstacles, marks="mean")
    )
    fast, slow = TrialRunner(design), _general(design)
    assert fast._lattice_rd is not None
    a, b = fast.run(0, 20), slow.run(0, 20)
    assert a.drop_columns(["runtime"]).equals(b.drop_columns(["runtime"]))


def test_lattice_rd_is_the_traversal_of_reset_disambiguation():
    sc = og.paper_scenario()
    rd = LatticeRD(sc.network, sc.source, sc.target, penalty_factor=sc.penalty_factor)
    comp = og.Composition.mixed_single(og.Strauss(60, 6.0, 0.3), n_true=30)
    target = sc.network.xy[sc.target]
    statuses = set()
    for i in range(40):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HardCoreWarning)
            field = og.sample_field(sc.window, comp, trial_rng(7, i), radius=4.0 + i % 3)
        if i % 4 == 0:  # a true disk on the target: the walk ends unreachable
            field = og.ObstacleField(
                centers=np.vstack([field.centers, target]), radius=np.r_[field.radius, 2.0],
                truth=np.r_[field.truth, True], p=np.r_[field.p, 0.4],
                cost=np.r_[field.cost, 5.0],
            )  # fmt: skip
        trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target)
        got = rd(field.centers, field.radius, field.p, field.cost, field.truth)
        want = (trav.status == "reached", trav.length, trav.disambiguation_cost,
                trav.n_disambiguations, trav.replans + 1)  # fmt: skip
        assert got == want
        statuses.add(trav.status)
    assert statuses == {"reached", "unreachable"}  # both outcomes compared


def test_lattice_rd_refuses_other_networks_and_bad_endpoints():
    sc = og.paper_scenario()
    net = og.Network.from_arrays(np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[0, 1]]))
    with pytest.raises(NetworkError, match="lattice"):
        LatticeRD(net, 0, 1)
    with pytest.raises(NetworkError, match="target"):
        LatticeRD(sc.network, sc.source, sc.network.n_nodes)
