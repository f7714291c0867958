"""The default algorithms behind the plugin interfaces' methods, usable on their own.

`World`'s sampled motion check, rasterised occupancy grid and midpoint-rule terrain integral,
and `Planner`'s endpoint validation, live here so that navfw.interfaces holds only the abstract classes; a plugin that
overrides a method can still call the default it replaces.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Protocol, Sequence

import numpy as np

from navfw import contract, errors
from navfw.footprint import Disc, Footprint
from navfw.occupancy import Bounds, OccupancyGrid
from navfw.pose import Pose, wrap_angle
from navfw.types import Contact, Plan, PlanStatus, Problem


class CollisionQueries(Protocol):
    """What the defaults ask of a world (every navfw.interfaces.World answers it)."""

    @property
    def bounds(self) -> Bounds: ...

    @property
    def motion_resolution(self) -> float: ...

    def collision(self, pose: Pose, footprint: Footprint = ...) -> str | None: ...


class WorldQueries:
    """World.queries' default: `collision` and `motion_free` behind the fast queries' signatures."""

    def __init__(self, world: World, footprint: Footprint) -> None:
        collision, motion = world.collision, world.motion_free

        def pose_free(x: float, y: float, theta: float | None = None) -> bool:
            return collision(Pose(x, y, theta), footprint) is None

        def motion_free(ax: float, ay: float, at: float | None, bx: float, by: float,
                        bt: float | None) -> bool:
            return bool(motion(Pose(ax, ay, at), Pose(bx, by, bt), footprint))

        self.pose_free = pose_free
        self.motion_free = motion_free


def nice_step(x: float) -> float:
    """The largest 1, 2 or 5 times a power of ten that is <= x (x > 0)."""
    if not (x > 0 and math.isfinite(x)):
        return 1.0
    power = 10.0 ** math.floor(math.log10(x))
    for m in (5.0, 2.0, 1.0):
        if m * power <= x * (1 + 1e-9):
            return m * power
    return power


def interpolate_pose(a: Pose, b: Pose, t: float) -> Pose:
    """The pose at fraction t of the straight motion a -> b; the heading turns the short way."""
    ta, tb = a.theta, b.theta
    if ta is None or tb is None:
        theta = ta if tb is None else tb
    else:
        theta = ta + wrap_angle(tb - ta) * t
    return Pose(a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, theta)


def sampled_motion_contact(world: CollisionQueries, a: Pose, b: Pose, footprint: Footprint) -> Contact | None:
    """The default motion check: `collision` at evenly spaced poses (see World.motion_contact)."""
    a, b = Pose.of(a), Pose.of(b)
    step = float(world.motion_resolution)
    if footprint.smallest_dimension > 0:
        step = min(step, footprint.smallest_dimension / 2.0)
    reach = footprint.bounding_radius
    turn = 0.0 if a.theta is None or b.theta is None else abs(wrap_angle(b.theta - a.theta))
    travel = math.dist(a, b) + turn * reach        # how far any point of the footprint moves
    n = max(1, int(math.ceil(travel / max(step, 1e-9))))
    for k in range(n + 1):
        t = k / n
        hit = world.collision(interpolate_pose(a, b, t), footprint)
        if hit is not None:
            return Contact(t, hit)
    return None


def rasterise_collision(world: CollisionQueries, resolution: float, footprint: Footprint) -> OccupancyGrid:
    """An occupancy grid over the world's bounds: a cell is blocked when `footprint` at its
    centre collides (or the centre is outside the bounds); no margin is added here."""
    b = world.bounds
    nx = max(1, int(math.ceil(b.width / resolution - 1e-9)))
    ny = max(1, int(math.ceil(b.height / resolution - 1e-9)))
    blocked = np.zeros((ny, nx), dtype=bool)
    for iy in range(ny):
        y = b.ymin + (iy + 0.5) * resolution
        for ix in range(nx):
            x = b.xmin + (ix + 0.5) * resolution
            blocked[iy, ix] = (x > b.xmax or y > b.ymax
                               or world.collision(Pose(x, y), footprint) is not None)
    return OccupancyGrid(blocked, b.xmin, b.ymin, resolution)


#: Headings tried for a pose without one by planners that pick the heading themselves.
FREE_HEADINGS = 72


def validate_endpoints(problem: Problem, any_heading: bool = False) -> Plan | None:
    """A Plan with status invalid_start/invalid_goal when an endpoint is unusable, else None.

    A pose without a heading is checked with the footprint's bounding disc, or, with
    `any_heading` (planners that choose the heading), accepted when the footprint is free at one
    of FREE_HEADINGS headings."""
    footprint = problem.footprint
    planar = footprint if type(footprint) is Disc else problem.planar_footprint
    start, goal = problem.start, problem.goal
    if planar is footprint or not any_heading:
        # The usual answer, both endpoints free (None needs no contract check), in two queries;
        # a hit, or a heading sweep, takes the loop below, which words the message.
        collision = problem.world.collision
        if collision(start, footprint if start.theta is not None else planar) is None \
                and collision(goal, footprint if goal.theta is not None else planar) is None:
            return None
    for which, pose, status in (("start", problem.start, PlanStatus.INVALID_START),
                                ("goal", problem.goal, PlanStatus.INVALID_GOAL)):
        sweep = any_heading and pose.theta is None and problem.planar_footprint is not problem.footprint
        if sweep:
            hit = problem.world.collision(Pose(pose[0], pose[1], 0.0), problem.footprint)
            if hit is not None and free_heading_at(problem, pose) is not None:
                hit = None
        else:
            footprint = problem.footprint if pose.theta is not None else problem.planar_footprint
            hit = contract.collision(problem.world, problem.world.collision(pose, footprint))
        if hit is not None:
            why = ""
            if sweep:
                why = (f" at every one of {FREE_HEADINGS} headings (the "
                       f"{problem.footprint.describe()} footprint)")
            elif pose.theta is None and problem.planar_footprint is not problem.footprint:
                why = (f"; with no heading the {problem.footprint.describe()} footprint is checked as its "
                       f"bounding disc of radius {problem.planar_footprint.radius:.3g} m: give a heading "
                       f"X,Y,THETA to check it at that heading")
            return Plan(status, message=f"{which} ({pose[0]:g}, {pose[1]:g}) is {hit}{why}")
    return None


def free_heading_at(problem: Problem, point: Any, prefer: float = 0.0) -> float | None:
    """The heading nearest `prefer` (of FREE_HEADINGS) at which the footprint placed at `point`
    is free, or None when it collides at every one."""
    steps = [(k + 1) // 2 * (1 if k % 2 else -1) for k in range(FREE_HEADINGS)]   # 0, 1, -1, 2, ...
    for k in steps:
        theta = prefer + k * 2.0 * math.pi / FREE_HEADINGS
        pose = Pose(point[0], point[1], theta)
        if problem.world.collision(pose, problem.footprint) is None:
            return pose.theta
    return None


def bad_endpoint(which: str, value: Any) -> str | None:
    """Why `value` is not a usable start/goal pose, or None."""
    if type(value) is Pose or (type(value) is tuple and len(value) == 2
                               and type(value[0]) is float and type(value[1]) is float):
        if math.isfinite(value[0]) and math.isfinite(value[1]):
            return None                       # a Pose is finite by construction; a float pair here
    try:
        items = tuple(value)
    except TypeError:
        return f"{which} {value!r} is not a point"
    if len(items) not in (2, 3):
        raise errors.BadInput(f"a point needs two coordinates, got {items}")
    coords = items[:2] + ((items[2],) if len(items) == 3 and items[2] is not None else ())
    try:
        if all(math.isfinite(float(c)) for c in coords):
            return None
    except (TypeError, ValueError):
        pass
    return f"{which} {items} is not a finite point"


def endpoint_pose(which: str, value: Any) -> Pose | str:
    """`value` as a Pose, or why it is not a usable start/goal (`bad_endpoint`'s message).
    A Pose passes as it is and a pair of finite floats becomes one without a second check
    (Planner.plan's two endpoints, every plan)."""
    if type(value) is Pose:
        return value
    if type(value) is tuple and len(value) == 2:
        x, y = value
        if type(x) is float and type(y) is float and math.isfinite(x) and math.isfinite(y):
            return Pose._finite_point(x, y)
    bad = bad_endpoint(which, value)
    return bad if bad is not None else Pose.of(value)


def same_heading(problem: Problem) -> bool:
    """Whether staying at the start also satisfies the goal's heading."""
    goal, start = problem.goal.theta, problem.start.theta
    return goal is None or start is None or abs(wrap_angle(goal - start)) <= 1e-12


def midpoint_segment_cost(terrain_cost: Callable[[Any], float], a: Sequence[float],
                          b: Sequence[float], step: float) -> float:
    """The midpoint rule: n = ceil(length / step) equal pieces, each costed at its midpoint by
    `terrain_cost(point)`; approximate (low where a piece clips a costly corner)."""
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0.0:
        return 0.0
    n = max(1, int(math.ceil(length / step)))
    total = 0.0
    for k in range(n):
        t = (k + 0.5) / n
        total += float(terrain_cost((a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)))
    return total * length / n


def queries_per_footprint(world: Any, footprint: Any, build: Any) -> Any:
    """`build(footprint)` once per footprint for this world (None where it cannot be built),
    kept on the world; the last footprint asked for is found without hashing it (hashing a
    polygon costs ~1 us, and a planner asks for the same footprint every state)."""
    last = world.__dict__.get("_last_queries")
    if last is not None and last[0] is footprint:
        return last[1]
    cache = world.__dict__.setdefault("_queries", {})
    if footprint in cache:
        found = cache[footprint]
    else:
        found = cache[footprint] = build(footprint)
    world.__dict__["_last_queries"] = (footprint, found)
    return found
