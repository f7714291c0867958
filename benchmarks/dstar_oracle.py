"""Issue 13's D* Lite oracle check: does every move stay on a shortest path of the map known then?

    python benchmarks/dstar_oracle.py [--queries 920] [--ranges 0 1 2 5 10] [--map FILE.map]

On den312d (tests/data/den312d.map; 8-connected, diagonal sqrt2, no corner cutting), for random
start/goal pairs in the largest connected region and each sensor range, D* Lite walks from
start to goal; after every move the known map's true goal distances (scipy's Dijkstra,
recomputed whenever the known map changed) decide whether the move's cost plus the remaining
distance equals the distance before it. Prints walks, moves, moves off a shortest path, and
the first few failures. Issue 13 measured 81 walks of 4,600 with a failure before the key fix.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main() -> None:
    from benchmarks.grid_fairness import largest_component_cells
    from navfw.grid import OccupancyGrid
    from navfw.grid.search import SQRT2, SearchOptions
    from navfw.planners.dstar_lite import Navigator
    from navfw.worlds.movingai import read_map
    from tests.oracles import distances

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=920)
    parser.add_argument("--ranges", type=float, nargs="*", default=[0.0, 1.0, 2.0, 5.0, 10.0])
    parser.add_argument("--map", type=Path, default=ROOT / "tests" / "data" / "den312d.map")
    args = parser.parse_args()
    blocked = read_map(args.map)
    grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
    options = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False)
    cells = largest_component_cells(blocked)
    rng = np.random.default_rng(312)
    pairs = [tuple(tuple(int(v) for v in cells[k]) for k in rng.choice(len(cells), 2, replace=False))
             for _ in range(args.queries)]
    walks = moves = bad_moves = bad_walks = 0
    failures = []
    t0 = time.perf_counter()
    for sensor in args.ranges:
        for start, goal in pairs:
            nav = Navigator(grid, start, goal, options, sensor)
            nav.observe(grid.center(*start))
            cell, known_version, dist, bad = start, -1, None, 0
            while cell != goal:
                nxt = nav.next_cell()
                if nav.discovered != known_version:
                    dist = distances(nav.known, goal, SQRT2, False)
                    known_version = nav.discovered
                step = nav.move_cost(cell, nxt)
                if not math.isclose(step + dist[nxt[1], nxt[0]], dist[cell[1], cell[0]], rel_tol=1e-12):
                    bad += 1
                    if len(failures) < 5:
                        failures.append((args.map.stem, start, goal, sensor, moves, cell, nxt))
                moves += 1
                cell = nxt
                nav.observe(grid.center(*cell))
            walks += 1
            bad_moves += bad
            bad_walks += bad > 0
        print(f"  sensor range {sensor:g}: {walks} walks so far, {bad_walks} with a move off a "
              f"shortest known path", flush=True)
    print(f"{args.map.stem}: {walks} walks ({len(pairs)} queries x {len(args.ranges)} sensor ranges), "
          f"{moves} moves; walks with a move off a shortest known path: {bad_walks}/{walks}; "
          f"such moves: {bad_moves}/{moves}  ({time.perf_counter() - t0:.0f} s)")
    for f in failures:
        print("  e.g. %s %s -> %s sensor %g: move %d from %s to %s" % f)


if __name__ == "__main__":
    main()
