"""The data installed with oopgis: sample geodata, case-study scenarios and sweep designs."""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

from .errors import InputFileError

__all__ = [
    "SAMPLE_PREFIX",
    "data_dir",
    "design_file",
    "designs",
    "resolve_data_path",
    "sample",
    "samples",
    "scenario_file",
    "scenarios",
]

#: Prefix of a scenario-file value naming a sample (``osm_file = "sample:aguascalientes"``).
SAMPLE_PREFIX = "sample:"

_OSM = "© OpenStreetMap contributors, ODbL 1.0 (attribution required)"

#: Sample name → (file inside the data folder, one-line description with its licence).
_SAMPLES: dict[str, tuple[str, str]] = {
    "aguascalientes": (
        "osm/aguascalientes.osm.bz2",
        f"downtown Aguascalientes, Mexico: OSM XML extract, 1,527 nodes; {_OSM}",
    ),
    "aguascalientes-pbf": (
        "osm/aguascalientes.osm.pbf",
        f"the same Aguascalientes extract as OSM PBF; {_OSM}",
    ),
    "helsinki": (
        "osm/helsinki.osm.bz2",
        f"central Helsinki, Finland: OSM XML extract, 14,291 nodes; {_OSM}",
    ),
    "west-oakland": (
        "osm/west-oakland.osm.bz2",
        f"West Oakland, California: tiny OSM XML extract, 84 nodes; {_OSM}",
    ),
    "mobile-bay": (
        "rasters/mobile_bay_landmask.tif",
        "Mobile Bay land/water mask (1 = land, 0 = water), NOAA NGDC GLOBE 30″; public domain",
    ),
    "salish-sea": (
        "rasters/salish_sea_topobathy.tif",
        "Salish Sea topography/bathymetry in metres (< 0 = water); matplotlib licence",
    ),
    "lee-county": (
        "boundaries/lee_county_al.geojson",
        "Lee County, Alabama county outline, US Census TIGER; public domain",
    ),
}


def data_dir() -> Path:
    """Return the folder of the installed data (the package ``oopgis.data``).

    Returns
    -------
    pathlib.Path
        The folder holding ``osm/``, ``rasters/``, ``boundaries/``, ``designs/`` and
        ``scenarios/``. In a source checkout that is not installed, the checkout's ``data/``.

    Raises
    ------
    oopgis.errors.InputFileError
        The data are not on the file system (e.g. oopgis imported from a zip archive).
    """
    try:
        root = resources.files("oopgis.data")
    except ModuleNotFoundError:  # a checkout on sys.path without an install
        root = Path(__file__).resolve().parents[1] / "data"
    if not isinstance(root, Path) or not root.is_dir():
        msg = f"the oopgis data folder is not a folder on the file system: {root}"
        raise InputFileError(msg)
    return root


def sample(name: str) -> Path:
    """Return the path of a named sample file (see :func:`samples`).

    Parameters
    ----------
    name : str
        A sample name such as ``"aguascalientes"`` or ``"mobile-bay"`` (``-`` and ``_``
        alike).

    Returns
    -------
    pathlib.Path
        The installed file.

    Raises
    ------
    oopgis.errors.InputFileError
        An unknown name (the message lists the known ones), or a missing file.
    """
    key = str(name).lower().replace("_", "-")
    if key not in _SAMPLES:
        msg = f"unknown sample {name!r}; the samples are {', '.join(_SAMPLES)}"
        raise InputFileError(msg)
    path = data_dir() / _SAMPLES[key][0]
    if not path.is_file():
        msg = f"sample {name!r} is missing from the installed data: {path}"
        raise InputFileError(msg)
    return path


def samples() -> dict[str, str]:
    """Describe the sample files: name → one-line description with the data licence.

    Returns
    -------
    dict of str to str
    """
    return {name: description for name, (_, description) in _SAMPLES.items()}


def scenario_file(name_or_path: str | os.PathLike[str]) -> Path:
    """Find a case-study scenario file, by name (see :func:`scenarios`) or path.

    Parameters
    ----------
    name_or_path : str or path-like
        A scenario name (the file stem, ``-`` and ``_`` alike, e.g. ``"aguascalientes"``),
        or the path of a scenario file.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    oopgis.errors.InputFileError
        Neither a packaged scenario nor an existing file (the message lists the names).
    """
    return _named_file("scenario", "scenarios", name_or_path)


def scenarios() -> list[str]:
    """List the packaged case-study scenarios (file stems in ``scenarios/``).

    Returns
    -------
    list of str
        Sorted names.
    """
    return sorted(p.stem for p in _toml_files("scenarios"))


def design_file(name_or_path: str | os.PathLike[str]) -> Path:
    """Find a sweep design file, by name (see :func:`designs`) or path.

    Parameters
    ----------
    name_or_path : str or path-like
        A design name (the file stem, e.g. ``"strauss-false"``), or the path of a design file.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    oopgis.errors.InputFileError
        Neither a packaged design nor an existing file (the message lists the names).
    """
    return _named_file("design", "designs", name_or_path)


def designs() -> list[str]:
    """List the packaged sweep designs, the paper's studies (file stems in ``designs/``).

    Returns
    -------
    list of str
        Sorted names.
    """
    return sorted(p.stem for p in _toml_files("designs"))


def resolve_data_path(value: str | os.PathLike[str], base: str | os.PathLike[str]) -> Path:
    """Resolve a data reference of a scenario file.

    Parameters
    ----------
    value : str or path-like
        ``"sample:NAME"`` (a sample, see :func:`samples`), or a file path.
    base : str or path-like
        The folder that relative paths are resolved against (the scenario file's folder).

    Returns
    -------
    pathlib.Path
        The sample's file, an absolute path as given (``~`` expanded), or ``base / value``.

    Raises
    ------
    oopgis.errors.InputFileError
        An unknown sample name.
    """
    if isinstance(value, str) and value.startswith(SAMPLE_PREFIX):
        return sample(value[len(SAMPLE_PREFIX) :].strip())
    path = Path(value).expanduser()
    return path if path.is_absolute() else (Path(base) / path).resolve()


def _toml_files(folder: str) -> list[Path]:
    return [p for p in (data_dir() / folder).glob("*.toml") if p.is_file()]


def _named_file(kind: str, folder: str, value: str | os.PathLike[str]) -> Path:
    text = os.fspath(value)
    key = text.lower().replace("_", "-")
    for path in _toml_files(folder):
        if path.stem.lower().replace("_", "-") == key:
            return path
    path = Path(text).expanduser()
    if path.is_file():
        return path
    names = ", ".join(sorted(p.stem for p in _toml_files(folder)))
    msg = (
        f"{kind} {text!r} is neither a packaged {kind} nor an existing file; "
        f"the packaged {folder} are {names}"
    )
    raise InputFileError(msg)
