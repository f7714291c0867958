"""Stanley: steer by the heading error plus the cross-track error of the front axle, on SE(2) plans.

delta = heading error + atan(gain * e / (softening + |v|)), where e is the signed distance of
the front point (the reference point moved `wheelbase` along the direction of travel) from
the current run of the plan moved the same way and the heading error is the run's travel heading there minus the
robot's; the curvature tan(delta) / wheelbase is what a car with that steering angle drives.
Cusps, reverse runs and the goal heading are handled as in every SE(2) tracker
(navfw.tracking.tracker): past a run's end the error is taken to its extension line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from navfw.params import param
from navfw.types import RobotState
from navfw.tracking.route import Projection, Run, wrap
from navfw.tracking.tracker import SE2Tracker, TrackerParams


@dataclass(frozen=True)
class StanleyParams(TrackerParams):
    gain: float = param(2.0, "cross-track gain k in atan(k e / (softening + |v|)) (1/s)",
                        low=0.0, high=1000.0)
    softening: float = param(0.1, "speed added in the cross-track term, so it stays bounded at "
                             "standstill (m/s)", low=1e-6, high=100.0)
    wheelbase: float = param(0.2, "distance (m) from the reference point to the front point whose "
                             "error is steered out (the bicycle's wheelbase)", low=1e-3, high=20.0)
    steer_max: float = param(1.0, "largest steering angle the law asks for (rad)", low=1e-3, high=1.55)


class Stanley(SE2Tracker):
    """Stanley on SE(2) plans: front-axle cross-track and heading error; cusps and goal heading."""

    Params = StanleyParams

    def reach(self) -> float:
        return self.params.wheelbase + 0.5

    def front_run(self, run: Run, along: int = 1) -> Run:
        """The run the front point must follow: each pose moved `wheelbase` along its direction
        of travel (tracking the plan itself with the front point, the reference point would cut
        inside every arc by about wheelbase^2 / (2 r), and stop that far off the goal). Backing
        up the run (along = -1), the front point is on the other side."""
        cache = self.__dict__.setdefault("_fronts", {})
        key = (id(run), along)
        if key not in cache or cache[key][0] is not run:
            L = self.params.wheelbase
            xy = np.array(run.points[:-1])
            travel = np.array(run.travel[:-1])
            shifted = xy + along * L * np.column_stack([np.cos(travel), np.sin(travel)])
            # Its own tangent (the front wheels' direction on an arc: theta + steering angle).
            chords = np.diff(shifted, axis=0)
            if len(chords):
                tangent = np.arctan2(chords[:, 1], chords[:, 0])
                short = np.hypot(chords[:, 0], chords[:, 1]) <= 1e-9
                tangent[short] = travel[:-1][short]
                travel = np.concatenate([tangent, [travel[-1]]])
            cache[key] = (run, Run(shifted, travel, run.direction, run.final, self.extension()))
        return cache[key][1]

    def curvature(self, state: RobotState, run: Run, proj: Projection, along: int,
                  travel: float) -> float:
        p = self.params
        fx = state.x + p.wheelbase * math.cos(travel)
        fy = state.y + p.wheelbase * math.sin(travel)
        front = self.front_run(run, along).project(fx, fy, max(proj.index - 2, 0),
                                                    2.0 * p.wheelbase + 0.5)
        # The path's direction of travel at the front point; backing up drives it the other way.
        heading = front.heading + (0.0 if along > 0 else math.pi)
        tx, ty = math.cos(heading), math.sin(heading)
        cross = tx * (fy - front.point[1]) - ty * (fx - front.point[0])   # > 0: left of the path
        delta = wrap(heading - travel) + math.atan2(-p.gain * cross, p.softening + abs(state.v))
        delta = max(-p.steer_max, min(p.steer_max, delta))
        return math.tan(delta) / p.wheelbase
