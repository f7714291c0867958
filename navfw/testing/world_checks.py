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
from navfw.pose import wrap_angle
from navfw.testing.report import CheckFailed
from navfw.testing.runner import Checks, Skipped, fmt, require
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

    if not checks.run("has finite bounds and a resolution", bounds, "bounds"):
        checks.not_run("collision queries", "the bounds are unusable", "collision-queries")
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

    checks.run("collision queries answer None or what is hit", collisions, "collision-answers")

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
                    contacts.append((a, e, footprint, contact))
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

    contacts: list[tuple[Pose, Pose, Footprint, Contact]] = []
    checks.run("a free motion has free endpoints and free points", motions, "free-motion-free-poses")
    check_contacts(checks, world, contacts)
    checks.run("a polygon's check turns with the heading",
               lambda: _polygon_heading(world, footprints()), "polygon-heading")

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

    checks.run("a free occupancy cell has a free centre", occupancy, "occupancy-free-centres")

    def terrain() -> None:
        rng = np.random.default_rng(SEED + 3)
        for p in _inside(world, rng, 100):
            cost = world.terrain_cost(Pose(p[0], p[1]))
            require(isinstance(cost, (int, float)) and math.isfinite(cost) and cost >= 1.0,
                    f"terrain_cost({fmt(p)}) is {cost!r}, expected a finite number >= 1")

    checks.run("terrain costs are finite and >= 1", terrain, "terrain-costs")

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

    checks.run("a motion free for planning is free to drive", trajectories, "free-to-drive")

    def drawing() -> None:
        drawn = world.drawing()
        require(isinstance(drawn, WorldDrawing), f"drawing() returned {type(drawn).__name__}")

    checks.run("drawing() is a WorldDrawing", drawing, "drawing")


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

    checks.run("built-in cases are valid queries", cases, "cases-valid")


#: How many poses along a motion "not stricter than its poses" samples (plus the contact's own).
DENSE = 400
#: The contacts each contact check looks at (the first ones the random motions found).
CONTACTS = 80


def _travel(a: Pose, b: Pose, footprint: Footprint) -> float:
    """How far any point of the footprint moves on a -> b (translation plus turn at its reach)."""
    turn = 0.0 if a.theta is None or b.theta is None else abs(wrap_angle(b.theta - a.theta))
    return math.dist(a, b) + turn * footprint.bounding_radius


def check_contacts(checks: Checks, world: Any, contacts: list) -> None:
    """Contacts the motion query reports are real: the pose at the reported fraction collides
    (within a hair after it), the motion a little before it is free (exact motion queries),
    and no contact is reported on a motion whose every pose is free."""
    exact = bool(getattr(world, "has_exact_motion", True))
    resolution = float(world.default_resolution)
    hair = 1e-3 * resolution                    # metres of travel "at" the contact

    def before_of(footprint: Footprint) -> float:
        """Metres of travel "a little before" a contact: one step of the sampled motion check
        (a world may sample polygon motions), at least 5% of a cell."""
        step = float(world.motion_resolution)
        if footprint.smallest_dimension > 0:
            step = min(step, footprint.smallest_dimension / 2.0)
        return max(0.05 * resolution, 1.01 * step)
    by_shape: dict[Footprint, list] = {}
    for entry in contacts:
        by_shape.setdefault(entry[2], []).append(entry)
    share = CONTACTS // max(1, len(by_shape))
    picked = [entry for found in by_shape.values() for entry in found[:share]]

    def collides_at(a: Pose, e: Pose, footprint: Footprint, t: float) -> str | None:
        return _collision(world, interpolate_pose(a, e, min(1.0, max(0.0, t))), footprint)

    def not_stricter() -> str:
        if not picked:
            return Skipped("no random motion had a contact")
        for a, e, footprint, contact in picked:
            ts = np.append(np.linspace(0.0, 1.0, DENSE), contact.t)
            if any(collides_at(a, e, footprint, float(t)) is not None for t in ts):
                continue
            raise CheckFailed(
                f"motion {fmt(a)} -> {fmt(e)} ({footprint.describe()}) reports a contact with "
                f"{contact.obstacle!r} at t={contact.t:.4g}, but all {DENSE + 1} poses along it are "
                "free by collision(): the motion check is stricter than the poses it moves through")
        return f"{len(picked)} contacts"

    def real() -> str:
        if not picked:
            return Skipped("no random motion had a contact")
        for a, e, footprint, contact in picked:
            dt = hair / max(_travel(a, e, footprint), 1e-12)
            if (collides_at(a, e, footprint, contact.t) is not None
                    or collides_at(a, e, footprint, contact.t + dt) is not None):
                continue
            p = interpolate_pose(a, e, contact.t)
            raise CheckFailed(
                f"motion {fmt(a)} -> {fmt(e)} ({footprint.describe()}) reports a contact with "
                f"{contact.obstacle!r} at t={contact.t:.4g}, but the pose there {fmt(p)} is free "
                f"(and {hair:.2g} m of travel later): a contact's t is where the footprint touches")
        return f"{len(picked)} contacts"

    def first() -> str:
        if not picked:
            return Skipped("no random motion had a contact")
        if not exact:
            return Skipped("the sampled default motion query promises only its samples")
        looked = 0
        for a, e, footprint, contact in picked:
            travel = _travel(a, e, footprint)
            before = before_of(footprint)
            if contact.t * travel <= before or _collision(world, a, footprint) is not None:
                continue
            looked += 1
            t = contact.t - before / travel
            hit = collides_at(a, e, footprint, t)
            if hit is None:
                continue
            raise CheckFailed(
                f"motion {fmt(a)} -> {fmt(e)} ({footprint.describe()}) reports its first contact "
                f"at t={contact.t:.4g}, but {before:.3g} m of travel before it (t={t:.4g}) the pose "
                f"{fmt(interpolate_pose(a, e, t))} already collides: {hit}")
        return f"{looked} contacts"

    checks.run("a reported contact is on a motion that collides somewhere", not_stricter,
               "contact-not-stricter")
    checks.run("a reported contact's pose collides", real, "contact-pose-collides")
    checks.run("a little before a reported contact the motion is free", first, "contact-is-first")


def _inside_points(corners: np.ndarray) -> np.ndarray:
    """Points inside a placed convex polygon: its corners, edge midpoints and centre, each moved
    1% towards the centre (so none sits on the outline), and points halfway in."""
    centre = corners.mean(axis=0)
    mids = (corners + np.roll(corners, -1, axis=0)) / 2.0
    ring = np.vstack((corners, mids))
    return np.vstack((centre + 0.99 * (ring - centre), centre + 0.5 * (ring - centre), centre[None]))


def _polygon_heading(world: Any, footprints: tuple[Footprint, ...]) -> str:
    """Where a point inside the polygon placed at its heading collides, the polygon collides."""
    polygons = [f for f in footprints if isinstance(f, Polygon)]
    if not polygons:
        return Skipped("the world refuses polygon footprints")
    rng = np.random.default_rng(SEED + 5)
    checked = 0
    for footprint in polygons:
        for row in _inside(world, rng, 2 * POINTS):
            pose = Pose(row[0], row[1], row[2])
            if _collision(world, pose, footprint) is not None:
                continue
            for point in _inside_points(footprint.at(pose[0], pose[1], pose.theta)):
                if not world.bounds.contains(point[0], point[1]):
                    continue             # the bounds hold the reference point, not the outline
                hit = _collision(world, Pose(point[0], point[1]), Disc(0.0))
                if hit is None:
                    continue
                raise CheckFailed(
                    f"collision({fmt(pose)}, {footprint.describe()}) is free, but the point "
                    f"{fmt(point)} inside that polygon placed at heading {pose.theta:.4g} collides "
                    f"({hit}): does the polygon check ignore or misapply the heading?")
            checked += 1
    return f"{checked} free polygon poses, their inside points free"
