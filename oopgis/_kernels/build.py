"""Ahead-of-time build of the kernels (numba ``pycc``), run by ``setup.py`` and the signature tool.

Not imported at run time: it needs numba's compiler and a C compiler. ``signatures.json`` lists,
per entry point of :data:`oopgis._kernels.ENTRIES`, the argument and return types to build
(exactly those numba's JIT compiles for the library's calls, so the machine code is the same);
``python scripts/kernel_signatures.py`` regenerates it from a run of the library's workloads.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, cast

from . import ENTRIES, cpu_digest, kernel, load_signatures, source_digest

__all__ = ["compile_kernels", "describe", "numba_type", "reuse_built"]


def describe(t: Any) -> list:
    """Return a numba type as the JSON form of ``signatures.json`` (arrays, scalars, tuples)."""
    from numba.core import types

    if isinstance(t, types.Array):
        return ["array", str(t.dtype), t.ndim, t.layout, bool(t.mutable is False)]
    if isinstance(t, types.BaseTuple):
        items = cast(Any, t).types  # Tuple and UniTuple both have them
        return ["tuple", [describe(x) for x in items]]
    if isinstance(t, types.Boolean):
        return ["scalar", "bool"]
    if isinstance(t, types.Integer | types.Float):
        return ["scalar", t.name]
    msg = f"no ahead-of-time form for the numba type {t!r}"
    raise TypeError(msg)


def numba_type(spec: list) -> Any:
    """Return the numba type a :func:`describe` form stands for."""
    from numba.core import types

    kind = spec[0]
    if kind == "array":
        _, dtype, ndim, layout, readonly = spec
        return types.Array(getattr(types, "boolean" if dtype == "bool" else dtype), ndim, layout,
                           readonly=readonly)  # fmt: skip
    if kind == "tuple":
        return types.Tuple(tuple(numba_type(x) for x in spec[1]))
    return getattr(types, "boolean" if spec[1] == "bool" else spec[1])


def _constant(value: int) -> Any:
    def digest() -> int:
        return value

    return digest


def reuse_built(path: str | Path) -> bool:
    """Copy this checkout's built module to ``path`` if it matches its sources and this CPU.

    ``pip install -e .`` leaves the module in ``oopgis/_kernels/``; a wheel built from the same
    sources on the same machine then takes it instead of compiling again (a minute).

    Returns
    -------
    bool
        Whether a module was found, checked and copied (or is already at ``path``).
    """
    import importlib.util
    import shutil
    import sysconfig

    if os.environ.get("OOPGIS_KERNELS_CPU", "host").strip() not in ("", "host"):
        return False  # another target was asked for
    here = Path(__file__).resolve().parent / f"_aot{sysconfig.get_config_var('EXT_SUFFIX')}"
    if not here.is_file():
        return False
    spec = importlib.util.spec_from_file_location("_aot", here)
    if spec is None or spec.loader is None:
        return False
    try:
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        fits = mod.source_digest() == source_digest() and mod.cpu_digest() in (0, cpu_digest())
    except (ImportError, AttributeError, OSError):
        return False
    if fits and here != Path(path).resolve():
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(here, path)
    return fits


def compile_kernels(path: str | Path) -> Path:
    """Compile every listed signature into the extension module at ``path`` and return it.

    Parameters
    ----------
    path : str or Path
        Where the module goes: ``.../oopgis/_kernels/_aot<EXT_SUFFIX>`` (setuptools'
        ``build_ext`` gives the name).

    Returns
    -------
    Path
        The module written.
    """
    from numba.pycc import CC

    path = Path(path)
    cc = CC("_aot")
    cc.output_dir = str(path.parent)
    cc.output_file = path.name
    # the host CPU by default (the vectorised Strauss scans run 2x slower on the generic
    # x86-64 baseline); a module built for one CPU is not used on another (cpu_digest), and
    # OOPGIS_KERNELS_CPU=generic builds one for any machine (e.g. a wheel to distribute)
    target = os.environ.get("OOPGIS_KERNELS_CPU", "host").strip() or "host"
    if target == "host":
        import llvmlite.binding as llvm

        cc.target_cpu = llvm.get_host_cpu_name()
        cpu = cpu_digest()
    else:
        cc.target_cpu, cpu = target, 0
    cc.verbose = False
    for name, variants in load_signatures().items():
        if name not in ENTRIES:
            msg = f"signatures.json names {name!r}, which is not an entry point"
            raise KeyError(msg)
        dispatcher: Any = kernel(name).jit
        fn = dispatcher.py_func
        for i, sig in enumerate(variants):
            args = [numba_type(a) for a in sig["args"]]
            cc.export(f"{name}__{i}", numba_type(sig["return"])(*args))(fn)
    cc.export("source_digest", "i8()")(_constant(source_digest()))
    cc.export("cpu_digest", "i8()")(_constant(cpu))
    path.parent.mkdir(parents=True, exist_ok=True)
    cc.compile()
    return path
