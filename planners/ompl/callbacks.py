"""The Python objects OMPL calls back: validity checker, motion validator, terrain objective."""

from __future__ import annotations

import functools
import math
from typing import Any, Callable

from navfw.planners.ompl.discovery import modules
from navfw.types import Problem


class Counters:
    """Validity and motion checks made, and the first exception a world callback raised."""

    __slots__ = ("states", "motions", "error")

    def __init__(self) -> None:
        self.states = 0
        self.motions = 0
        self.error: BaseException | None = None


def validity_checker(problem: Problem, counters: Counters) -> Callable[[Any], bool]:
    """state -> bool: the footprint at the state's position is collision-free.

    Returns a real Python bool (OMPL's nanobind binding rejects numpy.bool_). An exception
    in the world is recorded and the state reported invalid; the planner then stops and the
    exception is raised after solve() returns, naming the world.
    """
    collision = problem.world.collision
    radius = problem.radius

    def is_valid(state: Any) -> bool:
        counters.states += 1
        try:
            return collision((state[0], state[1]), radius) is None
        except BaseException as exc:  # noqa: BLE001 - carried across the C++ boundary
            if counters.error is None:
                counters.error = exc
            return False

    return is_valid


#: Python objects handed to OMPL (motion validators, objectives) that are still alive.
_LIVE_CALLBACKS = [0]


def live_callbacks() -> int:
    """How many navfw callback objects OMPL still holds (the leak report hides when > 0)."""
    return _LIVE_CALLBACKS[0]


@functools.lru_cache(maxsize=None)
def motion_validator_class() -> type:
    ob, _, _ = modules()

    class WorldMotionValidator(ob.MotionValidator):
        """OMPL motion validity = the world's own (exact or continuous) motion query."""

        def __init__(self, si: Any, problem: Problem, counters: Counters) -> None:
            super().__init__(si)
            _LIVE_CALLBACKS[0] += 1
            self.motion_free = problem.world.motion_free
            self.radius = problem.radius
            self.counters = counters

        def __del__(self) -> None:
            _LIVE_CALLBACKS[0] -= 1

        def checkMotion(self, a: Any, b: Any, *last_valid: Any) -> bool:  # noqa: N802 - OMPL's name
            c = self.counters
            c.motions += 1
            try:
                return bool(self.motion_free((a[0], a[1]), (b[0], b[1]), self.radius))
            except BaseException as exc:  # noqa: BLE001
                if c.error is None:
                    c.error = exc
                return False

    return WorldMotionValidator


@functools.lru_cache(maxsize=None)
def terrain_objective_class() -> type:
    ob, _, _ = modules()

    class TerrainObjective(ob.OptimizationObjective):
        """Cost = integral of world.terrain_cost along the motion (midpoint rule at `step` m).

        Terrain costs are >= 1, so the Euclidean distance is an admissible heuristic.
        """

        def __init__(self, si: Any, terrain: Callable[[Any], float], step: float,
                     batch: Callable[[Any], Any] | None = None) -> None:
            super().__init__(si)
            _LIVE_CALLBACKS[0] += 1
            self.terrain = terrain
            self.step = step
            self.batch = batch

        def __del__(self) -> None:
            _LIVE_CALLBACKS[0] -= 1

        def stateCost(self, s: Any) -> Any:  # noqa: N802
            return ob.Cost(float(self.terrain((s[0], s[1]))))

        def motionCost(self, a: Any, b: Any) -> Any:  # noqa: N802
            return ob.Cost(segment_terrain_cost(self.terrain, (a[0], a[1]), (b[0], b[1]), self.step,
                                                self.batch))

        def motionCostHeuristic(self, a: Any, b: Any) -> Any:  # noqa: N802
            return ob.Cost(math.hypot(b[0] - a[0], b[1] - a[1]))

    return TerrainObjective


def segment_terrain_cost(terrain: Callable[[Any], float], a: tuple[float, float],
                         b: tuple[float, float], step: float,
                         batch: Callable[[Any], Any] | None = None) -> float:
    """The integral of terrain cost along a->b by the midpoint rule with pieces <= step.

    `batch` (a world's `terrain_costs(points)`, when it has one) evaluates every midpoint in
    one call; the midpoints and the summation order are the same, so the result is identical.
    """
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0.0:
        return 0.0
    n = max(1, int(math.ceil(length / step)))
    if batch is not None:
        import numpy as np

        t = (np.arange(n) + 0.5) / n
        points = np.column_stack((a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t))
        return sum(np.asarray(batch(points), dtype=float).tolist()) * length / n
    total = 0.0
    for k in range(n):
        t = (k + 0.5) / n
        total += float(terrain((a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)))
    return total * length / n


def footprint_collision(problem: Problem) -> Callable[[float, float, float], str | None]:
    """(x, y, theta) -> what the robot's footprint hits there, or None.

    A disc (or no footprint) asks the world the 0.1 way, world.collision(point, radius), which
    every world answers; a polygon asks world.collision(Pose, footprint) (the 0.2 contract).
    """
    world = problem.world
    footprint = getattr(problem, "footprint", None)
    radius = getattr(footprint, "radius", None)
    if footprint is None or radius is not None:
        r = float(radius) if radius is not None else float(problem.radius)
        collision = world.collision
        return lambda x, y, theta: collision((x, y), r)
    from navfw.pose import Pose

    return lambda x, y, theta: world.collision(Pose(x, y, theta), footprint)


def pose_validity_checker(problem: Problem, counters: Counters,
                          read: Callable[[Any], tuple[float, float, float]]) -> Callable[[Any], bool]:
    """state -> bool for an oriented space: the footprint at (x, y, heading) is free.

    Same contract as `validity_checker`: a real bool, world exceptions recorded and re-raised
    after solve().
    """
    collide = footprint_collision(problem)

    def is_valid(state: Any) -> bool:
        counters.states += 1
        try:
            return collide(*read(state)) is None
        except BaseException as exc:  # noqa: BLE001 - carried across the C++ boundary
            if counters.error is None:
                counters.error = exc
            return False

    return is_valid


@functools.lru_cache(maxsize=None)
def curve_motion_validator_class() -> type:
    ob, _, _ = modules()

    class CurveMotionValidator(ob.MotionValidator):
        """Motion validity on SE(2) / Dubins / Reeds-Shepp: the state validity checker at the
        poses curves.motion_params picks (at most `step` apart, and every cusp), the very
        poses the plan's rows are read at."""

        def __init__(self, si: Any, step: float, turning_radius: float,
                     read: Callable[[Any], tuple[float, float, float]], counters: Counters) -> None:
            super().__init__(si)
            _LIVE_CALLBACKS[0] += 1
            self.si_ = si
            self.space = si.getStateSpace()
            self.step = step
            self.turning_radius = turning_radius
            self.read = read
            self.counters = counters
            self.work = self.space.allocState()

        def __del__(self) -> None:
            _LIVE_CALLBACKS[0] -= 1

        def checkMotion(self, a: Any, b: Any, *last_valid: Any) -> bool:  # noqa: N802 - OMPL's name
            from navfw.planners.ompl.curves import motion_params

            self.counters.motions += 1
            si, space, work = self.si_, self.space, self.work
            if not si.isValid(b):
                return False
            for t in motion_params(space, self.read, a, b, self.step, self.turning_radius,
                                   work)[1:-1]:
                space.interpolate(a, b, t, work)
                if not si.isValid(work):
                    return False
            return True

    return CurveMotionValidator
