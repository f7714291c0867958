"""A bench (or a run) with a geometric OMPL planner exits without nanobind's leak report.

The bench's parent froze its heap (gc.freeze) before forking its runs and never thawed it, so
the interpreter's last collection skipped OMPL's module objects and nanobind reported them
("leaked 2 instances": Cost, PlannerDataEdge) on every bench's stderr. NAVFW_SHOW_LEAKS=1 keeps
any report visible, so these tests see a real leak rather than the run-side hiding of one."""

from __future__ import annotations

import subprocess
import sys

import pytest

from tests.cli_helpers import navfw

pytest.importorskip("ompl")

SHOW = {"NAVFW_SHOW_LEAKS": "1"}


@pytest.mark.slow
def test_a_small_rrtconnect_bench_prints_no_leak_report(tmp_path):
    bench = tmp_path / "small.toml"
    bench.write_text('name = "small"\nseeds = 2\n[[worlds]]\nname = "hw0"\n'
                     'queries = [{ cases = ["coarse-a", "coarse-b"] }]\n'
                     '[[planners]]\nname = "rrtconnect"\nparams = { iterations = 2000 }\n')
    done = navfw("bench", str(bench), "--out", str(tmp_path / "out"), env=SHOW, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "nanobind" not in done.stderr and "leaked" not in done.stderr, done.stderr


def test_an_rrtconnect_run_prints_no_leak_report():
    done = navfw("run", "--planner", "rrtconnect", "--no-save", env=SHOW)
    assert done.returncode == 0, done.stderr
    assert "nanobind" not in done.stderr and "leaked" not in done.stderr, done.stderr


def test_a_frozen_heap_left_frozen_is_what_leaks():
    # the mechanism, so the bench test above cannot pass for an unrelated reason
    code = "import gc; from ompl import base; gc.freeze(){}"
    frozen = subprocess.run([sys.executable, "-c", code.format("")], capture_output=True, text=True,
                            timeout=120)
    thawed = subprocess.run([sys.executable, "-c", code.format(
        "; from navfw.bench.supervise import thaw_heap; thaw_heap()")], capture_output=True,
        text=True, timeout=120)
    assert "nanobind: leaked" in frozen.stderr
    assert "nanobind" not in thawed.stderr, thawed.stderr
