"""Overhead of navfw's OMPL wrapper over calling OMPL directly, for RRT* on hw0.

Both sides use the same Python validity checker (world.collision) and the same Python
motion validator (world.motion_free), the same OMPL seed and the same iteration count, so
they do the same work (the script checks that both return the same path). navfw's side is
the whole `planner.plan(...)` call: endpoint checks, seeding, setup, solve, path, the tree
for the plot. Printed: iterations per second of each and the ratio. Usage:

    python benchmarks/ompl_overhead.py [--iterations 3000] [--repeat 5] [--case fine-a]
"""

from __future__ import annotations

import argparse
import statistics
import time

import navfw
import _direct_ompl  # benchmarks/_direct_ompl.py (this script's folder is on sys.path)
from navfw.worlds.hw0 import Hw0World


def direct_rrtstar(world, start, goal, iterations: int, ompl_seed: int) -> list[tuple[float, float]]:
    """RRT* written against OMPL's Python API alone, with the world's checks as callbacks."""
    from ompl import base as ob, util as ou

    ou.RNG.setSeed(ompl_seed)
    b = world.bounds
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, b.xmin)
    bounds.setHigh(0, b.xmax)
    bounds.setLow(1, b.ymin)
    bounds.setHigh(1, b.ymax)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    from navfw.footprint import Disc
    from navfw.pose import Pose

    collision, point = world.collision, Disc(0.0)
    si.setStateValidityChecker(lambda s: collision(Pose(s[0], s[1]), point) is None)

    class Motion(ob.MotionValidator):
        def __init__(self, si):
            super().__init__(si)

        def checkMotion(self, a, b, *rest):
            return world.motion_free(Pose(a[0], a[1]), Pose(b[0], b[1]), point)

    si.setMotionValidator(Motion(si))
    si.setup()
    planner, pdef = _direct_ompl.rrtstar(si, start, goal, 1e-3 * world.default_resolution)
    _direct_ompl.solve_iterations(planner, iterations)
    path = pdef.getSolutionPath()
    out = [(path.getState(i)[0], path.getState(i)[1]) for i in range(path.getStateCount())]
    planner.clear()
    pdef.clearSolutionPaths()
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=3000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--case", default="fine-a", choices=list(Hw0World.cases))
    args = parser.parse_args()
    case = Hw0World.cases[args.case]
    world = navfw.create("world", "hw0", **case.world_params)
    seed = 5
    navfw_times, direct_times, same = [], [], True
    for k in range(args.repeat):
        order = ("navfw", "direct") if k % 2 == 0 else ("direct", "navfw")
        for side in order:
            t = time.perf_counter()
            if side == "navfw":
                plan = navfw.create("planner", "rrtstar", iterations=args.iterations,
                                    time_limit=600).plan(world, case.start, case.goal, seed=seed)
                navfw_times.append(time.perf_counter() - t)
                ours = [tuple(p) for p in plan.path.tolist()]
                assert plan.stats.iterations == args.iterations, plan.stats
                ompl_seed = plan.stats.extra["ompl_seed"]
            else:
                theirs = direct_rrtstar(world, case.start, case.goal, args.iterations, seed + 1)
                direct_times.append(time.perf_counter() - t)
        same = same and ours == theirs
    ours_t, theirs_t = statistics.median(navfw_times), statistics.median(direct_times)
    print(f"rrtstar on hw0 {args.case}, {args.iterations} iterations, median of {args.repeat} "
          f"(OMPL seed {ompl_seed})")
    print(f"  direct OMPL  {args.iterations / theirs_t:9.0f} iterations/s  ({theirs_t:.3f} s)")
    print(f"  navfw        {args.iterations / ours_t:9.0f} iterations/s  ({ours_t:.3f} s)")
    overhead = ours_t / theirs_t - 1.0
    print(f"  ratio navfw/direct iterations/s = {theirs_t / ours_t:.3f}  (overhead {overhead * 100:+.1f}%, "
          f"target < 10%)  same paths: {same}")
    return 0 if overhead < 0.10 and same else 1


if __name__ == "__main__":
    raise SystemExit(main())
