"""Ctrl-C held while native code that cannot take it runs, and delivered as soon as that code ends.

A KeyboardInterrupt raised inside an extension module's initialisation is not always an
exception like any other. Measured on this machine with a Ctrl-C sent at random moments of a
`navfw run` (1 run in 25-50 each):

- during `import ompl` it crosses nanobind's C++ module initialisation: `terminate called`,
  and the process aborts (exit -6);
- during `import numba` (which imports numpy.random's Cython modules) C code clears it as an
  ordinary error: it is lost, and the run plans on for its whole time limit.

- inside a ctypes callback (llvmlite's, while numba loads a cached kernel) Python prints
  "Exception ignored on calling ctypes callback function" and drops it.

`held_interrupts()` around such an import records SIGINT and SIGTERM (which navfw treats alike)
instead of raising, then restores the handlers and re-raises the recorded signal, so it reaches
whatever handler was installed (the CLI's KeyboardInterrupt, a planner's stop flag) at once.
The CLI's handler (`install`) also remembers every interrupt it raised, so one that native code
swallowed anyway is raised again at the next checkpoint (`raise_if_pending`: before and after
the plan, every simulation leg, the start of an OMPL solve, and when the command returns).
"""

from __future__ import annotations

import contextlib
import importlib
import signal
import threading
from collections.abc import Iterator
from types import ModuleType

_HELD = (signal.SIGINT, signal.SIGTERM)
_holding = False
_pending = False        # an interrupt the CLI's handler raised (it ends the command)


def install() -> dict[int, object] | None:
    """Make SIGINT and SIGTERM raise KeyboardInterrupt and be remembered (see the module
    docstring): `kill PID` then cleans up (children, temporary files) and exits 130 exactly as
    Ctrl-C does. Returns the previous handlers for `restore`, None off the main thread."""
    if threading.current_thread() is not threading.main_thread():
        return None
    with _blocked():
        return {signum: signal.signal(signum, _interrupt) for signum in _HELD}


def restore(previous: dict[int, object] | None) -> None:
    """Put back the handlers `install` replaced, the command over (its interrupt forgotten, for
    a process that runs another command, as tests do)."""
    global _pending
    with _blocked():
        for signum, handler in (previous or {}).items():
            signal.signal(signum, handler)
    _pending = False


def _interrupt(signum: int, frame: object) -> None:
    global _pending
    _pending = True
    raise KeyboardInterrupt


def pending() -> bool:
    """Whether an interrupt arrived (under `install`) that may not have been acted on yet."""
    return _pending


def raise_if_pending() -> None:
    """Raise KeyboardInterrupt again for an interrupt that native code swallowed."""
    if _pending:
        raise KeyboardInterrupt


@contextlib.contextmanager
def held_interrupts() -> Iterator[None]:
    """Run the body with SIGINT/SIGTERM recorded, and deliver a recorded one when it ends.

    Off the main thread (where Python cannot install handlers), inside another hold, and for a
    signal that is ignored (a bench worker's SIGINT), the body runs as it is.
    """
    global _holding
    if _holding or threading.current_thread() is not threading.main_thread():
        yield
        return
    arrived: list[int] = []

    def record(signum: int, frame: object) -> None:
        arrived.append(signum)

    previous = {}
    with _blocked():
        for signum in _HELD:
            handler = signal.getsignal(signum)
            if handler is signal.SIG_IGN or handler is None:
                continue
            previous[signum] = signal.signal(signum, record)
    _holding = True
    try:
        yield
    finally:
        _holding = False
        with _blocked():
            for signum, handler in previous.items():
                signal.signal(signum, handler)
        if arrived:
            signal.raise_signal(arrived[0])      # to the handler that is back in place


@contextlib.contextmanager
def _blocked() -> Iterator[None]:
    """SIGINT and SIGTERM blocked while handlers are swapped, so that none arrives with one
    handler swapped and the other not (a blocked signal is delivered when the block ends)."""
    before = signal.pthread_sigmask(signal.SIG_BLOCK, _HELD)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, before)


def import_held(name: str) -> ModuleType:
    """`importlib.import_module(name)` with Ctrl-C held until the import has finished."""
    with held_interrupts():
        return importlib.import_module(name)
