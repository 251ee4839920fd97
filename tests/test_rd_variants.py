"""RD variants (penalty per crossing, sensing at the contact point, mean marks) and their study.

The compiled kernel is compared with the pure-Python oracle :func:`oopgis.testing.reference_rd`
for every variant on random small fields; hand-worked corridors pin the formulas; the variant
study is checked against the sweeps it stands for, and :func:`variant_fit` on a synthetic frame.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy.spatial import Delaunay

import oopgis as og
from oopgis.errors import DesignError, InvalidParameterError
from oopgis.experiment import Design, Execution, load_design, read_sweep, run_sweep
from oopgis.experiment.variants import variant_design, variant_study
from oopgis.obstacles import RadiusSet
from oopgis.testing import reference_rd

SEED = 20261218
RTOL = 1e-9
MODES = [
    ("edge", "vertex"),
    ("crossing", "vertex"),
    ("edge", "contact"),
    ("crossing", "contact"),
]


# -- random instances ------------------------------------------------------------------------------
def _instance(index: int) -> dict:
    """Jittered 8-adjacency grid or Delaunay graph with 0-12 disks, some large (k = 0 edges)."""
    rng = np.random.default_rng([SEED, index])
    if rng.random() < 0.75:
        nx_, ny_ = (int(v) for v in rng.integers(5, 11, size=2))
        ii, jj = np.meshgrid(np.arange(nx_), np.arange(ny_), indexing="ij")
        xy = np.stack([ii.ravel(), jj.ravel()], axis=1).astype(float)
        xy += rng.uniform(-0.25, 0.25, size=xy.shape)
        edges = []
        for i in range(nx_):
            for j in range(ny_):
                for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
                    a, b = i + di, j + dj
                    if 0 <= a < nx_ and 0 <= b < ny_:
                        edges.append((i * ny_ + j, a * ny_ + b))
        edges = np.array(edges, dtype=np.int64)
        edges = edges[rng.random(len(edges)) >= rng.uniform(0.0, 0.15)]
    else:
        n = int(rng.integers(15, 60))
        xy = rng.uniform(0.0, math.sqrt(n), size=(n, 2))
        pairs = set()
        for simplex in Delaunay(xy).simplices:
            for a, b in ((0, 1), (1, 2), (0, 2)):
                u, v = int(simplex[a]), int(simplex[b])
                pairs.add((min(u, v), max(u, v)))
        edges = np.array(sorted(pairs), dtype=np.int64)
        flip = rng.random(len(edges)) < 0.5
        edges[flip] = edges[flip][:, ::-1]
    k = int(rng.integers(0, 13))
    lo, hi = xy.min(axis=0) - 0.5, xy.max(axis=0) + 0.5
    p = rng.uniform(0.0, 0.95, size=k)
    p[rng.random(k) < 0.05] = 1.0
    s, t = (int(v) for v in rng.choice(len(xy), size=2, replace=False))
    return {
        "xy": xy,
        "edges": edges,
        "centers": rng.uniform(lo, hi, size=(k, 2)),
        "radii": rng.uniform(0.3, 2.2, size=k),
        "truth": rng.random(k) < rng.uniform(0.1, 0.8),
        "p": p,
        "cost": rng.uniform(0.1, 3.0, size=k),
        "s": s,
        "t": t,
    }


def _fast(inst: dict, **kw):
    net = og.Network.from_arrays(inst["xy"], inst["edges"])
    field = og.ObstacleField(
        centers=inst["centers"].reshape(-1, 2),
        radius=inst["radii"],
        truth=inst["truth"],
        p=inst["p"],
        cost=inst["cost"],
    )
    return og.reset_disambiguation(net, field, inst["s"], inst["t"], **kw)


def _reference(inst: dict, **kw) -> dict:
    disks = (inst["centers"].reshape(-1, 2), inst["radii"], inst["truth"], inst["p"], inst["cost"])
    return reference_rd(inst["xy"], inst["edges"], *disks, inst["s"], inst["t"], **kw)


def _close(a: float, b: float) -> bool:
    return math.isclose(float(a), float(b), rel_tol=RTOL, abs_tol=1e-12)


def _diffs(fast, ref: dict) -> list[str]:
    out = []
    if fast.status != ref["status"]:
        out.append(f"status {fast.status} != {ref['status']}")
    if [int(v) for v in fast.walk] != ref["walk"]:
        out.append(f"walk {fast.walk.tolist()} != {ref['walk']}")
    events = list(zip(fast.event_vertex.tolist(), fast.event_obstacle.tolist(),
                      fast.event_true.tolist(), strict=True))  # fmt: skip
    if events != [e[:3] for e in ref["events"]]:
        out.append(f"events {events} != {[e[:3] for e in ref['events']]}")
    else:
        for i, e in enumerate(ref["events"]):
            if not _close(fast.event_cumulative[i], e[4]):
                out.append(f"event {i} cumulative {fast.event_cumulative[i]} != {e[4]}")
    for key in ("cost", "length", "disambiguation_cost"):
        if not _close(getattr(fast, key), ref[key]):
            out.append(f"{key} {getattr(fast, key)!r} != {ref[key]!r}")
    if fast.replans != ref["replans"]:
        out.append(f"replans {fast.replans} != {ref['replans']}")
    return out


@pytest.mark.parametrize(("penalty_mode", "disambiguate_at"), MODES)
@pytest.mark.parametrize("penalty_factor", [0.5, 1.0])
def test_kernel_matches_the_reference_for_every_variant(penalty_mode, disambiguate_at,
                                                        penalty_factor):  # fmt: skip
    kw = {"penalty_factor": penalty_factor, "penalty_mode": penalty_mode,
          "disambiguate_at": disambiguate_at}  # fmt: skip
    compared = with_events = with_true = 0
    failures = []
    for index in range(400):
        inst = _instance(index)
        ref = _reference(inst, **kw)
        if not ref["unique"]:
            continue
        compared += 1
        with_events += ref["n_disambiguations"] > 0
        with_true += any(e[2] for e in ref["events"])
        diffs = _diffs(_fast(inst, **kw), ref)
        if diffs:
            failures.append(f"instance {index}: " + "; ".join(diffs))
        if compared == 80:
            break
    assert compared == 80
    assert with_events >= 15 and with_true >= 5, (with_events, with_true)
    assert not failures, "\n".join(failures[:5])


def test_the_variants_change_traversals_on_the_random_fields():
    """The oracle comparison above is not vacuous: each variant differs from the default."""
    changed = {m: 0 for m in MODES[1:]}
    for index in range(200):
        inst = _instance(index)
        base = _reference(inst)
        for mode, at in MODES[1:]:
            other = _reference(inst, penalty_mode=mode, disambiguate_at=at)
            changed[(mode, at)] += not _close(other["cost"], base["cost"])
    assert all(v >= 5 for v in changed.values()), changed


# -- hand-checked corridors ------------------------------------------------------------------------
def _corridor(xs, bypass_y: float | None, disk, *, bypass=(0, -1)):
    """Nodes on y = 0 at ``xs`` (a path), a bypass node at (mid, bypass_y) joining two of them."""
    xy = [(float(x), 0.0) for x in xs]
    edges = [(i, i + 1) for i in range(len(xs) - 1)]
    a, b = bypass[0] % len(xs), bypass[1] % len(xs)
    if bypass_y is not None:
        xy.append(((xs[a] + xs[b]) / 2.0, bypass_y))
        edges += [(a, len(xy) - 1), (len(xy) - 1, b)]
    net = og.Network.from_arrays(np.array(xy), np.array(edges))
    cx, cy, r, truth, p, c = disk
    field = og.ObstacleField(np.array([[cx, cy]]), r, np.array([bool(truth)]), p, c)
    return net, field


def _bypass_height(half_span: float, length: float) -> float:
    """Height of the bypass node making the two bypass edges ``length`` long in total."""
    return math.sqrt((length / 2.0) ** 2 - half_span**2)


# A corridor 0..10 (unit edges) and a false disk at (5, 0), r = 1.5, p = 0.25, c = 3:
# q = c/(1-p) = 4. It meets the edges 3-4, 4-5, 5-6, 6-7; nodes 4, 5, 6 lie inside it, so the
# ends outside are k = 1, 0, 0, 1. Edge mode: ½·4·4 = 8 on the straight path (weight 18);
# crossing: ½·(1+0+0+1)·4 = 4 = one q (weight 14). A bypass 0→B→10 of length W ± 0.05 is taken
# exactly when shorter than the straight path's weight W.
@pytest.mark.parametrize(("mode", "weight"), [("edge", 18.0), ("crossing", 14.0)])
def test_corridor_penalty_is_the_formula(mode, weight):
    disk = (5.0, 0.0, 1.5, 0, 0.25, 3.0)
    for eps, straight in ((0.05, True), (-0.05, False)):
        net, f = _corridor(range(11), _bypass_height(5.0, weight + eps), disk)
        tr = og.reset_disambiguation(net, f, 0, 10, penalty_mode=mode)
        if straight:  # senses at 3 (false, pays 3), then walks on: C = 10 + 3
            assert tr.walk.tolist() == list(range(11))
            assert tr.event_vertex.tolist() == [3] and tr.event_true.tolist() == [False]
            assert tr.cost == pytest.approx(13.0, rel=1e-12)
        else:
            assert tr.walk.tolist() == [0, 11, 10] and tr.n_disambiguations == 0
            assert tr.cost == pytest.approx(weight + eps, rel=1e-12)


# One edge 0-1 of length 10 passing through the same disk, both ends outside (k = 2): edge mode
# pays ½·q = 2 (weight 12), crossing 2·½·q = 4 = one q (weight 14).
@pytest.mark.parametrize(("mode", "weight"), [("edge", 12.0), ("crossing", 14.0)])
def test_edge_through_a_disk_pays_one_crossing(mode, weight):
    disk = (5.0, 0.0, 1.5, 0, 0.25, 3.0)
    for eps, straight in ((0.05, True), (-0.05, False)):
        net, f = _corridor([0.0, 10.0], _bypass_height(5.0, weight + eps), disk)
        tr = og.reset_disambiguation(net, f, 0, 1, penalty_mode=mode)
        assert tr.walk.tolist() == ([0, 1] if straight else [0, 2, 1])
        assert tr.cost == pytest.approx(13.0 if straight else weight + eps, rel=1e-12)


# The corridor with the disk true and a bypass 3→B→7 of length 13 (> the straight 3→7 weight
# 4 + 8 = 12, so RD goes straight and senses at 3). The disk's first point on edge 3-4 is
# x = 3.5: δ = 0.5. Vertex: L = 3 + 13 + 3 = 19, C = 22. Contact adds 2δ = 1: C = 23. With the
# disk false both walk 0..10 (C = 13): the contact point adds nothing.
@pytest.mark.parametrize(("truth", "vertex_cost", "contact_cost"), [(1, 22.0, 23.0),
                                                                    (0, 13.0, 13.0)])  # fmt: skip
def test_contact_adds_the_walk_back_only_for_true_disks(truth, vertex_cost, contact_cost):
    net, f = _corridor(range(11), _bypass_height(2.0, 13.0), (5.0, 0.0, 1.5, truth, 0.25, 3.0),
                       bypass=(3, 7))  # fmt: skip
    at_vertex = og.reset_disambiguation(net, f, 0, 10)
    at_contact = og.reset_disambiguation(net, f, 0, 10, disambiguate_at="contact")
    assert at_vertex.cost == pytest.approx(vertex_cost, rel=1e-12)
    assert at_contact.cost == pytest.approx(contact_cost, rel=1e-12)
    assert at_contact.walk.tolist() == at_vertex.walk.tolist()
    assert at_contact.event_cumulative[0] == pytest.approx(3 + 3 + 2 * 0.5 * truth, rel=1e-12)


def test_contact_at_distance_zero_changes_nothing():
    # the source lies in the true disk: δ = 0
    net, f = _corridor(range(11), _bypass_height(2.0, 13.0), (3.5, 0.0, 1.5, 1, 0.25, 3.0),
                       bypass=(3, 7))  # fmt: skip
    a = og.reset_disambiguation(net, f, 3, 10)
    b = og.reset_disambiguation(net, f, 3, 10, disambiguate_at="contact")
    assert a.n_disambiguations == 1 and a.event_true.tolist() == [True]
    assert b.cost == a.cost and b.walk.tolist() == a.walk.tolist()


@pytest.mark.parametrize(
    ("kw", "words"),
    [({"penalty_mode": "once"}, "penalty_mode"), ({"disambiguate_at": 1}, "disambiguate_at")],
)
def test_bad_variant_options(kw, words):
    net = og.lattice(3, 3)
    with pytest.raises(InvalidParameterError, match=words):
        og.reset_disambiguation(net, og.ObstacleField.empty(), 0, 8, **kw)


# -- marks -----------------------------------------------------------------------------------------
def test_mean_marks_keep_the_stream_and_set_the_beta_means():
    sc = og.paper_scenario()
    comp = og.Composition.mixed_single(og.Uniform(40), n_true=15)
    radii = RadiusSet((3.0, 4.5, 6.0), (3.0, 5.0, 7.0))
    sensor = og.SensorModel(true_beta=(6.0, 2.0), false_beta=(2.0, 3.0))
    a = og.sample_field(sc.window, comp, np.random.default_rng(4), radius=radii, sensor=sensor)
    b = og.sample_field(sc.window, comp, np.random.default_rng(4), radius=radii, sensor=sensor,
                        marks="mean")  # fmt: skip
    np.testing.assert_array_equal(a.centers, b.centers)
    np.testing.assert_array_equal(a.truth, b.truth)
    np.testing.assert_array_equal(a.radius, b.radius)  # drawn after the marks
    np.testing.assert_array_equal(a.cost, b.cost)
    assert np.all(b.p[b.truth] == 0.75) and np.all(b.p[~b.truth] == 0.4)
    assert len(np.unique(a.p)) == len(a)
    with pytest.raises(InvalidParameterError, match="marks"):
        og.sample_field(sc.window, comp, np.random.default_rng(4), marks="median")


# -- designs ---------------------------------------------------------------------------------------
def test_default_options_keep_the_fingerprint_and_others_change_it():
    base = load_design("strauss-false")
    data = base.to_dict()
    data["network"].update(penalty_mode="edge", disambiguate_at="vertex")
    data["obstacles"]["marks"] = "sampled"
    same = Design.from_dict(data)
    assert same.fingerprint == base.fingerprint
    assert same.rd_options == {"penalty_mode": "edge", "disambiguate_at": "vertex"}
    seen = {base.fingerprint}
    for table, key, value in (("network", "penalty_mode", "crossing"),
                              ("network", "disambiguate_at", "contact"),
                              ("obstacles", "marks", "mean")):  # fmt: skip
        d = base.to_dict()
        d[table][key] = value
        other = Design.from_dict(d)
        assert other.fingerprint not in seen
        seen.add(other.fingerprint)
        assert Design.from_dict(other.to_dict()).fingerprint == other.fingerprint
        d[table][key] = "bogus"
        with pytest.raises(DesignError, match=f"{table}.{key}"):
            Design.from_dict(d)
    d = base.to_dict()
    d["network"]["penalty_mode"] = "crossing"
    d["policy"] = "optimistic"
    with pytest.raises(DesignError, match="network.penalty_mode.*rd policy"):
        Design.from_dict(d)


def test_policy_other_than_rd_refuses_the_rd_options():
    sc = og.paper_scenario()
    from oopgis.experiment import traverse

    with pytest.raises(InvalidParameterError, match="penalty_mode"):
        traverse(sc, og.ObstacleField.empty(), policy="optimistic", penalty_mode="crossing")


# -- the study -------------------------------------------------------------------------------------
TINY = {"n": [30], "d": [7.0], "gamma": [0.0, 1.0]}
TINY_VARIANTS = {"spec": {}, "crossing": {"penalty_mode": "crossing"},
                 "mean-marks+factor-1": {"marks": "mean", "penalty_factor": 1.0}}  # fmt: skip


def test_study_rows_are_the_sweeps_of_its_designs(tmp_path):
    study = variant_study(variants=TINY_VARIANTS, compositions=["mixed"], grid=TINY, reps=4,
                          seed=7)  # fmt: skip
    f = study.frame
    assert len(f) == 3 * 2
    assert set(f["n_true"]) == {15} and set(f["n_false"]) == {15} and set(f["n"]) == {30}
    for name, opts in TINY_VARIANTS.items():
        design = variant_design(opts, "mixed", grid=TINY, reps=4, seed=7, name=name)
        assert study.manifest["designs"]["mixed"][name] == design.fingerprint
        run_sweep(design, tmp_path / name, execution=Execution(backend="serial"))
        rows = read_sweep(tmp_path / name)
        reached = rows[rows["status"] == "reached"]
        want = reached.groupby("cell")["cost"].agg(["mean", "count"])
        got = f[f["variant"] == name].set_index("cell")
        np.testing.assert_array_equal(got["reached"].to_numpy(), want["count"].to_numpy())
        np.testing.assert_allclose(got["cost_mean"].to_numpy(), want["mean"].to_numpy(),
                                   rtol=1e-12)  # fmt: skip
    # spec's design is the shipped one with only grid, reps and seed replaced
    spec = variant_design({}, "mixed", grid=TINY, reps=4, seed=7)
    shipped = load_design("strauss-mixed").to_dict()
    shipped.update(grid={"n": [30], "d": [7.0], "gamma": [0.0, 1.0]}, replications=4, seed=7)
    assert Design.from_dict(shipped).fingerprint == spec.fingerprint


def test_study_refuses_unknown_options_and_compositions():
    with pytest.raises(InvalidParameterError, match="unknown option 'factor'"):
        variant_study(variants={"x": {"factor": 1}}, grid=TINY, reps=1)
    with pytest.raises(InvalidParameterError, match="compositions"):
        variant_study(compositions=["both"], grid=TINY, reps=1)


def test_variant_fit_on_a_synthetic_frame():
    from oopgis.reproduction.paper import PAPER_MODELS
    from oopgis.reproduction.variants import variant_fit

    cells = pd.DataFrame(
        [(n, d, g) for n in (20, 100) for d in (1.0, 7.0) for g in (0.0, 1.0)],
        columns=["count", "d", "gamma"],
    )
    parts, off_rel = [], []
    for comp in ("false", "true"):
        c = cells.assign(
            composition=comp,
            n=cells["count"],
            n_false=cells["count"] if comp == "false" else 0,
            n_true=cells["count"] if comp == "true" else 0,
        )
        c["n_F"], c["n_T"] = c["n_false"], c["n_true"]
        paper = PAPER_MODELS[f"strauss-{comp}"].predict(c)  # the equations, not a copy
        shift = np.where(c["d"] > 5, 2.0, -2.0)
        parts += [c.assign(variant="exact", cost_mean=paper),
                  c.assign(variant="ten-up", cost_mean=1.1 * paper),
                  c.assign(variant="off", cost_mean=paper + shift)]  # fmt: skip
        off_rel.append(shift / paper)
    frame = pd.concat(parts, ignore_index=True)
    frame.loc[len(frame)] = frame.iloc[0].copy()
    frame.loc[len(frame) - 1, ["variant", "cost_mean"]] = ["exact", np.nan]  # no reached run
    fit = variant_fit(frame).set_index(["variant", "composition"])
    assert fit.loc[("exact", "all"), "rmse"] == pytest.approx(0.0, abs=1e-9)
    assert fit.loc[("exact", "all"), "cells"] == 16  # the NaN cell is left out
    assert fit.loc[("ten-up", "false"), "mean_rel_error"] == pytest.approx(0.1, rel=1e-9)
    assert fit.loc[("off", "true"), "rmse"] == pytest.approx(2.0, rel=1e-9)
    assert fit.loc[("off", "all"), "mean_rel_error"] == pytest.approx(
        np.concatenate(off_rel).mean(), rel=1e-9
    )
    best = fit["best"].groupby(level="composition").apply(lambda s: s[s].index[0][0])
    assert best.to_dict() == {"all": "exact", "false": "exact", "true": "exact"}
    with pytest.raises(og.errors.AnalysisError, match="cost_mean"):
        variant_fit(frame.drop(columns=["cost_mean"]))


# -- oopgis route ----------------------------------------------------------------------------------
def test_route_flags_run_the_variant_and_are_recorded(capsys, tmp_path):
    import json

    import pyogrio

    from oopgis.cli import main
    from oopgis.experiment import trial_rng

    out = tmp_path / "run.gpkg"
    flags = ["--penalty-mode", "crossing", "--disambiguate-at", "contact", "--marks", "mean"]
    assert main(["route", "--json", "--seed", "11", "--n", "80", *flags, "--out", str(out)]) == 0
    res = json.loads(capsys.readouterr().out)
    assert (res.pop("penalty_mode"), res.pop("disambiguate_at"), res.pop("marks")) == (
        "crossing", "contact", "mean")  # fmt: skip
    sc = og.paper_scenario()
    comp = og.Composition.mixed_single(og.Uniform(80), n_true=40)
    field = og.sample_field(sc.window, comp, trial_rng(11, 0), marks="mean")
    trav = og.reset_disambiguation(sc.network, field, sc.source, sc.target,
                                   penalty_mode="crossing", disambiguate_at="contact")  # fmt: skip
    res.pop("composition")
    assert res == trav.summary()
    run_table = pyogrio.read_dataframe(out, layer="run")
    row = run_table.iloc[0]
    assert (row["penalty_mode"], row["disambiguate_at"], row["marks"]) == (
        "crossing", "contact", "mean")  # fmt: skip
    # the defaults leave the JSON as it was
    assert main(["route", "--json", "--seed", "11"]) == 0
    assert not {"penalty_mode", "disambiguate_at", "marks"} & set(
        json.loads(capsys.readouterr().out)
    )


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--penalty-mode", "once"], "invalid choice: 'once'"),
        (["--disambiguate-at", "edge"], "invalid choice: 'edge'"),
        (["--marks", "median"], "invalid choice: 'median'"),
        (["--policy", "optimistic", "--disambiguate-at", "contact"], "option of --policy rd"),
    ],
)
def test_route_bad_variant_flags_one_line(capsys, argv, words):
    from oopgis.cli import main

    assert main(["route", *argv]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oopgis: error:") and words in lines[0]
