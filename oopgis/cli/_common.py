"""What the subcommands share: the parser, number parsing, pattern options, sensor, progress."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import Any, NoReturn

from .. import _memory
from ..errors import InvalidParameterError
from ..processes.registry import PARAMETERS, PATTERNS, Parameter

__all__ = [
    "COUNT_KEYS",
    "EXIT_USAGE",
    "PROGRESS_MODES",
    "Parser",
    "Progress",
    "add_pattern_options",
    "add_memory_option",
    "add_progress_option",
    "add_snap_options",
    "apply_memory_option",
    "bounds",
    "composition_from",
    "duration",
    "floats",
    "drop_notes",
    "hold_notes",
    "json_default",
    "note",
    "pair",
    "pattern_given",
    "pattern_info",
    "pattern_keys",
    "pattern_parameters",
    "release_notes",
    "same_file",
    "sensor_from",
]

#: Exit code of user errors (bad options, unreadable inputs, unwritable outputs).
EXIT_USAGE = 2

#: The count and share options of every pattern (the registry holds the other parameters).
COUNT_KEYS = ("n_true", "n_false", "n", "true_share")

#: Choices of ``--progress`` for the commands that draw a bar.
PROGRESS_MODES = ("auto", "bar", "json", "none")


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> NoReturn:  # noqa: D102 - argparse API
        self.exit(EXIT_USAGE, f"oopgis: error: {message}\n")


# -- notes -----------------------------------------------------------------------------------------

#: Notes held back while a command still checks its inputs (``None``: written at once).
_held: list[str] | None = None


def note(text: str) -> None:
    """Write ``oopgis: text`` on stderr, or hold it while the command is still checking.

    A command that fails before its work starts then prints its one error line alone, not
    after snap or warning lines about inputs it went on to refuse.
    """
    if _held is not None:
        _held.append(text)
    else:
        sys.stderr.write(f"oopgis: {text}\n")
        sys.stderr.flush()


def hold_notes() -> None:
    """Hold notes from now on (the CLI's entry point calls this before a command runs)."""
    global _held
    _held = []


def release_notes() -> None:
    """Write the held notes and stop holding (a command calls this once its work starts)."""
    global _held
    held, _held = _held, None
    for text in held or ():
        note(text)


def drop_notes() -> None:
    """Forget the held notes (the command failed; its error line says why)."""
    global _held
    _held = None


# -- numbers ---------------------------------------------------------------------------------------


def _numbers(name: str, text: str, count: int, shape: str) -> tuple[float, ...]:
    """Parse ``count`` comma-separated finite numbers; the message shows ``shape``."""
    parts = str(text).split(",")
    try:
        if len(parts) != count:
            raise ValueError
        values = tuple(float(p) for p in parts)
    except ValueError:
        msg = f"{name} must be {shape}, got {text!r}"
        raise InvalidParameterError(msg) from None
    if not all(math.isfinite(v) for v in values):
        msg = f"{name} must be finite numbers, got {text!r}"
        raise InvalidParameterError(msg)
    return values


def pair(name: str, text: str) -> tuple[float, float]:
    """Parse ``'A,B'`` into two finite numbers.

    Parameters
    ----------
    name : str
        The option, for the error message.
    text : str
        The option's value.

    Returns
    -------
    tuple of float

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Not two comma-separated finite numbers.
    """
    a, b = _numbers(name, text, 2, "two numbers 'A,B'")
    return a, b


def bounds(name: str, text: str) -> tuple[float, float, float, float]:
    """Parse ``'XMIN,YMIN,XMAX,YMAX'`` into four finite numbers.

    Parameters
    ----------
    name : str
        The option, for the error message.
    text : str
        The option's value.

    Returns
    -------
    tuple of float

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Not four comma-separated finite numbers.
    """
    xmin, ymin, xmax, ymax = _numbers(name, text, 4, "four numbers 'XMIN,YMIN,XMAX,YMAX'")
    return xmin, ymin, xmax, ymax


def floats(name: str, text: str | None, count: int) -> tuple[float, ...] | None:
    """Parse ``count`` comma-separated finite numbers (``None`` stays ``None``).

    Parameters
    ----------
    name : str
        The option, for the error message.
    text : str or None
        The option's value.
    count : int
        How many numbers it must hold.

    Returns
    -------
    tuple of float or None

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Not ``count`` comma-separated finite numbers.
    """
    if text is None:
        return None
    return _numbers(name, text, count, f"{count} comma-separated numbers")


def same_file(a: Path, b: Path) -> bool:
    """Whether two output paths name one file (``t.csv`` and ``./t.csv`` alike)."""
    return os.path.realpath(a.expanduser()) == os.path.realpath(b.expanduser())


def duration(seconds: float) -> str:
    """Format a duration for people: seconds, minutes or hours.

    Parameters
    ----------
    seconds : float
        The duration.

    Returns
    -------
    str
        E.g. ``"12.3 s"``, ``"4.5 min"``, ``"2.00 h"``.
    """
    seconds = float(seconds)
    if seconds < 90:
        return f"{seconds:.1f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.2f} h"


def json_default(value: Any) -> Any:
    """``json.dumps`` hook for numpy scalars and arrays.

    Parameters
    ----------
    value : object
        A value ``json`` cannot serialise by itself.

    Returns
    -------
    object
        A Python scalar or list.

    Raises
    ------
    TypeError
        Anything else.
    """
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    msg = f"not JSON serialisable: {type(value).__name__}"
    raise TypeError(msg)


# -- obstacle patterns (from the registry) ---------------------------------------------------------


def pattern_parameters() -> dict[str, Parameter]:
    """Return the registry's pattern parameters, one CLI option each, in display order.

    Returns
    -------
    dict of str to Parameter
        Every registered parameter, then any a registered pattern holds that is not listed in
        the registry's ``PARAMETERS``.
    """
    params = dict(PARAMETERS)
    for spec in PATTERNS.values():
        for p in spec.parameters:
            params.setdefault(p.name, p)
    return params


def pattern_keys() -> tuple[str, ...]:
    """Return the argument names describing a pattern: ``pattern``, counts, parameters.

    Returns
    -------
    tuple of str
    """
    return ("pattern", *COUNT_KEYS, *pattern_parameters())


def add_pattern_options(cmd: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    """Add the ``obstacle pattern`` option group: ``--pattern``, counts and parameters.

    Parameters
    ----------
    cmd : argparse.ArgumentParser
        A subcommand's parser.

    Returns
    -------
    argparse._ArgumentGroup
        The group, for the subcommand's own obstacle options.
    """
    g = cmd.add_argument_group("obstacle pattern")
    g.add_argument(
        "--pattern",
        default=None,
        choices=list(PATTERNS),
        help="point process placing the disk centres (default: uniform)",
    )
    _add_count_options(g)
    for p in pattern_parameters().values():
        option = f"--{p.name.replace('_', '-')}"
        g.add_argument(option, type=int if p.integer else float, help=p.help)
    return g


def _add_count_options(g: argparse._ArgumentGroup) -> None:
    """Add the counts, the true share and the composition mode."""
    g.add_argument(
        "--n-true", type=int, help="true (blocking) obstacles (default: 25; expected for poisson)"
    )
    g.add_argument("--n-false", type=int, help="false alarms (default: 25; expected for poisson)")
    g.add_argument(
        "--n", type=int, help="one pattern of N obstacles, --true-share of them true (default half)"
    )
    g.add_argument(
        "--true-share",
        type=float,
        help="share of true obstacles in a single pattern (--n, matern, thomas; default 0.5)",
    )
    g.add_argument(
        "--composition",
        default="single",
        choices=["single", "independent"],
        help="with --n-true/--n-false: one pattern of n-true + n-false points with n-true "
        "chosen at random as true (the paper's mixed case; default: single), or independent "
        "patterns per type (--n and matern/thomas are always one pattern)",
    )


def composition_from(args: argparse.Namespace, window: Any) -> Any:
    """Build the composition the pattern options describe.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options (see :func:`add_pattern_options`).
    window : Window
        The insertion window.

    Returns
    -------
    Composition
    """
    from ..obstacles import Counts, build_composition

    params = {k: getattr(args, k) for k in pattern_parameters() if getattr(args, k) is not None}
    counts = Counts(mode=args.composition, **{k: getattr(args, k) for k in COUNT_KEYS})
    return build_composition(args.pattern or "uniform", window, counts=counts, params=params)


def pattern_info(args: argparse.Namespace) -> dict[str, Any]:
    """Return the pattern options given, for the run metadata (``pattern``: uniform).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    dict
    """
    keys = ("composition", *pattern_keys())
    info = {k: getattr(args, k) for k in keys if getattr(args, k) is not None}
    info.setdefault("pattern", "uniform")
    return info


def pattern_given(args: argparse.Namespace) -> bool:
    """Whether any pattern option was given.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    bool
    """
    return any(getattr(args, k, None) is not None for k in pattern_keys())


def sensor_from(args: argparse.Namespace) -> Any:
    """Build the sensor model of ``--sensor FILE`` or of ``--true-beta`` and ``--false-beta``.

    ``--sensor`` (where a command has it) reads the Beta laws ``oopgis fit --calibrate``
    wrote; it cannot be combined with ``--true-beta`` / ``--false-beta``, whose unset values
    are the paper's ``6,2`` and ``2,6``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    SensorModel
    """
    from ..obstacles import SensorModel

    path = getattr(args, "sensor", None)
    if path is not None:
        if args.true_beta is not None or args.false_beta is not None:
            msg = "--sensor gives the Beta laws: do not combine it with --true-beta/--false-beta"
            raise InvalidParameterError(msg)
        from ..sensor import read_sensor

        return read_sensor(path)
    return SensorModel(
        true_beta=pair("--true-beta", "6,2" if args.true_beta is None else args.true_beta),
        false_beta=pair("--false-beta", "2,6" if args.false_beta is None else args.false_beta),
    )


# -- endpoints -------------------------------------------------------------------------------------


def add_snap_options(group: Any) -> None:
    """Add ``--snap edge|node`` and ``--connector count|ignore`` (real-network endpoints).

    Parameters
    ----------
    group : argparse.ArgumentParser or argument group
        Where to add them.
    """
    group.add_argument(
        "--snap",
        choices=("edge", "node"),
        default=None,
        help="how --from/--to meet the network: projected onto the nearest edge, which is "
        "split there (edge, the default on real networks, as QGIS's native shortest path and "
        "QNEAT3), or moved to the nearest node (node: the walk starts there)",
    )
    group.add_argument(
        "--connector",
        choices=("count", "ignore"),
        default=None,
        help="--snap edge: walk the straight connector from each point to its projection, "
        "in the route's length and cost (count, default), or start at the projection and "
        "only report the connector (ignore, as QGIS native's cost); obstacles never act on "
        "connectors",
    )


# -- progress --------------------------------------------------------------------------------------


def add_memory_option(group: Any) -> None:
    """Add ``--max-memory SIZE``: the limit the memory guards check estimates against.

    Parameters
    ----------
    group : argparse.ArgumentParser or argument group
        Where to add it.
    """
    group.add_argument(
        "--max-memory",
        metavar="SIZE",
        help="memory limit for large networks, e.g. 32G (default: $OOPGIS_MAX_MEMORY, "
        "else half the physical memory); requests estimated above it are refused up front",
    )


def apply_memory_option(args: argparse.Namespace) -> None:
    """Make ``--max-memory`` the process's limit (worker processes inherit it).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Not a size.
    """
    value = getattr(args, "max_memory", None)
    if value is not None:
        os.environ[_memory.ENV_VAR] = str(_memory.parse_size(value, name="--max-memory"))


def add_progress_option(group: Any, help_text: str) -> None:
    """Add ``--progress {auto,bar,json,none}`` (default ``auto``).

    Parameters
    ----------
    group : argparse.ArgumentParser or argument group
        Where to add it.
    help_text : str
        Its help text.
    """
    group.add_argument("--progress", default="auto", choices=list(PROGRESS_MODES), help=help_text)


class Progress:
    """Progress on stderr: a tqdm bar, JSON lines (for GUIs such as the QGIS plugin) or nothing.

    Call it with ``(done, total)`` after each unit of work. JSON lines are
    ``{"progress": done / total, "done": done, "total": total, "eta_seconds": s}`` (``null``
    until a rate is known); the QGIS plugin reads ``progress``.

    Parameters
    ----------
    mode : {"auto", "bar", "json", "none"}
        ``auto``: a bar on terminals (when there is more than one unit), else nothing.
    desc, unit : str
        Label and unit of the bar.
    total : int, optional
        The units to do, when known upfront: the bar starts at 0 and the ETA counts from now.
        Without it the first report gives the total and the units already done (a resumed
        sweep), and the ETA counts from then.
    stage : str, optional
        For a command that runs several stages one after another, each with its own
        ``Progress``: the stage's name, added to every JSON line as ``"stage"``.
    """

    def __init__(
        self,
        mode: str,
        *,
        desc: str,
        unit: str,
        total: int | None = None,
        stage: str | None = None,
    ) -> None:
        if mode == "auto":
            many = total is None or total > 1
            mode = "bar" if sys.stderr.isatty() and many else "none"
        self.mode = mode
        self.desc = desc
        self.unit = unit
        self.stage = stage
        self._bar: Any = None
        self._first: int | None = None
        self._t0 = time.perf_counter()
        if total is not None:
            self._start(0, total)

    def _start(self, done: int, total: int) -> None:
        """Take ``done`` at this instant as the ETA's origin; open the bar."""
        self._first = done
        self._t0 = time.perf_counter()
        if self.mode == "bar":
            from tqdm import tqdm

            self._bar = tqdm(
                total=total,
                initial=done,
                desc=self.desc,
                unit=self.unit,
                file=sys.stderr,
                smoothing=0.1,
            )

    def __call__(self, done: int, total: int) -> None:
        """Report ``done`` of ``total`` units.

        Parameters
        ----------
        done, total : int
            Units done so far, and in all.
        """
        if self._first is None:
            self._start(done, total)
            if self._bar is not None:
                return
        if self._bar is not None:
            self._bar.update(done - self._bar.n)
        elif self.mode == "json":
            sys.stderr.write(json.dumps(self._record(done, total)) + "\n")
            sys.stderr.flush()

    def _record(self, done: int, total: int) -> dict[str, Any]:
        """Return the JSON line of one report."""
        first = 0 if self._first is None else self._first
        rate = (done - first) / max(time.perf_counter() - self._t0, 1e-9)
        eta = (total - done) / rate if rate > 0 else None
        record: dict[str, Any] = {
            "progress": done / total if total else 1.0,
            "done": done,
            "total": total,
            "eta_seconds": None if eta is None else round(eta, 1),
        }
        if self.stage is not None:
            record["stage"] = self.stage
        return record

    def close(self) -> None:
        """Close the bar (if any); safe to call twice."""
        if self._bar is not None:
            self._bar.close()
