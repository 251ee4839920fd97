"""Build hook: compile the kernels ahead of time into ``oopgis._kernels._aot`` (numba pycc).

Everything else is in pyproject.toml. The module is optional: with ``OOPGIS_BUILD_KERNELS=0``,
or when it cannot be built (no C compiler), the package installs without it and numba
compiles each kernel on first use, as it always could (``oopgis._kernels`` says which).
"""

from __future__ import annotations

import os
import sys
import traceback

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

_NAME = "oopgis._kernels._aot"


class BuildKernels(build_ext):
    """``build_ext`` that builds the kernel module with numba's ahead-of-time compiler."""

    def build_extension(self, ext: Extension) -> None:
        """Build ``ext``: the kernel module with pycc, any other as setuptools does."""
        if ext.name != _NAME:
            super().build_extension(ext)
            return
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        try:
            from oopgis._kernels.build import compile_kernels, reuse_built

            target = self.get_ext_fullpath(ext.name)
            if not reuse_built(target):  # an up-to-date module of this checkout is copied
                compile_kernels(target)
        except Exception:  # an optional speed-up: say why, install without it
            if os.environ.get("OOPGIS_BUILD_KERNELS") == "1":
                raise
            traceback.print_exc()
            print(f"oopgis: {_NAME} not built; kernels compile on first use", file=sys.stderr)
        finally:
            sys.path.pop(0)


_BUILD = os.environ.get("OOPGIS_BUILD_KERNELS", "") != "0"
setup(
    ext_modules=[Extension(_NAME, sources=[])] if _BUILD else [],
    cmdclass={"build_ext": BuildKernels},
)
