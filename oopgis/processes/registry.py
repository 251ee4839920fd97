"""The one registry of named point patterns: their process class, kind and parameters.

The command line, sweep designs, compositions, the analysis and the QGIS plugin (through a
generated JSON mirror, :func:`registry_json`) all read the pattern names and parameters here.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..errors import InvalidParameterError

if TYPE_CHECKING:
    from .base import PointProcess

__all__ = [
    "CLUSTER_PATTERNS",
    "COUNT_PATTERNS",
    "PATTERNS",
    "PARAMETERS",
    "Parameter",
    "PatternSpec",
    "get_pattern",
    "process_from_name",
    "registry_json",
]


@dataclass(frozen=True)
class Parameter:
    """A pattern parameter besides the counts.

    Attributes
    ----------
    name : str
        Keyword (and CLI option ``--name``, design key).
    integer : bool
        Integer-valued (else real).
    minimum, maximum : float or None
        Closed range (``None``: unbounded); ``positive`` makes the minimum exclusive.
    positive : bool
        Strictly above ``minimum``.
    default : float or None
        Value when not given (``None``: required, or the process's own default).
    required : bool
        The pattern cannot be built without it.
    help : str
        One line for the CLI, the plugin and the documentation.
    """

    name: str
    help: str
    integer: bool = False
    minimum: float | None = 0.0
    maximum: float | None = None
    positive: bool = False
    default: float | None = None
    required: bool = False


@dataclass(frozen=True)
class PatternSpec:
    """A named pattern.

    Attributes
    ----------
    name : str
        The name users type (``--pattern NAME``, ``pattern = "NAME"``).
    process_ref : type or str
        Its :class:`~oopgis.processes.PointProcess` class, or ``"module:Class"`` of
        :mod:`oopgis.processes` imported on first use of :attr:`process` (so that the CLI's
        help and the plugin read the registry without compiling a sampler).
    kind : {"count", "cluster"}
        Counted patterns take ``n`` / ``n_true`` / ``n_false``; cluster patterns have random
        counts and take a ``true_share``.
    parameters : tuple of Parameter
        Its parameters besides the counts, in display order.
    summary : str
        One line describing it.
    diagnostics : tuple of str
        Integer sampler diagnostics that sweeps record per trial (a column each, summed over
        the field's patterns), e.g. Strauss's residual ``close_pairs``.
    """

    name: str
    process_ref: type | str
    kind: str
    parameters: tuple[Parameter, ...]
    summary: str
    diagnostics: tuple[str, ...] = ()

    @property
    def process(self) -> type:
        """The pattern's :class:`~oopgis.processes.PointProcess` class."""
        ref = self.process_ref
        if isinstance(ref, str):
            module, _, attr = ref.partition(":")
            ref = getattr(importlib.import_module(f".{module}", __package__), attr)
        return ref

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """Names of :attr:`parameters`."""
        return tuple(p.name for p in self.parameters)

    @property
    def required(self) -> tuple[str, ...]:
        """Names of the required parameters."""
        return tuple(p.name for p in self.parameters if p.required)


#: Every pattern parameter by name (a name means the same thing in every pattern that has it).
PARAMETERS: dict[str, Parameter] = {
    p.name: p
    for p in (
        Parameter("d", "strauss: interaction distance", required=True),
        Parameter("gamma", "strauss: interaction parameter in [0, 1]", maximum=1.0,
                  required=True),
        Parameter("proposals", "strauss: Metropolis-Hastings proposals (default 300 n, "
                  "1000 n when gamma = 0)", integer=True),
        Parameter("kappa", "matern/thomas: expected number of parents in the window",
                  required=True),
        Parameter("r0", "matern: cluster radius", positive=True, required=True),
        Parameter("sigma", "thomas: offspring standard deviation", positive=True,
                  required=True),
        Parameter("mu", "matern/thomas: mean offspring per parent (10)", default=10.0),
    )
}  # fmt: skip


def _params(*names: str) -> tuple[Parameter, ...]:
    return tuple(PARAMETERS[n] for n in names)


#: The named patterns, in the order they are listed to users.
PATTERNS: dict[str, PatternSpec] = {
    s.name: s
    for s in (
        PatternSpec("uniform", "base:Uniform", "count", (),
                    "binomial: n independent uniform points"),
        PatternSpec("poisson", "base:Poisson", "count", (),
                    "homogeneous Poisson (counts are expected)"),
        PatternSpec("strauss", "strauss:Strauss", "count", _params("d", "gamma", "proposals"),
                    "Strauss conditioned on n points (regular; gamma = 0 is a hard core)",
                    diagnostics=("close_pairs",)),
        PatternSpec("matern", "cluster:MaternCluster", "cluster", _params("kappa", "r0", "mu"),
                    "Matérn cluster (clustered; uniform offspring in a disk of radius r0)"),
        PatternSpec("thomas", "cluster:Thomas", "cluster", _params("kappa", "sigma", "mu"),
                    "Thomas cluster (clustered; Gaussian offspring of sd sigma)"),
    )
}  # fmt: skip

#: Patterns with given counts, and patterns with random (cluster) counts.
COUNT_PATTERNS = tuple(k for k, s in PATTERNS.items() if s.kind == "count")
CLUSTER_PATTERNS = tuple(k for k, s in PATTERNS.items() if s.kind == "cluster")

_ALIASES = {"binomial": "uniform"}


def get_pattern(name: str, *, error: type[Exception] = InvalidParameterError) -> PatternSpec:
    """Return the pattern called ``name`` (case-insensitive; ``binomial`` = ``uniform``).

    Parameters
    ----------
    name : str
        Pattern name.
    error : type
        Exception raised for an unknown name (the designs raise their own).

    Returns
    -------
    PatternSpec
    """
    key = str(name).lower()
    key = _ALIASES.get(key, key)
    try:
        return PATTERNS[key]
    except KeyError:
        msg = f"unknown pattern {name!r}; choose one of {', '.join(PATTERNS)}"
        raise error(msg) from None


def process_from_name(name: str, **params: Any) -> PointProcess:
    """Build a process from its name and its class's keywords.

    Parameters
    ----------
    name : str
        ``uniform`` (or ``binomial``), ``poisson``, ``strauss``, ``matern`` or ``thomas``.
    **params
        Keywords of the process class (e.g. ``n``, ``d``, ``gamma`` for Strauss).

    Returns
    -------
    PointProcess
    """
    return get_pattern(name).process(**params)


def registry_json() -> list[dict]:
    """Return the registry as plain data (the QGIS plugin's generated ``patterns.json``)."""
    return [
        {
            "name": s.name,
            "kind": s.kind,
            "summary": s.summary,
            "parameters": [
                {
                    "name": p.name,
                    "help": p.help,
                    "integer": p.integer,
                    "minimum": p.minimum,
                    "maximum": p.maximum,
                    "positive": p.positive,
                    "default": p.default,
                    "required": p.required,
                }  # fmt: skip
                for p in s.parameters
            ],
        }
        for s in PATTERNS.values()
    ]
