"""The grid planners' core searches, this tree against a git revision, side by side in one run.

    python benchmarks/grid_core_ab.py [--before main] [--queries 40] [--rounds 5] [--maps DIR]
                                      [--planners astar weighted-astar dijkstra jps theta-star]
                                      [--through search|plan] [--clock wall|cpu] [--files MAP...]

Two worker processes, one importing this tree's navfw and one a `git archive` of `--before`
(laid out as installed, as benchmarks/big_map.py does), time the same seeded queries on the
MovingAI game maps (from /work/shared/movingai when present, else generated mazes) through
each planner's `search(grid, start, goal)` (the core search `plan` times: astar, dijkstra and
weighted-astar run navfw.grid.search.astar), diagonal sqrt2 and no corner cutting (the MovingAI
setting), after `warm_up`. The workers take turns map by map for `--rounds` rounds, so load drifts hit both; each query's
time is its fastest over the rounds. Prints per map and planner the median query time of each
side, the median of the per-query ratios (this tree / before), the ratio of the summed times
(single queries on the big maps swing 0.5x-2x under load; their sum is steadier), and whether every result
(status, expansions, cost, path and expanded cells) is identical; then the geometric mean ratio
per planner. Exit 1 when any result differs. `--through plan` times and compares the public
`plan(world, start, goal)` instead (cell centres in; the Plan's status, expansions, cost,
message, collision checks, extra stats, world path and drawn expanded points compared byte
for byte). `--files A.map B.map ...` takes those maps instead of the game maps (maps the
project does not hold).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import grid_api_overhead  # noqa: E402  (sibling scripts, not a package)
from big_map import REPO, export_revision  # noqa: E402

PLANNERS = ("astar", "weighted-astar", "dijkstra", "jps", "theta-star")

#: The worker: reads "map planner" lines, answers one JSON line of per-query times and digests.
WORKER = r'''
import hashlib, json, math, sys, time
import numpy as np
from scipy.ndimage import label
import navfw

queries, worlds, planners = int(sys.argv[1]), {}, {}
through_plan = sys.argv[2] == "plan"
clock = time.thread_time if sys.argv[3] == "cpu" else time.perf_counter

def setup(path):
    world = navfw.create("world", "movingai", file=path)
    blocked = world.occupancy(None).blocked
    labels, _ = label(~blocked, structure=np.ones((3, 3)))
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    cells = np.argwhere(labels == sizes.argmax())
    rng = np.random.default_rng(7)
    pairs = []
    for _ in range(queries):
        a, b = cells[rng.choice(len(cells), 2, replace=False)]
        pairs.append(((int(a[1]), int(a[0])), (int(b[1]), int(b[0]))))
    return world, pairs

for line in sys.stdin:
    path, name = line.split()
    if path not in worlds:
        worlds[path] = setup(path)
    world, pairs = worlds[path]
    if name not in planners:
        planners[name] = navfw.create("planner", name, diagonal_cost=math.sqrt(2.0),
                                      corner_cutting=False)
    planner = planners[name]
    planner.warm_up(world)
    grid = world.occupancy(None)
    times, digests = [], []
    for s, g in pairs:
        if through_plan:        # the public API: world points in, a Plan out
            ps, pg = grid.center(*s), grid.center(*g)
            t0 = clock()
            r = planner.plan(world, ps, pg)
            times.append(clock() - t0)
            extra = sorted((k, repr(v)) for k, v in r.stats.extra.items() if k != "compile_s")
            h = hashlib.sha1(f"{r.status.value} {r.stats.expanded} {r.cost!r} {r.message} "
                             f"{r.stats.collision_checks} {extra} {r.path.dtype} {r.path.shape} "
                             f"{r.drawing.edges.shape} {r.drawing.vertices.shape}".encode())
            h.update(np.ascontiguousarray(r.path, dtype=np.float64).tobytes())
            h.update(np.ascontiguousarray(r.drawing.expanded, dtype=np.float64).tobytes())
        else:
            t0 = clock()
            r = planner.search(grid, s, g)
            times.append(clock() - t0)
            h = hashlib.sha1(f"{r.status} {r.expanded} {r.cost!r}".encode())
            h.update(np.ascontiguousarray(r.path, dtype=np.int64).tobytes())
            h.update(np.ascontiguousarray(r.closed, dtype=np.int64).tobytes())
        digests.append(h.hexdigest())
    print(json.dumps({"times": times, "digests": digests}), flush=True)
'''


def map_files(folder: Path, files: list[Path] | None = None) -> list[Path]:
    """`files`, else the game maps in `folder`, or generated mazes when there are none
    (grid_api_overhead's)."""
    return [Path(world.params.file) for world in grid_api_overhead.maps(folder, files).values()]


def start_worker(pythonpath: Path | None, queries: int, cwd: Path, through: str = "search",
                 clock: str = "wall") -> subprocess.Popen:
    """A worker importing navfw from `pythonpath`, or this environment's navfw when None (cwd
    outside the repository, so `-c` does not put this checkout first on sys.path); it times
    `through` (search or plan) on `clock` (wall or cpu)."""
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    return subprocess.Popen([sys.executable, "-c", WORKER, str(queries), through, clock],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env,
                            cwd=cwd)


def ask(worker: subprocess.Popen, path: Path, planner: str) -> dict:
    worker.stdin.write(f"{path} {planner}\n")
    worker.stdin.flush()
    line = worker.stdout.readline()
    if not line:
        raise SystemExit(f"a worker died on {path.name} {planner}")
    return json.loads(line)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="main", help="git revision to compare with (main)")
    parser.add_argument("--queries", type=int, default=40)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--maps", type=Path, default=Path("/work/shared/movingai"))
    parser.add_argument("--files", type=Path, nargs="+", default=None, metavar="MAP",
                        help="MovingAI .map files to use instead of the game maps in --maps")
    parser.add_argument("--planners", nargs="+", default=list(PLANNERS))
    parser.add_argument("--through", choices=("search", "plan"), default="search",
                        help="time the core search (search(grid, cells)) or the public API "
                             "(plan(world, start, goal): digests its path, cost, expansions, "
                             "message and drawing)")
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="wall time, or the worker thread's CPU time (steadier under load)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        before_tree = export_revision(args.before, tmp / "before")
        files = map_files(args.maps, args.files)
        sides = {"before": start_worker(before_tree, args.queries, tmp, args.through, args.clock),
                 "after": start_worker(None, args.queries, tmp, args.through, args.clock)}
        best: dict[tuple, dict[str, list[float]]] = {}
        digests: dict[tuple, dict[str, list[str]]] = {}
        for k in range(args.rounds):
            for path in files:
                for planner in args.planners:
                    order = ("before", "after") if k % 2 == 0 else ("after", "before")
                    for side in order:
                        got = ask(sides[side], path, planner)
                        key = (path.stem, planner)
                        old = best.setdefault(key, {}).get(side)
                        best[key][side] = got["times"] if old is None else list(map(min, old, got["times"]))
                        digests.setdefault(key, {})[side] = got["digests"]
        for worker in sides.values():
            worker.stdin.close()
            worker.wait()
    sha = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", args.before],
                         capture_output=True, text=True).stdout.strip()
    what = "search()" if args.through == "search" else "plan() (the public API)"
    print(f"grid planners' {what}, this tree vs {args.before} ({sha}); "
          f"{args.queries} queries per map, fastest of {args.rounds} rounds, {args.clock} clock")
    print(f"{'map':16} {'planner':15} {'before ms':>10} {'after ms':>10} {'after/before':>13} {'sum ratio':>10}  same results")
    ratios: dict[str, list[float]] = {v: [] for v in args.planners}
    totals: dict[str, list[float]] = {v: [] for v in args.planners}
    differ = 0
    for (name, planner), times in best.items():
        per_query = [a / b for a, b in zip(times["after"], times["before"])]
        same = digests[(name, planner)]["after"] == digests[(name, planner)]["before"]
        differ += not same
        ratio = statistics.median(per_query)
        ratios[planner].append(ratio)
        total = sum(times["after"]) / sum(times["before"])
        totals[planner].append(total)
        print(f"{name:16} {planner:15} {1e3 * statistics.median(times['before']):10.3f} "
              f"{1e3 * statistics.median(times['after']):10.3f} {ratio:13.3f} {total:10.3f}  "
              f"{'yes' if same else 'NO'}")
    for planner, values in ratios.items():
        mean = math.exp(statistics.fmean(math.log(r) for r in values))
        mean_total = math.exp(statistics.fmean(math.log(r) for r in totals[planner]))
        print(f"geometric mean after/before, {planner}: median ratio {mean:.3f}, "
              f"sum ratio {mean_total:.3f}")
    print("results identical on every query" if not differ else f"{differ} map/planner rows differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
