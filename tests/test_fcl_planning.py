"""Planners on FCL worlds: hw0-fcl's six cases, safe paths, a door too narrow for the robot."""

from __future__ import annotations


import numpy as np
import pytest

import navfw
from navfw import registry
from navfw.worlds.hw0 import Hw0World
from navfw.maps.landmarks import mrclam_landmarks
from navfw.scene.scenefile import scene_from_dict
from navfw.worlds.scene_world import SceneWorld


class _World(SceneWorld):
    def __init__(self, data: dict, **params) -> None:
        super(SceneWorld, self).__init__(**params)
        self._scene = scene_from_dict(data, source="<test>")


def segment_clearance(path: np.ndarray, centres: np.ndarray) -> float:
    """Smallest distance from any segment of `path` to any of `centres` (plain numpy)."""
    a, b = path[:-1, None, :], path[1:, None, :]
    ab = b - a
    t = np.clip(np.sum((centres[None] - a) * ab, axis=2) / np.maximum(np.sum(ab * ab, axis=2), 1e-300),
                0, 1)
    closest = a + t[..., None] * ab
    return float(np.min(np.hypot(*(centres[None] - closest).transpose(2, 0, 1))))


def driven(plan, start, goal) -> np.ndarray:
    """Everything the robot is asked to drive: start -> waypoints -> goal."""
    return np.vstack(([start], plan.path, [goal]))


def test_hw0_fcl_has_hw0s_cases_without_grid_parameters():
    world_cls = registry.load("world", "hw0-fcl")
    assert list(world_cls.cases) == list(Hw0World.cases)
    for name, case in world_cls.cases.items():
        assert (case.start, case.goal) == (Hw0World.cases[name].start, Hw0World.cases[name].goal)
        assert case.world_params == {}


def _six_cases_safely_solved(planner: str, robot_radius: float, params: dict) -> None:
    world = navfw.create("world", "hw0-fcl")
    _, centres = mrclam_landmarks()
    keep = world.params.radius + world.params.inflation + robot_radius
    for name, case in world.cases.items():
        plan = navfw.create("planner", planner, **params).plan(world, case.start, case.goal,
                                                               radius=robot_radius, seed=1)
        assert plan.solved, (planner, name, plan.message)
        path = driven(plan, case.start, case.goal)
        # Independent check: plain point-to-segment distances to the landmark centres.
        assert segment_clearance(path, np.asarray(centres)) >= keep - 1e-9, (planner, name)
        for p, q in zip(path[:-1], path[1:]):
            assert world.motion_free(tuple(p), tuple(q), robot_radius)


@pytest.mark.parametrize("robot_radius", [0.0, 0.15])
def test_astar_solves_the_six_cases_with_safe_segments(robot_radius):
    _six_cases_safely_solved("astar", robot_radius, {})


@pytest.mark.slow
def test_rrtstar_solves_the_six_cases_with_safe_segments():
    _six_cases_safely_solved("rrtstar", 0.15, {"time_limit": 1.0})


def test_bare_centre_rasterisation_agrees_with_fcl_point_queries():
    rng = np.random.default_rng(2)
    obstacles = [{"shape": "circle", "center": rng.uniform(1, 9, 2).tolist(), "radius": 0.4},
                 {"shape": "box", "center": [5, 5], "size": [3, 0.05], "angle": 0.7},
                 {"shape": "polygon", "points": [[1, 6], [3, 6.5], [2, 8]]}]
    world = _World({"bounds": [0, 10, 0, 9.95], "obstacle": obstacles}, grid="centre")
    for r in (0.0, 0.23):
        grid = world.occupancy(0.1, r)
        assert world.occupancy(0.1, r) is grid                    # cached
        assert grid.shape == (100, 100)
        assert grid.blocked[99].all()                             # centre y=9.95 is on the bound...
        iy, ix = np.mgrid[0:99, 0:100]
        centres = grid.centers(np.column_stack((ix.ravel(), iy.ravel())))
        sd = np.min([s.signed_distance(centres) for s in world.obstacles], axis=0)
        agree = 0
        for (x, y), d, blocked in zip(centres, sd, grid.blocked[:99].ravel()):
            if abs(d - r) < 1e-6:
                continue
            assert blocked == (world.collision((x, y), r) is not None), (x, y, r)
            agree += 1
        assert agree > 9000 and grid.blocked.sum() > 100


def test_cell_rasterisation_frees_only_collision_free_cells():
    rng = np.random.default_rng(4)
    obstacles = [{"shape": "circle", "center": rng.uniform(1, 9, 2).tolist(), "radius": 0.3}
                 for _ in range(8)] + [{"shape": "box", "center": [5, 5], "size": [4, 0.02], "angle": 0.4}]
    world = _World({"bounds": [0, 10, 0, 10], "obstacle": obstacles}, grid="cell")
    for r in (0.0, 0.15):
        grid = world.occupancy(0.1, r)
        free = np.argwhere(~grid.blocked)[:, ::-1]
        points = grid.centers(free) + rng.uniform(-0.05, 0.05, (len(free), 2))
        sd = np.min([s.signed_distance(points) for s in world.obstacles], axis=0)
        assert np.all(sd >= r)
        moves = _World({"bounds": [0, 10, 0, 10], "obstacle": obstacles}).occupancy(0.1, r)
        assert grid.blocked.sum() > moves.blocked.sum()        # stricter than the default rule


def test_safe_rasterisation_makes_every_neighbour_move_free():
    rng = np.random.default_rng(9)
    obstacles = []
    for k in range(25):
        c = rng.uniform(1, 9, 2).tolist()
        if k % 2:
            obstacles.append({"shape": "circle", "center": c, "radius": float(rng.uniform(0.05, 0.5))})
        else:
            obstacles.append({"shape": "box", "center": c, "size": rng.uniform(0.01, 1.0, 2).tolist(),
                              "angle": float(rng.uniform(-3, 3))})
    world = _World({"bounds": [0, 10, 0, 10], "obstacle": obstacles})
    bare = _World({"bounds": [0, 10, 0, 10], "obstacle": obstacles}, grid="centre")
    for r in (0.0, 0.12):
        grid = world.occupancy(0.1, r)
        free = np.argwhere(~grid.blocked)
        moves = 0
        for iy, ix in free[rng.choice(len(free), 1500, replace=False)]:
            for dx, dy in ((1, 0), (0, 1), (1, 1), (1, -1)):
                jx, jy = ix + dx, iy + dy
                if grid.in_grid(jx, jy) and not grid.blocked[jy, jx]:
                    assert world.motion_free(grid.center(ix, iy), grid.center(jx, jy), r)
                    moves += 1
        assert moves > 3000
        # The bare test lets some of those moves clip an obstacle: the margin is needed.
        coarse = bare.occupancy(0.1, r)
        clipped = 0
        for iy, ix in np.argwhere(~coarse.blocked):
            for dx, dy in ((1, 1), (1, -1)):
                jx, jy = ix + dx, iy + dy
                if coarse.in_grid(jx, jy) and not coarse.blocked[jy, jx] and \
                        not bare.motion_free(coarse.center(ix, iy), coarse.center(jx, jy), r):
                    clipped += 1
        assert clipped > 0


DOOR = {"bounds": [0, 10, 0, 6],
        "obstacle": [{"shape": "box", "center": [5, 1.35], "size": [0.1, 2.7]},
                     {"shape": "box", "center": [5, 4.65], "size": [0.1, 2.7]}]}   # door 0.6 m


def _is_grid_planner(name: str) -> bool:
    from navfw.grid.planner import GridPlanner

    return issubclass(registry.load("planner", name), GridPlanner)


@pytest.mark.parametrize("planner", registry.names("planner"))
def test_a_door_narrower_than_the_robot_stops_every_planner(planner):
    world = _World(DOOR)
    start, goal = (2.0, 3.0), (8.0, 3.0)
    assert not world.motion_free(start, goal, 0.35)
    grid = _is_grid_planner(planner)
    # Sampling planners cannot prove that no path exists: they spend a short budget.
    params = {} if grid else {"time_limit": 0.3}
    plan = navfw.create("planner", planner, **params).plan(world, start, goal, radius=0.35, seed=0)
    assert not plan.solved, (planner, plan.status)
    assert plan.status.value in ("no_path", "stuck", "timeout", "approximate")
    if len(plan.path):   # a partial path never crosses the wall
        assert np.all(plan.path[:, 0] < 5)
    # The same planner goes through when the robot fits (0.2 m radius, 0.6 m door); checked
    # for the grid planners that plan whole paths and for two sampling planners.
    if (grid and planner != "astar-online") or planner in ("rrtstar", "rrtconnect"):
        params = {} if grid else {"time_limit": 1.0}
        wide = navfw.create("planner", planner, **params).plan(world, start, goal, radius=0.2, seed=0)
        assert wide.solved, (planner, wide.message)
        path = driven(wide, start, goal)
        for p, q in zip(path[:-1], path[1:]):
            assert world.motion_free(tuple(p), tuple(q), 0.2), planner


@pytest.mark.parametrize("case", ["fine-a", "fine-b", "fine-c"])
def test_runs_on_hw0_fcl_reach_the_goal(case, tmp_path):
    from navfw.viz.plotting import plot_result

    config = navfw.RunConfig(world=navfw.PluginChoice("hw0-fcl"), planner=navfw.PluginChoice("astar"),
                             controller=navfw.PluginChoice("p"), case=case)
    result = navfw.run(config)
    assert result.status == "reached", result.message
    assert result.collision is None
    assert plot_result(result, tmp_path / "plot.png").stat().st_size > 10_000


def test_runner_reports_a_collision_with_time_and_obstacle():
    world_data = {"bounds": [0, 10, 0, 10],
                  "obstacle": [{"shape": "circle", "center": [5, 5], "radius": 1.0, "name": "rock"}]}

    class Straight(navfw.Planner):
        """Ignores obstacles (to drive into one)."""

        def solve(self, problem):
            return navfw.Plan(navfw.PlanStatus.SOLVED, np.array([problem.start, problem.goal]), 1.0)

    from navfw.runner import Pipeline, RunConfig, run_pipeline

    world = _World(world_data)
    robot = navfw.create("robot", "unicycle", noise=0.0, heading=0.0)
    pipeline = Pipeline(RunConfig(), world, Straight(), robot, navfw.create("controller", "p"),
                        navfw.create("estimator", "truth"), (1.0, 5.0), (9.0, 5.0), "follow")
    result = run_pipeline(pipeline)
    assert result.status == "collision"
    assert "rock" in result.collision["obstacle"]
    # The reported point is the first one whose incoming step reaches the rock (x >= 4).
    before, at = result.trajectory[-2], result.trajectory[-1]
    assert before[1] < 4.0 <= at[1] and result.collision["x"] == at[1]
    assert result.collision["t"] == at[0] > 0
