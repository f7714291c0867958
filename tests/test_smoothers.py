"""Smoother plugins: shorter paths that stay free for the footprint, the same for the same seed,
the planner's path kept (and why) when a smoothed one collides or turns too tightly; chosen per
run and per bench entry."""

from __future__ import annotations

import json

import numpy as np
import pytest

from navfw import errors, registry
from navfw.bench import config
from navfw.footprint import Disc
from navfw.interfaces import Smoother
from navfw.runner import PluginChoice, RunConfig, run
from navfw.smoothing.apply import smooth_plan
from navfw.types import Problem
from tests.cli_helpers import navfw


def planned(planner: str, case: str = "fine-c", **params):
    query = registry.load("world", "hw0").cases[case]
    world = registry.create("world", "hw0", **query.world_params)
    problem = Problem(world, query.start, query.goal, footprint=Disc(0.0), seed=3)
    return problem, registry.create("planner", planner, **params).plan_problem(problem)


@pytest.mark.parametrize("name", ["shortcut", "bspline", "ompl-simplify"])
def test_smoothed_paths_are_shorter_free_and_reproducible(name: str) -> None:
    problem, plan = planned("rrt", iterations=3000)
    assert plan.solved
    smoother = registry.create("smoother", name)
    first, outcome = smooth_plan(smoother, plan, problem)
    again, _ = smooth_plan(registry.create("smoother", name), plan, problem)
    assert outcome.applied, outcome.message
    assert np.array_equal(first.path, again.path)
    assert first.length < plan.length
    assert np.allclose(first.path[[0, -1]], plan.path[[0, -1]])
    assert problem.world.trajectory_collision(first.path, problem.footprint) is None
    assert all(problem.world.motion_contact(tuple(a), tuple(b)) is None
               for a, b in zip(first.path[:-1], first.path[1:]))


class ThroughWalls(Smoother):
    """Joins start and goal directly, whatever lies between."""

    def smooth(self, path, problem, rng):
        return path[[0, -1]]


def test_a_colliding_smoothed_path_is_refused_and_the_plan_kept() -> None:
    problem, plan = planned("astar")
    ThroughWalls.name = "through-walls"
    kept, outcome = smooth_plan(ThroughWalls(), plan, problem)
    assert kept is plan and not outcome.applied
    assert outcome.message.startswith("kept the planner's path: the smoothed path hits ")


def test_curvature_beyond_the_turning_radius_keeps_the_input() -> None:
    result = run(RunConfig(planner=PluginChoice("hybrid-astar"), robot=PluginChoice("bicycle"),
                           case="fine-c", smoother=PluginChoice("bspline")))
    assert result.smoothing["applied"] is False
    assert "turns tighter than the turning radius" in result.smoothing["message"]
    assert np.array_equal(result.plan.path, np.asarray(result.smoothing["raw_path"]))
    shortcut = run(RunConfig(planner=PluginChoice("hybrid-astar"), robot=PluginChoice("bicycle"),
                             case="fine-c", smoother=PluginChoice("shortcut")))
    from navfw.bench.kinematics import respects_turning_radius
    assert shortcut.smoothing["applied"], shortcut.smoothing["message"]
    assert shortcut.smoothing["params"]["turning_radius"] > 0          # the robot's
    assert respects_turning_radius(shortcut.plan.path, shortcut.smoothing["params"]["turning_radius"])
    assert shortcut.raw_metrics["length"] > shortcut.metrics["length"]


@pytest.mark.slow
def test_run_cli_records_raw_and_smoothed(tmp_path) -> None:
    done = navfw("run", "--planner", "rrt", "--case", "fine-c", "--smoother", "shortcut",
                 "--set", "smoother.iterations=50", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    data = json.loads((tmp_path / "result.json").read_text())
    assert data["inputs"]["smoother"] == {"name": "shortcut", "params": {"iterations": 50, "turning_radius": 0.0,
                                                                          "step": 0.05}}
    assert data["smoothing"]["smoother"] == "shortcut" and "smoothing     shortcut:" in done.stdout
    assert data["raw_metrics"]["length"] >= data["metrics"]["length"]
    bad = navfw("run", "--planner", "astar", "--smoother", "shortcutt", "--no-save")
    assert bad.returncode == 2 and "did you mean 'shortcut'" in bad.stderr


def test_bench_entry_syntax() -> None:
    base = {"worlds": [{"name": "hw0"}]}
    exp = config.parse({**base, "planners": [{"name": "rrt", "smoother": "shortcut"},
                                              {"name": "rrt", "smoother": {"name": "bspline", "params": {"steps": 2}}}]})
    assert [p.label for p in exp.planners] == ["rrt+shortcut", "rrt+bspline"]
    assert exp.planners[1].smoother == {"name": "bspline", "params": {"steps": 2}}
    with pytest.raises(errors.BadInput, match=r"planners\[0\]\.smoother"):
        config.parse({**base, "planners": [{"name": "rrt", "smoother": 3}]})
