"""navfw's OMPL collision path against direct-OMPL floors, side by side in one run (issue 20.2).

Every row measures navfw and an independently set-up floor in the same process, interleaved,
and prints their ratio (load noise on the shared machine cancels in the ratio):

- validity: one state check called from OMPL's C++ (si.probabilityOfValidState: a C++ loop of
  sample + isValid) with navfw's checker, against a minimal Python callback doing a numpy
  occupancy lookup (the floor) and an always-true callback; hw0 fine-a and door.toml, a disc
  (R^2) and a car polygon (SE(2));
- motion: si.checkMotion on pairs of valid states ~1.3 m apart: navfw's exact world query
  against OMPL's own discrete validator with the numpy callback at navfw's motion resolution;
- rrtstar: RRT* with 1,500 iterations through Planner.plan against the same OMPL RRT* with the
  numpy checker and OMPL's discrete validator at the same resolution (same OMPL seed);
- terrain (part of rrtstar): on a world with terrain (door.toml, or each --terrain world) navfw
  plans on its terrain objective; three direct floors with the numpy checker, same OMPL seed
  and iterations: OMPL's C++ path length, a Python objective returning the length (what any
  objective called back from C++ costs), and a minimal Python terrain objective (a numpy
  midpoint rule on the cost raster read from the scene file; benchmarks/_terrain_floor.py);
  and navfw on the same obstacles without terrain;
- reeds-shepp: RRT-Connect on Reeds-Shepp curves on a generated 1500 x 1500, 0.05 m warehouse
  image (3 m aisles) with a car box, median over queries, against the same planner with a
  plain Python raster checker (the car's bounding disc, OMPL's default validator);
- polygon poses per second through FclWorld.collision on examples/scenes/parking.toml;
- a first Reeds-Shepp RRT solution on generated parking rows (boxes for parked cars).

    python benchmarks/ompl_floors.py [--quick] [--markdown] [--only ...] [--terrain SPEC ...]
"""

from __future__ import annotations

import argparse
import math
import statistics
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import navfw
from navfw.footprint import Disc, Polygon
from navfw.pose import Pose
from navfw.types import Problem

import _direct_ompl  # benchmarks/_direct_ompl.py (this script's folder is on sys.path)
import _terrain_floor  # benchmarks/_terrain_floor.py

ROOT = Path(__file__).resolve().parent.parent
DOOR_TERRAIN = f"scene 1,1 9,7 file={ROOT / 'examples/scenes/door.toml'}"
CAR = Polygon.box(0.5, 0.3)
ROWS: list[tuple[str, str, str, float]] = []     # (row, navfw, floor, ratio)


def report(row: str, ours: str, floor: str, ratio: float, target: str) -> None:
    ROWS.append((row, ours, floor, f"{ratio:.2f}x", target))
    print(f"{row:46s} navfw {ours:>12s}  floor {floor:>12s}  ratio {ratio:6.2f}  (target {target})",
          flush=True)


# ------------------------------------------------------------------------------ floors

def numpy_checker(grid, oriented: bool):
    """The floor: a minimal Python callback doing a numpy occupancy lookup."""
    blocked, xmin, ymin, res = grid.blocked, grid.xmin, grid.ymin, grid.resolution
    ny, nx = blocked.shape
    if oriented:
        def ok(s):
            ix, iy = int((s.getX() - xmin) / res), int((s.getY() - ymin) / res)
            return bool(0 <= ix < nx and 0 <= iy < ny and not blocked[iy, ix])
    else:
        def ok(s):
            ix, iy = int((s[0] - xmin) / res), int((s[1] - ymin) / res)
            return bool(0 <= ix < nx and 0 <= iy < ny and not blocked[iy, ix])
    return ok


def floor_si(world, checker, space_kind: str, step: float, turning_radius: float = 0.0):
    """A direct OMPL SpaceInformation over the world's bounds with `checker` and OMPL's default
    (discrete) motion validator at `step` metres."""
    from ompl import base as ob

    space = {"r2": lambda: ob.RealVectorStateSpace(2), "se2": ob.SE2StateSpace,
             "reeds-shepp": lambda: ob.ReedsSheppStateSpace(turning_radius)}[space_kind]()
    b = world.bounds
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, b.xmin)
    bounds.setHigh(0, b.xmax)
    bounds.setLow(1, b.ymin)
    bounds.setHigh(1, b.ymax)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(checker)
    xy = math.hypot(b.xmax - b.xmin, b.ymax - b.ymin)
    si.setStateValidityCheckingResolution(min(1.0, step / max(space.getMaximumExtent(), xy)))
    si.setup()
    return si


def navfw_si(world, footprint, space_kind: str, resolution=None):
    """navfw's own OMPL query (checker, motion validator) for `footprint`."""
    from navfw.ompl import query as omplquery, spaces

    choice = spaces.SpaceChoice(space_kind, 0.0)
    problem = Problem(world, (0.0, 0.0), (0.0, 0.0), footprint=footprint)
    world.queries(problem.footprint if choice.oriented else problem.planar_footprint)
    start = world.bounds
    problem = Problem(world, (start.xmin, start.ymin), (start.xmax, start.ymax), footprint=footprint)
    return omplquery.build_query(problem, resolution, choice, 0.0)


def c_loop(si, n: int) -> float:
    """Seconds per state of OMPL's C++ sample-and-check loop."""
    started = time.perf_counter()
    si.probabilityOfValidState(n)
    return (time.perf_counter() - started) / n


# --------------------------------------------------------------------------- validity

def validity_rows(worlds, n: int) -> None:
    for name, world, grid in worlds:
        for label, footprint, kind in (("disc 0.1", Disc(0.1), "r2"), ("car polygon", CAR, "se2")):
            query = navfw_si(world, footprint, kind)
            fgrid = grid(footprint)
            floor = floor_si(world, numpy_checker(fgrid, kind != "r2"), kind, 0.05)
            true_si = floor_si(world, lambda s: True, kind, 0.05)
            ours, theirs, true = [], [], []
            for _ in range(5):
                ours.append(c_loop(query.si, n))
                theirs.append(c_loop(floor, n))
                true.append(c_loop(true_si, n))
            o, f, t = (statistics.median(v) * 1e6 for v in (ours, theirs, true))
            report(f"validity {name} {label} ({kind})", f"{o:.2f} us", f"{f:.2f} us", o / f,
                   "<= 2x")
            print(f"{'':46s} (always-true callback {t:.2f} us per state, sampling included)")


# ----------------------------------------------------------------------------- motions

def motion_pairs(world, footprint, n: int, rng, oriented: bool):
    q = world.queries(footprint)
    b, pairs = world.bounds, []
    while len(pairs) < n:
        x, y = rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax)
        th = rng.uniform(-math.pi, math.pi) if oriented else 0.0
        angle = rng.uniform(-math.pi, math.pi)
        x2, y2 = x + 1.3 * math.cos(angle), y + 1.3 * math.sin(angle)
        th2 = rng.uniform(-math.pi, math.pi) if oriented else 0.0
        if b.contains(x2, y2) and q.pose_free(x, y, th) and q.pose_free(x2, y2, th2):
            pairs.append((x, y, th, x2, y2, th2))
    return pairs


def states_of(si, pairs, oriented: bool):
    space, out = si.getStateSpace(), []
    for x, y, th, x2, y2, th2 in pairs:
        a, b = space.allocState(), space.allocState()
        if oriented:
            a.setXY(x, y), a.setYaw(th), b.setXY(x2, y2), b.setYaw(th2)
        else:
            a[0], a[1], b[0], b[1] = x, y, x2, y2
        out.append((a, b))
    return out


def motion_rows(worlds, n: int, rng) -> None:
    for name, world, grid in worlds:
        query = navfw_si(world, Disc(0.1), "r2")
        step = query.check_step
        floor = floor_si(world, numpy_checker(grid(Disc(0.1)), False), "r2", step)
        pairs = motion_pairs(world, Disc(0.1), n, rng, False)
        mine, theirs = states_of(query.si, pairs, False), states_of(floor, pairs, False)
        t_ours, t_floor = [], []
        for _ in range(5):
            started = time.perf_counter()
            for a, b in mine:
                query.si.checkMotion(a, b)
            t_ours.append((time.perf_counter() - started) / n)
            started = time.perf_counter()
            for a, b in theirs:
                floor.checkMotion(a, b)
            t_floor.append((time.perf_counter() - started) / n)
        o, f = statistics.median(t_ours) * 1e6, statistics.median(t_floor) * 1e6
        report(f"motion {name} disc 0.1, 1.3 m (step {step:g} m)", f"{o:.1f} us", f"{f:.1f} us",
               o / f, "<= 2x, exact")


# ------------------------------------------------------------------------------ RRT*

def direct_rrtstar(world, grid, start, goal, iterations: int, ompl_seed: int, step: float,
                   objective=None) -> float:
    """Seconds of the direct OMPL RRT* with the numpy checker (path length, or `objective(si)`)."""
    from ompl import util as ou

    ou.RNG.setSeed(ompl_seed)
    si = floor_si(world, numpy_checker(grid, False), "r2", step)
    planner, pdef = _direct_ompl.rrtstar(si, start, goal, 1e-3 * world.default_resolution,
                                         objective)
    elapsed = _direct_ompl.solve_iterations(planner, iterations)
    planner.clear()
    pdef.clearSolutionPaths()
    return elapsed


def rrtstar_rows(cases, iterations: int, repeat: int) -> None:
    for name, world, grid, start, goal in cases:
        planner = navfw.create("planner", "rrtstar", iterations=iterations, time_limit=600)
        ours, floor, share = [], [], []
        for seed in range(repeat):
            plan = planner.plan(world, start, goal, seed=seed)
            ours.append(plan.stats.time_s)
            share.append(plan.stats.collision_time_s / max(plan.stats.time_s, 1e-12))
            step = world.motion_resolution
            floor.append(direct_rrtstar(world, grid, start, goal, iterations,
                                        plan.stats.extra["ompl_seed"], step))
        o, f = statistics.median(ours) * 1e3, statistics.median(floor) * 1e3
        report(f"rrtstar {name}, {iterations} iterations", f"{o:.0f} ms", f"{f:.0f} ms", o / f,
               "<= 1.5x")
        print(f"{'':46s} (navfw collision_time_s = {statistics.median(share) * 100:.0f} % of its "
              "planning time)")


# ----------------------------------------------------------------------- terrain

@dataclass
class TerrainCase:
    """A world with terrain for the RRT* rows: navfw plans on its terrain objective."""

    label: str
    world: object
    plain: object             # the same obstacles without terrain
    grid: object              # the floors' occupancy grid (numpy checker)
    raster: _terrain_floor.CostRaster
    start: tuple[float, float]
    goal: tuple[float, float]


def terrain_case(spec: str, tmp: Path) -> TerrainCase:
    """--terrain "KIND X,Y X,Y [param=value ...]": a scene (file=...; the floor's raster is
    read from the file) or a grid world whose planning grid has a cost layer."""
    words = spec.split()
    if len(words) < 3:
        raise SystemExit(f"--terrain {spec!r}: expected 'KIND X,Y X,Y [param=value ...]'")
    kind, start, goal = words[0], words[1], words[2]
    params = dict(w.split("=", 1) for w in words[3:])
    point = lambda text: tuple(float(v) for v in text.split(","))
    world = navfw.create("world", kind, **params)
    if not world.has_terrain:
        raise SystemExit(f"--terrain {spec!r}: this world has no terrain")
    if "file" in params:
        path = Path(params["file"])
        plain_file = tmp / f"plain-{len(list(tmp.iterdir()))}-{path.name}"
        plain_file.write_text(_terrain_floor.without_terrain(path.read_text()))
        plain = navfw.create("world", kind, **{**params, "file": str(plain_file)})
        raster = _terrain_floor.scene_raster(path)
        grid = world.occupancy(resolution=world.default_resolution / 2)
        label = path.name
    else:
        g = world.layers.planning
        raster = _terrain_floor.CostRaster(np.asarray(g.cost, dtype=float), g.xmin, g.ymin,
                                           g.resolution)
        plain = navfw.create("world", kind, **{k: v for k, v in params.items()
                                               if not k.startswith("terrain")})
        grid = world.occupancy()
        label = " ".join([kind] + words[3:])
    return TerrainCase(label, world, plain, grid, raster, point(start), point(goal))


def terrain_rows(cases: list[TerrainCase], iterations: int, repeat: int) -> None:
    """RRT* through Planner.plan on the terrain objective, against three direct floors with the
    numpy checker, same OMPL seed and iterations: OMPL's C++ path length, a Python objective
    returning the length (the least any Python objective costs), and a minimal Python terrain
    objective (numpy midpoint rule on the file's own cost raster); and navfw on the same
    obstacles without terrain."""
    planner = navfw.create("planner", "rrtstar", iterations=iterations, time_limit=600)
    for case in cases:
        runs = {k: [] for k in ("navfw", "plain", "length", "py-length", "py-terrain")}
        terrain = _terrain_floor.numpy_terrain_objective(case.raster)
        step = case.world.motion_resolution
        for seed in range(repeat):
            plan = planner.plan(case.world, case.start, case.goal, seed=seed)
            runs["navfw"].append(plan.stats.time_s)
            runs["plain"].append(planner.plan(case.plain, case.start, case.goal, seed=seed).stats.time_s)
            ompl_seed = plan.stats.extra["ompl_seed"]
            for name, objective in (("length", None),
                                    ("py-length", _terrain_floor.python_length_objective),
                                    ("py-terrain", terrain)):
                runs[name].append(direct_rrtstar(case.world, case.grid, case.start, case.goal,
                                                 iterations, ompl_seed, step, objective))
        ms = {k: statistics.median(v) * 1e3 for k, v in runs.items()}
        name = f"rrtstar {case.label} (terrain objective), {iterations} iterations"
        report(name, f"{ms['navfw']:.0f} ms", f"{ms['length']:.0f} ms", ms["navfw"] / ms["length"],
               "<= 1.5x")
        report(f"{'':8s}same, against a Python objective returning the length",
               f"{ms['navfw']:.0f} ms", f"{ms['py-length']:.0f} ms", ms["navfw"] / ms["py-length"],
               f"(that floor alone: {ms['py-length'] / ms['length']:.2f}x the C++ one)")
        report(f"{'':8s}same, against a Python numpy terrain objective", f"{ms['navfw']:.0f} ms",
               f"{ms['py-terrain']:.0f} ms", ms["navfw"] / ms["py-terrain"], "<= 1.5x")
        report(f"rrtstar {case.label} obstacles, no terrain", f"{ms['plain']:.0f} ms",
               f"{ms['length']:.0f} ms", ms["plain"] / ms["length"], "<= 1.5x")


# ----------------------------------------------------------------------- Reeds-Shepp

def warehouse_png(path: Path, cells: int = 1500, res: float = 0.05) -> None:
    """Shelves 2 m deep between 3 m aisles, a 3 m cross aisle every 20 m, a wall around."""
    from PIL import Image

    free = np.ones((cells, cells), dtype=bool)
    size = cells * res
    xs = (np.arange(cells) + 0.5) * res
    shelf_x = ((xs % 5.0) >= 3.0)                      # 2 m shelves, 3 m aisles
    cross = ((xs % 20.0) < 3.0) | (xs < 3.0) | (xs > size - 3.0)
    free[np.ix_(~cross, shelf_x)] = False
    free[:, :4] = free[:, -4:] = False
    free[:4, :] = free[-4:, :] = False
    Image.fromarray((free * 255).astype(np.uint8)).save(path)


def reeds_shepp_rows(queries: int, tmp: Path) -> None:
    from ompl import base as ob, geometric as og

    png = tmp / "warehouse.png"
    warehouse_png(png)
    world = navfw.create("world", "image", file=str(png), resolution=0.05)
    radius = 1.0
    planner = navfw.create("planner", "rrtconnect", space="reeds-shepp", turning_radius=radius,
                           time_limit=20)
    grid = world.occupancy(footprint=Disc(CAR.bounding_radius))
    rng = np.random.default_rng(7)
    q = world.queries(CAR)
    b, poses = world.bounds, []
    while len(poses) < 2 * queries:
        x, y, th = rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax), rng.uniform(-3, 3)
        ix, iy = grid.clamped_cell_of(x, y)
        if q.pose_free(x, y, th) and not grid.blocked[iy, ix]:
            poses.append(Pose(x, y, th))
    ours, floors, solved = [], [], 0
    for k in range(queries):
        start, goal = poses[2 * k], poses[2 * k + 1]
        plan = planner.plan(world, start, goal, seed=k, footprint=CAR)
        ours.append(plan.stats.time_s)
        solved += plan.status.value == "solved"
        step = planner_step(world)
        si = floor_si(world, numpy_checker(grid, True), "reeds-shepp", step, radius)
        pdef = ob.ProblemDefinition(si)
        s, g = si.getStateSpace().allocState(), si.getStateSpace().allocState()
        s.setXY(start[0], start[1]), s.setYaw(start.theta)
        g.setXY(goal[0], goal[1]), g.setYaw(goal.theta)
        pdef.setStartAndGoalStates(s, g, 1e-3 * world.default_resolution)
        p = og.RRTConnect(si)
        p.setProblemDefinition(pdef)
        p.setup()
        started = time.perf_counter()
        p.solve(20.0)
        floors.append(time.perf_counter() - started)
    o, f = statistics.median(ours) * 1e3, statistics.median(floors) * 1e3
    report(f"reeds-shepp rrtconnect warehouse ({queries} q, {solved} solved)", f"{o:.1f} ms",
           f"{f:.1f} ms", o / f, "<= 3x")


def planner_step(world) -> float:
    from navfw.ompl.query import oriented_check_step
    return oriented_check_step(Problem(world, (0, 0), (0, 0), footprint=CAR), None)


def parking_rows_scene(path: Path) -> None:
    """Three rows of parked cars (0.5 x 0.3 m slots) with 1.4 m lanes, a gap in each row."""
    lines = ['name = "parking rows"', "bounds = [0.0, 12.0, 0.0, 8.0]", "resolution = 0.05"]
    for row, y in enumerate((1.5, 4.0, 6.5)):
        for k in range(18):
            if k in (5 + row * 4,):
                continue
            x = 1.2 + k * 0.55
            lines.append(f'[[obstacle]]\nshape = "box"\ncenter = [{x:.2f}, {y:.2f}]\n'
                         f'size = [0.4, 0.75]\nname = "car r{row} s{k}"')
    path.write_text("\n".join(lines) + "\n")


def polygon_rows(tmp: Path, repeat: int) -> None:
    world = navfw.create("world", "scene", file=str(ROOT / "examples/scenes/parking.toml"))
    rng = np.random.default_rng(3)
    b = world.bounds
    poses = [Pose(rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax), rng.uniform(-3, 3))
             for _ in range(20000)]
    world.collision(poses[0], CAR)
    rates = []
    for _ in range(repeat):
        started = time.perf_counter()
        for p in poses:
            world.collision(p, CAR)
        rates.append(len(poses) / (time.perf_counter() - started))
    r = statistics.median(rates)
    ROWS.append(("car-polygon poses, FclWorld.collision, parking.toml", f"{r:,.0f} /s", "", "",
                 ">= 100,000 /s"))
    print(f"{'car-polygon poses/s via world.collision (parking.toml)':46s} {r:,.0f} per second "
          "(target >= 100,000)")
    scene = tmp / "rows.toml"
    parking_rows_scene(scene)
    world = navfw.create("world", "scene", file=str(scene))
    planner = navfw.create("planner", "rrt", space="reeds-shepp", turning_radius=0.5,
                           time_limit=20)
    times, solved = [], 0
    for seed in range(repeat * 2):
        plan = planner.plan(world, Pose(0.6, 0.5, 0.0), Pose(11.0, 7.6, math.pi), seed=seed,
                            footprint=CAR)
        times.append(plan.stats.time_s)
        solved += plan.status.value == "solved"
    t = statistics.median(times)
    ROWS.append((f"first reeds-shepp rrt solution, parking rows ({solved}/{len(times)})",
                 f"{t:.3f} s", "", "", "<= 1 s median"))
    print(f"{'first reeds-shepp rrt solution, parking rows':46s} median {t:.3f} s "
          f"({solved}/{len(times)} solved; target <= 1 s)")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer states, runs and queries")
    parser.add_argument("--markdown", action="store_true", help="print the table for docs/speed.md")
    parser.add_argument("--rs-queries", type=int, default=20, help="Reeds-Shepp warehouse queries")
    parser.add_argument("--repeat", type=int, default=None,
                        help="RRT* seeds per rrtstar/terrain row (default 7; 3 with --quick)")
    parser.add_argument("--only", nargs="*", default=None,
                        choices=("validity", "motion", "rrtstar", "terrain", "reeds-shepp",
                                 "polygon"))
    parser.add_argument("--terrain", action="append", metavar="SPEC",
                        help="a terrain world for the rrtstar terrain rows, 'KIND X,Y X,Y "
                        "[param=value ...]' (start, goal): a scene with file=... or a grid world "
                        "with a cost layer, e.g. \"hw0 2.45,-3.55 0.95,-1.55 terrain=0,-5,3,-2:3\"; "
                        "repeat for more (default: \"%s\")" % DOOR_TERRAIN.replace("%", "%%"))
    args = parser.parse_args()
    only = set(args.only or ("validity", "motion", "rrtstar", "reeds-shepp", "polygon"))
    seeds = args.repeat if args.repeat is not None else (3 if args.quick else 7)
    hw0 = navfw.create("world", "hw0")
    door = navfw.create("world", "scene", file=str(ROOT / "examples/scenes/door.toml"))

    def hw0_grid(fp):
        return hw0.occupancy(footprint=Disc(fp.bounding_radius))

    def door_grid(fp):
        return door.occupancy(resolution=0.05, footprint=Disc(fp.bounding_radius))

    worlds = [("hw0", hw0, hw0_grid), ("door", door, door_grid)]
    rng = np.random.default_rng(0)
    with tempfile.TemporaryDirectory() as tmp:
        if "validity" in only:
            validity_rows(worlds, 20000 if args.quick else 100000)
        if "motion" in only:
            motion_rows(worlds, 500 if args.quick else 3000, rng)
        if "rrtstar" in only:
            case = hw0.cases["fine-a"]
            rrtstar_rows([("hw0 fine-a", hw0, hw0_grid(Disc(0.0)), case.start, case.goal)],
                         1500, seeds)
        if "rrtstar" in only or "terrain" in only:
            # a terrain world: navfw optimises the terrain integral (OMPL calls the objective
            # ~200 times per iteration), the C++ floor path length
            cases = [terrain_case(spec, Path(tmp)) for spec in (args.terrain or [DOOR_TERRAIN])]
            terrain_rows(cases, 1500, seeds)
        if "reeds-shepp" in only:
            reeds_shepp_rows(6 if args.quick else args.rs_queries, Path(tmp))
        if "polygon" in only:
            polygon_rows(Path(tmp), 2 if args.quick else 5)
    if args.markdown:
        print("\n| measurement | navfw | direct-OMPL floor | ratio | target |\n|---|---|---|---|---|")
        for row in ROWS:
            print("| " + " | ".join(row) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
