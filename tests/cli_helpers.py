"""Run the navfw CLI in a subprocess, as a user would."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def navfw(*args: str, cwd: str | Path | None = None, env: dict | None = None,
          timeout: float = 120) -> subprocess.CompletedProcess:
    """`navfw ARGS...` with the interpreter running the tests; returns the finished process."""
    full_env = {**os.environ, "MPLBACKEND": "Agg", **(env or {})}
    return subprocess.run([sys.executable, "-m", "navfw.cli", *args], cwd=cwd, env=full_env,
                          capture_output=True, text=True, timeout=timeout)


def wait_until_planning(proc: subprocess.Popen, library: str = "libompl", settle: float = 1.0,
                        timeout: float = 120) -> None:
    """Wait until `proc` has loaded `library` (its planner is about to plan), then `settle` s:
    a signal sent on a fixed sleep can land in the imports when the machine is loaded."""
    import time

    maps = Path(f"/proc/{proc.pid}/maps")
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            if library in maps.read_text():
                break
        except OSError:
            break
        time.sleep(0.05)
    time.sleep(settle)


def interrupt_while_planning(proc: subprocess.Popen) -> tuple[int, str, float]:
    """Ctrl-C `proc` once it plans (wait_until_planning); returns its exit code, its stderr and
    the seconds it took to stop after the signal."""
    import signal
    import time

    wait_until_planning(proc)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    return proc.returncode, err, time.perf_counter() - sent


#: How an interrupted navfw ends: exit 130 (a shell's status for a Ctrl-C). Killed by the SIGINT
#: itself (-2), an abort (-6), a hang or a traceback is a failure (tests/test_reliab_interrupts.py).
INTERRUPTED = (130,)
