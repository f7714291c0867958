"""What the SE(2) path trackers share: run switching at cusps, speed, and the final approach.

A tracker follows the route's current run (forwards or backwards as the plan drives it),
switches to the next run once within `cusp_tolerance` of a cusp, and slows to a stop at cusps
and the goal. The final approach tracks the goal line (the run's extension along the goal
heading); when the robot is about to arrive with its heading more than
`goal_heading_tolerance` off (or more than `goal_offset_tolerance` beside the goal line), it
backs up by `backoff` (half a `backoff` more on each further attempt) along the goal line
(the straight line through the goal along its heading: not checked for obstacles, so keep
`backoff` short in tight spaces), and approaches again on it
(at most `realign_attempts` times, and only if the robot may reverse: the drive's robot says
so, or, driven without a runner, it has never refused to). A car that cannot reverse drives a
re-approach loop instead (navfw.tracking.reapproach). Subclasses give the steering: a
curvature in the frame of travel.
"""

from __future__ import annotations

import math
from abc import abstractmethod

from dataclasses import dataclass

import numpy as np

from navfw.interfaces import Controller
from navfw.params import param
from navfw.types import Command, DriveSetup, RobotState, Target
from navfw.tracking.reapproach import LoopParams, Reapproach
from navfw.tracking.route import Projection, RouteMemory, Run, wrap


@dataclass(frozen=True)
class TrackerParams(LoopParams):
    """The parameters every SE(2) tracker has (and the re-approach loops' of every car follower)."""

    speed: float = param(0.3, "cruise speed in m/s on straight path", low=1e-6, high=100.0)
    curvature_slowdown: float = param(0.5, "speed = speed / (1 + curvature_slowdown * |curvature|), "
                                      "in metres (0 = no slowdown in turns)", low=0.0, high=1000.0)
    stop_gain: float = param(1.0, "speed <= stop_gain * distance left to the next cusp or the goal "
                             "(1/s)", low=1e-6, high=1000.0)
    cusp_tolerance: float = param(0.03, "the robot switches direction once this close (m, along the "
                                  "path) to a cusp", low=1e-4, high=10.0)
    goal_heading_tolerance: float = param(0.1, "arriving with the heading more than this off the "
                                          "goal's (rad), the robot backs up and approaches again",
                                          low=1e-4, high=math.pi)
    goal_offset_tolerance: float = param(0.03, "likewise for the distance off the goal line (m)",
                                         low=1e-4, high=10.0)
    realign_distance: float = param(0.06, "how far before the goal (m, along the path) the arrival "
                                    "is judged", low=0.0, high=10.0)
    backoff: float = param(0.25, "how far (m) the robot backs up to realign (each further attempt "
                           "half as far again: 0.25, 0.375, 0.5, ...)",
                           low=1e-3, high=100.0)
    realign_attempts: int = param(4, "how many times it may back up to realign (0 = never)",
                                  low=0, high=100)
    creep: float = param(0.03, "minimum speed (m/s) while backing up and on the final approach (capped "
                         "so a step never passes the goal)", low=0.0, high=10.0)


#: Along-path distance (m) to the plan's end at which its last pose counts as passed.
_AT_END = 2e-3
#: Commands of v < 0 the robot may ignore (keep v >= 0) before it counts as forward-only.
_REFUSALS = 3


class SE2Tracker(Controller):
    """Base of the pose-path trackers (not registered itself)."""

    def __init__(self, **params) -> None:
        super().__init__(**params)
        self._reapproach = Reapproach(self.params)
        self.reset()

    def begin_drive(self, setup: DriveSetup) -> None:
        """Know the drive's robot (whether it reverses) and world (to check re-approach loops)."""
        self._reapproach.begin(setup)
        self._can_reverse = bool(setup.robot.can_reverse)

    def extension(self) -> float:
        """How far each run's virtual extension reaches past its end (m)."""
        return 2.0 * self.reach() + 1.0

    def reach(self) -> float:
        """How far ahead the steering looks at most (m)."""
        return 1.0

    def reset(self) -> None:
        self.route = RouteMemory(self.extension(), self.params.cusp_tolerance)
        self._backing = False
        self._attempts = 0
        self._refusals = 0
        self._can_reverse = self._reapproach.can_reverse is not False
        self._last_v = 0.0
        self._line_key: tuple | None = None
        self._fronts: dict = {}
        self._reapproach.reset()
        self._loop_s = 0.0                 # arc length along the current re-approach loop

    def maneuvering(self) -> bool:
        """Backing up to realign, or turning round on a re-approach loop: the robot may cross the
        goal point on its way (a plan ending on a short reverse run arrives from beyond the
        goal), which is no arrival, and moving away from the goal on purpose is no stall."""
        return self._backing or self._reapproach.turning(self._loop_s)

    def passed(self, state: RobotState, target: Target) -> bool:
        """A waypoint is passed once the robot, near the route, projects beyond it: the route
        knows where the robot is, waypoints are only the runner's bookkeeping."""
        if target.final or target.path is None or not len(target.path):
            return False
        route = self.route
        route.update(state, target)
        if route.rows is None or not route.runs:
            return False
        if len(target.path) == 1:
            # The plan's last pose: done when the robot stopped on the end of the route (the
            # final leg then checks the goal threshold).
            run = route.runs[route.run]
            return (run.final and not self._backing and run.s_end
                    - run.project(state.x, state.y, route.index, 1.0).s <= _AT_END)
        # The waypoint is the first row of the rest of the plan: its index in the route.
        k = len(route.rows) - len(target.path)
        return self._progress_vertex() >= k

    def _progress_vertex(self) -> int:
        """The route row the robot has last passed (its run's start plus its segment)."""
        start = sum(len(r.points) - 2 for r in self.route.runs[:self.route.run])
        return start + self.route.index

    def command(self, state: RobotState, target: Target, dt: float) -> Command:
        route = self.route
        if route.update(state, target):
            self._backing, self._attempts = False, 0
            self._reapproach.reset()
        if not route.runs:
            return Command(0.0, 0.0)
        p = self.params
        window = self._window()
        while True:
            run = route.runs[route.run]
            # Backing up to realign moves the robot back along the run: search behind it too.
            back = self._backoff() + 0.5 if self._backing else 0.0
            start = run.index_before(route.index, back) if back else route.index
            proj = run.project(state.x, state.y, start, window + back)
            route.index = proj.index
            remaining = run.s_end - proj.s
            if run.final or remaining >= p.cusp_tolerance:
                break
            route.run, route.index = route.run + 1, 0
        self._note_reversing(state)
        if run.final and not self._can_reverse and self._reapproach.applies(target):
            run, proj, remaining = self._loop_onto_goal(state, target, run, proj, remaining)
        along = 1                      # +1: along the run as planned, -1: back along it
        if run.final and self._attempts:
            # Realigning: back up along, and approach on, the goal line (the plan's own last
            # stretch, an arc or a 2-D path's last chord, is what brought the robot in askew).
            run = self._goal_line(run)
            proj = run.project(state.x, state.y, 0, math.inf)
            remaining = run.s_end - proj.s
        if run.final:
            along, remaining = self._final_approach(state, run, proj, remaining, target.final)
        direction = run.direction * along
        travel = state.theta + (0.0 if direction > 0 else math.pi)
        curvature = self.curvature(state, run, proj, along, travel)
        if not math.isfinite(curvature):
            curvature = 0.0
        speed = min(p.speed / (1.0 + p.curvature_slowdown * abs(curvature)),
                    p.stop_gain * max(remaining, 0.0) + (p.creep if self._backing else 0.0))
        if run.final and along > 0 and dt > 0.0:
            # Creep onto the goal rather than crawl towards it, but never past it within a step.
            speed = min(max(speed, p.creep), max(remaining, 0.0) / dt)
        v = direction * max(speed, 0.0)
        self._last_v = v
        return Command(v, abs(v) * curvature)

    def _window(self) -> float:
        """How far along the run (m) the robot is projected onto it."""
        return 3.0 * self.reach() + 0.5

    def _loop_onto_goal(self, state: RobotState, target: Target, run: Run, proj: Projection,
                        remaining: float) -> tuple[Run, Projection, float]:
        """A car that cannot reverse at its goal: start a re-approach loop once it has missed
        the goal (stopped beside it, the goal inside its turning circle, or for a goal with a
        heading arriving askew); the run, projection and distance left to follow. With no
        attempt left, or no loop that fits, it goes on approaching as it was (it creeps to the
        end of the plan or loop and stops there)."""
        reap = self._reapproach
        if reap.loop is not None:
            self._loop_s = proj.s
            if reap.turning(proj.s):
                return run, proj, remaining
        if reap.gave_up:
            return run, proj, remaining
        miss = reap.miss(state, target, stopped=remaining <= _AT_END)
        if (miss is None and target.final and target.heading is not None
                and remaining < self.params.realign_distance and self._misaligned(state, run, proj)):
            miss = math.dist((state.x, state.y), target.point)
        if miss is None:
            return run, proj, remaining
        loop = reap.start(state, target, miss, run.travel[-2] if run.direction > 0 else None)
        if loop is None:
            return run, proj, remaining
        self.route.follow(loop.rows)
        run = self.route.runs[0]
        proj = run.project(state.x, state.y, 0, self._window())
        self.route.index, self._loop_s = proj.index, proj.s
        return run, proj, run.s_end - proj.s

    def _misaligned(self, state: RobotState, run: Run, proj: Projection) -> bool:
        """Whether the robot is more than the tolerances off the plan's heading where it is (it
        still turns onto the goal's) or beside the plan's line: a car cannot close a sideways gap
        at the goal."""
        p = self.params
        travel = state.theta + (0.0 if run.direction > 0 else math.pi)
        off = abs(wrap(travel - proj.heading))
        return off > p.goal_heading_tolerance or proj.distance > p.goal_offset_tolerance

    def _goal_line(self, run: Run) -> Run:
        """The straight line onto the goal along its heading of travel (cached per route), on
        the side the plan arrives from: a plan that ends reversing came from ahead of the goal
        pose, so the robot realigns there (behind it may be the wall the plan backs up to)."""
        key = (id(self.route.runs), run.points[-2])
        if getattr(self, "_line_key", None) != key:
            gx, gy = run.points[-2]
            h = run.travel[-2]
            length = self._backoff(self.params.realign_attempts) + self.reach() + 1.0
            xy = np.array([[gx - length * math.cos(h), gy - length * math.sin(h)], [gx, gy]])
            self._line = Run(xy, np.array([h, h]), run.direction, True, self.extension())
            self._line_key = key
        return self._line

    def _final_approach(self, state: RobotState, run: Run, proj: Projection, remaining: float,
                        final_leg: bool) -> tuple[int, float]:
        """(+1 or -1 along the run, distance to stop) on the last run, backing up to realign."""
        p = self.params
        # Stopped at the plan's end yet the runner still drives: not within its goal threshold.
        misaligned = self._misaligned(state, run, proj) or (final_leg and remaining <= _AT_END)
        # A final run shorter than `backoff` is backed up along its whole length at most.
        backoff = min(self._backoff(), run.s_end - 1e-3)
        if self._backing:
            if remaining >= backoff or not self._can_reverse:
                self._backing = False
            else:
                return -1, backoff - remaining
        if remaining < -_AT_END and self._can_reverse:
            return -1, -remaining      # overshot the goal along its line: come back
        if (remaining < p.realign_distance and misaligned
                and self._can_reverse and self._attempts < p.realign_attempts):
            self._backing, self._attempts = True, self._attempts + 1
            return -1, max(backoff - remaining, 0.0)
        return 1, remaining

    def stall_reason(self, state: RobotState, target: Target) -> str | None:
        """Where on the route the robot stopped and what it was doing: its re-approach loops,
        or the run (cusp or goal), how far off the plan's line and heading, and whether it
        ran out of realignments or found the robot will not reverse."""
        route = self.route
        if not route.runs:
            return None
        looped = self._reapproach.reason(self.label())
        if looped is not None:
            return looped
        p = self.params
        run = route.runs[route.run]
        if run.final and self._attempts:
            run = self._goal_line(run)
        proj = run.project(state.x, state.y, 0 if run.final and self._attempts else route.index, math.inf)
        travel = state.theta + (0.0 if run.direction > 0 else math.pi)
        off = abs(wrap(travel - proj.heading))
        where = ("the goal" if run.final
                 else f"the cusp {route.run + 1} of {len(route.runs) - 1}")
        doing = ("backing up to realign" if self._backing
                 else f"{'reversing' if run.direction < 0 else 'driving forward'} onto {where}")
        ahead = run.s_end - proj.s
        text = (f"{self.label()}: {doing}, {abs(ahead):.3f} m {'before' if ahead >= 0 else 'past'} "
                f"it along the plan, {proj.distance:.3f} m beside its line and {off:.2f} rad off "
                "its heading")
        if run.final and not self._can_reverse:
            text += ", and the robot cannot back up to realign"
        elif run.final and self._attempts >= p.realign_attempts:
            text += f", after backing up to realign {self._attempts} times (realign_attempts)"
        return text

    def stall_advice(self, state: RobotState, target: Target) -> list[str]:
        """Reversing for a car that cannot, more realignments or a longer backoff for one that
        used them up, a longer run-in for loops that did not settle."""
        p, reap = self.params, self._reapproach
        advice = []
        looping = reap.advice(target)
        if looping is not None:
            advice.append(looping)
        switch = reap.reverse_switch() if not self._can_reverse and reap.applies_to(target) else None
        if switch:
            advice.append(f"{switch} (the controller then backs up to realign)")
        if self._can_reverse and self._attempts >= p.realign_attempts > 0:
            advice.append(f"--set controller.backoff={2.0 * p.backoff:g} (more room to line up)")
        return advice

    def _backoff(self, attempt: int | None = None) -> float:
        """How far to back up on realign attempt `attempt` (default: the current one): an
        approach that came in askew from `backoff` away had too little room to line up (a car
        at full lock closes a few centimetres of offset in about 2 sqrt(r_min x offset)), so
        each further attempt backs up half a `backoff` more."""
        k = self._attempts if attempt is None else attempt
        return self.params.backoff * (1.0 + 0.5 * max(k - 1, 0))

    def _note_reversing(self, state: RobotState) -> None:
        """Learn whether the robot reverses: it keeps v >= 0 against commands of v < 0."""
        if self._last_v < -1e-6:
            if state.v >= 0.0:
                self._refusals += 1
                if self._refusals >= _REFUSALS:
                    self._can_reverse = False
            else:
                self._refusals = 0

    @abstractmethod
    def curvature(self, state: RobotState, run: Run, proj: Projection, along: int,
                  travel: float) -> float:
        """The curvature to drive (1/m, positive = turning left in the frame of travel)."""
