"""The ahead-of-time kernel build: in use, the same results as numba's JIT, safe fallbacks.

Every entry point is called with the very arguments the library passes on real workloads (the
paper's lattice with each pattern, a street network, a raster, a sweep), once through the
ahead-of-time module and once through numba, and the outputs must be identical to the bit.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import oopgis
from oopgis import _kernels
from oopgis._kernels import ENTRIES, Kernel, aot_status, kernel, load_signatures
from oopgis.experiment import trial_rng

pytestmark = pytest.mark.skipif(
    os.environ.get("OOPGIS_KERNELS", "").lower() == "jit", reason="the build is turned off"
)


def test_the_build_is_in_use():
    # an install that could not build the module would still work, slowly: CI must not
    assert aot_status() == "in use"
    sigs = load_signatures()
    assert set(sigs) <= set(ENTRIES)
    assert {"rd_lattice", "rd_kernel", "strauss_kernel", "seed_state"} <= set(sigs)


def _snapshot(value):
    """A copy with the same numba type (deepcopy would make a readonly array writable)."""
    if isinstance(value, tuple):
        return tuple(_snapshot(v) for v in value)
    if isinstance(value, np.ndarray):
        out = value.copy(order="K")
        out.flags.writeable = value.flags.writeable
        return out
    return value


def _record(monkeypatch) -> dict[str, list[tuple]]:
    """Record the arguments of every kernel call (copies: kernels fill buffers)."""
    calls: dict[str, list[tuple]] = {}
    original = Kernel.__call__

    def call(self, *args):
        seen = calls.setdefault(self.name, [])
        if len(seen) < 2:
            seen.append(_snapshot(args))
        return original(self, *args)

    monkeypatch.setattr(Kernel, "__call__", call)
    return calls


def _same(a, b) -> bool:
    if isinstance(a, tuple):
        return isinstance(b, tuple) and len(a) == len(b) and all(map(_same, a, b))
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b, equal_nan=True)
    return type(a) is type(b) and (a == b or (a != a and b != b))


def _workloads() -> None:
    lattice = oopgis.paper_scenario()
    for comp in (
        oopgis.Composition.mixed_single(oopgis.Uniform(100), n_true=50),
        oopgis.Composition.mixed_single(oopgis.Strauss(100, 7, 0.0), n_true=50),
        oopgis.Composition.mixed_single(oopgis.Strauss(300, 3, 0.5), n_true=150),
    ):
        for policy in ("rd", "optimistic", "clairvoyant"):
            oopgis.run(lattice, comp, seed=3, policy=policy)
        oopgis.run(lattice, comp, seed=3, penalty_mode="crossing", disambiguate_at="contact")
    oopgis.run("aguascalientes", seed=2)
    oopgis.run("aguascalientes", seed=2, penalty_mode="crossing")
    oopgis.run("mobile_bay_minefield", seed=2)


def test_every_entry_point_gives_what_numba_gives(monkeypatch):
    calls = _record(monkeypatch)
    _workloads()
    from oopgis.policies import LatticeRD

    net = oopgis.paper_scenario()
    rd = LatticeRD(net.network, net.source, net.target)
    rng = np.random.default_rng(1)
    k = 60
    rd(rng.uniform(10, 90, (k, 2)), np.full(k, 4.5), rng.uniform(0, 1, k), np.full(k, 5.0),
       rng.uniform(size=k) < 0.5)  # fmt: skip
    trial_rng(5, 1, 2)
    assert {"rd_lattice", "rd_lattice_summary", "rd_kernel", "strauss_kernel", "seed_state",
            "lattice_capacity"} <= set(calls)  # fmt: skip
    monkeypatch.undo()
    sigs = load_signatures()
    compared = 0
    for name, arg_lists in calls.items():
        k = kernel(name)
        variants = k._variants if k._variants is not None else k._load()
        for args in arg_lists:
            matched = [fn for fn, matches in variants if matches(args)]
            if name in sigs:  # a listed entry point takes the library's calls ahead of time
                assert matched, f"{name}: the library's call has types the build lacks"
            for fn in matched:
                aot = fn(*_snapshot(args))
                jit = k.jit(*_snapshot(args))
                assert _same(aot, jit), name
                compared += 1
    assert compared >= 12


def test_other_types_go_to_numba_not_to_a_crash():
    # the build has uint64 entropy; uint32 (or a Python list) must not reach the machine code
    seed = kernel("seed_state")
    words = np.array([7, 1, 2], dtype=np.uint64)
    expected = seed(words, 4)
    assert np.array_equal(seed(words.astype(np.uint32), 4), expected)
    ro = words.copy()
    ro.flags.writeable = False  # the build writes nowhere here, but was built for writeable
    assert np.array_equal(seed(ro, 4), expected)
    from numba.core.errors import TypingError

    with pytest.raises(TypingError):  # numba's own refusal, not a segfault
        seed("not an array", 4)


def test_a_stale_build_is_not_used(monkeypatch):
    monkeypatch.setattr(_kernels, "_AOT", None)
    monkeypatch.setattr(_kernels, "source_digest", lambda: -1)
    assert "other kernel sources" in aot_status()
    monkeypatch.setattr(_kernels, "_AOT", None)
    monkeypatch.setenv("OOPGIS_KERNELS", "jit")
    assert "turned off" in aot_status()


def test_a_route_imports_no_numba_nor_networkx():
    code = (
        "import sys, json\n"
        "from oopgis.cli import main\n"
        "try:\n    main(['route', '--json'])\nexcept SystemExit:\n    pass\n"
        "print(json.dumps([m in sys.modules for m in ('numba', 'networkx')]), file=sys.stderr)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    # no compiler, and no graph library: the lattice route needs neither
    assert json.loads(out.stderr.strip().splitlines()[-1]) == [False, False]
    assert json.loads(out.stdout)["status"] == "reached"


def test_a_pickled_scenario_still_runs_the_build():
    # a worker receives the scenario pickled, its read-only arrays writeable again: the build
    # (made for read-only ones) must still take them, or every worker would compile
    code = (
        "import json, pickle, sys\n"
        "import oopgis as og\n"
        "case = pickle.loads(pickle.dumps(og.load_scenario('aguascalientes')))\n"
        "lat = pickle.loads(pickle.dumps(og.paper_scenario()))\n"
        "comp = og.Composition.mixed_single(og.Strauss(50, 7, 0.0), n_true=25)\n"
        "costs = [og.run(case.scenario, case.composition('regular'), seed=1).cost,\n"
        "         og.run(lat, comp, seed=1).cost]\n"
        "print(json.dumps(['numba' in sys.modules, costs]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    numba_loaded, costs = json.loads(out.stdout.strip().splitlines()[-1])
    assert numba_loaded is False
    assert all(c > 0 for c in costs)
