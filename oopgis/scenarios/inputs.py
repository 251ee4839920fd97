"""The files a scenario file reads: the file itself and every data file its tables name.

They are inputs like any given on the command line: no output may replace them, and a sweep's
fingerprint covers their bytes, so a changed scenario or extract never mixes rows of two
networks in one sweep.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from .._files import read_toml
from ..datasets import resolve_data_path, scenario_file
from ..errors import OopgisError

__all__ = ["FILE_KEYS", "file_digest", "inputs_digest", "scenario_inputs"]

#: Keys of a scenario file that name data files, by table.
FILE_KEYS = {"network": ("polygon", "osm_file", "graphml", "lines", "raster"), "window": ("file",)}

#: Files read beside a shapefile.
_SIDECARS = (".shx", ".dbf", ".prj", ".cpg")


def scenario_inputs(
    name_or_path: str | os.PathLike[str], *, data_dir: str | os.PathLike[str] | None = None
) -> list[tuple[str, Path]]:
    """Return the files a scenario reads, each with a label naming where it comes from.

    Parameters
    ----------
    name_or_path : str or path-like
        A shipped scenario's name or a scenario file (as :func:`load_scenario` takes it).
    data_dir : str or path-like, optional
        The folder relative data paths resolve against (default: the file's folder).

    Returns
    -------
    list of (str, pathlib.Path)
        The scenario file first, then its data files (a shapefile's sidecars included). A
        file that cannot be read or resolved is left for :func:`load_scenario` to report.
    """
    try:
        path = scenario_file(name_or_path)
        spec = read_toml(path, what="scenario file")  # bounded: never a runaway parse
    except (OopgisError, OSError):
        return []
    base = Path(data_dir) if data_dir is not None else path.parent
    out: list[tuple[str, Path]] = [("the scenario file", path)]
    for table, keys in FILE_KEYS.items():
        values = spec.get(table)
        if not isinstance(values, dict):
            continue
        for key in keys:
            value = values.get(key)
            if not isinstance(value, str):
                continue
            try:
                file = resolve_data_path(value, base)
            except OopgisError:
                continue  # load_scenario says why
            label = f"[{table}] {key} of {path.name}"
            out.append((label, file))
            if file.suffix.lower() == ".shp":
                out += [(label, file.with_suffix(s)) for s in _SIDECARS]
    return out


def file_digest(path: str | os.PathLike[str]) -> str:
    """Return the SHA-256 of a file's bytes (``"missing"`` when it is not a readable file)."""
    h = hashlib.sha256()
    try:
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
    except OSError:
        return "missing"
    return h.hexdigest()


def inputs_digest(inputs: list[tuple[str, Path]]) -> dict[str, str]:
    """Return ``{label: SHA-256}`` of :func:`scenario_inputs` (sidecars under one label).

    Labels name a file by its role and base name, not its folder, so a moved project keeps its
    fingerprints.
    """
    out: dict[str, str] = {}
    for label, path in inputs:
        key = label if label not in out else f"{label} ({path.suffix})"
        out[key] = file_digest(path)
    return out
