"""Memory guards: estimate what a request needs before building it, and refuse past a limit.

Two figures bound a request: the configured limit (``--max-memory``, ``$OOPGIS_MAX_MEMORY``,
else half the physical memory) and the room the system leaves the process, the smallest of the
memory available now, the process's address-space and data limits (``ulimit -v``, ``ulimit
-d``) less what it already uses, and its control group's limit less its usage. Raising the
configured limit never lifts the second: past it the process would die mid-run.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from .errors import InvalidParameterError, MemoryLimitError

__all__ = [
    "ENV_VAR",
    "Room",
    "check_memory",
    "format_bytes",
    "memory_limit",
    "memory_rooms",
    "parse_size",
    "physical_memory",
    "system_room",
]

#: Environment variable holding the limit (``8G``, ``512M``, bytes); ``--max-memory`` sets it.
ENV_VAR = "OOPGIS_MAX_MEMORY"
#: Default limit: this share of the machine's physical memory.
DEFAULT_SHARE = 0.5
_UNITS = {"": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}
#: Where the control-group file system is mounted (a module attribute: tests point it elsewhere).
CGROUP_ROOT = Path("/sys/fs/cgroup")
#: The process's own ``/proc`` entry and the system's memory figures (likewise).
PROC_SELF = Path("/proc/self")
MEMINFO = Path("/proc/meminfo")
#: Limits at or above this many bytes mean "no limit" (cgroup v1 writes 2**63 - 4096 for none).
_UNLIMITED = 2**60
_SIZE = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*([KMGT]?)(?:I?B)?\s*$", re.IGNORECASE)


def parse_size(text: str | int | float, *, name: str = "memory limit") -> int:
    """Return a size in bytes from ``"8G"``, ``"512MiB"``, ``"1.5g"`` or a number of bytes.

    Parameters
    ----------
    text : str or int or float
        The size; units K, M, G, T are powers of 1024 (``B``/``iB`` suffixes allowed).
    name : str
        What the size is, for the error message.

    Returns
    -------
    int
        Bytes (> 0).

    Raises
    ------
    oopgis.errors.InvalidParameterError
        Not a positive size.
    """
    if isinstance(text, bool):
        text = str(text)
    if isinstance(text, (int, float)):
        value, unit = float(text), ""
    else:
        m = _SIZE.match(str(text))
        if m is None:
            msg = f"{name} must be a size such as 8G, 512M or a number of bytes, got {text!r}"
            raise InvalidParameterError(msg)
        value, unit = float(m.group(1)), m.group(2).upper()
    size = value * _UNITS[unit]
    if not 0 < size < 2**63:
        msg = f"{name} must be a positive size, got {text!r}"
        raise InvalidParameterError(msg)
    return int(size)


def physical_memory() -> int:
    """Return the machine's physical memory in bytes (0 when the system does not say)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # not POSIX, or the name is unknown
        return 0


def memory_limit() -> int:
    """Return the memory limit in bytes: ``$OOPGIS_MAX_MEMORY``, else half the physical memory.

    Returns
    -------
    int
        Bytes; 16 GiB when neither is known.

    Raises
    ------
    oopgis.errors.InvalidParameterError
        ``$OOPGIS_MAX_MEMORY`` is set but is not a size.
    """
    text = os.environ.get(ENV_VAR, "").strip()
    if text:
        return parse_size(text, name=f"${ENV_VAR}")
    total = physical_memory()
    return int(total * DEFAULT_SHARE) if total else 16 * 2**30


def format_bytes(n: float) -> str:
    """Return ``n`` bytes as a short human string (``6.6 GiB``)."""
    for unit in ("B", "KiB", "MiB", "GiB"):
        if abs(n) < 1024 or unit == "GiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return f"{n:.1f} GiB"  # pragma: no cover - the loop always returns


@dataclass(frozen=True)
class Room:
    """Memory the system leaves the process under one of its limits.

    Attributes
    ----------
    bytes : int
        What is left (never negative).
    limit : str
        The limit, as messages name it (``"the process's address-space limit (ulimit -v,
        RLIMIT_AS) of 3.8 GiB, 720.0 MiB of it in use"``).
    hint : str
        How to get more.
    """

    bytes: int
    limit: str
    hint: str = "raise that limit"


def memory_rooms() -> list[Room]:
    """Return the room left under each limit the system sets (those that are set and readable).

    The memory available now (``MemAvailable`` and ``SwapFree`` of ``/proc/meminfo``); the soft
    ``RLIMIT_AS`` less the process's ``VmSize`` and ``RLIMIT_DATA`` less its ``VmData``
    (``/proc/self/status``); the cgroup v2 ``memory.max`` less ``memory.current`` and the v1
    ``memory.limit_in_bytes`` less ``memory.usage_in_bytes``, at the process's group and each
    one above it (under :data:`CGROUP_ROOT`). Unlimited or absent ones are left out.

    Returns
    -------
    list of Room
    """
    rooms = []
    info = _kib_fields(MEMINFO)
    if "MemAvailable" in info:
        avail = info["MemAvailable"] + info.get("SwapFree", 0)
        rooms.append(
            Room(
                avail,
                "the memory the system has free now (MemAvailable and SwapFree)",
                "free some memory",
            )
        )
    status = _kib_fields(PROC_SELF / "status")
    for name, used_key, how in (("AS", "VmSize", "address-space"), ("DATA", "VmData", "data")):
        cap = _rlimit(name)
        if cap is not None:
            used = status.get(used_key, 0)
            flag = "-v" if name == "AS" else "-d"
            rooms.append(
                Room(
                    max(cap - used, 0),
                    f"the process's {how} limit (ulimit {flag}, RLIMIT_{name}) of "
                    f"{format_bytes(cap)}, {format_bytes(used)} of it in use",
                )
            )
    rooms += _cgroup_rooms(CGROUP_ROOT)
    return rooms


def system_room() -> Room | None:
    """Return the tightest of :func:`memory_rooms` (``None`` when the system sets none)."""
    return min(memory_rooms(), key=lambda r: r.bytes, default=None)


def check_memory(what: str, estimate: float, *, limit: int | None = None) -> None:
    """Raise when ``estimate`` bytes exceed the limit or the room the system leaves.

    Parameters
    ----------
    what : str
        The request, as the message should name it (``"a 3000 x 3000 lattice route"``).
    estimate : float
        Its estimated peak memory in bytes.
    limit : int, optional
        The limit in bytes (default :func:`memory_limit`); the system's own limits
        (:func:`system_room`) hold whatever it is.

    Raises
    ------
    oopgis.errors.MemoryLimitError
        ``estimate`` is over the tighter of the two; the message names the limit that binds
        and how to raise it.
    """
    limit = memory_limit() if limit is None else int(limit)
    room = system_room() if estimate > 0 else None
    if room is not None and room.bytes < limit and estimate > room.bytes:
        msg = (
            f"{what} needs about {format_bytes(estimate)} of memory, but only "
            f"{format_bytes(room.bytes)} is left under {room.limit}: make the request smaller "
            f"or {room.hint}"
        )
        raise MemoryLimitError(msg)
    if estimate > limit:
        msg = (
            f"{what} needs about {format_bytes(estimate)} of memory, over the limit of "
            f"{format_bytes(limit)} (raise it with --max-memory or ${ENV_VAR}, e.g. 32G)"
        )
        raise MemoryLimitError(msg)


def _kib_fields(path: Path) -> dict[str, int]:
    """Return the ``Name:  123 kB`` fields of a ``/proc`` file in bytes (empty if unreadable)."""
    out: dict[str, int] = {}
    try:
        text = path.read_text(encoding="ascii", errors="replace")
    except OSError:
        return out
    for line in text.splitlines():
        key, _, rest = line.partition(":")
        parts = rest.split()
        if len(parts) == 2 and parts[1] == "kB" and parts[0].isdigit():
            out[key.strip()] = int(parts[0]) * 1024
    return out


def _rlimit(name: str) -> int | None:
    """Return the soft ``RLIMIT_<name>`` in bytes, or ``None`` when unlimited or unknown."""
    try:
        import resource
    except ImportError:  # pragma: no cover - not POSIX
        return None
    try:
        soft, _ = resource.getrlimit(getattr(resource, f"RLIMIT_{name}"))
    except (AttributeError, OSError, ValueError):  # pragma: no cover - not on this system
        return None
    if soft == resource.RLIM_INFINITY or soft < 0 or soft >= _UNLIMITED:
        return None
    return int(soft)


def _cgroup_rooms(root: Path) -> list[Room]:
    """Return the room under each memory limit of the process's cgroup and the ones above it.

    cgroup v2 keeps ``memory.max`` and ``memory.current`` in the group's folder under ``root``;
    v1 keeps ``memory.limit_in_bytes`` and ``memory.usage_in_bytes`` under ``root/memory``. The
    group's path comes from ``/proc/self/cgroup`` (a container sees its own group at ``root``).
    """
    v2, v1 = _own_cgroups()
    rooms = []
    for base, rel, limit_file, usage_file, name in (
        (root, v2, "memory.max", "memory.current", "memory.max"),
        (root / "memory", v1, "memory.limit_in_bytes", "memory.usage_in_bytes", "v1 memory"),
    ):
        for folder in _cgroup_chain(base, rel):
            cap = _read_number(folder / limit_file)
            if cap is None or cap >= _UNLIMITED:
                continue
            used = _read_number(folder / usage_file) or 0
            rooms.append(
                Room(
                    max(cap - used, 0),
                    f"the control group's memory limit ({name} = {format_bytes(cap)} in "
                    f"{str(folder)!r}, {format_bytes(used)} of it in use)",
                )
            )
    return rooms


def _own_cgroups() -> tuple[str, str]:
    """Return the process's cgroup v2 path and its v1 memory-controller path (``""``: unknown)."""
    v2 = v1 = ""
    try:
        text = (PROC_SELF / "cgroup").read_text(encoding="utf-8", errors="replace")
    except OSError:
        return v2, v1
    for line in text.splitlines():
        parts = line.split(":", 2)
        if len(parts) != 3:
            continue
        if parts[0] == "0" and parts[1] == "":
            v2 = parts[2]
        elif "memory" in parts[1].split(","):
            v1 = parts[2]
    return v2, v1


def _cgroup_chain(base: Path, rel: str) -> list[Path]:
    """Return the group's folder under ``base`` and each one above it up to ``base`` (existing)."""
    if not base.is_dir():
        return []
    folder = base.joinpath(*[p for p in rel.split("/") if p and p != ".."])
    chain = []
    while True:
        if folder.is_dir():
            chain.append(folder)
        if folder == base or base not in folder.parents:
            break
        folder = folder.parent
    return chain


def _read_number(path: Path) -> int | None:
    """Return the integer in a cgroup file (``None`` for ``max``, absent or unreadable)."""
    try:
        text = path.read_text(encoding="ascii").strip()
    except (OSError, UnicodeDecodeError):
        return None
    return int(text) if text.isdigit() else None
