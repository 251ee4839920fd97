"""Names of a package imported from their modules on first use (PEP 562)."""

from __future__ import annotations

import importlib
import importlib.util
import sys
from collections.abc import Callable, Mapping


def attach(
    package: str, names: Mapping[str, str], public: list[str]
) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """Return a package's ``__getattr__`` and ``__dir__`` importing ``names`` on first use.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    names : mapping of str to str
        Each lazily imported name and the module it lives in, relative to ``package``
        (``".estimators"``, ``"..summaries"``). A name that is a subpackage of that module
        (``oopgis.processes.fit``) is imported as the subpackage.
    public : list of str
        The package's ``__all__``, listed by ``dir()`` before their first use.

    Returns
    -------
    (callable, callable)
        The module-level ``__getattr__`` and ``__dir__``.
    """

    def __getattr__(name: str) -> object:
        module = names.get(name)
        if module is None:
            # a public subpackage or module (``oopgis.summaries``), as osmnx's are after import
            if not name.startswith("_") and importlib.util.find_spec(f"{package}.{name}"):
                return importlib.import_module(f"{package}.{name}")
            msg = f"module {package!r} has no attribute {name!r}"
            raise AttributeError(msg)
        found = importlib.import_module(module, package)
        try:
            value = getattr(found, name)
        except AttributeError:  # a subpackage not imported by its parent
            value = importlib.import_module(f"{module}.{name}", package)
        setattr(sys.modules[package], name, value)  # later lookups skip this function
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(public))

    return __getattr__, __dir__
