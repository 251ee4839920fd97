"""``oopgis sample``: sample an obstacle field in a window and write it to a GeoPackage."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from ._common import (
    add_pattern_options,
    bounds,
    composition_from,
    json_default,
    pattern_info,
    sensor_from,
)

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``oopgis sample`` to the top-level subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``oopgis`` command's subparsers.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    smp = subparsers.add_parser(
        "sample",
        help="sample an obstacle field in a window and write it as GeoPackage layers",
        description=(
            "Sample obstacle centres from a point process in an insertion window, give each a "
            "truth and a Beta sensor mark, and write points, disks, the window and the "
            "sampler's diagnostics to a GeoPackage (readable by oopgis route --obstacles)."
        ),
    )
    add_pattern_options(smp)
    m = smp.add_argument_group("marks and disks")
    m.add_argument(
        "--radius",
        type=float,
        default=None,
        help="disk radius (default: the lattice's 4.5; required, in metres, with --window-file)",
    )
    m.add_argument(
        "--cost",
        type=float,
        default=None,
        help="disambiguation cost (default: the lattice's 5; required, in metres, with "
        "--window-file)",
    )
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
    w.add_argument(
        "--make-valid",
        action="store_true",
        help="repair invalid --window-file polygons (default: refuse them with the GEOS reason)",
    )
    o = smp.add_argument_group("output")
    o.add_argument("--seed", type=int, default=0, help="seed (default: 0)")
    o.add_argument("--out", type=Path, required=True, help="output GeoPackage")
    o.add_argument(
        "--png",
        type=Path,
        metavar="FILE",
        help="map of the sampled disks in the window, to scale: .png, .svg or .pdf by suffix",
    )
    o.add_argument("--json", action="store_true", help="print one JSON summary on stdout")
    smp.set_defaults(func=run)
    return smp


def run(args: argparse.Namespace) -> int:
    """Run ``oopgis sample``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options.

    Returns
    -------
    int
        The exit code (0).
    """
    from .. import io
    from .._files import check_writable
    from ..experiment import trial_rng
    from ..obstacles import sample_field

    sensor = sensor_from(args)
    if args.seed < 0:
        msg = f"--seed must be >= 0, got {args.seed}"
        raise InvalidParameterError(msg)
    inputs = [("--window-file", args.window_file)]
    check_writable(args.out, suffixes=(".gpkg",), inputs=inputs)
    if args.png is not None:
        from ..plot import FIGURE_SUFFIXES

        check_writable(args.png, suffixes=FIGURE_SUFFIXES, inputs=inputs)
    window = _window(args)
    _disk_defaults(args, window)
    composition = composition_from(args, window)
    field = sample_field(
        window,
        composition,
        trial_rng(args.seed, 0),
        radius=args.radius,
        cost=args.cost,
        sensor=sensor,
    )
    diag = {k: v for k, v in field.meta.get("diagnostics", {}).items() if not k.endswith("trace")}
    run_info = _run_info(args, sensor, window, diag)
    io.write_obstacles(args.out, field=field, window=window, run=run_info)
    if args.png is not None:
        from ..plot import plot_obstacles, save_figure

        title = f"{run_info['pattern']} obstacles, seed {args.seed}"
        save_figure(plot_obstacles(field, window, title=title), args.png)
    if args.json:
        summary = {"n": len(field), "n_true": field.n_true, "n_false": field.n_false, **diag}
        print(json.dumps(summary, default=json_default))
    else:
        extra = ", ".join(f"{k} {v}" for k, v in diag.items())
        print(f"{len(field)} obstacles ({field.n_true} true){'; ' + extra if extra else ''}")
        print(f"wrote {args.out}")
        if args.png is not None:
            print(f"wrote {args.png}")
    return 0


def _window(args: argparse.Namespace) -> Any:
    """Read the window of ``--window-file``, else build the rectangle of ``--window``."""
    from ..window import Window

    if args.window_file is not None:
        return Window.from_file(
            args.window_file, layer=args.window_layer, make_valid=args.make_valid
        )
    return Window.rectangle(*bounds("--window", args.window))


def _disk_defaults(args: argparse.Namespace, window: Any) -> None:
    """Fill the lattice's radius 4.5 and cost 5; a window in a CRS needs both given."""
    if window.crs is not None:
        missing = [f"--{k}" for k in ("radius", "cost") if getattr(args, k) is None]
        if missing:
            msg = (
                f"a --window-file in {window.crs.name} is not the lattice: give "
                f"{' and '.join(missing)} in metres (the lattice's radius 4.5 and cost 5 do "
                "not apply)"
            )
            raise InvalidParameterError(msg)
    args.radius = 4.5 if args.radius is None else args.radius
    args.cost = 5.0 if args.cost is None else args.cost


def _run_info(
    args: argparse.Namespace, sensor: Any, window: Any, diag: dict[str, Any]
) -> dict[str, Any]:
    """Return the run metadata written to the GeoPackage."""
    return {
        "command": "sample",
        **pattern_info(args),
        "radius": args.radius,
        "cost": args.cost,
        "true_beta": list(sensor.true_beta),
        "false_beta": list(sensor.false_beta),
        "seed": args.seed,
        "window_area": window.area,
        **{f"diag_{k}": v for k, v in diag.items()},
    }
