"""Sweep designs: a pattern, a parameter grid, a composition and its obstacles, from TOML."""

from __future__ import annotations

import functools
import hashlib
import itertools
import json
import math
import os
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._files import read_toml
from ..datasets import design_file, resolve_data_path, scenarios
from ..errors import DesignError, InputFileError, OopgisError
from .design_checks import (
    _OBSTACLE_KEYS,
    _TOP_KEYS,
    CLUSTER,
    COMPOSITIONS,
    COUNT_PARAMS,
    INTEGER_KEYS,
    MAX_TRIALS,
    PATTERN_PARAMS,
    PATTERNS,
    RD_OPTIONS,
    _fail,
    _unknown,
    _validate,
)

__all__ = [
    "CLUSTER",
    "COMPOSITIONS",
    "COUNT_PARAMS",
    "INTEGER_KEYS",
    "MAX_TRIALS",
    "PATTERNS",
    "PATTERN_PARAMS",
    "Design",
    "Obstacles",
    "load_design",
]


@dataclass(frozen=True)
class Obstacles:
    """Disk sizes, costs and sensor marks of a design.

    Either one ``radius`` and ``cost`` for every disk, or ``radii`` with paired ``costs``: each
    disk's radius drawn uniformly from ``radii`` (paper §4.3: (3, 4.5, 6, 7.5) with costs
    (3, 5, 7, 9)). ``radius`` and ``cost`` may also be grid parameters. ``marks`` is
    ``"sampled"`` (Beta draws, default) or ``"mean"`` (every mark its law's mean; see
    :func:`~oopgis.obstacles.sample_field`).
    """

    radius: float = 4.5
    cost: float = 5.0
    radii: tuple[float, ...] | None = None
    costs: tuple[float, ...] | None = None
    true_beta: tuple[float, float] = (6.0, 2.0)
    false_beta: tuple[float, float] = (2.0, 6.0)
    marks: str = "sampled"


@dataclass(frozen=True)
class Design:
    """A Monte Carlo sweep: every combination of a parameter grid, ``replications`` times.

    Cells are the grid's combinations in canonical order: :func:`itertools.product` over the
    grid's keys in the order given (the last key varies fastest). Trial ``(cell, rep)`` draws
    all its randomness from ``trial_rng(seed, cell, rep)``, so its row does not depend on the
    backend, the worker count or the chunking.

    Parameters
    ----------
    pattern : str
        ``uniform``, ``poisson``, ``strauss``, ``matern`` or ``thomas``.
    grid : dict
        Parameter name → sequence of values (at least one key, no empty list).
    composition : {"false", "true", "mixed"}
        False alarms only, true obstacles only, or both. Counted patterns take ``n_false``
        (false), ``n_true`` (true), or for mixed ``n`` with ``n_true`` or ``true_share``, or
        ``n_true`` with ``n_false``. Cluster patterns (random counts) take ``true_share``
        (mixed only; default ½).
    replications : int
        Trials per cell (>= 1).
    seed : int
        Root seed (>= 0).
    parameters : dict
        Fixed parameter values (anything a grid may hold).
    mode : {"single", "independent"}
        Mixed counted designs: one pattern with ``n_true`` of its points chosen as true (the
        paper's case, default) or one independent pattern per type.
    obstacles : Obstacles
        Radii, costs and sensor marks.
    network : dict
        ``kind = "lattice"`` (the default) and
        :func:`~oopgis.sources.lattice.paper_scenario` keywords: ``size``, ``spacing``,
        ``source``, ``target``, ``window``, ``penalty_factor``; or ``kind = "scenario"`` and
        ``scenario``, a case-study scenario by name (``oopgis scenarios``) or file
        (:func:`~oopgis.scenarios.load_scenario`; :func:`load_design` resolves a file inside
        the design's folder): its network, endpoints and window (and its
        penalty factor unless ``penalty_factor`` is given), the obstacles and sensor being the
        design's (``radius`` and ``cost`` must then be given: the defaults are the lattice's).
        Both take the RD options ``penalty_mode`` and ``disambiguate_at``
        (:func:`~oopgis.policies.reset_disambiguation`; dropped when they have their default
        value).
    policy : str
        Traversal policy (default ``"rd"``).
    name, description : str
        Labels (not part of the design's identity).
    chunk_size : int, optional
        Trials per chunk (default: chosen by the runner).
    """

    pattern: str
    grid: dict
    composition: str
    replications: int
    seed: int
    parameters: dict = field(default_factory=dict)
    mode: str = "single"
    obstacles: Obstacles = field(default_factory=Obstacles)
    network: dict = field(default_factory=dict)
    policy: str = "rd"
    name: str = "design"
    description: str = ""
    chunk_size: int | None = None

    def __post_init__(self) -> None:
        for key in ("grid", "parameters", "network"):
            if not isinstance(getattr(self, key), Mapping):
                raise _fail(key, "must be a table")
        if not isinstance(self.obstacles, Obstacles):
            raise _fail("obstacles", "must be an Obstacles object")
        checked = _validate(self.to_dict())
        checked["obstacles"] = Obstacles(**checked["obstacles"])
        for k in ("grid", "parameters", "obstacles", "network"):
            object.__setattr__(self, k, checked[k])

    # -- construction and identity ----------------------------------------------------------------
    @classmethod
    def from_dict(cls, data: Mapping) -> Design:
        """Build a design from a mapping shaped like the TOML file (validated).

        Parameters
        ----------
        data : Mapping
            The design's keys: ``pattern``, ``composition``, ``grid``, ``replications`` and
            ``seed`` (required), and the optional ones of the TOML format; the ``obstacles``
            table holds the :class:`Obstacles` fields (lists are read as tuples).

        Returns
        -------
        Design

        Raises
        ------
        oopgis.errors.DesignError
            Not a table, unknown or missing keys, or bad values; the message names the key.
        """
        if not isinstance(data, Mapping):
            raise DesignError(f"a design must be a table of keys, got {type(data).__name__}")
        _unknown("", data, _TOP_KEYS)
        for key in ("pattern", "composition", "grid", "replications", "seed"):
            if key not in data:
                raise _fail(
                    key, "missing (required: pattern, composition, grid, replications, seed)"
                )
        obs = data.get("obstacles", {})
        if not isinstance(obs, Mapping):
            raise _fail("obstacles", "must be a table")
        _unknown("obstacles", obs, _OBSTACLE_KEYS)
        _check_scenario_obstacles(data, obs)
        kw = {k: data[k] for k in data if k != "obstacles"}
        ob_kw: dict[str, Any] = {
            k: (tuple(v) if isinstance(v, list) else v) for k, v in obs.items()
        }
        ob = Obstacles(**ob_kw)
        return cls(obstacles=ob, **kw)

    def to_dict(self) -> dict:
        """Return the design as plain data (the TOML file's shape; JSON-serialisable).

        Returns
        -------
        dict
            Top-level keys, with ``grid``, ``parameters``, ``obstacles`` and ``network``
            tables of lists and numbers; :meth:`from_dict` reads it back.
        """
        ob = self.obstacles
        obs = {
            "radius": ob.radius,
            "cost": ob.cost,
            "true_beta": _listify(ob.true_beta),
            "false_beta": _listify(ob.false_beta),
        }
        if ob.radii is not None or ob.costs is not None:
            obs.update(radii=_listify(ob.radii), costs=_listify(ob.costs))
        if ob.marks != "sampled":  # the default stays out: fingerprints unchanged
            obs["marks"] = ob.marks
        out = {
            "name": self.name,
            "description": self.description,
            "pattern": self.pattern,
            "composition": self.composition,
            "mode": self.mode,
            "replications": self.replications,
            "seed": self.seed,
            "policy": self.policy,
            "grid": {k: _listify(v) for k, v in dict(self.grid).items()},
            "parameters": dict(self.parameters),
            "obstacles": obs,
            "network": {k: _listify(v) for k, v in dict(self.network).items()},
        }
        if self.chunk_size is not None:
            out["chunk_size"] = self.chunk_size
        return out

    @property
    def fingerprint(self) -> str:
        """SHA-256 of everything that determines the rows.

        The name, the description and the chunk size do not enter it.
        """
        d = self.to_dict()
        for k in ("name", "description", "chunk_size"):
            d.pop(k, None)
        inputs = self.input_digests
        if inputs:  # a scenario network: the bytes of every file it reads (lattices: none)
            d["inputs"] = inputs
            # its bytes are hashed: where the file lies does not change the rows (a moved
            # project resumes its sweeps)
            d["network"] = {**d["network"], "scenario": Path(d["network"]["scenario"]).name}
        text = json.dumps(d, sort_keys=False, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    @functools.cached_property
    def input_digests(self) -> dict[str, str]:
        """SHA-256 of each file a scenario network reads (the scenario file and its data).

        Empty for a lattice. Part of :attr:`fingerprint`: a sweep whose scenario or extract
        changed does not resume into the old rows. Read once per design object (the files as
        they were when it was first asked), not at every use of the fingerprint.
        """
        if self.network.get("kind") != "scenario":
            return {}
        from ..scenarios.inputs import inputs_digest, scenario_inputs

        return inputs_digest(scenario_inputs(self.network["scenario"]))

    @property
    def rd_options(self) -> dict[str, str]:
        """``penalty_mode`` and ``disambiguate_at`` of the RD policy, defaults filled in."""
        return {k: self.network.get(k, default) for k, (_, default) in RD_OPTIONS.items()}

    # -- cells and trials -------------------------------------------------------------------------
    @property
    def n_cells(self) -> int:
        """Number of grid combinations."""
        return math.prod(len(v) for v in self.grid.values())

    @property
    def n_trials(self) -> int:
        """``n_cells · replications``."""
        return self.n_cells * self.replications

    @property
    def columns(self) -> tuple[str, ...]:
        """Parameter columns of the rows: grid keys, then fixed parameters."""
        return (*self.grid, *(k for k in self.parameters if k not in self.grid))

    def cell(self, index: int) -> dict:
        """Return the parameters of cell ``index`` (canonical order), fixed parameters included.

        Parameters
        ----------
        index : int
            Cell index, ``0 <= index < n_cells``.

        Returns
        -------
        dict
            Parameter name → value, in :attr:`columns` order.

        Raises
        ------
        oopgis.errors.DesignError
            When ``index`` is outside the grid.
        """
        if not 0 <= index < self.n_cells:
            msg = f"cell index {index} is outside 0..{self.n_cells - 1}"
            raise DesignError(msg)
        out = dict(self.parameters)
        keys = list(self.grid)
        for k in reversed(keys):
            vals = self.grid[k]
            index, j = divmod(index, len(vals))
            out[k] = vals[j]
        return {k: out[k] for k in self.columns}

    def cells(self) -> Iterator[dict]:
        """Yield every cell's parameters, in canonical order.

        Yields
        ------
        dict
            Parameter name → value: the grid's combination, then the fixed parameters.
        """
        fixed = {k: v for k, v in self.parameters.items() if k not in self.grid}
        for combo in itertools.product(*self.grid.values()):
            yield {**dict(zip(self.grid, combo, strict=True)), **fixed}


def _listify(v: Any) -> Any:
    return list(v) if isinstance(v, tuple) else v


def _check_scenario_obstacles(data: Mapping, obs: Mapping) -> None:
    """Refuse a design on a scenario network without its own radius and cost."""
    net = data.get("network", {})
    if not isinstance(net, Mapping) or net.get("kind") != "scenario":
        return
    given: set = set()
    for table in ("grid", "parameters"):
        if isinstance(data.get(table), Mapping):
            given |= set(data[table])
    for key, set_key in (("radius", "radii"), ("cost", "costs")):
        if key not in obs and set_key not in obs and key not in given:
            lattice = getattr(Obstacles, key)
            what = f"a scenario network needs its own (the default {lattice:g} is the lattice's)"
            raise _fail(f"obstacles.{key}", what)


def load_design(path: str | os.PathLike, *, allow_outside: bool = False) -> Design:
    """Read and validate a design by name (``oopgis.datasets.designs()``) or TOML file.

    Parameters
    ----------
    path : str or os.PathLike
        A shipped design's name (``"strauss-false"``) or a TOML file (see ``data/designs/``
        for the paper's designs).
    allow_outside : bool
        Accept a ``network.scenario`` file outside the design's folder and the installed data.
        Default: refuse it (:func:`oopgis.datasets.resolve_data_path`).

    Returns
    -------
    Design
        A ``network.scenario`` naming a file holds its resolved path (relative paths are
        relative to the design's folder); a shipped scenario's name stays a name.

    Raises
    ------
    oopgis.errors.DesignError
        Unreadable or invalid TOML, unknown keys, missing fields or bad values; the one-line
        message names the key.
    oopgis.errors.InputFileError
        A ``network.scenario`` file outside the design's folder and the installed data.
    """
    try:
        p = design_file(path)
    except InputFileError as exc:
        raise DesignError(str(exc)) from None
    data = read_toml(p, what="design", error=DesignError)
    # a file's stem names an unnamed design, made one safe component (it names folders)
    data.setdefault(
        "name", re.sub(r"[^A-Za-z0-9._+-]+", "-", p.stem).lstrip(".-")[:100] or "design"
    )
    _resolve_scenario(data, p, allow_outside=allow_outside)
    try:
        return Design.from_dict(data)
    except DesignError:
        raise
    except (TypeError, OopgisError) as exc:
        msg = f"design {p}: {exc}"
        raise DesignError(msg) from None


def _resolve_scenario(data: Any, path: Path, *, allow_outside: bool) -> None:
    """Resolve a scenario network's file inside the design's folder (shipped names stay)."""
    net = data.get("network") if isinstance(data, Mapping) else None
    if not isinstance(net, dict) or net.get("kind") != "scenario":
        return
    name = net.get("scenario")
    if not isinstance(name, str) or not name.strip():
        return  # Design's checks name the key
    key = name.lower().replace("_", "-")
    if any(s.lower().replace("_", "-") == key for s in scenarios()):
        return
    what = f"design {str(path)!r}: network.scenario"
    resolved = resolve_data_path(name, path.parent, what=what, allow_outside=allow_outside)
    net["scenario"] = str(resolved)
