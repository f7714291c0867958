"""The unicycle: closed-form motion without noise, limits at every step, seeded noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

import navfw
from navfw.noise import streams
from navfw.types import Command, RobotState


def test_zero_noise_straight_line_matches_closed_form():
    robot = navfw.create("robot", "unicycle", noise=0.0, heading=0.3)
    noise = streams(0, ("robot",))["robot"]
    state = robot.initial_state((1.0, 2.0))
    a, dt = robot.params.a_max, robot.params.dt
    for _ in range(50):
        state = robot.step(state, Command(10.0, 0.0), noise)
    # v ramps up by a*dt each step: v_k = k*a*dt, and x uses v of the step it was set in.
    distance = sum(k * a * dt * dt for k in range(1, 51))
    assert state.x == pytest.approx(1.0 + distance * math.cos(0.3), abs=1e-12)
    assert state.y == pytest.approx(2.0 + distance * math.sin(0.3), abs=1e-12)
    assert state.theta == pytest.approx(0.3) and state.v == pytest.approx(50 * a * dt)


def test_constant_command_within_limits_turns_on_a_circle():
    robot = navfw.create("robot", "unicycle", noise=0.0, heading=0.0)
    noise = streams(0, ("robot",))["robot"]
    state = RobotState(0.0, 0.0, 0.0, v=0.2, w=0.5)
    for _ in range(200):
        state = robot.step(state, Command(0.2, 0.5), noise)
    assert state.theta == pytest.approx((200 * 0.05 + math.pi) % (2 * math.pi) - math.pi)


def test_acceleration_limits_and_caps_hold_at_every_step():
    robot = navfw.create("robot", "unicycle", noise=0.1, v_max=0.4, w_max=1.0)
    noise = streams(1, ("robot",))["robot"]
    rng = np.random.default_rng(0)
    state = robot.initial_state((0.0, 0.0))
    p = robot.params
    for _ in range(500):
        new = robot.step(state, Command(*rng.uniform(-5, 5, 2)), noise)
        assert abs(new.v - state.v) <= p.a_max * p.dt + 1e-12
        assert abs(new.w - state.w) <= p.alpha_max * p.dt + 1e-12
        assert abs(new.v) <= 0.4 and abs(new.w) <= 1.0
        state = new


def test_same_seed_same_trajectory_different_seed_different():
    def drive(seed):
        robot = navfw.create("robot", "unicycle")
        noise = streams(seed, ("robot",))["robot"]
        state = robot.initial_state((0.0, 0.0))
        out = []
        for _ in range(100):
            state = robot.step(state, Command(0.3, 0.2), noise)
            out.append((state.x, state.y, state.theta))
        return out
    assert drive(5) == drive(5)
    assert drive(5) != drive(6)
