"""PID control: heading PID plus distance PI, with anti-windup and derivative on measurement.

The heading loop steers the bearing error to zero; its derivative term acts on the measured
heading (not on the error), so switching to a new waypoint causes no derivative kick. The
distance loop drives the signed distance ahead (distance * cos(bearing error)) to zero, so an
overshot target makes the integral unwind instead of growing. Both integrators are clamped and
only integrate while their output is not saturated in the error's direction (anti-windup), and
restart when the target changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from navfw.interfaces import Controller
from navfw.params import param
from navfw.types import Command, RobotState, Target
from navfw.angles import wrap_angle


@dataclass(frozen=True)
class PidParams:
    kp_heading: float = param(4.0, "heading proportional gain (rad/s per rad)", low=0.0)
    ki_heading: float = param(0.2, "heading integral gain (rad/s per rad s)", low=0.0)
    kd_heading: float = param(0.1, "heading derivative gain, on the measured heading (s)", low=0.0)
    kp_distance: float = param(1.0, "distance proportional gain (1/s)", low=0.0)
    ki_distance: float = param(0.1, "distance integral gain (1/s^2)", low=0.0)
    v_max: float = param(0.5, "output speed limit in m/s (the saturation anti-windup knows)", low=1e-6)
    w_max: float = param(3.0, "output turn-rate limit in rad/s", low=1e-6)
    integral_max: float = param(0.5, "clamp on each integrator's state (rad s, m s)", low=0.0)
    creep: float = param(0.02, "minimum forward speed while far from the target in m/s, so a robot "
                         "that cannot turn on the spot still turns (capped by kp_distance * distance)",
                         low=0.0)


class PidController(Controller):
    """Heading PID + distance PI with anti-windup and derivative on measurement."""

    Params = PidParams

    def __init__(self, **params) -> None:
        super().__init__(**params)
        self.reset()

    def reset(self) -> None:
        self._point: tuple[float, float] | None = None
        self._heading_i = 0.0
        self._distance_i = 0.0
        self._previous_theta: float | None = None

    def command(self, state: RobotState, target: Target, dt: float) -> Command:
        p = self.params
        if target.point != self._point:
            self._point, self._heading_i, self._distance_i = target.point, 0.0, 0.0
        dx, dy = target.point[0] - state.x, target.point[1] - state.y
        distance = math.hypot(dx, dy)
        error = wrap_angle(math.atan2(dy, dx) - state.theta) if distance > 0.0 else 0.0

        rate = 0.0 if self._previous_theta is None else wrap_angle(state.theta - self._previous_theta) / dt
        self._previous_theta = state.theta
        w_raw = p.kp_heading * error + p.ki_heading * self._heading_i - p.kd_heading * rate
        w = max(-p.w_max, min(p.w_max, w_raw))
        if w == w_raw or (error > 0.0) != (w_raw > 0.0):
            self._heading_i = self._clamp(self._heading_i + error * dt, p.integral_max)

        ahead = distance * math.cos(error)
        v_raw = p.kp_distance * ahead + p.ki_distance * self._distance_i
        v = max(-p.v_max, min(p.v_max, v_raw))
        if v == v_raw or (ahead > 0.0) != (v_raw > 0.0):
            self._distance_i = self._clamp(self._distance_i + ahead * dt, p.integral_max)
        v = max(v, min(p.creep, p.kp_distance * distance))
        return Command(v, w)

    @staticmethod
    def _clamp(value: float, bound: float) -> float:
        """`value` limited to [-bound, bound] (the integrators' anti-windup)."""
        return max(-bound, min(bound, value))
