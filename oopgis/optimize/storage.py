"""Study storages of ``oopgis optimize``: recognised before use, locked, faults in one line.

A storage file is either created by oopgis (atomically, marked) or one oopgis recognises as its
own; anything else — another program's SQLite database, a GeoPackage, a plain optuna storage, a
damaged or truncated file, a schema of another optuna version — is refused before optuna opens
it, with one :class:`~oopgis.errors.InputFileError` naming the file and the reason. Inspection
reads the header bytes and then opens the file read-only (``mode=ro``), so a refused file is
never modified and nothing is created next to it.

The mark is the SQLite header's ``application_id``, set to :data:`APPLICATION_ID` (``'OOPG'``)
when oopgis creates the file: it sits at a fixed offset of the first 100 bytes, is readable
without any SQL, survives optuna's schema migrations and ``VACUUM``, and is SQLite's own
mechanism for telling file formats apart (GeoPackage uses ``'GPKG'`` there). Storages made by
oopgis before the mark existed have ``application_id`` 0 and a study carrying oopgis's
``oopgis_problem`` user attribute; they are recognised by that attribute and never rewritten
just to be marked.

One run at a time: :func:`open_storage` holds an advisory ``flock`` on ``.NAME.lock`` next to
the storage (holding the owner's pid) for the whole search, so a second run on the same file is
refused at once, naming the pid. The kernel drops the lock with the process, so a killed run
never blocks the next one; the lock file is removed on release.

Faults while the study is written (a full disk, a read-only file, a database locked by another
program, a damaged file) become one :class:`~oopgis.errors.OutputError` or
:class:`~oopgis.errors.InputFileError` line naming the storage; ``KeyboardInterrupt`` passes
through untouched.

Optuna storage URLs of a database server (``postgresql://…``, ``mysql://…``) are an explicit
choice of the library API: they are passed to optuna as they are, without the mark, the
inspection or the lock (the server arbitrates concurrent writers; running one search per study
is up to the caller). ``sqlite:///PATH`` URLs are files and treated as such.
"""

from __future__ import annotations

import contextlib
import functools
import os
import sqlite3
import stat
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._files import atomic_path
from .._optional import require
from ..errors import InputFileError, InvalidParameterError, OopgisError, OutputError

#: optuna is the extra "optimize" (oopgis._optional.require's arguments)
_NEEDS = {"extra": "optimize", "feature": "the placement search (oopgis optimize)"}

__all__ = [
    "APPLICATION_ID",
    "StudyStorage",
    "check_storage",
    "lock_path",
    "open_storage",
    "storage_fault",
    "storage_path",
    "storage_url",
]

#: ``PRAGMA application_id`` of the storages oopgis creates: the bytes ``'OOPG'``.
APPLICATION_ID = int.from_bytes(b"OOPG", "big")

#: The study user attribute holding a search's identity (what a resume must match).
PROBLEM_ATTR = "oopgis_problem"

_MAGIC = b"SQLite format 3\x00"
_GEOPACKAGE_IDS = (b"GPKG", b"GP10", b"GP11")
_GEOPACKAGE_TABLES = ("gpkg_contents", "gpkg_spatial_ref_sys")


# -- names -----------------------------------------------------------------------------------------


def storage_path(storage: str | os.PathLike) -> Path | None:
    """Return the file a storage names, or ``None`` for a database server or in-memory URL.

    Parameters
    ----------
    storage : str or os.PathLike
        ``study.db`` or ``sqlite:///study.db`` (a file; ``~`` is expanded), or another
        SQLAlchemy URL (``postgresql://…``).

    Returns
    -------
    pathlib.Path or None
        The absolute path (symbolic links resolved, so every name of one file shares its lock).

    Raises
    ------
    oopgis.errors.InvalidParameterError
        A malformed URL, or a ``sqlite`` URL with query options.
    """
    text = os.fspath(storage)
    if "://" not in text:
        return Path(os.path.realpath(os.path.expanduser(text)))
    from sqlalchemy.engine import make_url
    from sqlalchemy.exc import ArgumentError

    try:
        url = make_url(text)
    except (ArgumentError, ValueError):
        msg = f"storage {text!r} is neither a file nor a database URL"
        raise InvalidParameterError(msg) from None
    if url.get_backend_name() != "sqlite":
        return None
    if url.query:
        msg = f"storage {url.render_as_string()!r}: give the SQLite file without URL options"
        raise InvalidParameterError(msg)
    if url.database in (None, "", ":memory:"):
        return None
    return Path(os.path.realpath(os.path.expanduser(url.database)))


def storage_url(storage: str | os.PathLike | None) -> str | None:
    """Return an optuna storage URL: a path becomes ``sqlite:///path``; other URLs stay.

    Parameters
    ----------
    storage : str, os.PathLike or None
        ``study.db``, ``sqlite:///study.db`` (or another SQLAlchemy URL), or ``None``
        (in memory).

    Returns
    -------
    str or None
        The URL; characters of a path that URLs reserve (``?``, ``#``, ``%``, braces) are
        escaped, so every file name survives the round trip.
    """
    if storage is None:
        return None
    path = storage_path(storage)
    if path is None:
        return os.fspath(storage)
    from sqlalchemy.engine import URL

    return URL.create("sqlite", database=str(path)).render_as_string()


def lock_path(path: str | os.PathLike) -> Path:
    """Return the lock file of a storage file: ``.NAME.lock`` in its folder."""
    path = Path(path)
    return path.with_name(f".{path.name}.lock")


def _label(path: Path) -> str:
    return f"study storage {str(path)!r}"


# -- inspection ------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=1)
def _reference() -> tuple[str, tuple[str, ...], frozenset[str], str]:
    """Return the installed optuna's schema: head revision, all revisions, tables, version."""
    optuna = require("optuna", **_NEEDS)
    import sqlalchemy

    ref = optuna.storages.RDBStorage("sqlite:///:memory:")
    try:
        head = ref.get_head_version()
        known = tuple(ref.get_all_versions())
        tables = frozenset(sqlalchemy.inspect(ref.engine).get_table_names())
    finally:
        ref.remove_session()
        ref.engine.dispose()
    return head, known, tables, optuna.__version__


def _header(path: Path) -> tuple[bytes, int]:
    """Read the first 100 bytes and the size of an existing regular file (or refuse it)."""
    where = _label(path)
    try:
        st = os.stat(path)
        if stat.S_ISDIR(st.st_mode):
            msg = f"{where} is a directory, not a file"
            raise InputFileError(msg)
        if not stat.S_ISREG(st.st_mode):
            msg = f"{where} is not a regular file"
            raise InputFileError(msg)
        with open(path, "rb") as fh:
            head = fh.read(100)
    except OSError as exc:
        if isinstance(exc, OopgisError):
            raise
        msg = f"cannot read {where}: {exc.strerror or exc}"
        raise InputFileError(msg) from None
    return head, st.st_size


def _check_header(path: Path, head: bytes, size: int) -> bool:
    """Refuse what the header alone rules out; return whether the file carries the mark."""
    where = _label(path)
    if not head:
        msg = f"{where} is an empty file, not an oopgis study (remove it to start a new study)"
        raise InputFileError(msg)
    if len(head) < 100 or not head.startswith(_MAGIC):
        msg = f"{where} is not an SQLite database (no SQLite header), not an oopgis study"
        raise InputFileError(msg)
    app = head[68:72]
    if app in _GEOPACKAGE_IDS:
        msg = f"{where} is a GeoPackage, not an oopgis study; give a new file name"
        raise InputFileError(msg)
    marked = int.from_bytes(app, "big") == APPLICATION_ID
    if not marked and app != b"\0\0\0\0":
        msg = f"{where} is an SQLite database of another program (application_id "
        msg += f"0x{int.from_bytes(app, 'big'):08x}), not an oopgis study"
        raise InputFileError(msg)
    page = int.from_bytes(head[16:18], "big")
    page = 65536 if page == 1 else page
    if page < 512 or page & (page - 1):
        msg = f"{where} is damaged: its header gives an impossible page size ({page})"
        raise InputFileError(msg)
    pages = int.from_bytes(head[28:32], "big")
    counted = pages > 0 and head[24:28] == head[92:96]  # the header's size field is current
    journal = Path(f"{path}-journal")
    hot = journal.is_file() and journal.stat().st_size > 0  # SQLite rolls it back first
    if not hot and (size % page or (counted and pages * page > size)):
        msg = f"{where} is truncated or damaged: {size} bytes"
        if counted:
            msg += f", its header counts {pages} pages of {page} bytes"
        raise InputFileError(msg)
    if head[18] not in (1, 2) or head[19] not in (1, 2):
        msg = f"{where} is damaged: its header gives unknown file format versions"
        raise InputFileError(msg)
    if 2 in (head[18], head[19]):
        # opening a WAL database, even read-only, may create -wal and -shm files next to it;
        # oopgis (and optuna) keep SQLite's rollback journal, so it is not an oopgis study
        msg = f"{where} is an SQLite database in WAL mode, not an oopgis study"
        raise InputFileError(msg)
    return marked


def _refusal(exc: sqlite3.Error, path: Path) -> OopgisError:
    """Return the one-line error for an SQLite failure while inspecting ``path`` read-only."""
    where = _label(path)
    text = " ".join(str(exc).split())
    low = text.lower()
    if "locked" in low:
        return OutputError(f"{where} is locked by another program ({text})")
    if "not a database" in low or "malformed" in low or "corrupt" in low:
        return InputFileError(f"{where} is damaged or not an SQLite database ({text})")
    if "readonly" in low or "read-only" in low:
        journal = f"{path}-journal"
        msg = f"{where} has an unfinished transaction ({journal!r}) left by a program that "
        msg += "stopped while writing; it is not an oopgis study or must first be recovered "
        msg += "by the program that wrote it"
        return InputFileError(msg)
    return InputFileError(f"cannot read {where} ({text})")


def _probe(path: Path) -> str:
    """``"absent"``, ``"marked"`` or ``"unmarked"`` from the header (or refuse the file)."""
    if not os.path.lexists(path):
        return "absent"
    head, size = _header(path)
    marked = _check_header(path, head, size)
    if not os.access(path, os.W_OK) or not os.stat(path).st_mode & 0o222:
        # write-protected (chmod a-w) is honoured even by root, who could write it anyway
        msg = f"cannot write {_label(path)}: the file is read-only"
        raise OutputError(msg)
    return "marked" if marked else "unmarked"


#: The tables that make an SQLite file an optuna storage (the rest depends on its version).
_OPTUNA_CORE = frozenset({"studies", "trials", "study_user_attributes", "version_info",
                          "alembic_version"})  # fmt: skip


def _inspect(path: Path) -> str:
    """``"absent"``, ``"oopgis"``, ``"legacy"`` (unmarked, older oopgis) or ``"recover"``.

    ``"recover"``: a marked storage with a transaction to roll back (a run killed while
    writing), which only a writable connection may do (:func:`open_storage` does, locked).
    Everything else is refused. The file is read (read-only), never written.
    """
    state = _probe(path)
    if state == "absent":
        return state
    marked = state == "marked"
    where = _label(path)
    try:
        con = sqlite3.connect(f"{path.as_uri()}?mode=ro", uri=True, timeout=2.0)
    except sqlite3.Error as exc:
        raise _refusal(exc, path) from None
    try:
        check = con.execute("PRAGMA quick_check(1)").fetchone()
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if any(t in tables for t in _GEOPACKAGE_TABLES):
            msg = f"{where} is a GeoPackage, not an oopgis study; give a new file name"
            raise InputFileError(msg)
        if check is None or check[0] != "ok":
            detail = " ".join(str(check[0] if check else "no answer").split())[:200]
            msg = f"{where} is damaged (SQLite's check: {detail})"
            raise InputFileError(msg)
        if not _OPTUNA_CORE <= tables:
            msg = f"{where} is an SQLite database without optuna's tables, not an oopgis study"
            raise InputFileError(msg)
        revisions = [r[0] for r in con.execute("SELECT version_num FROM alembic_version")]
        libraries = [r[0] for r in con.execute("SELECT library_version FROM version_info")]
        ours = marked or con.execute(
            "SELECT 1 FROM study_user_attributes WHERE key = ? LIMIT 1", (PROBLEM_ATTR,)
        ).fetchone() is not None  # fmt: skip
    except sqlite3.Error as exc:
        if marked and "readonly" in str(exc).lower():
            return "recover"
        raise _refusal(exc, path) from None
    finally:
        con.close()
    if not ours:
        msg = f"{where} is an optuna storage that oopgis optimize did not make (no oopgis "
        msg += "study in it); give a new file name"
        raise InputFileError(msg)
    head, known, needed, version = _reference()
    _check_schema(path, revisions, libraries, head, known, version)
    missing = sorted(needed - tables)
    if missing:
        msg = f"{where} is damaged: optuna's table {', '.join(missing)} is missing"
        raise InputFileError(msg)
    return "oopgis" if marked else "legacy"


def _check_schema(
    path: Path,
    revisions: list[Any],
    libraries: list[Any],
    head: str,
    known: tuple[str, ...],
    version: str,
) -> None:
    where = _label(path)
    if len(revisions) != 1 or len(libraries) != 1:
        msg = f"{where} is damaged: {len(revisions)} optuna schema revisions and "
        msg += f"{len(libraries)} version records, expected one of each"
        raise InputFileError(msg)
    rev, by = str(revisions[0]), str(libraries[0])
    if rev == head:
        return
    if rev in known:
        msg = f"{where} has the schema of an older optuna ({by}, revision {rev}); upgrade it "
        msg += f"with: optuna storage upgrade --storage {storage_url(path)}"
    else:
        msg = f"{where} has an optuna schema (revision {rev!r}, written by optuna {by}) newer "
        msg += f"than the installed optuna {version} reads; upgrade optuna (pip install -U optuna)"
    raise InputFileError(msg)


# -- the lock --------------------------------------------------------------------------------------


def _holder(fd: int) -> str:
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        text = os.read(fd, 32).decode("ascii", "replace").strip()
    except OSError:
        return "unknown"
    return text if text.isdigit() else "unknown"


@contextlib.contextmanager
def _locked(path: Path) -> Iterator[None]:
    """Hold the advisory lock of storage ``path`` (refused at once when another run holds it)."""
    where = _label(path)
    lock = lock_path(path)
    for _ in range(20):
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            msg = f"cannot lock {where}: cannot create {str(lock)!r} ({exc.strerror or exc})"
            raise OutputError(msg) from None
        try:
            _try_lock(fd)
        except BlockingIOError:
            pid = _holder(fd)
            os.close(fd)
            msg = f"{where} is in use by another oopgis optimize (pid {pid})"
            raise OutputError(msg) from None
        except OSError as exc:
            os.close(fd)
            msg = f"cannot lock {where} ({exc.strerror or exc})"
            raise OutputError(msg) from None
        try:  # the previous holder may have removed the file just before we locked it
            current = os.path.samestat(os.fstat(fd), os.stat(lock))
        except OSError:
            current = False
        if current:
            break
        os.close(fd)
    else:
        msg = f"cannot lock {where}: {str(lock)!r} keeps being replaced"
        raise OutputError(msg)
    try:
        with contextlib.suppress(OSError):  # the pid only names the holder in others' errors
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()}\n".encode())
        yield
    finally:
        if sys.platform != "win32":  # removed while held, so no other run locks a stale file
            with contextlib.suppress(OSError):
                os.unlink(lock)
        os.close(fd)


def _try_lock(fd: int) -> None:
    if sys.platform == "win32":
        import msvcrt

        os.lseek(fd, 1 << 20, os.SEEK_SET)  # a byte past the pid, which others then read
        try:
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
        except OSError:
            raise BlockingIOError from None
    else:
        import fcntl

        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)


# -- faults ----------------------------------------------------------------------------------------


def _causes(exc: BaseException) -> Iterator[BaseException]:
    """``exc`` and what it wraps: causes, contexts and SQLAlchemy's ``orig``."""
    seen: set[int] = set()
    todo: list[BaseException | None] = [exc]
    while todo:
        e = todo.pop(0)
        if e is None or id(e) in seen:
            continue
        seen.add(id(e))
        yield e
        orig = getattr(e, "orig", None)
        todo += [orig if isinstance(orig, BaseException) else None, e.__cause__, e.__context__]


#: SQLite messages (lower case) and what they mean for a storage being written.
_SQLITE_FAULTS = (
    ("database or disk is full", OutputError, "cannot write {where}: the disk is full"),
    ("readonly database", OutputError, "cannot write {where}: it is read-only"),
    ("read-only", OutputError, "cannot write {where}: it is read-only"),
    ("locked", OutputError, "{where} is locked by another program"),
    ("disk i/o error", OutputError, "cannot write {where}: disk I/O error"),
    ("unable to open", OutputError, "cannot open {where}"),
    ("malformed", InputFileError, "{where} is damaged"),
    ("not a database", InputFileError, "{where} is damaged or not an SQLite database"),
    ("no such table", InputFileError, "{where} is not a complete optuna storage"),
    ("no such column", InputFileError, "{where} is not a complete optuna storage"),
)

#: errno values of a storage that cannot be written.
_WRITE_ERRNOS = {"ENOSPC": "the disk is full", "EDQUOT": "the disk quota is exceeded",
                 "EROFS": "the file system is read-only", "EACCES": "permission denied",
                 "EPERM": "permission denied"}  # fmt: skip


def storage_fault(exc: BaseException, where: str, path: Path | None = None) -> OopgisError | None:
    """Return the one-line oopgis error for a storage failure (``None`` when not one).

    Parameters
    ----------
    exc : BaseException
        What the study raised (optuna wraps SQLAlchemy, which wraps the DB-API error).
    where : str
        How the message names the storage (``study storage '/path/study.db'``).
    path : pathlib.Path, optional
        The storage file: an :class:`OSError` about it (or its journal or lock) that says it
        cannot be written (no space, read-only) is one too.

    Returns
    -------
    oopgis.errors.OopgisError or None
        An :class:`~oopgis.errors.OutputError` for what cannot be written (full disk,
        read-only, locked), an :class:`~oopgis.errors.InputFileError` for what cannot be read
        (damaged, incompatible schema); ``None`` for oopgis's own errors, interruptions and
        anything that is not a storage failure.
    """
    import errno

    if not isinstance(exc, Exception) or isinstance(exc, OopgisError):
        return None
    chain = list(_causes(exc))
    for e in chain:
        if isinstance(e, sqlite3.Error):
            text = " ".join(str(e).split())
            low = text.lower()
            for key, cls, template in _SQLITE_FAULTS:
                if key in low:
                    return cls(f"{template.format(where=where)} ({text})")
            cls = OutputError if isinstance(e, sqlite3.OperationalError) else InputFileError
            return cls(f"{where} failed: {text}")
    for e in chain:
        if isinstance(e, OSError) and not isinstance(e, OopgisError) and _about(e, path):
            name = errno.errorcode.get(e.errno or -1, "")
            if name in _WRITE_ERRNOS:
                return OutputError(f"cannot write {where}: {_WRITE_ERRNOS[name]} ({e})")
    for e in chain:
        text = " ".join(str(e).split())
        if isinstance(e, RuntimeError) and "compatible with the table schema" in text:
            return InputFileError(f"{where} has another optuna schema: {text}")
        module = type(e).__module__ or ""
        if module.startswith("alembic"):
            return InputFileError(f"{where} has an optuna schema this optuna cannot read ({text})")
        if module.startswith("sqlalchemy") or type(e).__name__ == "StorageInternalError":
            first = text.split("[SQL:")[0].strip()[:300]
            return OutputError(f"{where} failed: {first}")
    return None


def _about(exc: OSError, path: Path | None) -> bool:
    """Whether an OS error concerns the storage file, its journal, its lock or temporaries."""
    if path is None or exc.filename is None:
        return False
    return path.name in os.path.basename(os.fsdecode(exc.filename))


# -- the public entry points -----------------------------------------------------------------------


@dataclass(frozen=True)
class StudyStorage:
    """An opened study storage (see :func:`open_storage`).

    Attributes
    ----------
    optuna : optuna.storages.BaseStorage
        What optuna's ``create_study``/``load_study`` take: an ``RDBStorage``, or an
        ``InMemoryStorage`` for a study in memory.
    label : str
        How error messages name it.
    path : pathlib.Path or None
        The file, for SQLite storages.
    """

    optuna: Any
    label: str
    path: Path | None = None


def check_storage(storage: str | os.PathLike | None) -> None:
    """Refuse, before any work, a storage that :func:`open_storage` would refuse.

    The file is inspected read-only; its lock is tried and released at once (so a second run
    stops before building its scenario). Nothing is created or modified.

    Parameters
    ----------
    storage : str, os.PathLike or None
        A SQLite file (or ``sqlite:///`` URL), another database URL (not checked) or ``None``.

    Raises
    ------
    oopgis.errors.InputFileError
        The file is not an oopgis study, is damaged or has another optuna schema.
    oopgis.errors.OutputError
        The file is read-only, or another run is using it.
    oopgis.errors.InvalidParameterError
        A malformed URL.
    """
    if storage is None:
        return
    path = storage_path(storage)
    if path is None:
        return
    if _probe(path) == "unmarked":
        _inspect(path)  # refused (or a storage of an older oopgis) before anything is created
    if os.path.isdir(path.parent):
        with _locked(path):
            _inspect(path)


@contextlib.contextmanager
def open_storage(storage: str | os.PathLike | None) -> Iterator[StudyStorage]:
    """Open a study storage for one search: recognised, created or refused, then locked.

    A file that does not exist is created (atomically, with the oopgis mark and optuna's
    tables); an existing file must be an oopgis study (see the module's notes), else it is
    refused untouched. The lock is held until the block ends. Storage failures inside the
    block (a full disk, a read-only or damaged file, a database locked by another program)
    are raised as one-line oopgis errors; interruptions pass through.

    Parameters
    ----------
    storage : str, os.PathLike or None
        A SQLite file or ``sqlite:///`` URL, another optuna storage URL (used as it is, see
        the module's notes), or ``None`` (a study in memory).

    Yields
    ------
    StudyStorage

    Raises
    ------
    oopgis.errors.InputFileError
        The file is not an oopgis study, is damaged or has another optuna schema.
    oopgis.errors.OutputError
        It cannot be written: read-only, full disk, locked or in use by another run.
    """
    if storage is None:
        # an explicit storage object, so that the study can be loaded again with its trials
        memory = require("optuna", **_NEEDS).storages.InMemoryStorage()
        yield StudyStorage(memory, "the study in memory")
        return
    path = storage_path(storage)
    if path is None:
        with _opened(os.fspath(storage), _server_label(os.fspath(storage))) as opened:
            yield opened
        return
    where = _label(path)
    if _probe(path) == "unmarked":
        _inspect(path)  # refused (or a storage of an older oopgis) before anything is created
    if not path.parent.is_dir():
        msg = f"cannot write {where}: folder {str(path.parent)!r} does not exist"
        raise OutputError(msg)
    with _locked(path):
        state = _inspect(path)
        if state == "absent":
            _create(path)
        elif state == "recover":
            _recover(path)
            _inspect(path)
        url = storage_url(path)
        assert url is not None
        with _opened(url, where, path) as opened:
            yield opened


def _server_label(url: str) -> str:
    from sqlalchemy.engine import make_url

    return f"study storage {make_url(url).render_as_string(hide_password=True)!r}"


@contextlib.contextmanager
def _opened(url: str, where: str, path: Path | None = None) -> Iterator[StudyStorage]:
    """Open optuna's storage at ``url``; storage faults of the block become one line."""
    rdb = None
    try:
        optuna = require("optuna", **_NEEDS)

        # an inspected file already has every table: optuna then only reads while opening
        rdb = optuna.storages.RDBStorage(url, skip_table_creation=path is not None)
        yield StudyStorage(rdb, where, path)
    except Exception as exc:
        fault = storage_fault(exc, where, path)
        if fault is None:
            raise
        raise fault from None
    finally:
        if rdb is not None:
            with contextlib.suppress(Exception):
                rdb.remove_session()
                rdb.engine.dispose()


def _create(path: Path) -> None:
    """Create an empty marked storage at ``path`` (atomically: it appears complete or not)."""
    optuna = require("optuna", **_NEEDS)

    where = _label(path)
    try:
        with atomic_path(path) as tmp:
            con = sqlite3.connect(tmp)
            try:
                con.execute(f"PRAGMA application_id = {APPLICATION_ID}")
                con.commit()
            finally:
                con.close()
            url = storage_url(tmp)
            assert url is not None
            rdb = optuna.storages.RDBStorage(url)
            rdb.remove_session()
            rdb.engine.dispose()
    except Exception as exc:
        fault = storage_fault(exc, where, path)
        if fault is None:
            raise
        raise fault from None


def _recover(path: Path) -> None:
    """Let SQLite roll back the transaction a killed run left in a marked storage."""
    try:
        con = sqlite3.connect(path, timeout=5.0)
        try:
            con.execute("PRAGMA quick_check(1)").fetchone()
        finally:
            con.close()
    except sqlite3.Error as exc:
        fault = storage_fault(exc, _label(path))
        raise (fault or InputFileError(f"cannot recover {_label(path)}: {exc}")) from None
