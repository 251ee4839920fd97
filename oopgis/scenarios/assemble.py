"""One scenario from what a command asks for: the paper's lattice, a scenario file, or a network.

``oopgis route``, ``oopgis optimize`` (and through ``route`` the QGIS plugin) describe the
scenario they run on with a :class:`ScenarioRequest` and build it with :func:`assemble`, so
the lattice, the case-study files and the networks built from a source are assembled in one
place, with one set of defaults. Checks that name command-line options stay with the CLI.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from ..obstacles import Composition, SensorModel
from ..processes import Uniform
from ..sources.endpoints import Snap, default_endpoints, default_snap, snap_point
from ..sources.options import SnapOptions
from .base import Scenario
from .files import CaseStudy, load_scenario
from .lattice import paper_scenario
from .options import WindowOptions
from .real import load_network_from_mapping, real_scenario

__all__ = ["Assembled", "ScenarioRequest", "assemble"]


@dataclass(frozen=True)
class ScenarioRequest:
    """What a scenario is built from: the paper's lattice, a scenario file or a source.

    Exactly one way is used: ``scenario`` (a shipped name or a file) when given, else
    ``network`` (the keywords of :func:`~oopgis.scenarios.load_network`, a source among
    them) when given, else the paper's lattice.

    Attributes
    ----------
    scenario : str or pathlib.Path, optional
        A shipped scenario's name or a scenario file (:func:`~oopgis.scenarios.load_scenario`).
    placement : str, optional
        The file's named placement to use (default ``regular``, else its first placement
        with obstacles).
    network : mapping, optional
        Keywords of :func:`~oopgis.scenarios.load_network`.
    size : int
        Lattice points per side.
    source, target : tuple of float, optional
        Endpoints: lattice points on the lattice (default ``(50, 100)`` and ``(50, 1)``);
        lon,lat or x,y in the network's CRS on a network (default: the corner nodes).
    window : tuple or Window, optional
        The lattice's window (bounds or a :class:`~oopgis.window.Window` without CRS).
    window_file, make_valid, window_factor, path_buffer, on_network, keep_clear
        A network's window, as :func:`~oopgis.scenarios.real_scenario` takes them.
    radius, cost : float, optional
        Disk radius and disambiguation cost (the lattice's 4.5 and 5 by default; required on
        a network built from a source; a scenario file's own when None).
    sensor : SensorModel, optional
        The sensor (default the paper's).
    penalty_factor : float
        The ½ of eq. 2.1.
    max_snap : float, optional
        Largest endpoint snap distance (default per network).
    snap, connector : str, optional
        ``"edge"`` / ``"node"`` and ``"count"`` / ``"ignore"`` (defaults per network).
    names : tuple of str
        How the two endpoints are named in messages (the CLI's ``--from``, ``--to``).
    """

    scenario: str | os.PathLike | None = None
    placement: str | None = None
    network: Mapping[str, Any] | None = None
    size: int = 101
    source: tuple[float, float] | None = None
    target: tuple[float, float] | None = None
    window: Any = None
    window_file: str | Path | None = None
    make_valid: bool = False
    window_factor: float | None = None
    path_buffer: float | None = None
    on_network: bool = False
    keep_clear: float | None = None
    radius: float | None = None
    cost: float | None = None
    sensor: SensorModel | None = None
    penalty_factor: float = 0.5
    max_snap: float | None = None
    snap: str | None = None
    connector: str | None = None
    network_cache: str | Path | None = None
    names: tuple[str, str] = ("from", "to")


@dataclass(frozen=True)
class Assembled:
    """A built scenario, the composition of its named placement and its endpoint snaps.

    Attributes
    ----------
    scenario : Scenario
        The scenario.
    placement : Composition or None
        A scenario file's named placement (no obstacles for its ``pattern = "none"``
        baseline); None on the lattice and on networks built from a source.
    snaps : tuple of Snap
        How the endpoints snapped onto a real network (empty on the lattice).
    case : CaseStudy or None
        The scenario file, when one was loaded.
    """

    scenario: Scenario
    placement: Composition | None = None
    snaps: tuple[Snap, ...] = field(default=())
    case: CaseStudy | None = None


def assemble(request: ScenarioRequest) -> Assembled:
    """Build the scenario a request describes.

    Parameters
    ----------
    request : ScenarioRequest
        The lattice's, the scenario file's or the source's options.

    Returns
    -------
    Assembled

    Raises
    ------
    oopgis.errors.OopgisError
        Errors of the file, the network, the endpoints or the window.
    """
    if request.scenario is not None:
        return _case_study(request)
    if request.network is not None:
        return _network_scenario(request)
    return Assembled(_lattice(request))


def _lattice(request: ScenarioRequest) -> Scenario:
    return paper_scenario(
        size=request.size,
        source=request.source or (50.0, 100.0),
        target=request.target or (50.0, 1.0),
        window=request.window,
        radius=4.5 if request.radius is None else request.radius,
        cost=5.0 if request.cost is None else request.cost,
        sensor=request.sensor,
        penalty_factor=request.penalty_factor,
    )


def _case_study(request: ScenarioRequest) -> Assembled:
    """Load the scenario file (radius and cost overridable) and pick its placement."""
    case = load_scenario(request.scenario, network_cache=request.network_cache,  # type: ignore[arg-type]
                         snap=request.snap, connector=request.connector)  # fmt: skip
    scenario = case.scenario
    if request.radius is not None or request.cost is not None:
        scenario = dataclasses.replace(
            scenario,
            radius=scenario.radius if request.radius is None else request.radius,
            cost=scenario.cost if request.cost is None else request.cost,
        )
    name = _placement_name(request, case)
    return Assembled(scenario, _placement_composition(case, name), tuple(case.snaps), case)


def _placement_name(request: ScenarioRequest, case: CaseStudy) -> str | None:
    """Pick the requested placement, else ``regular``, else the first one with obstacles."""
    placements = case.placements
    name = request.placement or ("regular" if "regular" in placements else None)
    if name is None:
        name = next((k for k, v in placements.items() if v.get("pattern") != "none"), None)
    if name is not None and name not in placements:
        msg = (
            f"--placement {name!r} is not in {request.scenario}; choose one of "
            f"{', '.join(placements)}"
        )
        raise InvalidParameterError(msg)
    return name


def _placement_composition(case: CaseStudy, name: str | None) -> Composition | None:
    """Build a named placement's composition; no obstacles for ``pattern = "none"``."""
    if name is None:
        return None
    composition = case.composition(name)
    if composition is None:  # the obstacle-free baseline
        composition = Composition.false_only(Uniform(0))
    return composition


def _network_scenario(request: ScenarioRequest) -> Assembled:
    """Build a scenario on the network of a source, its endpoints snapped."""
    if request.radius is None or request.cost is None:
        msg = "a scenario on a real network needs radius and cost (in the network's units)"
        raise InvalidParameterError(msg)
    network = load_network_from_mapping(request.network or {})
    src, dst = _endpoints(network, request)
    window = WindowOptions(
        window_file=request.window_file,
        make_valid=request.make_valid,
        factor=request.window_factor,
        path_buffer=request.path_buffer,
        on_network=request.on_network,
        keep_clear=request.keep_clear,
    )
    scenario = real_scenario(
        network,
        src,
        dst,
        radius=request.radius,
        cost=request.cost,
        window=window,
        snapping=SnapOptions(snap=request.snap, connector=request.connector),
        sensor=request.sensor,
        penalty_factor=request.penalty_factor,
    )
    return Assembled(scenario, None, tuple(scenario.snaps or (src, dst)))


def _endpoints(network: Any, request: ScenarioRequest) -> tuple[Any, Any]:
    """Snap the requested endpoints within ``max_snap`` (default: the corner nodes).

    Given points snap onto the largest (strongly) connected component only.
    """
    corners = default_endpoints(network)
    onto = request.snap or default_snap(network)
    out = []
    for name, point, default in zip(request.names, (request.source, request.target), corners,
                                    strict=True):  # fmt: skip
        if point is None:
            out.append(default)
            continue
        snap = snap_point(network, (point[0], point[1]), name=name,
                          max_distance=request.max_snap, largest_only=True, onto=onto)  # fmt: skip
        out.append(snap)
    return out[0], out[1]
