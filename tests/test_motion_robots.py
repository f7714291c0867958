"""Robots: exact arc integration, limits at every step, batch step = scalar step, bicycle geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.noise import Noise
from navfw.types import Command, RobotState


def zero():
    return Noise(np.random.default_rng(0))


def test_diffdrive_matches_closed_form_arc():
    robot = navfw.create("robot", "diffdrive", noise=0.0, wheel_accel_max=1e6)
    r, b = robot.params.wheel_radius, robot.params.track
    left, right = 3.0, 5.0
    v, w = r * (left + right) / 2, r * (right - left) / b
    state = RobotState(0.3, -0.2, 0.4)
    for _ in range(37):
        state = robot.step(state, Command(v, w), zero())
    t = 37 * robot.dt
    th0 = 0.4
    assert state.x == pytest.approx(0.3 + v / w * (math.sin(th0 + w * t) - math.sin(th0)), abs=1e-12)
    assert state.y == pytest.approx(-0.2 - v / w * (math.cos(th0 + w * t) - math.cos(th0)), abs=1e-12)
    assert math.cos(state.theta - (th0 + w * t)) == pytest.approx(1.0, abs=1e-12)
    assert (state.extra["wheel_left"], state.extra["wheel_right"]) == pytest.approx((left, right))


@pytest.mark.parametrize("w", [0.0, 1e-12, 1e-6])
def test_diffdrive_straight_line_limit(w):
    """No 0/0 near w = 0: the pose tends to the straight line (chord at the mean heading)."""
    robot = navfw.create("robot", "diffdrive", noise=0.0, wheel_accel_max=1e6)
    state = RobotState(0.0, 0.0, 1.0)
    for _ in range(10):
        state = robot.step(state, Command(0.2, w), zero())
    w_exact = state.w  # the wheel speeds quantise w slightly; use the one the robot drove
    mid = 1.0 + w_exact * 1.0 / 2
    assert state.x == pytest.approx(0.2 * math.cos(mid), abs=1e-12)
    assert state.y == pytest.approx(0.2 * math.sin(mid), abs=1e-12)


def random_commands(n, seed=3):
    rng = np.random.default_rng(seed)
    return [Command(float(v), float(w)) for v, w in zip(rng.uniform(-2, 2, n), rng.uniform(-8, 8, n))]


def test_diffdrive_limits_hold_every_step():
    robot = navfw.create("robot", "diffdrive", v_max=0.15, w_max=1.5)
    p = robot.params
    state, noise = robot.initial_state((0, 0)), Noise(np.random.default_rng(1))
    prev = (0.0, 0.0)
    for command in random_commands(400):
        state = robot.step(state, command, noise)
        wheels = (state.extra["wheel_left"], state.extra["wheel_right"])
        assert max(abs(wheels[0]), abs(wheels[1])) <= p.wheel_speed_max + 1e-9
        assert max(abs(wheels[0] - prev[0]), abs(wheels[1] - prev[1])) <= p.wheel_accel_max * p.dt + 1e-9
        assert abs(state.v) <= 0.15 + 1e-9 and abs(state.w) <= 1.5 + 1e-9
        prev = wheels


def test_unicycle_caps_and_limits_hold():
    robot = navfw.create("robot", "unicycle", v_max=0.3, w_max=1.0)
    p = robot.params
    state, noise = robot.initial_state((0, 0)), Noise(np.random.default_rng(1))
    for command in random_commands(300):
        new = robot.step(state, command, noise)
        assert abs(new.v) <= 0.3 and abs(new.w) <= 1.0
        assert abs(new.v - state.v) <= p.a_max * p.dt + 1e-12
        assert abs(new.w - state.w) <= p.alpha_max * p.dt + 1e-12
        state = new


@pytest.mark.parametrize("reverse", [False, True])
def test_bicycle_limits_and_turning_radius(reverse):
    robot = navfw.create("robot", "bicycle", noise=0.0, reverse=reverse)
    p = robot.params
    state, noise = robot.initial_state((0, 0)), zero()
    went_back = False
    for command in random_commands(500):
        new = robot.step(state, command, noise)
        steer0, steer = state.extra.get("steer", 0.0), new.extra["steer"]
        assert abs(steer) <= p.steer_max + 1e-12
        assert abs(steer - steer0) <= p.steer_rate_max * p.dt + 1e-12
        assert abs(new.v - state.v) <= p.a_max * p.dt + 1e-12 and abs(new.v) <= p.v_max + 1e-12
        assert reverse or new.v >= 0.0
        # Geometry from the poses alone: heading change <= arc length / minimum turning radius.
        chord = math.hypot(new.x - state.x, new.y - state.y)
        turn = abs(math.remainder(new.theta - state.theta, 2 * math.pi))
        arc = chord * (turn / 2) / math.sin(turn / 2) if turn > 1e-9 else chord
        assert turn <= arc / robot.turning_radius + 1e-9
        went_back |= (new.x - state.x) * math.cos(state.theta) + (new.y - state.y) * math.sin(state.theta) < -1e-9
        state = new
    assert went_back == reverse


def test_bicycle_cannot_turn_on_the_spot():
    robot = navfw.create("robot", "bicycle", noise=0.0)
    state = robot.initial_state((1.0, 2.0))
    for _ in range(50):
        state = robot.step(state, Command(0.0, 2.0), zero())
    assert (state.x, state.y, state.theta) == pytest.approx((1.0, 2.0, robot.params.heading))
    assert state.extra["steer"] == pytest.approx(robot.params.steer_max)


# step_batch == step per state, for every robot: the conformance kit (tests/test_kit_conformance.py).


def test_stall_reason_names_turning_radius():
    robot = navfw.create("robot", "bicycle")
    state = robot.initial_state((0.0, 0.0), heading=0.0)
    reason = robot.stall_reason(state, (0.0, 0.1))
    assert "inside the car's turning circle" in reason and f"{robot.turning_radius:.3f}" in reason
    assert navfw.create("robot", "diffdrive").stall_reason(state, (0.0, 0.1)) is None
