"""The oopgis pattern registry as the plugin sees it: the generated ``patterns.json``.

``qgis_plugin/build_zip.py`` writes ``patterns.json`` into the built plugin from
``oopgis.processes.registry.registry_json()``: the plugin never imports oopgis, so this mirror
is where its pattern names (the ``PATTERN`` choices) and the per-pattern parameters come from.
Standard library only.
"""

import json
from functools import cache
from pathlib import Path

#: The generated mirror of the registry, beside this module in the built plugin.
PATH = Path(__file__).with_name("patterns.json")


@cache
def patterns():
    """Return the registered patterns, in the order users see them.

    Returns
    -------
    tuple of dict
        One ``{name, kind, summary, parameters}`` record per pattern, as
        ``registry_json()`` gives it.

    Raises
    ------
    RuntimeError
        ``patterns.json`` is missing or malformed (the plugin was not built by
        ``build_zip.py``).
    """
    try:
        data = json.loads(PATH.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RuntimeError(
            f"{PATH} is missing: install the plugin built by qgis_plugin/build_zip.py, which "
            "generates it from the oopgis pattern registry"
        ) from None
    except ValueError as exc:
        raise RuntimeError(f"{PATH} is not valid JSON: {exc}") from None
    if not isinstance(data, list) or not all(
        isinstance(s, dict) and isinstance(s.get("name"), str) and "parameters" in s for s in data
    ):
        raise RuntimeError(f"{PATH} is not a list of patterns: rebuild the plugin")
    return tuple(data)


def names(kind=None):
    """Return the pattern names (of one ``kind``, ``"count"`` or ``"cluster"``, if given).

    Parameters
    ----------
    kind : str, optional
        Only the patterns of this kind.

    Returns
    -------
    list of str
    """
    return [s["name"] for s in patterns() if kind is None or s.get("kind") == kind]


def parameters():
    """Return every pattern parameter once, in the order the patterns first list them.

    Returns
    -------
    list of dict
        The registry's parameter records (``name``, ``help``, ``integer``, ``minimum``,
        ``maximum``, ...), each with ``patterns``: the names of the patterns taking it.
    """
    merged = {}
    for spec in patterns():
        for param in spec["parameters"]:
            entry = merged.setdefault(param["name"], {**param, "patterns": []})
            entry["patterns"].append(spec["name"])
    return list(merged.values())


def option(name):
    """Return the oopgis command-line option of parameter ``name`` (``--name``, ``_`` as ``-``).

    Parameters
    ----------
    name : str
        A registry parameter name.

    Returns
    -------
    str
    """
    return "--" + name.replace("_", "-")
