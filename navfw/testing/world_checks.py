"""World checks: the collision, motion and occupancy queries agree with each other on random
seeded queries, bounds and costs are sane, built-in cases are valid queries."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw import errors
from navfw.footprint import Disc, Footprint, Polygon
from navfw.defaults import interpolate_pose
from navfw.pose import Pose
from navfw.testing.runner import Checks, fmt, require
from navfw.types import Case, Contact, WorldDrawing

SEED = 2024
POINTS = 300
SEGMENTS = 150
CELLS = 300


def _footprints(world: Any) -> tuple[Footprint, ...]:
    """A point robot, a disc a little bigger than a grid cell (at most 2% of the smaller side)
    and a box 2.5 times as long as wide, the disc's diameter long."""
    b = world.bounds
    r = min(0.02 * min(b.width, b.height), 1.5 * float(world.default_resolution))
    return (Disc(0.0), Disc(r), Polygon.box(2.0 * r, 0.8 * r))


def supported_footprints(world: Any) -> tuple[tuple[Footprint, ...], str]:
    """The kit's footprints the world accepts, and a note on a polygon it refuses.

    A world may refuse polygon footprints with navfw.errors.BadInput (0.2 allows disc-only
    worlds, with a one-line message); its polygon queries are then not checked.
    """
    footprints = _footprints(world)
    b = world.bounds
    centre = Pose((b.xmin + b.xmax) / 2, (b.ymin + b.ymax) / 2, 0.0)
    try:
        world.collision(centre, footprints[-1])
    except errors.BadInput as exc:
        return footprints[:-1], f"polygons refused ({exc})"
    return footprints, ""


def _collision(world: Any, pose: Any, footprint: Footprint) -> str | None:
    # A Pose iterates as its point only: keep its heading.
    return world.collision(pose if isinstance(pose, Pose) else Pose.of(tuple(pose)), footprint)


def _contact(world: Any, a: Any, b: Any, footprint: Footprint) -> Contact | None:
    return world.motion_contact(Pose.of(a), Pose.of(b), footprint)


def _inside(world: Any, rng: np.random.Generator, n: int) -> np.ndarray:
    """n random poses (x, y, theta) inside the bounds."""
    b = world.bounds
    return np.column_stack((rng.uniform(b.xmin, b.xmax, n), rng.uniform(b.ymin, b.ymax, n),
                            rng.uniform(-math.pi, math.pi, n)))


def _poses(rows: np.ndarray, footprint: Footprint) -> list[Pose]:
    """Poses from rows (x, y, theta); the heading only where the footprint has one to turn."""
    turns = isinstance(footprint, Polygon)
    return [Pose(r[0], r[1], r[2] if turns else None) for r in rows]


def check_world(checks: Checks, world: Any) -> None:
    def bounds() -> str:
        b = world.bounds
        require(all(math.isfinite(v) for v in (b.xmin, b.xmax, b.ymin, b.ymax)), f"bounds {b} not finite")
        require(b.xmin < b.xmax and b.ymin < b.ymax, f"bounds {b} are empty")
        resolution = world.default_resolution
        require(isinstance(resolution, (int, float)) and math.isfinite(resolution) and resolution > 0,
                f"default_resolution is {resolution!r}, expected a number > 0")
        return f"[{b.xmin:g}, {b.xmax:g}] x [{b.ymin:g}, {b.ymax:g}]"

    if not checks.run("has finite bounds and a resolution", bounds):
        checks.not_run("collision queries", "the bounds are unusable")
        return
    shapes: list[tuple[Footprint, ...]] = []
    notes: list[str] = []

    def footprints() -> tuple[Footprint, ...]:
        if not shapes:
            found, note = supported_footprints(world)
            shapes.append(found)
            notes.append(note)
        return shapes[0]

    def noted(text: str) -> str:
        return f"{text}; {notes[0]}" if notes and notes[0] else text

    def collisions() -> str:
        rng = np.random.default_rng(SEED)
        blocked = total = 0
        for footprint in footprints():
            for p in _poses(_inside(world, rng, POINTS), footprint):
                hit = _collision(world, p, footprint)
                require(hit is None or (isinstance(hit, str) and hit), f"collision({fmt(p)}, "
                        f"{footprint.describe()}) returned {hit!r}: expected None or a description")
                blocked += hit is not None
                total += 1
        b = world.bounds
        for p in ((b.xmin - 1, b.ymin), (b.xmax + 1, b.ymax), (b.xmin, b.ymax + 1), (b.xmax, b.ymin - 1)):
            require(_collision(world, p, Disc(0.0)) is not None, f"{fmt(p)} outside the bounds is free")
        return noted(f"{blocked} of {total} random poses blocked")

    checks.run("collision queries answer None or what is hit", collisions)

    def motions() -> str:
        rng = np.random.default_rng(SEED + 1)
        b = world.bounds
        reach = 0.3 * max(b.width, b.height)
        free = total = 0
        exact = bool(getattr(world, "has_exact_motion", True))
        for footprint in footprints():
            rows = _inside(world, rng, SEGMENTS)
            ends = rows.copy()
            ends[:, :2] = np.clip(rows[:, :2] + rng.uniform(-reach, reach, (SEGMENTS, 2)),
                                  (b.xmin, b.ymin), (b.xmax, b.ymax))
            ends[:, 2] = rng.uniform(-math.pi, math.pi, SEGMENTS)
            for a, e in zip(_poses(rows, footprint), _poses(ends, footprint)):
                contact = _contact(world, a, e, footprint)
                where = f"{fmt(a)} -> {fmt(e)} ({footprint.describe()})"
                total += 1
                if contact is not None:
                    require(isinstance(contact, Contact) and 0.0 <= contact.t <= 1.0,
                            f"motion {where}: contact {contact!r} is not a Contact with t in [0, 1]")
                    continue
                free += 1
                for name, p in (("start", a), ("end", e)):
                    hit = _collision(world, p, footprint)
                    require(hit is None, f"motion {where} is free but its {name} collides: {hit}")
                if not exact:       # the sampled default only promises its samples
                    continue
                for t in rng.uniform(0.0, 1.0, 5):
                    p = interpolate_pose(a, e, float(t))
                    hit = _collision(world, p, footprint)
                    require(hit is None, f"motion {where} is free but its pose {fmt(p)} collides: {hit}")
        kind = "exact" if exact else "sampled (endpoints checked)"
        return f"{free} of {total} random motions free; {kind} motion query"

    checks.run("a free motion has free endpoints and free points", motions)

    def occupancy() -> str:
        rng = np.random.default_rng(SEED + 2)
        checked = 0
        for footprint in footprints():
            for resolution in (None, float(world.default_resolution) * 2):
                grid = world.occupancy(resolution, footprint)
                where = f"occupancy({resolution}, {footprint.describe()})"
                gb, b = grid.bounds, world.bounds
                tol = grid.resolution
                require(gb.xmin <= b.xmin + tol and gb.ymin <= b.ymin + tol and gb.xmax >= b.xmax - tol
                        and gb.ymax >= b.ymax - tol, f"{where} covers {gb}, not the bounds {b}")
                if resolution is not None:
                    require(math.isclose(grid.resolution, resolution), f"occupancy({resolution}) has "
                            f"resolution {grid.resolution:g}")
                free = np.argwhere(~grid.blocked)
                for iy, ix in free[rng.permutation(len(free))[:CELLS]]:
                    centre = grid.center(int(ix), int(iy))
                    if not world.bounds.contains(*centre):
                        continue
                    # Free for the footprint at any heading (a polygon counts as its bounding disc).
                    pose = Pose(centre[0], centre[1], float(rng.uniform(-math.pi, math.pi)))
                    hit = _collision(world, pose, footprint)
                    require(hit is None, f"cell ({ix}, {iy}) is free in {where} but the footprint "
                            f"at its centre {fmt(pose)} collides: {hit}")
                    checked += 1
        return f"{checked} free cell centres"

    checks.run("a free occupancy cell has a free centre", occupancy)

    def terrain() -> None:
        rng = np.random.default_rng(SEED + 3)
        for p in _inside(world, rng, 100):
            cost = world.terrain_cost(Pose(p[0], p[1]))
            require(isinstance(cost, (int, float)) and math.isfinite(cost) and cost >= 1.0,
                    f"terrain_cost({fmt(p)}) is {cost!r}, expected a finite number >= 1")

    checks.run("terrain costs are finite and >= 1", terrain)

    def trajectories() -> str:
        rng = np.random.default_rng(SEED + 4)
        tried = 0
        point = Disc(0.0)
        for _ in range(60):
            a, e = _inside(world, rng, 2)[:, :2]
            if _contact(world, a, e, point) is not None:
                continue
            points = np.linspace(a, e, 12)
            hit = world.trajectory_collision(points, point)
            require(hit is None, f"a driven line {fmt(a)} -> {fmt(e)} free for planning hits {hit}")
            tried += 1
        return f"{tried} free lines"

    checks.run("a motion free for planning is free to drive", trajectories)

    def drawing() -> None:
        drawn = world.drawing()
        require(isinstance(drawn, WorldDrawing), f"drawing() returned {type(drawn).__name__}")

    checks.run("drawing() is a WorldDrawing", drawing)


def check_cases(checks: Checks, cls: type, params: dict) -> None:
    def cases() -> str:
        table = cls.__dict__.get("cases", getattr(cls, "cases", {}))
        require(isinstance(table, dict), f"cases is {type(table).__name__}, not a class-level dict")
        default = getattr(cls, "default_case", None)
        require(default is None or default in table, f"default_case {default!r} is not in cases")
        for name, case in table.items():
            require(isinstance(case, Case), f"case {name!r} is {type(case).__name__}, not a navfw Case")
            world = cls(**{**params, **case.world_params})
            for which, point in (("start", case.start), ("goal", case.goal)):
                hit = _collision(world, point, Disc(0.0))
                require(hit is None, f"case {name!r}: {which} {fmt(point)} collides: {hit}")
        return f"{len(table)} cases"

    checks.run("built-in cases are valid queries", cases)
