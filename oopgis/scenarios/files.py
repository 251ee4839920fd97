"""Case-study scenario files (TOML): a scenario, its named placements and reference figures."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._crs import as_crs
from ..datasets import resolve_data_path, scenario_file
from ..errors import InputFileError, InvalidParameterError
from ..network import Network
from ..obstacles import Composition, SensorModel, build_composition
from ..sources.endpoints import Snap, snap_point
from ..window import Window, reproject
from .base import Scenario
from .real import load_network, real_scenario

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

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
        Placement name → :func:`~oopgis.obstacles.build_composition` keywords (with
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
        return build_composition(pattern, self.scenario.window, **params)


def load_scenario(
    path: str | Path,
    *,
    data_dir: str | Path | None = None,
    network_cache: str | Path | None = None,
) -> CaseStudy:
    """Load a case-study scenario by name (``oopgis.datasets.scenarios()``) or file (TOML).

    See ``data/scenarios/README.md`` for the format.

    Tables: ``[network]`` (keywords of :func:`load_network`; file paths relative to the
    scenario file, or to ``data_dir`` when given), ``[route]`` (``from``/``to`` points or
    nodes, ``crs``, ``max_snap``), ``[window]`` (``file`` | ``bbox`` + ``crs`` |
    ``path_buffer`` | ``factor``, and ``on_network``, ``keep_clear``), ``[obstacles]``
    (``radius``, ``cost``, ``penalty_factor``, ``sensor = [a_T, b_T, a_F, b_F]``),
    ``[placements.NAME]`` (``pattern`` and its parameters), ``[reference]`` (free-form),
    ``name``, ``description``, ``seed``.

    Parameters
    ----------
    path : str or pathlib.Path
        A shipped scenario's name (``"aguascalientes"``) or a scenario file.
    data_dir : str or pathlib.Path, optional
        Folder that relative data paths are resolved against (default the file's folder).
    network_cache : str or pathlib.Path, optional
        Network cache folder for a file-based ``[network]`` (see :func:`load_network`).

    Returns
    -------
    CaseStudy

    Raises
    ------
    oopgis.errors.InputFileError
        Missing or unreadable file, unknown keys, a missing table, a bad ``[network]`` key or
        a placement without a pattern.
    oopgis.errors.OopgisError
        Errors of the network, the endpoints, the window or a placement (e.g.
        :class:`~oopgis.errors.NetworkError`, :class:`~oopgis.errors.WindowError`).
    """
    path = scenario_file(path)
    spec = _read_spec(path)
    base = Path(data_dir) if data_dir is not None else path.parent
    net_spec, route = _tables(spec, path)
    if network_cache is not None and "network_cache" not in net_spec:
        net_spec["network_cache"] = network_cache
    network = _network(net_spec, base, path)
    snaps = _snaps(network, route, path)
    win_spec = dict(spec.get("window", {}))
    window = None
    if "bbox" in win_spec:
        window = _bbox_window(network, win_spec["bbox"], win_spec.get("crs", "EPSG:4326"))
    obst = dict(spec.get("obstacles", {}))
    sensor = None
    if "sensor" in obst:
        a_t, b_t, a_f, b_f = obst["sensor"]
        sensor = SensorModel((a_t, b_t), (a_f, b_f))
    scenario = real_scenario(
        network,
        snaps[0],
        snaps[1],
        radius=obst.get("radius", 25.0),
        cost=obst.get("cost", 50.0),
        window=window,
        window_file=_resolve(base, win_spec["file"]) if "file" in win_spec else None,
        factor=win_spec.get("factor"),
        path_buffer=win_spec.get("path_buffer"),
        on_network=bool(win_spec.get("on_network", False)),
        keep_clear=win_spec.get("keep_clear"),
        sensor=sensor,
        penalty_factor=obst.get("penalty_factor", 0.5),
        name=spec.get("name", path.stem),
    )
    placements = _placements(spec, path)
    case = CaseStudy(
        name=str(spec.get("name", path.stem)),
        description=str(spec.get("description", "")),
        scenario=scenario,
        placements=placements,
        snaps=(snaps[0], snaps[1]),
        seed=_seed(spec.get("seed", 0), path),
        reference=dict(spec.get("reference", {})),
        path=path,
    )
    for k in placements:  # validate every placement now, not at the first realization
        case.composition(k)
    return case


def _read_spec(path: Path) -> dict[str, Any]:
    """Parse a scenario file and refuse unknown top-level keys."""
    try:
        spec = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        msg = f"scenario file {str(path)!r} does not exist"
        raise InputFileError(msg) from None
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        msg = f"cannot read scenario file {str(path)!r}: {exc}"
        raise InputFileError(msg) from None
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


def _network(net_spec: dict[str, Any], base: Path, path: Path) -> Network:
    """Load the ``[network]`` table's network, its file paths resolved against ``base``."""
    for key in ("polygon", "osm_file", "graphml", "lines", "raster"):
        if key in net_spec:
            net_spec[key] = _resolve(base, net_spec[key])
    for key in ("point", "bbox"):
        if key in net_spec:
            net_spec[key] = tuple(net_spec[key])
    try:
        return load_network(**net_spec)
    except TypeError as exc:
        msg = f"scenario file {str(path)!r}: bad [network] key: {exc}"
        raise InputFileError(msg) from None


def _snaps(network: Network, route: dict[str, Any], path: Path) -> list[Snap]:
    """Snap the ``[route]`` table's ``from`` and ``to`` points onto the network."""
    crs = route.get("crs", "auto")
    max_snap = route.get("max_snap")
    snaps = []
    for key in ("from", "to"):
        if key not in route:
            msg = f"scenario file {str(path)!r}: [route] needs {key!r}"
            raise InputFileError(msg)
        snaps.append(
            snap_point(
                network, tuple(route[key]), crs=crs, max_distance=max_snap, name=f"route.{key}"
            )
        )
    return snaps


def _placements(spec: dict[str, Any], path: Path) -> dict[str, dict]:
    """Return the ``[placements]`` tables by name, each checked to name a pattern."""
    placements = {str(k): dict(v) for k, v in spec.get("placements", {}).items()}
    for k, v in placements.items():
        if "pattern" not in v:
            msg = f"scenario file {str(path)!r}: placement {k!r} needs a pattern"
            raise InputFileError(msg)
    return placements


def _resolve(base: Path, value: str) -> Path:
    return resolve_data_path(value, base)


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
