"""Memory guards: estimate what a request needs before building it, and refuse past a limit."""

from __future__ import annotations

import os
import re

from .errors import InvalidParameterError, MemoryLimitError

__all__ = [
    "ENV_VAR",
    "check_memory",
    "format_bytes",
    "memory_limit",
    "parse_size",
    "physical_memory",
]

#: Environment variable holding the limit (``8G``, ``512M``, bytes); ``--max-memory`` sets it.
ENV_VAR = "OOPGIS_MAX_MEMORY"
#: Default limit: this share of the machine's physical memory.
DEFAULT_SHARE = 0.5
_UNITS = {"": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}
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


def check_memory(what: str, estimate: float, *, limit: int | None = None) -> None:
    """Raise when ``estimate`` bytes exceed the limit (``memory_limit()`` when not given).

    Parameters
    ----------
    what : str
        The request, as the message should name it (``"a 3000 x 3000 lattice route"``).
    estimate : float
        Its estimated peak memory in bytes.
    limit : int, optional
        The limit in bytes.

    Raises
    ------
    oopgis.errors.MemoryLimitError
        ``estimate > limit``; the message names both and how to raise the limit.
    """
    limit = memory_limit() if limit is None else int(limit)
    if estimate > limit:
        msg = (
            f"{what} needs about {format_bytes(estimate)} of memory, over the limit of "
            f"{format_bytes(limit)} (raise it with --max-memory or ${ENV_VAR}, e.g. 32G)"
        )
        raise MemoryLimitError(msg)
