"""navfw run's picture drawn by a forked worker (navfw/viz/plot_worker.py): the same file as
drawn in process, the child's failures redrawn here, no child left behind."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

# Run in a fresh interpreter (a single-threaded parent, matplotlib not imported: where a
# worker forks). The drawing is replaced by one that records which process drew what, and the
# warm-up by nothing, so the test measures the protocol and not matplotlib.
SCRIPT = r"""
import json, os, sys
from pathlib import Path
from navfw.viz import plot_worker

parent = os.getpid()
out = Path(sys.argv[1])

def fake_draw(data, path, pictures=None):
    if data.get("fail_in_child") and os.getpid() != parent:
        raise RuntimeError("the child cannot draw this")
    if data.get("fail_everywhere"):
        raise ValueError("nobody can draw this")
    Path(path).write_text(json.dumps({"pid": os.getpid(), "data": data, "pictures": pictures}))

plot_worker.draw_here = fake_draw
plot_worker._warm_up = lambda: None
report = {"parent": parent}

worker = plot_worker.PlotWorker.start()
report["forked"] = worker.forked
worker.draw({"run": 1}, out / "a.txt", {"view": "whole"})
report["alive_after_draw"] = worker.forked

worker = plot_worker.PlotWorker.start()
worker.draw({"run": 2, "fail_in_child": True}, out / "b.txt")

worker = plot_worker.PlotWorker.start()
try:
    worker.draw({"fail_everywhere": True}, out / "c.txt")
except ValueError as exc:
    report["error"] = str(exc)

worker = plot_worker.PlotWorker.start()
pid = worker.pid
worker.close()                                   # no job: the child is ended at once
try:
    os.waitpid(pid, os.WNOHANG)
    report["reaped"] = False
except ChildProcessError:
    report["reaped"] = True

os.environ["NAVFW_PLOT_WORKER"] = "0"
report["disabled_forks"] = plot_worker.PlotWorker.start().forked
print(json.dumps(report))
"""


def test_worker_draws_in_the_child_and_falls_back_here(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k != "NAVFW_PLOT_WORKER"}
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path)], capture_output=True,
                          text=True, env=env, timeout=60)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["forked"] and not report["alive_after_draw"]
    a = json.loads((tmp_path / "a.txt").read_text())
    assert a["pid"] != report["parent"] and a["data"] == {"run": 1} and a["pictures"] == {"view": "whole"}
    b = json.loads((tmp_path / "b.txt").read_text())
    assert b["pid"] == report["parent"]              # the child failed: drawn again here
    assert report["error"] == "nobody can draw this"  # the in-process error is the one raised
    assert not (tmp_path / "c.txt").exists()
    assert report["reaped"] and report["disabled_forks"] is False


def test_worker_is_not_forked_where_matplotlib_is_loaded_or_threads_run() -> None:
    from navfw.viz import plot_worker

    import matplotlib  # noqa: F401   (the test session has it, or has it now)

    assert not plot_worker.usable()
    worker = plot_worker.PlotWorker.start()
    assert not worker.forked
    worker.close()                                   # nothing to reap: a no-op


@pytest.mark.slow
def test_headline_picture_is_the_same_file_with_and_without_the_worker(tmp_path: Path) -> None:
    pictures = []
    for worker in ("1", "0"):
        env = dict(os.environ, NAVFW_PLOT_WORKER=worker)
        out = tmp_path / f"worker-{worker}"
        subprocess.run([str(Path(sys.executable).parent / "navfw"), "run", "--planner", "astar-online",
                        "--controller", "p", "--world", "hw0", "--out", str(out)],
                       check=True, capture_output=True, env=env, timeout=120)
        pictures.append((out / "plot.png").read_bytes())
    assert pictures[0] == pictures[1] and len(pictures[0]) > 10_000
