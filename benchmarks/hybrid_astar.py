"""Hybrid-A* (and the state lattice) on a warehouse against OMPL and 2-D A*, side by side.

    python benchmarks/hybrid_astar.py [--queries 30] [--seed 0] [--repeats 3] [--ompl-time 2]

A seeded warehouse of 1,500 x 1,500 cells at 0.05 m (racks, aisles, pallets), a 0.3 m
(radius) disc robot, r_min 0.73 m; start/goal poses on free cells with aisle-aligned headings,
10-100 m apart. For every query, in one run: `hybrid-astar` (Reeds-Shepp, median of --repeats
plans after warm-up), the same with navfw 0.2.0's search settings ("grid-keyed": the closed
set on the grid's own cells, `state_cell=0.05`, and `heuristic_weight=1.5`), `lattice`, OMPL's
Reeds-Shepp RRT-Connect with a Python validity checker on the same inflated grid plus path
simplification, and navfw's compiled 2-D `astar`. Prints the time vs path length table, the
median time for paths of about 75 m against nav2 Smac's 144 ms / the 150 ms target, and
path-length ratios against the best of the comparison.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

import navfw
from navfw.grid import OccupancyGrid
from navfw.grid.world import GridLayers, GridWorld
from navfw.pose import Pose
from navfw.se2.maps import warehouse
from navfw.types import Problem

RES, ROBOT_RADIUS, TURNING_RADIUS = 0.05, 0.3, 0.73


class Warehouse(GridWorld):
    """The generated warehouse as a grid world."""

    def __init__(self, seed: int) -> None:
        super().__init__()
        self._blocked = warehouse(75.0, RES, seed)

    def build_layers(self) -> GridLayers:
        grid = OccupancyGrid(self._blocked, 0.0, 0.0, RES)
        return GridLayers(grid, grid)


def queries(world: Warehouse, count: int, seed: int) -> list[tuple[Pose, Pose]]:
    """Free start/goal poses (heading along an axis), Euclidean distance spread over 10-95 m."""
    rng = np.random.default_rng(seed)
    free = ~world.occupancy(RES, ROBOT_RADIUS + 0.1).blocked
    cells = np.argwhere(free)
    out: list[tuple[Pose, Pose]] = []
    targets = np.linspace(10.0, 90.0, count)
    for target in targets:
        while True:
            a, b = cells[rng.integers(len(cells), size=2)]
            pa, pb = (a[::-1] + 0.5) * RES, (b[::-1] + 0.5) * RES
            if abs(math.dist(pa, pb) - target) < 4.0:
                break
        headings = rng.choice([0.0, math.pi / 2, -math.pi / 2, -math.pi], 2)
        out.append((Pose(pa[0], pa[1], headings[0]), Pose(pb[0], pb[1], headings[1])))
    return out


def ompl_rrtconnect(world: Warehouse, start: Pose, goal: Pose, budget: float, seed: int,
                    space_name: str = "reeds-shepp"):
    """(solved, time to the first path, simplified length) for OMPL's RRT-Connect on the
    Reeds-Shepp (or Dubins) space with a Python validity checker on the inflated grid."""
    from ompl import base as ob, geometric as og
    blocked = world.occupancy(RES, ROBOT_RADIUS).blocked
    ny, nx = blocked.shape
    space = ob.ReedsSheppStateSpace(TURNING_RADIUS) if space_name == "reeds-shepp" \
        else ob.DubinsStateSpace(TURNING_RADIUS)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0.0); bounds.setHigh(0, nx * RES)
    bounds.setLow(1, 0.0); bounds.setHigh(1, ny * RES)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)

    def valid(state) -> bool:
        ix, iy = int(state.getX() / RES), int(state.getY() / RES)
        return bool(0 <= ix < nx and 0 <= iy < ny and not blocked[iy, ix])

    ss.setStateValidityChecker(valid)
    ss.getSpaceInformation().setStateValidityCheckingResolution(RES / 2 / (75.0 * math.sqrt(2)))
    s, g = space.allocState(), space.allocState()
    s.setXY(start[0], start[1]); s.setYaw(start.theta)
    g.setXY(goal[0], goal[1]); g.setYaw(goal.theta)
    ss.setStartAndGoalStates(s, g)
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    t = time.perf_counter()
    solved = ss.solve(budget)
    first = time.perf_counter() - t
    if not solved or not ss.haveExactSolutionPath():
        return False, first, math.inf
    ss.simplifySolution(1.0)
    return True, first, ss.getSolutionPath().length()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--queries", type=int, default=30)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ompl-time", type=float, default=2.0)
    args = ap.parse_args()
    world = Warehouse(args.seed)
    from ompl import util as ou
    ou.RNG.setSeed(args.seed + 1)     # once, before OMPL draws anything: the run is repeatable
    ou.setLogLevel(ou.LOG_ERROR)
    hybrid = navfw.create("planner", "hybrid-astar", turning_radius=TURNING_RADIUS)
    # navfw 0.2.0's search, side by side: the closed set on the grid's own cells (a primitive spans
    # 2.5 of them) and f = g + 1.5 h
    grid_keyed = navfw.create("planner", "hybrid-astar", turning_radius=TURNING_RADIUS, state_cell=RES,
                              heuristic_weight=1.5)
    lattice = navfw.create("planner", "lattice", turning_radius=TURNING_RADIUS)
    astar = navfw.create("planner", "astar", diagonal_cost=math.sqrt(2))
    for planner in (hybrid, grid_keyed, lattice):
        planner.warm_up(world)
    astar.plan(world, (5.0, 2.0), (6.0, 2.0), radius=ROBOT_RADIUS)   # load its compiled core
    rows = []
    print(f"warehouse {world._blocked.shape[1]}x{world._blocked.shape[0]} cells at {RES} m, "
          f"disc radius {ROBOT_RADIUS} m, r_min {TURNING_RADIUS} m; {args.queries} queries")
    print(f"{'euclid':>6} {'hybrid m':>8} {'ms':>6} {'exp':>6} {'grid-key m':>10} {'ms':>6} {'exp':>6} "
          f"{'lattice m':>9} {'ms':>6} "
          f"{'RS-RRTC m':>9} {'1st ms':>6} {'astar m':>7} {'ms':>5} {'hyb/bestK':>9} {'hyb/best':>8}")
    for i, (start, goal) in enumerate(queries(world, args.queries, args.seed)):
        problem = Problem(world, start, goal, ROBOT_RADIUS, args.seed)
        hybrid_plans = [hybrid.plan_problem(problem) for _ in range(args.repeats)]
        h = hybrid_plans[0]
        h_ms = statistics.median(p.stats.time_s for p in hybrid_plans) * 1e3
        old = grid_keyed.plan_problem(problem)
        lat = lattice.plan_problem(problem)
        a = astar.plan_problem(problem)
        ok, first, rs_len = ompl_rrtconnect(world, start, goal, args.ompl_time, args.seed + i)
        kinematic = min([rs_len] + ([lat.length] if lat.solved else []))
        best = min(kinematic, a.length if a.solved else math.inf)
        row = dict(euclid=math.dist(start, goal), h=h.length if h.solved else math.inf,
                   h_ms=h_ms, exp=h.stats.expanded, old=old.length if old.solved else math.inf,
                   old_ms=old.stats.time_s * 1e3, old_exp=old.stats.expanded,
                   lat=lat.length if lat.solved else math.inf,
                   lat_ms=lat.stats.time_s * 1e3, rs=rs_len, rs_ms=first * 1e3,
                   a=a.length if a.solved else math.inf, a_ms=a.stats.time_s * 1e3,
                   rk=(h.length / kinematic) if h.solved else math.inf,
                   rb=(h.length / best) if h.solved else math.inf, solved=h.solved)
        rows.append(row)
        print(f"{row['euclid']:6.1f} {row['h']:8.2f} {row['h_ms']:6.1f} {row['exp']:6d} "
              f"{row['old']:10.2f} {row['old_ms']:6.1f} {row['old_exp']:6d} "
              f"{row['lat']:9.2f} {row['lat_ms']:6.1f} {row['rs']:9.2f} {row['rs_ms']:6.1f} "
              f"{row['a']:7.2f} {row['a_ms']:5.1f} {row['rk']:9.3f} {row['rb']:8.3f}", flush=True)
    solved = [r for r in rows if r["solved"]]
    print(f"\nhybrid-astar solved {len(solved)}/{len(rows)}")
    print("time vs path length (hybrid-astar median ms | grid-keyed | lattice | 2-D astar | "
          "RS-RRTC first path):")
    for lo in range(10, 100, 10):
        band = [r for r in solved if lo <= r["h"] < lo + 10]
        if band:
            med = lambda k: statistics.median(r[k] for r in band)  # noqa: E731
            print(f"  {lo:3d}-{lo + 10:<3d} m  n={len(band):2d}  {med('h_ms'):7.1f} | {med('old_ms'):7.1f} | "
                  f"{med('lat_ms'):7.1f} | {med('a_ms'):6.1f} | {med('rs_ms'):7.1f}")
    about75 = [r["h_ms"] for r in solved if 65.0 <= r["h"] <= 85.0]
    if about75:
        m = statistics.median(about75)
        print(f"paths of 65-85 m: median {m:.1f} ms over {len(about75)} queries = {m / 144.0:.2f}x "
              f"nav2 Smac's 144 ms; target 150 ms: {'MET' if m <= 150 else 'NOT MET'}")
    print(f"hybrid-astar max {max(r['h_ms'] for r in solved):.1f} ms, max {max(r['exp'] for r in solved)} "
          f"expansions; grid-keyed (0.2.0) max {max(r['old_ms'] for r in rows):.1f} ms, max "
          f"{max(r['old_exp'] for r in rows)} expansions; total length {sum(r['h'] for r in solved):.1f} m "
          f"vs grid-keyed {sum(r['old'] for r in rows):.1f} m")
    rk = [r["rk"] for r in solved if math.isfinite(r["rk"])]
    rb = [r["rb"] for r in solved if math.isfinite(r["rb"])]
    print(f"length / best kinematic (lattice, OMPL RS RRT-Connect simplified): median {statistics.median(rk):.3f}, "
          f"max {max(rk):.3f}; within 1.05x: {sum(v <= 1.05 for v in rk)}/{len(rk)}")
    print(f"length / best of all incl. 2-D astar (not drivable): median {statistics.median(rb):.3f}, "
          f"max {max(rb):.3f}; within 1.05x: {sum(v <= 1.05 for v in rb)}/{len(rb)}")


if __name__ == "__main__":
    main()
