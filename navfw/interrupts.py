"""Ctrl-C held while native code that cannot take it runs, and delivered as soon as that code ends.

A KeyboardInterrupt raised inside an extension module's initialisation is not always an
exception like any other. Measured on this machine with a Ctrl-C sent at random moments of a
`navfw run` (1 run in 25-50 each):

- during `import ompl` it crosses nanobind's C++ module initialisation: `terminate called`,
  and the process aborts (exit -6);
- during `import numba` (which imports numpy.random's Cython modules) C code clears it as an
  ordinary error: it is lost, and the run plans on for its whole time limit.

`held_interrupts()` around such an import records SIGINT and SIGTERM (which navfw treats alike)
instead of raising, then restores the handlers and re-raises the recorded signal, so it reaches
whatever handler was installed (the CLI's KeyboardInterrupt, a planner's stop flag) at once.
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
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        if arrived:
            signal.raise_signal(arrived[0])      # to the handler that is back in place


def import_held(name: str) -> ModuleType:
    """`importlib.import_module(name)` with Ctrl-C held until the import has finished."""
    with held_interrupts():
        return importlib.import_module(name)
