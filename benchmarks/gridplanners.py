"""Benchmark the grid planners against A* on the same queries, in one run, as ratios.

    python benchmarks/gridplanners.py [--pairs 4] [--map FILE.map ...]

Uses MovingAI maps from /work/shared/movingai when present (else generated maps): for random
start/goal pairs in the largest connected region, each planner's cost, expansions and time
relative to A* (8-connected, no corner cutting, diagonal sqrt2 - JPS's setting), and D* Lite's
replan expansions relative to searching from scratch on the same knowledge.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from navfw.grid import OccupancyGrid
from navfw.grid.search import SQRT2, SearchOptions, astar
from navfw.planners.dstar_lite import Navigator
from navfw.planners.jps import JumpTables, jump_point_search
from navfw.planners.theta_star import theta_star

SHARED = Path("/work/shared/movingai")


def read_map(path: Path) -> np.ndarray:
    """A MovingAI .map as blocked[iy, ix] with row 0 at the bottom."""
    lines = path.read_text().splitlines()
    start = lines.index("map") + 1
    rows = [line for line in lines[start:] if line]
    return np.array([[c not in ".GS" for c in row] for row in rows], dtype=bool)[::-1].copy()


def generated_maps() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    rooms = np.zeros((200, 200), dtype=bool)
    rooms[::40, :] = rooms[:, ::40] = True
    for k in range(0, 200, 40):
        rooms[k, rng.integers(5, 195, 8)] = False
        rooms[rng.integers(5, 195, 8), k] = False
    noise = rng.random((200, 200)) < 0.15
    return {"rooms-200": rooms, "random-200-15%": noise}


def largest_component_cells(blocked: np.ndarray) -> np.ndarray:
    from scipy.ndimage import label

    labels, _ = label(~blocked, structure=[[0, 1, 0], [1, 1, 1], [0, 1, 0]])
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    return np.argwhere(labels == sizes.argmax())[:, ::-1]


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def bench_map(name: str, blocked: np.ndarray, pairs: int, rng: np.random.Generator) -> None:
    cells = largest_component_cells(blocked)
    strict = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False)
    tables, t_tables = timed(lambda: JumpTables(blocked))
    rows = {k: [] for k in ("jps", "dijkstra", "wastar-2", "theta")}
    ds_incr = ds_scratch = 0
    ds_time = 0.0
    for _ in range(pairs):
        i, j = rng.choice(len(cells), 2, replace=False)
        s, g = tuple(int(v) for v in cells[i]), tuple(int(v) for v in cells[j])
        base, t_base = timed(lambda: astar(blocked, s, g, strict))
        if base.status != "solved":
            continue
        for key, fn in (("jps", lambda: jump_point_search(blocked, s, g, strict, tables)),
                        ("dijkstra", lambda: astar(blocked, s, g, SearchOptions(
                            diagonal_cost=SQRT2, corner_cutting=False, heuristic="zero"))),
                        ("wastar-2", lambda: astar(blocked, s, g, SearchOptions(
                            diagonal_cost=SQRT2, corner_cutting=False, weight=2.0))),
                        ("theta", lambda: theta_star(blocked, s, g, corner_cutting=False))):
            r, t = timed(fn)
            rows[key].append((r.cost / base.cost, r.expanded / base.expanded, t / t_base))
        t0 = time.perf_counter()
        nav = _walk(blocked, s, g, strict, compare_from_scratch=False)
        ds_time += time.perf_counter() - t0
        # The same (deterministic) walk again, searching from scratch at every discovery.
        replans = nav.replan_expansions
        ds_incr += sum(replans)
        ds_scratch += _scratch_estimate(blocked, s, g, strict)
    print(f"\n{name}  {blocked.shape[1]}x{blocked.shape[0]}, {pairs} pairs  "
          f"(jump tables built in {t_tables * 1e3:.1f} ms)")
    print(f"  {'planner':10s} {'cost/astar':>11s} {'expanded/astar':>15s} {'time/astar':>11s}")
    for key, vals in rows.items():
        if vals:
            c, e, t = np.mean(vals, axis=0)
            print(f"  {key:10s} {c:11.4f} {e:15.4f} {t:11.3f}")
    if ds_scratch:
        print(f"  dstar-lite (sensor 5 cells): replan expansions / from-scratch = "
              f"{ds_incr / ds_scratch:.4f}  (walks took {ds_time:.2f} s)")


def _walk(blocked, s, g, options, compare_from_scratch: bool) -> Navigator:
    """Drive D* Lite from s to g with a 5-cell sensor; returns the navigator with its counts."""
    grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
    nav = Navigator(grid, s, g, options, sensor_range=5.0, compare_from_scratch=compare_from_scratch)
    cell = s
    nav.observe(grid.center(*cell))
    steps = 0
    while cell != g and steps < 20000:
        cell = nav.next_cell()
        nav.observe(grid.center(*cell))
        steps += 1
    return nav


def _scratch_estimate(blocked, s, g, options) -> int:
    """Total expansions of replanning from scratch at every discovery (a separate walk)."""
    return sum(_walk(blocked, s, g, options, compare_from_scratch=True).scratch_expansions)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=3)
    parser.add_argument("--map", nargs="*", type=Path)
    args = parser.parse_args()
    rng = np.random.default_rng(1)
    if args.map:
        maps = {p.name: read_map(p) for p in args.map}
    elif SHARED.is_dir():
        maps = {p: read_map(SHARED / p) for p in ("maze-128-128-10.map", "Berlin_1_256.map")
                if (SHARED / p).is_file()}
    else:
        maps = {}
    maps = maps or generated_maps()
    # Load the compiled A* kernel before timing anything (its first call pays the JIT load).
    astar(np.zeros((2, 2), dtype=bool), (0, 0), (1, 1))
    for name, blocked in maps.items():
        bench_map(name, blocked, args.pairs, rng)


if __name__ == "__main__":
    main()
