"""Short moves out of a start (or into a goal) that the SE(2) grid planners' conservative grid
refuses although the world calls the pose free, checked with the world's own queries.

Why: the planners' collision grid blocks every cell closer than a check margin to anything the
world blocks (cells reaching past the map's bounds included), so that poses between the core's
sub-steps are free too. A start 0.05 m from the map edge is then refused, though the world says
it is free. Instead of shrinking the margin (which let real paths cut corners), the search
leaves such a start by one of a few short straight or full-lock moves (forward, and reverse
when allowed) whose every pose is checked by the world itself - the world's pose query at
steps of at most a tenth of the footprint's smallest dimension along each arc, and its motion
query between consecutive dense poses, exactly what the independent path checker asks - and
that end on a pose the conservative grid accepts; the search starts from those ends. A goal the
grid refuses is entered the same way, by moves into it from grid-accepted poses.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from navfw.footprint import Disc

#: Pose-query step along an arc when the footprint has no extent (a point robot).
POINT_CHECK_STEP = 0.01


@dataclass(frozen=True)
class EndMove:
    """One checked move between an endpoint and a pose the conservative grid accepts."""

    steer: int              # -1 right, 0 straight, +1 left
    length: float           # metres, negative = reverse
    pose: tuple[float, float, float]   # the grid-accepted end (a root, or a shot's target)
    cost: float             # the search's cost of driving the move
    poses: np.ndarray       # (N, 3) dense poses of the move in driving order
    #: Whether the path's shortcut pass may replace the move (the lattice's arcs onto its
    #: headings, checked as the search checks primitives); moves the world's own queries had to
    #: check stay.
    loose: bool = False

    @property
    def direction(self) -> int:
        return 1 if self.length > 0 else -1


def _speaks_poses(method: Any) -> bool:
    names = list(inspect.signature(method).parameters)
    return len(names) >= 2 and names[1] != "radius"


class WorldQueries:
    """The world's own pose and motion queries for one footprint, in the world's contract form
    (0.2: poses and footprints; 0.1: points and radii, no polygons, no motion query)."""

    def __init__(self, world: Any, footprint: Any) -> None:
        self.world, self.footprint = world, footprint
        self.poses = _speaks_poses(world.collision)
        motion = getattr(world, "motion_contact", None)
        self.motion = motion if motion is not None and _speaks_poses(motion) else None
        #: A 0.1 world cannot check a polygon: no exempt moves there.
        self.usable = self.poses or isinstance(footprint, Disc)
        #: The world's per-footprint queries (`World.queries`: the same answers as `collision`
        #: and `motion_contact`, compiled on the built-in worlds) when it offers them. Why: a
        #: goal the grid refuses took 6 moves x ~100 `collision` calls of ~55 us each, 17 ms
        #: of a 40 ms lattice plan on the held-out warehouse.
        offered = getattr(world, "queries", None)
        self.compiled = offered(footprint) if self.poses and self.motion is not None \
            and callable(offered) else None

    def pose_free(self, x: float, y: float, th: float) -> bool:
        """Whether the world's own pose query calls the footprint at (x, y, th) free."""
        from navfw.pose import Pose
        if self.compiled is not None:
            return bool(self.compiled.pose_free(x, y, th))
        if self.poses:
            return self.world.collision(Pose(x, y, th), self.footprint) is None
        return self.usable and self.world.collision((x, y), self.footprint.radius) is None

    def motion_free(self, a: tuple[float, float, float], b: tuple[float, float, float]) -> bool:
        """Whether the world's exact motion query (when it has one) calls the move a->b free."""
        from navfw.pose import Pose
        if self.compiled is not None:
            return bool(self.compiled.motion_free(*a, *b))
        return self.motion is None or self.motion(Pose(*a), Pose(*b), self.footprint) is None


def world_move_free(queries: WorldQueries, poses: np.ndarray, steer: int, radius: float) -> bool:
    """Whether the world calls a dense move free: its pose query along every arc between
    consecutive poses (at the checker's steps of a tenth of the smallest dimension, and three
    times as densely) and its motion query between them."""
    from navfw.se2.curves import advance
    dim = queries.footprint.smallest_dimension
    check = dim / 10.0 if dim > 0 else POINT_CHECK_STEP
    if not queries.pose_free(*poses[0]):
        return False
    for a, b in zip(poses[:-1], poses[1:]):
        chord = math.hypot(b[0] - a[0], b[1] - a[1])
        dth = abs(b[2] - a[2])
        arc = chord if dth < 1e-12 else chord * (dth / 2.0) / math.sin(dth / 2.0)
        signed = arc if (b[0] - a[0]) * math.cos(a[2]) + (b[1] - a[1]) * math.sin(a[2]) >= 0 \
            else -arc
        n = max(1, math.ceil(arc / check))
        for count in (n, 3 * n):
            for j in range(1, count + 1):
                x, y, th = advance(a[0], a[1], a[2], steer, signed * j / count, radius)
                if not queries.pose_free(x, y, th):
                    return False
        if not queries.motion_free(a, b):
            return False
    return True


def end_moves(world: Any, footprint: Any, pose: tuple[float, float, float], radius: float,
              step: float, unit: float, reverse: bool,
              grid_free: Callable[[float, float, float], bool], penalties: tuple[float, float],
              entering: bool, longest: float) -> list[EndMove]:
    """Moves out of `pose` (or, `entering`, into it) of whole multiples of `unit` metres up to
    `longest`, straight or at full lock, forward (and reverse when allowed): per kind of move the
    two shortest whose far end `grid_free(x, y, th)` accepts and whose every pose the world calls
    free (a move that hits something stops its kind). Costs as the search's primitives."""
    from navfw.se2.curves import advance, walk
    queries = WorldQueries(world, footprint)
    if not queries.usable or not queries.pose_free(*pose):
        return []
    reverse_penalty, turn_penalty = penalties
    moves: list[EndMove] = []
    directions = (1.0, -1.0) if reverse else (1.0,)
    count = max(1, int(math.ceil(longest / unit - 1e-9)))
    for direction in directions:
        for steer in (0, 1, -1):
            found = 0
            for k in range(1, count + 1):
                length = direction * k * unit
                far = advance(pose[0], pose[1], pose[2], steer, -length if entering else length,
                              radius)
                if not grid_free(*far):      # cheap first: the world's queries only for ends
                    continue                 # the search can use
                origin = far if entering else pose
                poses = walk(origin[0], origin[1], origin[2], np.array([steer], dtype=np.int64),
                             np.array([length / radius]), radius, step)
                if entering:
                    poses[-1] = pose
                if not world_move_free(queries, poses, steer, radius):
                    break        # a longer move of this kind drives through the same poses
                end = poses[0] if entering else poses[-1]
                cost = abs(length) * (reverse_penalty if length < 0 else 1.0) * \
                    (turn_penalty if steer else 1.0)
                moves.append(EndMove(steer, length, tuple(float(v) for v in end), cost, poses))
                found += 1
                if found == 2:
                    break
    return moves
