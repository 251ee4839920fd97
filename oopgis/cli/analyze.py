"""``oopgis analyze``: the paper's models, tests and figures over sweep results, as a report."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from ._common import duration

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``oopgis analyze`` to the top-level subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``oopgis`` command's subparsers.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    an = subparsers.add_parser(
        "analyze",
        help="analyse sweep results: robust regression, random forest, ZINB, stochastic "
        "ordering, the paper's figures and a findings table, as an HTML report",
        description=(
            "Fit the paper's models (second-order Huber robust regression with backward "
            "elimination, random forest importance, ZINB of N_dis), test stochastic orderings "
            "and draw the paper's figures for one or more sweep directories; write "
            "REPORT_DIR/report.html with figures/*.png and tables/*.csv|json, atomically."
        ),
    )
    an.add_argument(
        "results",
        type=Path,
        nargs="+",
        metavar="RESULTS_DIR",
        help="sweep directories (oopgis sweep --out) or per-cell summaries (oopgis sweep "
        "--cells: models that need trial rows are then skipped and named); with --markdown, "
        "the one results folder",
    )
    an.add_argument(
        "--out",
        type=Path,
        metavar="REPORT_DIR",
        help="report directory (an earlier report there is replaced); required without --markdown",
    )
    an.add_argument(
        "--markdown",
        type=Path,
        metavar="FILE.md",
        help="write the reproduction document (the paper's tables beside ours) from a results "
        "folder: per-cell summaries, its analysis/ report and rd-variants/ (see results/README.md)",
    )
    an.add_argument(
        "--log-cost", action="store_true", help="model log C instead of C in the robust regressions"
    )
    an.add_argument(
        "--max-rows",
        type=int,
        default=100_000,
        help="rows per model fit, a seeded uniform subsample (default 100000; 0: all rows)",
    )
    an.add_argument("--seed", type=int, default=0, help="seed of subsamples and forests (0)")
    an.add_argument(
        "--allow-incomplete",
        action="store_true",
        help="analyse the finished chunks of a sweep with missing chunks (default: refuse it)",
    )
    an.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    an.add_argument(
        "--progress",
        default="auto",
        choices=["auto", "text", "none"],
        help="progress messages on stderr (default: on terminals)",
    )
    an.set_defaults(func=run)
    return an


def run(args: argparse.Namespace) -> int:
    """Run ``oopgis analyze``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        The exit code (0).
    """
    from ..analysis import ModelOptions, build_report
    from ..reproduction import findings_table, radius_pairs

    if args.markdown is not None:
        return _markdown(args)
    if args.out is None:
        msg = "--out REPORT_DIR is required (or --markdown FILE.md with a results folder)"
        raise InvalidParameterError(msg)
    if args.max_rows < 0:
        msg = f"--max-rows must be >= 0, got {args.max_rows}"
        raise InvalidParameterError(msg)
    if args.seed < 0:
        msg = f"--seed must be >= 0, got {args.seed}"
        raise InvalidParameterError(msg)
    out = build_report(
        args.results,
        args.out,
        models=ModelOptions(log=args.log_cost, max_rows=args.max_rows or None, seed=args.seed),
        progress=_messages(args.progress),
        allow_incomplete=args.allow_incomplete,
        findings=findings_table,  # the paper's claims beside ours, and its §4.3 radius pairs
        pairs=radius_pairs,
    )
    meta = json.loads((out / "report.json").read_text(encoding="utf-8"))
    if args.json:
        summary = {
            "out": str(out),
            "report": str(out / "report.html"),
            "figures": meta["figures"],
            "tables": meta["tables"],
            "seconds": meta["seconds"],
            "unreachable": meta["unreachable"],
        }
        print(json.dumps(summary))
    else:
        print(
            f"{len(meta['figures'])} figures, {len(meta['tables'])} tables in "
            f"{duration(meta['seconds'])}"
        )
        for note in meta["notes"]:
            print(f"note: {note}")
        print(f"wrote {out / 'report.html'}")
    return 0


def _markdown(args: argparse.Namespace) -> int:
    """Write the reproduction document from one results folder."""
    from ..reproduction import write_reproduction

    if len(args.results) != 1:
        msg = f"--markdown takes one results folder, got {len(args.results)}"
        raise InvalidParameterError(msg)
    if args.out is not None:
        msg = "--markdown writes one file; drop --out"
        raise InvalidParameterError(msg)
    if args.markdown.suffix.lower() != ".md":
        msg = f"--markdown {args.markdown}: the file must end in .md"
        raise InvalidParameterError(msg)
    out = write_reproduction(args.results[0], args.markdown)
    if args.json:
        print(json.dumps({"markdown": str(out)}))
    else:
        print(f"wrote {out}")
    return 0


def _messages(mode: str) -> Callable[[str], None]:
    """Return the progress callback: one ``oopgis: ...`` line per step in ``text`` mode."""
    if mode == "auto":
        mode = "text" if sys.stderr.isatty() else "none"

    def say(message: str) -> None:
        if mode == "text":
            sys.stderr.write(f"oopgis: {message}\n")
            sys.stderr.flush()

    return say
