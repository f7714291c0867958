"""PRM and PRM* never hang (whatever the goal), stop on Ctrl-C, and reproduce from their seed
on an iterations or milestones budget (navfw.ompl.roadmap drives them without a helper thread)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys

import pytest

from tests.cli_helpers import INTERRUPTED, interrupt_while_planning

pytest.importorskip("ompl")

import navfw  # noqa: E402
from navfw.worlds.hw0 import Hw0World  # noqa: E402

ENV = {**os.environ, "MPLBACKEND": "Agg"}


def _sigint_default() -> None:
    """A background job of a non-interactive shell starts with SIGINT ignored: undo that."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _navfw(*args: str, timeout: float) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "navfw.cli", *args], capture_output=True,
                          text=True, timeout=timeout, env=ENV, preexec_fn=_sigint_default)


@pytest.mark.parametrize("name, space", [("prm", "se2"),
                                         pytest.param("prmstar", "se2", marks=pytest.mark.slow),
                                         pytest.param("prm", "reeds-shepp", marks=pytest.mark.slow)])
def test_the_16_state_goal_reproduction_finishes(name, space, tmp_path):
    # Issue 20's reproduction: the goal has no heading, so it is 16 goal states; before the
    # roadmap driver PRM's helper thread deadlocked with the main thread here, 4 runs of 4.
    extra = ["--set", "planner.turning_radius=0.5"] if space == "reeds-shepp" else []
    done = _navfw("run", "--world", "hw0", "--case", "fine-a", "--planner", name,
                  "--set", f"planner.space={space}", *extra, "--mode", "plan", "--seed", "0",
                  "--out", str(tmp_path / "o"), timeout=120)
    assert done.returncode in (0, 1), done.stderr[-400:]
    stats = json.loads((tmp_path / "o" / "result.json").read_text())["plan"]["stats"]
    # The default budget counts iterations; under load the 1 s safety cap may end it first.
    assert stats["stopped_by"] in ("iterations", "time_limit") and stats["space"] == space


@pytest.mark.slow
def test_ctrl_c_stops_prm_on_a_16_state_goal(tmp_path):
    proc = subprocess.Popen([sys.executable, "-m", "navfw.cli", "run", "--world", "hw0",
                             "--case", "fine-a", "--planner", "prm", "--set", "planner.space=se2",
                             "--set", "planner.time_limit=60", "--set", "planner.iterations=none", "--mode", "plan",
                             "--out", str(tmp_path / "o")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV,
                            preexec_fn=_sigint_default)
    code, err, waited = interrupt_while_planning(proc)    # once the roadmap is growing
    assert code in INTERRUPTED, err[-300:]
    assert "terminate called" not in err and "Traceback" not in err
    assert waited < 3.0, f"took {waited:.2f} s to stop"


def _roadmap_plan(name: str, seed: int, **budget) -> dict:
    world = navfw.create("world", "hw0")
    case = Hw0World.cases["fine-a"]
    plan = navfw.create("planner", name, time_limit=1e6, **budget).plan(
        world, case.start, case.goal, seed=seed)
    return {"path": [v.hex() for v in plan.path.ravel().tolist()], "cost": plan.cost,
            "stopped_by": plan.stats.extra["stopped_by"], "graph": plan.stats.graph_states,
            "curve": [c for _, c in plan.stats.cost_curve], "iterations": plan.stats.iterations}


_REPRO = """
import json, sys
from tests.test_ompl_roadmap import _roadmap_plan
print(json.dumps(_roadmap_plan(sys.argv[1], int(sys.argv[2]), **json.loads(sys.argv[3]))))
"""


@pytest.mark.parametrize("name, budget", [("prm", {"iterations": 400}),
                                          ("prmstar", {"milestones": 250})])
def test_same_seed_same_roadmap_plan_in_another_process(name, budget):
    here = _roadmap_plan(name, 5, **budget)
    done = subprocess.run([sys.executable, "-c", _REPRO, name, "5", json.dumps(budget)],
                          capture_output=True, text=True, timeout=120, check=True, env=ENV)
    there = json.loads(done.stdout)
    assert here == there
    assert here["stopped_by"] == next(iter(budget))
    assert here["curve"] and here["curve"][-1] == pytest.approx(here["cost"], rel=1e-9)
    assert _roadmap_plan(name, 6, **budget)["path"] != here["path"]


def test_milestone_budget_bounds_the_roadmap():
    plan = _roadmap_plan("prm", 1, milestones=120)
    assert plan["stopped_by"] == "milestones" and 120 <= plan["graph"] <= 125
