"""Run the ``oopgis`` command: locate it, stream ``--progress json`` into ``feedback``, cancel.

Standard library and ``qgis.core`` only: the engine runs in its own interpreter.
"""

import json
import os
import queue
import shlex
import shutil
import signal
import subprocess
import threading

from qgis.core import QgsProcessingException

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


def oopgis_command():
    """Return the oopgis command as an argv prefix, and where it was found.

    Order: the environment variable ``OOPGIS_COMMAND``, the Processing setting of the same
    name (Processing > Options > Providers > oopgis), then ``oopgis`` on ``PATH``.
    """
    for origin, value in (
        ("environment variable OOPGIS_COMMAND", os.environ.get(SETTING, "")),
        ("Processing setting 'oopgis command'", _setting_value()),
    ):
        value = str(value).strip()
        if not value:
            continue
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


def _pump(stream, tag, sink):
    """Put each line of ``stream`` on ``sink`` as ``(tag, line)``, then ``(tag, None)``."""
    for line in iter(stream.readline, ""):
        sink.put((tag, line.rstrip("\n")))
    sink.put((tag, None))


def run(args, feedback, *, progress=True):
    """Run ``oopgis ARGS`` and return its stdout (text).

    stderr lines ``{"progress": f, ...}`` set ``feedback``'s progress; other stderr lines go
    to the log. Cancelling through ``feedback`` kills the process. A failure raises
    :class:`QgsProcessingException` carrying oopgis's own error line.
    """
    prefix, origin = oopgis_command()
    argv = [*prefix, *[str(a) for a in args]]
    if progress:
        argv.append("--progress=json")
    if feedback is not None:
        feedback.pushCommandInfo(" ".join(shlex.quote(a) for a in argv))
    proc = _start(argv, prefix, origin)
    out, errors, cancelled = _collect(proc, feedback)
    code = proc.wait()
    if cancelled:
        raise QgsProcessingException("Cancelled: the oopgis process was stopped; nothing written.")
    if code != 0:
        detail = "; ".join(errors) or f"exit status {code}"
        raise QgsProcessingException(f"oopgis failed: {detail}")
    return "\n".join(out)


def _child_environment():
    """Return the oopgis process's environment: unbuffered, without QGIS's Python settings."""
    env = dict(os.environ)
    env.setdefault("PYTHONUNBUFFERED", "1")
    # QGIS's own Python settings must not leak into the engine's interpreter
    for var in ("PYTHONHOME", "PYTHONPATH"):
        env.pop(var, None)
    return env


def _start(argv, prefix, origin):
    """Start ``argv`` with piped text stdout/stderr; a failure to start raises."""
    kwargs = {}
    if os.name == "nt":
        kwargs["creationflags"] = getattr(subprocess, "CREATE_NO_WINDOW", 0)
    else:
        kwargs["start_new_session"] = True  # cancel kills the whole process group
    try:
        return subprocess.Popen(
            argv,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            encoding="utf-8",
            errors="replace",
            env=_child_environment(),
            **kwargs,
        )
    except OSError as exc:
        raise QgsProcessingException(
            f"Could not start the oopgis command {prefix[0]!r} (from the {origin}): {exc}"
        ) from None


def _collect(proc, feedback):
    """Read ``proc``'s output to its end, killing it on cancel.

    Returns
    -------
    tuple
        ``(stdout lines, error lines of stderr, whether it was cancelled)``; the process
        has exited and its pipes are closed.
    """
    lines = queue.Queue()
    threads = [
        threading.Thread(target=_pump, args=(proc.stdout, "out", lines), daemon=True),
        threading.Thread(target=_pump, args=(proc.stderr, "err", lines), daemon=True),
    ]
    for t in threads:
        t.start()
    out, errors, open_streams, cancelled = [], [], 2, False
    while open_streams:
        if feedback is not None and feedback.isCanceled() and not cancelled:
            cancelled = True
            _kill(proc)
        try:
            tag, line = lines.get(timeout=0.1)
        except queue.Empty:
            continue
        if line is None:
            open_streams -= 1
        elif tag == "out":
            out.append(line)
        else:
            _stderr_line(line, feedback, errors)
    proc.wait()
    for t in threads:
        t.join(timeout=1)
    for stream in (proc.stdout, proc.stderr):
        stream.close()
    return out, errors, cancelled


def _kill(proc):
    """Kill the oopgis process (and, on POSIX, its process group: wrapper scripts)."""
    if os.name != "nt":
        try:
            os.killpg(proc.pid, signal.SIGKILL)
            return
        except OSError:
            pass
    try:
        proc.kill()
    except OSError:
        pass


def _stderr_line(line, feedback, errors):
    """Route one stderr line: progress to ``feedback``, errors to ``errors`` and the log."""
    text = line.strip()
    if not text:
        return
    if text.startswith("{"):
        try:
            record = json.loads(text)
        except ValueError:
            record = None
        if isinstance(record, dict) and "progress" in record:
            if feedback is not None:
                feedback.setProgress(100.0 * float(record["progress"]))
            return
    if text.startswith("oopgis: error:"):
        errors.append(text[len("oopgis: error:") :].strip())
    elif text.startswith("Traceback") or text.endswith("Error") or "Error:" in text:
        errors.append(text)
    if feedback is not None:
        if text.startswith("oopgis: error:"):
            feedback.reportError(text)
        else:
            feedback.pushInfo(text)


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
