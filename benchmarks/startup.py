"""Start-up, headline-run, simulation-loop, memory and first-run (compilation) costs of navfw.

Each measurement runs navfw the way a user does (the console script, a fresh process) except
the simulation loop, which is timed in-process over a long run. Prints measured vs target.

    python benchmarks/startup.py [--maps ../shared/movingai] [--repeat 5] [--quick]

--quick measures only the start-up rows (--help, list, show, the headline run with its plot
drawn by the forked plot worker and, alternated with it, drawn in process: NAVFW_PLOT_WORKER=0).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BIN = Path(sys.executable).parent
NAVFW = str(BIN / "navfw")
HEADLINE = ["run", "--planner", "astar-online", "--controller", "p", "--world", "hw0"]


def wall(cmd: list[str], env: dict | None = None) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, env=env)
    return time.perf_counter() - t0


def median_wall(cmd: list[str], repeat: int) -> float:
    wall(cmd)                                       # warm the OS file cache and the numba cache
    return statistics.median(wall(cmd) for _ in range(repeat))


def headline_walls(out_dir: str, repeat: int) -> tuple[float, float]:
    """Median wall s of the headline run with the plot worker and without it
    (NAVFW_PLOT_WORKER=0), alternated so that load changes hit both alike."""
    cmd = [NAVFW, *HEADLINE, "--out", out_dir]
    inproc = dict(os.environ, NAVFW_PLOT_WORKER="0")
    wall(cmd)
    worker, here = [], []
    for _ in range(repeat):
        worker.append(wall(cmd))
        here.append(wall(cmd, inproc))
    return statistics.median(worker), statistics.median(here)


def sim_steps_per_second(maps: Path) -> tuple[float, int]:
    """Robot steps per second of Simulation.drive (unicycle + p, truth estimator) over a long
    run: the 8 longest of 40 seeded den520d routes, driven in follow mode, total steps / total
    drive time."""
    from navfw.results import RunResult
    from navfw.runner import PluginChoice, RunConfig, Simulation, build
    from navfw.types import Problem

    sys.path.insert(0, str(Path(__file__).parent))
    from grid_search import queries
    from navfw.worlds.movingai import read_map

    path = maps / "den520d.map"
    routes = sorted(queries(read_map(path), 40, 1),
                    key=lambda q: -abs(q[0][0] - q[1][0]) - abs(q[0][1] - q[1][1]))[:8]
    steps, seconds = 0, 0.0
    for s, g in routes:
        config = RunConfig(world=PluginChoice("movingai", {"file": str(path)}),
                           planner=PluginChoice("astar", {"diagonal_cost": "1.4142135623730951"}),
                           controller=PluginChoice("p"), start=(s[0] + 0.5, s[1] + 0.5),
                           goal=(g[0] + 0.5, g[1] + 0.5), mode="follow", seed=1)
        p = build(config)
        problem = Problem(p.world, p.start, p.goal, p.robot.radius, 1)
        plan = p.planner.plan_problem(problem)
        result = RunResult(inputs={}, plan=plan)
        sim = Simulation(p, problem, plan, result)
        t0 = time.perf_counter()
        sim.drive()
        seconds += time.perf_counter() - t0
        steps += result.steps
    return steps / seconds, steps


MEMORY = """
import json, math, resource
from navfw.worlds.movingai import read_map
from navfw.grid import search as gs
blocked = read_map({map!r})
s, t = {start!r}, {goal!r}
r = gs.astar(blocked, s, t, gs.SearchOptions(diagonal_cost=math.sqrt(2.0), corner_cutting=False))
print(json.dumps({{"maxrss_kb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
                  "expanded": r.expanded}}))
"""


def orz900d_peak_memory(maps: Path) -> tuple[float, int]:
    """Max RSS (MB) of a fresh process that runs one long orz900d query (imports included;
    the query is chosen here, so the measured process imports only navfw, numpy and numba)."""
    sys.path.insert(0, str(Path(__file__).parent))
    from grid_search import queries
    from navfw.worlds.movingai import read_map

    path = maps / "orz900d.map"
    s, t = max(queries(read_map(path), 20, 0),
               key=lambda q: abs(q[0][0] - q[1][0]) + abs(q[0][1] - q[1][1]))
    code = MEMORY.format(map=str(path), start=s, goal=t)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    info = json.loads(out.stdout)
    return info["maxrss_kb"] / 1024.0, info["expanded"]


def first_run(out_dir: str) -> float:
    """Wall time of a grid-A* run with an empty numba cache, compilation included."""
    with tempfile.TemporaryDirectory(prefix="navfw-numba-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        return wall([NAVFW, "run", "--planner", "astar", "--world", "hw0", "--out", out_dir], env)


PLOT = """
import json, sys, time
t0 = time.perf_counter()
from navfw.viz.plotting import plot_view
from navfw.viz.view import view_of
view = view_of(json.load(open(sys.argv[1])))
t1 = time.perf_counter()
plot_view(view, sys.argv[2])
t2 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "draw_s": t2 - t1}))
"""


def plot_share(out_dir: str, repeat: int) -> tuple[float, float, float, float]:
    """(headline wall s, plot.png in a fresh process s, of which drawing and saving s, the
    plot's share of the headline wall) - the headline run and a fresh process drawing its
    plot.png from its result.json, alternated so that load changes hit both alike."""
    result = str(Path(out_dir) / "result.json")
    subprocess.run([NAVFW, *HEADLINE, "--out", out_dir], stdout=subprocess.DEVNULL, check=True)
    walls, plots, draws = [], [], []
    for _ in range(repeat):
        walls.append(wall([NAVFW, *HEADLINE, "--out", out_dir]))
        t0 = time.perf_counter()
        info = subprocess.run([sys.executable, "-c", PLOT, result, str(Path(out_dir) / "again.png")],
                              capture_output=True, text=True, check=True)
        plots.append(time.perf_counter() - t0)
        draws.append(json.loads(info.stdout)["draw_s"])
    interpreter = statistics.median(wall([sys.executable, "-c", "pass"]) for _ in range(repeat))
    w, p = statistics.median(walls), statistics.median(plots) - interpreter
    return w, p, statistics.median(draws), p / w


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = Path(__file__).resolve().parent
    parser.add_argument("--maps", type=Path, default=here.parent.parent.parent / "shared" / "movingai")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--quick", action="store_true",
                        help="only --help, list, show and the headline run (with and without the plot worker)")
    parser.add_argument("--plot-only", action="store_true",
                        help="only the headline run and its plot's share of it")
    args = parser.parse_args(argv)
    if args.plot_only:
        w, p, d, share = plot_share(tempfile.mkdtemp(prefix="navfw-startup-"), args.repeat)
        print(f"headline run (median wall)                  {w:.3f} s")
        print(f"plot.png in a fresh process (imports incl.) {p:.3f} s  = {100 * share:.0f} % of the run")
        print(f"  of which drawing and saving               {d:.3f} s")
        return 0
    out = tempfile.mkdtemp(prefix="navfw-startup-")
    rows = []
    rows.append(("navfw --help (warm, median)", median_wall([NAVFW, "--help"], args.repeat), 0.3, "s", "<="))
    rows.append(("navfw list (warm, median)", median_wall([NAVFW, "list"], args.repeat), 0.6, "s", "<="))
    rows.append(("navfw show planner astar (warm, median)",
                 median_wall([NAVFW, "show", "planner", "astar"], args.repeat), 0.6, "s", "<="))
    worker, here = headline_walls(out, args.repeat)
    rows.append(("headline run astar-online + p on hw0 (warm)", worker, 1.2, "s", "<="))
    rows.append(("  the same, plot drawn in process", here, 1.2, "s", "<="))
    if args.quick:
        _print_rows(rows)
        print(f"plot worker / in process: {worker / here:.2f}; load average {os.getloadavg()[0]:.1f}")
        return 0
    w, p, d, share = plot_share(out, max(3, args.repeat // 2))
    rate, steps = sim_steps_per_second(args.maps)
    rows.append((f"simulation loop, unicycle + p ({steps} steps)", rate, 100_000, "steps/s", ">="))
    mb, expanded = orz900d_peak_memory(args.maps)
    rows.append((f"peak RSS, one orz900d query ({expanded} expanded)", mb, 200, "MB", "<="))
    rows.append(("first run after install (empty numba cache)", first_run(out), 15.0, "s", "<="))
    ok = _print_rows(rows)
    print(f"plot.png: {p:.2f} s in a fresh process (matplotlib's import included; drawing and saving "
          f"{d:.2f} s) = {100 * share:.0f} % of the headline run's {w:.2f} s")
    return 0 if ok else 1


def _print_rows(rows: list[tuple[str, float, float, str, str]]) -> bool:
    """Print measured vs target per row; whether every target is met."""
    ok = True
    print(f"{'measurement':<50} {'measured':>12} {'target':>12}  ok")
    for name, value, target, unit, sense in rows:
        met = value <= target if sense == "<=" else value >= target
        ok &= met
        fmt = (lambda v: f"{v:,.0f} {unit}") if unit == "steps/s" else (lambda v: f"{v:.2f} {unit}")
        print(f"{name:<50} {fmt(value):>12} {sense} {fmt(target):>9}  {'yes' if met else 'NO'}")
    return ok


if __name__ == "__main__":
    sys.exit(main())
