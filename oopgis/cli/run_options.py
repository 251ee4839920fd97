"""Option builders of the commands that sample obstacles and walk them (route, od, ...)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ._common import add_pattern_options

__all__ = ["MAX_REPS", "add_obstacle_options", "add_policy_options", "add_variant_options"]

#: Upper bound of ``--reps`` of route, compare and od: their rows are kept in memory (about
#: 1 KiB each, with the statistics computed at the end); larger studies belong to
#: ``oopgis sweep``, which streams rows to disk.
MAX_REPS = 100_000


def add_obstacle_options(r: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    """Add the pattern, the disks and the sensor marks; return their group."""
    g = add_pattern_options(r)
    g.add_argument("--radius", type=float, default=None, help="disk radius (default: 4.5)")
    g.add_argument(
        "--cost",
        type=float,
        default=None,
        help="disambiguation cost per disk, in the weight's unit (metres; seconds with "
        "--weight travel_time) (default: 5)",
    )
    g.add_argument(
        "--true-beta",
        default=None,
        metavar="A,B",
        help="Beta law of the marks of true obstacles (default: 6,2)",
    )
    g.add_argument(
        "--false-beta",
        default=None,
        metavar="A,B",
        help="Beta law of the marks of false obstacles (default: 2,6)",
    )
    g.add_argument(
        "--sensor",
        type=Path,
        metavar="FILE.json",
        help="the Beta laws of true and false marks from a calibration (oopgis fit --calibrate "
        "--sensor-out FILE.json), instead of --true-beta/--false-beta",
    )
    return g


def add_policy_options(parser: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    """Add the policy, its risk factor, the RD variants and the seed; return their group.

    The caller adds its own repetitions (``--reps``) to the group.
    """
    p = parser.add_argument_group("policy and runs")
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
    add_variant_options(p)
    p.add_argument("--seed", type=int, default=0, help="root seed (default: 0)")
    return p


def add_variant_options(p: argparse._ArgumentGroup) -> None:
    """Add the RD variants and the marks option (defaults: the specification)."""
    p.add_argument(
        "--penalty-mode",
        default="edge",
        choices=["edge", "crossing"],
        help="rd: every edge meeting an unresolved disk pays its penalty (edge, default), or "
        "each crossing of a disk pays it once (crossing: an edge pays it per end outside "
        "the disk, times the factor)",
    )
    p.add_argument(
        "--disambiguate-at",
        default="vertex",
        choices=["vertex", "contact"],
        help="rd: sense from the last vertex before the disk (vertex, default), or at the "
        "disk's first point on the edge, walking back to the vertex when it is true (contact)",
    )
    p.add_argument(
        "--marks",
        default="sampled",
        choices=["sampled", "mean"],
        help="sensor marks drawn from the Beta laws (sampled, default) or set to their means "
        "(mean: a_T/(a_T+b_T) for true, a_F/(a_F+b_F) for false obstacles)",
    )
