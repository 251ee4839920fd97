"""The ``oopgis`` command: argument parsing, progress and one-line errors around the library."""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from pathlib import Path
from typing import Any

from . import __version__
from .errors import InvalidParameterError, OopgisError

EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> None:  # noqa: D102 - argparse API
        self.exit(EXIT_USAGE, f"oopgis: error: {message}\n")


def _pair(name: str, text: str) -> tuple[float, float]:
    parts = text.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        a, b = (float(p) for p in parts)
    except ValueError:
        msg = f"{name} must be two numbers 'A,B', got {text!r}"
        raise InvalidParameterError(msg) from None
    return a, b


def _bounds(name: str, text: str) -> tuple[float, float, float, float]:
    parts = text.split(",")
    try:
        if len(parts) != 4:
            raise ValueError
        vals = tuple(float(p) for p in parts)
    except ValueError:
        msg = f"{name} must be four numbers 'XMIN,YMIN,XMAX,YMAX', got {text!r}"
        raise InvalidParameterError(msg) from None
    return vals  # type: ignore[return-value]


class _Progress:
    """Progress on stderr: a tqdm bar, JSON lines (for GUIs such as the QGIS plugin) or nothing."""

    def __init__(self, mode: str, total: int, desc: str) -> None:
        if mode == "auto":
            mode = "bar" if sys.stderr.isatty() and total > 1 else "none"
        self.mode = mode
        self.total = total
        self._bar = None
        if mode == "bar":
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc=desc, unit="rep", file=sys.stderr)

    def __call__(self, done: int, total: int) -> None:
        if self._bar is not None:
            self._bar.update(1)
        elif self.mode == "json":
            sys.stderr.write(json.dumps({"progress": done / total, "done": done, "total": total}))
            sys.stderr.write("\n")
            sys.stderr.flush()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _add_pattern_options(cmd: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    g = cmd.add_argument_group("obstacle pattern")
    g.add_argument(
        "--pattern",
        default=None,
        choices=["uniform", "poisson", "strauss", "matern", "thomas"],
        help="point process placing the disk centres (default: uniform)",
    )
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
        default="independent",
        choices=["independent", "single"],
        help="independent patterns per type, or one pattern of n-true + n-false "
        "points with n-true chosen at random as true (default: independent)",
    )
    g.add_argument("--d", type=float, help="strauss: interaction distance")
    g.add_argument("--gamma", type=float, help="strauss: interaction parameter in [0, 1]")
    g.add_argument(
        "--proposals",
        type=int,
        help="strauss: Metropolis-Hastings proposals (default 300 n, 1000 n when gamma = 0)",
    )
    g.add_argument(
        "--kappa", type=float, help="matern/thomas: expected number of parents in the window"
    )
    g.add_argument("--r0", type=float, help="matern: cluster radius")
    g.add_argument("--sigma", type=float, help="thomas: offspring standard deviation")
    g.add_argument("--mu", type=float, help="matern/thomas: mean offspring per parent (10)")
    return g


def _composition_from(args: argparse.Namespace, window):
    from .obstacles import build_composition

    return build_composition(
        args.pattern or "uniform",
        window,
        n_true=args.n_true,
        n_false=args.n_false,
        n=args.n,
        true_share=args.true_share,
        mode=args.composition,
        d=args.d,
        gamma=args.gamma,
        proposals=args.proposals,
        kappa=args.kappa,
        r0=args.r0,
        sigma=args.sigma,
        mu=args.mu,
    )


_PATTERN_KEYS = (
    "pattern",
    "n_true",
    "n_false",
    "n",
    "true_share",
    "d",
    "gamma",
    "proposals",
    "kappa",
    "r0",
    "sigma",
    "mu",
)


def _pattern_info(args: argparse.Namespace) -> dict:
    keys = ("composition", *_PATTERN_KEYS)
    info = {k: getattr(args, k) for k in keys if getattr(args, k) is not None}
    info.setdefault("pattern", "uniform")
    return info


_REAL_KEYS = (
    "place",
    "point",
    "bbox",
    "polygon",
    "osm_file",
    "graphml",
    "lines",
    "raster",
    "scenario",
)
_AUBURN = {"auburn, al", "auburn al", "auburn, alabama", "auburn alabama"}


def _sensor_from(args: argparse.Namespace):
    from .obstacles import SensorModel

    return SensorModel(
        true_beta=_pair("--true-beta", args.true_beta),
        false_beta=_pair("--false-beta", args.false_beta),
    )


def _pattern_given(args: argparse.Namespace) -> bool:
    return any(getattr(args, k, None) is not None for k in _PATTERN_KEYS)


def _real_requested(args: argparse.Namespace) -> bool:
    real = [k for k in _REAL_KEYS if getattr(args, k, None) is not None]
    if real:
        lattice = [
            k for k in ("size", "window", "source", "target") if getattr(args, k) is not None
        ]
        if lattice:
            msg = (
                f"--{lattice[0]} is a lattice option; on a real network use --from/--to and "
                "--window-file/--window-factor/--path-buffer"
            )
            raise InvalidParameterError(msg)
    return bool(real)


def _floats(name: str, text: str | None, count: int) -> tuple[float, ...] | None:
    if text is None:
        return None
    parts = text.split(",")
    try:
        if len(parts) != count:
            raise ValueError
        return tuple(float(p) for p in parts)
    except ValueError:
        msg = f"{name} must be {count} comma-separated numbers, got {text!r}"
        raise InvalidParameterError(msg) from None


def _scenario_dir() -> Path:
    return Path(__file__).resolve().parents[1] / "data" / "scenarios"


def _real_scenario(args: argparse.Namespace, sensor):
    """Scenario, named placement (or None) and endpoint snaps for a real network."""
    from .scenarios import load_network, load_scenario, real_scenario
    from .sources.endpoints import snap_point

    if args.place is not None and args.place.strip().lower() in _AUBURN and args.scenario is None:
        args.scenario = _scenario_dir() / "auburn.toml"
        args.place = None
    if args.scenario is not None:
        others = [k for k in _REAL_KEYS if k != "scenario" and getattr(args, k) is not None]
        if others:
            msg = f"--scenario brings its own network; drop --{others[0].replace('_', '-')}"
            raise InvalidParameterError(msg)
        case = load_scenario(args.scenario)
        sc = case.scenario
        if args.radius is not None or args.cost is not None:
            import dataclasses

            sc = dataclasses.replace(
                sc,
                radius=sc.radius if args.radius is None else args.radius,
                cost=sc.cost if args.cost is None else args.cost,
            )
        name = args.placement or ("regular" if "regular" in case.placements else None)
        if name is None:
            name = next((k for k, v in case.placements.items() if v.get("pattern") != "none"), None)
        if name is not None and name not in case.placements:
            msg = (
                f"--placement {name!r} is not in {args.scenario}; choose one of "
                f"{', '.join(case.placements)}"
            )
            raise InvalidParameterError(msg)
        return sc, case.placements.get(name) if name else None, list(case.snaps)
    if args.radius is None or args.cost is None:
        msg = "on a real network give --radius and --cost (both in metres)"
        raise InvalidParameterError(msg)
    passable = None
    if args.passable is not None:
        passable = _floats("--passable", args.passable, len(args.passable.split(",")))
    point = _floats("--point", args.point, 2)
    bbox = _floats("--bbox", args.bbox, 4)
    net = load_network(
        place=args.place,
        point=point,
        dist=args.dist,
        bbox=bbox,
        polygon=args.polygon,
        osm_file=args.osm_file,
        graphml=args.graphml,
        lines=args.lines,
        raster=args.raster,
        network_type=args.network_type,
        layer=args.lines_layer,
        cost_field=args.cost_field,
        oneway_field=args.oneway_field,
        tolerance=args.snap_tolerance,
        passable=passable,
        below=args.below,
        above=args.above,
        cost=args.cost_surface,
        corner_cutting=args.corner_cutting,
        largest_component=args.raster is not None or args.lines is not None,
    )
    xmin, ymin, xmax, ymax = net.bounds()
    corner = max(xmax - xmin, ymax - ymin)
    src = snap_point(
        net,
        _floats("--from", args.from_, 2) or (xmin, ymax),
        name="--from",
        max_distance=args.max_snap if args.from_ else corner,
        largest_only=True,
    )
    dst = snap_point(
        net,
        _floats("--to", args.to, 2) or (xmax, ymin),
        name="--to",
        max_distance=args.max_snap if args.to else corner,
        largest_only=True,
    )
    sc = real_scenario(
        net,
        src,
        dst,
        radius=args.radius,
        cost=args.cost,
        window_file=args.window_file,
        factor=args.window_factor,
        path_buffer=args.path_buffer,
        on_network=args.on_network,
        keep_clear=args.keep_clear,
        sensor=sensor,
        penalty_factor=args.penalty_factor,
    )
    return sc, None, [src, dst]


def _placement_composition(placement: dict, window):
    from .obstacles import Composition, build_composition
    from .processes import Uniform

    kw = dict(placement)
    pattern = kw.pop("pattern", "uniform")
    if pattern == "none":
        return Composition.false_only(Uniform(0))
    return build_composition(pattern, window, **kw)


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="oopgis",
        description="Adversarial obstacle placement and Reset Disambiguation routing.",
    )
    parser.add_argument("--version", action="version", version=f"oopgis {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    r = sub.add_parser(
        "route",
        help="sample obstacles and route across them with RD (default: the paper's lattice)",
        description=(
            "Sample an obstacle field in the insertion window and traverse it from s to t. "
            "Without options this is the paper's lattice scenario: 101x101 8-adjacency grid, "
            "s=(50,100), t=(50,1), window [10,90]^2, r=4.5, c=5, Beta(6,2)/Beta(2,6) marks."
        ),
    )
    g = _add_pattern_options(r)
    g.add_argument("--radius", type=float, default=None, help="disk radius (default: 4.5)")
    g.add_argument(
        "--cost", type=float, default=None, help="disambiguation cost per disk (default: 5)"
    )
    g.add_argument(
        "--true-beta",
        default="6,2",
        metavar="A,B",
        help="Beta law of the marks of true obstacles (default: 6,2)",
    )
    g.add_argument(
        "--false-beta",
        default="2,6",
        metavar="A,B",
        help="Beta law of the marks of false obstacles (default: 2,6)",
    )
    n = r.add_argument_group("lattice")
    n.add_argument("--size", type=int, default=None, help="grid points per side (default: 101)")
    n.add_argument(
        "--window",
        default=None,
        metavar="XMIN,YMIN,XMAX,YMAX",
        help="insertion window (default: 10,10,90,90)",
    )
    n.add_argument("--source", default=None, metavar="X,Y", help="start point (50,100)")
    n.add_argument("--target", default=None, metavar="X,Y", help="target point (50,1)")
    rn = r.add_argument_group(
        "real network (instead of the lattice; everything is projected to the local UTM zone)"
    )
    rn.add_argument(
        "--place",
        help="OpenStreetMap place name (online); 'Auburn, AL' runs the "
        "paper's downtown Auburn scenario (data/scenarios/auburn.toml)",
    )
    rn.add_argument("--point", metavar="LAT,LON", help="OpenStreetMap around a point (online)")
    rn.add_argument("--dist", type=float, help="--point: half-side in metres (default 1000)")
    rn.add_argument("--bbox", metavar="W,S,E,N", help="OpenStreetMap bounding box (online)")
    rn.add_argument("--polygon", type=Path, metavar="FILE", help="OSM inside a polygon file")
    rn.add_argument("--osm-file", type=Path, metavar="FILE", help=".osm, .osm.bz2 or .osm.pbf")
    rn.add_argument("--graphml", type=Path, metavar="FILE", help="osmnx GraphML file")
    rn.add_argument("--lines", type=Path, metavar="FILE", help="any OGR line layer")
    rn.add_argument("--lines-layer", help="layer of --lines (default: the first)")
    rn.add_argument(
        "--snap-tolerance",
        type=float,
        default=0.5,
        help="--lines: endpoint snapping tolerance in metres (default 0.5)",
    )
    rn.add_argument("--cost-field", help="--lines: numeric field whose value replaces the length")
    rn.add_argument(
        "--oneway-field",
        help="--lines: one-way field (networks are undirected: one-way edges are kept two-way, "
        "with a warning)",
    )
    rn.add_argument("--raster", type=Path, metavar="FILE", help="GeoTIFF grid of cells")
    rn.add_argument("--passable", metavar="V[,V...]", help="--raster: passable cell values")
    rn.add_argument("--below", type=float, help="--raster: cells with value below this pass")
    rn.add_argument("--above", type=float, help="--raster: cells with value above this pass")
    rn.add_argument(
        "--cost-surface",
        action="store_true",
        help="--raster: values are costs; edge weight = length x mean cost",
    )
    rn.add_argument(
        "--corner-cutting",
        action="store_true",
        help="--raster: allow diagonals between two blocked cells",
    )
    rn.add_argument("--network-type", help="OSM network type (drive, walk, all, ...)")
    rn.add_argument(
        "--scenario",
        type=Path,
        metavar="FILE.toml",
        help="a case-study scenario file (data/scenarios/)",
    )
    rn.add_argument("--placement", help="named placement of --scenario (default: regular)")
    rn.add_argument(
        "--from",
        dest="from_",
        metavar="A,B",
        help="start: lon,lat or x,y in the network CRS (default: north-west corner)",
    )
    rn.add_argument(
        "--to", metavar="A,B", help="target: lon,lat or x,y (default: south-east corner)"
    )
    rn.add_argument("--max-snap", type=float, help="largest endpoint snap distance (metres)")
    rn.add_argument(
        "--window-file", type=Path, metavar="FILE", help="insertion window polygons (any CRS)"
    )
    rn.add_argument(
        "--window-factor", type=float, help="window = the network's extent scaled by this factor"
    )
    rn.add_argument(
        "--path-buffer",
        type=float,
        help="window = the obstacle-free shortest path buffered by these metres",
    )
    rn.add_argument(
        "--on-network",
        action="store_true",
        help="obstacle centres on the network's lines (length-weighted)",
    )
    rn.add_argument(
        "--keep-clear", type=float, help="no obstacle centre within these metres of either endpoint"
    )
    p = r.add_argument_group("policy and runs")
    p.add_argument(
        "--policy",
        default="rd",
        choices=["rd", "optimistic", "clairvoyant"],
        help="traversal policy (default: rd)",
    )
    p.add_argument(
        "--penalty-factor",
        type=float,
        default=0.5,
        help="factor of the risk term of eq. (2.1) (default: 0.5)",
    )
    p.add_argument("--seed", type=int, default=0, help="root seed (default: 0)")
    p.add_argument(
        "--reps",
        type=int,
        default=None,
        help="what-if: N independent realizations (rep i is seeded by (seed, i); "
        "a single run is rep 0)",
    )
    g.add_argument(
        "--obstacles",
        type=Path,
        metavar="FILE",
        help="route across the obstacles of a vector layer (fields x, y, radius, truth, p, "
        "cost, e.g. the obstacles layer of an oopgis GeoPackage) instead of sampling them",
    )
    g.add_argument(
        "--obstacles-layer", default="obstacles", help="layer of --obstacles (default: obstacles)"
    )
    o = r.add_argument_group("output")
    o.add_argument("--out", type=Path, help="GeoPackage of the run (rep 0 with --reps)")
    o.add_argument("--png", type=Path, help="PNG map of the route (rep 0 with --reps)")
    o.add_argument("--table", type=Path, help="per-rep table, .parquet or .csv (with --reps)")
    o.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    o.add_argument(
        "--progress",
        default="auto",
        choices=["auto", "bar", "json", "none"],
        help="progress on stderr (default: a bar on terminals)",
    )
    r.set_defaults(func=_cmd_route)

    smp = sub.add_parser(
        "sample",
        help="sample an obstacle field in a window and write it as GeoPackage layers",
        description=(
            "Sample obstacle centres from a point process in an insertion window, give each a "
            "truth and a Beta sensor mark, and write points, disks, the window and the "
            "sampler's diagnostics to a GeoPackage (readable by oopgis route --obstacles)."
        ),
    )
    _add_pattern_options(smp)
    m = smp.add_argument_group("marks and disks")
    m.add_argument("--radius", type=float, default=4.5, help="disk radius (default: 4.5)")
    m.add_argument("--cost", type=float, default=5.0, help="disambiguation cost (default: 5)")
    m.add_argument("--true-beta", default="6,2", metavar="A,B", help="marks of true obstacles")
    m.add_argument("--false-beta", default="2,6", metavar="A,B", help="marks of false obstacles")
    w = smp.add_argument_group("window")
    w.add_argument(
        "--window",
        default="10,10,90,90",
        metavar="XMIN,YMIN,XMAX,YMAX",
        help="rectangular window in a local metric frame (default: the paper's 10,10,90,90)",
    )
    w.add_argument(
        "--window-file",
        type=Path,
        metavar="FILE",
        help="polygon layer (any OGR format and CRS; geographic ones are projected to the "
        "local UTM zone); overrides --window",
    )
    w.add_argument("--window-layer", help="layer of --window-file (default: the first)")
    o2 = smp.add_argument_group("output")
    o2.add_argument("--seed", type=int, default=0, help="seed (default: 0)")
    o2.add_argument("--out", type=Path, required=True, help="output GeoPackage")
    o2.add_argument("--json", action="store_true", help="print one JSON summary on stdout")
    smp.set_defaults(func=_cmd_sample)
    _add_sweep_parser(sub)
    _add_analyze_parser(sub)
    return parser


def _add_analyze_parser(sub) -> None:
    an = sub.add_parser(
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
        help="sweep directories (oopgis sweep --out)",
    )
    an.add_argument(
        "--out",
        type=Path,
        required=True,
        metavar="REPORT_DIR",
        help="report directory (an earlier report there is replaced)",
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
    an.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    an.add_argument(
        "--progress",
        default="auto",
        choices=["auto", "text", "none"],
        help="progress messages on stderr (default: on terminals)",
    )
    an.set_defaults(func=_cmd_analyze)


def _cmd_analyze(args: argparse.Namespace) -> int:
    from .analysis import build_report

    if args.max_rows < 0:
        msg = f"--max-rows must be >= 0, got {args.max_rows}"
        raise InvalidParameterError(msg)
    if args.seed < 0:
        msg = f"--seed must be >= 0, got {args.seed}"
        raise InvalidParameterError(msg)
    mode = args.progress
    if mode == "auto":
        mode = "text" if sys.stderr.isatty() else "none"

    def say(message: str) -> None:
        if mode == "text":
            sys.stderr.write(f"oopgis: {message}\n")
            sys.stderr.flush()

    out = build_report(
        args.results,
        args.out,
        log=args.log_cost,
        max_rows=args.max_rows or None,
        seed=args.seed,
        progress=say,
    )
    meta = json.loads((out / "report.json").read_text(encoding="utf-8"))
    if args.json:
        print(
            json.dumps(
                {
                    "out": str(out),
                    "report": str(out / "report.html"),
                    "figures": meta["figures"],
                    "tables": meta["tables"],
                    "seconds": meta["seconds"],
                }
            )
        )
    else:
        print(
            f"{len(meta['figures'])} figures, {len(meta['tables'])} tables in "
            f"{_duration(meta['seconds'])}"
        )
        print(f"wrote {out / 'report.html'}")
    return 0


def _add_sweep_parser(sub) -> None:
    sw = sub.add_parser(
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
    sw.add_argument("design", type=Path, help="design TOML file (see data/designs/)")
    sw.add_argument("--out", type=Path, help="output directory (required unless --dry-run)")
    sw.add_argument(
        "--backend",
        choices=["serial", "processes", "dask"],
        default=None,
        help="serial, local processes (default) or Dask distributed (default with --scheduler; "
        "a LocalCluster without one)",
    )
    sw.add_argument("--workers", type=int, help="worker processes (default: all cores)")
    sw.add_argument(
        "--scheduler", metavar="tcp://HOST:PORT", help="address of a running Dask scheduler"
    )
    sw.add_argument("--chunk-size", type=int, help="trials per chunk (default: up to 1000)")
    sw.add_argument(
        "--dry-run",
        action="store_true",
        help="print the trial count and an estimated time from a short calibration; no output",
    )
    sw.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    sw.add_argument(
        "--progress",
        default="auto",
        choices=["auto", "bar", "json", "none"],
        help="progress on stderr (default: a bar with ETA on terminals)",
    )
    sw.set_defaults(func=_cmd_sweep)


class _SweepProgress:
    """Sweep progress on stderr, in trials: a tqdm bar with ETA, or JSON lines with an ETA."""

    def __init__(self, mode: str) -> None:
        if mode == "auto":
            mode = "bar" if sys.stderr.isatty() else "none"
        self.mode = mode
        self._bar = None
        self._t0 = time.perf_counter()
        self._first: int | None = None

    def __call__(self, done: int, total: int) -> None:
        if self._first is None:
            self._first = done
            self._t0 = time.perf_counter()
            if self.mode == "bar":
                from tqdm import tqdm

                self._bar = tqdm(
                    total=total,
                    initial=done,
                    desc="sweep",
                    unit="trial",
                    file=sys.stderr,
                    smoothing=0.1,
                )
                return
        if self._bar is not None:
            self._bar.update(done - self._bar.n)
        elif self.mode == "json":
            rate = (done - self._first) / max(time.perf_counter() - self._t0, 1e-9)
            eta = (total - done) / rate if rate > 0 else None
            line = {
                "progress": done / total if total else 1.0,
                "done": done,
                "total": total,
                "eta_seconds": None if eta is None else round(eta, 1),
            }
            sys.stderr.write(json.dumps(line) + "\n")
            sys.stderr.flush()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _cmd_sweep(args: argparse.Namespace) -> int:
    from .experiment import estimate_sweep, load_design, run_sweep

    # everything is validated before any work: the design, the options, the output directory
    design = load_design(args.design)
    backend = args.backend or ("dask" if args.scheduler else "processes")
    if args.scheduler is not None and backend != "dask":
        msg = f"--scheduler needs --backend dask, not {backend}"
        raise InvalidParameterError(msg)
    if args.workers is not None and args.workers < 1:
        msg = f"--workers must be >= 1, got {args.workers}"
        raise InvalidParameterError(msg)
    if args.chunk_size is not None and args.chunk_size < 1:
        msg = f"--chunk-size must be >= 1, got {args.chunk_size}"
        raise InvalidParameterError(msg)
    if args.out is None and not args.dry_run:
        msg = "the following arguments are required: --out"
        raise InvalidParameterError(msg)
    import os

    workers = 1 if backend == "serial" else (args.workers or os.cpu_count() or 1)
    if args.dry_run:
        est = estimate_sweep(design, workers=workers, out=args.out)
        if args.json:
            print(json.dumps(est))
        else:
            print(
                f"{est['name']}: {est['trials']} trials ({est['cells']} cells x "
                f"{est['replications']} replications) in {est['chunks']} chunks of "
                f"{est['chunk_size']}; {est['done']} done, {est['remaining']} to run"
            )
            print(
                f"estimated {_duration(est['estimated_seconds'])} on {workers} worker(s) "
                f"({est['seconds_per_trial'] * 1e3:.2f} ms per trial over "
                f"{est['calibration_trials']} calibration trials)"
            )
        return 0
    progress = _SweepProgress(args.progress)
    try:
        result = run_sweep(
            design,
            args.out,
            backend=backend,
            workers=args.workers,
            scheduler=args.scheduler,
            chunk_size=args.chunk_size,
            progress=progress,
        )
    except KeyboardInterrupt:
        progress.close()
        sys.stderr.write(
            "oopgis: interrupted; finished chunks are saved, rerun the same command to resume\n"
        )
        return 130
    finally:
        progress.close()
    res = result.to_dict()
    if args.json:
        print(json.dumps(res))
    else:
        c = res["cost"]
        print(
            f"{res['rows']} rows ({res['computed']} computed in {_duration(res['seconds'])}, "
            f"{res['resumed_chunks']} chunks resumed); cost mean {c['mean']:.3f} "
            f"(sd {c['sd']:.3f}); disambiguations mean {res['n_disambiguations']['mean']:.3f}; "
            f"unreachable {res['unreachable']}"
        )
        print(f"wrote {result.out}")
    return 0


def _duration(seconds: float) -> str:
    seconds = float(seconds)
    if seconds < 90:
        return f"{seconds:.1f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.2f} h"


def _cmd_sample(args: argparse.Namespace) -> int:
    from . import io
    from .experiment import trial_rng
    from .obstacles import sample_field
    from .window import Window

    sensor = _sensor_from(args)
    if args.seed < 0:
        msg = f"--seed must be >= 0, got {args.seed}"
        raise InvalidParameterError(msg)
    io.check_writable(args.out, suffixes=(".gpkg",))
    if args.window_file is not None:
        window = Window.from_file(args.window_file, layer=args.window_layer)
    else:
        window = Window.rectangle(*_bounds("--window", args.window))
    composition = _composition_from(args, window)
    field = sample_field(
        window,
        composition,
        trial_rng(args.seed, 0),
        radius=args.radius,
        cost=args.cost,
        sensor=sensor,
    )
    diag = {k: v for k, v in field.meta.get("diagnostics", {}).items() if not k.endswith("trace")}
    summary = {"n": len(field), "n_true": field.n_true, "n_false": field.n_false, **diag}
    run = {
        "command": "sample",
        **_pattern_info(args),
        "radius": args.radius,
        "cost": args.cost,
        "true_beta": list(sensor.true_beta),
        "false_beta": list(sensor.false_beta),
        "seed": args.seed,
        "window_area": window.area,
        **{f"diag_{k}": v for k, v in diag.items()},
    }
    io.write_obstacles(args.out, field=field, window=window, run=run)
    if args.json:
        print(json.dumps(summary, default=_json_default))
    else:
        extra = ", ".join(f"{k} {v}" for k, v in diag.items())
        print(f"{len(field)} obstacles ({field.n_true} true){'; ' + extra if extra else ''}")
        print(f"wrote {args.out}")
    return 0


def _json_default(value):
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    msg = f"not JSON serialisable: {type(value).__name__}"
    raise TypeError(msg)


def _cmd_route(args: argparse.Namespace) -> int:
    from . import io
    from .experiment import Realization, realize, rep_row, summarize, traverse, trial_rng
    from .scenarios import paper_scenario

    # validate everything, and every output path, before any work
    sensor = _sensor_from(args)
    if args.reps is not None and args.reps < 1:
        msg = f"--reps must be >= 1, got {args.reps}"
        raise InvalidParameterError(msg)
    if args.seed < 0:
        msg = f"--seed must be >= 0, got {args.seed}"
        raise InvalidParameterError(msg)
    if args.table is not None and args.reps is None:
        msg = "--table needs --reps"
        raise InvalidParameterError(msg)
    if args.obstacles is not None and args.reps is not None:
        msg = "--reps samples new obstacles each time; it cannot be combined with --obstacles"
        raise InvalidParameterError(msg)
    if args.out is not None:
        io.check_writable(args.out, suffixes=(".gpkg",))
    if args.png is not None:
        io.check_writable(args.png, suffixes=(".png",))
    if args.table is not None:
        io.check_writable(args.table, suffixes=(".parquet", ".csv"))
    real = _real_requested(args)
    placement = None
    snaps: list = []
    if real:
        scenario, placement, snaps = _real_scenario(args, sensor)
        radius, cost = scenario.radius, scenario.cost
    else:
        radius = 4.5 if args.radius is None else args.radius
        cost = 5.0 if args.cost is None else args.cost
        scenario = paper_scenario(
            size=101 if args.size is None else args.size,
            source=_pair("--source", args.source or "50,100"),
            target=_pair("--target", args.target or "50,1"),
            window=_bounds("--window", args.window or "10,10,90,90"),
            radius=radius,
            cost=cost,
            sensor=sensor,
            penalty_factor=args.penalty_factor,
        )
    if placement is not None and not _pattern_given(args):
        composition = _placement_composition(placement, scenario.window)
    else:
        composition = _composition_from(args, scenario.window)
    # a zero-size field cannot fail validation later; check radius/cost on the field itself
    from .obstacles import ObstacleField

    ObstacleField(centers=[[0.0, 0.0]], radius=radius, truth=[False], p=[0.5], cost=cost)

    for role, snap in zip(("source", "target"), snaps, strict=False):
        sys.stderr.write(
            f"oopgis: {role} snapped to node {snap.node} ({snap.distance:.1f} m away)\n"
        )
    reps = args.reps or 1
    run_info = {
        "command": "route",
        "scenario": scenario.name,
        "network": scenario.network.name,
        **_pattern_info(args),
        "radius": radius,
        "cost": cost,
        "true_beta": list(sensor.true_beta),
        "false_beta": list(sensor.false_beta),
        "penalty_factor": args.penalty_factor,
        "policy": args.policy,
        "seed": args.seed,
        "reps": reps,
        "rng": "SeedSequence(seed, spawn_key=(rep,))",
    }
    progress = _Progress(args.progress, reps, "route")
    rows, first = [], None
    try:
        if args.obstacles is not None:
            field = io.read_obstacles(args.obstacles, layer=args.obstacles_layer)
            run_info.update(obstacles=str(args.obstacles), pattern="file")
            t0 = time.perf_counter()
            trav = traverse(scenario, field, policy=args.policy)
            first = Realization(field, trav, time.perf_counter() - t0)
            rows.append(rep_row(0, args.seed, first))
        for i in range(reps if args.obstacles is None else 0):
            real = realize(scenario, composition, trial_rng(args.seed, i), policy=args.policy)
            if first is None:
                first = real
            rows.append(rep_row(i, args.seed, real))
            progress(i + 1, reps)
    finally:
        progress.close()

    import pandas as pd

    table = pd.DataFrame(rows)
    tables = {"reps": table} if args.reps is not None else None
    if args.out is not None:
        io.write_gpkg(
            args.out,
            network=scenario.network,
            field=first.field,
            traversal=first.traversal,
            window=scenario.window,
            run=run_info,
            tables=tables,
        )
    if args.png is not None:
        from .plot import plot_traversal, save_png

        fig = plot_traversal(scenario.network, first.field, first.traversal, window=scenario.window)
        save_png(fig, args.png)
    if args.table is not None:
        io.write_table(table, args.table)

    if args.reps is None:
        result: dict[str, Any] = first.traversal.summary()
    else:
        result = summarize(table)
    if args.json:
        print(json.dumps(result))
    else:
        _print_human(result, args)
    return 0


def _print_human(result: dict, args: argparse.Namespace) -> None:
    if "reps" in result:
        c, d = result["cost"], result["n_disambiguations"]
        print(
            f"{result['reps']} realizations: cost mean {c['mean']:.3f} (sd {c['sd']:.3f}, "
            f"median {c['median']:.3f}, 90% [{c['q05']:.3f}, {c['q95']:.3f}]); "
            f"disambiguations mean {d['mean']:.3f}; unreachable {result['unreachable']}"
        )
    else:
        print(
            f"{result['status']}: cost {result['cost']:.3f} = length {result['length']:.3f} "
            f"+ disambiguation {result['disambiguation_cost']:.3f} "
            f"({result['n_disambiguations']} disambiguations, {result['replans']} replans)"
        )
    for name in ("out", "png", "table"):
        path = getattr(args, name, None)
        if path is not None:
            print(f"wrote {path}")


#: Options whose value is a comma-separated list of numbers that may start with a minus sign.
_COORD_OPTIONS = ("--from", "--to", "--point", "--bbox", "--source", "--target", "--window")
_NUMBERS = re.compile(r"^-\d*\.?\d+(e[-+]?\d+)?(,-?\d*\.?\d+(e[-+]?\d+)?)*$", re.IGNORECASE)


def _glue_negative_values(argv: list[str]) -> list[str]:
    """``--from -85.48,32.6`` → ``--from=-85.48,32.6``: argparse would read the value as an
    option because it starts with a minus sign."""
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
    """Entry point of the ``oopgis`` command; returns the exit code."""
    import warnings

    # library warnings (e.g. an unreachable hard core) as one line each, not a source dump
    warnings.formatwarning = lambda message, category, *a, **k: f"oopgis: warning: {message}\n"
    parser = _build_parser()
    try:
        args = parser.parse_args(_glue_negative_values(sys.argv[1:] if argv is None else argv))
    except SystemExit as exc:  # usage errors (already printed in one line), --help, --version
        return int(exc.code or 0)
    try:
        return args.func(args)
    except OopgisError as exc:
        sys.stderr.write(f"oopgis: error: {exc}\n")
        return EXIT_USAGE
    except KeyboardInterrupt:
        sys.stderr.write("oopgis: interrupted\n")
        return 130


if __name__ == "__main__":
    sys.exit(main())
