"""The homework's proportional controller, with the bearing error wrapped into [-pi, pi]."""

from __future__ import annotations

import math
from dataclasses import dataclass

from navfw.angles import wrap_angle  # noqa: F401  (its 0.2 home was here)
from navfw.interfaces import Controller
from navfw.params import param
from navfw.types import Command, RobotState, Target


@dataclass(frozen=True)
class PParams:
    pv: float = param(1.0, "gain on distance: v = pv * distance (the homework: 0.02)", low=0.0)
    pw: float = param(4.0, "gain on bearing error: w = pw * error (the homework: 0.6)", low=0.0)


class PController(Controller):
    """P control: v = pv * distance, w = pw * wrapped bearing error."""

    Params = PParams

    def command(self, state: RobotState, target: Target, dt: float) -> Command:
        tx, ty = target.point
        dx = tx - state.x
        dy = ty - state.y
        # wrap_angle inlined: this runs once per simulation step
        bearing = (math.atan2(dy, dx) - state.theta + math.pi) % (2.0 * math.pi) - math.pi
        p = self.params
        return Command(p.pv * math.hypot(dx, dy), p.pw * bearing)
