"""Car-like followers at the goal: a plan that ends reversing after a cusp (the Reeds-Shepp
wiggle it leaves), realigning on the side the plan arrives from, and stall messages that say
what the follower was doing."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from navfw import registry
from navfw.noise import Noise
from navfw.runner import PluginChoice, RunConfig, build, run_pipeline
from navfw.tracking.route import split_runs
from navfw.types import Target

TRACKERS = ("pose-pursuit", "stanley")


def cusp_plan() -> np.ndarray:
    """Forward 1 m, a left turn onto heading 1.1, a cusp, 0.35 m reversing onto heading pi/2,
    then the 1 cm forward wiggle a Reeds-Shepp shot leaves at the goal (the warehouse case)."""
    rows = [(0.0, 0.0, 0.0)]

    def go(length: float, curvature: float, sign: int, ds: float = 0.02) -> None:
        n = max(1, int(round(length / ds)))
        for _ in range(n):
            x, y, th = rows[-1]
            d = sign * length / n
            th2 = th + d * curvature
            mid = 0.5 * (th + th2)
            rows.append((x + d * math.cos(mid), y + d * math.sin(mid), th2))

    go(1.0, 0.0, 1)
    go(1.1 / 1.25, 1.25, 1)
    go(0.35, -0.47 / 0.35, -1)
    go(0.01, 0.0, 1)
    return np.array(rows)


def behind(goal: np.ndarray, x: float, y: float) -> float:
    """How far (x, y) lies behind the goal pose along its heading (negative: in front)."""
    return -((x - goal[0]) * math.cos(goal[2]) + (y - goal[1]) * math.sin(goal[2]))


def drive(controller: str, seed: int, rows: np.ndarray) -> tuple[float, float, float]:
    """(goal distance, heading error, deepest point behind the goal within 0.6 m of it) after a
    noisy car (wheelbase 0.5 m, steer_max 0.6, reversing) drives `rows` as the runner hands them
    over: the plan, then the final leg."""
    robot = registry.create("robot", "bicycle", wheelbase=0.5, steer_max=0.6, reverse=True, noise=0.1)
    c = registry.create("controller", controller)
    state = robot.initial_state(tuple(rows[0][:2]), rows[0][2])
    rest, goal = rows[1:], rows[-1]
    noise = Noise(np.random.default_rng(seed))
    deepest = -math.inf
    for target in (Target(tuple(goal[:2]), rest[:, :2], False, rest, float(goal[2])),
                   Target(tuple(goal[:2]), None, True, None, float(goal[2]))):
        for _ in range(3000):
            state = robot.step(state, c.command(state, target, robot.dt), noise)
            d = math.dist((state.x, state.y), goal[:2])
            if d < 0.6:
                deepest = max(deepest, behind(goal, state.x, state.y))
            if not target.final and c.passed(state, target):
                break
            if target.final and d < 0.005 and not c.maneuvering():
                break
    return (math.dist((state.x, state.y), goal[:2]),
            abs(math.remainder(state.theta - goal[2], 2 * math.pi)), deepest)


def test_a_final_wiggle_after_a_cusp_is_folded_into_the_run_before():
    rows = cusp_plan()
    assert [r.direction for r in split_runs(rows, 1.0)] == [1, -1, 1]
    runs = split_runs(rows, 1.0, min_final=0.03)
    assert [r.direction for r in runs] == [1, -1] and runs[-1].final
    assert runs[-1].points[-2] == pytest.approx(tuple(rows[-1][:2]))
    assert runs[-1].travel[-2] == pytest.approx(rows[-1][2] + math.pi)
    # A real last run is kept.
    assert len(split_runs(rows[:-1], 1.0, min_final=0.03)) == 2


@pytest.mark.parametrize("controller", TRACKERS)
def test_a_plan_ending_reversing_is_finished_on_the_side_it_arrives_from(controller):
    """The warehouse case in small: the goal pose backs onto a rack (0.22 m of room behind it).
    Realigning along the forward wiggle backed 0.5 m behind the goal (into the rack); the
    robot now reaches the pose within 5 mm without going more than 5 cm further behind it than
    the plan itself does."""
    rows = cusp_plan()
    goal = rows[-1]
    plan_deepest = max(behind(goal, x, y) for x, y, _ in rows if math.dist((x, y), goal[:2]) < 0.6)
    for seed in range(4):
        distance, heading, deepest = drive(controller, seed, rows)
        assert distance < 0.005, (seed, distance)
        assert heading < 0.1, (seed, heading)
        assert deepest < plan_deepest + 0.05, (seed, deepest, plan_deepest)


def stuck_run(controller: str):
    """hw0 fine-a with a forward-only car and its re-approach loops switched off: the plan ends
    on a turn at the car's minimum radius, and the noisy car misses the goal by about a
    centimetre (threshold 5 mm) with no way to correct."""
    return run_pipeline(build(RunConfig(
        world=PluginChoice("hw0"), case="fine-a", planner=PluginChoice("hybrid-astar"),
        robot=PluginChoice("bicycle"), controller=PluginChoice(controller, {"loop_attempts": 0}),
        mode="follow", seed=1, stall_time=5.0)))


def test_a_forward_only_car_that_stalls_says_what_pure_pursuit_was_doing():
    message = stuck_run("pure-pursuit").message
    found = re.match(r"the robot stopped converging on the goal \(0.95, -1.55\), closest (0\.0\d+) m "
                     r"\(threshold 0.005 m\): ", message)
    assert found, message
    assert "controller 'pure-pursuit': pursuing the end of the path" in message
    # Remedies for this run: its loops back on, or the threshold it met; not a list of every
    # remedy there is (it is already a path follower).
    assert "Remedies: --set controller.loop_attempts=3" in message
    need = f"{math.ceil(float(found.group(1)) * 1000) / 1000:g}"
    assert f"--waypoint-threshold {need} --goal-threshold {need} or more" in message
    assert "a path follower" not in message and len(message) < 400, message


@pytest.mark.slow
def test_a_forward_only_car_that_stalls_says_what_pose_pursuit_was_doing():
    message = stuck_run("pose-pursuit").message
    assert "controller 'pose-pursuit': driving forward onto the goal" in message
    assert "the robot cannot back up to realign" in message
    assert "Remedies: --set controller.loop_attempts=3" in message and len(message) < 400, message


@pytest.mark.parametrize("seed", [1, pytest.param(2, marks=pytest.mark.slow)])
def test_a_reversing_car_reaches_the_fine_a_goal_with_pure_pursuit(seed):
    result = run_pipeline(build(RunConfig(
        world=PluginChoice("hw0"), case="fine-a", planner=PluginChoice("hybrid-astar"),
        robot=PluginChoice("bicycle", {"reverse": True}), controller=PluginChoice("pure-pursuit"),
        mode="follow", seed=seed)))
    assert result.status == "reached", result.message


@pytest.fixture(scope="module")
def warehouse_png(tmp_path_factory):
    """The issue's 1500 x 1500, 0.05 m warehouse (navfw.se2.maps.warehouse, seed 0) as a PNG."""
    from PIL import Image
    from navfw.se2.maps import warehouse
    path = tmp_path_factory.mktemp("warehouse") / "warehouse.png"
    blocked = warehouse(75.0, 0.05, 0)
    Image.fromarray(np.where(blocked[::-1], 0, 255).astype(np.uint8)).save(path)
    return path


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_issue_warehouse_query_ends_on_the_goal_pose(warehouse_png, seed):
    """Issue 21's reproduction: the Reeds-Shepp plan ends reversing onto a goal 0.22 m of room in
    front of a rack, then a 1 cm wiggle; pose-pursuit used to back into the rack realigning."""
    result = run_pipeline(build(RunConfig(
        world=PluginChoice("image", {"file": str(warehouse_png), "resolution": 0.05, "inflation": 0.1}),
        planner=PluginChoice("hybrid-astar", {"space": "reeds-shepp"}),
        robot=PluginChoice("bicycle", {"wheelbase": 0.5, "steer_max": 0.6, "radius": 0.3, "reverse": True}),
        controller=PluginChoice("pose-pursuit"), mode="follow", seed=seed,
        start=(10.07, 49.96, -math.pi / 2), goal=(48.24, 45.92, math.pi / 2))))
    assert result.status == "reached", result.message
    assert result.heading_error < 0.1
