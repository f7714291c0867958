"""The homework's unicycle: multiplicative velocity noise and per-step acceleration limits."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from navfw.interfaces import Robot, RobotParams
from navfw.noise import Noise
from navfw.params import param
from navfw.types import Command, RobotState
from navfw.motion.kinematics import TWO_PI, limit, limit_array

__all__ = ["Unicycle", "UnicycleParams", "limit"]


@dataclass(frozen=True)
class UnicycleParams(RobotParams):
    """RobotParams (dt, heading, radius, footprint) and the unicycle model's own."""

    noise: float = param(0.1, "std of the multiplicative noise e_v, e_w on v and w (0 = off)",
                         low=0.0, high=10.0)
    a_max: float = param(0.288, "maximum linear acceleration in m/s^2", low=1e-6)
    alpha_max: float = param(5.579, "maximum angular acceleration in rad/s^2", low=1e-6)
    v_max: float | None = param(None, "linear speed cap in m/s (none = uncapped, as in the homework)",
                                type=float, low=0.0)
    w_max: float | None = param(None, "angular speed cap in rad/s (none = uncapped)", type=float,
                                low=0.0)


class Unicycle(Robot):
    """Unicycle x' = v cos th, y' = v sin th, th' = w, with noise and acceleration limits."""

    Params = UnicycleParams
    noise_dims = 2

    def speed_caps(self) -> tuple[float | None, float | None]:
        return self.params.v_max, self.params.w_max

    def step(self, state: RobotState, command: Command, noise: Noise) -> RobotState:
        # The hot loop of every simulation: `limit` is inlined (same arithmetic, same results).
        p = self.params
        dt = p.dt
        v, previous, rate = command.v, state.v, p.a_max
        if (v - previous) / dt > rate:
            v = previous + rate * dt
        elif (v - previous) / dt < -rate:
            v = previous - rate * dt
        if p.v_max is not None:
            v = max(-p.v_max, min(p.v_max, v))
        w, previous, rate = command.w, state.w, p.alpha_max
        if (w - previous) / dt > rate:
            w = previous + rate * dt
        elif (w - previous) / dt < -rate:
            w = previous - rate * dt
        if p.w_max is not None:
            w = max(-p.w_max, min(p.w_max, w))
        std = p.noise
        e_v = noise.normal(std)
        e_w = noise.normal(std)
        theta = state.theta
        speed = v * (1.0 + e_v)
        x = state.x + speed * math.cos(theta) * dt
        y = state.y + speed * math.sin(theta) * dt
        theta = (theta + w * (1.0 + e_w) * dt + math.pi) % TWO_PI - math.pi
        return RobotState(x, y, theta, v, w)

    def step_batch(self, states: dict[str, np.ndarray], command: Command,
                   normals: np.ndarray) -> dict[str, np.ndarray]:
        p = self.params
        dt = p.dt
        v = limit_array(command.v, states["v"], p.a_max, dt, p.v_max)
        w = limit_array(command.w, states["w"], p.alpha_max, dt, p.w_max)
        e_v, e_w = p.noise * normals[:, 0], p.noise * normals[:, 1]
        theta = states["theta"]
        return {"x": states["x"] + v * (1.0 + e_v) * np.cos(theta) * dt,
                "y": states["y"] + v * (1.0 + e_v) * np.sin(theta) * dt,
                "theta": (theta + w * (1.0 + e_w) * dt + math.pi) % TWO_PI - math.pi,
                "v": v, "w": w}
