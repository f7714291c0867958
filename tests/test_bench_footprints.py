"""Footprints everywhere: bench (every mode), compare and the Python API plan for the run's
robot footprint through the runner's one Problem builder, and every record says whether its
path is valid by the world's own check of the true footprint."""

from __future__ import annotations

import math
import os
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

import navfw
from navfw import registry
from navfw.bench import config, report
from navfw.bench.driver import run_benchmark
from navfw.errors import BadInput
from navfw.footprint import Disc, parse_footprint
from navfw.interfaces import Planner
from navfw.runner import PluginChoice, RunConfig, build, problem_of, run
from navfw.types import Plan, PlanStatus, Problem
from navfw.validity import check_path, driven_poses

ROOT = Path(__file__).resolve().parent.parent
PARKING = str(ROOT / "examples" / "scenes" / "parking.toml")
CAR = "box:0.3x0.16"
#: Down the lane into the gap between the parked cars: a point-robot RRT* path cuts the corner
#: of the car behind, which a 0.3 x 0.16 m box cannot.
INTO_GAP = ([0.3, 1.05], [1.45, 0.25])
QUIET = dict(write_plots=False, progress_stream=open(os.devnull, "w"))


class StraightLine(Planner):
    """A deliberately bad planner: claims the straight segment start -> goal, never checking it."""

    def solve(self, problem):
        path = np.array([problem.start[:2], problem.goal[:2]], dtype=float)
        return Plan(PlanStatus.SOLVED, path, math.dist(problem.start, problem.goal))


@pytest.fixture
def straight_line(monkeypatch):
    real = registry.entry_points

    def patched(kind: str):
        eps = dict(real(kind))
        if kind == "planner":
            eps["test-straight-line"] = metadata.EntryPoint(
                "test-straight-line", "tests.test_bench_footprints:StraightLine", "navfw.planners")
        return eps

    monkeypatch.setattr(registry, "entry_points", patched)
    registry.load.cache_clear()
    yield
    registry.load.cache_clear()


def _parking_exp(planners, mode="plan", robot=True, **extra):
    data = {
        "name": "fp", "seeds": [3], "mode": mode,
        "budget": {"planner_time": 5.0, "run_timeout": 60.0},
        "worlds": [{"name": "scene", "params": {"file": PARKING},
                    "queries": [{"start": INTO_GAP[0], "goal": INTO_GAP[1], "name": "into-gap"}]}],
        "planners": planners, **extra}
    if robot:
        data["robot"] = {"name": "unicycle", "params": {"footprint": CAR}}
    return config.parse(data)


RRTSTAR = {"name": "rrtstar", "params": {"iterations": 1500, "time_limit": 30.0}}


def test_the_old_point_problem_collides_where_the_bench_plans_a_valid_path(tmp_path):
    world = navfw.create("world", "scene", file=PARKING)
    car = parse_footprint(CAR)
    rrt = navfw.create("planner", "rrtstar", iterations=1500, time_limit=30.0)
    # What bench plan mode did before: a Problem from the radius alone (0), the polygon dropped.
    old = rrt.plan_problem(Problem(world, tuple(INTO_GAP[0]), tuple(INTO_GAP[1]), 0.0, 3))
    assert old.solved
    assert check_path(world, old.path, car).valid is False
    out = run_benchmark(_parking_exp([RRTSTAR]), tmp_path, **QUIET)
    [record] = out.records
    assert record["solved"] and record["valid"] is True
    assert check_path(world, record["path"], car).valid is True
    # ... and it is the path `navfw run --mode plan` returns for the same robot and seed
    result = run(RunConfig(world=PluginChoice("scene", {"file": PARKING}),
                           planner=PluginChoice("rrtstar", {"iterations": 1500, "time_limit": 30.0}),
                           robot=PluginChoice("unicycle", {"footprint": CAR}), mode="plan",
                           start=tuple(INTO_GAP[0]), goal=tuple(INTO_GAP[1]), seed=3))
    assert result.plan_valid is True
    np.testing.assert_allclose(np.asarray(record["path"]), result.plan.path)


def test_a_bad_planner_is_solved_but_not_valid_and_the_report_counts_it_apart(tmp_path, straight_line):
    exp = _parking_exp([{"name": "test-straight-line"}, {"name": "astar"}])
    out = run_benchmark(exp, tmp_path, **QUIET)
    by = {r["planner"]: r for r in out.records}
    bad = by["test-straight-line"]
    assert bad["solved"] and bad["valid"] is False
    assert "parked car behind" in bad["invalid_at"]["obstacle"]
    assert by["astar"]["valid"] is True and "invalid_at" not in by["astar"]
    groups = {g["planner"]: g for g in out.summary["groups"]}
    assert groups["test-straight-line"]["success_rate"] == 1.0
    assert groups["test-straight-line"]["valid_rate"] == 0.0
    assert groups["test-straight-line"]["invalid"] == 1
    assert groups["astar"]["valid"] == 1 and groups["astar"]["invalid"] == 0
    text = report.format_summary(out.summary)
    assert "INVALID PATHS" in text and "test-straight-line: 1 of 1" in text


def test_drive_modes_record_the_plans_validity_too(tmp_path, straight_line):
    exp = _parking_exp([{"name": "test-straight-line"}], mode="follow",
                       controller={"name": "p", "params": {}})
    [record] = run_benchmark(exp, tmp_path, **QUIET).records
    assert record["valid"] is False and record["collisions"] == 1


def test_an_unsolved_record_has_no_verdict(tmp_path):
    exp = _parking_exp([{"name": "astar"}], robot=False)
    data = dict(exp.raw)
    data["worlds"] = [{"name": "hw0", "queries": [{"start": [2.45, -3.55], "goal": [40.0, 40.0],
                                                  "name": "outside"}]}]
    data["worlds"][0]["queries"] = [{"cases": ["fine-a"]}]
    data["planners"] = [{"name": "astar-online"}]
    out = run_benchmark(config.parse(data), tmp_path, **QUIET)
    for r in out.records:
        assert (r["valid"] is None) == (not r["solved"])


def test_radius_plans_a_disc_without_a_robot_and_is_refused_beside_one(tmp_path, straight_line):
    exp = _parking_exp([{"name": "test-straight-line"}], robot=False, radius=0.0)
    [record] = run_benchmark(exp, tmp_path, **QUIET).records
    # a point passes the gap between the cars' corners: the straight line misses them
    world = navfw.create("world", "scene", file=PARKING)
    assert record["valid"] is check_path(world, record["path"], Disc(0.0)).valid
    with pytest.raises(BadInput, match="robot plans and is judged for its own footprint"):
        _parking_exp([{"name": "astar"}], radius=0.1)
    with pytest.raises(BadInput, match="plans for its own footprint"):
        build(RunConfig(robot=PluginChoice("unicycle"), radius=0.2))


def test_problem_of_uses_the_robots_footprint_else_the_runs_disc():
    with_robot = build(RunConfig(world=PluginChoice("scene", {"file": PARKING}),
                                 planner=PluginChoice("astar"),
                                 robot=PluginChoice("unicycle", {"footprint": CAR}),
                                 start=(0.3, 1.05), goal=(3.0, 1.0), mode="plan"))
    assert problem_of(with_robot).footprint == parse_footprint(CAR)
    disc = build(RunConfig(world=PluginChoice("scene", {"file": PARKING}), planner=PluginChoice("astar"),
                           start=(0.3, 1.05), goal=(3.0, 1.0), mode="plan", radius=0.2))
    assert problem_of(disc).footprint == Disc(0.2)


def test_a_headingless_path_is_judged_facing_along_each_segment_with_turns_in_place():
    poses, owner = driven_poses(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]), parse_footprint(CAR))
    np.testing.assert_allclose(poses, [[0, 0, 0], [1, 0, 0], [1, 0, math.pi / 2], [1, 1, math.pi / 2]])
    assert owner.tolist() == [0, 1, 1, 2]
    # a box that fits along a corridor but not across it
    world = navfw.create("world", "scene", file=PARKING)
    lane = np.array([[0.3, 1.05], [1.2, 1.05], [3.0, 1.05]])
    assert check_path(world, lane, parse_footprint("box:0.5x0.1")).valid is True
    # down towards the far car: lengthwise its nose reaches the car, crosswise (heading 0) not
    across = np.array([[3.6, 1.05], [3.6, 0.55]])
    box = parse_footprint("box:0.5x0.1")
    assert check_path(world, across, box).valid is False
    assert check_path(world, np.column_stack((across, [0.0, 0.0])), box).valid is True
    assert check_path(world, [], Disc(0.1)).valid is None
