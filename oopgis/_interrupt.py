"""Ctrl-C at safe points: an interrupt never lands inside a compiled call.

A compiled (numba) kernel cannot be stopped half-way, and a ``KeyboardInterrupt`` raised while
one is in flight (its Python callbacks run the signal handler) leaves numba's dispatcher with a
result *and* an exception: a ``SystemError`` and a long traceback instead of a clean stop.
:func:`handling` installs a SIGINT handler that, inside a :func:`deferred` section (a
realization, a trial, a replication), only records the interrupt; the section's exit then
raises ``KeyboardInterrupt`` at a safe point. Outside deferred sections it raises at once, as
Python does.

The ``oopgis`` command installs the handler for the duration of a command; library users keep
Python's behaviour unless they opt in with :func:`handling`. Entering and leaving a
:func:`deferred` section costs well under a microsecond (``tests/test_interrupts.py`` bounds
it), so sections wrap whole realizations rather than every kernel call.

While the handler is installed, numba compiling a kernel counts as a deferred section too,
and the compiler's steps are safe points: Ctrl-C during a first run's compilation stops at the
next step, not after it. A ``KeyboardInterrupt`` that some C code could not pass on (raised in a
finaliser or a C callback, and reported as "ignored") is delivered again instead of being lost.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Iterator
from types import FrameType, TracebackType
from typing import Any

__all__ = [
    "caused_by_interrupt",
    "command_finished",
    "deferred",
    "guard_command_start",
    "handling",
    "interrupting",
    "is_handling",
    "sigint_blocked",
    "stop_workers",
]

#: The main thread, the only one Python runs signal handlers in.
_MAIN = threading.main_thread().ident
_get_ident = threading.get_ident

#: numba events whose start and end are safe points of a compilation; ``numba:compile`` also
#: counts as a deferred section.
_COMPILE_EVENTS = ("numba:compile", "numba:run_pass")


class _State:
    """What the handler knows: section depth, a recorded interrupt, interrupts since the first."""

    __slots__ = ("active", "count", "depth", "exit_code", "exit_message", "pending", "raised")

    def __init__(self) -> None:
        self.depth = 0  # deferred sections open in the main thread
        self.pending = False  # an interrupt recorded inside a section, not yet raised
        self.raised = False  # a KeyboardInterrupt of ours is on its way out
        self.count = 0  # SIGINTs since the first one not yet handled
        self.active = False  # our handler is installed
        self.exit_message: str | None = None
        self.exit_code = 130


_STATE = _State()


class _Deferred:
    """The re-entrant section of :func:`deferred` (one shared instance: no allocation)."""

    __slots__ = ()

    def __enter__(self) -> None:
        if _get_ident() == _MAIN:
            _STATE.depth += 1

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if _get_ident() != _MAIN:
            return
        state = _STATE
        state.depth -= 1
        if state.depth == 0 and state.pending:
            state.pending = False
            state.raised = True
            if exc_type is not None and issubclass(exc_type, KeyboardInterrupt):
                return  # already on its way out
            raise KeyboardInterrupt


_SECTION = _Deferred()


def deferred() -> _Deferred:
    """Return a section in which Ctrl-C is recorded, and raised only when the section ends.

    Wrap whole units of compiled work (a realization, a trial, a replication): the unit runs to
    its end and the ``KeyboardInterrupt`` is raised as the outermost section exits. Sections
    nest and count only in the main thread. Without :func:`handling` they change nothing:
    Python's own handler raises wherever the interrupt lands. A section must not span a
    ``yield``.

    Returns
    -------
    context manager
        Use as ``with deferred(): ...``.

    Examples
    --------
    >>> with deferred():
    ...     pass  # compiled kernels here are never interrupted half-way
    """
    return _SECTION


def is_handling() -> bool:
    """Whether the deferring handler of :func:`handling` is installed."""
    return _STATE.active


def interrupting() -> bool:
    """Whether an interrupt is on its way out (recorded or raised, under :func:`handling`)."""
    return _STATE.active and (_STATE.pending or _STATE.raised)


def _handler(signum: int, frame: FrameType | None) -> None:
    """Record or raise an interrupt (the SIGINT handler of :func:`handling`)."""
    if _in_hook(frame):
        _redeliver_soon()  # raised here it would be lost: once the hook has returned
        return
    if "finished" in _GUARD:  # the command is done, the process ends: nothing to stop
        return
    state = _STATE
    if state.pending or state.raised:
        state.count += 1
        if state.count >= 3 and state.exit_message is not None:
            _exit_now(state.exit_message, state.exit_code)  # asked three times: stop at once
        return  # the first one is being handled: cleanup runs undisturbed
    state.count = 1
    if state.depth > 0:
        state.pending = True
        return
    state.raised = True
    raise KeyboardInterrupt


def _exit_now(message: str, code: int) -> None:
    """Write ``message`` and end the process at once (no cleanup, no traceback)."""
    with contextlib.suppress(OSError):
        os.write(2, (message + "\n").encode())
    os._exit(code)


def _checkpoint() -> None:
    """Raise a recorded interrupt now (a numba compilation step: a safe point)."""
    state = _STATE
    if state.pending and state.active and _get_ident() == _MAIN:
        state.pending = False
        state.raised = True
        raise KeyboardInterrupt


def _compile_listener() -> Any:
    """Return a numba event listener: compiling is deferred, its steps are safe points."""
    from numba.core import event

    class Listener(event.Listener):
        def on_start(self, ev: Any) -> None:
            if ev.kind == "numba:compile" and _get_ident() == _MAIN:
                _STATE.depth += 1
            _checkpoint()

        def on_end(self, ev: Any) -> None:
            if ev.kind == "numba:compile" and _get_ident() == _MAIN:
                _STATE.depth -= 1
            _checkpoint()

    return Listener()


def _unraisable(unraisable: Any) -> None:
    """Send again an interrupt C code dropped (the ``sys.unraisablehook`` of :func:`handling`)."""
    if isinstance(unraisable.exc_value, KeyboardInterrupt) and _STATE.active:
        _STATE.raised = False  # it went nowhere
        _redeliver_soon()
        return
    _PREVIOUS_HOOK[-1](unraisable)


def _redeliver_soon() -> None:
    """SIGINT to the main thread again in a moment (from another thread, after the hook)."""

    def send() -> None:
        import time

        time.sleep(0.02)
        if _STATE.active:
            signal.pthread_kill(_MAIN, signal.SIGINT)  # type: ignore[arg-type]

    if hasattr(signal, "pthread_kill"):
        threading.Thread(target=send, name="oopgis-interrupt", daemon=True).start()


def _in_hook(frame: FrameType | None) -> bool:
    """Whether ``frame`` runs inside :func:`_unraisable` (a handler raising there is lost)."""
    for _ in range(64):
        if frame is None:
            return False
        if frame.f_code is _unraisable.__code__:
            return True
        frame = frame.f_back
    return False


#: The unraisable hooks :func:`handling` replaced (the last one is called for other errors).
_PREVIOUS_HOOK: list[Any] = []
#: The numba listener of each active :func:`handling` block (``None``: not watching yet).
_LISTENERS: list[Any] = []


@contextlib.contextmanager
def handling(*, exit_message: str | None = None, exit_code: int = 130) -> Iterator[None]:
    """Install the deferring SIGINT handler for the duration of the block.

    Inside :func:`deferred` sections an interrupt is recorded and raised as the outermost
    section exits; elsewhere it raises ``KeyboardInterrupt`` at once. Once an interrupt is on
    its way (recorded or raised), further ones are only counted, so cleanup is not disturbed;
    with ``exit_message``, the third ends the process at once with that line on stderr and
    ``exit_code``. The previous handler (and ``sys.unraisablehook``) is restored at the end.

    Nothing is installed outside the main thread, or when SIGINT is ignored (a background
    job started so keeps ignoring it).

    Parameters
    ----------
    exit_message : str, optional
        The line written when a third interrupt ends the process.
    exit_code : int
        The exit code then.

    Yields
    ------
    None
    """
    if _get_ident() != _MAIN or _STATE.active:
        yield
        return
    previous = signal.getsignal(signal.SIGINT)
    if previous is signal.SIG_IGN or previous is None:  # ignored, or a handler set from C
        yield
        return
    hook = sys.unraisablehook
    state = _STATE
    state.pending = state.raised = False
    state.count = 0
    state.exit_message, state.exit_code = exit_message, exit_code
    state.active = True
    _LISTENERS.append(None)
    if "numba" in sys.modules:  # compiling is deferred too (numba loaded already: no import)
        watch_compiling()
    signal.signal(signal.SIGINT, _handler)
    _PREVIOUS_HOOK.append(hook)
    sys.unraisablehook = _unraisable
    try:
        yield
    finally:
        if previous is _exit_handler and "finished" in _GUARD:
            previous = signal.SIG_IGN  # the command is done: a late Ctrl-C changes nothing
        signal.signal(signal.SIGINT, previous)
        sys.unraisablehook = hook
        _PREVIOUS_HOOK.pop()
        state.active = False
        state.pending = state.raised = False
        state.count = 0
        state.exit_message = None
        listener = _LISTENERS.pop()
        if listener is not None:
            from numba.core import event

            for kind in _COMPILE_EVENTS:
                with contextlib.suppress(ValueError):
                    event.unregister(kind, listener)


def watch_compiling() -> None:
    """Make numba's compilation steps safe points of the active :func:`handling` block.

    :func:`handling` does so itself when numba is loaded already; a command that imports
    numba later (``import oopgis`` does not) calls this first, so that Ctrl-C during its first
    compilation stops at the next step instead of waiting for the whole kernel. Outside a
    block, or once done, it does nothing.
    """
    if not _STATE.active or not _LISTENERS or _LISTENERS[-1] is not None:
        return
    from numba.core import event

    listener = _compile_listener()
    for kind in _COMPILE_EVENTS:
        event.register(kind, listener)
    _LISTENERS[-1] = listener


def caused_by_interrupt(exc: BaseException) -> bool:
    """Whether ``exc`` was caused by a ``KeyboardInterrupt`` (in its cause or context chain).

    A compiled call interrupted from a Python callback surfaces as a ``SystemError`` whose
    cause is the interrupt: such an error is an interruption, not a failure.

    Parameters
    ----------
    exc : BaseException
        The exception.

    Returns
    -------
    bool
    """
    seen: set[int] = set()
    e: BaseException | None = exc
    while e is not None and id(e) not in seen:
        if isinstance(e, KeyboardInterrupt):
            return True
        seen.add(id(e))
        e = e.__cause__ or e.__context__
    return False


@contextlib.contextmanager
def sigint_blocked() -> Iterator[None]:
    """Block SIGINT in this thread for the block (POSIX; elsewhere a no-op).

    Processes started inside the block inherit the blocked signal: worker processes so
    started never see the terminal's Ctrl-C, not even while they import (the parent decides
    and stops them). An interrupt arriving meanwhile is delivered when the block ends (or
    to another thread of this process), not lost.

    Yields
    ------
    None
    """
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def stop_workers(pool: Any) -> None:
    """Stop the worker processes of a ``concurrent.futures`` process pool at once.

    After an interrupt, work in flight would be thrown away: waiting for it (``shutdown``
    waits for running tasks) only delays the stop. The pool is broken afterwards; shut it down.
    For pools whose workers write nothing the parent needs.

    Parameters
    ----------
    pool : concurrent.futures.ProcessPoolExecutor
        The pool (anything else: nothing happens).
    """
    terminate = getattr(pool, "terminate_workers", None)  # Python >= 3.14
    if terminate is not None:
        with contextlib.suppress(Exception):
            terminate()
        return
    for proc in list((getattr(pool, "_processes", None) or {}).values()):
        with contextlib.suppress(Exception):
            proc.terminate()


# -- the command's start ---------------------------------------------------------------------------

_GUARD: dict[str, Any] = {}


def _exit_handler(signum: int, frame: FrameType | None) -> None:
    """Ctrl-C before the command runs (while it imports): stop quietly."""
    _exit_now(_GUARD.get("message", "interrupted"), _GUARD.get("code", 130))


def _is_command(name: str) -> bool:
    """Whether this process is the ``name`` command (its script, or ``python -m name``)."""
    script = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else ""
    if script in (name, f"{name}.exe", f"{name}-script.py"):
        return True
    args = iter(list(getattr(sys, "orig_argv", ()))[1:])
    for arg in args:
        if arg in ("-X", "-W"):
            next(args, None)  # the option's value
        elif arg == "-m":
            return next(args, None) == name
        elif arg == f"-m{name}":
            return True
        elif arg == "-c" or not arg.startswith("-"):
            return False  # a command or a script, not the module
    return False


def guard_command_start(name: str, *, message: str, code: int = 130) -> bool:
    """When this process is the ``name`` command, make Ctrl-C before its run a quiet exit.

    Called first thing by the package: an interrupt while the command imports its modules
    (seconds) writes ``message`` and exits with ``code`` instead of a traceback. The
    command's own :func:`handling` takes over while it runs, and :func:`command_finished`
    ends it. Nothing changes in any other process (library users), in other threads, or when
    SIGINT is ignored.

    Parameters
    ----------
    name : str
        The command's name (its console script, or ``python -m name``).
    message : str
        The line written on stderr.
    code : int
        The exit code.

    Returns
    -------
    bool
        Whether the guard was installed.
    """
    if _GUARD or _get_ident() != _MAIN or not _is_command(name):
        return False
    previous = signal.getsignal(signal.SIGINT)
    if previous is not signal.default_int_handler:
        return False  # ignored, or someone else's handler: leave it
    _GUARD.update(message=message, code=code)
    signal.signal(signal.SIGINT, _exit_handler)
    return True


def command_finished() -> None:
    """Say that the command guarded by :func:`guard_command_start` has finished.

    Its exit code and outputs are final: a Ctrl-C from then on (the interpreter shutting
    down) is ignored, rather than killing the process or printing a second line. Nothing
    happens in a process without the guard.
    """
    if _GUARD:
        _GUARD["finished"] = True
