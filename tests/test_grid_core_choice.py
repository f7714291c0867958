"""navfw.grid.core_choice: small one-off runs skip loading numba, with results identical to the
compiled cores'; big grids, benches and long scripts run compiled."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from navfw.grid import core_choice

RUN = """
import json, sys
import navfw
result = navfw.run(navfw.RunConfig(planner=navfw.PluginChoice({planner!r}),
                                   controller=navfw.PluginChoice("p"), case={case!r}))
d = result.to_dict()
print(json.dumps({{"numba": "numba" in sys.modules, "path": d["plan"]["path"],
                  "trajectory": d["trajectory"], "expanded": d["plan"]["stats"]["expanded"]}}))
"""


def _run(mode: str, planner: str, case: str) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("NAVFW_GRID_CORE", "NAVFW_PURE_PYTHON")}
    env["NAVFW_GRID_CORE"] = mode
    done = subprocess.run([sys.executable, "-c", RUN.format(planner=planner, case=case)],
                          capture_output=True, text=True, env=env, check=True)
    return json.loads(done.stdout.splitlines()[-1])


@pytest.mark.parametrize("planner,case", [("astar-online", "fine-a"), ("jps", "fine-c"),
                                          ("theta-star", "coarse-b")])
def test_a_small_run_skips_numba_and_matches_the_compiled_core(planner: str, case: str) -> None:
    auto, compiled = _run("auto", planner, case), _run("compiled", planner, case)
    assert not auto.pop("numba"), "a one-off hw0 run loaded numba"
    assert compiled.pop("numba")
    assert auto == compiled


def test_the_rule(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NAVFW_GRID_CORE", "auto")
    monkeypatch.delitem(sys.modules, "numba", raising=False)
    monkeypatch.setattr(core_choice, "_python_seconds", 0.0)
    assert not core_choice.wants_compiled(core_choice.SMALL_GRID_CELLS)
    assert core_choice.wants_compiled(core_choice.SMALL_GRID_CELLS + 1)
    assert core_choice.wants_compiled(None)           # size unknown (e.g. a kernel for OMPL)
    core_choice.timed_reference(lambda: None)
    monkeypatch.setattr(core_choice, "_python_seconds", core_choice.PYTHON_SECONDS)
    assert core_choice.wants_compiled(10), "a process that searched long in Python compiles"
    monkeypatch.setenv("NAVFW_GRID_CORE", "python")
    assert not core_choice.wants_compiled(10**9)
    monkeypatch.setenv("NAVFW_GRID_CORE", "compiled")
    assert core_choice.wants_compiled(4)


def test_a_bad_mode_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    from navfw.errors import BadInput

    monkeypatch.setenv("NAVFW_GRID_CORE", "fast")
    with pytest.raises(BadInput, match="NAVFW_GRID_CORE='fast': use auto, compiled or python"):
        core_choice.mode()


def test_the_bench_times_compiled_cores(monkeypatch: pytest.MonkeyPatch) -> None:
    from navfw.bench import execute

    monkeypatch.setenv("NAVFW_GRID_CORE", "auto")
    execute.compiled_grid_cores()
    assert os.environ["NAVFW_GRID_CORE"] == "compiled"
    monkeypatch.setenv("NAVFW_GRID_CORE", "python")
    execute.compiled_grid_cores()
    assert os.environ["NAVFW_GRID_CORE"] == "python"      # an explicit choice is kept
