"""Sphinx configuration of the oopgis documentation.

Build: ``python -m sphinx -W --keep-going -b html docs docs/_build/html``. The API pages
(``docs/api/generated/``) are written at every build from the public modules' ``__all__``, and
the CLI reference from the real ``argparse`` parsers (``oopgis.cli.build_parser``), so neither
can go stale.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

import oopgis  # noqa: E402

project = "oopgis"
author = "the oopgis authors"
copyright = "the oopgis authors, MIT licence"  # noqa: A001 - Sphinx's name
release = version = oopgis.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "sphinxarg.ext",
    "myst_parser",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]
templates_path: list[str] = []
html_static_path = ["_static"]
html_theme = "furo"
html_title = f"oopgis {release}"
# literal blocks without a language (the CLI usage, docstrings' ``::`` blocks) are plain text
highlight_language = "text"

# -- Markdown (MyST) ------------------------------------------------------------------------
myst_enable_extensions = ["colon_fence", "deflist", "dollarmath"]
myst_heading_anchors = 3

# -- API (autodoc, numpydoc docstrings through napoleon) ----------------------------------------
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_preprocess_types = False
napoleon_use_ivar = True
autodoc_typehints = "signature"
autodoc_member_order = "bysource"
autodoc_default_options = {"show-inheritance": True}
autoclass_content = "class"
autosummary_generate = False
add_module_names = False

#: Packages whose modules stay out of the API pages: the CLI's subcommand modules (documented
#: by the CLI reference) and the shipped data package (``oopgis.data``, files only).
_API_SKIP = ("oopgis.cli", "oopgis.data")


def _skipped(name: str) -> bool:
    """Whether the module ``name`` lies inside one of :data:`_API_SKIP` (not the CLI itself)."""
    return any(name.startswith(package + ".") for package in _API_SKIP) or name == "oopgis.data"


def public_modules() -> list[str]:
    """Every public module of oopgis with an ``__all__`` (no ``_private`` part), sorted."""
    names = ["oopgis"]
    for info in pkgutil.walk_packages(oopgis.__path__, "oopgis."):
        parts = info.name.split(".")[1:]
        if any(p.startswith("_") for p in parts) or _skipped(info.name):
            continue
        module = importlib.import_module(info.name)
        if hasattr(module, "__all__"):
            names.append(info.name)
    return sorted(names)


def _defines(module_name: str, name: str) -> bool:
    """Whether ``module_name``'s own source assigns ``name`` at top level."""
    try:
        source = inspect.getsource(importlib.import_module(module_name))
    except (OSError, TypeError):
        return False
    return re.search(rf"^{re.escape(name)}\s*[:=]", source, re.MULTILINE) is not None


def _data_home(name: str, documented: set[str]) -> str | None:
    """Return the module whose source assigns the data ``name`` (data have no ``__module__``)."""
    for candidate in sorted(documented, key=len, reverse=True):
        module = importlib.import_module(candidate)
        if name in getattr(module, "__all__", ()) and _defines(candidate, name):
            return candidate
    for info in pkgutil.walk_packages(oopgis.__path__, "oopgis."):  # a private module's data
        if not info.name.endswith("__main__") and _defines(info.name, name):
            return _home_module(info.name, documented)
    return None


def _home_module(module: str, documented: set[str]) -> str | None:
    """Strip ``module``'s private parts, up to a documented module."""
    parts = module.split(".")
    while parts and (parts[-1].startswith("_") or ".".join(parts) not in documented):
        parts.pop()
    return ".".join(parts) or None


def _home(obj: object, documented: set[str], name: str = "") -> str | None:
    """Return the documented module that defines ``obj`` (private parts stripped), or None."""
    if not (inspect.isclass(obj) or inspect.isroutine(obj)) or _is_alias(obj, name):
        return _data_home(name, documented) if name else None
    module = getattr(obj, "__module__", None)
    if not isinstance(module, str) or not module.startswith("oopgis"):
        return None
    return _home_module(module, documented)


def _is_alias(obj: object, name: str) -> bool:
    """Whether the class or function ``obj`` is exported under another ``name`` than its own."""
    return bool(name) and getattr(obj, "__name__", name) != name


def _entry(module: str, name: str, obj: object) -> str:
    """Return the autodoc directive documenting ``module.name``."""
    if _is_alias(obj, name):
        return f".. autodata:: {module}.{name}\n   :no-value:\n"
    if inspect.isclass(obj):
        if issubclass(obj, BaseException):
            return f".. autoexception:: {module}.{name}\n   :members:\n"
        return f".. autoclass:: {module}.{name}\n   :members:\n"
    if inspect.isfunction(obj) or inspect.isbuiltin(obj) or callable(obj):
        return f".. autofunction:: {module}.{name}\n"
    return f".. autodata:: {module}.{name}\n   :no-value:\n"


def module_page(name: str, documented: set[str]) -> str:
    """Return one module's page: its docstring, then each name of its ``__all__``.

    A name defined in this module (or a private module under it) is documented here; a name
    re-exported from another documented module links to its home, so nothing is documented
    twice.
    """
    module = importlib.import_module(name)
    title = f"``{name}``"
    out = [title, "=" * len(title), "", f".. automodule:: {name}", "   :no-members:", ""]
    own, elsewhere = [], []
    for item in module.__all__:
        obj = getattr(module, item)
        if inspect.ismodule(obj):
            elsewhere.append(f"   ~{obj.__name__}")
            continue
        home = _home(obj, documented, item)
        if home is not None and home != name and not home.startswith(name + "._"):
            elsewhere.append(f"   ~{home}.{item}")
        else:
            own.append((item, obj))
    if own:
        out += [".. currentmodule:: " + name, "", ".. autosummary::", ""]
        out += [f"   {item}" for item, _ in own] + [""]
        out += [_entry(name, item, obj) for item, obj in own]
    if elsewhere:
        out += ["Also exported here", "------------------", "", ".. currentmodule:: None", ""]
        out += ["Documented where they are defined:", "", ".. autosummary::", ""]
        out += [*elsewhere, ""]
    return "\n".join(out)


def front_door() -> str:
    """Return the table of ``oopgis.__all__``, each name linked to the module documenting it."""
    documented = set(public_modules())
    lines = [
        ".. list-table::",
        "   :header-rows: 1",
        "",
        "   * - ``oopgis.`` name",
        "     - documented in",
    ]
    for item in oopgis.__all__:
        obj = getattr(oopgis, item)
        if inspect.ismodule(obj):
            target, home = f":mod:`{obj.__name__}`", obj.__name__
        else:
            home = _home(obj, documented, item) or "oopgis"
            target = f":py:obj:`{item} <{home}.{item}>`"
        lines += [f"   * - {target}", f"     - :mod:`{home}`"]
    return "\n".join(lines) + "\n"


def write_api(app: object = None) -> None:
    """Write ``docs/api/generated/`` afresh: one page per public module and the front door."""
    out = HERE / "api" / "generated"
    out.mkdir(parents=True, exist_ok=True)
    names = public_modules()
    documented = set(names)
    wanted = {f"{n}.rst" for n in names} | {"front.inc"}
    for stale in out.iterdir():
        if stale.name not in wanted:
            stale.unlink()
    for name in names:
        _write_if_changed(out / f"{name}.rst", module_page(name, documented))
    _write_if_changed(out / "front.inc", front_door())


def _write_if_changed(path: Path, text: str) -> None:
    """Write ``text`` unless the file holds it already (Sphinx rebuilds what changed)."""
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def _no_borrowed_docstring(app, what, name, obj, options, lines):  # noqa: ARG001
    """Drop the docstring a constant borrows from its type (``dict``, ``float``...)."""
    if what == "data" and (inspect.isclass(obj) or inspect.isroutine(obj)):  # an alias
        lines[:] = [f"Alias of :py:obj:`{obj.__module__}.{obj.__qualname__}`."]
        return
    doc = getattr(type(obj), "__doc__", None)
    if what in ("data", "attribute") and lines and isinstance(doc, str):
        borrowed = inspect.cleandoc(doc).splitlines()
        if [line.strip() for line in lines if line.strip()] == [
            line.strip() for line in borrowed if line.strip()
        ]:
            lines.clear()


#: A numpydoc field naming several entries at once: ``name, attribution : str``.
_SHARED_FIELD = re.compile(r"^(\s*)(\w+(?:\s*,\s*\w+)+)\s*:\s*(.*)$")
_SECTION = re.compile(r"^\s*(Attributes|Other Parameters|Parameters|Returns|Raises)\s*$")


def split_shared_fields(lines: list[str]) -> list[str]:
    """Give each name of a shared numpydoc field (``a, b : str``) its own field.

    napoleon renders a shared field of an ``Attributes`` section as one variable named
    ``a, b``; numpydoc allows the form in every section, so each name gets the type and the
    description.
    """
    out: list[str] = []
    i, section = 0, None
    while i < len(lines):
        line = lines[i]
        if i + 1 < len(lines) and _SECTION.match(line) and set(lines[i + 1].strip()) == {"-"}:
            section = line.strip()
        match = _SHARED_FIELD.match(line) if section == "Attributes" else None
        if match is None:
            out.append(line)
            i += 1
            continue
        indent, names, kind = match.groups()
        body, i = [], i + 1
        while i < len(lines) and (not lines[i].strip() or _indent(lines[i]) > len(indent)):
            body.append(lines[i])
            i += 1
        while body and not body[-1].strip():
            body.pop()
        for name in (n.strip() for n in names.split(",")):
            out += [f"{indent}{name} : {kind}".rstrip(), *body]
        out.append("")
    return out


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def _before_napoleon(app, what, name, obj, options, lines):  # noqa: ARG001
    """Keep a constant's ``#:`` text as written; split shared ``Attributes`` fields."""
    if what in ("data", "attribute"):
        app.env.temp_data.setdefault("oopgis_plain_doc", {})[name] = list(lines)
    else:
        lines[:] = split_shared_fields(lines)


def _after_napoleon(app, what, name, obj, options, lines):  # noqa: ARG001
    """Put a constant's text back: napoleon reads ``Text: more`` as a type and a description."""
    plain = app.env.temp_data.get("oopgis_plain_doc", {}).pop(name, None)
    if plain is not None:
        lines[:] = plain


def setup(app):  # noqa: D103 - Sphinx's hook
    app.connect("builder-inited", write_api)
    app.connect("autodoc-process-docstring", _before_napoleon, priority=100)
    app.connect("autodoc-process-docstring", _after_napoleon, priority=900)
    app.connect("autodoc-process-docstring", _no_borrowed_docstring, priority=950)
    return {"parallel_read_safe": True}
