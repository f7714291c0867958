"""Controllers on every robot: hw0 fine cases reached, limits held at every step of the run,
PID anti-windup and derivative on measurement, pure-pursuit geometry and path hand-over."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.runner import PluginChoice, RunConfig, build, run_pipeline
from navfw.types import RobotState, Target
from navfw.controllers.pure_pursuit import track

FINE = ("fine-a", "fine-b", "fine-c")


def drive(robot, controller, case, **config):
    """Run a case and record every state the robot produced (limits are checked on those)."""
    p = build(RunConfig(case=case, robot=PluginChoice(robot), controller=PluginChoice(controller), **config))
    states = [p.robot.initial_state(p.start)]
    step = p.robot.step

    def recording(state, command, noise):
        new = step(state, command, noise)
        states.append(new)
        return new

    p.robot.step = recording
    return p, run_pipeline(p), states


def check_limits(robot, states):
    p = robot.params
    dt = p.dt
    for a, b in zip(states, states[1:]):
        if robot.name == "diffdrive":
            wl, wr = b.extra["wheel_left"], b.extra["wheel_right"]
            al, ar = a.extra.get("wheel_left", 0.0), a.extra.get("wheel_right", 0.0)
            assert max(abs(wl), abs(wr)) <= p.wheel_speed_max + 1e-9
            assert max(abs(wl - al), abs(wr - ar)) <= p.wheel_accel_max * dt + 1e-9
        else:
            assert abs(b.v - a.v) <= p.a_max * dt + 1e-9 and 0.0 <= b.v <= p.v_max + 1e-9
            assert abs(b.extra["steer"]) <= p.steer_max + 1e-12
            assert abs(b.extra["steer"] - a.extra.get("steer", 0.0)) <= p.steer_rate_max * dt + 1e-9


@pytest.mark.parametrize("robot,controller", [("diffdrive", "pid"), ("diffdrive", "pure-pursuit"),
                                              ("bicycle", "pure-pursuit")])
@pytest.mark.parametrize("case", FINE)
def test_fine_cases_reached_within_limits(robot, controller, case):
    p, result, states = drive(robot, controller, case)
    assert result.status == "reached", result.message
    assert result.goal_error <= 0.005 + 1e-9
    assert result.collision is None
    assert len(states) == result.steps + 1
    check_limits(p.robot, states)


def test_bicycle_with_pid_reports_the_turning_radius():
    p, result, states = drive("bicycle", "pid", "fine-a")
    assert result.status == "stuck"
    assert "minimum turning radius" in result.message and f"{p.robot.turning_radius:.3f}" in result.message
    check_limits(p.robot, states)


def test_bicycle_follow_mode_and_noise_free_geometry():
    """Noise off: every recorded step turns no tighter than the bicycle's minimum radius."""
    p, result, _ = drive("bicycle", "pure-pursuit", "fine-c", mode="follow")
    assert result.status == "reached", result.message
    p = build(RunConfig(case="fine-c", robot=PluginChoice("bicycle", {"noise": 0.0}),
                        controller=PluginChoice("pure-pursuit")))
    result = run_pipeline(p)
    assert result.status == "reached", result.message
    traj = result.trajectory
    chord = np.hypot(*np.diff(traj[:, 1:3], axis=0).T)
    turn = np.abs(np.remainder(np.diff(traj[:, 3]) + np.pi, 2 * np.pi) - np.pi)
    arc = np.where(turn > 1e-9, chord * (turn / 2) / np.sin(np.maximum(turn, 1e-9) / 2), chord)
    assert np.all(turn <= arc / p.robot.turning_radius + 1e-9)


def test_interleave_passes_the_remaining_path_and_falls_back_to_waypoints():
    seen = []

    def spy(p):
        command = p.controller.command

        def wrapped(state, target, dt):
            seen.append(target.path)
            return command(state, target, dt)
        p.controller.command = wrapped

    for planner in ("astar", "astar-online"):
        seen.clear()
        p = build(RunConfig(case="fine-a", planner=PluginChoice(planner), controller=PluginChoice("pure-pursuit")))
        spy(p)
        result = run_pipeline(p)
        assert result.status == "reached", result.message
        paths = [s for s in seen if s is not None]
        if planner == "astar":
            assert len(paths) > 0.5 * len(seen)
            assert all(np.allclose(s[-1], p.goal, atol=0.051) for s in paths)
            assert result.replans == 0  # passing a waypoint is not a displacement
        else:
            assert not paths  # online A* only knows the next waypoint


def test_pid_anti_windup_and_no_derivative_kick():
    c = navfw.create("controller", "pid", ki_heading=1.0, integral_max=0.3, w_max=0.5)
    state = RobotState(0.0, 0.0, 0.0)
    behind = Target((-1.0, 0.01))
    for _ in range(200):  # saturated the whole time: the integrator must not wind up
        cmd = c.command(state, behind, 0.1)
        assert abs(cmd.w) <= 0.5
    assert abs(c._heading_i) <= 1e-12  # saturated from the first step: nothing integrated
    # A new target at the same measured heading: no derivative kick, integrals restart.
    c = navfw.create("controller", "pid", kd_heading=5.0, w_max=10.0)
    c.command(state, Target((1.0, 0.0)), 0.1)
    cmd = c.command(state, Target((1.0, 1.0)), 0.1)
    assert cmd.w == pytest.approx(c.params.kp_heading * math.pi / 4)


def test_pid_distance_integral_unwinds_after_overshoot():
    c = navfw.create("controller", "pid", ki_distance=1.0, integral_max=10.0)
    target = Target((1.0, 0.0))
    for x in np.linspace(0.0, 0.9, 10):
        c.command(RobotState(x, 0.0, 0.0), target, 0.1)
    before = c._distance_i
    for _ in range(5):  # past the target, facing away from it: signed distance is negative
        c.command(RobotState(1.2, 0.0, 0.0), target, 0.1)
    assert c._distance_i < before


def test_pure_pursuit_lookahead_point_and_curvature():
    path = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    tr = track(path, 0.3, 0.1, 0.5, 10.0)
    assert tr.point == pytest.approx((0.3 + math.sqrt(0.25 - 0.01), 0.0))
    assert tr.remaining == pytest.approx(2.0 - tr.point[0]) and tr.offset == pytest.approx(0.1)
    c = navfw.create("controller", "pure-pursuit", lookahead=0.5, curvature_slowdown=0.0, speed=0.2)
    cmd = c.command(RobotState(0.3, 0.1, 0.0), Target((0.0, 0.0), path), 0.1)
    # Arc through the look-ahead point tangent to the heading: curvature 2 * dy_local / D^2.
    assert cmd.w / cmd.v == pytest.approx(2 * -0.1 / 0.25)
    assert c.passed(RobotState(1.05, 0.02, 0.0), Target((1.0, 0.0), path[1:]))
    assert not c.passed(RobotState(0.95, 0.02, 0.0), Target((1.0, 0.0), path[1:]))
    assert not c.passed(RobotState(1.05, 0.02, 0.0), Target((2.0, 0.0), path[2:]))  # the end: reach it


def test_pure_pursuit_speed_scaled_lookahead_and_goal_slowdown():
    c = navfw.create("controller", "pure-pursuit", lookahead=0.2, lookahead_time=2.0)
    assert c.lookahead(RobotState(0, 0, 0, v=0.05)) == 0.2
    assert c.lookahead(RobotState(0, 0, 0, v=0.3)) == pytest.approx(0.6)
    near = c.command(RobotState(0.98, 0.0, 0.0), Target((1.0, 0.0)), 0.1)
    assert near.v == pytest.approx(c.params.stop_gain * 0.02)


@pytest.mark.parametrize("robot", ["unicycle", "bicycle"])
def test_coarse_b_tracks_the_segment_from_the_start(robot):
    """coarse-b's first waypoint lies diagonally past a landmark 0.6 m from the start, on a grid
    with no inflation: the robot must follow the start->waypoint segment, not cut towards the
    second waypoint (which runs it into the landmark)."""
    p, result, states = drive(robot, "pure-pursuit", "coarse-b")
    assert result.status == "reached", result.message
    assert result.collision is None
