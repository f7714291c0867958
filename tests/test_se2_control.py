"""Control planners with navfw's robot models: navfw's own SST (control-sst), the curvature every
control plan keeps in the bench, and OMPL control plans mixed with geometric ones in one process.

Control plans are checked by replaying their controls open loop through a fresh, noise-free
robot: the replay must be the plan's path and end in the goal region.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.pose import Pose
from navfw.testing.worlds import kit_world
from navfw.types import Problem
from navfw.ompl.control import replay

ROBOTS = ("unicycle", "bicycle", "diffdrive")
#: A short drive on hw0: leave facing up the free corridor and stop near (2.3, -2.7).
C_START, C_GOAL = Pose(2.45, -3.55, math.pi / 2), Pose(2.3, -2.7)


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def curvatures(rows: np.ndarray) -> np.ndarray:
    """Per-step curvature 2 sin(|dtheta| / 2) / chord of the moving steps (an exact arc's)."""
    ds = np.hypot(*np.diff(rows[:, :2], axis=0).T)
    moving = ds > 1e-9
    return 2 * np.sin(np.abs(wrap(np.diff(rows[:, 2])))[moving] / 2) / ds[moving]


def sst(robot_name: str, world=None, start=C_START, goal=C_GOAL, seed=2, **params):
    world = world if world is not None else navfw.create("world", "hw0")
    robot = navfw.create("robot", robot_name, noise=0.0)
    params = {"iterations": 3000, "time_limit": 120.0, "goal_tolerance": 0.2, **params}
    planner = navfw.create("planner", "control-sst", **params)
    planner.use_robot(robot)
    return world, planner.plan_problem(Problem(world, start, goal, 0.0, seed))


# ------------------------------------------------------------------------------- control-sst

@pytest.mark.parametrize("robot_name", ROBOTS)
def test_sst_controls_replayed_open_loop_reach_the_goal(robot_name):
    world, result = sst(robot_name)
    assert result.status.value == "solved", result.message
    controls = result.stats.extra["controls"]
    assert controls and all(len(c) == 3 and c[2] >= 1 for c in controls)
    fresh = navfw.create("robot", robot_name, noise=0.0)
    states = replay(fresh, fresh.initial_state(C_START, C_START.theta), controls)
    driven = np.array([[s.x, s.y, s.theta] for s in states])
    assert np.array_equal(driven, result.path)                # the plan is what the robot does
    assert math.dist(driven[-1, :2], C_GOAL) <= 0.2 + 1e-9
    assert all(world.collision(Pose(*row)) is None for row in driven)
    assert result.cost == pytest.approx(np.hypot(*np.diff(driven[:, :2], axis=0).T).sum(), rel=1e-12)
    assert result.stats.extra["stopped_by"] == "iterations" and result.stats.iterations == 3000
    if fresh.turning_radius > 0:
        assert curvatures(driven).max() <= 1 / fresh.turning_radius + 1e-6


def test_sst_goal_heading_is_reached_within_tolerance():
    goal = Pose(2.3, -2.7, math.pi)
    _, result = sst("unicycle", goal=goal, heading_tolerance=0.5, iterations=4000)
    assert result.solved, result.message
    end = result.path[-1]
    assert abs(wrap(end[2] - math.pi)) <= 0.5 + 1e-9 and math.dist(end[:2], goal) <= 0.2 + 1e-9


def test_sst_same_seed_same_result_other_seed_other_result():
    a, b, c = (sst("bicycle", seed=s, iterations=1500)[1] for s in (7, 7, 8))
    assert a.stats.extra["controls"] == b.stats.extra["controls"]
    assert np.array_equal(a.path, b.path) and a.cost == b.cost
    assert a.stats.extra["cost_history"] == b.stats.extra["cost_history"]
    assert a.stats.extra["controls"] != c.stats.extra["controls"]


def test_sst_best_cost_never_increases_and_improves_on_an_open_scene():
    world = kit_world("open")
    _, result = sst("unicycle", world=world, start=Pose(2.0, 2.0, 0.0), goal=Pose(6.0, 5.0),
                    iterations=8000, seed=3, delta_bn=1.5, delta_s=0.3)
    assert result.solved, result.message
    costs = [c for _, c in result.stats.extra["cost_history"]]
    assert len(costs) >= 2 and all(b <= a for a, b in zip(costs, costs[1:]))
    assert costs[-1] < 0.9 * costs[0], costs           # SST's point: the budget buys a better path
    assert result.cost == pytest.approx(costs[-1], rel=1e-12)
    straight = math.dist((2.0, 2.0), (6.0, 5.0)) - 0.2
    assert result.cost >= straight - 1e-9


def test_sst_prunes_and_stops_by_its_budget():
    _, result = sst("unicycle", iterations=2000)
    extra = result.stats.extra
    assert extra["stopped_by"] == "iterations"
    assert extra["witnesses"] > 1 and extra["nodes_pruned"] > 0     # seed 2: 3 pruned
    assert result.stats.graph_states == result.stats.expanded + 1 - extra["nodes_pruned"]
    _, timed = sst("unicycle", iterations=None, time_limit=0.3)
    assert timed.stats.extra["stopped_by"] == "time_limit"
    _, unreachable = sst("unicycle", world=kit_world("walled-goal"), start=Pose(1.25, 1.25, 0.0),
                         goal=Pose(8.25, 8.25), iterations=500)
    assert unreachable.status.value == "approximate" and unreachable.stats.extra["goal_gap"] > 0


def test_sst_rejects_a_step_range_upside_down():
    from navfw import errors

    with pytest.raises(errors.ParameterError, match="min_steps"):
        navfw.create("planner", "control-sst", min_steps=5, max_steps=2)


# ------------------------------------------------ curvature of every control plan in the bench

def _control_planners() -> list[str]:
    """Every installed control planner (the OMPL ones only where OMPL is installed)."""
    import importlib.util

    from navfw import registry

    names = sorted(n for n in registry.names("planner") if n.startswith("control-"))
    assert "control-sst" in names
    return names if importlib.util.find_spec("ompl") else ["control-sst"]


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize("name", _control_planners())
def test_bench_control_plans_are_made_for_the_experiment_robot(name, robot_name):
    """`navfw compare --kinematic --robot bicycle` showed control-rrt paths of curvature 41.9
    against the bicycle's 3.42: a plan-mode bench run never handed the robot to the planner,
    which planned for its default unicycle. Every control planner x robot, through run_task."""
    from navfw.bench.execute import run_task

    budgets = {"control-est": 40000, "control-sst": 3000}
    robot = {"name": robot_name, "params": {}}
    task = {"world": {"name": "hw0", "params": {}}, "seed": 2, "mode": "plan", "robot": None,
            "controller": None, "radius": 0.0, "plan_robot": robot,
            "query": {"name": "q", "case": None, "start": [*C_START, C_START.theta],
                      "goal": [*C_GOAL], "optimal": None},
            "planner": {"name": name, "params": {"iterations": budgets.get(name, 20000),
                                                 "time_limit": 60.0, "goal_tolerance": 0.2}}}
    record = run_task(task)
    assert record.solved, record.message
    r_min = navfw.create("robot", robot_name).turning_radius
    assert record.turning_radius == pytest.approx(r_min)
    rows = np.array(record.path)
    if r_min > 0:
        assert record.respects_turning_radius, record.kinematic_max_curvature
        assert record.kinematic_max_curvature <= 1 / r_min + 1e-6
        assert curvatures(rows).max() <= 1 / r_min + 1e-6
    fresh = navfw.create("robot", robot_name, noise=0.0)
    planner = navfw.create("planner", name, iterations=budgets.get(name, 20000), time_limit=60.0,
                           goal_tolerance=0.2)
    planner.use_robot(fresh)
    plan = planner.plan_problem(Problem(navfw.create("world", "hw0"), C_START, C_GOAL, 0.0, 2))
    states = replay(fresh, fresh.initial_state(C_START, C_START.theta), plan.stats.extra["controls"])
    assert plan.stats.extra["robot_model"] == robot_name
    assert np.allclose([[s.x, s.y, s.theta] for s in states], plan.path, atol=1e-9)


# --------------------------------------- OMPL control plans mixed with geometric ones, one process

@pytest.mark.slow
def test_many_control_plans_mixed_with_geometric_ones_in_one_process():
    """The nanobind binding handed control callbacks stale state wrappers of another type after
    many plans in one process; states are now read through the space and written through a
    type-checked scratch state. Every plan's path must still be its controls' replay."""
    pytest.importorskip("ompl")
    world = navfw.create("world", "hw0")
    g_start, g_goal = Pose(2.45, -3.55, -math.pi / 2), Pose(0.95, -1.55, math.pi)
    geometric = (("rrtconnect", {"space": "dubins", "turning_radius": 0.3, "iterations": 2000}),
                 ("rrt", {"space": "se2", "iterations": 1000}),
                 ("bitstar", {"space": "reeds-shepp", "turning_radius": 0.3, "iterations": 60}),
                 ("rrtconnect", {"space": "r2", "iterations": 1000}))
    replayed = 0
    for i in range(12):
        for name, params in geometric:
            navfw.create("planner", name, time_limit=30.0, **params).plan_problem(
                Problem(world, g_start, g_goal, 0.0, i))
        for name in ("control-rrt", "control-kpiece1", "control-est"):
            robot_name = ROBOTS[(i + len(name)) % 3]
            robot = navfw.create("robot", robot_name, noise=0.0)
            planner = navfw.create("planner", name, iterations=1500, time_limit=30.0,
                                   goal_tolerance=0.2)
            planner.use_robot(robot)
            plan = planner.plan_problem(Problem(world, C_START, C_GOAL, 0.0, i))
            assert plan.status.value in ("solved", "approximate", "timeout", "no_path"), plan.message
            if "controls" in plan.stats.extra:
                states = replay(robot, robot.initial_state(C_START, C_START.theta),
                                plan.stats.extra["controls"])
                assert np.allclose([[s.x, s.y, s.theta] for s in states], plan.path, atol=1e-9)
                replayed += 1
    assert replayed >= 30
