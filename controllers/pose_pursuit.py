"""Pose pursuit: pure pursuit along an SE(2) plan, with cusps, adaptive look-ahead and goal heading.

The look-ahead distance grows with speed (lookahead_time * |v|, clamped to [lookahead_min,
lookahead_max]) and is measured along the current run of the plan; past a cusp or the goal
it lies on the straight extension along the heading there, so the robot arrives on the line
of the pose it must reach. Reverse runs are pursued with the robot's rear as its front (the
kinematics of a car backing up are a forward car's with the steering mirrored). The arc to
the look-ahead point tangent to the direction of travel has curvature 2 sin(alpha) / D.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from navfw.params import param
from navfw.types import RobotState
from navfw.tracking.route import Projection, Run, wrap
from navfw.tracking.tracker import SE2Tracker, TrackerParams


@dataclass(frozen=True)
class PosePursuitParams(TrackerParams):
    lookahead_min: float = param(0.1, "shortest look-ahead distance in metres", low=1e-3, high=100.0)
    lookahead_max: float = param(0.5, "longest look-ahead distance in metres", low=1e-3, high=100.0)
    lookahead_time: float = param(0.6, "look-ahead = lookahead_time * |v|, clamped to [lookahead_min, "
                                  "lookahead_max] (s)", low=0.0, high=100.0)


class PosePursuit(SE2Tracker):
    """Pure pursuit on SE(2) plans: adaptive look-ahead, reverse runs at cusps, goal heading."""

    Params = PosePursuitParams

    def __init__(self, **params) -> None:
        super().__init__(**params)
        p = self.params
        if p.lookahead_min > p.lookahead_max:
            from navfw.errors import BadInput
            raise BadInput(f"{self.label()}: lookahead_min {p.lookahead_min:g} exceeds lookahead_max "
                           f"{p.lookahead_max:g}")

    def reach(self) -> float:
        return self.params.lookahead_max

    def lookahead(self, state: RobotState) -> float:
        """The look-ahead distance at the state's speed."""
        p = self.params
        return min(p.lookahead_max, max(p.lookahead_min, p.lookahead_time * abs(state.v)))

    def curvature(self, state: RobotState, run: Run, proj: Projection, along: int,
                  travel: float) -> float:
        qx, qy = run.point_at(proj.s + along * self.lookahead(state))
        dx, dy = qx - state.x, qy - state.y
        distance = math.hypot(dx, dy)
        if distance < 1e-9:
            return 0.0
        alpha = wrap(math.atan2(dy, dx) - travel)
        # Behind the robot, sin(alpha) -> 0 would drive away: turn as hard as at 90 degrees.
        sin_alpha = math.sin(alpha) if abs(alpha) <= math.pi / 2 else math.copysign(1.0, alpha)
        return 2.0 * sin_alpha / distance
