"""When a car that cannot back up has missed the goal, and the loops it drives to come back onto it.

Shared by the car-like followers (pure-pursuit, pose-pursuit, stanley). Near the goal, a car
whose goal lies inside its turning circle (by more than the reach threshold) passes beside it
however hard it steers; a tracker that stopped at the plan's end beside the goal cannot move
sideways either. A car that may reverse backs up (the SE(2) trackers' realignment); one that
cannot drives a re-approach loop (navfw.tracking.loop): a turn-around at a little more than its
minimum turning radius onto a straight run-in along the plan's end tangent (the goal's heading
where it has one), checked against the world for the robot's footprint. At most
`loop_attempts` loops, each with a run-in half as long again; then, or when no loop fits, the
follower goes on as it would without loops (an SE(2) tracker creeps to the end of the plan or
loop and stops there; pure pursuit, which would circle the goal, stops) and says why.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from navfw.params import param
from navfw.pose import Pose
from navfw.tracking.loop import Loop, LoopSearch, approach_headings, find_loop
from navfw.types import DriveSetup, RobotState, Target

#: Turning radii a loop is planned with, in multiples of the robot's minimum: a noisy car at
#: full lock drifts outside the minimum's arc and cannot steer back, so the looser one first.
LOOP_RADII = (1.25, 1.0)
#: The run-in lengths tried for one attempt, in multiples of that attempt's `loop_runin`.
RUNIN_CHOICES = (1.0, 1.5, 2.0)


@dataclass(frozen=True)
class LoopParams:
    """The re-approach parameters of every car-like follower."""

    loop_attempts: int = param(3, "how many re-approach loops a car may drive onto a goal it missed "
                               "where it does not back up instead (0 = never)", low=0, high=20)
    loop_runin: float = param(0.6, "length (m) of the straight run-in onto the goal that ends a loop "
                              "(half as long again on each further attempt)", low=0.05, high=100.0)


class Reapproach:
    """A follower's re-approach loops onto the goal: when one is needed, the loop, the attempts."""

    def __init__(self, params: LoopParams) -> None:
        self.params = params
        self.setup: DriveSetup | None = None
        self._motion_free = None
        self.reset()

    def begin(self, setup: DriveSetup) -> None:
        """Know the drive's world, robot and goal (without them no loop is planned)."""
        self.setup, self._motion_free = setup, None
        self.reset()

    def reset(self) -> None:
        """Forget the loops of the last plan."""
        self.loop: Loop | None = None
        self.attempts = 0
        self.misses: list[float] = []
        self.search: LoopSearch | None = None     # the last search, kept when it found nothing
        self.heading: float | None = None         # the approach heading of the first loop
        self.runins: list[float] = []             # the run-in lengths the last search tried

    @property
    def radius(self) -> float:
        """The robot's minimum turning radius (0 without a drive setup: no loops)."""
        return float(self.setup.robot.turning_radius) if self.setup is not None else 0.0

    @property
    def can_reverse(self) -> bool | None:
        """Whether the drive's robot may reverse (None without a drive setup)."""
        return None if self.setup is None else bool(self.setup.robot.can_reverse)

    def applies(self, target: Target) -> bool:
        """Whether loops may be driven onto `target`: it is the goal of a drive whose robot has
        a turning radius, and loops are on."""
        return self.params.loop_attempts > 0 and self.radius > 0.0 and self.applies_to(target)

    def applies_to(self, target: Target) -> bool:
        """Whether `target` is the drive's goal (the final leg, or the plan's last point on it)."""
        if self.setup is None:
            return False
        goal = self.setup.goal
        return target.final or math.dist(target.point, (goal[0], goal[1])) <= 1e-6

    @property
    def gave_up(self) -> bool:
        """Whether no further loop will be tried: the attempts are used up, or none fitted."""
        return self.loop is None and (self.attempts >= self.params.loop_attempts
                                      or (self.search is not None and self.search.loop is None))

    def turning(self, s: float) -> bool:
        """Whether arc length `s` along the current loop lies before its run-in."""
        return self.loop is not None and s < self.loop.runin_start

    def miss(self, state: RobotState, target: Target, stopped: bool = False) -> float | None:
        """How far the car will pass the goal (m) when it cannot get within the threshold
        without a loop: the goal lies inside its turning circle by more than the threshold, or
        it `stopped` short of it; None while it still can (or is within the threshold)."""
        assert self.setup is not None
        goal, threshold, r = self.setup.goal, self.setup.threshold(target), self.radius
        dx, dy = goal[0] - state.x, goal[1] - state.y
        distance = math.hypot(dx, dy)
        if distance <= threshold:
            return None
        c, s = math.cos(state.theta), math.sin(state.theta)
        ahead, side = dx * c + dy * s, -dx * s + dy * c
        inside = r - math.hypot(ahead, abs(side) - r)   # how far inside the circle on its side
        if inside > threshold:
            return inside
        return distance if stopped else None

    def start(self, state: RobotState, target: Target, miss: float,
              plan_heading: float | None) -> Loop | None:
        """Plan the next loop from the car's pose (None when the attempts are used up or none
        fits): onto the goal's heading, else the plan's end tangent (`plan_heading`, kept from
        the first loop on), trying every 45 degrees from it when the goal has no heading."""
        assert self.setup is not None
        self.misses.append(miss)
        self.loop = None
        if self.attempts >= self.params.loop_attempts:
            return None
        goal = self.setup.goal
        if self.heading is None:
            self.heading = goal.theta if goal.theta is not None else (
                plan_heading if plan_heading is not None else state.theta)
        runin = self.params.loop_runin * (1.0 + 0.5 * self.attempts)
        self.runins = [k * runin for k in RUNIN_CHOICES]
        search = find_loop((state.x, state.y, state.theta), (goal[0], goal[1]),
                           approach_headings(self.heading, goal.theta is None),
                           [k * self.radius for k in LOOP_RADII], self.runins, self.motion_free())
        self.search = search
        if search.loop is not None:
            self.attempts += 1
            self.loop = search.loop
        return self.loop

    def finish(self) -> None:
        """Drop the current loop (the follower has another target now)."""
        self.loop = None

    def motion_free(self):
        """The world's motion query for the robot's footprint (built once per drive)."""
        if self._motion_free is None:
            assert self.setup is not None
            self._motion_free = self.setup.world.queries(self.setup.footprint).motion_free
        return self._motion_free

    def reason(self, label: str) -> str | None:
        """What the loops did, for a stall message; None when none was needed."""
        if not self.misses:
            return None
        misses = ", ".join(f"{m:.3f}" for m in self.misses)
        search = self.search
        if search is not None and search.loop is None:
            return (f"{label}: the car cannot reverse and missed the goal by {self.misses[-1]:.3f} m, and "
                    f"none of the {search.tried} re-approach loops tried (turning left or right at "
                    f"radius {LOOP_RADII[-1] * self.radius:.2f}-{LOOP_RADII[0] * self.radius:.2f} m "
                    f"onto run-ins of {self.runins[0]:.2f}-{self.runins[-1]:.2f} m) is free"
                    f"{self._blocker(search)}")
        if self.loop is not None:
            return (f"{label}: driving re-approach loop {self.attempts} of loop_attempts="
                    f"{self.params.loop_attempts} ({self.loop.word}, radius {self.loop.radius:.2f} m, "
                    f"run-in {self.loop.runin:.2f} m) after missing the goal by {misses} m")
        return (f"{label}: the car cannot reverse; it drove {self.attempts} re-approach loops "
                f"(loop_attempts={self.params.loop_attempts}) and missed the goal by {misses} m")

    def _blocker(self, search: LoopSearch) -> str:
        """": the first one tried hits <what>" (what the world's motion query names), or ""."""
        if search.blocked_at is None or self.setup is None:
            return ""
        a, b = search.blocked_at
        contact = self.setup.world.motion_contact(Pose(*a), Pose(*b), self.setup.footprint)
        return f": the first one tried hits {contact.obstacle}" if contact is not None else ""

    def advice(self, target: Target) -> str | None:
        """What would let this follower's car onto the goal `target` when no loop did: loops
        switched back on, a longer run-in for loops that did not settle, else None."""
        if self.setup is None or self.radius <= 0.0 or not self.applies_to(target):
            return None
        p = self.params
        if p.loop_attempts <= 0 and not self.can_reverse:
            return "--set controller.loop_attempts=3 (re-approach loops onto the goal)"
        if self.attempts and self.gave_up and self.search is not None and self.search.loop is not None:
            return (f"--set controller.loop_runin={2.0 * p.loop_runin:g} (a longer run-in to settle "
                    "on the goal)")
        return None

    def reverse_switch(self) -> str | None:
        """The setting that lets a car that cannot reverse do so ("--set robot.reverse=true",
        where the robot has a `reverse` parameter), or None."""
        if self.setup is None or self.can_reverse or "reverse" not in self.setup.robot.get_params():
            return None
        return "--set robot.reverse=true"
