"""Issue 13's targets for the compiled grid planners, measured side by side in one run.

    python benchmarks/grid_fairness.py [--queries 100] [--maps den520d brc202d ...]

For each map (MovingAI den520d, brc202d, orz900d, w_woundedcoast from /work/shared/movingai when
present, and a random 512 x 512 grid with 25 % obstacles) and random start/goal pairs in its
largest connected region, one `search` call per planner and query, all planners on the same
query one after another (warm: every compiled core is loaded first), each call's time the
fastest of 3 repeats (this machine is shared; the minimum drops preemptions). Settings are JPS's (8-
connected, diagonal sqrt2, no corner cutting) for every planner. Printed per map, as medians
over the queries: time / astar's time, expansions / astar's, time per expansion / astar's, and
whether every cost equals scipy's Dijkstra (theta-star: never longer than the 8-connected
optimum). Then D* Lite: time of the replans triggered by discoveries against a from-scratch
D* Lite search on the same knowledge at the same moments.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))   # tests.oracles (the scipy oracle) from a checkout

from navfw.grid import OccupancyGrid, compiled_search
from navfw.grid.dstar import DStarLiteCore
from navfw.grid.search import SQRT2, SearchOptions, astar
from navfw.planners.dijkstra import Dijkstra
from navfw.planners.dstar_lite import Navigator
from navfw.planners.jps import CompiledTables, JumpPointSearch, jump_point_search
from navfw.planners.theta_star import ThetaStar, theta_star
from navfw.worlds.movingai import read_map

SHARED = Path("/work/shared/movingai")
GAME_MAPS = ("den520d", "brc202d", "orz900d", "w_woundedcoast")


def random_map(side: int = 512, density: float = 0.25, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).random((side, side)) < density


def largest_component_cells(blocked: np.ndarray) -> np.ndarray:
    """Free cells of the largest region connected without cutting corners (4-connected: a
    diagonal move that cuts no corner joins cells that are also joined orthogonally)."""
    from scipy.ndimage import label

    labels, _ = label(~blocked, structure=[[0, 1, 0], [1, 1, 1], [0, 1, 0]])
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    return np.argwhere(labels == sizes.argmax())[:, ::-1]


def oracle(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> float:
    """scipy's Dijkstra cost (8-connected, sqrt2 diagonals, no corner cutting), cell units."""
    from tests.oracles import optimal_cost

    return optimal_cost(blocked, start, goal, SQRT2, False)


REPEATS = 3


def timed(fn, repeats: int = 1):
    """fn's result and its fastest time over `repeats` calls (the minimum drops the
    preemptions a loaded machine adds; the calls are deterministic)."""
    best = math.inf
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return out, best


def warm_up() -> None:
    for planner in (Dijkstra(), JumpPointSearch(), ThetaStar()):
        planner.warm_up(None)
    tiny = np.zeros((3, 3), dtype=bool)
    strict = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False)
    astar(tiny, (0, 0), (2, 2), strict)
    jump_point_search(tiny, (0, 0), (2, 2), strict)
    theta_star(tiny, (0, 0), (2, 2))


def queries(blocked: np.ndarray, count: int, rng: np.random.Generator):
    cells = largest_component_cells(blocked)
    for _ in range(count):
        i, j = rng.choice(len(cells), 2, replace=False)
        yield tuple(int(v) for v in cells[i]), tuple(int(v) for v in cells[j])


def bench_map(name: str, blocked: np.ndarray, count: int, rng: np.random.Generator) -> dict:
    strict = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False)
    zero = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False, heuristic="zero")
    weighted = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False, weight=2.0)
    grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
    _, t_tables = timed(lambda: CompiledTables(blocked, compiled_search.load("jps_kernel")))
    planners = {
        "jps": lambda s, g: jump_point_search(blocked, s, g, strict, grid=grid),
        "theta-star": lambda s, g: theta_star(blocked, s, g, corner_cutting=False),
        "dijkstra": lambda s, g: astar(blocked, s, g, zero),
        "weighted-astar": lambda s, g: astar(blocked, s, g, weighted),
    }
    jump_point_search(blocked, *next(queries(blocked, 1, rng)), strict, grid=grid)   # builds tables
    ratios = {k: {"time": [], "expanded": [], "per_node": []} for k in planners}
    base_times, wrong = [], {k: 0 for k in ["astar", *planners]}
    theta_longer = 0
    for s, g in queries(blocked, count, rng):
        truth = oracle(blocked, s, g)
        base, t_base = timed(lambda: astar(blocked, s, g, strict), REPEATS)
        base_times.append(t_base)
        wrong["astar"] += not math.isclose(base.cost, truth, rel_tol=1e-9)
        for key, fn in planners.items():
            r, t = timed(lambda: fn(s, g), REPEATS)
            ratios[key]["time"].append(t / t_base)
            ratios[key]["expanded"].append(r.expanded / base.expanded)
            ratios[key]["per_node"].append((t / r.expanded) / (t_base / base.expanded))
            if key == "theta-star":
                theta_longer += r.cost > truth + 1e-9
            elif key != "weighted-astar":
                wrong[key] += not math.isclose(r.cost, truth, rel_tol=1e-9)
            else:
                wrong[key] += r.cost > 2.0 * truth + 1e-9
    print(f"\n{name}  {blocked.shape[1]}x{blocked.shape[0]}, {count} queries; astar median "
          f"{statistics.median(base_times) * 1e3:.3f} ms (jump tables {t_tables * 1e3:.1f} ms, once per map)")
    print(f"  {'planner':15s} {'time/astar':>11s} {'expanded/astar':>15s} {'time per node/astar':>20s}")
    out = {"astar_ms": statistics.median(base_times) * 1e3}
    for key, r in ratios.items():
        med = {m: statistics.median(v) for m, v in r.items()}
        out[key] = med
        print(f"  {key:15s} {med['time']:11.3f} {med['expanded']:15.4f} {med['per_node']:20.3f}")
    print(f"  costs differing from scipy's optimum: {wrong} (weighted-astar: above 2x optimum); "
          f"theta-star longer than the 8-connected optimum: {theta_longer}")
    return out


def bench_dstar(name: str, blocked: np.ndarray, count: int, rng: np.random.Generator,
                sensor_range: float = 5.0) -> None:
    """Median time of a replan (repair after a discovery) over a from-scratch D* Lite search
    on the same knowledge, from the same cell."""
    strict = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False)
    grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
    ratios, replans, totals = [], 0, [0.0, 0.0]
    for s, g in queries(blocked, count, rng):
        nav = Navigator(grid, s, g, strict, sensor_range)
        cell = s
        nav.observe(grid.center(*cell))
        steps = 0
        while cell != g and steps < 4 * blocked.size:
            cell = nav.next_cell()
            before = len(nav.replan_expansions)
            t0 = time.perf_counter()
            nav.observe(grid.center(*cell))
            t_replan = time.perf_counter() - t0
            steps += 1
            if len(nav.replan_expansions) > before and replans < 50 * count:
                replans += 1
                fresh = DStarLiteCore(grid.nx, grid.ny, cell, g, strict)
                known = [tuple(c) for c in np.argwhere(nav.known)[:, ::-1].tolist()]
                t0 = time.perf_counter()
                fresh.add_obstacles(known, expand=False)
                fresh.compute()
                t_scratch = time.perf_counter() - t0
                ratios.append(t_replan / t_scratch)
                totals[0] += t_replan
                totals[1] += t_scratch
    if ratios:
        print(f"  dstar-lite ({name}, sensor {sensor_range:g} cells, {count} walks, {len(ratios)} "
              f"replans): replan time / from-scratch time: median {statistics.median(ratios):.3f}, "
              f"mean {statistics.fmean(ratios):.3f}; total replan time / total from-scratch time "
              f"{totals[0] / totals[1]:.3f} (a replan's time includes sensing)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=100)
    parser.add_argument("--dstar-walks", type=int, default=5)
    parser.add_argument("--maps", nargs="*", default=[*GAME_MAPS, "random-512"])
    parser.add_argument("--only-dstar", action="store_true", help="skip the one-shot planners")
    args = parser.parse_args()
    rng = np.random.default_rng(13)
    warm_up()
    for name in args.maps:
        if name == "random-512":
            blocked = random_map()
        elif (SHARED / f"{name}.map").is_file():
            blocked = read_map(SHARED / f"{name}.map")
        else:
            print(f"\n{name}: not found under {SHARED}, skipped")
            continue
        if not args.only_dstar:
            bench_map(name, blocked, args.queries, rng)
        if args.dstar_walks:
            bench_dstar(name, blocked, args.dstar_walks, rng)


if __name__ == "__main__":
    main()
