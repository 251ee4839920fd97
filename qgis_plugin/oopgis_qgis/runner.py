"""Run the ``oopgis`` command through ``QgsBlockingProcess``: progress, log, cancel, errors.

Standard library and ``qgis.core`` only: the engine runs in its own interpreter.
"""

import json
import os
import shlex
import shutil

from qgis.core import QgsBlockingProcess, QgsFeedback, QgsProcessingException
from qgis.PyQt.QtCore import QProcess

SETTING = "OOPGIS_COMMAND"


def _setting_value():
    """Return the Processing setting ``OOPGIS_COMMAND`` ('' when Processing lacks it)."""
    try:
        from processing.core.ProcessingConfig import ProcessingConfig
    except ImportError:
        return ""
    try:
        return ProcessingConfig.getSetting(SETTING) or ""
    except Exception:  # noqa: BLE001 (setting not registered)
        return ""


def _configured():
    """Return ``(value, origin)`` of the oopgis command asked for, ``("", "PATH")`` if none.

    Order: the environment variable ``OOPGIS_COMMAND``, then the Processing setting of the
    same name (Processing > Options > Providers > oopgis).
    """
    for origin, value in (
        ("environment variable OOPGIS_COMMAND", os.environ.get(SETTING, "")),
        ("Processing setting 'oopgis command'", _setting_value()),
    ):
        value = str(value).strip()
        if value:
            return value, origin
    return "", "PATH"


def oopgis_command():
    """Return the oopgis command as an argv prefix, and where it was found.

    Order: the environment variable ``OOPGIS_COMMAND``, the Processing setting of the same
    name (Processing > Options > Providers > oopgis), then ``oopgis`` on ``PATH``.
    """
    value, origin = _configured()
    if value:
        if os.path.isfile(value):
            return [value], origin
        argv = shlex.split(value)
        exe = shutil.which(argv[0]) if argv else None
        if exe is None:
            raise QgsProcessingException(
                f"The oopgis command {value!r} (from the {origin}) was not found. Install oopgis "
                "(pip install oopgis) and set its path in Processing > Options > Providers > "
                "oopgis, or in the environment variable OOPGIS_COMMAND."
            )
        return [exe, *argv[1:]], origin
    exe = shutil.which("oopgis")
    if exe is None:
        raise QgsProcessingException(
            "The oopgis command was not found on PATH. Install oopgis (pip install oopgis) and "
            "set the path of its 'oopgis' executable in Processing > Options > Providers > "
            "oopgis, or in the environment variable OOPGIS_COMMAND."
        )
    return [exe], "PATH"


#: the version each oopgis command (argv prefix) reported; failures are not kept, so a
#: command installed or fixed later is asked again
_VERSIONS = {}


def version():
    """Return the version of the oopgis command in use, from ``oopgis --version`` (run once).

    Returns
    -------
    str
        The version (``0.1.0``); ``unknown (COMMAND: not found)`` when there is no such
        command, ``unknown (COMMAND: REASON)`` when it does not answer.
    """
    try:
        prefix, _ = oopgis_command()
    except QgsProcessingException:
        value, origin = _configured()
        wanted = f"{value}, from the {origin}" if value else "oopgis on PATH"
        return f"unknown ({wanted}: not found)"
    key = tuple(prefix)
    if key not in _VERSIONS:
        try:
            text = run(["--version"], None, progress=False)
        except QgsProcessingException as exc:
            return f"unknown ({prefix[0]}: {exc})"
        words = text.split()  # "oopgis 0.1.0"
        if not words:
            return f"unknown ({prefix[0]}: no answer to --version)"
        _VERSIONS[key] = words[-1]
    return _VERSIONS[key]


def run(args, feedback, *, progress=True):
    """Run ``oopgis ARGS`` and return its stdout (text).

    The process runs through QGIS's ``QgsBlockingProcess`` (as QGIS's own GDAL algorithms
    do): stderr lines ``{"progress": f, ...}`` set ``feedback``'s progress, other stderr lines
    go to the log, and cancelling through ``feedback`` kills the process. A failure raises
    :class:`QgsProcessingException` carrying oopgis's one error line, which is not logged
    apart, so QGIS shows it once; a command that cannot start, crashes or is cancelled is
    reported as such.
    """
    prefix, origin = oopgis_command()
    argv = [*prefix, *[str(a) for a in args]]
    if progress:
        argv.append("--progress=json")
    if feedback is not None:
        feedback.pushCommandInfo(" ".join(shlex.quote(a) for a in argv))
    out, err = _Lines(), _Lines(lambda line: _stderr_line(line, feedback))
    program, arguments = _program(argv)
    proc = QgsBlockingProcess(program, arguments)
    # the handlers must stay referenced while the process runs (QGIS keeps no reference)
    on_stdout, on_stderr = out.feed, err.feed
    proc.setStdOutHandler(on_stdout)
    proc.setStdErrHandler(on_stderr)
    code = proc.run(feedback if feedback is not None else QgsFeedback())
    out.flush()
    err.flush()
    if feedback is not None and feedback.isCanceled():
        raise QgsProcessingException("Cancelled: the oopgis process was stopped; nothing written.")
    if proc.processError() == QProcess.FailedToStart:
        raise QgsProcessingException(
            f"Could not start the oopgis command {prefix[0]!r} (from the {origin})."
        )
    detail = "; ".join(err.errors)
    if proc.exitStatus() == QProcess.CrashExit:
        raise QgsProcessingException(f"The oopgis process crashed: {detail or 'no message'}")
    if code != 0:
        raise QgsProcessingException(f"oopgis failed: {detail or f'exit status {code}'}")
    return "\n".join(out.lines)


def _program(argv):
    """Return ``(program, arguments)``; on POSIX through ``env -u PYTHONHOME -u PYTHONPATH``.

    QGIS's own Python settings must not leak into the engine's interpreter. ``env`` replaces
    itself with the command (exec), so cancelling still kills the oopgis process itself.
    """
    env = shutil.which("env") if os.name != "nt" else None
    if env is None:
        return argv[0], argv[1:]
    return env, ["-u", "PYTHONHOME", "-u", "PYTHONPATH", "PYTHONUNBUFFERED=1", *argv]


class _Lines:
    """Split the byte chunks a process handler receives into text lines."""

    def __init__(self, handle=None):
        self.lines, self.errors, self._tail, self._handle = [], [], "", handle

    def feed(self, data):
        """Add a chunk (``QByteArray``): keep or handle each complete line."""
        text = self._tail + bytes(data).decode("utf-8", errors="replace")
        *complete, self._tail = text.split("\n")
        for line in complete:
            self._line(line.rstrip("\r"))

    def flush(self):
        """Pass on the last, unterminated line."""
        if self._tail:
            self._line(self._tail)
            self._tail = ""

    def _line(self, line):
        if self._handle is None:
            self.lines.append(line)
            return
        error = self._handle(line)
        if error:
            self.errors.append(error)


def _stderr_line(line, feedback):
    """Route one stderr line: progress to ``feedback``, others to the log; return an error.

    Returns
    -------
    str or None
        The error text of an ``oopgis: error:`` line (or of a Python error), which the caller
        raises; such a line is not also logged, so QGIS reports each error once.
    """
    text = line.strip()
    if not text:
        return None
    if text.startswith("{"):
        try:
            record = json.loads(text)
        except ValueError:
            record = None
        if isinstance(record, dict) and "progress" in record:
            if feedback is not None:
                feedback.setProgress(100.0 * float(record["progress"]))
            return None
    if text.startswith("oopgis: error:"):
        return text[len("oopgis: error:") :].strip()
    if feedback is not None:
        feedback.pushInfo(text)
    if text.startswith("Traceback") or text.endswith("Error") or "Error:" in text:
        return text
    return None


def parse_json(text, feedback=None):
    """Return the last JSON object printed on stdout (else all of stdout as JSON)."""
    for line in reversed(text.splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return json.loads(line)
            except ValueError:
                break
    try:
        return json.loads(text)
    except ValueError:
        raise QgsProcessingException(f"oopgis printed no JSON summary: {text[-500:]!r}") from None
