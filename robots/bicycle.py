"""Kinematic bicycle (car-like): (v, w) become a speed and a saturated, rate-limited steering angle.

The reference point is the rear axle: x' = v cos th, y' = v sin th, th' = v tan(delta) / L.
The commanded curvature w / v gives the steering angle, which saturates at steer_max, so
the car cannot turn on the spot: its tightest turn has radius L / tan(steer_max). Speed and
steering are constant over a step, so the pose is integrated exactly on that step's arc.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from navfw.interfaces import Robot, RobotParams
from navfw.noise import Noise
from navfw.params import param
from navfw.types import Command, Point, RobotState
from navfw.motion.kinematics import arc_step, arc_step_array, limit, limit_array

#: Below this speed the commanded curvature w / v is taken as a full-lock request.
_CREEP = 1e-9


@dataclass(frozen=True)
class BicycleParams(RobotParams):
    """RobotParams (dt, heading, radius, footprint) and the bicycle model's own."""

    wheelbase: float = param(0.2, "distance between the axles in metres", low=1e-4, high=20.0)
    steer_max: float = param(0.6, "maximum steering angle in radians", low=1e-3, high=1.5)
    steer_rate_max: float = param(1.5, "maximum steering rate in rad/s", low=1e-6)
    a_max: float = param(0.288, "maximum linear acceleration in m/s^2", low=1e-6)
    v_max: float = param(0.5, "linear speed cap in m/s (also when reversing)", low=1e-6)
    reverse: bool = param(False, "whether the car may drive backwards (otherwise v >= 0)")
    noise: float = param(0.1, "std of the multiplicative noise on speed and steering angle (0 = off)",
                         low=0.0, high=10.0)


class Bicycle(Robot):
    """Kinematic bicycle: wheelbase, steering angle and rate limits; cannot turn on the spot."""

    Params = BicycleParams
    noise_dims = 2

    def speed_caps(self) -> tuple[float | None, float | None]:
        return self.params.v_max, None      # the turn rate follows from the steering limits

    @property
    def can_reverse(self) -> bool:
        """Only with `reverse` set (otherwise v >= 0)."""
        return bool(self.params.reverse)

    @property
    def turning_radius(self) -> float:
        return self.params.wheelbase / math.tan(self.params.steer_max)

    def steer_target(self, v: float, w: float) -> float:
        """The steering angle for curvature w / v at speed v, saturated at steer_max."""
        p = self.params
        if abs(v) > _CREEP:
            delta = math.atan(p.wheelbase * w / v)
        else:
            delta = math.copysign(p.steer_max, w) if w != 0.0 else 0.0
        return max(-p.steer_max, min(p.steer_max, delta))

    def step(self, state: RobotState, command: Command, noise: Noise) -> RobotState:
        p = self.params
        dt = p.dt
        target_v = command.v if p.reverse or command.v > 0.0 else 0.0
        v = limit(target_v, state.v, p.a_max, dt, p.v_max)
        steer0 = state.extra.get("steer", 0.0)
        steer = limit(self.steer_target(v, command.w), steer0, p.steer_rate_max, dt, p.steer_max)
        e_v = noise.normal(p.noise)
        e_steer = noise.normal(p.noise)
        v_actual = v * (1.0 + e_v)
        w_actual = v_actual * math.tan(steer * (1.0 + e_steer)) / p.wheelbase
        x, y, theta = arc_step(state.x, state.y, state.theta, v_actual, w_actual, dt)
        return RobotState(x, y, theta, v, v * math.tan(steer) / p.wheelbase, {"steer": steer})

    def step_batch(self, states: dict[str, np.ndarray], command: Command,
                   normals: np.ndarray) -> dict[str, np.ndarray]:
        p = self.params
        dt = p.dt
        target_v = command.v if p.reverse or command.v > 0.0 else 0.0
        v = limit_array(target_v, states["v"], p.a_max, dt, p.v_max)
        moving = np.abs(v) > _CREEP
        lock = math.copysign(p.steer_max, command.w) if command.w != 0.0 else 0.0
        wanted = np.where(moving, np.arctan(p.wheelbase * command.w / np.where(moving, v, 1.0)), lock)
        wanted = np.clip(wanted, -p.steer_max, p.steer_max)
        steer0 = states.get("steer", np.zeros_like(v))
        steer = limit_array(wanted, steer0, p.steer_rate_max, dt, p.steer_max)
        v_actual = v * (1.0 + p.noise * normals[:, 0])
        w_actual = v_actual * np.tan(steer * (1.0 + p.noise * normals[:, 1])) / p.wheelbase
        x, y, theta = arc_step_array(states["x"], states["y"], states["theta"], v_actual, w_actual, dt)
        return {"x": x, "y": y, "theta": theta, "v": v, "w": v * np.tan(steer) / p.wheelbase,
                "steer": steer}

    def stall_reason(self, state: RobotState, point: Point) -> str | None:
        r = self.turning_radius
        s, c = math.sin(state.theta), math.cos(state.theta)
        inside = any(math.dist(point, (state.x + side * r * -s, state.y + side * r * c)) < r
                     for side in (1.0, -1.0))
        where = ("it lies inside the car's turning circle" if inside
                 else "the car overshoots it and cannot turn tightly enough to come back onto it")
        return f"{self.label()}: {where} (minimum turning radius {r:.3f} m)"
