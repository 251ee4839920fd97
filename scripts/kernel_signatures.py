"""Regenerate ``oopgis/_kernels/signatures.json``: the kernel types the library's calls compile.

Runs the library's workloads under numba's JIT (``OOPGIS_KERNELS=jit``): routes on the paper's
lattice with each pattern and policy, the shipped scenarios (a street network, a line layer, a
raster, directed travel times), a short sweep and incidence on each network kind, and writes,
per entry point, every signature numba compiled. The ahead-of-time build compiles exactly
these (``setup.py``); a call with other types still works, through the JIT.

    python scripts/kernel_signatures.py            # writes oopgis/_kernels/signatures.json
    python scripts/kernel_signatures.py --check    # exit 1 if the file is not what a run gives
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import sys
import tempfile
from pathlib import Path

os.environ["OOPGIS_KERNELS"] = "jit"

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "oopgis" / "_kernels" / "signatures.json"

DATA = ROOT / "data"
_OSM = str(DATA / "osm" / "aguascalientes.osm.pbf")

#: CLI runs whose kernels the build covers (each a list of ``oopgis`` arguments).
COMMANDS = [
    ["route", "--json"],
    ["route", "--json", "--reps", "3"],
    ["route", "--json", "--pattern", "strauss", "--d", "7", "--gamma", "0"],
    ["route", "--json", "--pattern", "strauss", "--d", "9", "--gamma", "0.5", "--reps", "2"],
    ["route", "--json", "--pattern", "matern", "--kappa", "5", "--r0", "8"],
    ["route", "--json", "--n", "40", "--true-share", "0.3"],
    ["route", "--json", "--policy", "optimistic"],
    ["route", "--json", "--policy", "clairvoyant"],
    ["route", "--json", "--penalty-mode", "crossing"],
    ["route", "--json", "--disambiguate-at", "contact"],
    ["route", "--json", "--scenario", "aguascalientes"],
    ["route", "--json", "--scenario", "aguascalientes", "--reps", "3"],
    ["route", "--json", "--scenario", "mobile_bay_minefield"],
    ["route", "--json", "--osm-file", _OSM, "--radius", "40", "--cost", "60"],
    ["route", "--json", "--osm-file", _OSM, "--directed", "--radius", "40", "--cost", "60"],
    ["route", "--json", "--osm-file", _OSM, "--radius", "40", "--cost", "60", "--penalty-mode",
     "crossing", "--disambiguate-at", "contact"],
    ["compare", "--json", "--pattern", "uniform", "--pattern", "strauss d=7 gamma=0", "--reps",
     "2"],
    ["sample", "--json", "--pattern", "strauss", "--d", "7", "--gamma", "0", "--out", "s.gpkg"],
]  # fmt: skip


#: Small sweeps (the per-trial lattice path of ``oopgis sweep``), written into the run's folder.
DESIGNS = {
    "strauss.toml": """name = "kernels-strauss"
pattern = "strauss"
composition = "mixed"
mode = "single"
replications = 2
seed = 1
[grid]
n = [20, 100]
d = [7.0]
gamma = [0.0, 0.5]
true_share = [0.5]
""",
    "matern.toml": """name = "kernels-matern"
pattern = "matern"
composition = "false"
replications = 2
seed = 1
[grid]
kappa = [4]
r0 = [5.0]
[parameters]
mu = 10
""",
}


def _run(argv: list[str]) -> None:
    from oopgis.cli import main

    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        try:
            main(argv)
        except SystemExit as exc:
            if exc.code not in (0, None):
                msg = f"oopgis {' '.join(argv)} exited {exc.code}"
                raise RuntimeError(msg) from None


def _library_calls() -> None:
    """Direct API calls: incidence by every method, with entry distances, on each network kind."""
    import oopgis
    from oopgis.incidence import incidence

    for name in (None, "aguascalientes", "mobile_bay_minefield"):
        if name is None:
            comp = oopgis.Composition.mixed_single(oopgis.Uniform(100), n_true=50)
            result = oopgis.run(oopgis.paper_scenario(), comp, seed=1)
        else:
            result = oopgis.run(name, seed=1)
        network, field = result.scenario.network, result.field
        methods = ("auto", "grid", "strtree") + (("lattice",) if name is None else ())
        for method in methods:
            try:
                inc = incidence(network, field, method=method)
            except oopgis.errors.InvalidParameterError:
                continue  # e.g. the grid scan on curved street edges
            inc.entry_distances(network, field)


def collect() -> dict:
    """Run the workloads and return the ``signatures.json`` document.

    Only the types of calls from Python count (each :class:`oopgis._kernels.Kernel` call is
    typed as numba types it): a kernel called from another kernel is compiled into it, and
    what numba's cache holds does not change the result.
    """
    import numba

    from oopgis._kernels import ENTRIES, Kernel
    from oopgis._kernels.build import describe

    seen: dict[str, set] = {name: set() for name in ENTRIES}
    call = Kernel.__call__

    def typed_call(self, *args):
        seen[self.name].add(tuple(numba.typeof(a) for a in args))
        return call(self, *args)

    Kernel.__call__ = typed_call  # type: ignore[method-assign]
    with tempfile.TemporaryDirectory() as tmp:
        cwd = os.getcwd()
        os.chdir(tmp)
        try:
            for argv in COMMANDS:
                _run(argv)
            for name, text in DESIGNS.items():
                Path(name).write_text(text, encoding="utf-8")
                _run(["sweep", name, "--out", name + ".store", "--backend", "serial"])
            _library_calls()
        finally:
            os.chdir(cwd)
            Kernel.__call__ = call  # type: ignore[method-assign]
    entries = {}
    for name in ENTRIES:
        k = Kernel(name)
        variants = []
        for sig in seen[name]:
            cres = k.jit.overloads[sig]
            variants.append({
                "args": [describe(t) for t in sig],
                "return": describe(cres.signature.return_type),
            })  # fmt: skip
        variants.sort(key=json.dumps)
        if variants:
            entries[name] = variants
    return {"format": 1, "entries": entries}


def _dumps(doc: dict) -> str:
    """Return the document with one line per signature (readable diffs when a type changes)."""
    lines = ['{"format": ' + str(doc["format"]) + ', "entries": {']
    names = list(doc["entries"])
    for i, name in enumerate(names):
        lines.append(f"  {json.dumps(name)}: [")
        variants = doc["entries"][name]
        for j, v in enumerate(variants):
            lines.append("    " + json.dumps(v) + ("," if j < len(variants) - 1 else ""))
        lines.append("  ]" + ("," if i < len(names) - 1 else ""))
    lines.append("}}")
    return "\n".join(lines) + "\n"


def main() -> int:
    """Write (or with ``--check`` compare) ``signatures.json``; return the exit code."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, do not write")
    args = parser.parse_args()
    doc = collect()
    text = _dumps(doc)
    if args.check:
        same = OUT.read_text(encoding="utf-8") == text
        print("signatures.json is up to date" if same else "signatures.json differs from a run")
        return 0 if same else 1
    OUT.write_text(text, encoding="utf-8")
    n = sum(len(v) for v in doc["entries"].values())
    print(f"wrote {OUT.relative_to(ROOT)}: {len(doc['entries'])} entry points, {n} signatures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
