"""Compare placements: several obstacle patterns on one scenario with common random numbers.

Every placement is run on the same network, the same endpoints, the same window and the same
obstacle defaults (radius, cost, sensor, penalty factor). Replicate ``r`` of every placement
draws from the same keyed streams (see :func:`compare_streams`), so the paired differences
between placements are computed on shared randomness wherever the compositions allow it:

- ``centres`` = ``trial_rng(seed, r, 0)``: the composition's pattern and, in single-pattern
  mode, its true subset (:meth:`~oopgis.obstacles.Composition.sample_centers`). Placements
  with the same process, parameters and counts get the same centres and truths; placements
  with different processes start their own pattern from the same stream state, which couples
  nothing in particular;
- ``true_marks`` = ``trial_rng(seed, r, 1)`` and ``false_marks`` = ``trial_rng(seed, r, 2)``:
  one uniform per obstacle, in id order within its type, turned into its mark by the inverse
  Beta CDF of the sensor. The ``j``-th true (false) obstacle of every placement gets the same
  uniform, hence the same mark whenever the sensors agree, whatever the process;
- ``radii`` = ``trial_rng(seed, r, 3)``: the draw of a :class:`~oopgis.obstacles.RadiusSet`
  (one integer per obstacle in id order), when the scenario's radius is one.

A placement without obstacles (``pattern = "none"``) is deterministic: its replicates are the
obstacle-free shortest path. The marks have the sensor's Beta laws, as
:func:`~oopgis.obstacles.sample_field` draws them, but by inversion from their own streams, so
a compare replicate is not the same realization as ``oopgis route --seed S`` replicate ``r``.
"""

from __future__ import annotations

import math
import re
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .._files import read_toml
from .._interrupt import deferred
from ..errors import InputFileError, InvalidParameterError
from ..obstacles import (
    Composition,
    ObstacleField,
    SensorModel,
    composition_from_mapping,
    field_from_draws,
)
from ..scenarios import CaseStudy, Scenario, load_scenario
from .intervals import (
    bootstrap_mean_interval,
    count_mean_interval,
    interval_rng,
    interval_summary,
    student_mean_interval,
)
from .trials import Realization, _check_policy, traverse, trial_rng, wilson_interval

__all__ = [
    "COMPARE_COLUMNS",
    "CompareResult",
    "CompareSpec",
    "Placement",
    "compare_placements",
    "compare_streams",
    "compare_intervals",
    "compare_table",
    "load_compare",
    "parse_placement",
    "placement_from_spec",
    "sample_crn_field",
    "unique_labels",
]

#: The per-run columns :func:`compare_table` summarises (over reached runs).
COMPARE_COLUMNS = ("cost", "length", "disambiguation_cost", "n_disambiguations")

#: A placement label: it prefixes GeoPackage layer names, so an identifier.
_LABEL_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")

#: Spec keys that are numbers (the rest of a placement spec: ``mode``).
_INT_KEYS = ("n_true", "n_false", "n", "proposals")


@dataclass(frozen=True)
class Placement:
    """One placement of a compare: a label, its composition and the parameters it came from.

    Attributes
    ----------
    label : str
        An identifier (letters, digits, ``_``; not starting with a digit), unique in a compare.
    composition : Composition or None
        ``None`` for the obstacle-free baseline (``pattern = "none"``).
    spec : dict
        ``pattern`` and the :func:`~oopgis.obstacles.composition_from_mapping` keys.
    """

    label: str
    composition: Composition | None
    spec: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.label, str) or not _LABEL_RE.match(self.label):
            msg = (
                f"placement label {self.label!r} must be an identifier (letters, digits, _, "
                "not starting with a digit): it prefixes the GeoPackage layer names"
            )
            raise InvalidParameterError(msg)

    @property
    def description(self) -> str:
        """The spec as one line, e.g. ``strauss n=12 n_true=6 d=250 gamma=0``."""
        spec = dict(self.spec)
        pattern = str(spec.pop("pattern", "none"))
        return " ".join([pattern, *(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                                    for k, v in spec.items())])  # fmt: skip


@dataclass(frozen=True)
class CompareResult:
    """What :func:`compare_placements` returns.

    Attributes
    ----------
    placements : tuple of Placement
        In the order given; the first is the reference of the paired differences.
    runs : pandas.DataFrame
        One row per (placement, replicate): ``placement``, ``rep``, ``seed``, ``n_true``,
        ``n_false``, ``cost``, ``length``, ``disambiguation_cost``, ``n_disambiguations``,
        ``replans``, ``status``, ``policy``.
    table : pandas.DataFrame
        :func:`compare_table` of ``runs``.
    first : dict of str to Realization
        Replicate 0 of each placement (for maps and the GeoPackage).
    seed, reps : int
        Root seed and replicates per placement.
    seconds : float
        Wall time of the runs.
    """

    placements: tuple[Placement, ...]
    runs: pd.DataFrame
    table: pd.DataFrame
    first: dict[str, Realization]
    seed: int
    reps: int
    seconds: float = 0.0


@dataclass(frozen=True)
class CompareSpec:
    """A compare file loaded: its case study and the ``[compare]`` table.

    Attributes
    ----------
    case : CaseStudy
        The scenario file (network, endpoints, window, obstacle defaults, placements).
    placements : tuple of Placement
        The placements to compare, in the ``[compare] placements`` order (default: every
        placement of the file, in file order).
    reps : int or None
        ``[compare] reps`` (``None``: not given).
    seed : int
        ``[compare] seed``, else the file's ``seed``.
    reference : dict
        ``[compare] reference``: figures to compare with (free-form, e.g. the paper's).
    """

    case: CaseStudy
    placements: tuple[Placement, ...]
    reps: int | None
    seed: int
    reference: dict = field(default_factory=dict)


# -- placements ------------------------------------------------------------------------------------


def _spec_value(key: str, text: str, where: str) -> Any:
    """Parse one ``key=value`` of a placement spec (integers for counts, text for mode)."""
    if key == "mode":
        return text
    try:
        return int(text) if key in _INT_KEYS else float(text)
    except ValueError:
        kind = "an integer" if key in _INT_KEYS else "a number"
        msg = f"{where}: {key} must be {kind}, got {text!r}"
        raise InvalidParameterError(msg) from None


def parse_placement(text: str, window: Any, *, label: str | None = None) -> Placement:
    """Parse a placement spec ``[LABEL:]PATTERN [key=value ...]`` on a window.

    The keys are those of :func:`~oopgis.obstacles.composition_from_mapping` (``n_true``,
    ``n_false``, ``n``, ``true_share``, ``mode``, ``d``, ``gamma``, ``proposals``,
    ``kappa``, ``r0``, ``sigma``, ``mu``; ``-`` and ``_`` alike); ``none`` is the
    obstacle-free baseline. E.g. ``regular:strauss n=12 n_true=6 d=250 gamma=0``.

    Parameters
    ----------
    text : str
        The spec.
    window : Window
        The insertion window (for expected counts).
    label : str, optional
        The label when the spec has none (default: the pattern name).

    Returns
    -------
    Placement

    Raises
    ------
    oopgis.errors.InvalidParameterError
        An empty spec, a token that is not ``key=value``, a bad value, a label that is not an
        identifier, or what :func:`~oopgis.obstacles.build_composition` refuses.
    """
    where = f"placement {text!r}"
    tokens = str(text).split()
    if not tokens:
        msg = "a placement spec must name a pattern, e.g. 'strauss n=12 d=250 gamma=0'"
        raise InvalidParameterError(msg)
    head = tokens[0]
    if ":" in head:
        label, head = head.split(":", 1)
    spec: dict[str, Any] = {"pattern": head.lower()}
    for token in tokens[1:]:
        key, sep, value = token.partition("=")
        if not sep or not key or not value:
            msg = f"{where}: {token!r} is not key=value"
            raise InvalidParameterError(msg)
        key = key.lower().replace("-", "_")
        if key in spec:  # the last would silently win
            msg = f"{where}: {key} is given twice"
            raise InvalidParameterError(msg)
        spec[key] = _spec_value(key, value, where)
    return placement_from_spec(label or spec["pattern"], spec, window, where=where)


def placement_from_spec(
    label: str, spec: Mapping[str, Any], window: Any, *, where: str | None = None
) -> Placement:
    """Build a placement from ``pattern`` and its keywords (as a scenario file holds them).

    Parameters
    ----------
    label : str
        The placement's label (an identifier).
    spec : mapping
        ``pattern`` (``none`` for no obstacles) and
        :func:`~oopgis.obstacles.composition_from_mapping` keys.
    window : Window
        The insertion window.
    where : str, optional
        What to name in error messages (default: the label).

    Returns
    -------
    Placement

    Raises
    ------
    oopgis.errors.InvalidParameterError
        A missing pattern, or what :func:`~oopgis.obstacles.build_composition` refuses.
    """
    params = dict(spec)
    if "pattern" not in params:
        msg = f"placement {label!r} needs a pattern"
        raise InvalidParameterError(msg)
    pattern = str(params.pop("pattern")).lower()
    if pattern == "none":
        if params:
            msg = f"placement {label!r}: pattern none takes no parameters, got {sorted(params)}"
            raise InvalidParameterError(msg)
        return Placement(label, None, {"pattern": "none"})
    try:
        composition = composition_from_mapping(pattern, window, params)
    except TypeError as exc:  # an unknown keyword
        msg = f"{where or f'placement {label!r}'}: {exc}"
        raise InvalidParameterError(msg) from None
    except InvalidParameterError as exc:
        msg = f"{where or f'placement {label!r}'}: {exc}"
        raise InvalidParameterError(msg) from None
    return Placement(label, composition, {"pattern": pattern, **params})


def unique_labels(placements: Sequence[Placement]) -> tuple[Placement, ...]:
    """Make the labels unique: a repeated label gets ``_2``, ``_3``… (in order).

    Parameters
    ----------
    placements : sequence of Placement

    Returns
    -------
    tuple of Placement
    """
    seen: dict[str, int] = {}
    out = []
    taken = {p.label for p in placements}
    for p in placements:
        if p.label not in seen:
            seen[p.label] = 1
            out.append(p)
            continue
        k = seen[p.label]
        while f"{p.label}_{k + 1}" in taken:
            k += 1
        seen[p.label] = k + 1
        label = f"{p.label}_{k + 1}"
        taken.add(label)
        out.append(Placement(label, p.composition, p.spec))
    return tuple(out)


def load_compare(
    path: str | Path,
    *,
    data_dir: str | Path | None = None,
    network_cache: str | Path | None = None,
) -> CompareSpec:
    """Load a compare file (a scenario file with a ``[compare]`` table), by name or path.

    A compare file is a scenario file (see :func:`~oopgis.scenarios.load_scenario`; shipped
    ones are listed by ``oopgis scenarios``, e.g. ``aguascalientes-compare``) whose optional
    ``[compare]`` table holds ``placements`` (placement names of the file, in the order to
    compare; the first is the reference), ``reps``, ``seed`` and ``reference`` (free-form
    figures). Without the table every placement of the file is compared, in file order.

    Parameters
    ----------
    path : str or pathlib.Path
        A shipped scenario's name or a scenario file.
    data_dir, network_cache : str or pathlib.Path, optional
        See :func:`~oopgis.scenarios.load_scenario` (``network_cache``: built networks of
        file sources are read back from this folder).

    Returns
    -------
    CompareSpec

    Raises
    ------
    oopgis.errors.InputFileError
        A bad ``[compare]`` table (unknown keys, an unknown placement, a bad count).
    """
    case = load_scenario(path, data_dir=data_dir, network_cache=network_cache)
    table = _compare_table_of(case)
    names = table.get("placements", list(case.placements))
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        msg = f"{case.path}: [compare] placements must be a non-empty list of placement names"
        raise InputFileError(msg)
    unknown = [n for n in names if n not in case.placements]
    if unknown:
        msg = (
            f"{case.path}: [compare] placements {unknown} are not in the file's placements "
            f"({', '.join(case.placements)})"
        )
        raise InputFileError(msg)
    placements = tuple(
        placement_from_spec(n, case.placements[n], case.scenario.window) for n in names
    )
    reps = table.get("reps")
    if reps is not None and (isinstance(reps, bool) or not isinstance(reps, int) or reps < 1):
        msg = f"{case.path}: [compare] reps must be a positive integer, got {reps!r}"
        raise InputFileError(msg)
    seed = table.get("seed", case.seed)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        msg = f"{case.path}: [compare] seed must be a non-negative integer, got {seed!r}"
        raise InputFileError(msg)
    return CompareSpec(case, placements, reps, seed, dict(table.get("reference", {})))


def _compare_table_of(case: CaseStudy) -> dict[str, Any]:
    """Return the ``[compare]`` table of a case study's file (empty when there is none)."""
    if case.path is None:
        return {}
    spec = read_toml(case.path, what="scenario file")
    table = spec.get("compare", {})
    if not isinstance(table, dict):
        msg = f"{case.path}: compare must be a table ([compare])"
        raise InputFileError(msg)
    stray = sorted(set(table) - {"placements", "reps", "seed", "reference"})
    if stray:
        msg = f"{case.path}: unknown [compare] key(s) {', '.join(stray)}"
        raise InputFileError(msg)
    return dict(table)


# -- common random numbers -------------------------------------------------------------------------


def compare_streams(seed: int, rep: int) -> dict[str, np.random.Generator]:
    """Return the keyed streams of replicate ``rep``, shared by every placement.

    Parameters
    ----------
    seed : int
        Root seed.
    rep : int
        Replicate.

    Returns
    -------
    dict of str to numpy.random.Generator
        ``centres`` (``trial_rng(seed, rep, 0)``), ``true_marks`` (``…, 1``),
        ``false_marks`` (``…, 2``) and ``radii`` (``…, 3``); see the module docstring.
    """
    keys = ("centres", "true_marks", "false_marks", "radii")
    return {k: trial_rng(seed, rep, i) for i, k in enumerate(keys)}


def _crn_marks(truth: np.ndarray, sensor: SensorModel, streams: dict) -> np.ndarray:
    """Invert shared uniforms into marks: the j-th obstacle of a type takes uniform j."""
    from scipy.special import betaincinv

    p = np.zeros(len(truth))
    for is_true, key, (a, b) in (
        (True, "true_marks", sensor.true_beta),
        (False, "false_marks", sensor.false_beta),
    ):
        idx = np.flatnonzero(truth == is_true)
        if len(idx):
            u = streams[key].random(len(idx))
            p[idx] = np.clip(betaincinv(a, b, u), 0.0, 1.0)
    return p


def sample_crn_field(
    scenario: Scenario, composition: Composition | None, seed: int, rep: int
) -> ObstacleField:
    """Sample replicate ``rep`` of a placement from the shared streams of :func:`compare_streams`.

    Parameters
    ----------
    scenario : Scenario
        Window, radius, cost and sensor.
    composition : Composition or None
        The placement (``None``: no obstacles).
    seed, rep : int
        Root seed and replicate.

    Returns
    -------
    ObstacleField
    """
    window = scenario.window
    if composition is None:
        return ObstacleField.empty(crs=window.crs)
    streams = compare_streams(seed, rep)
    centers, truth, diag = composition.sample_centers(window, streams["centres"])
    p = _crn_marks(truth, scenario.sensor, streams)
    return field_from_draws(
        centers,
        truth,
        p,
        diag,
        window.crs,
        radius=scenario.radius,
        cost=scenario.cost,
        rng=streams["radii"],
    )


# -- running ---------------------------------------------------------------------------------------


def compare_placements(
    scenario: Scenario,
    placements: Sequence[Placement],
    *,
    reps: int = 1,
    seed: int = 0,
    policy: str = "rd",
    progress: Callable[[int, int], None] | None = None,
) -> CompareResult:
    """Run every placement ``reps`` times on one scenario with common random numbers.

    Replicate ``r`` of every placement samples from :func:`compare_streams` ``(seed, r)``
    (see the module docstring for what is shared) and is traversed from the scenario's
    source to its target with ``policy``.

    Parameters
    ----------
    scenario : Scenario
        Network, endpoints, window and obstacle defaults, the same for every placement.
    placements : sequence of Placement
        At least one, labels unique; the first is the reference of the paired differences.
    reps : int
        Replicates per placement (default 1).
    seed : int
        Root seed.
    policy : {"rd", "optimistic", "clairvoyant"}
        Traversal policy.
    progress : callable, optional
        ``progress(done, total)`` after each run (``total = reps * len(placements)``).

    Returns
    -------
    CompareResult

    Raises
    ------
    oopgis.errors.InvalidParameterError
        No placement, repeated labels, a bad ``reps``, ``seed`` or ``policy``.
    """
    placements = tuple(placements)
    if not placements:
        msg = "compare needs at least one placement"
        raise InvalidParameterError(msg)
    labels = [p.label for p in placements]
    if len(set(labels)) != len(labels):
        msg = f"placement labels must be unique, got {labels}"
        raise InvalidParameterError(msg)
    if isinstance(reps, bool) or not isinstance(reps, (int, np.integer)) or reps < 1:
        msg = f"reps must be a positive integer, got {reps!r}"
        raise InvalidParameterError(msg)
    _check_policy(policy)
    trial_rng(seed, 0)  # validates the seed
    t0 = time.perf_counter()
    rows: list[dict[str, Any]] = []
    first: dict[str, Realization] = {}
    total, done = int(reps) * len(placements), 0
    for rep in range(int(reps)):
        for p in placements:
            t1 = time.perf_counter()
            with deferred():  # Ctrl-C stops between runs, never inside a compiled kernel
                fld = sample_crn_field(scenario, p.composition, seed, rep)
                trav = traverse(scenario, fld, policy=policy)
            if rep == 0:
                first[p.label] = Realization(fld, trav, time.perf_counter() - t1)
            row = {"placement": p.label, "rep": rep, "seed": seed, "n_true": fld.n_true,
                   "n_false": fld.n_false}  # fmt: skip
            rows.append({**row, **trav.summary(), "policy": trav.policy})
            done += 1
            if progress is not None:
                progress(done, total)
    runs = pd.DataFrame(rows)
    fixed = [p.label for p in placements if p.composition is None]  # the same run every time
    table = compare_table(runs, [p.label for p in placements], seed=int(seed), fixed=fixed)
    table.insert(1, "pattern", [p.description for p in placements])
    return CompareResult(
        placements, runs, table, first, int(seed), int(reps), time.perf_counter() - t0
    )


# -- summary ---------------------------------------------------------------------------------------


def compare_intervals(*, level: float = 0.95, seed: int | None = None) -> dict[str, Any]:
    """Say which interval each column of :func:`compare_table` has (the JSON's ``intervals``).

    Parameters
    ----------
    level : float
        Confidence level of the intervals.
    seed : int, optional
        The compare's root seed (the bootstrap resamples are drawn from it).

    Returns
    -------
    dict
        See :func:`~oopgis.experiment.intervals.interval_summary`.
    """
    return interval_summary(("reached_share", *COMPARE_COLUMNS, "diff_cost"), level=level,
                            seed=seed)  # fmt: skip


def compare_table(
    runs: pd.DataFrame,
    labels: Sequence[str] | None = None,
    *,
    level: float = 0.95,
    seed: int | None = None,
    fixed: Sequence[str] = (),
) -> pd.DataFrame:
    """Summarise compare runs: one row per placement, paired differences to the first.

    Parameters
    ----------
    runs : pandas.DataFrame
        One row per (placement, replicate), as :attr:`CompareResult.runs`.
    labels : sequence of str, optional
        The placements in order (default: their order of appearance); the first is the
        reference.
    level : float
        Confidence level of the intervals (default 0.95).
    seed : int, optional
        Root seed of the bootstrap resamples (default: the runs' ``seed`` column, else 0);
        the same seed gives the same intervals.
    fixed : sequence of str
        Placements whose runs are all alike by construction (the obstacle-free baseline):
        their intervals have no width (an exact Poisson bound above zero disambiguations
        would suggest a chance the baseline has none).

    Returns
    -------
    pandas.DataFrame
        One row per placement:

        - ``placement``, ``reps``, ``reached``, ``reached_share`` and its Wilson score
          interval ``reached_share_lo``/``_hi``;
        - for ``cost``, ``length``, ``disambiguation_cost``, ``n_disambiguations``:
          ``<col>_mean`` and the interval of the mean ``<col>_lo``/``<col>_hi`` **over the
          placement's reached runs**, inside the quantity's support
          (:mod:`~oopgis.experiment.intervals`: bootstrap percentile for the costs and the
          length, :data:`~oopgis.experiment.intervals.BOOTSTRAP_RESAMPLES` resamples drawn
          from ``interval_rng(seed, placement)``; exact Poisson scaled by the over-dispersion
          for N_dis; :func:`compare_intervals` names them); NaN bounds below two reached
          runs, all NaN with none;
        - ``unreachable`` and ``unreachable_cost_mean``: runs that ended unreachable and the
          mean of their partial costs, apart (NaN when none);
        - ``paired`` (replicates reached under both this placement and the first),
          ``diff_cost_mean``, ``diff_cost_lo``, ``diff_cost_hi``: the mean of the paired
          differences ``cost - cost(first)`` over those replicates and its symmetric
          Student-t interval (a difference may be negative; 0 with no width for the first
          placement itself);
        - ``over``: ``"reached runs"``, what the statistics are over.

    Raises
    ------
    oopgis.errors.InvalidParameterError
        An empty table, or a label without runs.
    """
    if len(runs) == 0:
        msg = "cannot summarise an empty compare table"
        raise InvalidParameterError(msg)
    labels = list(dict.fromkeys(runs["placement"])) if labels is None else list(labels)
    missing = [lab for lab in labels if not (runs["placement"] == lab).any()]
    if missing:
        msg = f"no runs of placement(s) {missing}"
        raise InvalidParameterError(msg)
    if seed is None:
        seeds = list(runs["seed"].unique()) if "seed" in runs else []
        seed = int(seeds[0]) if len(seeds) == 1 else 0
    ref = runs[runs["placement"] == labels[0]].set_index("rep")
    rows = [_placement_row(runs[runs["placement"] == lab], ref, level, interval_rng(seed, lab))
            for lab in labels]  # fmt: skip
    for lab, row in zip(labels, rows, strict=True):
        row["placement"] = lab
        if lab in fixed and row["reached"] > 1:
            for col in COMPARE_COLUMNS:
                row[f"{col}_lo"] = row[f"{col}_hi"] = row[f"{col}_mean"]
    out = pd.DataFrame(rows)
    return out[["placement", *[c for c in out.columns if c != "placement"]]]


def _placement_row(
    sub: pd.DataFrame, ref: pd.DataFrame, level: float, rng: np.random.Generator
) -> dict[str, Any]:
    """One placement's row of :func:`compare_table` (``rng``: its bootstrap resamples)."""
    reached = (sub["status"] == "reached").to_numpy()
    k, n = int(reached.sum()), len(sub)
    lo, hi = wilson_interval(k, n, level=level)
    row: dict[str, Any] = {"reps": n, "reached": k, "reached_share": k / n,
                           "reached_share_lo": lo, "reached_share_hi": hi}  # fmt: skip
    values = sub[list(COMPARE_COLUMNS)].to_numpy(dtype=float)[reached]
    means = [float(np.mean(values[:, j])) if k else math.nan for j in range(values.shape[1])]
    counts = COMPARE_COLUMNS.index("n_disambiguations")
    boot = [j for j in range(len(COMPARE_COLUMNS)) if j != counts]  # one set of resamples
    blo, bhi = bootstrap_mean_interval(values[:, boot], rng=rng, level=level)
    bounds = {COMPARE_COLUMNS[j]: (lo, hi)
              for j, lo, hi in zip(boot, blo.tolist(), bhi.tolist(), strict=True)}  # fmt: skip
    bounds["n_disambiguations"] = count_mean_interval(values[:, counts], level=level)
    for col, mean in zip(COMPARE_COLUMNS, means, strict=True):
        clo, chi = bounds[col]
        row.update({f"{col}_mean": mean, f"{col}_lo": clo, f"{col}_hi": chi})
    unreachable = (sub["status"] == "unreachable").to_numpy()
    row["unreachable"] = int(unreachable.sum())
    costs = sub["cost"].to_numpy(dtype=float)[unreachable]
    row["unreachable_cost_mean"] = float(costs.mean()) if len(costs) else math.nan
    mine = sub.set_index("rep")
    common = mine.index.intersection(ref.index)
    both = common[(mine.loc[common, "status"] == "reached").to_numpy()
                  & (ref.loc[common, "status"] == "reached").to_numpy()]  # fmt: skip
    diff = mine.loc[both, "cost"].to_numpy(dtype=float) - ref.loc[both, "cost"].to_numpy(float)
    dmean, dlo, dhi = student_mean_interval(diff, level=level)
    row.update(paired=len(both), diff_cost_mean=dmean, diff_cost_lo=dlo, diff_cost_hi=dhi)
    row["over"] = "reached runs"
    return row
