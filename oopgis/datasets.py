"""The data installed with oopgis: sample geodata, case-study scenarios and sweep designs."""

from __future__ import annotations

import os
import re
from importlib import resources
from pathlib import Path

from .errors import InputFileError

__all__ = [
    "SAMPLE_PREFIX",
    "check_plain_file",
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


def resolve_data_path(
    value: str | os.PathLike[str],
    base: str | os.PathLike[str],
    *,
    what: str = "data path",
    allow_outside: bool = False,
) -> Path:
    """Resolve a data reference of a scenario or design file, inside that file's folder.

    A file read from a scenario or design file stays where the file is: the reference must
    resolve (``..`` and symbolic links followed) inside ``base`` or inside the installed data
    (:func:`data_dir`), so a downloaded file cannot make oopgis read elsewhere.

    Parameters
    ----------
    value : str or path-like
        ``"sample:NAME"`` (a sample, see :func:`samples`), or a file path (relative to
        ``base``, or absolute).
    base : str or path-like
        The folder that relative paths are resolved against and must stay in (the scenario
        file's folder).
    what : str
        How the error message names the reference, e.g.
        ``"scenario file 's.toml': [network] osm_file"``.
    allow_outside : bool
        Accept a path anywhere (an explicit choice of a Python caller; no file sets it).

    Returns
    -------
    pathlib.Path
        The sample's file, or the resolved path (absolute, symbolic links followed).

    Raises
    ------
    oopgis.errors.InputFileError
        An unknown sample name, a value that is not a path, or a path outside ``base`` and
        the installed data.
    """
    if isinstance(value, str) and value.startswith(SAMPLE_PREFIX):
        return sample(value[len(SAMPLE_PREFIX) :].strip())
    if not isinstance(value, (str, os.PathLike)):
        msg = f"{what} must be a file path or 'sample:NAME', got {value!r}"
        raise InputFileError(msg)
    try:
        target = (Path(base) / Path(value).expanduser()).resolve()
        root = Path(base).resolve()
    except (OSError, RuntimeError, ValueError) as exc:  # a symlink loop, a NUL byte
        msg = f"{what} {os.fspath(value)!r} cannot be resolved: {exc}"
        raise InputFileError(msg) from None
    if allow_outside or target.is_relative_to(root) or _in_data_dir(target):
        return target
    msg = (
        f"{what} {os.fspath(value)!r} resolves to {str(target)!r}, outside the file's folder "
        f"{str(root)!r} and the oopgis data; put the data next to the file or use sample:NAME"
    )
    raise InputFileError(msg)


def _in_data_dir(path: Path) -> bool:
    try:
        return path.is_relative_to(data_dir().resolve())
    except InputFileError:  # the data are not on the file system: nothing is inside them
        return False


#: Names through which GDAL reads other files, archives or URLs: (test, what it is).
_VIRTUAL_NAMES: tuple[tuple[re.Pattern[str], str], ...] = (
    (re.compile(r"^/vsi", re.IGNORECASE), "a GDAL virtual file system path"),
    (re.compile(r"^\w[\w+.-]*://"), "a URL"),
    (re.compile(r"^[A-Za-z][\w+-]+:"), "a GDAL connection string"),
    (re.compile(r"^<"), "an inline GDAL definition"),
    (re.compile(r"\.(vrt|ovf)$", re.IGNORECASE), "a GDAL virtual dataset (VRT)"),
    (re.compile(r"\.(zip|kmz)$", re.IGNORECASE), "an archive GDAL opens through /vsizip/"),
)
#: Tags GDAL's VRT drivers look for in a file's first bytes, whatever its name.
_VRT_TAGS = (b"<ogrvrtdatasource", b"<vrtdataset")
_SNIFF_BYTES = 1 << 16


def check_plain_file(
    path: str | os.PathLike[str], *, what: str = "input file", allow_virtual: bool = False
) -> None:
    """Refuse a GDAL virtual source: a VRT, a ``/vsi...`` path, a URL, an archive.

    A VRT (``<OGRVRTDataSource>``) names other files, and ``/vsicurl/``, ``/vsizip/`` and
    URLs reach beyond the file given, so a window or obstacle file could make GDAL read any
    file it can reach. GDAL recognises a VRT by its content, so a plain-looking name
    (``w.gpkg``) holding one is refused too.

    Parameters
    ----------
    path : str or path-like
        The file given.
    what : str
        How the message names it (``"window file"``, ``"obstacles file"``).
    allow_virtual : bool
        Accept virtual sources (an explicit choice of a Python caller).

    Raises
    ------
    oopgis.errors.InputFileError
        A virtual source, named in one line with the reason and the opt-in.
    """
    if allow_virtual:
        return
    text = os.fspath(path).strip()
    why = next((label for pattern, label in _VIRTUAL_NAMES if pattern.search(text)), None)
    if why is None and os.path.isfile(text):
        try:
            with open(text, "rb") as f:
                head = f.read(_SNIFF_BYTES).lower()
        except OSError:
            head = b""  # unreadable: the reader says so
        if any(tag in head for tag in _VRT_TAGS):
            why = "a GDAL virtual dataset (its content is a VRT)"
    if why is not None:
        msg = (
            f"{what} {text!r} is {why}, through which GDAL can read other files; give a plain "
            "data file (Python callers may pass allow_virtual=True)"
        )
        raise InputFileError(msg)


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
