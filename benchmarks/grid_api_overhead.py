"""Grid planners through the public API (`Planner.plan`, what bench and users call) against their
core search, side by side on the same queries: the fixed per-plan overhead, and the speed ratios
users see.

    python benchmarks/grid_api_overhead.py [--queries 60] [--repeat 3] [--maps DIR]

For each MovingAI game map (from /work/shared/movingai when present, else generated mazes),
`--queries` random start/goal pairs in the largest connected region (8-connected, no corner
cutting, diagonal sqrt2: JPS's setting). Each query's time is the fastest of `--repeat` calls,
on the thread's CPU clock by default (`--clock wall` for wall time).
Prints per planner (astar, jps, theta-star, dijkstra, weighted-astar) the mean API and
core-search (`planner.search(grid, start, goal)`) time and the median per-plan overhead (API - core),
then JPS and Theta* against A* through the API beside the same ratios of the core searches,
with the targets (overhead <= 20 us per plan; JPS >= 5x A* on every game map where the core
searches are >= 5x apart, and Theta* <= 3x A*'s time on every game map).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

import navfw
from navfw.grid.search import SQRT2

GAME_MAPS = ("den312d", "den520d", "brc202d", "ht_chantry", "lak303d", "orz900d", "w_woundedcoast")
PLANNERS = ("astar", "jps", "theta-star", "dijkstra", "weighted-astar")
OVERHEAD_TARGET_US = 20.0


CLOCKS = {"cpu": time.thread_time, "wall": time.perf_counter}
clock = CLOCKS["cpu"]


def fastest(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = clock()
        fn()
        best = min(best, clock() - t0)
    return best


def queries(world, count: int, rng: np.random.Generator) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    from scipy.ndimage import label

    grid = world.occupancy(None)
    labels, _ = label(~grid.blocked, structure=np.ones((3, 3)))
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    cells = np.argwhere(labels == sizes.argmax())
    out = []
    for _ in range(count):
        a, b = cells[rng.choice(len(cells), 2, replace=False)]
        out.append(((int(a[1]), int(a[0])), (int(b[1]), int(b[0]))))
    return out


def measure(world, planner_name: str, qs, repeat: int) -> tuple[list[float], list[float]]:
    """(API seconds, core-search seconds) per solved query."""
    planner = navfw.create("planner", planner_name, diagonal_cost=SQRT2, corner_cutting=False)
    planner.warm_up(world)
    grid = world.occupancy(None)
    api, core = [], []
    for s, g in qs:
        ps, pg = grid.center(*s), grid.center(*g)
        if planner.plan(world, ps, pg).status.value != "solved":
            continue
        api.append(fastest(lambda: planner.plan(world, ps, pg), repeat))
        core.append(fastest(lambda: planner.search(grid, s, g), repeat))
    return api, core


def maps(folder: Path | None, files: list[Path] | None = None) -> dict[str, object]:
    """MovingAI worlds by name: `files` when given, else the game maps in `folder`, else two
    generated mazes."""
    if files:
        for path in files:
            if not path.is_file():
                raise SystemExit(f"no map file {path}")
        return {path.stem: navfw.create("world", "movingai", file=str(path)) for path in files}
    if folder is not None and folder.is_dir():
        found = {name: navfw.create("world", "movingai", file=str(folder / f"{name}.map"))
                 for name in GAME_MAPS if (folder / f"{name}.map").is_file()}
        if found:
            return found
    from tempfile import mkdtemp
    rng = np.random.default_rng(0)
    out = {}
    for size in (256, 512):
        blocked = rng.random((size, size)) < 0.25
        blocked[::32, :] = True
        blocked[:, ::32] = True
        blocked[::32, 5::16] = False
        blocked[5::16, ::32] = False
        path = Path(mkdtemp()) / f"generated-{size}.map"
        rows = ["".join("@" if b else "." for b in row) for row in blocked]
        path.write_text(f"type octile\nheight {size}\nwidth {size}\nmap\n" + "\n".join(rows) + "\n")
        out[path.stem] = navfw.create("world", "movingai", file=str(path))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=60)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--maps", type=Path, default=Path("/work/shared/movingai"))
    parser.add_argument("--clock", choices=tuple(CLOCKS), default="cpu",
                        help="the thread's CPU time (default: other processes' load does not "
                             "count) or wall time")
    args = parser.parse_args()
    global clock
    clock = CLOCKS[args.clock]
    from navfw.grid import core_choice

    core_choice.set_mode("compiled")          # as the bench does
    rng = np.random.default_rng(1)
    print(f"{'map':16s} {'planner':10s} {'API ms':>8s} {'core ms':>8s} {'overhead us':>12s}")
    summary = []
    for name, world in maps(args.maps).items():
        qs = queries(world, args.queries, rng)
        med = {}
        for planner in PLANNERS:
            api, core = measure(world, planner, qs, args.repeat)
            over = [a - c for a, c in zip(api, core)]
            med[planner] = (statistics.mean(api), statistics.mean(core), statistics.median(over))
            print(f"{name:16s} {planner:10s} {med[planner][0] * 1e3:8.3f} {med[planner][1] * 1e3:8.3f} "
                  f"{med[planner][2] * 1e6:12.1f}")
        summary.append((name, med))
    print(f"\nthrough the API (mean {args.clock} time per plan over the solved queries) and in the "
          "core search:")
    print(f"{'map':16s} {'A*/JPS':>8s} {'(core)':>8s} {'Theta*/A*':>10s} {'(core)':>8s} "
          f"{'max overhead us':>16s}  JPS target")
    ok = True
    for name, med in summary:
        jps_api = med["astar"][0] / med["jps"][0]
        jps_core = med["astar"][1] / med["jps"][1]
        th_api = med["theta-star"][0] / med["astar"][0]
        th_core = med["theta-star"][1] / med["astar"][1]
        worst = max(v[2] for v in med.values()) * 1e6
        # JPS >= 5x A* is asked where the core searches themselves are >= 5x apart: elsewhere
        # no per-plan overhead could make it hold (the premise fails on that map).
        premise = jps_core >= 5.0
        jps_ok = jps_api >= 5.0 or not premise
        ok &= jps_ok and th_api <= 3.0 and worst <= OVERHEAD_TARGET_US
        verdict = ("met" if jps_api >= 5.0 else "NOT met") if premise else "premise fails (core < 5)"
        print(f"{name:16s} {jps_api:8.2f} {jps_core:8.2f} {th_api:10.2f} {th_core:8.2f} {worst:16.1f}  {verdict}")
    print(f"\ntargets: A*/JPS >= 5 where the core ratio is >= 5, Theta*/A* <= 3, overhead <= "
          f"{OVERHEAD_TARGET_US:g} us: {'met' if ok else 'NOT met'}")


if __name__ == "__main__":
    main()
