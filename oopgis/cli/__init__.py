"""The ``oopgis`` command: one module per subcommand, one-line errors, exit code 2 for users'."""

from __future__ import annotations

import argparse
import os
import re
import sys

from .._interrupt import caused_by_interrupt, command_finished, handling
from .._memory import ENV_VAR as MEMORY_ENV
from .._version import __version__
from ..errors import OopgisError
from . import analyze, catalog, compare, fit, od, optimize, route, sample, sweep
from ._common import (
    EXIT_USAGE,
    Parser,
    apply_memory_option,
    drop_notes,
    hold_notes,
    note,
    release_notes,
)
from .options import given_options

__all__ = ["EXIT_USAGE", "build_parser", "main"]

#: The subcommand modules, in the order ``oopgis --help`` lists them.
_COMMANDS = (route, compare, od, sample, sweep, optimize, analyze, catalog, fit)

#: Options whose value is a comma-separated list of numbers that may start with a minus sign.
_COORD_OPTIONS = ("--from", "--to", "--point", "--bbox", "--source", "--target", "--window")
_NUMBERS = re.compile(r"^-\d*\.?\d+(e[-+]?\d+)?(,-?\d*\.?\d+(e[-+]?\d+)?)*$", re.IGNORECASE)

#: Exit code after Ctrl-C.
_EXIT_INTERRUPTED = 130
#: The one stderr line after Ctrl-C.
_INTERRUPTED = "oopgis: interrupted"
#: What to do after a MemoryError the memory guards did not foresee.
_SMALLER = "make the request smaller (e.g. a lower --size) or raise the memory limit"


def build_parser() -> argparse.ArgumentParser:
    """Build the ``oopgis`` parser, each subcommand module adding its own.

    Returns
    -------
    argparse.ArgumentParser
        Parsed arguments carry ``func``, the subcommand's ``run``.
    """
    parser = Parser(
        prog="oopgis",
        description="Adversarial obstacle placement and Reset Disambiguation routing.",
    )
    parser.add_argument("--version", action="version", version=f"oopgis {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for command in _COMMANDS:
        command.add_parser(sub)
    return parser


def _glue_negative_values(argv: list[str]) -> list[str]:
    """``--from -85.48,32.6`` → ``--from=-85.48,32.6`` (argparse would take it for an option)."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in _COORD_OPTIONS and i + 1 < len(argv) and _NUMBERS.match(argv[i + 1]):
            out.append(f"{a}={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``oopgis`` command.

    Ctrl-C is handled at safe points for the whole command (:func:`oopgis._interrupt.handling`,
    then the previous SIGINT handler is restored): a realization, trial or replication in
    progress runs to its end, then the command stops with one ``oopgis: interrupted`` line and
    exit code 130; outputs are written atomically, so none is left half-written.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 0, 2 for a user error (one ``oopgis: error: ...`` line on stderr), 130
        after Ctrl-C.
    """
    with handling(exit_message=_INTERRUPTED, exit_code=_EXIT_INTERRUPTED):
        try:
            code = _main(argv)
        except KeyboardInterrupt:  # outside the command's own handling (parsing, cleanup)
            code = _interrupted()
        except SystemError as exc:  # a compiled call interrupted from one of its callbacks
            if not caused_by_interrupt(exc):
                raise
            code = _interrupted()
        command_finished()  # a Ctrl-C from now on (shutting down) changes nothing
    return code


def _interrupted() -> int:
    sys.stderr.write(_INTERRUPTED + "\n")
    return _EXIT_INTERRUPTED


def _main(argv: list[str] | None = None) -> int:
    """Run the ``oopgis`` command (:func:`main` without its interrupt handling).

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 0, 2 for a user error (one ``oopgis: error: ...`` line on stderr), 130
        after Ctrl-C.
    """
    import warnings

    # library warnings (e.g. an unreachable hard core) as one line each, not a source dump
    warnings.formatwarning = lambda message, category, *a, **k: f"oopgis: warning: {message}\n"
    parser = build_parser()
    tokens = _glue_negative_values(sys.argv[1:] if argv is None else argv)
    try:
        args = parser.parse_args(tokens)
    except SystemExit as exc:  # usage errors (already printed in one line), --help, --version
        return int(exc.code or 0)
    saved = os.environ.get(MEMORY_ENV)
    shown = warnings.showwarning
    # warnings are notes: held, like snap lines, until the command has checked its inputs
    warnings.showwarning = lambda message, *a, **k: note(f"warning: {message}")
    hold_notes()
    try:
        args.given = given_options(parser, tokens)  # refuses an option given twice
        apply_memory_option(args)
        code = int(args.func(args))
        release_notes()
        return code
    except OopgisError as exc:
        drop_notes()
        sys.stderr.write(f"oopgis: error: {exc}\n")
        return EXIT_USAGE
    except MemoryError as exc:  # past the memory guards' estimates: still one line
        drop_notes()
        why = f" ({exc})" if str(exc) else ""
        sys.stderr.write(f"oopgis: error: out of memory{why}: {_SMALLER}\n")
        return EXIT_USAGE
    except KeyboardInterrupt:
        drop_notes()
        return _interrupted()
    except BrokenPipeError:
        # the reader went away (``oopgis designs | head``): stop quietly, as Unix tools do
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    finally:  # --max-memory holds for this command only (main may run in a caller's process)
        drop_notes()
        warnings.showwarning = shown
        if saved is None:
            os.environ.pop(MEMORY_ENV, None)
        else:
            os.environ[MEMORY_ENV] = saved
