"""Case-study scenario files (TOML): a scenario, its named placements and reference figures."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._crs import as_crs
from ..datasets import resolve_data_path, scenario_file
from ..errors import InputFileError, InvalidParameterError, NetworkError
from ..network import Network
from ..obstacles import Composition, SensorModel, composition_from_mapping
from ..sources.endpoints import Snap, default_snap, snap_point
from ..sources.options import SnapOptions
from ..window import Window, reproject
from .base import Scenario
from .options import WindowOptions
from .real import load_network_from_mapping, real_scenario

__all__ = ["CaseStudy", "load_scenario"]

#: The top-level keys of a scenario file.
_KNOWN_KEYS = {
    "name",
    "description",
    "seed",
    "compare",  # read by oopgis.experiment.compare.load_compare (oopgis compare)
    "network",
    "route",
    "window",
    "obstacles",
    "placements",
    "reference",
}


@dataclass(frozen=True)
class CaseStudy:
    """A scenario file loaded: the scenario, its named placements and reference figures.

    Attributes
    ----------
    name, description : str
        From the file.
    scenario : Scenario
        Network, endpoints, window (a line support when ``on_network``), radius, cost, marks.
    placements : dict
        Placement name → :func:`~oopgis.obstacles.composition_from_mapping` keys (with
        ``pattern``); ``pattern = "none"`` is the obstacle-free baseline.
    snaps : tuple of Snap
        The source and target snaps (distances in metres).
    seed : int
        Root seed of the file's realizations.
    reference : dict
        Figures to compare with (e.g. the paper's), as given in the file.
    path : pathlib.Path
        The file.
    """

    name: str
    description: str
    scenario: Scenario
    placements: dict
    snaps: tuple[Snap, Snap]
    seed: int = 0
    reference: dict = field(default_factory=dict)
    path: Path | None = None

    def composition(self, placement: str) -> Composition | None:
        """Build the composition of a placement (``None`` for the obstacle-free baseline).

        Parameters
        ----------
        placement : str
            A key of :attr:`placements`.

        Returns
        -------
        Composition or None
            The placement's :func:`~oopgis.obstacles.build_composition` on the scenario's
            window; ``None`` for ``pattern = "none"``.

        Raises
        ------
        oopgis.errors.InvalidParameterError
            Unknown placement, or parameters the pattern does not take.
        """
        if placement not in self.placements:
            msg = f"unknown placement {placement!r}; the file has {sorted(self.placements)}"
            raise InvalidParameterError(msg)
        params = dict(self.placements[placement])
        pattern = params.pop("pattern")
        if pattern == "none":
            return None
        try:
            return composition_from_mapping(pattern, self.scenario.window, params)
        except TypeError as exc:  # a key the pattern does not take, or a value of no use
            msg = f"placement {placement!r}: {exc}"
            raise InvalidParameterError(msg) from None


def load_scenario(
    path: str | Path,
    *,
    data_dir: str | Path | None = None,
    network_cache: str | Path | None = None,
    allow_outside: bool = False,
    snap: str | None = None,
    connector: str | None = None,
) -> CaseStudy:
    """Load a case-study scenario by name (``oopgis.datasets.scenarios()``) or file (TOML).

    See ``data/scenarios/README.md`` for the format.

    Tables: ``[network]`` (keywords of :func:`load_network`; file paths relative to the
    scenario file, or to ``data_dir`` when given, and inside that folder or the installed
    data; cache folders are the caller's to choose, never the file's), ``[route]``
    (``from``/``to`` points or nodes, ``crs``, ``max_snap``, ``snap`` = ``"edge"`` |
    ``"node"``, ``connector`` = ``"count"`` | ``"ignore"``: see
    :func:`~oopgis.scenarios.real_scenario`), ``[window]`` (``file`` |
    ``bbox`` + ``crs`` | ``path_buffer`` | ``factor``, and ``on_network``, ``keep_clear``),
    ``[obstacles]`` (``radius``, ``cost``, ``penalty_factor``,
    ``sensor = [a_T, b_T, a_F, b_F]``), ``[placements.NAME]`` (``pattern`` and its
    parameters), ``[reference]`` (free-form), ``name``, ``description``, ``seed``.

    Parameters
    ----------
    path : str or pathlib.Path
        A shipped scenario's name (``"aguascalientes"``) or a scenario file.
    data_dir : str or pathlib.Path, optional
        Folder that relative data paths are resolved against and must stay in (default the
        file's folder).
    network_cache : str or pathlib.Path, optional
        Network cache folder for a file-based ``[network]`` (see :func:`load_network`).
    allow_outside : bool
        Accept data paths outside that folder and the installed data (absolute paths, ``..``,
        symbolic links leading out). Default: refuse them, so a scenario file from elsewhere
        reads only the files beside it.
    snap, connector : str, optional
        Override the file's ``[route] snap`` and ``connector`` (defaults: ``"edge"`` and
        ``"count"`` on real networks, :func:`~oopgis.scenarios.real_scenario`'s).

    Returns
    -------
    CaseStudy

    Raises
    ------
    oopgis.errors.InputFileError
        Missing or unreadable file, unknown keys, a missing table, a value of the wrong type,
        a bad ``[network]`` key (``network_cache`` and ``cache_folder`` among them), a data
        path outside the file's folder and the installed data, or a placement without a
        pattern.
    oopgis.errors.OopgisError
        Errors of the network, the endpoints, the window or a placement (e.g.
        :class:`~oopgis.errors.NetworkError`, :class:`~oopgis.errors.WindowError`).
    """
    path = scenario_file(path)
    spec = _read_spec(path)
    base = Path(data_dir) if data_dir is not None else path.parent
    _check_types(spec, path)
    net_spec, route = _tables(spec, path)
    _refuse_cache_keys(net_spec, path)
    if network_cache is not None:
        net_spec["network_cache"] = network_cache

    def resolve(table: str, key: str, value: Any) -> Path:
        what = f"scenario file {str(path)!r}: [{table}] {key}"
        return resolve_data_path(value, base, what=what, allow_outside=allow_outside)

    network = _network(net_spec, resolve, path)
    snap = route.get("snap") if snap is None else snap
    connector = route.get("connector") if connector is None else connector
    snaps = _snaps(network, route, path, snap)
    win_spec = dict(spec.get("window", {}))
    window = None
    if "bbox" in win_spec:
        window = _bbox_window(network, win_spec["bbox"], win_spec.get("crs", "EPSG:4326"))
    obst = dict(spec.get("obstacles", {}))
    sensor = None
    if "sensor" in obst:
        a_t, b_t, a_f, b_f = obst["sensor"]
        sensor = SensorModel((a_t, b_t), (a_f, b_f))
    window_options = WindowOptions(
        window=window,
        window_file=resolve("window", "file", win_spec["file"]) if "file" in win_spec else None,
        factor=win_spec.get("factor"),
        path_buffer=win_spec.get("path_buffer"),
        on_network=bool(win_spec.get("on_network", False)),
        keep_clear=win_spec.get("keep_clear"),
    )
    scenario = real_scenario(
        network,
        snaps[0],
        snaps[1],
        radius=obst.get("radius", 25.0),
        cost=obst.get("cost", 50.0),
        window=window_options,
        snapping=SnapOptions(snap=snap, connector=connector),
        sensor=sensor,
        penalty_factor=obst.get("penalty_factor", 0.5),
    )
    # the file's name, else the network's (an empty name falls back as it always did)
    scenario = dataclasses.replace(scenario, name=spec.get("name", path.stem) or scenario.name)
    placements = _placements(spec, path)
    case = CaseStudy(
        name=str(spec.get("name", path.stem)),
        description=str(spec.get("description", "")),
        scenario=scenario,
        placements=placements,
        snaps=scenario.snaps or (snaps[0], snaps[1]),
        seed=_seed(spec.get("seed", 0), path),
        reference=dict(spec.get("reference", {})),
        path=path,
    )
    for k in placements:  # validate every placement now, not at the first realization
        case.composition(k)
    return case


def _read_spec(path: Path) -> dict[str, Any]:
    """Parse a scenario file (bounded in size and nesting) and refuse unknown top-level keys."""
    from .._files import read_toml

    spec = read_toml(path, what="scenario file")
    stray = sorted(set(spec) - _KNOWN_KEYS)
    if stray:
        msg = f"scenario file {str(path)!r}: unknown key(s) {', '.join(stray)}"
        raise InputFileError(msg)
    return spec


def _tables(spec: dict[str, Any], path: Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """Return copies of the required ``[network]`` and ``[route]`` tables."""
    try:
        net_spec = dict(spec["network"])
        route = dict(spec["route"])
    except KeyError as exc:
        msg = f"scenario file {str(path)!r} lacks the [{exc.args[0]}] table"
        raise InputFileError(msg) from None
    return net_spec, route


def _network(
    net_spec: dict[str, Any], resolve: Callable[[str, str, Any], Path], path: Path
) -> Network:
    """Load the ``[network]`` table's network, its file paths resolved by ``resolve``."""
    for key in ("polygon", "osm_file", "graphml", "lines", "raster"):
        if key in net_spec:
            net_spec[key] = resolve("network", key, net_spec[key])
    for key in ("point", "bbox"):
        if key in net_spec:
            net_spec[key] = tuple(net_spec[key])
    try:
        return load_network_from_mapping(net_spec)
    except TypeError as exc:
        msg = f"scenario file {str(path)!r}: bad [network] key: {exc}"
        raise InputFileError(msg) from None


def _snaps(network: Network, route: dict[str, Any], path: Path, snap: str | None) -> list[Snap]:
    """Snap the ``[route]`` table's ``from`` and ``to`` points onto the network.

    Edge snaps are pending: :func:`~oopgis.scenarios.real_scenario` splits their edges. A
    point that cannot snap is refused naming the file and the key (``[route] from = [21.874,
    -102.279] looks like LAT,LON; did you mean [route] from = [-102.279, 21.874]?`` when the
    swapped pair lies on the network).
    """
    crs = route.get("crs", "auto")
    max_snap = route.get("max_snap")
    onto = default_snap(network) if snap is None else snap
    snaps = []
    for key in ("from", "to"):
        if key not in route:
            msg = f"scenario file {str(path)!r}: [route] needs {key!r}"
            raise InputFileError(msg)
        point = tuple(route[key])
        try:
            snaps.append(snap_point(network, point, crs=crs, max_distance=max_snap,
                                    name=f"[route] {key}", onto=onto))  # fmt: skip
        except NetworkError as exc:
            msg = f"scenario file {str(path)!r}: {exc}"
            raise NetworkError(msg) from None
    return snaps


def _placements(spec: dict[str, Any], path: Path) -> dict[str, dict]:
    """Return the ``[placements]`` tables by name, each checked to name a pattern."""
    placements = {str(k): dict(v) for k, v in spec.get("placements", {}).items()}
    for k, v in placements.items():
        if "pattern" not in v:
            msg = f"scenario file {str(path)!r}: placement {k!r} needs a pattern"
            raise InputFileError(msg)
    return placements


#: ``[network]`` keys naming folders oopgis writes to: the caller's choice, never a file's.
_CACHE_KEYS = ("network_cache", "cache_folder")

#: Tables of a scenario file, and the top-level values that must be text.
_TABLES = ("network", "route", "window", "obstacles", "placements", "reference", "compare")
_TEXTS = ("name", "description")


def _refuse_cache_keys(net_spec: dict[str, Any], path: Path) -> None:
    """Refuse a cache folder chosen by the file (it would pick where oopgis reads and writes)."""
    for key in _CACHE_KEYS:
        if key in net_spec:
            msg = (
                f"scenario file {str(path)!r}: [network] {key} is not read from scenario files "
                "(a file may not choose a cache folder); pass --cache DIR instead"
            )
            raise InputFileError(msg)


def _check_types(spec: dict[str, Any], path: Path) -> None:
    """Refuse tables that are not tables and names that are not text, naming the key."""
    for key in _TABLES:
        if key in spec and not isinstance(spec[key], dict):
            msg = f"scenario file {str(path)!r}: {key} must be a table ([{key}])"
            raise InputFileError(msg)
    for name, table in spec.get("placements", {}).items():
        if not isinstance(table, dict):
            msg = f"scenario file {str(path)!r}: placement {name!r} must be a table"
            raise InputFileError(msg)
    for key in _TEXTS:
        if key in spec and not isinstance(spec[key], str):
            msg = f"scenario file {str(path)!r}: {key} must be text, got {spec[key]!r}"
            raise InputFileError(msg)
    for (table, key), kind in _VALUE_KINDS.items():
        value = spec.get(table, {}).get(key)
        if value is not None and not _is_kind(value, kind):
            msg = f"scenario file {str(path)!r}: [{table}] {key} must be {kind}, got {value!r}"
            raise InputFileError(msg)


#: The shapes of the values the scenario reader uses itself (``[network]`` values are
#: :func:`load_network`'s, placements :func:`composition_from_mapping`'s).
_VALUE_KINDS = {
    ("route", "from"): "2 numbers", ("route", "to"): "2 numbers", ("route", "crs"): "text",
    ("route", "max_snap"): "a number", ("route", "snap"): "text",
    ("route", "connector"): "text", ("window", "bbox"): "4 numbers",
    ("window", "crs"): "text", ("window", "file"): "text", ("window", "factor"): "a number",
    ("window", "path_buffer"): "a number", ("window", "keep_clear"): "a number",
    ("window", "on_network"): "true or false", ("obstacles", "radius"): "a number",
    ("obstacles", "cost"): "a number", ("obstacles", "penalty_factor"): "a number",
    ("obstacles", "sensor"): "4 numbers",
}  # fmt: skip


def _is_kind(value: Any, kind: str) -> bool:
    def number(v: Any) -> bool:
        return isinstance(v, (int, float)) and not isinstance(v, bool)

    if kind == "text":
        return isinstance(value, str)
    if kind == "true or false":
        return isinstance(value, bool)
    if kind == "a number":
        return number(value)
    n = int(kind.split()[0])
    return isinstance(value, list) and len(value) == n and all(number(v) for v in value)


def _bbox_window(network: Network, bbox, crs: Any) -> Window:
    import shapely

    try:
        xmin, ymin, xmax, ymax = (float(v) for v in bbox)
    except (TypeError, ValueError):
        msg = f"window bbox must be (xmin, ymin, xmax, ymax), got {bbox!r}"
        raise InvalidParameterError(msg) from None
    box = shapely.box(xmin, ymin, xmax, ymax)
    src = as_crs(crs)
    if src is not None and network.crs is not None and not src.equals(network.crs):
        return reproject(box, src, network.crs)
    return Window(box, crs=network.crs)


def _seed(value: Any, path: Path) -> int:
    """Return the file's root seed, an integer >= 0 (not a float, a boolean or text)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        msg = f"scenario file {str(path)!r}: seed must be an integer >= 0, got {value!r}"
        raise InputFileError(msg)
    return value
