"""Re-approach loops: the manoeuvre that brings a forward-only car back onto a goal it missed.

A loop is a Dubins path (turns of a fixed radius and straight lines, driven forwards) from the
car's pose to a pose a straight *run-in* before the goal, facing along the approach heading,
then that run-in onto the goal: long enough for a tracker to converge on the line before it
arrives. `find_loop` tries the alternatives in order (approach headings, turning radii, run-in
lengths, then every Dubins word: left or right turn-arounds, shortest first) and keeps the first
one whose every step the world's motion query finds free for the robot's footprint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

#: Spacing (m) of the poses a loop is sampled at (each step checked as a straight motion;
#: a 0.02 m chord of a 0.3 m arc strays 0.17 mm from it).
LOOP_STEP = 0.02
#: Steering signs of a Dubins word's segments, as letters.
_LETTERS = {1: "L", 0: "S", -1: "R"}

MotionFree = Callable[[float, float, float, float, float, float], bool]


@dataclass(frozen=True)
class Loop:
    """A re-approach manoeuvre: poses from the car round onto a straight run-in ending at the goal."""

    rows: np.ndarray      # (N, 3) [x, y, theta], theta wrapped into [-pi, pi)
    runin_start: float    # length (m) along `rows` (their chords) where the straight run-in begins
    radius: float         # the turning radius it was planned with (m)
    runin: float          # the run-in's length (m)
    heading: float        # the approach heading along the run-in (rad)
    word: str             # the Dubins word of the turn-around, e.g. "RSR"

    @property
    def length(self) -> float:
        """Length from the car to the goal along the rows (m)."""
        return float(np.hypot(*np.diff(self.rows[:, :2], axis=0).T).sum())


@dataclass(frozen=True)
class LoopSearch:
    """What `find_loop` found: the loop (None when none fits), how many it tried, and for the
    first one tried (the preferred) which step was blocked."""

    loop: Loop | None
    tried: int
    blocked_at: tuple[np.ndarray, np.ndarray] | None = None   # the blocked step's two poses


def candidate(pose: Sequence[float], goal: Sequence[float], heading: float, radius: float,
              runin: float, steer: np.ndarray, lengths: np.ndarray) -> Loop:
    """The loop of one Dubins word (`steer`, `lengths` in radius units) from `pose` to the
    run-in start, then the run-in onto `goal` along `heading`, sampled every LOOP_STEP."""
    from navfw.se2.curves import walk

    x, y, theta = (float(v) for v in pose[:3])
    gx, gy = float(goal[0]), float(goal[1])
    turn = walk(x, y, theta, steer.astype(np.int64), lengths.astype(float), radius, LOOP_STEP)
    n = max(1, int(math.ceil(runin / LOOP_STEP)))
    t = np.linspace(runin, 0.0, n + 1)[1:]
    straight = np.column_stack([gx - t * math.cos(heading), gy - t * math.sin(heading),
                                np.full(n, heading)])
    rows = np.vstack([turn, straight])
    rows[:, 2] = (rows[:, 2] + math.pi) % (2.0 * math.pi) - math.pi
    rows[-1, :2] = gx, gy
    # Measured along the sampled poses, as a tracker measures its progress along them.
    turn_length = float(np.hypot(*np.diff(turn[:, :2], axis=0).T).sum())
    word = "".join(_LETTERS[int(s)] for s, length in zip(steer, lengths) if length > 1e-12)
    return Loop(rows, turn_length, radius, runin, heading, word or "S")


def first_blocked(rows: np.ndarray, motion_free: MotionFree) -> int | None:
    """The index of the first row whose step from the row before is not free, or None."""
    for i in range(1, len(rows)):
        a, b = rows[i - 1], rows[i]
        if not motion_free(a[0], a[1], a[2], b[0], b[1], b[2]):
            return i
    return None


def find_loop(pose: Sequence[float], goal: Sequence[float], headings: Sequence[float],
              radii: Sequence[float], runins: Sequence[float],
              motion_free: MotionFree) -> LoopSearch:
    """The first free loop from `pose` onto `goal`, trying every approach heading (preferred
    first), then every turning radius, run-in length and Dubins word (shortest first)."""
    from navfw.se2.curves import dubins_words

    tried, blocked_at = 0, None
    x, y, theta = (float(v) for v in pose[:3])
    for heading in headings:
        for radius in radii:
            for runin in runins:
                sx = goal[0] - runin * math.cos(heading) - x
                sy = goal[1] - runin * math.sin(heading) - y
                c, s = math.cos(theta), math.sin(theta)
                rel = ((c * sx + s * sy) / radius, (-s * sx + c * sy) / radius, heading - theta)
                for _, steer, lengths in dubins_words(*rel):
                    loop = candidate(pose, goal, heading, radius, runin, steer, lengths)
                    tried += 1
                    hit = first_blocked(loop.rows, motion_free)
                    if hit is None:
                        return LoopSearch(loop, tried, blocked_at)
                    if blocked_at is None:
                        blocked_at = (loop.rows[hit - 1].copy(), loop.rows[hit].copy())
    return LoopSearch(None, tried, blocked_at)


def approach_headings(preferred: float, free: bool) -> list[float]:
    """The approach headings to try: the preferred one (the plan's end tangent, or the goal's
    heading), and for a goal without a heading every 45 degrees from it (nearest first)."""
    if not free:
        return [preferred]
    turns = [0.0, 0.25, -0.25, 0.5, -0.5, 0.75, -0.75, 1.0]
    return [(preferred + k * math.pi + math.pi) % (2.0 * math.pi) - math.pi for k in turns]
