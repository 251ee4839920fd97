"""Resumable sweep stores: a directory of atomically written Parquet chunks and a manifest."""

from __future__ import annotations

import contextlib
import json
import os
import platform
import re
import shutil
import weakref
from collections.abc import Iterator
from datetime import datetime, timezone
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from .._files import atomic_path, is_temporary, read_json, write_bytes
from ..errors import DesignError, OutputError
from .design import Design

__all__ = [
    "FORMAT",
    "LOCK",
    "MANIFEST",
    "TRIALS",
    "SweepStore",
    "now",
]


FORMAT = "oopgis-sweep/1"
MANIFEST = "manifest.json"
TRIALS = "trials"
#: Held (a POSIX lock) by the one run writing a sweep folder.
LOCK = ".oopgis-sweep.lock"
_CHUNK_RE = re.compile(r"^part-(\d{6,})\.parquet$")


def now() -> str:
    """Return the current UTC time, ISO 8601 to the second (manifest timestamps)."""
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def _versions() -> dict:
    from importlib.metadata import version

    import numpy

    from .._version import __version__

    return {
        "oopgis": __version__,
        "numpy": numpy.__version__,
        "numba": version("numba"),  # without importing it (the kernels may not need it)
        "pyarrow": pa.__version__,
        "python": platform.python_version(),
    }


class SweepStore:
    """The output directory of one sweep.

    Layout: ``manifest.json`` (the design, its fingerprint, seed, chunking, versions, runs) and
    ``trials/part-NNNNNN.parquet``, chunk ``k`` holding trials ``k·chunk_size`` up to
    ``(k+1)·chunk_size − 1`` in canonical order (trial ``t`` = cell ``t // replications``,
    replicate ``t % replications``). Each chunk is written to a hidden temporary file, flushed
    to disk and renamed into place, so a chunk file is either complete or absent; ``trials/``
    is a Parquet dataset (``pandas.read_parquet(DIR / "trials")``).
    """

    def __init__(self, root: Path, manifest: dict) -> None:
        self.root = root
        self.manifest = manifest

    # -- opening ------------------------------------------------------------------------------
    @classmethod
    def open(cls, out: str | os.PathLike, design: Design, *, chunk_size: int) -> SweepStore:
        """Create the store, or reopen it to resume the same design.

        Raises
        ------
        oopgis.errors.OutputError
            When ``out`` is a file, cannot be created, or is a non-empty directory that is not
            an oopgis sweep.
        oopgis.errors.DesignError
            When ``out`` holds a sweep of a different design (or another chunk size).
        """
        root = Path(os.path.abspath(Path(out).expanduser()))
        existing = cls.read_manifest(root)
        if existing is not None:
            cls.check_same(root, existing, design, chunk_size)
            store = cls(root, existing)
            store._lock()
        else:
            if root.exists() and not root.is_dir():
                msg = f"--out {root} exists and is not a directory"
                raise OutputError(msg)
            if root.is_dir() and any(root.iterdir()):
                msg = f"--out {root} is a non-empty directory without an oopgis {MANIFEST}"
                raise OutputError(msg)
            if not root.parent.is_dir():
                msg = f"cannot create {root}: the directory {root.parent} does not exist"
                raise OutputError(msg)
            n_chunks = -(-design.n_trials // chunk_size)
            manifest = {
                "format": FORMAT,
                "design": design.to_dict(),
                "fingerprint": design.fingerprint,
                "inputs": design.input_digests,
                "seed": design.seed,
                "n_cells": design.n_cells,
                "replications": design.replications,
                "n_trials": design.n_trials,
                "chunk_size": chunk_size,
                "n_chunks": n_chunks,
                "chunking": "chunk k holds trials k*chunk_size .. min((k+1)*chunk_size, "
                "n_trials) - 1; trial t is cell t // replications, replicate t % replications",
                "rng": "numpy.random.default_rng(SeedSequence(seed, spawn_key=(cell, rep)))",
                "cell_order": "itertools.product over the grid keys in order, last fastest",
                "versions": _versions(),
                "created": now(),
                "complete": False,
                "runs": [],
            }
            try:
                (root / TRIALS).mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                msg = f"cannot create {root}: {exc.strerror or exc}"
                raise OutputError(msg) from None
            store = cls(root, manifest)
            store._lock()
            store.write_manifest()
        store._clean_temporaries()  # under the lock: no other run is writing them
        return store

    def _lock(self) -> None:
        """Hold the sweep folder for this process, or refuse: one run writes a sweep at a time.

        A POSIX record lock on ``.oopgis-sweep.lock`` (holding the owner's pid): the system
        drops it when the process ends, so a killed run never blocks the next.
        """
        import fcntl

        path = self.root / LOCK
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            msg = f"cannot lock the sweep folder {str(self.root)!r}: {exc.strerror or exc}"
            raise OutputError(msg) from None
        try:
            fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            pid = os.pread(fd, 32, 0).decode(errors="replace").strip()
            os.close(fd)
            owner = f" (pid {pid})" if pid.isdigit() else ""
            msg = (
                f"sweep folder {str(self.root)!r} is in use by another oopgis sweep{owner}; "
                "let it finish (then rerun to resume), or give another --out"
            )
            raise OutputError(msg) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, str(os.getpid()).encode(), 0)
        weakref.finalize(self, os.close, fd)  # closing it releases the lock

    @staticmethod
    def read_manifest(root: str | os.PathLike) -> dict | None:
        """Return the manifest of a sweep directory, or None when there is none."""
        path = Path(root) / MANIFEST
        if not path.is_file():
            return None
        manifest = read_json(path, what="sweep manifest", error=OutputError)
        if not isinstance(manifest, dict):
            msg = f"{path} is not an {FORMAT} manifest (a JSON {type(manifest).__name__})"
            raise OutputError(msg)
        if manifest.get("format") != FORMAT:
            msg = f"{path} is not an {FORMAT} manifest (format {manifest.get('format')!r})"
            raise OutputError(msg)
        return manifest

    @staticmethod
    def check_same(root: Path, manifest: dict, design: Design, chunk_size: int) -> None:
        """Refuse to resume a store with another design or chunk size than it was made with.

        Parameters
        ----------
        root : pathlib.Path
            The store's folder (named in the message).
        manifest : dict
            Its manifest (:meth:`read_manifest`).
        design : Design
            The design asked now.
        chunk_size : int
            The chunk size asked now.

        Raises
        ------
        oopgis.errors.DesignError
            The fingerprints or chunk sizes differ; the message names the keys that changed.
        """
        if manifest["fingerprint"] != design.fingerprint:
            old, new = manifest["design"], design.to_dict()
            keys = [
                k
                for k in new
                if k not in ("name", "description", "chunk_size") and old.get(k) != new[k]
            ]
            for k in ("grid", "parameters", "obstacles", "network"):
                if k in keys and isinstance(old.get(k), dict):
                    sub = sorted({*old[k], *new[k]})
                    keys[keys.index(k)] = (
                        ", ".join(f"{k}.{s}" for s in sub if old[k].get(s) != new[k].get(s)) or k
                    )
            before, now_ = manifest.get("inputs") or {}, design.input_digests
            keys += [f"the bytes of {k}" for k in now_ if before.get(k) != now_[k]]
            keys += [f"{k} (no longer read)" for k in before if k not in now_]
            msg = (
                f"{root} holds a sweep of a different design (changed: "
                f"{', '.join(keys) or 'design'}); use another --out to run the new design"
            )
            raise DesignError(msg)
        if manifest["chunk_size"] != chunk_size:
            msg = (
                f"{root} was started with chunk size {manifest['chunk_size']}, not "
                f"{chunk_size}; resume with the same chunk size"
            )
            raise DesignError(msg)

    # -- chunks -------------------------------------------------------------------------------
    @property
    def trials_dir(self) -> Path:
        """The folder of the chunk files."""
        return self.root / TRIALS

    def chunk_path(self, chunk: int) -> Path:
        """Return the Parquet file of chunk ``chunk``."""
        return self.trials_dir / f"part-{chunk:06d}.parquet"

    def chunk_range(self, chunk: int) -> tuple[int, int]:
        """Trial indices ``[start, stop)`` of ``chunk``."""
        size = self.manifest["chunk_size"]
        return chunk * size, min((chunk + 1) * size, self.manifest["n_trials"])

    def _scan(self) -> tuple[set[int], list[Path]]:
        """Find the committed chunks and the damaged chunk files (deleting nothing)."""
        good: set[int] = set()
        bad: list[Path] = []
        n_chunks = self.manifest["n_chunks"]
        for entry in os.scandir(self.trials_dir):
            m = _CHUNK_RE.match(entry.name)
            if not m or int(m.group(1)) >= n_chunks:
                continue
            k = int(m.group(1))
            start, stop = self.chunk_range(k)
            try:
                rows = pq.read_metadata(entry.path).num_rows
            except (OSError, pa.ArrowException):
                rows = -1
            if rows == stop - start:
                good.add(k)
            else:  # cannot happen with atomic renames, but never trust a bad file
                bad.append(Path(entry.path))
        return good, sorted(bad)

    def done(self) -> set[int]:
        """Return the chunks already committed (complete files with the expected row count).

        A damaged chunk file counts as not done: the next run recomputes it and replaces the
        file atomically. Nothing is deleted here, so readers never change their input.
        """
        return self._scan()[0]

    def damaged(self) -> list[Path]:
        """Return the chunk files that are unreadable or hold the wrong number of rows."""
        return self._scan()[1]

    def write_chunk(self, chunk: int, table: pa.Table) -> None:
        """Commit one chunk atomically (temporary file, fsync, rename)."""
        dest = self.chunk_path(chunk)
        with atomic_path(dest) as tmp:
            pq.write_table(table, tmp, compression="zstd")

    def _clean_temporaries(self) -> None:
        for entry in os.scandir(self.trials_dir):
            if not is_temporary(entry.name):
                continue
            if entry.is_dir():
                shutil.rmtree(entry.path, ignore_errors=True)
            else:
                with contextlib.suppress(OSError):
                    os.unlink(entry.path)

    def iter_tables(self, columns: list[str] | None = None) -> Iterator[pa.Table]:
        """Yield the committed chunks one at a time, in chunk order (bounded memory).

        Raises
        ------
        oopgis.errors.OutputError
            When a chunk file is damaged: its rows would be missing without a word. Rerunning
            the sweep recomputes it.
        """
        good, bad = self._scan()
        if bad:
            names = ", ".join(p.name for p in bad[:3]) + (" ..." if len(bad) > 3 else "")
            msg = (
                f"sweep {str(self.root)!r} has {len(bad)} damaged chunk file(s) ({names}); "
                "rerun the same `oopgis sweep` command to recompute them"
            )
            raise OutputError(msg)
        for k in sorted(good):
            yield pq.read_table(self.chunk_path(k), columns=columns)

    # -- manifest -----------------------------------------------------------------------------
    def write_manifest(self) -> None:
        """Write ``manifest.json`` atomically."""
        text = json.dumps(self.manifest, indent=2, default=str) + "\n"
        write_bytes(self.root / MANIFEST, text.encode())

    def record_run(self, run: dict, *, complete: bool) -> None:
        """Append one run's record (backend, times, chunks) to the manifest and write it."""
        self.manifest["runs"].append(run)
        self.manifest["complete"] = complete
        if complete:
            self.manifest.setdefault("completed", now())
        self.write_manifest()
