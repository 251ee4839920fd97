"""The plugin's kept inputs: the line layers written for oopgis, kept so its network cache hits.

oopgis keys a built network by the bytes of its input file, and a GeoPackage written afresh has
new bytes every time; so the plugin keeps each distinct input (named by the digest of what was
written) under ``CACHE/inputs/<digest>/`` and passes the kept file. The most recently used
:data:`KEEP_INPUTS` are kept; older ones are removed once unused for :data:`GRACE_SECONDS`
(another QGIS may be about to read one). Standard library only.
"""

import contextlib
import os
import shutil
import time

#: Kept inputs beyond this many (the most recently used stay) are removed.
KEEP_INPUTS = 16
#: A kept input used this recently is never removed, whatever the count.
GRACE_SECONDS = 600.0
#: The marker file whose modification time says when a kept input was last used.
USED = ".used"


def keep_input(path, folder, *, keep=KEEP_INPUTS):
    """Move the written input ``path`` into ``folder`` (once); return the kept file's path.

    A file already kept for the same digest is reused as it is (its bytes, hence the oopgis
    cache key of its network, never change); each call marks the input used (the
    :data:`USED` file beside it). The copy goes through a
    temporary name, removed if the copy fails, so a half-copied file is never taken for a
    kept one. Then the inputs beside ``folder`` are trimmed to the ``keep`` most recently used.
    """
    kept = os.path.join(folder, os.path.basename(path))
    if not os.path.isfile(kept):
        os.makedirs(folder, exist_ok=True)
        partial = f"{kept}.{os.getpid()}.tmp"
        try:
            shutil.copyfile(path, partial)
            os.replace(partial, kept)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(partial)
            raise
    # used now: a marker beside the kept file (which itself is never touched) dates the use
    with open(os.path.join(folder, USED), "a"):
        pass
    os.utime(os.path.join(folder, USED))
    trim_inputs(os.path.dirname(folder), keep=keep, spare=folder)
    return kept


def trim_inputs(inputs, *, keep=KEEP_INPUTS, spare=None, now=None):
    """Remove the kept inputs of ``inputs`` beyond the ``keep`` most recently used.

    An input's last use is its newest file's modification time (the :data:`USED` marker,
    or the kept file when a marker is missing); one used within
    :data:`GRACE_SECONDS` of ``now`` (default: the current time) and the folder ``spare`` are
    never removed. Returns the removed folders.
    """
    now = time.time() if now is None else now
    used = []
    with contextlib.suppress(FileNotFoundError):
        for entry in os.scandir(inputs):
            if not entry.is_dir(follow_symlinks=False):
                continue
            try:
                stamps = [f.stat().st_mtime for f in os.scandir(entry.path)]
                used.append((max(stamps, default=entry.stat().st_mtime), entry.path))
            except OSError:  # removed meanwhile (another QGIS trimming)
                continue
    used.sort(reverse=True)
    removed = []
    for mtime, folder in used[keep:]:
        if folder == spare or now - mtime < GRACE_SECONDS:
            continue
        shutil.rmtree(folder, ignore_errors=True)
        removed.append(folder)
    return removed
