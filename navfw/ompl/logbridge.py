"""OMPL's log (written to a private file) forwarded to the `navfw.ompl` Python logger."""

from __future__ import annotations

import atexit
import logging
import os
import re
import tempfile
from typing import Any

log = logging.getLogger("navfw.ompl")

#: OMPL's levels one step down: its warnings (e.g. "may slightly touch an invalid region")
#: are progress notes for a navfw user, shown with -v; its info and debug with --debug.
_LEVELS = {"Error": logging.INFO, "Warning": logging.INFO, "Info": logging.DEBUG,
           "Debug": logging.DEBUG, "DevMsg1": logging.DEBUG, "DevMsg2": logging.DEBUG}
_RECORD = re.compile(r"^(Error|Warning|Info|Debug|DevMsg1|DevMsg2):\s*(.*)$")
#: Messages navfw accounts for itself (see seed_rng); logged at DEBUG instead.
_EXPECTED = ("Random number generation already started",)


class _LogBridge:
    """OMPL writes its log to a private file (its OutputHandler cannot be subclassed in
    Python); `drain` forwards new records to the `navfw.ompl` logger after each call."""

    def __init__(self, ou: Any) -> None:
        self.ou = ou
        self.pid = os.getpid()
        fd, path = tempfile.mkstemp(prefix="navfw-ompl-", suffix=".log")
        self.reader = os.fdopen(fd, "r", errors="replace")
        self.handler = ou.OutputHandlerFile(path)
        ou.useOutputHandler(self.handler)
        os.unlink(path)   # both ends stay open; nothing is left behind, even after a crash
        self.sync_level()

    def sync_level(self) -> None:
        """Let OMPL produce only what the navfw.ompl logger would show."""
        level = log.getEffectiveLevel()
        ou = self.ou
        self.ou.setLogLevel(ou.LOG_DEBUG if level <= logging.DEBUG else ou.LOG_WARN
                            if level <= logging.INFO else ou.LOG_NONE)

    def drain(self) -> None:
        try:
            text = self.reader.read()
        except (OSError, ValueError):
            return
        level, lines = None, []
        for line in text.splitlines():
            m = _RECORD.match(line)
            if m:
                self._emit(level, lines)
                level, lines = _LEVELS[m.group(1)], [m.group(2)]
            elif line.strip() and lines:
                lines.append(line.strip())
        self._emit(level, lines)

    @staticmethod
    def _emit(level: int | None, lines: list[str]) -> None:
        if level is None or not lines:
            return
        message = " ".join(lines)
        if any(e in message for e in _EXPECTED):
            level = logging.DEBUG
        log.log(level, "%s", message)

    def close(self) -> None:
        """Give OMPL back a handler of its own and free ours (no nanobind leak at exit)."""
        if os.getpid() != self.pid:
            return
        try:
            self.ou.noOutputHandler()
        except Exception:  # interpreter shutting down
            pass
        self.handler = None
        self.reader.close()


_BRIDGE: list[_LogBridge] = []


def install(ou: Any) -> None:
    """Route OMPL's output through a bridge for this process (a forked worker gets its own)."""
    if _BRIDGE and _BRIDGE[0].pid == os.getpid():
        _BRIDGE[0].sync_level()
        return
    if not _BRIDGE:
        atexit.register(_close_bridge)
    _BRIDGE[:] = [_LogBridge(ou)]   # a forked worker gets its own file


def _close_bridge() -> None:
    for bridge in _BRIDGE:
        bridge.drain()
        bridge.close()
    _BRIDGE.clear()
    _silence_leak_report()


def _silence_leak_report() -> None:
    """nanobind reports, at interpreter exit, Python objects C++ still holds. navfw drops all
    of its references after each plan, but some OMPL planners keep internal C++ reference
    cycles (BIT* after a trivial solve, for one) that pin a navfw motion validator. Only
    then, stderr is closed for the last moments of the interpreter so the report does not
    reach the user's console; NAVFW_SHOW_LEAKS=1 keeps it."""
    import gc

    from navfw.ompl.liveness import live_callbacks

    gc.collect()
    if live_callbacks() <= 0 or os.environ.get("NAVFW_SHOW_LEAKS"):
        return
    log.debug("OMPL still holds %d navfw callback(s); hiding nanobind's leak report at exit",
              live_callbacks())
    try:
        import sys

        sys.stderr.flush()
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 2)
        os.close(devnull)
    except OSError:
        pass


def forward_log() -> None:
    """Forward what OMPL logged since the last call to Python logging."""
    if _BRIDGE:
        _BRIDGE[0].drain()
        _BRIDGE[0].sync_level()
