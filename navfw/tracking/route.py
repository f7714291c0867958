"""An SE(2) plan as a controller follows it: direction runs split at cusps, projection, look-ahead.

A plan (rows [x, y, theta]; or (x, y) points, whose headings are their chords' directions) is
split into *runs* of constant direction of travel: a step is reversing when its chord points
against the heading of the pose it ends at (a Reeds-Shepp cusp is where that flips). Each run
carries the travel heading at its vertices (theta, plus pi when reversing) and a virtual
straight extension past its end along the travel heading there, so a robot approaching a cusp
or the goal pursues the line it must arrive on (that is what makes the final heading right).
`RouteMemory` keeps the route across the runner's legs (each leg hands the rest of the plan).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from navfw.types import RobotState, Target

#: Steps shorter than this (m) keep the previous step's direction (their chord has none).
_TINY = 1e-9


def wrap(angle: float) -> float:
    """`angle` wrapped into [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class Projection:
    """The closest point of a run to a position."""

    index: int        # segment index within the run
    s: float          # arc length at the closest point
    distance: float   # distance from the position to it
    point: tuple[float, float]
    heading: float    # travel heading of the run there


class Run:
    """A stretch of constant direction of travel (+1 forward, -1 reverse) with its extension."""

    def __init__(self, xy: np.ndarray, travel: np.ndarray, direction: int, final: bool,
                 extension: float) -> None:
        self.direction, self.final = direction, final
        end_heading = float(travel[-1])
        ext = np.array([[xy[-1, 0] + extension * math.cos(end_heading),
                         xy[-1, 1] + extension * math.sin(end_heading)]])
        pts = np.vstack([xy, ext])
        self.points: list[tuple[float, float]] = [(float(a), float(b)) for a, b in pts]
        self.travel: list[float] = [float(t) for t in travel] + [end_heading]
        seg = np.hypot(*np.diff(pts, axis=0).T)
        self.s: list[float] = np.concatenate([[0.0], np.cumsum(seg)]).tolist()
        #: Arc length where the real run ends (the cusp or the goal); past it is the extension.
        self.s_end = self.s[-2]

    def project(self, x: float, y: float, start: int, window: float) -> Projection:
        """The closest point to (x, y) on segments from `start` on, within `window` of arc length."""
        pts, s = self.points, self.s
        best = (math.inf, start, 0.0)
        for i in range(start, len(pts) - 1):
            (px, py), (qx, qy) = pts[i], pts[i + 1]
            ex, ey = qx - px, qy - py
            a = ex * ex + ey * ey
            t = 0.0 if a == 0.0 else min(1.0, max(0.0, ((x - px) * ex + (y - py) * ey) / a))
            d = math.hypot(px + t * ex - x, py + t * ey - y)
            if d < best[0]:
                best = (d, i, t)
            if s[i + 1] - s[start] > window:
                break
        d, i, t = best
        (px, py), (qx, qy) = pts[i], pts[i + 1]
        h0, h1 = self.travel[i], self.travel[i + 1]
        heading = h0 + t * wrap(h1 - h0)
        return Projection(i, s[i] + t * (s[i + 1] - s[i]), d,
                          (px + t * (qx - px), py + t * (qy - py)), wrap(heading))

    def index_before(self, index: int, distance: float) -> int:
        """The first segment within `distance` of arc length before segment `index`."""
        s, j = self.s, index
        while j > 0 and s[index] - s[j - 1] <= distance:
            j -= 1
        return j

    def point_at(self, arc: float) -> tuple[float, float]:
        """The point at arc length `arc` (clamped to the run and its extension)."""
        s, pts = self.s, self.points
        arc = min(max(arc, 0.0), s[-1])
        i = int(np.searchsorted(s, arc, side="right")) - 1
        i = min(max(i, 0), len(pts) - 2)
        length = s[i + 1] - s[i]
        t = 0.0 if length <= 0.0 else (arc - s[i]) / length
        (px, py), (qx, qy) = pts[i], pts[i + 1]
        return (px + t * (qx - px), py + t * (qy - py))


def split_runs(rows: np.ndarray, extension: float, min_final: float = 0.0) -> list[Run]:
    """`rows` ([x, y, theta], N >= 1) as runs of constant direction (the last one `final`).

    A last run shorter than `min_final` (m) after a cusp is folded into the run before it:
    a few centimetres of wiggle a Reeds-Shepp shot leaves at the goal are no manoeuvre a car
    can drive, and the side of the goal the plan really arrives from is the run before."""
    xy, theta = rows[:, :2], rows[:, 2]
    chords = np.diff(xy, axis=0)
    directions: list[int] = []
    for k, (cx, cy) in enumerate(chords):
        if math.hypot(cx, cy) <= _TINY:
            directions.append(directions[-1] if directions else 1)
            continue
        h = theta[k + 1]
        directions.append(1 if cx * math.cos(h) + cy * math.sin(h) >= 0.0 else -1)
    if not directions:          # a single pose: a run of one point (only its extension)
        return [Run(xy, theta.copy(), 1, True, extension)]
    last = len(directions) - 1
    while last > 0 and directions[last] == directions[-1]:
        last -= 1
    if directions[last] != directions[-1] and float(np.hypot(*chords[last + 1:].T).sum()) < min_final:
        directions[last + 1:] = [directions[last]] * (len(directions) - last - 1)
    runs, begin = [], 0
    for k in range(1, len(directions) + 1):
        if k == len(directions) or directions[k] != directions[begin]:
            d = directions[begin]
            travel = theta[begin:k + 1] + (0.0 if d > 0 else math.pi)
            runs.append(Run(xy[begin:k + 1], travel, d, k == len(directions), extension))
            begin = k
    return runs


def rows_of(state: RobotState, target: Target) -> tuple[np.ndarray, bool]:
    """The plan ahead as [x, y, theta] rows starting at the robot; whether they are SE(2) poses.

    2-D paths (and a bare target point) get the direction of each chord as heading; the last
    pose gets the target's wanted heading when there is one."""
    here = np.array([[state.x, state.y, state.theta]])
    if target.poses is not None and len(target.poses):
        return np.vstack([here, np.asarray(target.poses, dtype=float)[:, :3]]), True
    if target.path is not None and len(target.path):
        xy = np.asarray(target.path, dtype=float)[:, :2]
    else:
        xy = np.array([target.point], dtype=float)
    xy = np.vstack([here[:, :2], xy])
    chords = np.diff(xy, axis=0)
    headings = [state.theta]
    for cx, cy in chords:
        headings.append(math.atan2(cy, cx) if math.hypot(cx, cy) > _TINY else headings[-1])
    if target.heading is not None:
        headings[-1] = float(target.heading)
    return np.column_stack([xy, headings]), False


class RouteMemory:
    """The route being followed, kept while each new target's plan is the rest of it."""

    def __init__(self, extension: float, min_final: float = 0.0) -> None:
        self.extension, self.min_final = extension, min_final
        self.reset()

    def reset(self) -> None:
        self.rows: np.ndarray | None = None
        #: Whether the route's headings are the plan's own (else a 2-D path's chord directions).
        self.se2 = False
        self.runs: list[Run] = []
        self.run = 0          # current run
        self.index = 0        # current segment within it
        self._key: tuple | None = None
        self._held: tuple = ()

    def update(self, state: RobotState, target: Target) -> bool:
        """Adopt the target's plan unless it is the rest of the current route; whether it was new."""
        key = (id(target.poses), id(target.path), target.point, target.heading, target.final)
        if key == self._key:
            return False
        self._key, self._held = key, (target.poses, target.path)
        if self.rows is not None and self._continues(target):
            if target.final and target.heading is not None:
                self._set_goal_heading(float(target.heading))
            return False
        rows, self.se2 = rows_of(state, target)
        self.rows = rows
        self.runs = split_runs(rows, self.extension, self.min_final)
        self.run, self.index = 0, 0
        return True

    def follow(self, rows: np.ndarray) -> None:
        """Follow `rows` ([x, y, theta], a manoeuvre from the robot that ends where the route
        does) instead of the rest of the route; the current target's plan stays adopted."""
        self.rows = np.asarray(rows, dtype=float)
        self.runs = split_runs(self.rows, self.extension, self.min_final)
        self.run, self.index = 0, 0

    def _continues(self, target: Target) -> bool:
        rows = self.rows
        assert rows is not None
        if target.poses is not None and len(target.poses):
            rest = np.asarray(target.poses, dtype=float)[:, :3]
            return len(rest) <= len(rows) and np.array_equal(rows[-len(rest):], rest)
        if target.path is not None and len(target.path):
            rest = np.asarray(target.path, dtype=float)[:, :2]
            return len(rest) <= len(rows) and np.array_equal(rows[-len(rest):, :2], rest)
        # The final leg hands no path: keep the route when it ends on the target point.
        return math.dist(tuple(rows[-1, :2]), target.point) <= 1e-6

    def _set_goal_heading(self, heading: float) -> None:
        """Make the goal heading the last pose's (a 2-D plan's last chord may point elsewhere)."""
        rows = self.rows
        assert rows is not None
        if abs(wrap(float(rows[-1, 2]) - heading)) <= 1e-9:
            return
        rows = rows.copy()
        rows[-1, 2] = heading
        run, index = self.run, self.index
        self.rows, self.runs = rows, split_runs(rows, self.extension, self.min_final)
        if run < len(self.runs):
            self.run, self.index = run, min(index, len(self.runs[run].points) - 2)
        else:
            self.run, self.index = len(self.runs) - 1, 0
