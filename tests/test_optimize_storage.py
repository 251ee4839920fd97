"""``oopgis optimize --storage``: only oopgis's own studies are opened; every fault is one line.

Each refusal plants a file, runs the command in-process and requires exit 2, one
``oopgis: error:`` line, no traceback, the planted file byte-identical and nothing new next to
it (``helpers.assert_refused``).
"""

from __future__ import annotations

import errno
import json
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import pytest
from helpers import assert_refused, snapshot
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oopgis.cli import main
from oopgis.errors import InputFileError, InvalidParameterError, OopgisError, OutputError
from oopgis.optimize.storage import (
    APPLICATION_ID,
    check_storage,
    lock_path,
    open_storage,
    storage_path,
    storage_url,
)

#: The cheapest search that still makes a study: one batch of 8, two replications each.
TINY = ["--trials", "8", "--batch", "8", "--min-reps", "2", "--max-reps", "2",
        "--startup", "8", "--top", "2", "--certify-reps", "4"]  # fmt: skip
STRAUSS = ["optimize", "--pattern", "strauss", "--n-true", "0", "--n-false", "30",
           "--composition", "independent", "--search", "d=0.5:15", "gamma=0:1"]  # fmt: skip


def optimize(capsys, *argv):
    """Run ``oopgis optimize`` in-process; return the exit code, stdout and stderr.

    A ``--trials`` in ``argv`` replaces TINY's (an option is given once).
    """
    argv = tuple(map(str, argv))
    tiny = TINY[2:] if "--trials" in argv else TINY
    capsys.readouterr()
    code = main([*STRAUSS, *tiny, *argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Path:
    """An oopgis storage holding one study of 8 trials, made by the command."""
    db = tmp_path_factory.mktemp("study") / "study.db"
    assert main([*STRAUSS, *TINY, "--storage", str(db), "--json", "--progress", "none"]) == 0
    assert not lock_path(db).exists()  # released and removed with the run
    return db


def _copy(study: Path, folder: Path, name: str = "study.db") -> Path:
    dest = folder / name
    shutil.copyfile(study, dest)
    return dest


def _refused(capsys, root: Path, storage: Path, match: str) -> str:
    return assert_refused([*STRAUSS, *TINY, "--storage", storage], root, capsys, match=match)


# -- files that are not oopgis studies -------------------------------------------------------------


def _geopackage(path: Path) -> Path:
    """Write a one-point GeoPackage with geopandas, then give it ``path``'s name."""
    import geopandas as gpd
    import shapely

    made = path.parent / "layers-made.gpkg"
    gpd.GeoDataFrame({"a": [1]}, geometry=[shapely.Point(0, 0)], crs=3857).to_file(made)
    made.rename(path)
    return path


def test_a_geopackage_is_refused(capsys, tmp_path):
    gpkg = _geopackage(tmp_path / "layers.sqlite")
    assert gpkg.read_bytes()[68:72] == b"GPKG"
    _refused(capsys, tmp_path, gpkg, r"layers\.sqlite' is a GeoPackage, not an oopgis study")


def test_a_geopackage_with_optuna_tables_added_is_refused(capsys, tmp_path):
    """What ``--storage`` used to do to a GeoPackage: optuna's tables added to it."""
    import optuna

    gpkg = _geopackage(tmp_path / "layers.db")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    optuna.create_study(storage=storage_url(gpkg), study_name="oopgis")
    _refused(capsys, tmp_path, gpkg, "is a GeoPackage")


def test_a_geopackage_without_its_application_id_is_refused(capsys, tmp_path):
    db = tmp_path / "plain.db"
    con = sqlite3.connect(db)
    con.execute("CREATE TABLE gpkg_contents (table_name TEXT)")
    con.commit()
    con.close()
    _refused(capsys, tmp_path, db, "is a GeoPackage")


def test_a_plain_sqlite_database_is_refused(capsys, tmp_path):
    db = tmp_path / "mine.sqlite3"
    con = sqlite3.connect(db)
    con.execute("CREATE TABLE parcels (id INTEGER PRIMARY KEY, owner TEXT)")
    con.execute("INSERT INTO parcels (owner) VALUES ('someone')")
    con.commit()
    con.close()
    _refused(capsys, tmp_path, db, "an SQLite database without optuna's tables")


def test_another_programs_sqlite_file_is_refused(capsys, tmp_path):
    db = tmp_path / "app.db"
    con = sqlite3.connect(db)
    con.execute("PRAGMA application_id = 1234")
    con.execute("CREATE TABLE t (x)")
    con.commit()
    con.close()
    _refused(capsys, tmp_path, db, r"of another program \(application_id 0x000004d2\)")


def test_a_plain_optuna_storage_is_refused(capsys, tmp_path):
    import optuna

    db = tmp_path / "optuna.db"
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(storage=storage_url(db), study_name="oopgis")
    study.optimize(lambda t: t.suggest_float("x", 0, 1), n_trials=2)
    _refused(capsys, tmp_path, db, "an optuna storage that oopgis optimize did not make")


@pytest.mark.parametrize(
    ("content", "match"),
    [
        (b"", "is an empty file"),
        (b"SQLite format 3\x00" + bytes(20), "not an SQLite database"),
        (bytes(range(256)) * 40, "not an SQLite database"),
        (b"id,cost\n1,99.0\n", "not an SQLite database"),
    ],
    ids=["empty", "header-only", "random", "csv"],
)
def test_files_that_are_not_sqlite_are_refused(capsys, tmp_path, content, match):
    db = tmp_path / "study.db"
    db.write_bytes(content)
    _refused(capsys, tmp_path, db, match)


def test_random_bytes_are_refused(capsys, tmp_path):
    db = tmp_path / "study.db"
    db.write_bytes(os.urandom(8192))
    _refused(capsys, tmp_path, db, "not an SQLite database")


def test_a_folder_is_refused(capsys, tmp_path):
    (tmp_path / "study.db").mkdir()
    assert_refused([*STRAUSS, *TINY, "--storage", tmp_path / "study.db"], tmp_path, capsys,
                   match="is a directory")  # fmt: skip


# -- damaged or incompatible oopgis studies --------------------------------------------------------


@pytest.mark.parametrize("keep", [0.5, 0.9, 4096 + 17])
def test_a_truncated_study_is_refused(capsys, tmp_path, study, keep):
    db = _copy(study, tmp_path)
    data = db.read_bytes()
    db.write_bytes(data[: int(keep * len(data)) if keep < 1 else int(keep)])
    _refused(capsys, tmp_path, db, "is truncated or damaged")


def test_a_study_with_a_damaged_page_is_refused(capsys, tmp_path, study):
    db = _copy(study, tmp_path)
    data = bytearray(db.read_bytes())
    page = int.from_bytes(data[16:18], "big")
    for p in range(1, len(data) // page):  # every b-tree page header but the first
        data[p * page : p * page + 12] = b"\xff" * 12
    db.write_bytes(bytes(data))
    _refused(capsys, tmp_path, db, "is damaged")


def _set_revision(db: Path, revision: str) -> None:
    con = sqlite3.connect(db)
    con.execute("UPDATE alembic_version SET version_num = ?", (revision,))
    con.commit()
    con.close()


def test_a_study_of_a_newer_optuna_is_refused(capsys, tmp_path, study):
    db = _copy(study, tmp_path)
    _set_revision(db, "v99.0.0.a")
    _refused(capsys, tmp_path, db, r"revision 'v99\.0\.0\.a'.* newer than the installed optuna")


def test_a_study_of_an_older_optuna_is_refused_with_the_upgrade(capsys, tmp_path, study):
    db = _copy(study, tmp_path)
    _set_revision(db, "v3.0.0.d")
    line = _refused(capsys, tmp_path, db, "older optuna")
    assert f"optuna storage upgrade --storage sqlite:///{db}" in line


def test_a_write_protected_study_is_refused(capsys, tmp_path, study):
    """chmod a-w: refused even for root (who could write it), by its mode bits."""
    db = _copy(study, tmp_path)
    db.chmod(0o444)
    try:
        _refused(capsys, tmp_path, db, r"cannot write study storage .*study\.db': .*read-only")
    finally:
        db.chmod(0o644)


def test_a_read_only_database_while_writing_is_one_line(capsys, tmp_path, study, monkeypatch):
    """SQLite's own "attempt to write a readonly database", raised by optuna's first write.

    Tests run as root, whom a read-only file does not stop; the storage is opened through a
    read-only URL instead, so the very error a read-only file gives comes from SQLite.
    """
    import oopgis.optimize.storage as storage

    db = _copy(study, tmp_path)
    real = storage.storage_url

    def read_only(path):
        return f"sqlite:///file:{path}?mode=ro&uri=true"

    monkeypatch.setattr(storage, "storage_url", read_only)
    try:
        _refused(capsys, tmp_path, db, r"cannot write study storage .*: it is read-only")
    finally:
        monkeypatch.setattr(storage, "storage_url", real)


def test_a_study_locked_by_another_program_is_one_line(capsys, tmp_path, study):
    db = _copy(study, tmp_path)
    other = sqlite3.connect(db, isolation_level=None)
    other.execute("BEGIN EXCLUSIVE")
    try:
        _refused(capsys, tmp_path, db, "is locked by another program")
    finally:
        other.execute("ROLLBACK")
        other.close()


def _full_disk_at_commit(monkeypatch, db: Path) -> None:
    """Make every commit to ``db`` fail as SQLite does on a full disk."""
    from sqlalchemy.engine import default

    real = default.DefaultDialect.do_commit

    def do_commit(self, dbapi_connection):
        files = [r[2] for r in dbapi_connection.execute("PRAGMA database_list")]
        if any(f and Path(f).name == db.name for f in files):
            raise sqlite3.OperationalError("database or disk is full")
        return real(self, dbapi_connection)

    monkeypatch.setattr(default.DefaultDialect, "do_commit", do_commit)


def test_a_full_disk_while_writing_the_study_is_one_line(capsys, tmp_path, study, monkeypatch):
    db = _copy(study, tmp_path)
    _full_disk_at_commit(monkeypatch, db)
    _refused(capsys, tmp_path, db, r"cannot write study storage .*: the disk is full")


def test_a_full_disk_while_creating_the_study_leaves_no_file(capsys, tmp_path, monkeypatch):
    db = tmp_path / "new.db"
    _full_disk_at_commit(monkeypatch, db)
    _refused(capsys, tmp_path, db, "the disk is full")
    assert not any(tmp_path.iterdir())  # no half-made storage, no temporaries


def test_oserrors_of_the_storage_are_one_line():
    from oopgis.optimize.storage import storage_fault

    where = "study storage '/x/s.db'"
    full = OSError(errno.ENOSPC, "No space left on device", "/x/s.db-journal")
    assert isinstance(storage_fault(full, where, Path("/x/s.db")), OutputError)
    assert storage_fault(full, where, None) is None  # another file's: not the storage's
    assert storage_fault(KeyboardInterrupt(), where) is None
    assert storage_fault(ValueError("a bug"), where) is None
    schema = RuntimeError("The runtime optuna version 9 is no longer compatible with the "
                          "table schema (set up by optuna 3).")  # fmt: skip
    assert isinstance(storage_fault(schema, where), InputFileError)


# -- one run at a time -----------------------------------------------------------------------------


def test_a_storage_in_use_is_refused_naming_the_pid(capsys, tmp_path, study):
    import fcntl

    db = _copy(study, tmp_path)
    fd = os.open(lock_path(db), os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.write(fd, f"{os.getpid()}\n".encode())
        _refused(
            capsys, tmp_path, db, rf"is in use by another oopgis optimize \(pid {os.getpid()}\)"
        )
    finally:
        os.close(fd)


_HOLDER = """
import sys, time
from oopgis.optimize.storage import open_storage
with open_storage(sys.argv[1]):
    print("holding", flush=True)
    time.sleep(120)
"""


def test_a_second_run_is_refused_and_a_killed_one_blocks_nothing(capsys, tmp_path, study):
    db = _copy(study, tmp_path)
    proc = subprocess.Popen([sys.executable, "-c", textwrap.dedent(_HOLDER), str(db)],
                            stdout=subprocess.PIPE, text=True)  # fmt: skip
    try:
        assert proc.stdout.readline().strip() == "holding"
        _refused(capsys, tmp_path, db, rf"in use by another oopgis optimize \(pid {proc.pid}\)")
        with pytest.raises(OutputError, match=f"pid {proc.pid}"):
            with open_storage(db):
                pass
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        proc.stdout.close()
    # the kernel dropped the lock with the process: the next run goes ahead
    code, out, err = optimize(capsys, "--storage", db, "--json", "--progress", "none")
    assert code == 0, err
    assert json.loads(out)["search"]["evaluations"] == 8
    assert sorted(p.name for p in tmp_path.iterdir()) == ["study.db"]  # the lock file is gone


def test_a_run_killed_while_writing_is_recovered(tmp_path, study):
    """A hot journal (a writer killed mid-transaction) is rolled back, the study intact."""
    db = _copy(study, tmp_path)
    before = db.read_bytes()
    killed = textwrap.dedent("""
        import os, signal, sqlite3, sys
        con = sqlite3.connect(sys.argv[1], isolation_level=None)
        con.execute("PRAGMA cache_size = 2")  # spill the changes into the file
        con.execute("BEGIN IMMEDIATE")
        for i in range(3000):
            con.execute("INSERT INTO studies (study_name) VALUES (?)", ("x" * 60 + str(i),))
        os.kill(os.getpid(), signal.SIGKILL)
    """)  # fmt: skip
    subprocess.run([sys.executable, "-c", killed, str(db)], check=False)
    assert Path(f"{db}-journal").stat().st_size > 0 and db.read_bytes() != before
    check_storage(db)
    with open_storage(db) as opened:
        assert opened.path == db
    assert db.read_bytes() == before
    assert not Path(f"{db}-journal").exists()


# -- what is accepted ------------------------------------------------------------------------------


def test_a_new_study_resumes_to_the_uninterrupted_result(capsys, tmp_path):
    db = tmp_path / "study.db"
    code, _, err = optimize(capsys, "--storage", db, "--progress", "none")
    assert code == 0, err
    assert db.read_bytes()[68:72] == b"OOPG"
    assert int.from_bytes(db.read_bytes()[68:72], "big") == APPLICATION_ID
    more = ["--trials", "16", "--json", "--progress", "none"]
    code, out, err = optimize(capsys, "--storage", db, *more, "--trace", tmp_path / "a.csv")
    assert code == 0, err
    resumed = json.loads(out)
    assert resumed["search"]["evaluations"] == 16 and resumed["search"]["replications"] == 16
    code, out, err = optimize(capsys, *more, "--trace", tmp_path / "b.csv")
    assert code == 0, err
    fresh = json.loads(out)
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    assert resumed["certificate"] == fresh["certificate"]
    assert resumed["navigator"] == fresh["navigator"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "b.csv", "study.db"]


def test_a_study_of_an_older_oopgis_without_the_mark_is_resumed(capsys, tmp_path, study):
    """Storages made before the mark: recognised by oopgis's study attribute, not rewritten."""
    db = _copy(study, tmp_path)
    con = sqlite3.connect(db)
    con.execute("PRAGMA application_id = 0")
    con.commit()
    con.close()
    check_storage(db)
    code, out, err = optimize(capsys, "--storage", db, "--trials", "16", "--json")
    assert code == 0, err
    assert json.loads(out)["search"]["evaluations"] == 16
    assert db.read_bytes()[68:72] == bytes(4)


def test_storage_names():
    assert storage_path("sqlite:///rel.db") == Path(os.path.realpath("rel.db"))
    assert storage_path("sqlite://") is None and storage_path("sqlite:///:memory:") is None
    assert storage_path("postgresql://u:secret@host/db") is None  # a server: an explicit choice
    with pytest.raises(InvalidParameterError, match="without URL options"):
        storage_path("sqlite:///x.db?mode=ro")
    odd = "/tmp/a?b {c} %20#d.db"
    assert storage_path(storage_url(odd)) == Path(os.path.realpath(odd))


def test_a_path_with_url_characters_is_a_file(tmp_path):
    db = tmp_path / "a?b {x} %41#.db"
    with open_storage(db) as opened:
        assert opened.path == db
    assert db.is_file() and not lock_path(db).exists()
    check_storage(db)


# -- outputs only after success --------------------------------------------------------------------


@pytest.mark.parametrize("fault", [KeyboardInterrupt, InvalidParameterError])
def test_outputs_are_written_only_after_success(capsys, tmp_path, monkeypatch, fault):
    """Ctrl-C or a failure after the search: no --trace, --figure or --out, old files kept."""
    import oopgis.cli.optimize as cli

    trace, fig, out = tmp_path / "t.json", tmp_path / "s.png", tmp_path / "w.gpkg"
    trace.write_bytes(b"an earlier trace")

    def fail(*args, **kwargs):
        raise fault("stop")

    monkeypatch.setattr(cli, "_navigator", fail)
    before = snapshot(tmp_path)
    code, _, err = optimize(capsys, "--trace", trace, "--figure", fig, "--out", out,
                            "--progress", "none")  # fmt: skip
    lines = err.strip().splitlines()
    assert code == (130 if fault is KeyboardInterrupt else 2), err
    assert len(lines) == 1 and lines[0].startswith("oopgis:") and "Traceback" not in err
    assert snapshot(tmp_path) == before  # nothing new, the earlier trace untouched


def test_a_full_disk_while_writing_the_trace_is_one_line(capsys, tmp_path, monkeypatch):
    import oopgis.cli.optimize as cli

    def full(path, trace):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(cli, "_write_trace", full)
    trace, out = tmp_path / "t.csv", tmp_path / "w.gpkg"
    code, _, err = optimize(capsys, "--trace", trace, "--out", out, "--progress", "none")
    assert code == 2, err
    assert err.startswith("oopgis: error: cannot write") and len(err.strip().splitlines()) == 1
    assert "t.csv" in err and "the disk is full" in err and "w.gpkg" not in err
    assert not any(tmp_path.iterdir())  # neither output, no temporaries


# -- fuzz ------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def study_bytes(study) -> bytes:
    return study.read_bytes()


def _mutated(valid: bytes):
    flips = st.lists(st.tuples(st.integers(0, len(valid) - 1), st.integers(0, 255)),
                     min_size=1, max_size=8)  # fmt: skip
    header = st.lists(st.tuples(st.integers(0, 99), st.integers(0, 255)), min_size=1, max_size=3)

    def apply(changes):
        data = bytearray(valid)
        for i, b in changes:
            data[i] = b
        return bytes(data)

    return st.one_of(
        st.binary(max_size=3000),
        st.binary(max_size=3000).map(lambda b: b"SQLite format 3\x00" + b),
        flips.map(apply),
        header.map(apply),
        st.integers(0, len(valid)).map(lambda n: valid[:n]),
    )


def test_fuzz_the_storage_opener(study_bytes):
    """Random or mutated files: only oopgis errors escape, and the file is never modified."""

    @settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(data=_mutated(study_bytes))
    def opened(data: bytes) -> None:
        with tempfile.TemporaryDirectory() as folder:
            db = Path(folder) / "study.db"
            db.write_bytes(data)
            for step in (check_storage, _open_and_close):
                try:
                    step(db)
                except OopgisError:
                    pass
                assert db.read_bytes() == data
                assert os.listdir(folder) == ["study.db"]

    opened()


def _open_and_close(db: Path) -> None:
    with open_storage(db):
        pass
