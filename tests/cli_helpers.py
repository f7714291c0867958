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
