"""Pure pursuit: steer along the arc to a look-ahead point on the path, not the next waypoint.

The robot is projected onto the path from the previous waypoint (the robot's start for the
first) through the current one and on, searched a few look-aheads ahead; the look-ahead point
is where the path after that projection leaves the circle of the look-ahead distance around
the robot (the projection itself when the robot is farther away). The arc through it tangent
to the heading has curvature 2 sin(alpha) / D. Speed drops with that curvature and with the
distance left to the end of the known path, so the robot stops on the goal. Works for every
robot: w = v * curvature, which a car-like robot turns into a steering angle and saturates.
Pure pursuit never reverses: a car that misses the goal (it lies inside its turning circle)
drives a re-approach loop onto it instead (navfw.tracking.reapproach), as the SE(2) trackers
do for a car that cannot reverse.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from navfw.interfaces import Controller
from navfw.params import param
from navfw.types import Command, DriveSetup, RobotState, Target
from navfw.angles import wrap_angle
from navfw.tracking.reapproach import LoopParams, Reapproach
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.tracking.pursuit import Polyline, Tracking, track  # noqa: F401


@dataclass(frozen=True)
class PurePursuitParams(LoopParams):
    lookahead: float = param(0.2, "look-ahead distance in metres (the minimum when speed-scaled)",
                             low=1e-3, high=100.0)
    lookahead_time: float = param(0.0, "speed-scaled look-ahead: max(lookahead, lookahead_time * |v|) "
                                  "(0 = fixed distance)", low=0.0, high=100.0)
    speed: float = param(0.3, "cruise speed in m/s on straight path", low=1e-6)
    curvature_slowdown: float = param(0.5, "speed = speed / (1 + curvature_slowdown * |curvature|), "
                                      "in metres (0 = no slowdown in turns)", low=0.0)
    stop_gain: float = param(1.0, "speed <= stop_gain * distance left to the end of the known path "
                             "(1/s)", low=1e-6)
    window: float = param(3.0, "how far along the path (in look-ahead distances from the current "
                          "waypoint) the robot is projected onto it", low=0.0, high=1000.0)


class PurePursuit(Controller):
    """Pure pursuit along the path with a fixed or speed-scaled look-ahead; slows for turns and the goal."""

    Params = PurePursuitParams

    def __init__(self, **params) -> None:
        super().__init__(**params)
        self._reapproach = Reapproach(self.params)
        self.reset()

    def reset(self) -> None:
        self._cache: tuple[tuple, Tracking] | None = None
        self._polyline: tuple[tuple, Polyline] | None = None
        self._current: tuple[float, float] | None = None
        self._previous: tuple[float, float] | None = None
        self._reapproach.reset()
        self._loop_line: Polyline | None = None
        self._loop_index = 0
        self._loop_s = 0.0
        self._plan_heading: float | None = None

    def begin_drive(self, setup: DriveSetup) -> None:
        """Know the drive's robot and world (to plan and check re-approach loops)."""
        self._reapproach.begin(setup)

    def maneuvering(self) -> bool:
        """Turning round on a re-approach loop: moving away from the goal on purpose."""
        return self._reapproach.turning(self._loop_s)

    def previous_waypoint(self, state: RobotState, target: Target) -> tuple[float, float]:
        """The waypoint before `target` (where the incoming path segment starts): the previous
        target, or the robot's position when this is the first."""
        if target.point != self._current:
            self._previous = self._current if self._current is not None else (state.x, state.y)
            self._current = target.point
        assert self._previous is not None
        return self._previous

    def lookahead(self, state: RobotState) -> float:
        """The look-ahead distance at the state's speed."""
        p = self.params
        return max(p.lookahead, p.lookahead_time * abs(state.v))

    def tracking(self, state: RobotState, target: Target) -> "Tracking":
        """Where the robot is along the target's path and the point it pursues (cached per state)."""
        path = target.path if target.path is not None and len(target.path) else None
        previous = self.previous_waypoint(state, target)
        key = (state.x, state.y, state.v, id(path), target.point)
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        line_key = (id(path), target.point, previous)
        if self._polyline is not None and self._polyline[0] == line_key:
            line = self._polyline[1]
        else:
            # [:, :2]: an SE(2) plan's rows carry a heading, which pure pursuit does not use
            ahead = np.asarray(path if path is not None else [target.point], dtype=float)[:, :2]
            line = Polyline(np.vstack([previous, ahead]))
            self._polyline = (line_key, line)
            self._path_ref = path  # keeps id(path) from being reused while cached
        distance = self.lookahead(state)
        found = track(line, state.x, state.y, distance, self.params.window * distance, first=1)
        self._cache = (key, found)
        return found

    def command(self, state: RobotState, target: Target, dt: float) -> Command:
        self._note_plan_end(target)
        if self._reapproach.applies(target):
            looping = self._loop_command(state, target)
            if looping is not None:
                return looping
        else:
            self._reapproach.finish()      # a new target (a replan) ends any loop
        return self._pursue(state, self.tracking(state, target))

    def _pursue(self, state: RobotState, tr: Tracking) -> Command:
        """Steer along the arc to the tracked look-ahead point, slowing for the turn and the end."""
        dx, dy = tr.point[0] - state.x, tr.point[1] - state.y
        distance = math.hypot(dx, dy)
        if distance < 1e-12:
            return Command(0.0, 0.0)
        alpha = wrap_angle(math.atan2(dy, dx) - state.theta)
        # Behind the robot, sin(alpha) -> 0 would drive away: turn as hard as at 90 degrees.
        sin_alpha = math.sin(alpha) if abs(alpha) <= math.pi / 2 else math.copysign(1.0, alpha)
        curvature = 2.0 * sin_alpha / distance
        p = self.params
        v = min(p.speed / (1.0 + p.curvature_slowdown * abs(curvature)),
                p.stop_gain * (distance + tr.remaining))
        return Command(v, v * curvature)

    def _note_plan_end(self, target: Target) -> None:
        """Remember the direction the plan arrives at its end in (an SE(2) plan's last heading,
        else its last chord's): the approach heading of a re-approach loop."""
        if target.poses is not None and len(target.poses):
            self._plan_heading = float(target.poses[-1][2])
        elif target.path is not None and len(target.path) >= 2:
            chord = np.asarray(target.path[-1][:2], dtype=float) - np.asarray(target.path[-2][:2], dtype=float)
            if math.hypot(*chord) > 1e-9:
                self._plan_heading = math.atan2(chord[1], chord[0])

    def _loop_command(self, state: RobotState, target: Target) -> Command | None:
        """At the goal with a car: follow the re-approach loop, start one when the car has missed
        the goal (it lies inside its turning circle), or stop when none is left; None: pursue
        the path as usual."""
        reap = self._reapproach
        if reap.loop is not None:
            tr = self._loop_tracking(state)
            if reap.turning(self._loop_s):
                return self._pursue(state, tr)
        if reap.gave_up:
            return Command(0.0, 0.0)
        miss = reap.miss(state, target)
        if miss is None:
            return None if reap.loop is None else self._pursue(state, tr)
        loop = reap.start(state, target, miss, self._plan_heading)
        if loop is None:
            return Command(0.0, 0.0)
        self._loop_line, self._loop_index = Polyline(loop.rows[:, :2]), 0
        return self._pursue(state, self._loop_tracking(state))

    def _loop_tracking(self, state: RobotState) -> Tracking:
        """The robot's look-ahead point on the current loop (projected from where it was)."""
        line = self._loop_line
        assert line is not None
        distance = self.lookahead(state)
        tr = track(line, state.x, state.y, distance, self.params.window * distance, start=self._loop_index)
        self._loop_index = tr.index
        self._loop_s = line.after[0] - line.after[tr.index]
        return tr

    def stall_reason(self, state: RobotState, target: Target) -> str | None:
        """Its re-approach loops, or the point it was pursuing and the turn it asked for."""
        looped = self._reapproach.reason(self.label())
        if looped is not None:
            return looped
        tr = self.tracking(state, target)
        dx, dy = tr.point[0] - state.x, tr.point[1] - state.y
        c, s = math.cos(state.theta), math.sin(state.theta)
        ahead, beside = dx * c + dy * s, -dx * s + dy * c
        distance = math.hypot(dx, dy)
        curvature = 2.0 * abs(beside) / distance ** 2 if distance > 1e-12 else math.inf
        what = "the end of the path" if tr.remaining <= 1e-9 else "a look-ahead point on the path"
        return (f"{self.label()}: pursuing {what}, {abs(ahead):.3f} m "
                f"{'ahead of' if ahead >= 0 else 'behind'} the robot and {abs(beside):.3f} m to its "
                f"side (a turn of radius {1.0 / curvature if curvature else math.inf:.3f} m)")

    def stall_advice(self, state: RobotState, target: Target) -> list[str]:
        """At the goal: loops switched on, or a longer run-in for loops that did not settle; and
        for a car that cannot reverse, reversing with a follower that backs up (this one never does)."""
        reap = self._reapproach
        looping = reap.advice(target)
        switch = reap.reverse_switch() if reap.applies_to(target) else None
        return ([looping] if looping else []) + (
            [f"{switch} --controller pose-pursuit (it backs up; pure pursuit never does)"] if switch else [])

    def passed(self, state: RobotState, target: Target) -> bool:
        """The waypoint is done once the robot, within a look-ahead of the path, projects onto the
        path beyond it (so the path continues ahead of the robot)."""
        path = target.path
        if path is None or len(path) < 2:
            return False
        tr = self.tracking(state, target)
        return tr.beyond_first and tr.offset <= self.lookahead(state)


