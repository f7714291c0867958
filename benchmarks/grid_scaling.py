"""Time and peak memory of every grid planner against map size, drawn log-log with fitted exponents.

    python benchmarks/grid_scaling.py [--sides 100 200 400 1000 2000 4000] [--out docs/grid_scaling.png]

Map: den520d from /work/shared/movingai scaled up by nearest neighbour to side x side cells
(10^4 to 1.6 x 10^7 cells; a generated rooms map when it is absent). Query: the free cell
nearest one corner to the free cell nearest the opposite corner, in the largest connected
region. Each planner (8-connected, diagonal sqrt2, no corner cutting where it has the choice)
runs `search` once warm (compiled cores loaded) for the time, then once more under tracemalloc
for the peak of memory it allocates (numpy arrays included, and the workspaces' mmap-backed
buffers of grids over 1 M cells, which tracemalloc does not see; the map itself excluded). A
planner that takes longer than --skip-after seconds is not run on bigger maps. The fitted
exponent is the slope of log(time) (resp. log(memory)) against log(cells) over the sizes run.
"""

from __future__ import annotations

import argparse
import gc
import math
import sys
import time
import tracemalloc
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from benchmarks.big_map import big_map, corner_cells  # noqa: E402

PLANNERS = ("astar", "dijkstra", "weighted-astar", "jps", "theta-star", "astar-online", "dstar-lite")


def planner_for(name: str):
    import navfw
    from navfw.grid.search import SQRT2

    kw = {"time_limit": 600.0}
    if name in ("astar", "dijkstra", "weighted-astar", "astar-online", "dstar-lite"):
        kw.update(diagonal_cost=SQRT2, corner_cutting=False)
    if name == "theta-star":
        kw.update(corner_cutting=False)
    planner = navfw.create("planner", name, **kw)
    planner.warm_up(None)
    return planner


def measure(planner, grid, start, goal) -> tuple[float, float, int]:
    """(seconds, peak MB allocated, expansions) of one search on a fresh grid object."""
    from navfw.grid import OccupancyGrid

    fresh = OccupancyGrid(grid.blocked, 0.0, 0.0, 1.0)     # per-grid caches (JPS tables) rebuilt
    gc.collect()
    t = time.perf_counter()
    result = planner.search(fresh, start, goal)
    seconds = time.perf_counter() - t
    del result, fresh
    fresh = OccupancyGrid(grid.blocked, 0.0, 0.0, 1.0)
    drop_workspaces()           # so that the traced run allocates (and counts) them again
    gc.collect()
    tracemalloc.start()
    result = planner.search(fresh, start, goal)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return seconds, (peak + reserved_bytes()) / 2**20, int(result.expanded)


def reserved_bytes() -> int:
    """Bytes of the workspaces' page-by-page buffers (navfw.grid.buffers, grids over 1 M
    cells): mapped with mmap, so tracemalloc does not see them. Counted whole, as numpy's
    allocations are (of which, too, only the pages written take memory)."""
    from navfw.grid import compiled_search
    from navfw.grid.buffers import is_lazy

    spaces = getattr(compiled_search._LOCAL, "spaces", {}).values()
    return sum(a.nbytes for ws in spaces for a in vars(ws).values()   # views of ibuf not again
               if isinstance(a, np.ndarray) and not isinstance(a.base, np.ndarray) and is_lazy(a))


def drop_workspaces() -> None:
    """Forget the per-thread search workspaces the compiled cores reuse across queries."""
    from navfw.grid import compiled_search

    compiled_search._LOCAL.__dict__.clear()


def exponent(cells: list[int], values: list[float]) -> float:
    if len(cells) < 2:
        return math.nan
    return float(np.polyfit(np.log(cells), np.log(values), 1)[0])


def draw(rows: dict, out: Path, stamp: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(12, 5))
    for name, pts in rows.items():
        if not pts:
            continue
        cells = [p[0] for p in pts]
        secs = [p[1] for p in pts]
        mem = [max(p[2], 1e-3) for p in pts]
        ax_t.loglog(cells, secs, "o-", label=f"{name} (time ~ cells^{exponent(cells, secs):.2f})")
        ax_m.loglog(cells, mem, "o-", label=f"{name} (memory ~ cells^{exponent(cells, mem):.2f})")
    ax_t.set_xlabel("map cells")
    ax_t.set_ylabel("search time (s), corner to corner")
    ax_m.set_xlabel("map cells")
    ax_m.set_ylabel("peak memory allocated by the search (MB)")
    for ax in (ax_t, ax_m):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"navfw grid planners vs map size (den520d scaled up), {stamp}", fontsize=10)
    fig.tight_layout()
    tmp = out.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110)
    tmp.replace(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sides", type=int, nargs="*", default=[100, 200, 400, 1000, 2000, 4000])
    parser.add_argument("--planners", nargs="*", default=list(PLANNERS))
    parser.add_argument("--skip-after", type=float, default=20.0)
    parser.add_argument("--out", type=Path, default=Path("docs/grid_scaling.png"))
    args = parser.parse_args()
    from navfw.grid import OccupancyGrid

    planners = {name: planner_for(name) for name in args.planners}
    rows: dict[str, list] = {name: [] for name in planners}
    stopped: set[str] = set()
    print(f"{'cells':>10s} {'planner':15s} {'time s':>9s} {'peak MB':>9s} {'B/cell':>7s} {'expanded':>10s}")
    for side in args.sides:
        blocked = np.ascontiguousarray(big_map(side)[::-1])   # row 0 = the map's bottom
        start, goal = corner_cells(blocked)
        grid = OccupancyGrid(blocked, 0.0, 0.0, 1.0)
        for name, planner in planners.items():
            if name in stopped:
                continue
            seconds, peak, expanded = measure(planner, grid, start, goal)
            rows[name].append((blocked.size, seconds, peak))
            print(f"{blocked.size:10d} {name:15s} {seconds:9.4f} {peak:9.1f} "
                  f"{peak * 2**20 / blocked.size:7.1f} {expanded:10d}", flush=True)
            if seconds > args.skip_after:
                stopped.add(name)
    print("\nfitted exponents (time, memory):")
    for name, pts in rows.items():
        cells = [p[0] for p in pts]
        print(f"  {name:15s} time ~ cells^{exponent(cells, [p[1] for p in pts]):.2f}, "
              f"memory ~ cells^{exponent(cells, [max(p[2], 1e-3) for p in pts]):.2f}"
              + (f" (stopped after {cells[-1]} cells: > {args.skip_after:g} s)" if name in stopped else ""))
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    draw(rows, args.out, stamp)
    print(f"wrote {args.out} ({stamp})")


if __name__ == "__main__":
    main()
