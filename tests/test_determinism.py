"""Determinism: a seed reproduces fields and traversals bit for bit, in this and another process.

The same script body runs in-process and in a fresh interpreter (``sys.executable``); both
print a JSON summary with SHA-256 hashes of every array and ``float.hex`` of every cost, which
must be identical.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import oopgis as og

SCRIPT = textwrap.dedent(
    """
    import hashlib, json
    import numpy as np
    import oopgis as og

    def digest(a):
        a = np.ascontiguousarray(a)
        head = f"{a.dtype}{a.shape}".encode()
        return hashlib.sha256(head + a.tobytes()).hexdigest()

    def summary(seeds):
        sc = og.paper_scenario()
        out = []
        for seed in seeds:
            rng = np.random.default_rng(seed)
            comp = og.Composition.independent(og.Uniform(30), og.Poisson.with_mean(70, sc.window))
            f = og.sample_field(sc.window, comp, rng, radius=sc.radius, cost=sc.cost)
            single = og.sample_field(
                sc.window, og.Composition.mixed_single(50, n_true=20), rng
            )
            row = {
                "seed": seed,
                "k": len(f),
                "centers": digest(f.centers),
                "p": digest(f.p),
                "truth": digest(f.truth),
                "single": digest(np.concatenate([single.centers.ravel(), single.p, single.truth])),
                "incidence": digest(og.incidence(sc.network, f).pairs()),
            }
            for name, policy in (
                ("rd", og.reset_disambiguation),
                ("optimistic", og.optimistic),
                ("clairvoyant", og.clairvoyant),
            ):
                tr = policy(sc.network, f, sc.source, sc.target)
                row[name] = {
                    "status": tr.status,
                    "cost": float(tr.cost).hex(),
                    "length": float(tr.length).hex(),
                    "n_dis": tr.n_disambiguations,
                    "replans": tr.replans,
                    "walk": digest(tr.walk),
                    "legs": digest(tr.leg_starts),
                    "events": digest(np.concatenate([
                        tr.event_step, tr.event_vertex, tr.event_obstacle,
                        tr.event_true.astype(np.int64),
                    ])),
                    "event_costs": digest(np.concatenate([tr.event_cost, tr.event_cumulative])),
                }
            out.append(row)
        return out
    """
)
SEEDS = [0, 1, 2024, 987654321]


def _summary(seeds):
    namespace: dict = {}
    exec(compile(SCRIPT, "<determinism script>", "exec"), namespace)
    return namespace["summary"](seeds)


def test_same_seed_same_arrays_in_process():
    sc = og.paper_scenario()
    comp = og.Composition.independent(30, 70)
    a = og.sample_field(sc.window, comp, np.random.default_rng(42))
    b = og.sample_field(sc.window, comp, np.random.default_rng(42))
    for name in ("centers", "radius", "truth", "p", "cost"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.tobytes() == y.tobytes(), name
    ta = og.reset_disambiguation(sc.network, a, sc.source, sc.target)
    tb = og.reset_disambiguation(sc.network, b, sc.source, sc.target)
    for name in ("walk", "leg_starts", "event_step", "event_vertex", "event_obstacle",
                 "event_true", "event_cost", "event_cumulative"):  # fmt: skip
        x, y = getattr(ta, name), getattr(tb, name)
        assert x.dtype == y.dtype and x.tobytes() == y.tobytes(), name
    assert ta.summary() == tb.summary()
    assert float(ta.cost).hex() == float(tb.cost).hex()
    # a different seed gives a different field (the comparison above has power)
    c = og.sample_field(sc.window, comp, np.random.default_rng(43))
    assert a.centers.tobytes() != c.centers.tobytes()


def test_repeated_traversals_do_not_share_state():
    """Running other instances in between must not change a traversal (no leaked caches)."""
    sc = og.paper_scenario()
    fields = [
        og.sample_field(sc.window, og.Composition.independent(40, 60), np.random.default_rng(s))
        for s in range(3)
    ]
    first = [og.reset_disambiguation(sc.network, f, sc.source, sc.target) for f in fields]
    again = [og.reset_disambiguation(sc.network, f, sc.source, sc.target) for f in fields[::-1]]
    for x, y in zip(first, again[::-1], strict=True):
        assert x.walk.tobytes() == y.walk.tobytes()
        assert x.event_obstacle.tobytes() == y.event_obstacle.tobytes()
        assert float(x.cost).hex() == float(y.cost).hex()


def test_same_summary_in_another_process():
    here = _summary(SEEDS)
    assert here == _summary(SEEDS)  # and twice in-process
    code = SCRIPT + f"\nprint(json.dumps(summary({SEEDS!r})))\n"
    env = dict(os.environ, PYTHONHASHSEED="12345")  # a different hash seed must not matter
    proc = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=Path(__file__).resolve().parents[1],
        env=env,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    there = json.loads(proc.stdout.strip().splitlines()[-1])
    assert there == json.loads(json.dumps(here))
    # the instances are not trivial: some disambiguate, and seeds differ
    assert any(row["rd"]["n_dis"] > 0 for row in here)
    assert len({row["centers"] for row in here}) == len(SEEDS)


# -- trial_rng: numpy's SeedSequence, computed compiled -------------------------------------------
def test_trial_rng_is_numpys_seed_sequence_draw_for_draw():
    """The compiled seeding gives numpy's own state words and streams (numpy is the oracle)."""
    from oopgis.experiment.trials import TrialSeed, trial_rng

    meta = np.random.default_rng(20261218)
    for i in range(600):
        # small and 64-bit roots; keys from none to five words, some beyond 32 bits
        seed = int(meta.integers(0, 2**63)) if i % 3 else int(meta.integers(0, 2**20))
        high = 2**40 if i % 5 == 0 else 10**6
        key = tuple(int(k) for k in meta.integers(0, high, size=int(meta.integers(0, 6))))
        ss = np.random.SeedSequence(seed, spawn_key=key)
        fast = TrialSeed(seed, key)
        for n_words, dtype in ((4, np.uint64), (7, np.uint32), (1, "u8"), (3, np.dtype("u4"))):
            assert np.array_equal(
                fast.generate_state(n_words, dtype), ss.generate_state(n_words, dtype)
            )
        want = np.random.default_rng(ss)
        got = trial_rng(seed, *key)
        assert np.array_equal(got.random(4), want.random(4))
        assert np.array_equal(got.beta(6.0, 2.0, size=3), want.beta(6.0, 2.0, size=3))
    # children are the SeedSequence's, counted as it counts them
    got, want = (
        trial_rng(7, 1, 2),
        np.random.default_rng(np.random.SeedSequence(7, spawn_key=(1, 2))),
    )
    for _ in range(2):
        for a, b in zip(got.spawn(2), want.spawn(2), strict=True):
            assert np.array_equal(a.random(3), b.random(3))
    # numpy integers and zero-width keys take numpy's path; bad keys get numpy's error
    assert (
        trial_rng(np.int64(5), np.int64(3)).random()
        == np.random.default_rng(np.random.SeedSequence(5, spawn_key=(3,))).random()
    )
    with pytest.raises(ValueError):
        trial_rng(5, -1)
    with pytest.raises(ValueError):
        TrialSeed(5, (1,)).generate_state(2, np.float64)


# -- OpenStreetMap attributes: one order whatever the hash seed ------------------------------------
EDGES = """
import json, sys
import oopgis as og
from oopgis.sources.osm import network_from_osm_file
net = network_from_osm_file(sys.argv[1], engine=sys.argv[2])
rows = net.edge_data.to_dict("records")
print(json.dumps([r for r in rows if any(isinstance(v, list) for v in r.values())], default=str))
"""


@pytest.mark.parametrize("engine", ["osmium", "osmnx"])
def test_merged_osm_attributes_do_not_depend_on_the_hash_seed(engine):
    """osmnx merges a simplified edge's values as list(set(...)): text order is per process."""
    path = Path(__file__).resolve().parents[1] / "data" / "osm" / "aguascalientes.osm.pbf"
    runs = []
    for seed in ("1", "2", "3"):
        proc = subprocess.run([sys.executable, "-c", EDGES, str(path), engine],
                              capture_output=True, text=True, timeout=300, check=False,
                              env=dict(os.environ, PYTHONHASHSEED=seed))  # fmt: skip
        assert proc.returncode == 0, proc.stderr[-2000:]
        runs.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    merged = runs[0]
    assert any(isinstance(r.get("highway"), list) for r in merged)  # merged text values exist
    assert runs[1] == merged and runs[2] == merged
