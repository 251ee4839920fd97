"""The compiled kernels, reached by name: the install's ahead-of-time build, else numba's JIT.

The kernels are written once, in numba (:mod:`.astar`, :mod:`.incidence`, :mod:`.rd`,
:mod:`.seed`, :mod:`.strauss`). Building the package compiles the entry points the library
calls from Python, for exactly the argument types listed in ``signatures.json``, into the
extension module ``oopgis._kernels._aot`` (numba's ``pycc``; see :mod:`.build`). A call then
runs that machine code without importing numba or compiling anything, on a fresh install, a
fresh process-pool or Dask worker and a read-only install alike. Arguments of any other type
(or an install without the extension, or one whose kernel sources changed after it was built)
go to the numba dispatcher, which compiles on first use and caches on disk as before; the
result is the same either way (``tests/test_kernels_aot.py``).

``OOPGIS_KERNELS=jit`` in the environment turns the ahead-of-time build off for the process.
"""

from __future__ import annotations

import hashlib
import importlib
import inspect
import json
import os
from collections.abc import Callable
from importlib import resources
from typing import Any

import numpy as np

from .._interrupt import watch_compiling

__all__ = [
    "BRUTE_MAX",
    "ENTRIES",
    "Kernel",
    "aot_status",
    "cpu_digest",
    "kernel",
    "load_signatures",
    "source_digest",
]

#: Strauss: up to this many points, neighbour counts scan all points (vectorised, branch-free);
#: above it, cell lists (the caller passes ``n <= BRUTE_MAX`` to the kernels).
BRUTE_MAX = 256

#: The entry points called from Python: name -> (module of this package, function).
ENTRIES: dict[str, tuple[str, str]] = {
    "seed_state": ("seed", "_seed_state"),
    "assemble": ("incidence", "_assemble"),
    "entry_distance": ("incidence", "entry_distance"),
    "grid_incidence": ("incidence", "grid_incidence"),
    "lattice_capacity": ("incidence", "lattice_capacity"),
    "lattice_incidence": ("incidence", "lattice_incidence"),
    "lattice_pairs": ("incidence", "lattice_pairs"),
    "polyline_hits": ("incidence", "_polyline_hits"),
    "rd_lattice": ("rd", "_rd_lattice"),
    "rd_lattice_summary": ("rd", "_rd_lattice_summary"),
    "rd_grid": ("rd", "_rd_grid"),
    "rd_kernel": ("rd", "_rd_kernel"),
    "strauss_kernel": ("strauss", "strauss_kernel"),
    "strauss_lines_kernel": ("strauss", "strauss_lines_kernel"),
}

#: The kernel sources; the digest over them and the signatures ties a build to its sources.
SOURCES = ("astar.py", "incidence.py", "rd.py", "seed.py", "strauss.py", "signatures.json")

_SCALARS: dict[str, tuple[type, ...]] = {
    "int64": (int, np.int64),
    "int32": (np.int32,),
    "uint64": (np.uint64,),
    "float64": (float, np.float64),
    "bool": (bool, np.bool_),
}


def source_digest() -> int:
    """Return the 63-bit digest of the kernel sources and signatures this install holds."""
    h = hashlib.sha256()
    for name in SOURCES:
        h.update(name.encode())
        h.update(resources.files(__name__).joinpath(name).read_bytes())
    return int.from_bytes(h.digest()[:8], "little") >> 1


def cpu_digest() -> int:
    """Return a 63-bit digest of this machine's CPU (its model and instruction-set flags).

    A module built for the host CPU records it; another CPU may lack an instruction it uses,
    so the module is then left aside. Linux's ``/proc/cpuinfo`` where it exists (no import),
    else LLVM's description of the host.
    """
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as fh:
            lines = [ln for ln in fh if ln.startswith(("model name", "flags"))]
        text = "".join(sorted(set(lines)))
    except OSError:
        text = ""
    if not text:
        import llvmlite.binding as llvm

        text = llvm.get_host_cpu_name() + llvm.get_host_cpu_features().flatten()
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "little") >> 1


def load_signatures() -> dict[str, list[dict[str, Any]]]:
    """Return ``signatures.json``: per entry point, the argument and return types built."""
    text = resources.files(__name__).joinpath("signatures.json").read_text(encoding="utf-8")
    return json.loads(text)["entries"]


def _layout(a: np.ndarray) -> str:
    # numba's typeof: C if C-contiguous, else F if Fortran-contiguous, else A
    return "C" if a.flags.c_contiguous else ("F" if a.flags.f_contiguous else "A")


def _check(spec: list) -> Callable[[Any], bool]:
    """Return a test that a value has exactly the numba type ``spec`` stands for."""
    if spec[0] == "array":
        _, dtype, ndim, layout, readonly = spec
        dt = np.dtype(dtype)

        # code built for a read-only array only reads it, so a writeable one may go there
        # too (a pickled array comes back writeable); never a read-only one where the code
        # was built to write
        def array(v: Any) -> bool:
            return (
                type(v) is np.ndarray
                and v.dtype == dt
                and v.ndim == ndim
                and (readonly or v.flags.writeable)
                and _layout(v) == layout
            )

        return array
    if spec[0] == "tuple":
        return _items([_check(x) for x in spec[1]])
    kinds = _SCALARS[spec[1]]
    return lambda v: type(v) in kinds


def _items(checks: list[Callable[[Any], bool]]) -> Callable[[Any], bool]:
    n = len(checks)

    def items(values: Any) -> bool:
        if type(values) is not tuple or len(values) != n:
            return False
        return all(c(v) for c, v in zip(checks, values, strict=True))

    return items


def _matcher(args: list[Any]) -> Callable[[tuple], bool]:
    """Return a test that a call's arguments have exactly these numba types (typeof's rules)."""
    return _items([_check(a) for a in args])


_AOT: Any = None  # the extension module once looked for; False when absent or stale
_WHY = "not looked for yet"


def _aot_module() -> Any:
    global _AOT, _WHY
    if _AOT is None:
        _AOT = False
        if os.environ.get("OOPGIS_KERNELS", "").strip().lower() == "jit":
            _WHY = "turned off (OOPGIS_KERNELS=jit)"
        else:
            try:
                mod = importlib.import_module(f"{__name__}._aot")
            except ImportError:
                _WHY = "not built in this install (numba compiles on first use)"
            else:
                if mod.source_digest() != source_digest():
                    _WHY = "built from other kernel sources (rebuild: pip install -e .)"
                elif mod.cpu_digest() not in (0, cpu_digest()):
                    _WHY = "built for another CPU (numba compiles on first use)"
                else:
                    _AOT, _WHY = mod, "in use"
    return _AOT


def aot_status() -> str:
    """Say whether calls use the ahead-of-time build, and if not why (for ``--version``/docs)."""
    _aot_module()
    return _WHY


class Kernel:
    """One entry point: the ahead-of-time variant whose types match a call, else numba's.

    Parameters
    ----------
    name : str
        A key of :data:`ENTRIES`.
    """

    __slots__ = ("_jit", "_variants", "name")

    def __init__(self, name: str) -> None:
        self.name = name
        self._variants: list[tuple[Callable, Callable[[tuple], bool]]] | None = None
        self._jit: Callable | None = None

    def _load(self) -> list[tuple[Callable, Callable[[tuple], bool]]]:
        variants = []
        mod = _aot_module()
        if mod:
            for i, sig in enumerate(load_signatures().get(self.name, [])):
                variants.append((getattr(mod, f"{self.name}__{i}"), _matcher(sig["args"])))
        self._variants = variants
        return variants

    @property
    def jit(self) -> Callable:
        """The numba dispatcher (imports numba and the kernel's module on first use)."""
        if self._jit is None:
            # Ctrl-C during the compilation that may follow stops at numba's next step
            watch_compiling()
            module, attr = ENTRIES[self.name]
            self._jit = getattr(importlib.import_module(f"{__name__}.{module}"), attr)
        return self._jit

    def __call__(self, *args: Any) -> Any:
        variants = self._variants if self._variants is not None else self._load()
        for fn, matches in variants:
            if matches(args):
                return fn(*args)
        return self.jit(*args)

    def __repr__(self) -> str:
        return f"<oopgis kernel {self.name}>"

    # help() and the API pages show the kernel's own docstring and parameters (numba is
    # imported for them: they are read by people, never on a run's path)
    @property
    def __doc__(self) -> str | None:  # type: ignore[override]  # noqa: D105
        return self.jit.__doc__

    @property
    def __signature__(self) -> inspect.Signature:  # noqa: D105
        dispatcher: Any = self.jit
        return inspect.signature(dispatcher.py_func)


_KERNELS: dict[str, Kernel] = {}


def kernel(name: str) -> Kernel:
    """Return the entry point ``name`` (one shared object per name)."""
    k = _KERNELS.get(name)
    if k is None:
        if name not in ENTRIES:
            msg = f"no compiled kernel named {name!r}"
            raise KeyError(msg)
        k = _KERNELS[name] = Kernel(name)
    return k
