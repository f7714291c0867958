"""Issue 20's targets judged on held-out inputs: scenes, rasters and MovingAI maps the repo does not hold.

Generates its scenes and images from --seed into a temp dir (benchmarks/heldout_inputs.py), uses
navfw only through its public API (navfw.create, Planner.plan, world.queries, world.collision,
the CLI), and sets up its own direct-OMPL floors with the `ompl` wheel: a minimal numpy raster
callback and OMPL's default discrete motion validator at the world's `motion_resolution`. Every
returned path and every sampled verdict is checked with shapely against the generated shapes or
cells. Prints one table: target, navfw, floor, ratio, pass/fail.

    python benchmarks/heldout.py [--quick] [--seed 0] [--only validity motion rrtstar ...]
"""

from __future__ import annotations

import argparse
import math
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry import LineString, Point, box

sys.path.insert(0, str(Path(__file__).resolve().parent))
import heldout_inputs as H

import navfw

MOVINGAI = Path("/work/shared/movingai")
HELDOUT_MAPS = ("Berlin_1_256", "maze-128-128-10", "room-64-64-8", "warehouse-10-20-10-2-1",
                "random-64-64-20", "random-32-32-10", "random-32-32-20")
ROWS: list[Row] = []
FINDINGS: list[str] = []


@dataclass
class Row:
    """One line of the table."""

    target: str
    navfw: str
    floor: str
    ratio: float | None
    ok: bool | None
    note: str = ""


def add(target: str, navfw_value: str, floor_value: str, ratio: float | None, ok: bool | None, note: str = "") -> None:
    ROWS.append(Row(target, navfw_value, floor_value, ratio, ok, note))
    mark = "" if ok is None else ("pass" if ok else "FAIL")
    print(f"  {target:58s} {navfw_value:>14s} {floor_value:>14s} "
          f"{'' if ratio is None else f'{ratio:.2f}x':>8s} {mark} {note}", flush=True)


def finding(text: str) -> None:
    FINDINGS.append(text)
    print("  FINDING:", text, flush=True)


# ----------------------------------------------------------------------------- oracles (shapely)

class CountingQueries:
    """Delegates to a world's queries, counting and timing every pose and motion call (our own count)."""

    def __init__(self, inner):
        self._inner, self.poses, self.motions, self.seconds = inner, 0, 0, 0.0

    def _timed(self, query, args):
        t0 = time.perf_counter()
        out = query(*args)
        self.seconds += time.perf_counter() - t0
        return out

    def pose_free(self, *args):
        self.poses += 1
        return self._timed(self._inner.pose_free, args)

    def motion_free(self, *args):
        self.motions += 1
        return self._timed(self._inner.motion_free, args)

    def __getattr__(self, name):
        return getattr(self._inner, name)


def counted(world):
    """Make world.queries hand out CountingQueries; returns the list they are collected in."""
    made, original = [], world.queries

    def queries(*args, **kwargs):
        made.append(CountingQueries(original(*args, **kwargs)))
        return made[-1]

    world.queries = queries
    return made


class SceneOracle:
    """Exact answers from the generated shapes (shapely), independent of navfw."""

    def __init__(self, spec: H.SceneSpec):
        self.spec = spec
        self.union = spec.union()
        shapely.prepare(self.union)

    def disc_hits(self, x: float, y: float, r: float) -> bool | None:
        """True collides, False free, None within 1e-7 m of touching (not judged)."""
        d = self.union.distance(Point(x, y))
        return None if abs(d - r) < 1e-7 else d < r

    def segment_hits(self, a, b, r: float) -> bool | None:
        d = self.union.distance(LineString([a, b]))
        return None if abs(d - r) < 1e-7 else d < r

    def polygon_hits(self, poly) -> bool | None:
        if not self.union.intersects(poly):
            return False
        return None if self.union.intersection(poly).area < 1e-10 else True

    def disc_raster(self, res: float, r: float) -> tuple[np.ndarray, float, float]:
        """free[iy, ix] at cell centres for a disc of radius r (the floor's lookup table)."""
        x0, x1, y0, y1 = self.spec.bounds
        nx, ny = int(math.ceil((x1 - x0) / res)), int(math.ceil((y1 - y0) / res))
        xs, ys = np.meshgrid(x0 + (np.arange(nx) + 0.5) * res, y0 + (np.arange(ny) + 0.5) * res)
        grown = self.union.buffer(r, 16)
        return ~shapely.intersects_xy(grown, xs, ys), x0, y0


class RasterOracle:
    """Exact answers from a generated raster: blocked cells are closed squares, a point robot or disc."""

    def __init__(self, blocked: np.ndarray, res: float, x0: float = 0.0, y0: float = 0.0):
        self.blocked, self.res, self.x0, self.y0 = blocked, res, x0, y0

    def _cells_near(self, xmin, ymin, xmax, ymax):
        r = self.res
        i0, i1 = max(int((xmin - self.x0) / r) - 1, 0), min(int((xmax - self.x0) / r) + 2, self.blocked.shape[1])
        j0, j1 = max(int((ymin - self.y0) / r) - 1, 0), min(int((ymax - self.y0) / r) + 2, self.blocked.shape[0])
        jj, ii = np.nonzero(self.blocked[j0:j1, i0:i1])
        ii, jj = ii + i0, jj + j0
        return shapely.box(self.x0 + ii * r, self.y0 + jj * r, self.x0 + (ii + 1) * r, self.y0 + (jj + 1) * r)

    def segment_clearance(self, a, b, r: float) -> float:
        """Distance from the segment to the nearest blocked square within reach r (inf if none)."""
        cells = self._cells_near(min(a[0], b[0]) - r, min(a[1], b[1]) - r, max(a[0], b[0]) + r, max(a[1], b[1]) + r)
        if len(cells) == 0:
            return math.inf
        return float(shapely.distance(cells, LineString([a, b]) if a != b else Point(a)).min())

    def disc_free_raster(self, r: float) -> np.ndarray:
        """free[iy, ix]: the disc at the cell centre is clear of every blocked square (floor's table)."""
        from scipy.ndimage import distance_transform_edt

        k = int(math.ceil(r / self.res)) + 1
        pad = np.pad(self.blocked, k, constant_values=True)
        dist = distance_transform_edt(~pad) * self.res - self.res / 2      # centre to the nearest square, lower bound
        return (dist > r)[k:-k, k:-k]


def car_polygon(x: float, y: float, th: float, length: float, width: float):
    return affinity.rotate(box(x - length / 2, y - width / 2, x + length / 2, y + width / 2), th, origin=(x, y),
                           use_radians=True)


# ----------------------------------------------------------------------------- the floors (ompl wheel)

def ompl():
    from ompl import base as ob
    from ompl import geometric as og
    return ob, og


def r2_space(bounds):
    ob, _ = ompl()
    space = ob.RealVectorStateSpace(2)
    b = ob.RealVectorBounds(2)
    b.setLow(0, bounds[0]); b.setHigh(0, bounds[1]); b.setLow(1, bounds[2]); b.setHigh(1, bounds[3])
    space.setBounds(b)
    return space


def se2_space(bounds, kind: str = "se2", turning_radius: float = 1.0):
    ob, _ = ompl()
    space = {"se2": ob.SE2StateSpace, "reeds-shepp": lambda: ob.ReedsSheppStateSpace(turning_radius)}[kind]()
    b = ob.RealVectorBounds(2)
    b.setLow(0, bounds[0]); b.setHigh(0, bounds[1]); b.setLow(1, bounds[2]); b.setHigh(1, bounds[3])
    space.setBounds(b)
    return space


class Lookup:
    """The minimal numpy callback: one occupancy lookup, counted."""

    def __init__(self, free: np.ndarray, x0: float, y0: float, res: float, se2: bool):
        self.free, self.x0, self.y0, self.k, self.calls = free, x0, y0, 1.0 / res, 0
        self.ny, self.nx = free.shape
        self.check = self._se2 if se2 else self._r2

    def _r2(self, s) -> bool:
        self.calls += 1
        i, j = int((s[0] - self.x0) * self.k), int((s[1] - self.y0) * self.k)
        return bool(0 <= i < self.nx and 0 <= j < self.ny and self.free[j, i])

    def _se2(self, s) -> bool:
        self.calls += 1
        i, j = int((s.getX() - self.x0) * self.k), int((s.getY() - self.y0) * self.k)
        return bool(0 <= i < self.nx and 0 <= j < self.ny and self.free[j, i])


def floor_si(space, check, step: float):
    ob, _ = ompl()
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(check)
    si.setStateValidityCheckingResolution(step / space.getMaximumExtent())
    si.setup()
    return si


def navfw_si(space, queries, se2: bool):
    """OMPL calling the world's public pose query (what a user wiring navfw into OMPL would write)."""
    ob, _ = ompl()
    si = ob.SpaceInformation(space)
    pose_free = queries.pose_free
    if se2:
        si.setStateValidityChecker(lambda s: bool(pose_free(s.getX(), s.getY(), s.getYaw())))
    else:
        si.setStateValidityChecker(lambda s: bool(pose_free(s[0], s[1], 0.0)))
    si.setup()
    return si


def floor_plan(space, check, step, start, goal, algorithm: str, iterations: int | None, time_limit: float):
    """Solve with the floor; (seconds, solved, motion checks)."""
    ob, og = ompl()
    si = floor_si(space, check, step)
    pdef = ob.ProblemDefinition(si)
    s, g = space.allocState(), space.allocState()
    for st, v in ((s, start), (g, goal)):
        if len(v) == 2:
            st[0], st[1] = v
        else:
            st.setX(v[0]); st.setY(v[1]); st.setYaw(v[2])
    pdef.setStartAndGoalStates(s, g)
    planner = getattr(og, algorithm)(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    deadline = time.perf_counter() + time_limit
    if iterations is not None:
        ptc = ob.PlannerTerminationCondition(lambda: planner.numIterations() >= iterations
                                             or time.perf_counter() > deadline)
    else:
        ptc = ob.timedPlannerTerminationCondition(time_limit)
    t0 = time.perf_counter()
    planner.solve(ptc)
    seconds = time.perf_counter() - t0
    solved = bool(pdef.hasExactSolution())
    return seconds, solved, si.getCheckedMotionCount()


# ----------------------------------------------------------------------------- inputs

class Inputs:
    """Every held-out input, generated once from the seed into a temp dir."""

    def __init__(self, seed: int, folder: Path, quick: bool):
        rng = np.random.default_rng(seed)
        self.rng, self.folder, self.quick = rng, folder, quick
        self.scenes = {s.name: s for s in (H.parking_lot(rng, 60, 9.0), H.parking_lot(rng, 45, 11.0),
                                           H.cluttered_room(rng), H.corridor_maze(rng), H.warehouse(rng))}
        for name in ("heldout-room", "heldout-warehouse"):           # the same obstacles without terrain
            bare = H.SceneSpec(name + "-bare", self.scenes[name].bounds, self.scenes[name].resolution,
                               list(self.scenes[name].shapes))
            self.scenes[bare.name] = bare
        self.scene_files = {n: s.write(folder) for n, s in self.scenes.items()}
        self.rooms = H.raster_rooms(rng)
        self.rooms_file = H.write_image(self.rooms, folder / "rooms.pgm")
        self.rooms_res = 0.04
        self.depot = H.raster_warehouse(rng)
        self.depot_file = H.write_image(self.depot, folder / "depot.png")
        self.depot_res = 0.05

    def scene_world(self, name: str, **params):
        return navfw.create("world", "scene", file=str(self.scene_files[name]), **params)

    def rooms_world(self):
        return navfw.create("world", "image", file=str(self.rooms_file), resolution=self.rooms_res)

    def depot_world(self):
        return navfw.create("world", "image", file=str(self.depot_file), resolution=self.depot_res)


def free_points(count: int, rng, bounds, is_free, heading: bool = False):
    out = []
    while len(out) < count:
        x, y = rng.uniform(bounds[0], bounds[1]), rng.uniform(bounds[2], bounds[3])
        th = rng.uniform(-math.pi, math.pi) if heading else 0.0
        if is_free(x, y, th):
            out.append((x, y, th) if heading else (x, y))
    return out


def bounds_of(world):
    b = world.bounds
    return (b.xmin, b.xmax, b.ymin, b.ymax)


def path_length(path) -> float:
    p = np.asarray(path, float)[:, :2]
    return float(np.hypot(*np.diff(p, axis=0).T).sum()) if len(p) > 1 else 0.0


# ----------------------------------------------------------------------------- rows

def time_validity(si, n: int) -> float:
    t0 = time.perf_counter()
    si.probabilityOfValidState(n)
    return (time.perf_counter() - t0) / n


def rows_validity(inp: Inputs, n: int) -> None:
    print("validity (per check from OMPL's C++ loop probabilityOfValidState; verdicts vs shapely)")
    disc, car = navfw.parse_footprint("disc:0.1"), navfw.parse_footprint("box:0.5x0.3")
    cases = [("room", "heldout-room", disc, False), ("room", "heldout-room", car, True),
             ("maze", "heldout-maze", disc, False), ("warehouse", "heldout-warehouse", car, True),
             ("parking-45", "heldout-parking-45", car, True)]
    for label, name, fp, se2 in cases:
        world, spec = inp.scene_world(name), inp.scenes[name]
        oracle = SceneOracle(spec)
        q = world.queries(fp)
        res = world.motion_resolution
        free, x0, y0 = oracle.disc_raster(res, 0.1 if not se2 else math.hypot(0.25, 0.15))
        b = spec.bounds
        space = se2_space(b) if se2 else r2_space(b)
        look = Lookup(free, x0, y0, res, se2)
        fsi, nsi = floor_si(space, look.check, res), navfw_si(space, q, se2)
        ratios, nt, ft = [], [], []
        for _ in range(3):
            ft.append(time_validity(fsi, n)); nt.append(time_validity(nsi, n))
            ratios.append(nt[-1] / ft[-1])
        ratio = statistics.median(ratios)
        kind = "car box 0.5x0.3 (se2)" if se2 else "disc 0.1 (r2)"
        add(f"validity {label} {kind}", f"{min(nt) * 1e6:.2f} us", f"{min(ft) * 1e6:.2f} us", ratio, ratio <= 2.0,
            "<= 2x")
        wrong = conservative = judged = 0
        rng = np.random.default_rng(7)
        for _ in range(1500):
            x, y, th = rng.uniform(b[0], b[1]), rng.uniform(b[2], b[3]), rng.uniform(-math.pi, math.pi)
            truth = oracle.polygon_hits(car_polygon(x, y, th, 0.5, 0.3)) if se2 else oracle.disc_hits(x, y, 0.1)
            if truth is None:
                continue
            judged += 1
            got_free = bool(q.pose_free(x, y, th if se2 else 0.0))
            wrong += got_free and truth
            conservative += (not got_free) and not truth
        add(f"  exact poses {label} {kind}", f"{wrong + conservative}/{judged} differ", "", None,
            wrong + conservative == 0, f"{wrong} missed contacts, {conservative} false hits")
        if wrong or conservative:
            finding(f"pose verdicts on {name} with {kind}: {wrong} missed contacts, {conservative} false hits "
                    f"of {judged} (shapely)")
    # a raster world with a point robot: the cell itself is the truth
    world = inp.rooms_world()
    q = world.queries(navfw.parse_footprint("disc:0"))
    b = bounds_of(world)
    look = Lookup(~inp.rooms, b[0], b[2], inp.rooms_res, False)
    space = r2_space(b)
    fsi, nsi = floor_si(space, look.check, inp.rooms_res), navfw_si(space, q, False)
    ratios, nt, ft = [], [], []
    for _ in range(3):
        ft.append(time_validity(fsi, n)); nt.append(time_validity(nsi, n)); ratios.append(nt[-1] / ft[-1])
    ratio = statistics.median(ratios)
    add("validity raster rooms.pgm 0.04 m, point (r2)", f"{min(nt) * 1e6:.2f} us", f"{min(ft) * 1e6:.2f} us", ratio,
        ratio <= 2.0, "<= 2x")
    rng = np.random.default_rng(8)
    diff = 0
    for _ in range(3000):
        x, y = rng.uniform(b[0], b[1]), rng.uniform(b[2], b[3])
        diff += bool(q.pose_free(x, y, 0.0)) != bool(look._r2([x, y]))
    add("  exact poses raster rooms.pgm, point", f"{diff}/3000 differ", "", None, diff == 0)
    # a disc on the raster: docs/worlds.md says footprints are checked exactly against the blocked squares
    oracle = RasterOracle(inp.rooms, inp.rooms_res, b[0], b[2])
    q = world.queries(navfw.parse_footprint("disc:0.15"))
    missed = conservative = 0
    worst = 0.0
    for _ in range(3000):
        x, y = rng.uniform(b[0], b[1]), rng.uniform(b[2], b[3])
        gap = oracle.segment_clearance((x, y), (x, y), 0.15)
        if abs(gap - 0.15) < 1e-9:
            continue
        free = bool(q.pose_free(x, y, 0.0))
        if free and gap < 0.15:
            missed += 1
            worst = max(worst, 0.15 - gap)
        conservative += (not free) and gap > 0.15
    add("  exact poses raster rooms.pgm, disc 0.15", f"{missed} missed", f"{conservative} false hits", None,
        missed == 0, f"deepest missed overlap {worst * 100:.1f} cm (cells {inp.rooms_res * 100:g} cm)")
    if missed:
        finding(f"disc 0.15 on the raster world: {missed} of 3000 poses called free overlap a blocked cell's square, "
                f"by up to {worst * 100:.1f} cm (docs/worlds.md: 'checked exactly against the blocked cells')")


def rows_motion(inp: Inputs, n: int) -> None:
    print("motion (per check; navfw exact query vs OMPL's discrete validator + numpy callback at "
          "world.motion_resolution; verdicts vs shapely)")
    disc = navfw.parse_footprint("disc:0.1")
    for name in ("heldout-room", "heldout-maze", "heldout-warehouse"):
        world, spec = inp.scene_world(name), inp.scenes[name]
        oracle = SceneOracle(spec)
        q = world.queries(disc)
        res = world.motion_resolution
        free, x0, y0 = oracle.disc_raster(res / 2, 0.1)
        look = Lookup(free, x0, y0, res / 2, False)
        space = r2_space(spec.bounds)
        fsi = floor_si(space, look.check, res)
        rng = np.random.default_rng(11)
        pts = free_points(2 * n, rng, spec.bounds, lambda x, y, t: q.pose_free(x, y, 0.0))
        pairs = []
        for a, b in zip(pts[::2], pts[1::2]):            # segments of ~1.3 m mean, as the issue's
            d = math.dist(a, b)
            L = rng.uniform(0.3, 2.3)
            pairs.append((a, (a[0] + (b[0] - a[0]) * min(1, L / d), a[1] + (b[1] - a[1]) * min(1, L / d))))
        sa, sb = space.allocState(), space.allocState()
        ft, nt, ratios = [], [], []
        for _ in range(3):
            t0 = time.perf_counter()
            for a, b in pairs:
                sa[0], sa[1] = a; sb[0], sb[1] = b
                fsi.checkMotion(sa, sb)
            ft.append((time.perf_counter() - t0) / len(pairs))
            t0 = time.perf_counter()
            for a, b in pairs:
                q.motion_free(a[0], a[1], 0.0, b[0], b[1], 0.0)
            nt.append((time.perf_counter() - t0) / len(pairs))
            ratios.append(nt[-1] / ft[-1])
        ratio = statistics.median(ratios)
        mean_len = statistics.mean(math.dist(a, b) for a, b in pairs)
        add(f"motion {name} disc 0.1, {mean_len:.1f} m (step {res:g} m)", f"{min(nt) * 1e6:.1f} us",
            f"{min(ft) * 1e6:.1f} us", ratio, ratio <= 2.0, "<= 2x")
        missed = false_hit = floor_missed = judged = 0
        for a, b in pairs:
            truth = oracle.segment_hits(a, b, 0.1)
            if truth is None:
                continue
            judged += 1
            got = bool(q.motion_free(a[0], a[1], 0.0, b[0], b[1], 0.0))
            missed += got and truth
            false_hit += (not got) and not truth
            sa[0], sa[1] = a; sb[0], sb[1] = b
            floor_missed += bool(fsi.checkMotion(sa, sb)) and truth
        add(f"  exact motions {name} disc", f"{missed + false_hit}/{judged} differ", f"{floor_missed} missed",
            None, missed + false_hit == 0, f"{missed} missed contacts, {false_hit} false hits")
        if missed or false_hit:
            finding(f"motion verdicts on {name} (disc 0.1): {missed} missed, {false_hit} false hits of {judged}")
    # a car translating (rotation-free) on the parking lot: the swept area is the hull of the two boxes
    name = "heldout-parking-60"
    world, spec = inp.scene_world(name), inp.scenes[name]
    oracle = SceneOracle(spec)
    car = navfw.parse_footprint("box:4.2x2.4")
    q = world.queries(car)
    rng = np.random.default_rng(12)
    missed = false_hit = judged = 0
    for _ in range(n):
        x, y, th = rng.uniform(3, 61), rng.uniform(3, 45), rng.uniform(-math.pi, math.pi)
        L, phi = rng.uniform(0.5, 6.0), rng.uniform(-math.pi, math.pi)
        x2, y2 = x + L * math.cos(phi), y + L * math.sin(phi)
        if not (3 < x2 < 61 and 3 < y2 < 45):
            continue
        swept = shapely.convex_hull(shapely.union(car_polygon(x, y, th, 4.2, 2.4), car_polygon(x2, y2, th, 4.2, 2.4)))
        truth = oracle.polygon_hits(swept)
        if truth is None:
            continue
        judged += 1
        got = bool(q.motion_free(x, y, th, x2, y2, th))
        missed += got and truth
        false_hit += (not got) and not truth
    add("  exact motions parking-60 car 4.2x2.4, translations", f"{missed + false_hit}/{judged} differ", "", None,
        missed == 0, f"{missed} missed contacts, {false_hit} false hits (conservative allowed)")
    if missed:
        finding(f"car translation motions on {name}: {missed} missed contacts of {judged} (shapely swept hull)")


def check_r2_path(oracle: SceneOracle, path, r: float) -> int:
    p = np.asarray(path, float)[:, :2]
    return sum(bool(oracle.segment_hits(tuple(a), tuple(b), r)) for a, b in zip(p[:-1], p[1:]))


def rows_rrtstar(inp: Inputs, queries: int) -> None:
    print("RRT* 1,500 iterations (navfw Planner.plan time_s vs the floor's solve, same iterations)")
    disc = navfw.parse_footprint("disc:0.1")
    for name in ("heldout-maze", "heldout-room", "heldout-warehouse", "heldout-room-bare",
                 "heldout-warehouse-bare"):
        spec = inp.scenes[name]
        world = inp.scene_world(name)
        oracle = SceneOracle(spec)
        q = world.queries(disc)
        res = world.motion_resolution
        free, x0, y0 = oracle.disc_raster(res / 2, 0.1)
        space = r2_space(spec.bounds)
        planner = navfw.create("planner", "rrtstar", iterations=1500, time_limit=60)
        rng = np.random.default_rng(21)
        nts, fts, bad, unsolved, floor_unsolved, lost, checks = [], [], 0, 0, 0, 0, []
        x0b, x1b, y0b, y1b = spec.bounds
        inner = (x0b + 0.2, x1b - 0.2, y0b + 0.2, y1b - 0.2)       # inside the maze's outer wall
        for i in range(queries):
            a, b = free_points(2, rng, inner, lambda x, y, t: q.pose_free(x, y, 0.0))
            plan = planner.plan(world, a, b, footprint=disc, seed=i)
            look = Lookup(free, x0, y0, res / 2, False)
            fsec, fsolved, fmotions = floor_plan(space, look.check, res, a, b, "RRTstar", 1500, 60)
            floor_unsolved += not fsolved
            if plan.status.value != "solved":
                unsolved += 1
                lost += fsolved
                finding(f"rrtstar 1500 it on {name}, query {i} {a} -> {b}, seed {i}: navfw {plan.status.value} "
                        f"({plan.message}); the floor {'solved it' if fsolved else 'did not solve it either'}")
                continue
            nts.append(plan.stats.time_s); fts.append(fsec)
            bad += check_r2_path(oracle, plan.path, 0.1)
            checks.append((plan.stats.motion_checks, fmotions, plan.stats.collision_time_s, plan.stats.time_s))
        if not nts:
            add(f"rrtstar {name}", "none solved", "", None, False)
            continue
        ratio = statistics.median(nts) / statistics.median(fts)
        terrain = " (terrain objective)" if spec.terrain else ""
        add(f"rrtstar {name}{terrain}, 1500 it, {len(nts)} q", f"{statistics.median(nts) * 1e3:.0f} ms",
            f"{statistics.median(fts) * 1e3:.0f} ms", ratio, ratio <= 1.5, "<= 1.5x")
        add(f"  paths exact (shapely) {name}", f"{bad} bad segs", f"{floor_unsolved} floor unsolved", None,
            bad == 0 and lost == 0, f"{unsolved} navfw unsolved, {lost} of them solved by the floor")
        nm = statistics.median(c[0] for c in checks)
        fm = statistics.median(c[1] for c in checks)
        share = statistics.median(c[2] / c[3] for c in checks)
        add(f"  motion_checks vs the floor's checkMotion count {name}", f"{nm:.0f}", f"{fm:.0f}", nm / max(fm, 1),
            None if 0 < share <= 1.0 else False, f"collision_time_s {share:.0%} of time_s")
        if bad:
            finding(f"rrtstar on {name}: {bad} path segments collide (shapely)")
        cworld = inp.scene_world(name)
        made = counted(cworld)
        a, b = free_points(2, rng, inner, lambda x, y, t: q.pose_free(x, y, 0.0))
        plan = planner.plan(cworld, a, b, footprint=disc, seed=99)
        poses, motions = sum(c.poses for c in made), sum(c.motions for c in made)
        st = plan.stats
        same = (st.collision_checks, st.motion_checks) == (poses, motions)
        add(f"  stats vs our count of query calls {name}", f"{st.collision_checks}+{st.motion_checks}",
            f"{poses}+{motions}", None, same and st.collision_time_s > 0,
            f"poses+motions; collision_time_s {st.collision_time_s:.3f} s, our timing {sum(c.seconds for c in made):.3f} s")
        if not same:
            finding(f"rrtstar on {name}: stats say {st.collision_checks} pose + {st.motion_checks} motion checks, "
                    f"the world's queries were called {poses} + {motions} times")


def rows_reeds_shepp(inp: Inputs, queries: int) -> None:
    print("Reeds-Shepp RRT-Connect on the 0.05 m raster depot (disc 0.3, r_min 0.73 m)")
    world = inp.depot_world()
    b = bounds_of(world)
    oracle = RasterOracle(inp.depot, inp.depot_res, b[0], b[2])
    free = oracle.disc_free_raster(0.3)
    disc = navfw.parse_footprint("disc:0.3")
    q = world.queries(disc)
    planner = navfw.create("planner", "rrtconnect", space="reeds-shepp", turning_radius=0.73, time_limit=20)
    space = se2_space(b, "reeds-shepp", 0.73)
    rng = np.random.default_rng(31)
    nts, fts, unsolved, floor_unsolved, bad = [], [], 0, 0, 0
    for i in range(queries):
        a, g = free_points(2, rng, b, lambda x, y, t: free[int((y - b[2]) / inp.depot_res),
                                                             int((x - b[0]) / inp.depot_res)]
                           and q.pose_free(x, y, t), heading=True)
        plan = planner.plan(world, a, g, footprint=disc, seed=i)
        look = Lookup(free, b[0], b[2], inp.depot_res, True)
        fsec, fsolved, _ = floor_plan(space, look.check, inp.depot_res, a, g, "RRTConnect", None, 20)
        floor_unsolved += not fsolved
        if plan.status.value != "solved":
            unsolved += 1
            if fsolved:
                finding(f"reeds-shepp rrtconnect on the depot, query {i} {a} -> {g}: navfw {plan.status.value}, "
                        "the floor solved it")
            continue
        nts.append(plan.stats.time_s); fts.append(fsec)
        p = np.asarray(plan.path, float)
        bad += sum(oracle.segment_clearance(tuple(u[:2]), tuple(v[:2]), 0.3) < 0.3 - 1e-6 for u, v in zip(p[:-1], p[1:]))
    ratio = statistics.median(nts) / statistics.median(fts) if nts else None
    add(f"reeds-shepp rrtconnect depot ({len(nts)}/{queries} solved)",
        f"{statistics.median(nts) * 1e3:.1f} ms" if nts else "-", f"{statistics.median(fts) * 1e3:.1f} ms"
        if fts else "-", ratio, ratio is not None and ratio <= 3.0, f"<= 3x; floor solved {queries - floor_unsolved}")
    add("  paths exact (shapely, chords between rows) depot", f"{bad} bad segs", "", None, bad == 0)


def rows_car_poses(inp: Inputs, n: int) -> None:
    print("car-polygon poses per second through the world's public query (4.2 x 2.4 m car; the project's own "
          "parking.toml with its 0.3 x 0.16 car measured beside, for scale)")
    own = Path(__file__).resolve().parent.parent / "examples" / "scenes" / "parking.toml"
    for name in ("heldout-parking-60", "heldout-parking-45", "own parking.toml"):
        if name == "own parking.toml":
            world, spec, size = navfw.create("world", "scene", file=str(own)), None, (0.3, 0.16)
        else:
            world, spec, size = inp.scene_world(name), inp.scenes[name], (4.2, 2.4)
        car = navfw.parse_footprint(f"box:{size[0]}x{size[1]}")
        q = world.queries(car)
        rng = np.random.default_rng(41)
        b = spec.bounds if spec else bounds_of(world)
        poses = [(rng.uniform(b[0], b[1]), rng.uniform(b[2], b[3]), rng.uniform(-math.pi, math.pi)) for _ in range(n)]
        t0 = time.perf_counter()
        for x, y, th in poses:
            q.pose_free(x, y, th)
        rate_q = n / (time.perf_counter() - t0)
        objs = [navfw.Pose(x, y, th) for x, y, th in poses]
        t0 = time.perf_counter()
        for p in objs:
            world.collision(p, car)
        rate_c = n / (time.perf_counter() - t0)
        add(f"car poses {name}, world.queries(car).pose_free", f"{rate_q:,.0f} /s", "", None, rate_q >= 100_000,
            ">= 100,000/s")
        add(f"car poses {name}, world.collision", f"{rate_c:,.0f} /s", "", None, rate_c >= 100_000, ">= 100,000/s")
        if spec is None:
            continue
        oracle = SceneOracle(spec)
        wrong = judged = 0
        for x, y, th in poses[:1500]:
            truth = oracle.polygon_hits(car_polygon(x, y, th, 4.2, 2.4))
            if truth is None:
                continue
            judged += 1
            wrong += bool(q.pose_free(x, y, th)) == truth
        add(f"  exact car poses {name}", f"{wrong}/{judged} differ", "", None, wrong == 0)
        if wrong:
            finding(f"car pose verdicts on {name}: {wrong} of {judged} differ from shapely")


def rows_first_rs(inp: Inputs, queries: int) -> None:
    print("first Reeds-Shepp RRT solution on parking rows (car 4.2 x 2.4, r_min 4 m)")
    car = navfw.parse_footprint("box:4.2x2.4")
    for name in ("heldout-parking-60", "heldout-parking-45"):
        world, spec = inp.scene_world(name), inp.scenes[name]
        oracle = SceneOracle(spec)
        q = world.queries(car)
        planner = navfw.create("planner", "rrt", space="reeds-shepp", turning_radius=4.0, time_limit=10,
                               iterations=None)
        rng = np.random.default_rng(51)
        times, unsolved, bad = [], 0, 0
        b = (4.0, 60.0, 4.0, 44.0)
        for i in range(queries):
            a, g = free_points(2, rng, b, lambda x, y, t: q.pose_free(x, y, t) and
                               not oracle.polygon_hits(car_polygon(x, y, t, 4.2, 2.4)), heading=True)
            plan = planner.plan(world, a, g, footprint=car, seed=i)
            if plan.status.value != "solved":
                unsolved += 1
                times.append(math.inf)
                continue
            times.append(plan.stats.time_s)
            p = np.asarray(plan.path, float)
            for u, v in zip(p[:-1], p[1:]):
                swept = shapely.convex_hull(shapely.union(car_polygon(*u[:3], 4.2, 2.4), car_polygon(*v[:3], 4.2, 2.4)))
                if oracle.polygon_hits(car_polygon(*u[:3], 4.2, 2.4)) or (
                        abs(u[2] - v[2]) < 1e-9 and oracle.polygon_hits(swept)):
                    bad += 1
        med = statistics.median(times)
        add(f"first RS rrt solution {name} ({queries - unsolved}/{queries})", f"{med:.3f} s", "", None, med <= 1.0,
            "<= 1 s median")
        add(f"  paths exact (shapely rows, straight hulls) {name}", f"{bad} bad", "", None, bad == 0)
        if bad:
            finding(f"first RS rrt on {name}: {bad} path rows/segments collide (shapely)")


def rows_se2_grid(inp: Inputs, queries: int) -> None:
    print("Hybrid-A* / lattice: polygon scenes (car 4.2 x 2.4, r_min 4) vs the raster depot (disc 0.3, r_min 0.73),"
          " time per metre")
    car, disc = navfw.parse_footprint("box:4.2x2.4"), navfw.parse_footprint("disc:0.3")
    poly_worlds = [inp.scene_world("heldout-parking-60"), inp.scene_world("heldout-warehouse")]
    depot = inp.depot_world()
    db = bounds_of(depot)
    depot_free = RasterOracle(inp.depot, inp.depot_res, db[0], db[2]).disc_free_raster(0.5)
    oracles = [SceneOracle(inp.scenes["heldout-parking-60"]), SceneOracle(inp.scenes["heldout-warehouse"])]
    for planner_name in ("hybrid-astar", "lattice"):
        per_m = {"poly": [], "raster": []}
        unsolved = {"poly": 0, "raster": 0}
        bad_rows = 0
        for side, worlds, fp, r in (("poly", poly_worlds, car, 4.0), ("raster", [depot], disc, 0.73)):
            planner = navfw.create("planner", planner_name, turning_radius=r, time_limit=30)
            for wi, w in enumerate(worlds):
                q = w.queries(fp)
                rng = np.random.default_rng(61)
                b = bounds_of(w)
                inner = (b[0] + 4, b[1] - 4, b[2] + 4, b[3] - 4)
                ok = (lambda x, y, t: q.pose_free(x, y, t)) if side == "poly" else (
                    lambda x, y, t: depot_free[int((y - db[2]) / inp.depot_res), int((x - db[0]) / inp.depot_res)]
                    and q.pose_free(x, y, t))
                pairs = [free_points(2, rng, inner, ok, heading=True) for _ in range(queries + 1)]
                planner.plan(w, pairs[0][0], pairs[0][1], footprint=fp, seed=0)      # builds the masks (untimed)
                for a, g in pairs[1:]:
                    plan = planner.plan(w, a, g, footprint=fp, seed=0)
                    if plan.status.value != "solved":
                        unsolved[side] += 1
                        continue
                    per_m[side].append(plan.stats.time_s / max(path_length(plan.path), 1e-9))
                    if side == "poly":
                        bad_rows += sum(bool(oracles[wi].polygon_hits(car_polygon(*row[:3], 4.2, 2.4)))
                                        for row in np.asarray(plan.path, float))
        if not per_m["poly"] or not per_m["raster"]:
            add(f"{planner_name} polygon vs raster", "-", "-", None, False, f"unsolved {unsolved}")
            continue
        pm, rm = statistics.median(per_m["poly"]), statistics.median(per_m["raster"])
        add(f"{planner_name} per metre: polygon scenes vs raster depot", f"{pm * 1e3:.2f} ms/m", f"{rm * 1e3:.2f} ms/m",
            pm / rm, pm / rm <= 3.0, f"<= 3x; unsolved poly {unsolved['poly']}, raster {unsolved['raster']}")
        add(f"  {planner_name} path rows vs shapely (car on the polygon scenes)", f"{bad_rows} colliding", "", None,
            bad_rows == 0)
        if bad_rows:
            finding(f"{planner_name}: {bad_rows} path rows of the car collide on the polygon scenes (shapely)")


def rows_grid(inp: Inputs, queries: int) -> None:
    print("grid planners through Planner.plan on held-out MovingAI maps (overhead = API - planner.search, "
          "fastest of 3, thread CPU clock)")
    from scipy.ndimage import label

    clock = time.thread_time
    if not MOVINGAI.is_dir():
        add("grid rows", "no /work/shared/movingai", "", None, None)
        return

    def fastest(fn, k=3):
        best = math.inf
        for _ in range(k):
            t0 = clock(); fn(); best = min(best, clock() - t0)
        return best

    for name in HELDOUT_MAPS:
        world = navfw.create("world", "movingai", file=str(MOVINGAI / f"{name}.map"))
        grid = world.occupancy(None)
        labels, _ = label(~grid.blocked, structure=np.ones((3, 3)))
        sizes = np.bincount(labels.ravel()); sizes[0] = 0
        cells = np.argwhere(labels == sizes.argmax())
        rng = np.random.default_rng(71)
        qs = []
        for _ in range(queries):
            a, b = cells[rng.choice(len(cells), 2, replace=False)]
            qs.append(((int(a[1]), int(a[0])), (int(b[1]), int(b[0]))))
        api, core, over = {}, {}, {}
        stats_ok = True
        for pname in ("astar", "jps", "theta-star"):
            planner = navfw.create("planner", pname, diagonal_cost=2 ** 0.5, corner_cutting=False)
            planner.warm_up(world)
            api[pname], core[pname] = [], []
            for s, g in qs:
                ps, pg = grid.center(*s), grid.center(*g)
                plan = planner.plan(world, ps, pg)
                if plan.status.value != "solved":
                    finding(f"{pname} on {name}: {s}->{g} {plan.status.value} in the largest region")
                    continue
                st = plan.stats
                stats_ok &= st.collision_time_s is not None and st.collision_checks is not None
                api[pname].append(fastest(lambda: planner.plan(world, ps, pg)))
                core[pname].append(fastest(lambda: planner.search(grid, s, g)))
            over[pname] = statistics.median(a - c for a, c in zip(api[pname], core[pname]))
        med = {p: statistics.median(v) for p, v in api.items()}
        cmed = {p: statistics.median(v) for p, v in core.items()}
        worst = max(over.values())
        add(f"grid overhead {name} (astar/jps/theta us)", "/".join(f"{over[p] * 1e6:.0f}" for p in over), "", None,
            worst <= 20e-6, "<= 20 us")
        js, jc = med["astar"] / med["jps"], cmed["astar"] / cmed["jps"]
        add(f"  A*/JPS API (core) {name}", f"{js:.2f}", f"({jc:.2f})", None, js >= 5.0, ">= 5x")
        ts, tc = med["theta-star"] / med["astar"], cmed["theta-star"] / cmed["astar"]
        add(f"  Theta*/A* API (core) {name}", f"{ts:.2f}", f"({tc:.2f})", None, ts <= 3.0, "<= 3x")
        add(f"  stats present {name}", "yes" if stats_ok else "NO", "", None, stats_ok, "collision_time_s, checks")
    # the .scen files' optimal lengths (random-32-32-*)
    for scen in sorted(MOVINGAI.glob("*.scen")):
        lines = scen.read_text().splitlines()[1:]
        world = navfw.create("world", "movingai", file=str(MOVINGAI / lines[0].split("\t")[1]))
        grid = world.occupancy(None)
        planner = navfw.create("planner", "astar", diagonal_cost=2 ** 0.5, corner_cutting=False)
        wrong = 0
        for line in lines:
            f = line.split("\t")
            s, g, opt = (int(f[4]), int(f[5])), (int(f[6]), int(f[7])), float(f[8])
            plan = planner.plan(world, (s[0] + 0.5, s[1] + 0.5), (g[0] + 0.5, g[1] + 0.5))   # docs/worlds.md
            wrong += plan.status.value != "solved" or abs(plan.cost - opt) > 1e-6
        add(f"  astar vs {scen.name} optima", f"{wrong}/{len(lines)} wrong", "", None, wrong == 0)


def rows_startup(inp: Inputs, repeat: int) -> None:
    print("start-up (wall, median of repeats, in a fresh process)")
    out = inp.folder / "headline"
    cmds = [("navfw --help", ["navfw", "--help"], 0.3), ("navfw list", ["navfw", "list"], 0.6),
            ("navfw show planner astar", ["navfw", "show", "planner", "astar"], 0.6),
            ("headline run (with plot)", ["navfw", "run", "--planner", "astar-online", "--controller", "p",
                                          "--world", "hw0", "--out", str(out)], 1.2)]
    for label, cmd, target in cmds:
        subprocess.run(cmd, capture_output=True)
        ts = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            r = subprocess.run(cmd, capture_output=True)
            ts.append(time.perf_counter() - t0)
            if r.returncode != 0:
                finding(f"{label}: exit {r.returncode}: {r.stderr.decode()[-300:]}")
        med = statistics.median(ts)
        add(f"start-up {label}", f"{med:.2f} s", "", None, med <= target, f"<= {target} s")


def rows_cli(inp: Inputs, _: int) -> None:
    print("the CLI on held-out inputs (exit code, no traceback, ends within its timeout)")
    room = str(inp.scene_files["heldout-room"])
    maze = str(inp.scene_files["heldout-maze"])
    mz = inp.scenes["heldout-maze"]
    pitch = (mz.bounds[1] - 0.2) / 7
    m_start, m_goal = f"{pitch / 2},{pitch / 2}", f"{6.5 * pitch},{6.5 * pitch}"
    world = inp.scene_world("heldout-room")
    q = world.queries(navfw.parse_footprint("disc:0.15"))
    (ax, ay), (bx, by) = free_points(2, np.random.default_rng(81), (1, 11, 1, 8), lambda x, y, t: q.pose_free(x, y, 0))
    se, ge = f"{ax:.3f},{ay:.3f}", f"{bx:.3f},{by:.3f}"
    rooms = ["--world", "image", "--set", f"world.file={inp.rooms_file}", "--set", f"world.resolution={inp.rooms_res}"]
    berlin = ["--world", "movingai", "--set", f"world.file={MOVINGAI / 'Berlin_1_256.map'}"]
    out = str(inp.folder / "cli")
    runs = [
        ("prm se2, goal without heading (issue 20 item 0)", ["--world", "scene", "--set", f"world.file={room}",
         "--start", se, "--goal", ge, "--planner", "prm", "--set", "planner.space=se2", "--mode", "plan"], {0}, 90),
        ("prmstar reeds-shepp, goal without heading", ["--world", "scene", "--set", f"world.file={room}", "--start",
         se, "--goal", ge, "--planner", "prmstar", "--set", "planner.space=reeds-shepp", "--set",
         "planner.turning_radius=0.5", "--mode", "plan", "--set", "robot.radius=0.15"], {0, 1}, 90),
        ("astar + p on rooms.pgm", rooms + ["--start", "1,1", "--goal", "15.5,11", "--planner", "astar",
         "--controller", "p"], {0, 1}, 90),
        ("jps on Berlin_1_256", berlin + ["--start", "1.5,1.5", "--goal", "250.5,250.5", "--planner", "jps"],
         {0, 1}, 60),
        ("hybrid-astar + bicycle + pure-pursuit in the maze", ["--world", "scene", "--set", f"world.file={maze}",
         "--start", m_start + ",0", "--goal", m_goal, "--planner", "hybrid-astar", "--robot", "bicycle",
         "--controller", "pure-pursuit", "--set", "robot.radius=0.2"], {0, 1}, 120),
        ("rrtstar + pure-pursuit in the room (terrain rug)", ["--world", "scene", "--set", f"world.file={room}",
         "--start", se, "--goal", ge, "--planner", "rrtstar", "--controller", "pure-pursuit", "--set",
         "robot.radius=0.15"], {0, 1}, 120),
        ("start inside an obstacle: exit 2, one line", ["--world", "scene", "--set", f"world.file={room}",
         "--start", "6,0.05", "--goal", ge, "--planner", "astar"], {2}, 60),
        ("goal outside the bounds: exit 2 or 1, one line", ["--world", "scene", "--set", f"world.file={room}",
         "--start", se, "--goal", "50,50", "--planner", "rrtconnect"], {1, 2}, 60),
    ]
    for label, args, codes, timeout in runs:
        cmd = ["navfw", "run", *args, "--seed", "0", "--out", out]
        t0 = time.perf_counter()
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
            code, err = r.returncode, r.stderr + r.stdout
        except subprocess.TimeoutExpired:
            code, err = None, "timed out"
        seconds = time.perf_counter() - t0
        ok = code in codes and "Traceback" not in err
        status = next((ln.split()[1] for ln in err.splitlines() if ln.startswith("status")), "-")
        add(f"cli {label}", f"exit {code}", status, None, ok, f"{seconds:.1f} s")
        if not ok:
            finding(f"{label}: exit {code} (expected {sorted(codes)}): {' '.join(cmd)}\n    {err.strip()[-400:]}")


def rows_compare(inp: Inputs, seeds: int) -> None:
    print("navfw compare --kinematic on two held-out scenes with [[case]] queries (bicycle)")
    files = []
    for name, start, goal in (("heldout-maze", None, None), ("heldout-room", None, None)):
        spec = inp.scenes[name]
        world = inp.scene_world(name)
        q = world.queries(navfw.parse_footprint("disc:0.25"))
        x0, x1, y0, y1 = spec.bounds
        a, b = free_points(2, np.random.default_rng(91), (x0 + 0.5, x1 - 0.5, y0 + 0.5, y1 - 0.5),
                           lambda x, y, t: q.pose_free(x, y, 0.0))
        path = inp.folder / f"{name}-cases.toml"
        path.write_text(spec.toml() + f"\n[[case]]\nname = \"q\"; start = [{a[0]:.3f}, {a[1]:.3f}, 0.0]; "
                        f"goal = [{b[0]:.3f}, {b[1]:.3f}, 1.5708]\n")
        files.append(str(path))
    cmd = ["navfw", "compare", "--kinematic", "--robot", "bicycle", "--scenes", ",".join(files), "--seeds",
           str(seeds), "--out", str(inp.folder / "compare"), "-j", "2"]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=1200)
    err = r.stderr + r.stdout
    ok = r.returncode in (0, 1) and "internal error" not in err and "Traceback" not in err
    add("compare --kinematic on held-out scenes", f"exit {r.returncode}", "", None, ok,
        f"{time.perf_counter() - t0:.0f} s")
    if not ok:
        finding(f"{' '.join(cmd)}: exit {r.returncode}: {err.strip().splitlines()[-1][:300]}")


SECTIONS = {"validity": rows_validity, "motion": rows_motion, "rrtstar": rows_rrtstar,
            "reeds-shepp": rows_reeds_shepp, "car-poses": rows_car_poses, "first-rs": rows_first_rs,
            "se2-grid": rows_se2_grid, "grid": rows_grid, "startup": rows_startup, "cli": rows_cli,
            "compare": rows_compare}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer queries and samples")
    ap.add_argument("--seed", type=int, default=0, help="seed of the generated scenes and rasters")
    ap.add_argument("--only", nargs="+", choices=list(SECTIONS), help="run only these sections")
    args = ap.parse_args(argv)
    quick = args.quick
    sizes = {"validity": 20000 if quick else 100000, "motion": 300 if quick else 1500, "rrtstar": 2 if quick else 5,
             "reeds-shepp": 5 if quick else 20, "car-poses": 20000 if quick else 100000,
             "first-rs": 5 if quick else 10, "se2-grid": 2 if quick else 5, "grid": 10 if quick else 40,
             "startup": 3 if quick else 5, "cli": 1,
             "compare": 1 if quick else 2}
    with tempfile.TemporaryDirectory(prefix="navfw-heldout-") as tmp:
        inp = Inputs(args.seed, Path(tmp), quick)
        print(f"held-out inputs from seed {args.seed} in {tmp}; load average {Path('/proc/loadavg').read_text().split()[:3]}")
        print(f"  {'target':58s} {'navfw':>14s} {'floor':>14s} {'ratio':>8s}")
        for name, fn in SECTIONS.items():
            if args.only and name not in args.only:
                continue
            try:
                fn(inp, sizes[name])
            except Exception as exc:                     # a section that breaks is a finding, not the end
                import traceback
                traceback.print_exc()
                finding(f"section {name} raised {type(exc).__name__}: {exc}")
                add(f"{name}", "ERROR", "", None, False, str(exc)[:80])
    failed = [r for r in ROWS if r.ok is False]
    print(f"\n{len(ROWS)} rows, {len(failed)} failed; findings: {len(FINDINGS)}")
    for f in FINDINGS:
        print(" -", f)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
