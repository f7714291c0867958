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
