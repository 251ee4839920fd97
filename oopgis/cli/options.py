"""Which options were given, and which apply to the network a command runs on (one table)."""

from __future__ import annotations

import argparse
from collections.abc import Iterable, Sequence

from ..errors import InvalidParameterError

__all__ = ["APPLIES", "NETWORK_KINDS", "given_options", "network_kind", "refuse_inapplicable"]

#: The options selecting a network, in the order a kind is named; none: the paper's lattice.
NETWORK_KINDS = (
    "scenario", "place", "point", "bbox", "polygon", "osm_file", "graphml", "lines", "raster",
)  # fmt: skip

_ONLINE = ("place", "point", "bbox", "polygon")
_OSM = (*_ONLINE, "osm_file", "graphml")
_STREETS = (*_OSM, "lines")  # sources with one-way streets and speeds
_BUILT = (*_STREETS, "raster")  # real networks built from the options
_REAL = (*_BUILT, "scenario")

#: Option (argparse dest) → the network kinds it applies to ("lattice" for the paper's
#: lattice), and a hint for those it does not. Given anywhere else it is refused, never
#: silently ignored. Options absent from a command's parser are skipped.
APPLIES: dict[str, tuple[tuple[str, ...], str]] = {
    # the lattice's own
    "size": (("lattice",), "on a real network use --from/--to and a window option"),
    "window": (("lattice",), "on a real network use --window-file/--window-factor/--path-buffer"),
    # the endpoints (aliases --source/--target): x,y on the lattice, lon,lat or x,y elsewhere
    "from_": (("lattice", *_BUILT), "a --scenario file gives its endpoints ([route] from)"),
    "to": (("lattice", *_BUILT), "a --scenario file gives its endpoints ([route] to)"),
    # every real network's
    "max_snap": (
        _BUILT,
        "lattice endpoints are lattice points, and a --scenario file sets its own limit "
        "([route] max_snap)",
    ),
    "snap": (_REAL, "lattice endpoints must be lattice points (--from/--to X,Y)"),
    "connector": (_REAL, "lattice endpoints must be lattice points (--from/--to X,Y)"),
    # the window on a network built from the options (a scenario file has its [window] table)
    "window_factor": (_BUILT, "on the lattice use --window; a --scenario file: [window] factor"),
    "path_buffer": (_BUILT, "on the lattice use --window; a --scenario file: [window] path_buffer"),
    "keep_clear": (
        _BUILT,
        "the lattice window already leaves its endpoints outside; a --scenario file: [window] "
        "keep_clear",
    ),
    "on_network": (
        _BUILT,
        "the lattice's obstacles are placed in its window; a --scenario file: [window] on_network",
    ),
    "window_file": (("lattice", *_BUILT), "a --scenario file gives its window ([window] file)"),
    "make_valid": (("lattice", *_BUILT), "a --scenario file gives its window ([window] file)"),
    "cache": (_REAL, "the lattice is built in milliseconds; --cache is for real networks"),
    "placement": (("scenario",), "named placements belong to a --scenario file"),
    # how a network is built (a scenario file says it itself)
    "directed": (_STREETS, "the lattice and rasters are undirected"),
    "weight": (_STREETS, "the lattice and rasters are weighted by length"),
    "network_type": ((*_ONLINE, "osm_file"), "it selects OpenStreetMap ways"),
    "dist": (("point",), "it is the half-side of --point's square"),
    "osm_engine": (("osm_file",), "it chooses the reader of --osm-file"),
    "lines_layer": (("lines",), "it names a layer of --lines"),
    "snap_tolerance": (("lines",), "it joins the line ends of --lines"),
    "cost_field": (("lines",), "it names a field of --lines"),
    "oneway_field": (("lines",), "OpenStreetMap sources read one-way from the oneway tag"),
    "speed_field": (("lines",), "OpenStreetMap sources take osmnx's speeds"),
    "lines_where": (("lines",), "it filters the features of --lines"),
    "node": (("lines",), "it says how --lines are noded"),
    "level_field": (("lines",), "it names a field of --lines"),
    "passable": (("raster",), "it selects cells of --raster"),
    "below": (("raster",), "it selects cells of --raster"),
    "above": (("raster",), "it selects cells of --raster"),
    "cost_surface": (("raster",), "it reads --raster's values as costs"),
    "corner_cutting": (("raster",), "it shapes --raster's diagonals"),
}

#: How each kind is named in a refusal.
_LABELS = {
    "lattice": "the paper's lattice",
    "scenario": "a --scenario (its file says how the network is built)",
    **{k: "--" + k.replace("_", "-") for k in NETWORK_KINDS if k != "scenario"},
}


def given_options(parser: argparse.ArgumentParser, tokens: Sequence[str]) -> frozenset[str]:
    """Return the destinations of the options written on the command line.

    argparse fills every option with its default, so ``--weight length`` and no ``--weight``
    look alike afterwards; this reads the tokens instead (``--opt value``, ``--opt=value``
    and unique prefixes, as argparse takes them).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``oopgis`` parser (its subcommand is found from the tokens).
    tokens : sequence of str
        The command line after the program name.

    Returns
    -------
    frozenset of str

    Raises
    ------
    oopgis.errors.InvalidParameterError
        An option that takes a value given twice (argparse would keep the last silently),
        also under two of its names (``--from`` and its alias ``--source``), or ``--x``
        beside ``--no-x``.
    """
    sub = _subparser(parser, tokens)
    if sub is not None:  # the subcommand's options follow its name
        return given_options(sub, tokens[tokens.index(sub.prog.split()[-1]) + 1 :])
    actions = _option_actions(parser)
    seen: dict[str, str] = {}
    for token in tokens:
        if token == "--":
            break
        if not token.startswith("--"):
            continue
        name = token.split("=", 1)[0]
        hits = {name} if name in actions else {o for o in actions if o.startswith(name)}
        if len(hits) != 1:
            continue  # argparse has refused it already
        (option,) = hits
        dest, once = actions[option]
        if once and dest in seen:  # argparse would keep the last one without a word
            raise InvalidParameterError(_twice(parser, seen[dest], option))
        seen.setdefault(dest, option)
    return frozenset(seen)


def _twice(parser: argparse.ArgumentParser, first: str, option: str) -> str:
    """Say how an option was given twice: by one name, by two aliases, or as ``--x --no-x``."""
    if first == option:
        return f"{option} is given twice; give it once"
    action = parser._option_string_actions[option]  # noqa: SLF001
    if type(action).__name__ == "BooleanOptionalAction":
        return f"{option} contradicts {first}; give it once"
    name = action.option_strings[0]
    return f"{name} is given twice (as {first} and {option}, one option); give it once"


#: argparse actions that may be given several times (they collect or count).
_REPEATABLE = ("_AppendAction", "_AppendConstAction", "_CountAction", "_ExtendAction")


def _option_actions(parser: argparse.ArgumentParser) -> dict[str, tuple[str, bool]]:
    """Return ``{--option: (dest, given at most once)}``."""
    # argparse keeps no public map of option strings to their actions
    table = parser._option_string_actions  # noqa: SLF001
    return {opt: (a.dest, _once(a)) for opt, a in table.items() if opt.startswith("--")}


def _once(action: argparse.Action) -> bool:
    """Whether a second use would silently replace the first (a value, or ``--x``/``--no-x``).

    Collecting and counting actions take repeats, and a plain switch twice says the same.
    """
    kind = type(action).__name__
    if kind in _REPEATABLE:
        return False
    return action.nargs != 0 or kind == "BooleanOptionalAction"


def _subparser(
    parser: argparse.ArgumentParser, tokens: Sequence[str]
) -> argparse.ArgumentParser | None:
    for action in parser._subparsers._group_actions if parser._subparsers else ():  # noqa: SLF001
        choices = getattr(action, "choices", None) or {}
        for token in tokens:
            if token in choices:
                return choices[token]
    return None


def network_kind(args: argparse.Namespace, kinds: Iterable[str] = NETWORK_KINDS) -> str:
    """Return the network kind the options select: a source's option name, or ``"lattice"``."""
    for kind in kinds:
        if getattr(args, kind, None) is not None:
            return kind
    return "lattice"


def refuse_inapplicable(args: argparse.Namespace, kind: str) -> None:
    """Refuse every option given on the command line that does not apply to ``kind``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options, with ``given`` (:func:`given_options`; absent: nothing is refused).
    kind : str
        The network kind (:func:`network_kind`).

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Naming the first such option, the kinds it applies to and a hint.
    """
    for dest in sorted(getattr(args, "given", ())):
        if dest not in APPLIES:
            continue
        kinds, hint = APPLIES[dest]
        if kind in kinds:
            continue
        option = "--" + dest.rstrip("_").replace("_", "-")
        if dest == "node":
            option = "--no-node"
        where = "a lattice option" if kinds == ("lattice",) else _where(kinds)
        msg = f"{option} is {where}, not used by {_LABELS.get(kind, kind)}; {hint}"
        raise InvalidParameterError(msg)


def _where(kinds: tuple[str, ...]) -> str:
    if set(kinds) == {"lattice", *_BUILT}:
        return "an option of the lattice and of networks built from options"
    if set(kinds) == set(_BUILT):
        return "an option of real networks built from options"
    if set(kinds) == set(_REAL):
        return "a real-network option"
    if set(kinds) == set(_STREETS):
        return "an option of street networks (OpenStreetMap, --lines)"
    return "an option of " + ", ".join(_LABELS[k].split(" (")[0] for k in kinds)
