"""``oopgis sweep``: run (or resume) every trial of a design into a Parquet dataset."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from .._files import check_apart, check_folder_writable
from ..errors import InvalidParameterError
from ._common import (
    Progress,
    add_memory_option,
    add_progress_option,
    duration,
    note,
    release_notes,
)

__all__ = ["add_parser", "run"]

#: Exit code after Ctrl-C (finished chunks are kept).
_EXIT_INTERRUPTED = 130

#: Seconds of pilot start-up beyond which ``--dry-run`` says a cold kernel cache was compiled
#: (a warm start-up takes a fraction of that: ``benchmarks/RESULTS.md``, "Sweep backends").
_SLOW_STARTUP = 10.0


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``oopgis sweep`` to the top-level subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``oopgis`` command's subparsers.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    sw = subparsers.add_parser(
        "sweep",
        help="run (or resume) a Monte Carlo sweep of a design into a Parquet dataset",
        description=(
            "Run every trial of a design (a TOML file: pattern, parameter grid, composition, "
            "obstacles, replications, seed) and write one Parquet row per trial under "
            "OUT/trials/ with OUT/manifest.json. Chunks are committed atomically: rerun the "
            "same command after an interruption to compute only what is missing. Rows are "
            "identical for every backend, worker count and chunk size."
        ),
    )
    sw.add_argument(
        "design",
        type=Path,
        nargs="+",
        help="a shipped design by name (see oopgis designs), e.g. strauss-false, or a design "
        "TOML file; several run one after another on one pool of workers, each into "
        "OUT/<design name>",
    )
    sw.add_argument(
        "--out",
        type=Path,
        help="output directory, or with several designs the folder of their directories "
        "(required unless --dry-run)",
    )
    sw.add_argument(
        "--backend",
        choices=["serial", "processes", "dask"],
        default=None,
        help="serial, local processes or Dask distributed (default with --scheduler; a "
        "LocalCluster without one); default: chosen by the estimated work, serial when a "
        "pool would not pay for its start-up, processes with --workers",
    )
    sw.add_argument(
        "--workers", type=int, help="worker processes (default: all cores); asks for a pool"
    )
    sw.add_argument(
        "--scheduler", metavar="tcp://HOST:PORT", help="address of a running Dask scheduler"
    )
    sw.add_argument("--chunk-size", type=int, help="trials per chunk (default: up to 1000)")
    sw.add_argument(
        "--cache",
        type=Path,
        metavar="DIR",
        help="designs on a scenario network built from a file: keep the built network here "
        "(as oopgis route --cache), so every worker reads it back instead of building it",
    )
    sw.add_argument(
        "--dry-run",
        action="store_true",
        help="print the trial count, the backend a run would take and an estimated time from "
        "a pilot on that backend, start-up included; no output",
    )
    sw.add_argument(
        "--cells",
        type=Path,
        metavar="RESULTS_DIR",
        help="also write the per-cell summary and manifest to RESULTS_DIR/<design>/ "
        "(cells.parquet, manifest.json; compact enough for a repository)",
    )
    sw.add_argument(
        "--json", action="store_true", help="print one JSON object on stdout (a line per design)"
    )
    add_progress_option(sw, "progress on stderr (default: a bar with ETA on terminals)")
    add_memory_option(sw)
    sw.set_defaults(func=run)
    return sw


def run(args: argparse.Namespace) -> int:
    """Run ``oopgis sweep``.

    The design, the options and the output directory are all checked before any work.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        The exit code: 0, or 130 after an interruption.
    """
    from ..experiment import load_design

    designs = [load_design(d) for d in args.design]
    backend = _check_options(args)
    names = [d.name for d in designs]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        msg = f"design {twice[0]!r} is given twice; each design runs once into OUT/<name>"
        raise InvalidParameterError(msg)
    several = len(designs) > 1
    _check_folders(designs, args, several)
    if args.cache is not None and not any(_on_scenario(d) for d in designs):
        msg = "--cache is for designs on a scenario network (network.kind = 'scenario'); "
        msg += "a lattice is built in milliseconds"
        raise InvalidParameterError(msg)
    if several and args.out is not None and args.out.exists() and not args.out.is_dir():
        msg = f"--out {str(args.out)!r} is a file; several designs need a folder"
        raise InvalidParameterError(msg)
    for design in designs:
        if _on_scenario(design):
            _report_snaps(design, args)
    if args.dry_run:
        release_notes()
        for design in designs:
            out = args.out / design.name if several and args.out is not None else args.out
            _dry_run(design, args, backend, out)
        return 0
    if not several:  # the notes come out once the run has checked its folder (one line else)
        chosen = _chosen_backend(designs, args, backend)
        return _run(designs[0], args, chosen[0], args.out, chosen=chosen)
    from ..experiment.sweep import check_design

    for design in designs:  # every design's network and cell 0 before the folder is made
        check_design(design, network_cache=_cache(design, args))
    release_notes()
    backend, reason = _chosen_backend(designs, args, backend)
    args.out.mkdir(parents=True, exist_ok=True)  # the folder of the sweeps
    if backend != "processes":
        for design in designs:
            code = _run(design, args, backend, args.out / design.name, chosen=(backend, reason))
            if code:
                return code
        return 0
    return _run_pooled(designs, args, backend, reason)


def _check_folders(designs: list, args: argparse.Namespace, several: bool) -> None:
    """Refuse a sweep folder holding a file its scenario reads, and --cells onto a sweep."""
    for design in designs if args.out is not None else ():
        out = args.out / design.name if several else args.out
        if _on_scenario(design):
            from ..scenarios.inputs import scenario_inputs

            check_apart(out, scenario_inputs(design.network["scenario"]))
        if args.cells is not None:  # --cells/<name> gets a manifest.json: never the sweep's
            check_apart(args.cells / design.name, [("--out", out)], what="--cells")


def _run_pooled(
    designs: list, args: argparse.Namespace, backend: str, reason: str | None = None
) -> int:
    """Run several designs on one pool of workers; return the exit code.

    The pool's workers load the compiled kernels once. A design's summary and cell export
    (seconds for a large one) run while the next design sweeps, and are printed, in order,
    once that sweep ends.
    """
    from concurrent.futures import ThreadPoolExecutor

    from ..experiment import process_pool

    said = {"backend": backend, "backend_reason": reason}
    with process_pool(args.workers) as pool, ThreadPoolExecutor(1) as after:
        pending = None
        for design in designs:
            code, result = _sweep(design, args, backend, args.out / design.name, executor=pool)
            if pending is not None:
                _print_result(*pending[0], {**pending[1].result(), **said}, args)
                pending = None
            if code:
                return code
            pending = ((design, result), after.submit(_result_dict, design, result, args))
        if pending is not None:
            _print_result(*pending[0], {**pending[1].result(), **said}, args)
    return 0


def _check_options(args: argparse.Namespace) -> str | None:
    """Refuse inconsistent options; return the backend (None: chosen by the work)."""
    backend: str | None = args.backend or ("dask" if args.scheduler else None)
    if args.scheduler is not None and backend != "dask":
        msg = f"--scheduler needs --backend dask, not {backend}"
        raise InvalidParameterError(msg)
    if args.scheduler is not None:
        from ..experiment.sweep import parse_scheduler

        parse_scheduler(args.scheduler)
    if args.workers is not None and args.workers < 1:
        msg = f"--workers must be >= 1, got {args.workers}"
        raise InvalidParameterError(msg)
    if args.chunk_size is not None and args.chunk_size < 1:
        msg = f"--chunk-size must be >= 1, got {args.chunk_size}"
        raise InvalidParameterError(msg)
    if args.out is None and not args.dry_run:
        msg = "the following arguments are required: --out"
        raise InvalidParameterError(msg)
    if args.cells is not None and args.cells.exists() and not args.cells.is_dir():
        msg = f"--cells {str(args.cells)!r} is a file, not a results folder"
        raise InvalidParameterError(msg)
    designs = [("a design", p) for p in args.design if Path(p).is_file()]
    if args.out is not None:
        check_apart(args.out, designs)
    if args.cells is not None:  # before the sweep runs, not after it
        check_folder_writable(args.cells, what="--cells")
    return backend


def _on_scenario(design: Any) -> bool:
    return design.network.get("kind") == "scenario"


def _cache(design: Any, args: argparse.Namespace) -> Path | None:
    """``--cache`` for a design on a scenario network (a lattice takes none)."""
    return args.cache if _on_scenario(design) else None


def _report_snaps(design: Any, args: argparse.Namespace) -> None:
    """Say where a scenario network's endpoints landed (stderr), as ``oopgis route`` does."""
    from ..scenarios import load_scenario

    case = load_scenario(design.network["scenario"], network_cache=args.cache)
    for role, snap in zip(("source", "target"), case.snaps, strict=True):
        note(f"{design.name}: {snap.describe(role)}")


def _chosen_backend(
    designs: list, args: argparse.Namespace, backend: str | None
) -> tuple[str, str | None]:
    """Return the backend of a run and why (None when given): by the designs' estimated work.

    Several designs share one pool: their work is summed. A choice by the work is said on
    stderr (held with the other notes until the run has checked its folder).
    """
    if backend is not None:
        return backend, None
    from ..experiment.estimate import POOL_MIN_WORK_SECONDS, choose_backend

    several = len(designs) > 1
    choices = [
        choose_backend(
            design,
            workers=args.workers,
            chunk_size=args.chunk_size,
            out=args.out / design.name if several else args.out,
            network_cache=_cache(design, args),
        )  # fmt: skip
        for design in designs
    ]
    if several and all(c["work_seconds"] is not None for c in choices):
        work = sum(c["work_seconds"] for c in choices)
        chosen = "processes" if work >= POOL_MIN_WORK_SECONDS else "serial"
        reason = (f"an estimated {work:.1f} s of trials over {len(designs)} designs is "
                  f"{'over' if chosen == 'processes' else 'under'} the "
                  f"{POOL_MIN_WORK_SECONDS:g} s from which a pool of processes pays for its "
                  "start-up")  # fmt: skip
    else:
        chosen = "processes" if any(c["backend"] == "processes" for c in choices) else "serial"
        reason = next(c["reason"] for c in choices if c["backend"] == chosen)
    if args.workers is None:  # chosen by the work (with --workers the pool was asked for)
        note(f"backend {chosen}: {reason} (--backend overrides)")
    return chosen, reason


def _dry_run(design: Any, args: argparse.Namespace, backend: str | None, out: Path | None) -> None:
    """Print the trial count, the backend and the estimated time with the pilot it came from."""
    from ..experiment import estimate_sweep

    est = estimate_sweep(
        design, backend=backend, workers=args.workers, out=out, chunk_size=args.chunk_size,
        network_cache=_cache(design, args),
    )  # fmt: skip
    if args.json:
        print(json.dumps(est))
        return
    print(
        f"{est['name']}: {est['trials']} trials ({est['cells']} cells x "
        f"{est['replications']} replications) in {est['chunks']} chunks of "
        f"{est['chunk_size']}; {est['done']} done, {est['remaining']} to run"
    )
    how = f"chosen: {est['backend_reason']}" if est["backend_reason"] else "given"
    print(f"backend {est['backend']} ({how})")
    pilot = est["pilot"]
    scaled = f", scaled to {pilot['workers']} workers" if pilot.get("measured_on") else ""
    print(
        f"estimated {duration(est['estimated_seconds'])} on {est['backend']} with "
        f"{est['workers']} worker(s): start-up {est['startup_seconds']:.1f} s + "
        f"{est['remaining']} trials x {est['seconds_per_trial'] * 1e3:.2f} ms (pilot: "
        f"{pilot['trials']} trials in {pilot['seconds']:.2f} s on {pilot['backend']} with "
        f"{pilot['workers']} worker(s){scaled}, start-up {pilot['startup_seconds']:.1f} s)"
    )
    if pilot["startup_seconds"] > _SLOW_STARTUP:
        print(
            "a start-up this long is mostly compiling the kernels into a cold cache: the pilot "
            "left the cache warm, so a run started now saves most of it"
        )


def _run(
    design: Any,
    args: argparse.Namespace,
    backend: str,
    out: Path,
    *,
    executor: Any = None,
    chosen: tuple[str, str | None] | None = None,
) -> int:
    """Run the sweep with progress; print its summary (with the backend and why)."""
    code, result = _sweep(design, args, backend, out, executor=executor)
    if code:
        return code
    res = _result_dict(design, result, args)
    res.update(backend=backend, backend_reason=None if chosen is None else chosen[1])
    return _print_result(design, result, res, args)


def _sweep(
    design: Any, args: argparse.Namespace, backend: str, out: Path, *, executor: Any = None
) -> tuple[int, Any]:
    """Run the sweep with progress; return the exit code and the result (None if interrupted)."""
    from ..experiment import Execution, run_sweep

    desc = "sweep" if len(args.design) == 1 else design.name
    bar = Progress(args.progress, desc=desc, unit="trial")

    def progress(done: int, total: int) -> None:
        release_notes()  # the run started: its design and folder are checked
        bar(done, total)

    try:
        result = run_sweep(
            design,
            out,
            execution=Execution(backend=backend, workers=args.workers, scheduler=args.scheduler),
            chunk_size=args.chunk_size,
            progress=progress,
            executor=executor,
            network_cache=_cache(design, args),
        )
    except KeyboardInterrupt:
        bar.close()
        sys.stderr.write(
            "oopgis: interrupted; finished chunks are saved, rerun the same command to resume\n"
        )
        return _EXIT_INTERRUPTED, None
    finally:
        bar.close()
    return 0, result


def _result_dict(design: Any, result: Any, args: argparse.Namespace) -> dict:
    """Return the sweep's summary, its cells exported first when ``--cells`` asks."""
    res = result.to_dict()
    if args.cells is not None:
        from ..analysis.cells import export_cells

        res["cells"] = str(export_cells(result.out, args.cells))
    return res


def _cost_unit(design: Any, args: argparse.Namespace) -> str:
    """Return the unit of a design's costs: its network's (lattice units on the lattice)."""
    from ..network import LOCAL_UNIT

    if design.network.get("kind") != "scenario":
        return LOCAL_UNIT
    from ..experiment.sweep import design_scenario

    return str(design_scenario(design, network_cache=_cache(design, args)).network.unit)


def _print_result(design: Any, result: Any, res: dict, args: argparse.Namespace) -> int:
    """Print a sweep's summary (one JSON line with ``--json``); return 0."""
    if args.json:
        print(json.dumps(res))  # one line per design
        return 0
    if len(args.design) > 1:
        print(f"{design.name}:")
    print(
        f"{res['rows']} rows ({res['computed']} computed in {duration(res['seconds'])}, "
        f"{res['resumed_chunks']} chunks resumed); {res['reached']} reached, "
        f"{res['unreachable']} unreachable"
    )
    c, d = res["cost"], res["n_disambiguations"]
    unit = _cost_unit(design, args) if c is not None or res["unreachable_cost"] else ""
    if c is not None:
        print(
            f"over {res['reached']} reached runs of {res['rows']}: cost mean {c['mean']:.3f} "
            f"{unit} (sd {c['sd']:.3f}); disambiguations mean {d['mean']:.3f}"
        )
    u = res["unreachable_cost"]
    if u is not None:
        print(
            f"apart, {res['unreachable']} unreachable runs: partial cost mean {u['mean']:.3f} "
            f"{unit}"
        )
    print(f"wrote {result.out}" + (f" and {res['cells']}" if args.cells is not None else ""))
    return 0
