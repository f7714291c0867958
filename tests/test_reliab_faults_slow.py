"""Long fault tests (a Dask cluster interrupted by Ctrl-C); marked slow: `.ci/run` runs them in
their own step (`python -m pytest -m slow`), the default suite skips them."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

pytest.importorskip("distributed")


@pytest.mark.slow
def test_ctrl_c_with_the_dask_executor_prints_no_worker_tracebacks(tmp_path):
    cfg = tmp_path / "e.toml"
    cfg.write_text('seeds = 500\n[budget]\nplanner_time = 1\nrun_timeout = 60\n'
                   '[[worlds]]\nname = "hw0"\nqueries = [{ cases = "all" }]\n'
                   '[[planners]]\nname = "theta-star"\n')
    out = tmp_path / "b"
    proc = subprocess.Popen([sys.executable, "-m", "navfw.cli", "bench", str(cfg), "--out", str(out),
                             "--executor", "dask", "-j", "2", "--no-plots"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, env={**os.environ, "MPLBACKEND": "Agg"})
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:          # wait until runs are being recorded
        if (out / "runs.jsonl").exists() and (out / "runs.jsonl").stat().st_size > 0:
            break
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGINT)           # a terminal's Ctrl-C reaches the whole group
    assert proc.wait(timeout=60) == 130
    err = [line for line in proc.stderr.read().splitlines() if not line.startswith("[")]
    assert err == ["navfw: interrupted"], err[:20]
