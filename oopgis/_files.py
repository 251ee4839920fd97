"""The one atomic writer: output checks, and files or folders moved into place only when done."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from .errors import OutputError

__all__ = ["atomic_dir", "atomic_path", "check_writable", "is_temporary", "write_bytes"]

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
    directory is removed: a failure leaves ``dest`` untouched.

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
    try:
        tmpdir = Path(tempfile.mkdtemp(prefix=f".{dest.name}{_TMP}", dir=dest.parent))
    except OSError as exc:
        msg = f"cannot write {str(dest)!r}: {exc}"
        raise OutputError(msg) from None
    tmp = tmpdir / dest.name
    try:
        yield tmp
        if not tmp.is_file():
            msg = f"writing {str(dest)!r} produced no file"
            raise OutputError(msg)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        try:
            os.replace(tmp, dest)
        except OSError as exc:
            msg = f"cannot move the finished file onto {str(dest)!r}: {exc}"
            raise OutputError(msg) from None
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)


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
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}{_TMP}", dir=dest.parent))
    except OSError as exc:
        msg = f"cannot write {str(dest)!r}: {exc}"
        raise OutputError(msg) from None
    try:
        yield tmp
        old = None
        if dest.exists():
            old = dest.with_name(f".{dest.name}.old-{os.getpid()}")
            os.replace(dest, old)
        os.replace(tmp, dest)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _same_file(a: Path, b: Path) -> bool:
    """Tell whether two paths name the same file (or would, for a file not there yet)."""
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        return False
    return os.path.abspath(a) == os.path.abspath(b)
