"""World checks: the collision, motion and occupancy queries agree with each other on random
seeded queries, bounds and costs are sane, built-in cases are valid queries."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw.testing.runner import Checks, fmt, require
from navfw.types import Case, Contact, WorldDrawing

SEED = 2024
POINTS = 300
SEGMENTS = 150
CELLS = 300


def _radii(world: Any) -> tuple[float, ...]:
    """A point robot and one a little bigger than a grid cell (at most 2% of the smaller side)."""
    b = world.bounds
    return (0.0, min(0.02 * min(b.width, b.height), 1.5 * float(world.default_resolution)))


def _collision(world: Any, point: Any, radius: float) -> str | None:
    return world.collision(tuple(float(c) for c in point), radius)


def _contact(world: Any, a: Any, b: Any, radius: float) -> Contact | None:
    return world.motion_contact(tuple(float(c) for c in a), tuple(float(c) for c in b), radius)


def _inside(world: Any, rng: np.random.Generator, n: int) -> np.ndarray:
    b = world.bounds
    return np.column_stack((rng.uniform(b.xmin, b.xmax, n), rng.uniform(b.ymin, b.ymax, n)))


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

    def collisions() -> str:
        rng = np.random.default_rng(SEED)
        blocked = 0
        for r in _radii(world):
            for p in _inside(world, rng, POINTS):
                hit = _collision(world, p, r)
                require(hit is None or (isinstance(hit, str) and hit), f"collision({fmt(p)}, {r:g}) "
                        f"returned {hit!r}: expected None or a non-empty description")
                blocked += hit is not None
        b = world.bounds
        for p in ((b.xmin - 1, b.ymin), (b.xmax + 1, b.ymax), (b.xmin, b.ymax + 1), (b.xmax, b.ymin - 1)):
            require(_collision(world, p, 0.0) is not None, f"{fmt(p)} outside the bounds is free")
        return f"{blocked} of {2 * POINTS} random points blocked"

    checks.run("collision queries answer None or what is hit", collisions)

    def motions() -> str:
        rng = np.random.default_rng(SEED + 1)
        b = world.bounds
        reach = 0.3 * max(b.width, b.height)
        free = 0
        for r in _radii(world):
            starts = _inside(world, rng, SEGMENTS)
            ends = np.clip(starts + rng.uniform(-reach, reach, starts.shape), (b.xmin, b.ymin), (b.xmax, b.ymax))
            for a, e in zip(starts, ends):
                contact = _contact(world, a, e, r)
                where = f"{fmt(a)} -> {fmt(e)} (radius {r:g})"
                if contact is not None:
                    require(isinstance(contact, Contact) and 0.0 <= contact.t <= 1.0,
                            f"motion {where}: contact {contact!r} is not a Contact with t in [0, 1]")
                    continue
                free += 1
                for name, p in (("start", a), ("end", e)):
                    hit = _collision(world, p, r)
                    require(hit is None, f"motion {where} is free but its {name} collides: {hit}")
                for t in rng.uniform(0.0, 1.0, 5):
                    p = a + t * (e - a)
                    hit = _collision(world, p, r)
                    require(hit is None, f"motion {where} is free but its point {fmt(p)} collides: {hit}")
        return f"{free} of {2 * SEGMENTS} random motions free"

    checks.run("a free motion has free endpoints and free points", motions)

    def occupancy() -> str:
        rng = np.random.default_rng(SEED + 2)
        checked = 0
        for r in _radii(world):
            for resolution in (None, float(world.default_resolution) * 2):
                grid = world.occupancy(resolution, r)
                gb, b = grid.bounds, world.bounds
                tol = grid.resolution
                require(gb.xmin <= b.xmin + tol and gb.ymin <= b.ymin + tol and gb.xmax >= b.xmax - tol
                        and gb.ymax >= b.ymax - tol, f"occupancy({resolution}, {r:g}) covers {gb}, "
                        f"not the bounds {b}")
                if resolution is not None:
                    require(math.isclose(grid.resolution, resolution), f"occupancy({resolution}) has "
                            f"resolution {grid.resolution:g}")
                free = np.argwhere(~grid.blocked)
                for iy, ix in free[rng.permutation(len(free))[:CELLS]]:
                    centre = grid.center(int(ix), int(iy))
                    if not world.bounds.contains(*centre):
                        continue
                    hit = _collision(world, centre, r)
                    require(hit is None, f"cell ({ix}, {iy}) is free in occupancy({resolution}, {r:g}) "
                            f"but its centre {fmt(centre)} collides: {hit}")
                    checked += 1
        return f"{checked} free cell centres"

    checks.run("a free occupancy cell has a free centre", occupancy)

    def terrain() -> None:
        rng = np.random.default_rng(SEED + 3)
        for p in _inside(world, rng, 100):
            cost = world.terrain_cost(tuple(p))
            require(isinstance(cost, (int, float)) and math.isfinite(cost) and cost >= 1.0,
                    f"terrain_cost({fmt(p)}) is {cost!r}, expected a finite number >= 1")

    checks.run("terrain costs are finite and >= 1", terrain)

    def trajectories() -> str:
        rng = np.random.default_rng(SEED + 4)
        tried = 0
        for _ in range(60):
            a, e = _inside(world, rng, 2)
            if _contact(world, a, e, 0.0) is not None:
                continue
            points = np.linspace(a, e, 12)
            hit = world.trajectory_collision(points, 0.0)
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
                hit = _collision(world, point, 0.0)
                require(hit is None, f"case {name!r}: {which} {fmt(point)} collides: {hit}")
        return f"{len(table)} cases"

    checks.run("built-in cases are valid queries", cases)
