"""Hybrid-A* and the lattice against OMPL's Reeds-Shepp planners on the trust suite's car scenes.

    python benchmarks/se2_vs_ompl.py [--seeds 3] [--iterations 20000] [--budget 15]
                                     [--planners rrtconnect,rrt,kpiece1] [--cases A,B]

Issue 19 item 8's check: on the suite's parking-rows and warehouse scenes with its car (the
footprint and turning radius read from navfw/suites/trust/car.toml: a 4.2 x 2.4 m polygon,
r_min = wheelbase / tan(steer_max) = 4 m, may reverse), hybrid-astar and lattice must solve
every query some OMPL planner solves. Every plan goes through the public API (`Planner.plan`)
and every solved path is judged by the world's own check of the true footprint
(navfw.validity.check_path, what bench records call `valid`) and by the independent shapely
check of the footprint swept densely along it (benchmarks/swept_check.py); "valid" needs both. The OMPL planners run on the
reeds-shepp space with an iteration budget (`--iterations`, reproducible per seed; a
`--budget`-second time limit only as a safety net), one run per seed; the grid planners are
deterministic and get Bench-MR's 15 s budget. As in `navfw bench`, each planner's compiled
code and each world's grids and footprint masks are built before the timed plans
(`warm_up`, `warm_up_problem`); their build time is printed apart.

Prints per query and planner: solved runs / runs, median time of the solved runs, whether
every solved path was valid; then the queries an OMPL planner solved that hybrid-astar or the
lattice did not (the target: none).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
import tomllib
from pathlib import Path

import navfw
from navfw.footprint import parse_footprint
from navfw.types import Problem
from navfw.validity import check_path

import swept_check  # benchmarks/swept_check.py (this script's folder is on sys.path)

SUITE = Path(__file__).resolve().parent.parent / "navfw" / "suites" / "trust"
SCENES = ("parking-rows", "warehouse")
GRID_PLANNERS = ("hybrid-astar", "lattice")


def suite_car() -> tuple[object, float]:
    """The car of the suite's `car` part: its footprint and turning radius."""
    robot = tomllib.loads((SUITE / "car.toml").read_text())["robot"]["params"]
    radius = robot["wheelbase"] / math.tan(robot["steer_max"])
    return parse_footprint(robot["footprint"]), radius


def run(planner, world, case, footprint, seed: int, obstacles) -> tuple[str, float, bool | None]:
    """(status, seconds, valid) of one plan through the public API: valid by the world's own
    check and the independent swept check (a line is printed for any path either refuses)."""
    t = time.perf_counter()
    plan = planner.plan(world, case.start, case.goal, footprint=footprint, seed=seed)
    seconds = time.perf_counter() - t
    if not plan.solved:
        return plan.status.value, seconds, None
    own = check_path(world, plan.path, footprint)
    swept = swept_check.check_path(obstacles, ("polygon", list(footprint.vertices)), plan.path)
    if not own.valid or swept is not None:
        print(f"    INVALID seed {seed}: world's check {own.describe()}; swept check {swept or 'valid'}")
    return plan.status.value, seconds, bool(own.valid) and swept is None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3, help="runs per OMPL planner and query")
    parser.add_argument("--iterations", type=int, default=20000, help="OMPL iteration budget")
    parser.add_argument("--budget", type=float, default=15.0, help="time limit (s) of every plan")
    parser.add_argument("--planners", default="rrtconnect,rrt,kpiece1",
                        help="OMPL planners, comma-separated (reeds-shepp space)")
    parser.add_argument("--cases", default="", help="only these cases, comma-separated")
    args = parser.parse_args()
    footprint, radius = suite_car()
    wanted = {c for c in args.cases.split(",") if c}
    ompl = [name for name in args.planners.split(",") if name]
    planners = {name: navfw.create("planner", name, turning_radius=radius, space="reeds-shepp",
                                   time_limit=args.budget) for name in GRID_PLANNERS}
    planners.update({name: navfw.create("planner", name, turning_radius=radius,
                                        space="reeds-shepp", iterations=args.iterations,
                                        time_limit=args.budget) for name in ompl})
    results: dict[tuple[str, str], list[tuple[str, float, bool | None]]] = {}
    queries: list[str] = []
    for scene in SCENES:
        world = navfw.create("world", "scene", file=str(SUITE / f"{scene}.toml"))
        obstacles = swept_check.scene_obstacles(SUITE / f"{scene}.toml")
        for name, planner in planners.items():
            t = time.perf_counter()
            planner.warm_up(world)
            for case in world.cases.values():
                warm = getattr(planner, "warm_up_problem", None)
                if warm is not None:
                    warm(Problem(world, case.start, case.goal, footprint=footprint))
            print(f"# {scene}: {name} warm-up (compiled code, grids, masks) "
                  f"{time.perf_counter() - t:.1f} s", flush=True)
        for case_name, case in world.cases.items():
            if wanted and case_name not in wanted:
                continue
            query = f"{scene}/{case_name}"
            queries.append(query)
            for name, planner in planners.items():
                seeds = range(1) if name in GRID_PLANNERS else range(args.seeds)
                results[query, name] = [run(planner, world, case, footprint, s, obstacles)
                                       for s in seeds]
                solved = [r for r in results[query, name] if r[0] == "solved"]
                print(f"  {query:<34} {name:<13} solved {len(solved)}/{len(results[query, name])}"
                      f"  {', '.join(f'{r[0]} {r[1] * 1e3:.0f} ms' for r in results[query, name])}",
                      flush=True)
    names = list(planners)
    print()
    print("| query | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for query in queries:
        cells = []
        for name in names:
            rows = results[query, name]
            solved = [r for r in rows if r[0] == "solved"]
            if not solved:
                cells.append(f"0/{len(rows)}")
                continue
            ms = statistics.median(r[1] for r in solved) * 1e3
            valid = "valid" if all(r[2] for r in solved) else "INVALID"
            cells.append(f"{len(solved)}/{len(rows)} {ms:.0f} ms {valid}")
        print(f"| {query} | " + " | ".join(cells) + " |")
    print()
    for grid in GRID_PLANNERS:
        missed = [q for q in queries
                  if not any(r[0] == "solved" for r in results[q, grid])
                  and any(r[0] == "solved" for n in ompl for r in results[q, n])]
        invalid = [q for q in queries if any(r[2] is False for r in results[q, grid])]
        print(f"{grid}: misses {len(missed)} of the queries an OMPL planner solved"
              f"{': ' + ', '.join(missed) if missed else ''}; invalid paths: {len(invalid)}")
    solved = [r for rows in results.values() for r in rows if r[0] == "solved"]
    print(f"all planners: {len(solved)} solved paths, "
          f"{sum(r[2] is False for r in solved)} invalid (world's check or swept check)")


if __name__ == "__main__":
    main()
