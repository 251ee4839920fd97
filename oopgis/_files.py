"""The one atomic writer: output checks, and files or folders moved into place only when done.

Also the one reader of JSON and TOML inputs (:func:`read_json`, :func:`read_toml`): bounded in
size and nesting, every failure one error naming the file.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import re
import shutil
import sys
import tempfile
import threading
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from ._interrupt import deferred
from .errors import InputFileError, OopgisError, OutputError

__all__ = [
    "MAX_INPUT_BYTES",
    "MAX_NESTING",
    "atomic_dir",
    "atomic_path",
    "check_apart",
    "check_folder_writable",
    "check_writable",
    "committed_together",
    "is_temporary",
    "parse_json",
    "read_json",
    "read_toml",
    "write_bytes",
    "write_fault",
]

#: Marker in the names of the private temporaries that :func:`atomic_path` creates.
_TMP = ".tmp-"


def check_writable(
    path: str | os.PathLike,
    *,
    suffixes: str | Sequence[str] = (".gpkg",),
    inputs: Sequence[tuple[str, Any]] = (),
) -> Path:
    """Check that an output file can be created at ``path``, before any work is done.

    The directory must exist and accept new files (tested by creating and removing a probe
    there), ``path`` must not be a directory and must end in one of ``suffixes``. An existing
    file at ``path`` is fine: writers replace it atomically.

    Parameters
    ----------
    path : str or os.PathLike
        Output file (``~`` is expanded).
    suffixes : str or sequence of str
        Accepted file extensions, compared case-insensitively (``".gpkg"``, ``".png"``...).
    inputs : sequence of (str, path or None)
        The command's input files by option name: ``path`` must be none of them (inputs are
        never overwritten). ``None`` entries are skipped.

    Returns
    -------
    pathlib.Path
        The absolute output path.

    Raises
    ------
    oopgis.errors.OutputError
        When the file cannot be written there, naming the path and the reason.
    """
    dest = Path(os.path.abspath(Path(path).expanduser()))
    allowed = (suffixes,) if isinstance(suffixes, str) else tuple(suffixes)
    if dest.suffix.lower() not in {s.lower() for s in allowed}:
        msg = f"output file {str(dest)!r} must end in {' or '.join(map(repr, allowed))}"
        raise OutputError(msg)
    if dest.is_dir():
        msg = f"output path {str(dest)!r} is a directory, not a file"
        raise OutputError(msg)
    for option, given in inputs:
        if given is not None and _same_file(dest, Path(str(given)).expanduser()):
            msg = (
                f"output file {str(dest)!r} is the input of {option}; inputs are never overwritten"
            )
            raise OutputError(msg)
    parent = dest.parent
    if not parent.exists():
        msg = f"cannot write {str(dest)!r}: directory {str(parent)!r} does not exist"
        raise OutputError(msg)
    if not parent.is_dir():
        msg = f"cannot write {str(dest)!r}: {str(parent)!r} is not a directory"
        raise OutputError(msg)
    try:
        probe = tempfile.mkdtemp(prefix=f".{dest.name}.probe-", dir=parent)
    except OSError as exc:
        msg = f"cannot write {str(dest)!r}: directory {str(parent)!r} is not writable ({exc})"
        raise OutputError(msg) from None
    os.rmdir(probe)
    return dest


def is_temporary(name: str) -> bool:
    """Whether a directory entry is a leftover temporary (hidden, ``.tmp-`` or ``.tmp``)."""
    return name.startswith(".") and (_TMP in name or name.endswith(".tmp"))


@contextlib.contextmanager
def atomic_path(dest: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path next to ``dest``; move it onto ``dest`` only if the block succeeds.

    The temporary file lives in a private directory ``.{name}.tmp-XXXX`` in ``dest``'s
    directory (same file system, so the final :func:`os.replace` is atomic; SQLite journals
    land there too). The file is flushed to disk before the rename. Whatever happens, that
    directory is removed: a failure leaves ``dest`` untouched. Inside a
    :func:`committed_together` block the rename waits for the block's end.

    Parameters
    ----------
    dest : str or os.PathLike
        The final file.

    Yields
    ------
    pathlib.Path
        Where to write.
    """
    dest = Path(dest)
    tmpdir: Path | None = None
    try:
        with deferred():  # no Ctrl-C between making the temporary and arming its removal
            tmpdir = _make_temporary(dest)
        tmp = tmpdir / dest.name
        staged = getattr(_STAGED, "files", None)
        if staged is not None and os.path.abspath(dest.parent) in _STAGED.open:
            staged = None  # written into another atomic write's temporary: moved there now
        if staged is not None:
            _STAGED.open.add(os.path.abspath(tmpdir))
        try:
            yield tmp
            if not tmp.is_file():
                msg = f"writing {str(dest)!r} produced no file"
                raise OutputError(msg)
            with open(tmp, "rb") as fh:
                os.fsync(fh.fileno())
        except Exception as exc:
            fault = write_fault(exc, dest)
            if fault is None:
                raise
            raise fault from None
        if staged is not None:  # moved into place with the others as the block ends
            staged.append((tmpdir, tmp, dest))
            _STAGED.open.discard(os.path.abspath(tmpdir))
            tmpdir = None
        else:
            _move(tmp, dest)
    finally:
        if tmpdir is not None:
            if getattr(_STAGED, "open", None):
                _STAGED.open.discard(os.path.abspath(tmpdir))
            with deferred():  # a Ctrl-C waits until the temporary is gone
                shutil.rmtree(tmpdir, ignore_errors=True)


def _move(tmp: Path, dest: Path) -> None:
    """Move a finished temporary file onto ``dest`` (atomic: same file system)."""
    try:
        os.replace(tmp, dest)
    except OSError as exc:
        msg = f"cannot move the finished file onto {str(dest)!r}: {exc}"
        raise OutputError(msg) from None


#: The files of this thread's open :func:`committed_together` block: (folder, file, dest).
_STAGED = threading.local()


@contextlib.contextmanager
def committed_together() -> Iterator[None]:
    """Move the files :func:`atomic_path` finishes inside the block into place only at its end.

    A command with several outputs leaves all of them or none: a failure or Ctrl-C before
    the block ends removes every temporary and leaves the destinations untouched; at the end
    the renames run one after another with Ctrl-C deferred. A nested block joins the outer one.
    Blocks are per thread.

    Yields
    ------
    None
    """
    if getattr(_STAGED, "files", None) is not None:
        yield
        return
    files: list[tuple[Path, Path, Path]] = []
    _STAGED.files, _STAGED.open = files, set()
    try:
        yield
        with deferred():
            for _, tmp, dest in files:
                _move(tmp, dest)
    finally:
        _STAGED.files, _STAGED.open = None, set()
        with deferred():
            for folder, _, _ in files:
                shutil.rmtree(folder, ignore_errors=True)


def _make_temporary(dest: Path) -> Path:
    """Make the private temporary folder ``.{name}.tmp-XXXX`` next to ``dest``."""
    try:
        return Path(tempfile.mkdtemp(prefix=f".{dest.name}{_TMP}", dir=dest.parent))
    except OSError as exc:
        msg = f"cannot write {str(dest)!r}: {exc}"
        raise OutputError(msg) from None


#: errno values that mean "this place cannot take the file" (not a bug, not an input fault).
_WRITE_ERRNOS = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS, errno.EACCES, errno.EPERM}

#: The same faults as libraries word them when they drop the errno (GDAL, Arrow, SQLite).
_WRITE_TEXTS = ("no space left on device", "disk quota exceeded", "database or disk is full",
                "file too large", "read-only file system")  # fmt: skip


def write_fault(exc: BaseException, dest: str | os.PathLike) -> OutputError | None:
    """Return a one-line :class:`OutputError` when ``exc`` is a full or read-only destination.

    Parameters
    ----------
    exc : BaseException
        What writing raised (``OSError`` with an errno, or a library's error whose text says
        it, as GDAL's and Arrow's do).
    dest : str or os.PathLike
        The file being written.

    Returns
    -------
    oopgis.errors.OutputError or None
        ``None`` when ``exc`` is something else (oopgis's own errors included).
    """
    if isinstance(exc, OopgisError) or not isinstance(exc, Exception):
        return None
    text = str(exc).lower()
    code = getattr(exc, "errno", None)
    full = code in (errno.ENOSPC, errno.EDQUOT) or any(t in text for t in _WRITE_TEXTS[:3])
    if not (full or code in _WRITE_ERRNOS or any(t in text for t in _WRITE_TEXTS)):
        return None
    why = "the disk is full" if full else (getattr(exc, "strerror", None) or str(exc))
    msg = f"cannot write {str(dest)!r}: {why}; nothing was written there"
    return OutputError(msg)


def write_bytes(dest: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``dest`` atomically (through :func:`atomic_path`)."""
    with atomic_path(dest) as tmp:
        tmp.write_bytes(data)


@contextlib.contextmanager
def atomic_dir(dest: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary folder next to ``dest``; swap it into place only if the block succeeds.

    An existing ``dest`` is replaced as a whole (moved aside, then removed), so readers see
    either the old folder or the new one, never a mix.

    Parameters
    ----------
    dest : str or os.PathLike
        The final folder.

    Yields
    ------
    pathlib.Path
        The folder to fill.
    """
    dest = Path(dest)
    tmp: Path | None = None
    try:
        with deferred():  # no Ctrl-C between making the temporary and arming its removal
            tmp = _make_temporary(dest)
        yield tmp
        with deferred():  # the swap and the old folder's removal are not interrupted half-way
            old = None
            if dest.exists():
                old = dest.with_name(f".{dest.name}.old-{os.getpid()}")
                os.replace(dest, old)
            os.replace(tmp, dest)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
    finally:
        if tmp is not None:
            with deferred():
                shutil.rmtree(tmp, ignore_errors=True)


def _same_file(a: Path, b: Path) -> bool:
    """Tell whether two paths name the same file (or would, for a file not there yet)."""
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        return False
    return os.path.abspath(a) == os.path.abspath(b)


def check_apart(
    out: str | os.PathLike, inputs: Sequence[tuple[str, Any]], *, what: str = "--out"
) -> Path:
    """Refuse an output file or folder that is, contains or lies inside one of ``inputs``.

    A folder written as a whole (a report, a sweep) must neither replace nor hold a file the
    run reads, and must not be written inside an input folder.

    Parameters
    ----------
    out : str or os.PathLike
        The output file or folder.
    inputs : sequence of (str, path or None)
        The run's inputs by what names them (an option, a scenario key); ``None`` skipped.
    what : str
        How the output is named in the message.

    Returns
    -------
    pathlib.Path
        The output, absolute and resolved.

    Raises
    ------
    oopgis.errors.OutputError
        Naming both paths.
    """
    dest = Path(os.path.realpath(Path(out).expanduser()))
    for option, given in inputs:
        if given is None:
            continue
        src = Path(os.path.realpath(Path(str(given)).expanduser()))
        if dest == src:
            msg = f"{what} {str(dest)!r} would replace the input {str(src)!r} ({option})"
        elif dest in src.parents:
            msg = f"{what} {str(dest)!r} holds the input {str(src)!r} ({option}); give another "
            msg += "folder, inputs are never replaced"
        elif src in dest.parents:
            msg = f"{what} {str(dest)!r} lies inside the input {str(src)!r} ({option}); write "
            msg += "it elsewhere"
        else:
            continue
        raise OutputError(msg)
    return dest


def check_folder_writable(path: str | os.PathLike, *, what: str) -> Path:
    """Check, before any work, that a folder can be created or written at ``path``.

    Parameters
    ----------
    path : str or os.PathLike
        The folder (it need not exist; its nearest existing ancestor must be a writable folder).
    what : str
        How the folder is named in the message (``"--cells"``).

    Returns
    -------
    pathlib.Path
        The absolute folder.

    Raises
    ------
    oopgis.errors.OutputError
        It is a file, or nothing can be created there.
    """
    dest = Path(os.path.abspath(Path(path).expanduser()))
    if dest.exists() and not dest.is_dir():
        msg = f"{what} {str(dest)!r} is a file, not a folder"
        raise OutputError(msg)
    probe_in = dest
    while not probe_in.exists():
        probe_in = probe_in.parent
    if not probe_in.is_dir():
        msg = f"cannot create {what} {str(dest)!r}: {str(probe_in)!r} is not a folder"
        raise OutputError(msg)
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".oopgis-probe-", dir=probe_in))
    except OSError as exc:
        msg = f"cannot write {what} {str(dest)!r}: {str(probe_in)!r} is not writable "
        msg += f"({exc.strerror or exc})"
        raise OutputError(msg) from None
    return dest


def make_folder(path: str | os.PathLike, *, what: str = "") -> Path:
    """Create a folder and its parents unless it exists.

    Parameters
    ----------
    path : str or os.PathLike
        The folder.
    what : str
        How the folder is named in the message before its path (``"the results folder"``);
        default only the path.

    Returns
    -------
    pathlib.Path
        ``path`` as given (not resolved).

    Raises
    ------
    oopgis.errors.OutputError
        The folder cannot be created.
    """
    folder = Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        named = f"{what} " if what else ""
        msg = f"cannot create {named}{str(folder)!r}: {exc.strerror or exc}"
        raise OutputError(msg) from None
    return folder


# -- reading JSON and TOML inputs ------------------------------------------------------------------

#: Deepest nesting of arrays and tables (JSON objects) an input may have, and most parts of one
#: dotted TOML key. oopgis's own files nest a handful of levels; the parsers recurse once per
#: level (and TOML's cost grows with the square of a dotted key's length), so deeper files are
#: refused before they are parsed.
MAX_NESTING = 64
#: Largest JSON or TOML input read whole (designs, scenarios, manifests), in bytes: 16 MiB.
MAX_INPUT_BYTES = 16 * 2**20

# strings (and TOML comments) hide brackets and dots: they are blanked out before counting
_JSON_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"', re.DOTALL)
_TOML_SKIP = re.compile(
    r'"""(?:[^"\\]|\\.|"(?!""))*"""|'  # multi-line basic string
    r"'''(?:[^']|'(?!''))*'''|"  # multi-line literal string
    r'"[^"\\\n]*(?:\\.[^"\\\n]*)*"|'  # basic string
    r"'[^'\n]*'|"  # literal string
    r"#[^\n]*",  # comment
    re.DOTALL,
)
_NOT_BRACKET = re.compile(r"[^\[\]{}]+")
# a key before ``=`` (at a line's start, after ``{`` or ``,``) and a table header's key
_TOML_KEY = re.compile(r"(?:^|[{,])[^=\n{},\[\]]*=", re.MULTILINE)
_TOML_HEADER = re.compile(r"^[ \t]*\[\[?([^\]\n,]*)\]", re.MULTILINE)


def read_json(
    path: str | os.PathLike,
    *,
    what: str,
    max_bytes: int = MAX_INPUT_BYTES,
    error: type[OopgisError] = InputFileError,
) -> Any:
    """Parse a JSON input file, or raise one error naming the file and what is wrong.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What the file is, as messages name it (``"sensor file"``, ``"sweep manifest"``).
    max_bytes : int
        Largest size read (:data:`MAX_INPUT_BYTES` by default); larger files are refused
        without being read whole.
    error : type
        The :class:`~oopgis.errors.OopgisError` subclass raised.

    Returns
    -------
    object
        The parsed value (nested at most :data:`MAX_NESTING` levels).

    Raises
    ------
    oopgis.errors.InputFileError
        (or ``error``) The file is missing, a folder, unreadable, larger than ``max_bytes``,
        not UTF-8, not JSON, or nests deeper than :data:`MAX_NESTING`.
    """
    text, name = _read_text(path, what=what, max_bytes=max_bytes, error=error)
    return parse_json(text, what=f"{what} {name!r}", error=error)


def parse_json(text: str, *, what: str, error: type[OopgisError] = InputFileError) -> Any:
    """Parse JSON text held elsewhere (a store's attribute, a cache entry's metadata).

    Parameters
    ----------
    text : str
        The JSON text.
    what : str
        What the text is, as messages name it.
    error : type
        The :class:`~oopgis.errors.OopgisError` subclass raised.

    Returns
    -------
    object
        The parsed value.

    Raises
    ------
    oopgis.errors.InputFileError
        (or ``error``) Not JSON, or nested deeper than :data:`MAX_NESTING`.
    """
    _check_nesting(_JSON_STRING.sub('""', text), what=what, error=error)
    return _parse(json.loads, json.JSONDecodeError, text, kind="JSON", what=what, error=error)


def read_toml(
    path: str | os.PathLike,
    *,
    what: str,
    max_bytes: int = MAX_INPUT_BYTES,
    error: type[OopgisError] = InputFileError,
) -> dict[str, Any]:
    """Parse a TOML input file, or raise one error naming the file and what is wrong.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What the file is, as messages name it (``"design"``, ``"scenario file"``).
    max_bytes : int
        Largest size read (:data:`MAX_INPUT_BYTES` by default).
    error : type
        The :class:`~oopgis.errors.OopgisError` subclass raised.

    Returns
    -------
    dict
        The parsed tables (nested at most :data:`MAX_NESTING` levels).

    Raises
    ------
    oopgis.errors.InputFileError
        (or ``error``) The file is missing, a folder, unreadable, larger than ``max_bytes``,
        not UTF-8, not TOML, nests deeper than :data:`MAX_NESTING` or has a dotted key of more
        parts.
    """
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python 3.10
        import tomli as tomllib

    text, name = _read_text(path, what=what, max_bytes=max_bytes, error=error)
    label = f"{what} {name!r}"
    code = _TOML_SKIP.sub("s", text)
    _check_nesting(code, what=label, error=error)
    keys = [m.group(0) for m in _TOML_KEY.finditer(code)]
    keys += [m.group(1) for m in _TOML_HEADER.finditer(code)]
    longest = max((k.count(".") + 1 for k in keys), default=0)
    if longest > MAX_NESTING:
        msg = f"{label} has a dotted key of {longest} parts; oopgis reads at most {MAX_NESTING}"
        raise error(msg)
    return _parse(tomllib.loads, tomllib.TOMLDecodeError, text, kind="TOML", what=label,
                  error=error)  # fmt: skip


def _parse(
    loads: Any,
    syntax: type[ValueError],
    text: str,
    *,
    kind: str,
    what: str,
    error: type[OopgisError],
) -> Any:
    """Parse ``text`` with ``loads`` (its nesting already checked); one error for any fault."""
    try:
        data = loads(text)
    except syntax as exc:
        where = f"{exc.msg} at line {exc.lineno}" if isinstance(exc, json.JSONDecodeError) else exc
        msg = f"{what} is not {'JSON' if kind == 'JSON' else 'valid ' + kind}: {where}"
        raise error(msg) from None
    except RecursionError:  # pragma: no cover - the nesting check comes first
        msg = f"{what} nests too deeply to be parsed"
        raise error(msg) from None
    except ValueError as exc:  # e.g. an integer of more digits than Python converts
        msg = f"{what} is not readable {kind}: {str(exc).split(';')[0]}"
        raise error(msg) from None
    _check_depth(data, what=what, error=error)
    return data


def _read_text(
    path: str | os.PathLike, *, what: str, max_bytes: int, error: type[OopgisError]
) -> tuple[str, str]:
    """Return the file's UTF-8 text (a leading byte-order mark dropped) and its name."""
    name = os.fspath(path)
    try:
        with open(name, "rb") as fh:
            raw = fh.read(max_bytes + 1)
    except FileNotFoundError:
        msg = f"{what} {name!r} does not exist"
        raise error(msg) from None
    except IsADirectoryError:
        msg = f"{what} {name!r} is a folder, not a file"
        raise error(msg) from None
    except OSError as exc:
        msg = f"cannot read {what} {name!r}: {exc.strerror or exc}"
        raise error(msg) from None
    if len(raw) > max_bytes:
        msg = f"{what} {name!r} is larger than {_size(max_bytes)}, more than such a file holds"
        raise error(msg)
    try:
        return raw.decode("utf-8-sig"), name
    except UnicodeDecodeError as exc:
        msg = f"{what} {name!r} is not UTF-8 text (byte {exc.start}): it must be UTF-8"
        raise error(msg) from None


def _check_nesting(code: str, *, what: str, error: type[OopgisError]) -> None:
    """Refuse text (strings blanked) whose brackets open more than :data:`MAX_NESTING` deep."""
    if code.count("[") + code.count("{") <= MAX_NESTING:
        return  # cannot nest deeper: the common case, at no cost
    import numpy as np

    brackets = np.frombuffer(_NOT_BRACKET.sub("", code).encode("ascii"), dtype=np.uint8)
    steps = np.where((brackets == ord("[")) | (brackets == ord("{")), 1, -1)
    depth = int(np.cumsum(steps).max(initial=0))
    if depth > MAX_NESTING:
        msg = f"{what} nests arrays or tables {depth} levels deep; oopgis reads at most "
        msg += f"{MAX_NESTING}"
        raise error(msg)


def _check_depth(data: Any, *, what: str, error: type[OopgisError]) -> None:
    """Refuse a parsed value nested deeper than :data:`MAX_NESTING` (walked without recursion)."""
    level: list[Any] = [data]
    for _ in range(MAX_NESTING + 1):  # after k rounds: the values inside k arrays or tables
        level = [
            v
            for item in level
            if isinstance(item, (dict, list))
            for v in (item.values() if isinstance(item, dict) else item)
        ]
        if not level:
            return
    msg = f"{what} nests arrays or tables more than {MAX_NESTING} levels deep; oopgis reads at "
    msg += f"most {MAX_NESTING}"
    raise error(msg)


def _size(n: int) -> str:
    """``n`` bytes in MiB or KiB, for messages."""
    return f"{n / 2**20:.0f} MiB" if n >= 2**20 else f"{n / 2**10:.0f} KiB"
