"""OMPL on SE(2), Dubins and Reeds-Shepp, and the control planners with navfw's robot models.

Geometric paths are checked by an independent walker (curvature from consecutive rows against
1/r_min, every row and the chords between rows free in the world's blocked cells, row spacing at
most the declared step); control plans are replayed open loop through the robot's own `step`
with zero noise and must reach the goal region.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.pose import Pose
from navfw.types import Problem

pytest.importorskip("ompl")

from navfw.ompl import spaces  # noqa: E402
from navfw.ompl.control import replay  # noqa: E402
from tests.cli_helpers import navfw as run_cli  # noqa: E402

#: hw0 fine-a with headings: leave facing down (the homework's -pi/2), arrive facing left.
START, GOAL = Pose(2.45, -3.55, -math.pi / 2), Pose(0.95, -1.55, math.pi)
R_MIN = 0.3
BUDGETS = {
    "rrt": dict(iterations=3000), "rrtconnect": dict(iterations=3000),
    "kpiece1": dict(iterations=6000), "bkpiece1": dict(iterations=6000),
    "lbkpiece1": dict(iterations=6000), "bitstar": dict(iterations=300),
    "rrtstar": dict(iterations=400), "informed-rrtstar": dict(iterations=400),
    "sorrtstar": dict(iterations=400), "aorrtc": dict(iterations=400),
    "fmt": dict(iterations=2000, num_samples=1000), "bfmt": dict(iterations=2000, num_samples=1000),
    "prm": dict(milestones=40), "prmstar": dict(milestones=40),   # reproducible, like iterations
}
DUBINS_OK = ("rrt", "rrtconnect", "kpiece1", "bitstar")


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def feasibility_defects(world, rows: np.ndarray, start: Pose, goal: Pose, step: float,
                        r_min: float | None) -> list[str]:
    """What is wrong with an SE(2) path, found without the world's collision query: the pose
    at every row (rows at most `step` apart) free in the world's blocked cells, curvature."""
    bad = []
    grid = world.occupancy()
    if rows.ndim != 2 or rows.shape[1] != 3:
        return [f"rows of shape {rows.shape}, not (N, 3)"]
    if math.dist(rows[0, :2], start) > 1e-9 or abs(wrap(rows[0, 2] - start.theta)) > 1e-6:
        bad.append(f"begins at {rows[0]}, not the start pose {start, start.theta}")
    if math.dist(rows[-1, :2], goal) > 1e-2 or (
            goal.theta is not None and abs(wrap(rows[-1, 2] - goal.theta)) > 1e-2):
        bad.append(f"ends at {rows[-1]}, not the goal pose {goal, goal.theta}")
    ds = np.hypot(*np.diff(rows[:, :2], axis=0).T)
    if ds.max() > step * (1 + 1e-9):
        bad.append(f"rows {ds.max():.4g} m apart, more than the step {step:.4g} m")
    if r_min is not None:
        dtheta = np.abs(wrap(np.diff(rows[:, 2])))
        moving = ds > 1e-9
        # A circular arc whose heading turns by d over a chord c has radius c / (2 sin(d / 2)).
        curvature = 2 * np.sin(dtheta[moving] / 2) / ds[moving]
        if (curvature > 1 / r_min + 1e-6).any():
            bad.append(f"curvature {curvature.max():.4g} above 1/r_min = {1 / r_min:.4g}")
        if (dtheta[~moving] > 1e-6).any():
            bad.append("turns on the spot")
    ix = ((rows[:, 0] - grid.xmin) / grid.resolution).astype(int)
    iy = ((rows[:, 1] - grid.ymin) / grid.resolution).astype(int)
    if ((ix < 0) | (iy < 0) | (ix >= grid.nx) | (iy >= grid.ny)).any():
        bad.append("leaves the grid")
    elif grid.blocked[iy, ix].any():
        k = int(np.argmax(grid.blocked[iy, ix]))
        bad.append(f"row {k} {rows[k]} is in a blocked cell")
    return bad


def plan(name, space, start=START, goal=GOAL, seed=1, **extra):
    world = navfw.create("world", "hw0")
    params = dict(BUDGETS[name], space=space, **extra)
    params.setdefault("time_limit", 60.0)   # iteration budgets stop these, not a loaded machine
    if space in spaces.CURVED:
        params.setdefault("turning_radius", R_MIN)
    planner = navfw.create("planner", name, **params)
    return world, planner.plan_problem(Problem(world, start, goal, 0.0, seed))


def test_checker_catches_tight_turns_and_obstacles():
    world = navfw.create("world", "hw0")
    t = np.linspace(0, math.pi / 2, 200)
    r = 0.1     # a quarter circle of radius 0.1 m: curvature 10 > 1 / 0.3
    rows = np.column_stack([2.45 + r * np.sin(t), -3.55 - r + r * np.cos(t), -t])
    s, g = Pose(*rows[0]), Pose(*rows[-1])
    assert not feasibility_defects(world, rows, s, g, 0.01, None)
    assert any("curvature" in d for d in feasibility_defects(world, rows, s, g, 0.01, R_MIN))
    grid = world.occupancy()
    iy, ix = np.argwhere(grid.blocked)[0]
    cx, cy = grid.center(ix, iy)
    line = np.column_stack([np.linspace(cx - 1, cx + 1, 401), np.full(401, cy), np.zeros(401)])
    found = feasibility_defects(world, line, Pose(*line[0]), Pose(*line[-1]), 0.01, R_MIN)
    assert any("blocked" in d for d in found)


@pytest.mark.parametrize("space", ["se2", "dubins", "reeds-shepp"])
@pytest.mark.parametrize("name", sorted(BUDGETS))
def test_every_fitting_planner_returns_a_feasible_pose_path(name, space):
    if space == "dubins" and name not in DUBINS_OK:
        pytest.skip("refused on dubins (tested below)")
    world, result = plan(name, space)
    if name in ("fmt", "bfmt") and space != "se2":
        # FMT*'s batch of samples rarely connects exact-arc motions; it must fail cleanly.
        assert result.status.value in ("solved", "timeout", "no_path"), result.message
        if not result.solved:
            return
    assert result.status.value == "solved", result.message
    step = result.stats.extra["readout_step"]
    assert step <= world.default_resolution / 2 + 1e-12
    r_min = R_MIN if space in spaces.CURVED else None
    assert not feasibility_defects(world, result.path, START, GOAL, step, r_min)
    assert result.stats.extra["space"] == space
    assert result.cost == pytest.approx(result.length)


@pytest.mark.parametrize("name", sorted(spaces.DUBINS_REFUSED & {"RRTstar", "PRM", "AORRTC", "LBKPIECE1"}))
def test_dubins_refuses_symmetric_planners_in_one_line(name, tmp_path):
    cli = {"RRTstar": "rrtstar", "PRM": "prm", "AORRTC": "aorrtc", "LBKPIECE1": "lbkpiece1"}[name]
    out = tmp_path / "out"
    r = run_cli("run", "--world", "hw0", "--planner", cli, "--robot", "bicycle",
                "--set", "planner.space=dubins", "--out", str(out))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "reeds-shepp" in lines[0] and "symmetric" in lines[0], r.stderr
    assert not out.exists()


@pytest.mark.slow
def test_curved_space_without_a_turning_radius_is_one_line(tmp_path):
    r = run_cli("run", "--world", "hw0", "--planner", "rrtconnect", "--set", "planner.space=dubins",
                "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "turning_radius" in r.stderr and "Traceback" not in r.stderr
    r = run_cli("run", "--world", "hw0", "--planner", "rrtconnect", "--robot", "unicycle",
                "--set", "planner.space=reeds-shepp", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "turns on the spot" in r.stderr


@pytest.mark.slow
def test_turning_radius_and_start_heading_come_from_the_run_s_robot(tmp_path):
    import json

    out = tmp_path / "o"
    r = run_cli("run", "--world", "hw0", "--case", "fine-a", "--planner", "rrtconnect",
                "--robot", "bicycle", "--set", "planner.space=dubins",
                "--set", "planner.iterations=3000", "--set", "planner.time_limit=60", "--out", str(out))
    assert r.returncode == 0, r.stderr
    plan_out = json.loads((out / "result.json").read_text())["plan"]
    bicycle = navfw.create("robot", "bicycle")
    assert plan_out["stats"]["turning_radius"] == pytest.approx(bicycle.turning_radius)
    rows = np.array(plan_out["path"])
    assert rows.shape[1] == 3 and rows[0, 2] == pytest.approx(-math.pi / 2)
    world = navfw.create("world", "hw0")
    goal = Pose(0.95, -1.55, rows[-1, 2])   # no goal heading: any one
    assert not feasibility_defects(world, rows, Pose(2.45, -3.55, -math.pi / 2), goal,
                                   plan_out["stats"]["readout_step"], bicycle.turning_radius)


def test_free_headings_start_and_end_at_any_heading():
    world, result = plan("rrtconnect", "reeds-shepp", start=Pose(2.45, -3.55), goal=Pose(0.95, -1.55))
    assert result.solved, result.message
    headings = spaces.headings(None)
    assert min(abs(wrap(result.path[0, 2] - h)) for h in headings) < 1e-9
    assert min(abs(wrap(result.path[-1, 2] - h)) for h in headings) < 1e-6


def test_pose_paths_are_reproducible_by_seed():
    _, a = plan("rrtconnect", "dubins", seed=3)
    _, b = plan("rrtconnect", "dubins", seed=3)
    _, c = plan("rrtconnect", "dubins", seed=4)
    assert np.array_equal(a.path, b.path)
    assert not np.array_equal(a.path, c.path)


# ---------------------------------------------------------------------------- control planners

CONTROL = {"control-rrt": 40000, "control-kpiece1": 40000, "control-est": 200000}
#: A short drive on hw0: leave facing up the free corridor and stop near (2.45, -2.6).
C_START, C_GOAL = Pose(2.45, -3.55, math.pi / 2), Pose(2.3, -2.7)


@pytest.mark.parametrize("robot_name", ["unicycle", "bicycle", "diffdrive"])
@pytest.mark.parametrize("name", sorted(CONTROL))
def test_control_plan_replayed_open_loop_reaches_the_goal(name, robot_name):
    """Plan with `name` for the noise-free `robot_name`, replay the controls open loop (in this
    process: the propagator reads and writes states through the space, so the binding's stale
    wrappers after many plans no longer matter; tests/test_se2_control.py mixes many plans)."""
    world = navfw.create("world", "hw0")
    robot = navfw.create("robot", robot_name, noise=0.0)
    planner = navfw.create("planner", name, iterations=CONTROL[name], time_limit=60.0,
                           goal_tolerance=0.2, **({"goal_bias": 0.2} if name == "control-rrt" else {}))
    planner.use_robot(robot)
    result = planner.plan_problem(Problem(world, C_START, C_GOAL, 0.0, 2))
    assert result.status.value == "solved", result.message
    controls = result.stats.extra["controls"]
    assert controls and all(len(c) == 3 and c[2] >= 1 for c in controls)
    fresh = navfw.create("robot", robot_name, noise=0.0)
    states = replay(fresh, fresh.initial_state(C_START, C_START.theta), controls)
    end = states[-1]
    assert math.dist((end.x, end.y), C_GOAL) <= 0.2 + 1e-9
    driven = np.array([[s.x, s.y, s.theta] for s in states])
    assert np.allclose(driven, result.path, atol=1e-9)       # the plan is what the robot does
    assert all(world.collision((s.x, s.y)) is None for s in states)
    if robot_name == "bicycle":   # never sharper than the car can steer
        ds = np.hypot(*np.diff(driven[:, :2], axis=0).T)
        k = 2 * np.sin(np.abs(wrap(np.diff(driven[:, 2])))[ds > 1e-9] / 2) / ds[ds > 1e-9]
        assert k.max() <= 1 / fresh.turning_radius + 1e-6


def test_control_goal_heading_is_reached_within_tolerance():
    world = navfw.create("world", "hw0")
    robot = navfw.create("robot", "unicycle", noise=0.0)
    goal = Pose(2.3, -2.7, math.pi)
    planner = navfw.create("planner", "control-rrt", iterations=40000, time_limit=60.0,
                           goal_tolerance=0.2, heading_tolerance=0.5, goal_bias=0.2)
    planner.use_robot(robot)
    result = planner.plan_problem(Problem(world, C_START, goal, 0.0, 5))
    assert result.solved, result.message
    end = replay(robot, robot.initial_state(C_START, C_START.theta), result.stats.extra["controls"])[-1]
    assert abs(wrap(end.theta - math.pi)) <= 0.5 + 1e-9
    assert math.dist((end.x, end.y), goal) <= 0.2 + 1e-9


def test_control_plans_are_reproducible_by_seed():
    world = navfw.create("world", "hw0")

    def once(seed):
        p = navfw.create("planner", "control-rrt", iterations=2000, robot="bicycle")
        return p.plan_problem(Problem(world, C_START, C_GOAL, 0.0, seed))

    a, b = once(7), once(7)
    assert a.stats.extra.get("controls") == b.stats.extra.get("controls")
    assert np.array_equal(a.path, b.path)


@pytest.mark.slow
def test_an_se2_plan_is_driven_and_replanned_in_interleave_mode(tmp_path):
    import json

    out = tmp_path / "o"
    r = run_cli("run", "--world", "hw0", "--robot", "unicycle", "--planner", "rrtconnect",
                "--set", "planner.space=se2", "--set", "planner.iterations=3000", "--set", "planner.time_limit=60",
                "--controller", "pure-pursuit", "--mode", "interleave", "--perturb", "20:0.2,0",
                "--out", str(out))
    assert r.returncode == 0, r.stderr
    result = json.loads((out / "result.json").read_text())
    assert result["status"] == "reached"
    assert result["replans"] >= 1          # the perturbation made it replan from a new pose


def test_a_box_footprint_is_planned_for_at_every_row():
    from navfw.footprint import Polygon

    world = navfw.create("world", "hw0")
    box = Polygon.box(0.3, 0.16)
    planner = navfw.create("planner", "rrtconnect", space="reeds-shepp", turning_radius=R_MIN,
                           iterations=3000, time_limit=60.0)
    result = planner.plan_problem(Problem(world, START, GOAL, seed=1, footprint=box))
    assert result.solved, result.message
    step = result.stats.extra["readout_step"]
    assert step <= box.smallest_dimension / 10 + 1e-12
    assert not feasibility_defects(world, result.path, START, GOAL, step, R_MIN)
    # the body, not only the reference point: points spread over the box at every row
    grid = world.occupancy()
    u, v = np.meshgrid(np.linspace(-0.15, 0.15, 7), np.linspace(-0.08, 0.08, 5))
    body = np.column_stack([u.ravel(), v.ravel()])
    for x, y, theta in result.path:
        c, s = math.cos(theta), math.sin(theta)
        pts = body @ np.array([[c, s], [-s, c]]) + (x, y)
        ix = ((pts[:, 0] - grid.xmin) / grid.resolution).astype(int)
        iy = ((pts[:, 1] - grid.ymin) / grid.resolution).astype(int)
        inside = (ix >= 0) & (iy >= 0) & (ix < grid.nx) & (iy < grid.ny)
        assert inside.all() and not grid.blocked[iy, ix].any(), (x, y, theta)


@pytest.mark.parametrize("space", ["dubins", "reeds-shepp"])
def test_curved_spaces_draw_their_tree_edges_as_the_curves_not_chords(space):
    _, result = plan("rrtconnect", space)
    d = result.drawing
    segments = np.asarray(d.edges)
    assert len(segments) > len(d.vertices)            # several pieces per edge
    # chains: a piece starts where the one before it ended (the same curve, piece by piece)
    joined = np.all(np.isclose(segments[1:, 0], segments[:-1, 1]), axis=1)
    starts = np.concatenate([[0], np.flatnonzero(~joined) + 1, [len(segments)]])
    chains = [segments[a:b] for a, b in zip(starts[:-1], starts[1:])]
    pieces = np.hypot(*(segments[:, 1] - segments[:, 0]).T)
    assert np.quantile(pieces, 0.9) <= 0.26 * R_MIN     # pieces of a quarter radius of curve
    # the curves turn no tighter than the turning radius, and some edges do turn (not chords)
    bent = 0
    vertices = {tuple(np.round(v, 6)) for v in np.asarray(d.vertices)}
    for c in chains:
        p = np.vstack([c[:, 0], c[-1:, 1]])
        for a, b, e in zip(p[:-2], p[1:-1], p[2:]):
            ab, be, ae = math.dist(a, b), math.dist(b, e), math.dist(a, e)
            area2 = abs((b[0] - a[0]) * (e[1] - a[1]) - (b[1] - a[1]) * (e[0] - a[0]))
            cusp = np.dot(b - a, e - b) < 0          # Reeds-Shepp reverses there
            if min(ab, be) < 1e-6 or area2 < 1e-12 or cusp or tuple(np.round(b, 6)) in vertices:
                continue          # straight, a cusp, or where two edges meet at a tree state
            radius = ab * be * ae / (2 * area2)
            assert radius > R_MIN * 0.98
            bent += radius < 10 * R_MIN
    assert bent > 10
