"""The 0.2 plugin contract: a world needs only bounds and collision, capabilities come from
overrides, problems carry poses and footprints, planners warm up outside the timed plan."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import navfw
from navfw import errors
from navfw.footprint import Disc, Polygon
from navfw.grid import Bounds
from navfw.interfaces import World, interpolate_pose, nice_step
from navfw.pose import Pose
from navfw.runner import PluginChoice, RunConfig, build, run_pipeline
from navfw.types import Problem


class Pillars(World):
    """Only the two required queries: 10 x 10 m with two round pillars (exact disc test)."""

    pillars = ((4.0, 5.0, 1.0), (7.0, 3.0, 0.8))

    @property
    def bounds(self) -> Bounds:
        return Bounds(0.0, 10.0, 0.0, 10.0)

    def collision(self, pose, footprint=Disc(0.0)):
        x, y = pose
        b = self.bounds
        r = footprint.bounding_radius
        if not (b.xmin <= x <= b.xmax and b.ymin <= y <= b.ymax):
            return "outside the bounds"
        for k, (cx, cy, cr) in enumerate(self.pillars):
            if math.hypot(x - cx, y - cy) < cr + r:
                return f"pillar {k}"
        return None


START, GOAL = (1.0, 5.0), (9.0, 5.0)


def _free_path(world, path, footprint=Disc(0.0), step=0.01):
    """Independent check: every point along the polyline, 1 cm apart, is free."""
    for a, b in zip(path, path[1:]):
        n = max(1, int(math.ceil(math.dist(a, b) / step)))
        for k in range(n + 1):
            p = (a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n)
            if world.collision(Pose(*p), footprint) is not None:
                return False
    return True


def test_a_world_with_bounds_and_collision_only_has_every_default():
    world = Pillars()
    assert not world.has_exact_motion and not world.has_terrain
    assert world.default_resolution == 0.05 and world.motion_resolution == 0.025
    assert world.terrain_cost((1, 1)) == 1.0 and len(world.landmarks()) == 0
    grid = world.occupancy()
    assert (grid.nx, grid.ny, grid.resolution) == (200, 200, 0.05)
    assert grid.blocked[grid.clamped_cell_of(4.0, 5.0)[::-1]] and not grid.blocked[0, 0]
    assert world.occupancy() is grid                         # cached
    grown = world.occupancy(0.1, Disc(0.3))
    assert grown.blocked.sum() > world.occupancy(0.1).blocked.sum()
    # The sampled motion check finds the pillar and says which; a free motion is free.
    contact = world.motion_contact(Pose(1, 5), Pose(9, 5), Disc(0.0))
    assert contact is not None and contact.obstacle == "pillar 0"
    assert contact.t == pytest.approx(2.0 / 8.0, abs=0.025 / 8 + 1e-9)
    assert world.motion_free(Pose(1, 1), Pose(9, 1))
    assert world.trajectory_collision(np.array([[1, 5], [3.5, 5]]))[0] == 1
    assert world.drawing().grid is world.occupancy()


@pytest.mark.parametrize("planner, params", [("astar", {}), ("rrtconnect", {"iterations": 2000}),
                                             ("rrtstar", {"iterations": 800})])
def test_planners_run_on_the_minimal_world(planner, params):
    world = Pillars()
    plan = navfw.create("planner", planner, **params).plan(world, START, GOAL, radius=0.2, seed=1)
    assert plan.solved, plan.message
    assert tuple(plan.path[0]) == pytest.approx(START, abs=0.05)
    assert tuple(plan.path[-1]) == pytest.approx(GOAL, abs=0.05)
    assert _free_path(world, plan.path, Disc(0.2))


def test_a_driven_p_run_on_the_minimal_world_reaches_the_goal(register):
    register("world", "pillars", Pillars)
    config = RunConfig(world=PluginChoice("pillars"), planner=PluginChoice("astar"),
                       controller=PluginChoice("p"), start=START, goal=GOAL)
    result = run_pipeline(build(config))
    assert result.status == "reached", result.message
    assert result.goal_error <= 0.005 + 1e-9
    assert result.inputs["goal_threshold"] == 0.005       # the world's arrival_threshold default
    assert result.estimates is None                       # the truth estimator's estimates = truth


def test_capabilities_come_from_overrides():
    hw0 = navfw.create("world", "hw0")
    assert hw0.has_exact_motion and not hw0.has_terrain
    assert navfw.create("world", "hw0", terrain="0,0,1,1:3").has_terrain

    class Costly(Pillars):
        def terrain_cost(self, point):
            return 2.0

    assert Costly().has_terrain and not Pillars().has_terrain
    assert navfw.create("controller", "pure-pursuit").tracks_path
    assert not navfw.create("controller", "p").tracks_path


def test_problem_makes_poses_and_a_footprint():
    world = Pillars()
    p = Problem(world, (1, 2), (3, 4, 7.0), 0.25)
    assert isinstance(p.start, Pose) and p.start.theta is None
    assert p.goal.theta == pytest.approx(7.0 - 2 * math.pi)
    assert p.footprint == Disc(0.25) and p.radius == 0.25
    box = Polygon.box(0.6, 0.4)
    q = Problem(world, (1, 2), (3, 4), footprint=box)
    assert q.radius == pytest.approx(math.hypot(0.3, 0.2))
    assert q.planar_footprint == Disc(q.radius) and p.planar_footprint is p.footprint


def test_sampled_motion_turns_the_heading_the_short_way():
    a, b = Pose(0, 0, 3.0), Pose(1, 0, -3.0)
    mid = interpolate_pose(a, b, 0.5)
    assert abs(abs(mid.theta) - math.pi) < 0.3            # through pi, not through 0
    assert interpolate_pose(Pose(0, 0), Pose(1, 0, 1.0), 0.5).theta == 1.0
    assert [nice_step(x) for x in (0.06, 0.013, 7.0, 1.0)] == [0.05, 0.01, 5.0, 1.0]


def test_a_rotating_box_is_checked_at_intermediate_headings():
    """A 2 x 0.2 box turning on the spot sweeps a pillar only at mid-turn."""
    class Post(Pillars):
        pillars = ((0.0, 0.9, 0.05),)

        def collision(self, pose, footprint=Disc(0.0)):
            if isinstance(footprint, Polygon):
                v = footprint.at(pose[0], pose[1], pose.theta)
                # the post's centre inside the box (enough for this thin post)
                inside = all((bx - ax) * (0.9 - ay) - (by - ay) * (0.0 - ax) >= 0
                             for (ax, ay), (bx, by) in zip(v, np.roll(v, -1, axis=0)))
                return "the post" if inside else None
            return super().collision(pose, footprint)

    world = Post()
    box = Polygon.box(2.0, 0.2)
    start, end = Pose(0.0, 0.0, 0.0), Pose(0.0, 0.0, math.pi - 0.01)
    assert world.collision(start, box) is None and world.collision(end, box) is None
    contact = world.motion_contact(start, end, box)
    assert contact is not None and 0.3 < contact.t < 0.7


def test_zero_length_query_keeps_working_and_nonfinite_endpoints_are_invalid():
    world = Pillars()
    planner = navfw.create("planner", "astar")
    assert planner.plan(world, START, START).solved
    assert planner.plan(world, (math.nan, 1.0), GOAL).status.value == "invalid_start"
    assert planner.plan(world, START, (1.0, math.inf)).status.value == "invalid_goal"
    with pytest.raises(errors.BadInput, match="two coordinates"):
        planner.plan(world, (1.0,), GOAL)


class _Counting(navfw.Planner):
    """Records the order of warm_up and solve calls (a planner that goes straight)."""

    calls: list[str] = []

    def warm_up(self, world):
        _Counting.calls.append("warm_up")

    def solve(self, problem):
        _Counting.calls.append("solve")
        from navfw.types import Plan, PlanStatus
        path = np.array([problem.start, problem.goal], dtype=float)
        return Plan(PlanStatus.SOLVED, path, math.dist(problem.start, problem.goal))


def test_the_runner_warms_the_planner_up_before_the_timed_plan(register):
    register("world", "pillars", Pillars)
    register("planner", "counting", _Counting)
    _Counting.calls.clear()
    result = run_pipeline(build(RunConfig(world=PluginChoice("pillars"),
                                          planner=PluginChoice("counting"),
                                          start=(1, 1), goal=(9, 1))))
    assert result.status == "planned" and _Counting.calls == ["warm_up", "solve"]


def test_grid_planners_declare_their_kernel_warm_up():
    from navfw.grid.planner import GridPlanner
    for name in ("astar", "dijkstra", "weighted-astar"):
        cls = navfw.load("planner", name)
        assert issubclass(cls, GridPlanner) and cls.warm_up is not navfw.Planner.warm_up
    names = {s.name for s in GridPlanner.param_specs()}
    assert {"resolution", "max_expansions", "corner_cutting", "time_limit"} <= names


def test_a_point_robot_defaults_every_query_footprint():
    world = navfw.create("world", "hw0")
    assert world.collision(Pose(2.45, -3.55)) is None
    assert world.collision((2.45, -3.55), 0.2) is None           # 0.1-style call, normalised
    assert world.is_free((2.45, -3.55), radius=0.2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")                             # 0.2 worlds never warn
        world.motion_contact((2.45, -3.55), (0.95, -1.55), 0.1)
