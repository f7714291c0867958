"""Sampling planners' default budgets count iterations, so a default run is reproducible from its
seed: the time limit is only a safety cap (docs/planners.md#reproducibility)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import navfw
from navfw import registry
from navfw.ompl.control_planner import ControlPlanner
from navfw.ompl.planner import OmplPlanner
from navfw.worlds.hw0 import Hw0World
from tests.cli_helpers import ROOT


def _sampling_planners() -> dict[str, type]:
    return {n: cls for n in registry.names("planner")
            if issubclass(cls := registry.load("planner", n), (OmplPlanner, ControlPlanner))}


def test_every_named_sampling_planner_stops_on_iterations_by_default():
    planners = _sampling_planners()
    assert {"rrtstar", "prm", "fmt", "kpiece1", "control-rrt", "control-sst"} <= set(planners)
    for name, cls in planners.items():
        params = cls().params
        if name == "ompl":      # any class by name: one iteration costs 10 us to 1 ms
            assert params.iterations is None and params.time_limit == 1.0
            continue
        assert params.iterations is not None and params.iterations >= 1000, name
        # The cap sits well above what the count takes at the slowest rate measured.
        assert params.time_limit >= 10.0, name


def _default_plans(names: list[str]) -> dict:
    world = navfw.create("world", "hw0")
    case = Hw0World.cases["fine-a"]
    out = {}
    for name in names:
        # The default budget, without the safety cap: on a loaded test machine a 10 s cap can
        # end a 1 s plan (that run says stopped_by time_limit and is the one not reproducible).
        plan = navfw.create("planner", name, time_limit=1e6).plan(world, case.start, case.goal, seed=4)
        out[name] = {"path": [v.hex() for v in plan.path.ravel().tolist()],
                     "stopped_by": plan.stats.extra["stopped_by"], "iterations": plan.stats.iterations}
    return out


_THERE = """
import json, sys
from tests.test_ompl_default_budgets import _default_plans
print(json.dumps(_default_plans(sys.argv[1:])))
"""


@pytest.mark.slow
def test_a_default_run_gives_the_same_path_in_another_process():
    names = ["rrtstar", "prm"]
    here = _default_plans(names)
    done = subprocess.run([sys.executable, "-c", _THERE, *names], capture_output=True, text=True,
                          timeout=300, check=True, cwd=ROOT, env={**os.environ, "MPLBACKEND": "Agg"})
    assert json.loads(done.stdout) == here
    assert here["rrtstar"]["stopped_by"] == "iterations" and here["rrtstar"]["iterations"] == 1000
    assert here["prm"]["stopped_by"] == "iterations"
