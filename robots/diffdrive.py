"""Differential drive: (v, w) become left/right wheel speeds with per-wheel limits and noise.

Wheel speeds are capped (scaling both wheels keeps the commanded curvature), then both move
towards their targets by the same fraction of the way, chosen so neither wheel changes faster
than its acceleration limit: every intermediate (v, w) lies between the previous and the
commanded one, so the body caps hold at every step. The pose is integrated exactly on the arc
the (noisy) constant wheel speeds drive over dt.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from navfw.interfaces import Robot, RobotParams
from navfw.noise import Noise
from navfw.params import param
from navfw.types import Command, RobotState
from navfw.motion.kinematics import arc_step, arc_step_array


@dataclass(frozen=True)
class DiffDriveParams(RobotParams):
    """RobotParams (dt, heading, radius, footprint) and the diffdrive model's own."""

    wheel_radius: float = param(0.033, "wheel radius in metres", low=1e-4, high=10.0)
    track: float = param(0.16, "track width (distance between the wheels) in metres",
                         low=1e-4, high=10.0)
    wheel_speed_max: float = param(6.67, "wheel speed cap in rad/s (0.22 m/s at the rim by default)",
                                   low=1e-6)
    wheel_accel_max: float = param(8.7, "wheel angular acceleration limit in rad/s^2", low=1e-6)
    noise: float = param(0.1, "std of the multiplicative noise on each wheel's speed (0 = off)",
                         low=0.0, high=10.0)
    v_max: float | None = param(None, "linear speed cap in m/s (none = only the wheel cap)",
                                type=float, low=0.0)
    w_max: float | None = param(None, "angular speed cap in rad/s (none = only the wheel cap)",
                                type=float, low=0.0)


class DiffDrive(Robot):
    """Differential drive: wheel radius, track width, per-wheel speed/acceleration limits and noise."""

    Params = DiffDriveParams
    noise_dims = 2

    def speed_caps(self) -> tuple[float | None, float | None]:
        return self.params.v_max, self.params.w_max

    def speed_limits(self, v: float, w: float) -> tuple[float, float]:
        """The wheel cap bounds both: |v| by the wheels' rim speed, |w| by the rim speed
        difference across the track."""
        p = self.params
        rim = p.wheel_speed_max * p.wheel_radius
        return min(v, rim), min(w, 2.0 * rim / p.track)

    def wheel_targets(self, v: float, w: float) -> tuple[float, float]:
        """(left, right) wheel speeds in rad/s for a body command, after every cap."""
        p = self.params
        if p.v_max is not None:
            v = max(-p.v_max, min(p.v_max, v))
        if p.w_max is not None:
            w = max(-p.w_max, min(p.w_max, w))
        half = 0.5 * p.track
        left, right = (v - w * half) / p.wheel_radius, (v + w * half) / p.wheel_radius
        biggest = max(abs(left), abs(right))
        if biggest > p.wheel_speed_max:
            scale = p.wheel_speed_max / biggest
            left, right = left * scale, right * scale
        return left, right

    def wheels_of(self, state: RobotState) -> tuple[float, float]:
        """The state's wheel speeds (derived from v, w for a state that does not carry them)."""
        extra = state.extra
        if "wheel_left" in extra:
            return extra["wheel_left"], extra["wheel_right"]
        p = self.params
        half = 0.5 * p.track
        return (state.v - state.w * half) / p.wheel_radius, (state.v + state.w * half) / p.wheel_radius

    def step(self, state: RobotState, command: Command, noise: Noise) -> RobotState:
        p = self.params
        dt = p.dt
        left0, right0 = self.wheels_of(state)
        left1, right1 = self.wheel_targets(command.v, command.w)
        change = max(abs(left1 - left0), abs(right1 - right0))
        allowed = p.wheel_accel_max * dt
        if change > allowed:
            f = allowed / change
            left1, right1 = left0 + f * (left1 - left0), right0 + f * (right1 - right0)
        e_left = noise.normal(p.noise)
        e_right = noise.normal(p.noise)
        r = p.wheel_radius
        actual_l, actual_r = left1 * (1.0 + e_left), right1 * (1.0 + e_right)
        x, y, theta = arc_step(state.x, state.y, state.theta, 0.5 * r * (actual_l + actual_r),
                               r * (actual_r - actual_l) / p.track, dt)
        return RobotState(x, y, theta, 0.5 * r * (left1 + right1), r * (right1 - left1) / p.track,
                          {"wheel_left": left1, "wheel_right": right1})

    def step_batch(self, states: dict[str, np.ndarray], command: Command,
                   normals: np.ndarray) -> dict[str, np.ndarray]:
        p = self.params
        dt = p.dt
        r, half = p.wheel_radius, 0.5 * p.track
        if "wheel_left" in states:
            left0, right0 = states["wheel_left"], states["wheel_right"]
        else:
            left0 = (states["v"] - states["w"] * half) / r
            right0 = (states["v"] + states["w"] * half) / r
        tl, tr = self.wheel_targets(command.v, command.w)
        change = np.maximum(np.abs(tl - left0), np.abs(tr - right0))
        allowed = p.wheel_accel_max * dt
        f = np.where(change > allowed, allowed / np.where(change > 0, change, 1.0), 1.0)
        left1 = np.where(change > allowed, left0 + f * (tl - left0), tl)
        right1 = np.where(change > allowed, right0 + f * (tr - right0), tr)
        actual_l = left1 * (1.0 + p.noise * normals[:, 0])
        actual_r = right1 * (1.0 + p.noise * normals[:, 1])
        x, y, theta = arc_step_array(states["x"], states["y"], states["theta"],
                                     0.5 * r * (actual_l + actual_r), r * (actual_r - actual_l) / p.track, dt)
        return {"x": x, "y": y, "theta": theta, "v": 0.5 * r * (left1 + right1),
                "w": r * (right1 - left1) / p.track, "wheel_left": left1, "wheel_right": right1}
