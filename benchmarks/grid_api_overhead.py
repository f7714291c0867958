"""Grid planners through the public API (`Planner.plan`, what bench and users call) against their
core search, side by side on the same queries: the fixed per-plan overhead, and the speed ratios
users see.

    python benchmarks/grid_api_overhead.py [--queries 60] [--repeat 3] [--maps DIR]
                                           [--files MAP ...] [--short-ms 0.25] [--short-repeat 12]
                                           [--clock cpu|wall]

For each MovingAI game map (from /work/shared/movingai when present, else generated mazes; or
the maps `--files` names), `--queries` random start/goal pairs in the largest connected region
(8-connected, no corner cutting, diagonal sqrt2: JPS's setting). Each query's time is the
fastest of `--repeat` rounds in which the compared calls take turns, on the thread's CPU clock
by default (`--clock wall` for wall time). On searches of milliseconds the fastest of a few
calls still varies by ~1 % (tens of us) between calls, so there the overhead is mostly that
noise: the target is judged on the queries whose kernel takes at most `--short-ms` (0.25 ms),
which get `--short-repeat` (12) more rounds, and `grid_plan_steps.py` measures the overhead
itself on a trivial plan.
Prints per planner (astar, jps, theta-star, dijkstra, weighted-astar) the mean time of the
public API (`Planner.plan`), of `planner.search(grid, start, goal)` and of the bare kernel
(the family's compiled search and path trace, benchmarks/_grid_kernels.py), and the median
per-plan overhead over the kernel (API - kernel, what the target is about) and over search();
then JPS and Theta* against A* through the API beside the same ratios of the kernels, with the
targets (overhead <= 20 us per plan; JPS >= 5x A* on every map where the kernels are >= 5x
apart, and Theta* <= 3x A*'s time on every map).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

import navfw
from _grid_kernels import kernel_call
from navfw.grid.search import SQRT2

GAME_MAPS = ("den312d", "den520d", "brc202d", "ht_chantry", "lak303d", "orz900d", "w_woundedcoast")
PLANNERS = ("astar", "jps", "theta-star", "dijkstra", "weighted-astar")
OVERHEAD_TARGET_US = 20.0


CLOCKS = {"cpu": time.thread_time, "wall": time.perf_counter}
clock = CLOCKS["cpu"]


def fastest_interleaved(fns, repeat: int) -> list[float]:
    """Each call's fastest time over `repeat` rounds, the calls taking turns within a round
    (so a drift in load or cache state hits all of them alike)."""
    best = [float("inf")] * len(fns)
    for _ in range(repeat):
        for i, fn in enumerate(fns):
            t0 = clock()
            fn()
            best[i] = min(best[i], clock() - t0)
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


def measure(world, planner_name: str, qs, repeat: int, short_s: float = 0.0,
            short_repeat: int = 0) -> tuple[list[float], list[float], list[float]]:
    """(API seconds, search() seconds, bare kernel seconds) per solved query; a query whose
    kernel takes at most `short_s` gets `short_repeat` more rounds (cheap, and the overhead
    target's queries: fewer samples leave a few us of noise in one query's difference)."""
    planner = navfw.create("planner", planner_name, diagonal_cost=SQRT2, corner_cutting=False)
    planner.warm_up(world)
    grid = world.occupancy(None)
    api, core, bare = [], [], []
    for s, g in qs:
        ps, pg = grid.center(*s), grid.center(*g)
        if planner.plan(world, ps, pg).status.value != "solved":
            continue
        calls = (lambda: planner.plan(world, ps, pg), lambda: planner.search(grid, s, g),
                 kernel_call(planner, grid, s, g))
        times = fastest_interleaved(calls, repeat)
        if times[2] <= short_s and short_repeat > 0:
            times = list(map(min, times, fastest_interleaved(calls, short_repeat)))
        for out, t in zip((api, core, bare), times):
            out.append(t)
    return api, core, bare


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
    parser.add_argument("--maps", type=Path, default=Path("/work/shared/movingai"),
                        help="a folder holding the MovingAI game maps (default: /work/shared/movingai)")
    parser.add_argument("--files", type=Path, nargs="+", default=None, metavar="MAP",
                        help="MovingAI .map files to use instead of the game maps")
    parser.add_argument("--short-ms", type=float, default=0.25,
                        help="searches whose kernel takes at most this long are the overhead "
                             "target's (default 0.25 ms)")
    parser.add_argument("--short-repeat", type=int, default=12,
                        help="more rounds for those short searches (default 12)")
    parser.add_argument("--clock", choices=tuple(CLOCKS), default="cpu",
                        help="the thread's CPU time (default: other processes' load does not "
                             "count) or wall time")
    args = parser.parse_args()
    global clock
    clock = CLOCKS[args.clock]
    from navfw.grid import core_choice

    core_choice.set_mode("compiled")          # as the bench does
    rng = np.random.default_rng(1)
    short_s = args.short_ms * 1e-3
    print(f"{'map':16s} {'planner':15s} {'API ms':>8s} {'search ms':>9s} {'kernel ms':>9s} "
          f"{'over kernel us':>14s} {'short searches':>15s} {'over search us':>14s}")
    summary = []
    for name, world in maps(args.maps, args.files).items():
        qs = queries(world, args.queries, rng)
        med = {}
        for planner in PLANNERS:
            api, core, bare = measure(world, planner, qs, args.repeat, short_s, args.short_repeat)
            short = [a - k for a, k in zip(api, bare) if k <= short_s]
            med[planner] = (statistics.mean(api), statistics.mean(core), statistics.mean(bare),
                            statistics.median(a - k for a, k in zip(api, bare)),
                            statistics.median(short) if short else None, len(short),
                            statistics.median(a - c for a, c in zip(api, core)))
            m = med[planner]
            on_short = f"{m[4] * 1e6:9.1f} ({m[5]:2d})" if short else f"{'-':>9s} ( 0)"
            print(f"{name:16s} {planner:15s} {m[0] * 1e3:8.3f} {m[1] * 1e3:9.3f} {m[2] * 1e3:9.3f} "
                  f"{m[3] * 1e6:14.1f} {on_short:>15s} {m[6] * 1e6:14.1f}")
        summary.append((name, med))
    print(f"\nover kernel: median of API - kernel over the solved queries; short searches: the same "
          f"over the queries whose kernel takes <= {args.short_ms:g} ms (how many), the overhead "
          "target's rows (on longer searches the difference is mostly timing noise)")
    print(f"\nthrough the API (mean {args.clock} time per plan over the solved queries) and in the "
          "bare kernels (search + trace):")
    print(f"{'map':16s} {'A*/JPS':>8s} {'(kernel)':>8s} {'Theta*/A*':>10s} {'(kernel)':>8s} "
          f"{'max over kernel us (short)':>27s}  JPS target")
    worst_all, theta_all, jps_met, jps_premise, jps_budget = 0.0, 0.0, [], [], []
    for name, med in summary:
        jps_api = med["astar"][0] / med["jps"][0]
        jps_core = med["astar"][2] / med["jps"][2]
        th_api = med["theta-star"][0] / med["astar"][0]
        th_core = med["theta-star"][2] / med["astar"][2]
        shorts = [v[4] for v in med.values() if v[4] is not None]
        worst = max(shorts) * 1e6 if shorts else None
        worst_all, theta_all = max(worst_all, worst or 0.0), max(theta_all, th_api)
        # JPS >= 5x A* is asked where the kernels themselves are >= 5x apart: elsewhere no
        # per-plan overhead could make it hold (the premise fails on that map). Where they are,
        # the same overhead o on both plans gives (a + o) / (j + o) >= 5 only for
        # o <= (a - 5 j) / 4, printed when the API ratio is below 5.
        if jps_core < 5.0:
            verdict = "premise fails (kernel < 5)"
            jps_premise.append(name)
        elif jps_api >= 5.0:
            verdict = "met"
            jps_met.append(name)
        else:
            budget = (med["astar"][2] - 5.0 * med["jps"][2]) / 4.0 * 1e6
            verdict = f"NOT met: needs an overhead <= {budget:.1f} us"
            jps_budget.append(f"{name} (kernel {jps_core:.2f}: o <= {budget:.1f} us)")
        shown = f"{worst:27.1f}" if worst is not None else f"{'-':>27s}"
        print(f"{name:16s} {jps_api:8.2f} {jps_core:8.2f} {th_api:10.2f} {th_core:8.2f} {shown}  {verdict}")
    print("\ntargets:")
    print(f"  overhead over the kernel on short searches <= {OVERHEAD_TARGET_US:g} us: "
          f"{'met' if worst_all <= OVERHEAD_TARGET_US else 'NOT met'} (max {worst_all:.1f} us)")
    print(f"  Theta*/A* <= 3 through the API on every map: {'met' if theta_all <= 3.0 else 'NOT met'} "
          f"(max {theta_all:.2f})")
    print(f"  A*/JPS >= 5 through the API where the kernels are >= 5x apart: "
          f"{'met' if not jps_budget else 'NOT met'} on {len(jps_met) + len(jps_budget)} such maps"
          f"{' (' + ', '.join(jps_budget) + ')' if jps_budget else ''}; kernels < 5x apart on "
          f"{', '.join(jps_premise) or 'none'}")


if __name__ == "__main__":
    main()
