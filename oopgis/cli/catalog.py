"""``oopgis scenarios``, ``oopgis designs``, ``oopgis data``: what is shipped with oopgis."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from .. import datasets
from .._files import read_toml
from ..errors import InputFileError

__all__ = ["add_parser", "data_entries", "design_entries", "run", "scenario_entries"]

#: Network sources of a scenario file that download from OpenStreetMap.
_ONLINE_SOURCES = ("place", "point", "bbox", "polygon")


def add_parser(subparsers: Any) -> list[argparse.ArgumentParser]:
    """Add ``oopgis scenarios``, ``oopgis designs`` and ``oopgis data``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``oopgis`` command's subparsers.

    Returns
    -------
    list of argparse.ArgumentParser
        The three subcommands' parsers.
    """
    commands = (
        (
            "scenarios",
            "list the shipped case-study scenarios (for oopgis route --scenario NAME)",
            "List the case-study scenarios installed with oopgis: name, whether they run "
            "offline, and the first line of their description.",
            "print the file of one scenario",
        ),
        (
            "designs",
            "list the shipped sweep designs (for oopgis sweep NAME)",
            "List the sweep designs installed with oopgis (the paper's studies): name, "
            "pattern, composition and number of trials.",
            "print the file of one design",
        ),
        (
            "data",
            "list the shipped sample data sets, or print the path of one",
            "List the sample geodata installed with oopgis (OSM extracts, rasters, "
            "boundaries) with their licences; --path NAME prints one file, e.g. oopgis route "
            '--osm-file "$(oopgis data --path aguascalientes)".',
            "print the absolute path of one data set",
        ),
    )
    parsers = []
    for name, help_text, description, path_help in commands:
        p = subparsers.add_parser(name, help=help_text, description=description)
        p.add_argument("--path", metavar="NAME", help=path_help)
        p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
        p.set_defaults(func=run)
        parsers.append(p)
    return parsers


def run(args: argparse.Namespace) -> int:
    """Run ``oopgis scenarios``, ``oopgis designs`` or ``oopgis data``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options (``args.command`` names the subcommand).

    Returns
    -------
    int
        The exit code (0).

    Raises
    ------
    oopgis.errors.InputFileError
        ``--path`` of an unknown name.
    """
    if args.path is not None:
        path = _path_of(args.command, args.path)
        if args.json:
            print(json.dumps({"name": args.path, "path": str(path)}))
        else:
            print(path)
        return 0
    entries = {
        "scenarios": scenario_entries,
        "designs": design_entries,
        "data": data_entries,
    }[args.command]()
    if args.json:
        print(json.dumps({args.command: entries}))
    else:
        _print_table(args.command, entries)
    return 0


def _path_of(command: str, name: str) -> Path:
    """Return the absolute path of a shipped scenario, design or data set."""
    if command == "data":
        return datasets.sample(name).resolve()
    known = datasets.scenarios() if command == "scenarios" else datasets.designs()
    key = name.lower().replace("_", "-")
    for candidate in known:
        if candidate.lower().replace("_", "-") == key:
            finder = datasets.scenario_file if command == "scenarios" else datasets.design_file
            return finder(candidate).resolve()
    msg = f"unknown {command[:-1]} {name!r}; the shipped {command} are {', '.join(known)}"
    raise InputFileError(msg)


def scenario_entries() -> list[dict[str, Any]]:
    """List the shipped scenarios, without loading their networks.

    Returns
    -------
    list of dict
        ``name`` (for ``--scenario``), ``title`` (the file's ``name``), ``description`` (its
        first line), ``offline`` (no OpenStreetMap download needed) and ``path``.
    """
    entries = []
    for name in datasets.scenarios():
        path = datasets.scenario_file(name)
        spec = _read_toml(path)
        lines = str(spec.get("description", "")).strip().splitlines()
        network = spec.get("network", {})
        entries.append(
            {
                "name": name,
                "title": str(spec.get("name", name)),
                "description": lines[0] if lines else "",
                "offline": not any(k in network for k in _ONLINE_SOURCES),
                "path": str(path.resolve()),
            }
        )
    return entries


def design_entries() -> list[dict[str, Any]]:
    """List the shipped sweep designs.

    Returns
    -------
    list of dict
        ``name`` (for ``oopgis sweep NAME``), ``pattern``, ``composition``, ``trials``,
        ``cells``, ``replications``, ``description`` and ``path``.
    """
    from ..experiment import load_design

    entries = []
    for name in datasets.designs():
        design = load_design(name)
        entries.append(
            {
                "name": name,
                "pattern": design.pattern,
                "composition": design.composition,
                "trials": design.n_trials,
                "cells": design.n_cells,
                "replications": design.replications,
                "description": design.description,
                "path": str(datasets.design_file(name).resolve()),
            }
        )
    return entries


def data_entries() -> list[dict[str, Any]]:
    """List the shipped sample data sets.

    Returns
    -------
    list of dict
        ``name`` (for ``oopgis data --path NAME`` and ``sample:NAME`` in scenario files),
        ``description`` (with the licence) and ``path``.
    """
    return [
        {"name": name, "description": description, "path": str(datasets.sample(name).resolve())}
        for name, description in datasets.samples().items()
    ]


def _read_toml(path: Path) -> dict[str, Any]:
    """Read a shipped TOML file (a one-line error if unreadable)."""
    return read_toml(path, what="shipped file")


def _print_table(command: str, entries: list[dict[str, Any]]) -> None:
    """One line per entry, the name column aligned."""
    width = max((len(e["name"]) for e in entries), default=0)
    for e in entries:
        if command == "scenarios":
            where = "offline" if e["offline"] else "online "
            print(f"{e['name']:<{width}}  {where}  {e['description']}")
        elif command == "designs":
            print(
                f"{e['name']:<{width}}  {e['pattern']:<8}  {e['composition']:<6}  "
                f"{e['trials']:>7} trials"
            )
        else:
            print(f"{e['name']:<{width}}  {e['description']}")
