"""``oopgis fit``: test a pattern for randomness, fit Strauss and cluster models, recommend."""

from __future__ import annotations

import argparse
import json
import warnings
from contextlib import closing
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import (
    CRSError,
    HardCoreWarning,
    InputFileError,
    InvalidParameterError,
    WindowError,
)
from ._common import Progress, add_progress_option, json_default

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``oopgis fit`` to the top-level subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``oopgis`` command's subparsers.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    cmd = subparsers.add_parser(
        "fit",
        help="test observed obstacles for randomness, fit Strauss and cluster models",
        description=(
            "Read observed obstacle positions (the obstacles layer of an oopgis GeoPackage, or "
            "any point or disk layer; geographic coordinates are projected to the local UTM "
            "zone), test complete spatial randomness with a global envelope test of L, fit "
            "the Strauss model by maximum pseudo-likelihood (r profiled over a grid) and the "
            "Matern cluster and Thomas models by minimum contrast on K, test the fit of each "
            "and say which placement fits. With --scenario, simulate the fitted model and the "
            "runner-up on that network and state the paper's stance for the regime."
        ),
    )
    cmd.add_argument("obstacles", type=Path, metavar="OBSTACLES", help="point or disk layer")
    cmd.add_argument("--layer", help="layer of OBSTACLES (default: 'obstacles' if present)")
    w = cmd.add_argument_group("window (one is required)")
    w.add_argument("--window", type=Path, metavar="FILE", help="polygon layer of the window")
    w.add_argument("--window-layer", help="layer of --window (default: the first)")
    w.add_argument(
        "--hull", action="store_true", help="use the points' convex hull (with a warning)"
    )
    w.add_argument(
        "--buffer",
        type=float,
        metavar="D",
        help="use the convex hull buffered by D (CRS units, metres once projected)",
    )
    f = cmd.add_argument_group("fitting")
    f.add_argument("--nsim", type=int, default=99, help="simulations per envelope test (99)")
    f.add_argument("--test", choices=("mad", "dclf"), default="mad", help="test statistic")
    f.add_argument(
        "--r-grid",
        metavar="START,STOP,NUM",
        help="Strauss radius grid, NUM at most 1000 (default: 1/80 to 1/8 of the window's "
        "shorter side, 40 values)",
    )
    f.add_argument("--nboot", type=int, default=0, help="bootstrap patterns for intervals (0)")
    f.add_argument(
        "--calibrate",
        action="store_true",
        help="also fit the Beta laws of the marks of true and false obstacles (needs truth, p)",
    )
    f.add_argument(
        "--sensor-out",
        type=Path,
        metavar="FILE.json",
        help="with --calibrate: write the fitted Beta laws there (true_beta, false_beta and "
        "their fits), for oopgis route/compare --sensor FILE.json",
    )
    r = cmd.add_argument_group("recommendation")
    r.add_argument(
        "--scenario",
        help="'lattice' (the paper's) or a case-study file or name: simulate the fitted model "
        "and the runner-up there with RD",
    )
    r.add_argument("--reps", type=int, default=100, help="realizations per model (100)")
    r.add_argument("--true-fraction", type=float, default=0.5, help="share of true obstacles")
    o = cmd.add_argument_group("output")
    o.add_argument("--seed", type=int, default=0, help="seed (default: 0)")
    o.add_argument("--out", type=Path, help="output GeoPackage (window, points, envelopes)")
    o.add_argument("--png-l", type=Path, metavar="FILE", help="figure: L with envelopes")
    o.add_argument("--png-profile", type=Path, metavar="FILE", help="figure: profile PL over r")
    o.add_argument("--json", action="store_true", help="print the JSON summary on stdout")
    add_progress_option(
        o,
        "progress on stderr, one bar (or JSON lines with a 'stage') per stage: the envelope "
        "simulations and fits, the bootstraps, the recommendation (default: a bar on terminals)",
    )
    cmd.set_defaults(func=run)
    return cmd


def _grid(text: str | None) -> np.ndarray | None:
    from ..processes.fit import MAX_R_GRID

    if text is None:
        return None
    parts = text.split(",")
    try:
        start, stop, num = float(parts[0]), float(parts[1]), int(parts[2])
    except (IndexError, ValueError):
        msg = f"--r-grid must be START,STOP,NUM, got {text!r}"
        raise InvalidParameterError(msg) from None
    if len(parts) != 3 or not 0 < start < stop < np.inf or num < 2:
        msg = f"--r-grid needs 0 < START < STOP (finite) and NUM >= 2, got {text!r}"
        raise InvalidParameterError(msg)
    if num > MAX_R_GRID:  # checked before the grid (and its counts) is allocated
        msg = f"--r-grid asks for {num:,} radii; at most {MAX_R_GRID:,} are profiled (default 40)"
        raise InvalidParameterError(msg)
    return np.linspace(start, stop, num)


def _read_points(path: Path, layer: str | None) -> tuple[np.ndarray, Any, dict[str, Any]]:
    """Coordinates (projected), CRS and a note of what was read; marks when present."""
    import pyogrio
    import shapely

    from .._crs import as_crs, utm_crs_around
    from ..datasets import check_plain_file
    from ..processes.fit import duplicated_points

    if not path.exists():
        msg = f"obstacles file {str(path)!r} does not exist"
        raise InputFileError(msg)
    check_plain_file(path, what="obstacles file")  # a VRT could make GDAL read any file
    try:
        names = [str(n) for n in pyogrio.list_layers(path)[:, 0]]
        if layer is None:
            layer = "obstacles" if "obstacles" in names else names[0]
        df = pyogrio.read_dataframe(path, layer=layer)
    except Exception as exc:  # pyogrio raises several DataSource errors
        msg = f"cannot read obstacles file {str(path)!r}: {exc}"
        raise InputFileError(msg) from None
    geoms = df.geometry
    if len(geoms) and geoms.isna().any():
        msg = f"layer {layer!r} of {str(path)!r} has features without geometry"
        raise InputFileError(msg)
    kinds = set(geoms.geom_type) if len(geoms) else set()
    if kinds - {"Point", "Polygon", "MultiPolygon"}:
        msg = f"layer {layer!r} holds {sorted(kinds)}; give points or disks (polygons)"
        raise InputFileError(msg)
    note: dict[str, Any] = {"file": str(path), "layer": layer, "features": len(df)}
    if kinds & {"Polygon", "MultiPolygon"}:
        note["centres"] = "disk centroids"
    crs = as_crs(df.crs)
    if crs is not None and crs.name.startswith("Undefined"):
        crs = None
    if crs is not None and crs.is_geographic and len(geoms):
        # the zone around the points' circular mean longitude (right across the antimeridian)
        lonlat = shapely.get_coordinates(np.asarray(geoms.values))
        utm = utm_crs_around(lonlat[:, 0], lonlat[:, 1], what=f"the points of {str(path)!r}")
        note["projected"] = f"{crs.name} -> {utm.name}"
        geoms, crs = geoms.to_crs(utm), utm
    cent = geoms.centroid if kinds & {"Polygon", "MultiPolygon"} else geoms
    xy = np.column_stack([cent.x.to_numpy(), cent.y.to_numpy()]) if len(df) else np.zeros((0, 2))
    repeated = duplicated_points(xy)
    if repeated:
        msg = (
            f"layer {layer!r} of {str(path)!r} holds {repeated} duplicated point(s) ({len(xy)} "
            f"points at {len(xy) - repeated} places); the models are fitted to distinct points: "
            "remove the duplicates (keep one point per location) and fit again"
        )
        raise InputFileError(msg)
    note["crs"] = None if crs is None else crs.name
    marks = None
    if {"truth", "p"} <= set(df.columns):
        marks = (df["truth"].to_numpy().astype(bool), df["p"].to_numpy(dtype=float))
    note["_marks"] = marks
    return xy, crs, note


def _window(args: argparse.Namespace, xy: np.ndarray, crs: Any) -> tuple[Any, str]:
    import shapely

    from ..window import Window

    if args.window is not None:
        win = Window.from_file(args.window, layer=args.window_layer, to_crs=crs)
        local = win.crs is None or win.crs.name.startswith("Undefined")  # GeoPackage local SRS
        if crs is None and not local:
            msg = (
                f"the obstacles declare no CRS but the window {str(args.window)!r} is in "
                f"{getattr(win.crs, 'name', 'a local frame')}: give the points a CRS (or both "
                "a local frame)"
            )
            raise CRSError(msg)
        return win, f"polygon layer {str(args.window)!r}"
    if not args.hull and args.buffer is None:
        msg = "no window: give --window FILE (a polygon layer), or --hull / --buffer D"
        raise WindowError(msg)
    if len(xy) < 3:
        msg = f"a pattern needs at least 3 points to be fitted, got {len(xy)}"
        raise InvalidParameterError(msg)
    hull = shapely.convex_hull(shapely.multipoints(xy))
    if args.buffer is not None:
        if not args.buffer > 0:
            msg = f"--buffer must be > 0, got {args.buffer:g}"
            raise InvalidParameterError(msg)
        hull = hull.buffer(args.buffer)
        how = f"convex hull buffered by {args.buffer:g}"
    else:
        how = "convex hull"
    if hull.area <= 0:
        msg = "the points are collinear: their convex hull has no area; give --window"
        raise WindowError(msg)
    return Window(shapely.normalize(hull), crs=crs), how


def _check(args: argparse.Namespace) -> None:
    from .._files import check_writable

    for name in ("nsim", "nboot", "reps", "seed"):
        if getattr(args, name) < (1 if name in ("nsim", "reps") else 0):
            msg = f"--{name} must be >= {1 if name in ('nsim', 'reps') else 0}"
            raise InvalidParameterError(msg)
    if args.nsim < 19:
        msg = (
            f"--nsim {args.nsim} cannot reject at 5 %: the smallest Monte Carlo p-value is "
            f"1 / (nsim + 1) = {1 / (args.nsim + 1):.3g}; use at least 19 (99 is spatstat's)"
        )
        raise InvalidParameterError(msg)
    if args.window is not None and (args.hull or args.buffer is not None):
        msg = "give --window FILE or --hull / --buffer D, not both"
        raise InvalidParameterError(msg)
    inputs = [("OBSTACLES", args.obstacles), ("--window", args.window)]
    if args.sensor_out is not None:
        if not args.calibrate:
            msg = "--sensor-out writes the calibrated sensor; give --calibrate too"
            raise InvalidParameterError(msg)
        check_writable(args.sensor_out, suffixes=(".json",), inputs=inputs)
    if args.out is not None:
        check_writable(args.out, suffixes=(".gpkg",), inputs=inputs)
    for opt in ("png_l", "png_profile"):
        if getattr(args, opt) is not None:
            check_writable(getattr(args, opt), suffixes=(".png",), inputs=inputs)


def run(args: argparse.Namespace) -> int:
    """Run ``oopgis fit``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        The exit code (0).
    """
    from ..experiment import trial_rng
    from ..processes import fit as pfit

    _check(args)
    grid = _grid(args.r_grid)
    xy, crs, note = _read_points(args.obstacles, args.layer)
    marks = note.pop("_marks")
    window, how = _window(args, xy, crs)
    note["window"] = how
    sensor = _calibrate(marks) if args.calibrate else None  # inputs checked before the fit
    scen = None if args.scenario is None else _scenario(args)  # read before the long fit
    rng = trial_rng(args.seed, 0)
    bar = _stage(args, "envelopes", "pattern", 4 * args.nsim + 3)
    with warnings.catch_warnings(), closing(bar):
        warnings.simplefilter("ignore", HardCoreWarning)
        cmp = pfit.compare_models(
            xy, window, rng, nsim=args.nsim, test=args.test, r=grid, progress=bar
        )
    strauss, clusters = _bootstraps(args, xy, window, grid)
    if args.window is None:  # said once the fit stands: a failing fit prints its error alone
        warnings.warn(
            f"the window is the points' {how}: an estimated window shrinks the area, inflates "
            "the intensity and makes the pattern look more regular near its edge",
            stacklevel=1,
        )
    summary = _summary(args, note, window, cmp, strauss, clusters)
    if sensor is not None:
        summary["sensor"] = sensor
        if args.sensor_out is not None:
            _write_sensor(args.sensor_out, summary["sensor"], note)
    if args.scenario is not None:
        summary["recommendation"] = _recommend(args, scen, cmp, strauss, clusters, len(xy), summary)
    summary = _finite(summary)
    _outputs(args, xy, window, crs, cmp, strauss, summary)
    if args.json:
        print(json.dumps(summary, default=json_default))
    else:
        _print(args, summary)
    return 0


def _stage(args: argparse.Namespace, name: str, unit: str, total: int) -> Progress:
    """Return the progress of one stage of ``oopgis fit`` (``--progress``)."""
    return Progress(args.progress, desc=f"fit: {name}", unit=unit, total=total, stage=name)


def _bootstraps(
    args: argparse.Namespace, xy: np.ndarray, window: Any, grid: np.ndarray | None
) -> tuple[Any, dict[str, Any]]:
    """Fit Strauss and the cluster models with their bootstraps (one stage of progress)."""
    from ..experiment import trial_rng
    from ..processes import fit as pfit

    nb = args.nboot
    bar = _stage(args, "bootstrap", "pattern", 3 * nb) if nb else None

    def part(k: int) -> Any:
        """Report model ``k``'s replicates after those of the models before it."""
        if bar is None:
            return None
        return lambda done, _: bar(k * nb + done, 3 * nb)

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HardCoreWarning)
            strauss = pfit.fit_strauss(
                xy, window, r=grid, nboot=nb, rng=trial_rng(args.seed, 1), progress=part(0)
            )
        if bar is not None:  # a fit that is not resampled (gamma > 1) has its units done
            bar(nb, 3 * nb)
        clusters = {}
        for k, name in enumerate(("matern", "thomas"), start=1):
            clusters[name] = pfit.fit_cluster(
                xy, window, model=name, nboot=nb, rng=trial_rng(args.seed, 2), progress=part(k)
            )
            if bar is not None:
                bar((k + 1) * nb, 3 * nb)
    finally:
        if bar is not None:
            bar.close()
    return strauss, clusters


def _summary(
    args: argparse.Namespace,
    note: dict[str, Any],
    window: Any,
    cmp: dict[str, Any],
    strauss: Any,
    clusters: dict[str, Any],
) -> dict[str, Any]:
    return {
        "input": note,
        "n": int(strauss.fit.n),
        "window_area": window.area,
        "csr_test": cmp["csr"].to_dict(),
        "strauss": strauss.to_dict(),
        "matern": clusters["matern"].to_dict(),
        "thomas": clusters["thomas"].to_dict(),
        "goodness_of_fit": {k: v.to_dict() for k, v in cmp["tests"].items()},
        "p_values": cmp["p_values"],
        "aic": cmp["aic"],
        "verdict": cmp["verdict"],
        "runner_up": cmp["runner_up"],
        "clarity": cmp["clarity"],
        "alpha": cmp["alpha"],
        "seed": args.seed,
    }


def _finite(value: Any) -> Any:
    """``value`` with every NaN or infinite float as None (JSON null: not available)."""
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if np.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


def _calibrate(marks: Any) -> dict[str, Any]:
    from ..sensor import calibrate_sensor

    if marks is None:
        msg = "--calibrate needs a layer with truth and p fields"
        raise InvalidParameterError(msg)
    return calibrate_sensor(marks[1], truth=marks[0]).to_dict()


def _write_sensor(path: Path, sensor: dict[str, Any], note: dict[str, Any]) -> None:
    """Write the calibrated sensor (``oopgis route/compare --sensor``), atomically."""
    from .._files import write_bytes

    data = {
        **sensor,
        "from": {k: note[k] for k in ("file", "layer", "features") if k in note},
        "what": "Beta laws of the marks p of true and false obstacles, fitted by maximum "
        "likelihood (oopgis fit --calibrate); read by oopgis route/compare --sensor",
    }
    text = json.dumps(_finite(data), default=json_default, allow_nan=False, indent=1)
    write_bytes(path, (text + "\n").encode("utf-8"))


def _scenario(args: argparse.Namespace) -> Any:
    from ..scenarios import load_scenario, paper_scenario

    if args.scenario == "lattice":
        return paper_scenario()
    return load_scenario(args.scenario).scenario


def _recommend(
    args: argparse.Namespace,
    scen: Any,
    cmp: dict[str, Any],
    strauss: Any,
    clusters: dict[str, Any],
    n: int,
    summary: dict[str, Any],
) -> dict[str, Any]:
    from ..experiment.diagnose import Simulation, recommend
    from ..obstacles import SensorModel

    sensor = None
    if "sensor" in summary:
        s = summary["sensor"]
        sensor = SensorModel(tuple(s["true_beta"]), tuple(s["false_beta"]))
    models = {"strauss": strauss.fit.process()}
    models.update({k: c.process() for k, c in clusters.items() if not c.degenerate})
    params = {
        "strauss": {"d": strauss.fit.r, "gamma": strauss.fit.gamma},
        **{k: {"parents": c.kappa * scen.window.area, "r0": c.scale} for k, c in clusters.items()},
    }
    distinct = len({cmp["verdict"], cmp["runner_up"], "csr"})
    bar = _stage(args, "recommendation", "rep", distinct * args.reps)
    with warnings.catch_warnings(), closing(bar):
        warnings.simplefilter("ignore")  # unreachable hard cores are counted in the summaries
        return recommend(
            scen,
            models,
            cmp["verdict"],
            cmp["runner_up"],
            n,
            simulation=Simulation(
                true_fraction=args.true_fraction, reps=args.reps, seed=args.seed, sensor=sensor
            ),
            params=params,
            progress=bar,
        )


def _outputs(
    args: argparse.Namespace,
    xy: np.ndarray,
    window: Any,
    crs: Any,
    cmp: dict[str, Any],
    strauss: Any,
    summary: dict[str, Any],
) -> None:
    from .._files import committed_together

    with committed_together():  # every output or none (a failure, Ctrl-C)
        if args.out is not None:
            _write_gpkg(args.out, xy, window, crs, cmp, strauss, summary)
        if args.png_l is not None:
            _plot_l(args.png_l, cmp)
        if args.png_profile is not None:
            _plot_profile(args.png_profile, strauss)


def _write_gpkg(
    dest: Path,
    xy: np.ndarray,
    window: Any,
    crs: Any,
    cmp: dict[str, Any],
    strauss: Any,
    summary: dict[str, Any],
) -> None:
    import geopandas as gpd
    import pandas as pd
    import shapely

    from .. import io

    pts = gpd.GeoDataFrame({"id": np.arange(len(xy))}, geometry=shapely.points(xy), crs=crs)
    env = []
    for name, test in cmp["tests"].items():
        e = test.envelope.copy()
        e.insert(0, "model", name)
        env.append(e)
    layers = [
        (
            "window",
            gpd.GeoDataFrame({"area": [window.area]}, geometry=[window.geometry], crs=crs),
            "Polygon",
        ),
        ("observed_points", pts, "Point"),
        ("envelopes", pd.concat(env, ignore_index=True), None),
        ("strauss_profile", strauss.table, None),
        ("fit_summary", pd.DataFrame({"json": [json.dumps(summary, default=json_default)]}), None),
    ]
    if window.geometry.geom_type == "MultiPolygon":
        layers[0] = ("window", layers[0][1], "MultiPolygon")
    io.write_layers(dest, layers, crs=crs, description="oopgis fit")


def _plot_l(path: Path, cmp: dict[str, Any]) -> None:
    from matplotlib.figure import Figure

    from ..plot import save_png

    fig = Figure(figsize=(11.0, 4.8))
    ax = fig.add_subplot()
    test = cmp["csr"]
    e = test.envelope
    ax.fill_between(
        e["r"],
        e["lo"] - e["r"],
        e["hi"] - e["r"],
        color="0.85",
        label=f"global {int(round(100 * (1 - cmp['alpha'])))} % band, CSR",
    )
    ax.plot(e["r"], e["plo"] - e["r"], color="0.6", lw=0.8, ls=":", label="pointwise min/max")
    ax.plot(e["r"], e["phi"] - e["r"], color="0.6", lw=0.8, ls=":")
    ax.axhline(0.0, color="k", lw=0.8, ls="--", label="CSR: L(r) = r")
    ax.plot(e["r"], e["obs"] - e["r"], color="C3", lw=1.8, label="observed")
    colors = {"strauss": "C0", "matern": "C2", "thomas": "C4"}
    verdict = cmp["verdict"]
    if verdict != "csr":
        v = cmp["tests"][verdict].envelope
        band = v["lo"] - v["r"], v["hi"] - v["r"]
        ax.fill_between(v["r"], *band, color=colors[verdict], alpha=0.15,
                        label=f"global band, fitted {verdict}")  # fmt: skip
    for name in dict.fromkeys([verdict, cmp["runner_up"], "strauss"]):
        if name == "csr":
            continue
        t = cmp["tests"][name]
        note = " (gamma > 1: as CSR)" if "CSR" in t.model else ""
        ax.plot(t.envelope["r"], t.envelope["mean"] - t.envelope["r"], color=colors[name],
                lw=1.0, label=f"fitted {name}{note}, mean of {t.nsim}")  # fmt: skip
    ax.set_xlabel("r (CRS units)")
    ax.set_ylabel("L(r) − r")
    ax.set_title(
        f"{test.test.upper()} test of CSR: p = {test.p_value:.3g} ({test.nsim} simulations, "
        f"same n); verdict {cmp['verdict']}",
        fontsize=10,
    )
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    fig.subplots_adjust(left=0.07, right=0.7, bottom=0.12, top=0.9)
    save_png(fig, path)


def _plot_profile(path: Path, strauss: Any) -> None:
    from matplotlib.figure import Figure

    from ..plot import save_png

    fig = Figure(figsize=(6.5, 4.2))
    ax = fig.add_subplot()
    t = strauss.table
    ax.plot(t["r"], t["logpl"], marker="o", ms=3, color="C0")
    f = strauss.fit
    note = " (> 1: attractive, not a Strauss process)" if f.gamma > 1 else ""
    note = " (hard core)" if f.hard_core else note
    ax.axvline(f.r, color="C3", ls="--", lw=1.0, label=f"r = {f.r:.3g}, γ = {f.gamma:.3g}{note}")
    if strauss.r_ci is not None:
        ax.axvspan(
            *strauss.r_ci,
            color="C3",
            alpha=0.12,
            label=f"bootstrap {int(round(100 * f.level))} % interval of r",
        )
    ax.set_xlabel("interaction radius r (CRS units)")
    ax.set_ylabel("log pseudo-likelihood")
    ax.set_title(
        f"Strauss profile pseudo-likelihood (border {f.rbord:.3g}, {f.n_used} of {f.n} points)",
        fontsize=10,
    )
    ax.legend(fontsize=8)
    save_png(fig, path)


def _print_fits(s: dict[str, Any]) -> None:
    st = s["strauss"]
    ci = st["gamma_ci"]
    if st["hard_core"]:
        gci = "hard core"
    elif ci is None or None in ci:  # no finite standard error (e.g. gamma > 1: clustering)
        gci = "no interval: the sandwich variance is not positive"
    else:
        gci = f"{ci[0]:.3g}, {ci[1]:.3g}"
    print(
        f"Strauss: r = {st['r']:.4g}, gamma = {st['gamma']:.4g} ({gci}), beta = "
        f"{st['beta']:.4g} per unit area ({st['n_used']} of {s['n']} points past the border)"
    )
    if st["nboot"]:
        print(
            f"  bootstrap {int(round(100 * st['level']))} % ({st['nboot']}): r "
            f"[{st['r_ci'][0]:.4g}, {st['r_ci'][1]:.4g}], gamma [{st['gamma_boot_ci'][0]:.3g}, "
            f"{st['gamma_boot_ci'][1]:.3g}]"
        )
    for name in ("matern", "thomas"):
        m = s[name]
        if m["degenerate"]:
            print(
                f"{name}: degenerate fit ({m['parents']:.3g} parents for {s['n']} points, "
                f"{m['scale_name']} {m['scale']:.3g}), the Poisson limit: no clustering"
            )
            continue
        print(
            f"{name}: kappa = {m['parents']:.4g} parents in the window ({m['kappa']:.4g} per "
            f"unit area), {m['scale_name']} = {m['scale']:.4g}, mu = {m['mu']:.4g}"
        )
        if m["nboot"]:
            lv = int(round(100 * m["level"]))
            print(
                f"  bootstrap {lv} % ({m['nboot']}): kappa [{m['parents_ci'][0]:.4g}, "
                f"{m['parents_ci'][1]:.4g}], {m['scale_name']} [{m['scale_ci'][0]:.4g}, "
                f"{m['scale_ci'][1]:.4g}], mu [{m['mu_ci'][0]:.4g}, {m['mu_ci'][1]:.4g}]"
            )


def _print_recommendation(rec: dict[str, Any]) -> None:
    print(f"stance ({rec['regime']}): {rec['strategy']}")
    print(f"paper: {rec['paper_region']}")
    for label in ("verdict", "runner_up", "uniform"):
        r = rec[label]
        if label == "runner_up" and r["model"] == "csr":
            continue  # the uniform reference, printed below
        print(
            f"  RD cost, {r['model']}: {r['cost_mean']:.4g} [{r['cost_ci'][0]:.4g}, "
            f"{r['cost_ci'][1]:.4g}] (95% bootstrap percentile) over {r['cost_over']}"
        )
    for d in rec["differences"].values():
        if d["model"] != "csr":
            print(
                f"  {d['model']} minus uniform: {d['minus_uniform']:+.4g} "
                f"[{d['ci'][0]:+.4g}, {d['ci'][1]:+.4g}]"
            )


def _print(args: argparse.Namespace, s: dict[str, Any]) -> None:
    inp = s["input"]
    extra = f", projected {inp['projected']}" if "projected" in inp else ""
    print(
        f"{s['n']} points from {inp['layer']!r}{extra}; window: {inp['window']} "
        f"(area {s['window_area']:.6g})"
    )
    c = s["csr_test"]
    print(
        f"CSR {c['test']} test: statistic {c['statistic']:.4g}, p = {c['p_value']:.3g} "
        f"({c['nsim']} simulations with the observed count)"
    )
    _print_fits(s)
    pv = ", ".join(f"{k} {v:.3g}" for k, v in s["p_values"].items())
    print(
        f"goodness of fit ({c['test']}, p): {pv}; verdict {s['verdict']}, "
        f"runner-up {s['runner_up']}"
    )
    print(f"  {s['clarity']}")
    if "sensor" in s:
        t, f = s["sensor"]["true"], s["sensor"]["false"]
        print(
            f"sensor: true marks Beta({t['a']:.3g}, {t['b']:.3g}) from {t['n']}, false marks "
            f"Beta({f['a']:.3g}, {f['b']:.3g}) from {f['n']}"
        )
    if "recommendation" in s:
        _print_recommendation(s["recommendation"])
    for opt in ("out", "png_l", "png_profile", "sensor_out"):
        if getattr(args, opt) is not None:
            print(f"wrote {getattr(args, opt)}")
