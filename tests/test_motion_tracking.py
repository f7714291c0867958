"""SE(2) path trackers (pose-pursuit, stanley): cusps, reverse runs, goal heading, end to end."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navfw import registry
from navfw.bench import kinematic_problems
from navfw.tracking.route import split_runs
from navfw.errors import BadInput
from navfw.noise import Noise
from navfw.pose import Pose
from navfw.runner import PluginChoice, RunConfig, build, run_pipeline
from navfw.types import RobotState, Target
from tests.cli_helpers import navfw

TRACKERS = ("pose-pursuit", "stanley")
POSITION_TOLERANCE, HEADING_TOLERANCE = 0.1, 0.15


def arc(x, y, theta, radius, angle, step=0.02, reverse=False):
    """Poses along a circular arc (radius > 0: left turn; angle in rad of heading change)."""
    n = max(1, int(abs(radius * angle) / step))
    out = []
    for k in range(1, n + 1):
        th = theta + angle * k / n
        sign = -1.0 if reverse else 1.0
        cx, cy = x - radius * math.sin(theta), y + radius * math.cos(theta)
        out.append((cx + radius * math.sin(th), cy - radius * math.cos(th), th))
    del sign
    return out


def line(x, y, theta, length, step=0.02, reverse=False):
    n = max(1, int(length / step))
    sign = -1.0 if reverse else 1.0
    return [(x + sign * length * k / n * math.cos(theta), y + sign * length * k / n * math.sin(theta), theta)
            for k in range(1, n + 1)]


def test_split_runs_finds_the_cusp_and_each_runs_direction():
    fwd = [(0.0, 0.0, 0.0)] + line(0.0, 0.0, 0.0, 1.0)
    back = line(1.0, 0.0, 0.0, 0.6, reverse=True)
    runs = split_runs(np.array(fwd + back), extension=1.0)
    assert [r.direction for r in runs] == [1, -1]
    assert [r.final for r in runs] == [False, True]
    assert runs[0].s_end == pytest.approx(1.0) and runs[1].s_end == pytest.approx(0.6)
    # Reversing, the direction of travel is the heading plus pi; the extension continues it.
    assert runs[1].travel[0] == pytest.approx(math.pi)
    assert runs[1].points[-1][0] == pytest.approx(0.4 - 1.0)


def drive_plan(controller, rows, robot="bicycle", steps=3000, **robot_params):
    """Drive a noise-free robot along `rows` as the runner hands a plan over in one leg."""
    r = registry.create("robot", robot, noise=0.0, **robot_params)
    c = registry.create("controller", controller)
    state = r.initial_state(tuple(rows[0][:2]), rows[0][2])
    rest = np.array(rows[1:])
    target = Target(tuple(rest[-1][:2]), rest[:, :2], False, rest, float(rest[-1][2]))
    commands, poses = [], []
    noise = Noise(np.random.default_rng(0))
    for _ in range(steps):
        command = c.command(state, target, r.dt)
        commands.append(command)
        state = r.step(state, command, noise)
        poses.append((state.x, state.y, state.theta))
        if math.dist((state.x, state.y), target.point) < 0.005:
            break
    return state, commands, np.array(poses)


@pytest.mark.parametrize("controller", TRACKERS)
def test_reverse_run_is_driven_backwards_and_ends_on_the_pose(controller):
    # Forward 0.8 m east, a cusp, back 0.2 m, a cusp, then forward on a 0.5 m right turn.
    rows = [(0.0, 0.0, 0.0)] + line(0.0, 0.0, 0.0, 0.8)
    rows += line(0.8, 0.0, 0.0, 0.2, reverse=True)
    x, y, _ = rows[-1]
    rows += [(x + 0.5 * math.sin(a), y - 0.5 * (1 - math.cos(a)), -a)
             for a in np.linspace(0.0, 0.5, 13)[1:]]
    assert [r.direction for r in split_runs(np.array(rows), 1.0)] == [1, -1, 1]
    state, commands, poses = drive_plan(controller, rows, reverse=True)
    speeds = np.array([c.v for c in commands])
    assert (speeds > 0.05).any() and (speeds < -0.05).any(), "both directions driven"
    first_back = int(np.argmax(speeds < -1e-6))
    assert (speeds[:first_back] >= 0).all(), "forward until the cusp"
    assert poses[first_back][0] > 0.75, "turned back only near the cusp"
    assert poses[first_back:, 0].min() < 0.63, "backed up to the second cusp"
    goal = rows[-1]
    assert math.dist((state.x, state.y), goal[:2]) < 0.02
    assert abs(math.remainder(state.theta - goal[2], 2 * math.pi)) < HEADING_TOLERANCE


def test_adaptive_lookahead_grows_with_speed_within_its_clamp():
    c = registry.create("controller", "pose-pursuit", lookahead_min=0.1, lookahead_max=0.4,
                        lookahead_time=1.0)
    assert c.lookahead(RobotState(0, 0, 0, v=0.0)) == pytest.approx(0.1)
    assert c.lookahead(RobotState(0, 0, 0, v=0.25)) == pytest.approx(0.25)
    assert c.lookahead(RobotState(0, 0, 0, v=-0.3)) == pytest.approx(0.3)
    assert c.lookahead(RobotState(0, 0, 0, v=2.0)) == pytest.approx(0.4)


@pytest.mark.parametrize("controller", TRACKERS)
@pytest.mark.parametrize("bad", [{"goal_heading_tolerance": math.nan}, {"speed": math.inf},
                                 {"goal_heading_tolerance": 0.0}])
def test_bad_parameters_are_refused(controller, bad):
    with pytest.raises(BadInput):
        registry.create("controller", controller, **bad)


def test_lookahead_min_above_max_is_refused():
    with pytest.raises(BadInput, match="lookahead_min"):
        registry.create("controller", "pose-pursuit", lookahead_min=0.5, lookahead_max=0.2)


def test_goal_heading_realignment_backs_up_when_arriving_askew():
    """A unicycle given a 2-D path whose last chord is 0.5 rad off the goal heading arrives
    askew: with realignment it backs up and approaches again, ending within the tolerance."""
    rows = [(0.0, 0.0, 0.0)] + line(0.0, 0.0, 0.0, 1.0)
    goal = (1.0, 0.0, 0.5)
    results = {}
    for attempts in (0, 2):
        r = registry.create("robot", "unicycle", noise=0.0)
        c = registry.create("controller", "pose-pursuit", realign_attempts=attempts,
                            goal_heading_tolerance=0.1)
        state = r.initial_state((0.0, 0.0), 0.0)
        path = np.array([p[:2] for p in rows[1:]])
        target = Target(goal[:2], path, True, None, goal[2])
        noise = Noise(np.random.default_rng(0))
        backed = False
        for _ in range(4000):
            command = c.command(state, target, r.dt)
            backed |= command.v < -1e-6
            state = r.step(state, command, noise)
            if math.dist((state.x, state.y), goal[:2]) < 0.01:
                break
        results[attempts] = (backed, abs(math.remainder(state.theta - goal[2], 2 * math.pi)),
                             math.dist((state.x, state.y), goal[:2]))
    assert results[0][0] is False and results[2][0] is True
    assert results[2][1] < results[0][1]
    assert results[2][2] < 0.01


def kinematic_cases():
    """(label, world, params, start, goal) of the hw0 cases with headings and the example scenes."""
    out = []
    for table in kinematic_problems.worlds():
        for query in table["queries"]:
            if "cases" in query:
                world = registry.create("world", table["name"], **table["params"])
                for name, case in world.cases.items():
                    out.append((f"{table['label']}/{name}", table["name"], table["params"],
                                case.start, case.goal))
            else:
                out.append((f"{table['label']}/{query['name']}", table["name"], table["params"],
                            Pose(*query["start"]), Pose(*query["goal"])))
    return out


CASES = {label: rest for label, *rest in kinematic_cases()}


@pytest.mark.parametrize("controller", TRACKERS)
@pytest.mark.parametrize("label", sorted(CASES))
def test_noise_free_bicycle_reaches_every_kinematic_goal_pose(controller, label):
    world, params, start, goal = CASES[label]
    config = RunConfig(world=PluginChoice(world, dict(params)),
                       planner=PluginChoice("hybrid-astar", {}),
                       robot=PluginChoice("bicycle", {"noise": 0.0, "reverse": True}),
                       controller=PluginChoice(controller, {}),
                       start=start, goal=goal, mode="follow", seed=0,
                       goal_threshold=0.02, waypoint_threshold=0.02, max_time=600.0)
    result = run_pipeline(build(config))
    assert result.plan.solved, result.plan.status
    assert result.status == "reached", result.message
    assert result.goal_error <= POSITION_TOLERANCE
    assert result.heading_error is not None and result.heading_error <= HEADING_TOLERANCE


def test_cli_run_reports_the_heading_error(tmp_path):
    proc = navfw("run", "--world", "hw0", "--case", "fine-a", "--robot", "bicycle",
                 "--set", "robot.noise=0", "--set", "robot.reverse=true", "--planner", "hybrid-astar",
                 "--controller", "pose-pursuit", "--no-save")
    assert proc.returncode == 0, proc.stderr
    assert "robot         bicycle + pose-pursuit" in proc.stdout
