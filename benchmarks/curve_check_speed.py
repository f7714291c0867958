"""The OMPL curve motion check: its readable Python reference against the compiled kernel, side by side.

    python benchmarks/curve_check_speed.py [--motions 300] [--repeat 3] [--iterations 1500] [--seeds 3] [--parts 1,2,3]

Why: issue 20 item 1 asks for compiled collision queries wherever a sampling planner checks;
the Reeds-Shepp / Dubins / SE(2) motion check (navfw/ompl/curve_check.py) used to run its
readable reference (navfw/ompl/curve_reference.py, one Python pose query per sample) on hw0's
coarse grid (whose queries refuse the landmark discs its cells miss, navfw.scene.disc_guard)
and for every non-convex footprint (one grown piece at a time). Now both run in
navfw/ompl/curve_kernel.py.

Part 1, per motion: the same random Reeds-Shepp motions (--motions per case, seeded) checked
by `CurveCheck.motion_free` (compiled) and by `curve_reference.motion_free` on the world's
Python pose queries of each grown piece, alternately, --repeat times each, the fastest time
of each kept (a burst of load from other processes falls on one side only once). Every answer
(free, poses tested) must be equal; prints microseconds per motion and the ratio.

Part 2, per plan: RRT* on `se2` through `Planner.plan` (--iterations, seeds 0..--seeds-1;
RRT* runs all its iterations, so both sides do the same work; on `reeds-shepp` OMPL's own C++
work takes ~80 % of an RRT* plan, cProfile on hw0 coarse with the L) for the same
footprints, once with the compiled check and once with the reference forced (curve_check's
compiled path switched off for that plan), alternately; prints the median plan time and
collision time (`PlanStats.collision_time_s`) of each.

Part 3, the world's queries of the L per pose and per straight motion: `World.queries(L)` (every
piece inside one compiled call) against its pieces' compiled queries combined in Python
(navfw.compat.PieceQueries, what World.queries gave a non-convex footprint before), in chunks
of 100 calls, the fastest of --repeat timings of each chunk on each side.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

import navfw
from navfw.compat import PieceQueries
from navfw.footprint import Polygon, parse_footprint
from navfw.ompl import curve_check, curve_reference as ref
from navfw.ompl.query import oriented_check_step
from navfw.types import Problem

ROOT = Path(__file__).resolve().parent.parent
DOOR = str(ROOT / "examples" / "scenes" / "door.toml")
#: A 0.5 x 0.3 m car, a 0.6 x 0.15 m bar and an L made of that bar and a 0.15 x 0.4 m foot.
CAR = Polygon.box(0.5, 0.3)
BAR = Polygon.box(0.6, 0.15)
L = parse_footprint("polygon:-0.3,-0.2;0.3,-0.2;0.3,-0.05;-0.15,-0.05;-0.15,0.2;-0.3,0.2")
RADIUS = 0.6


def worlds() -> dict:
    return {"hw0 coarse (guarded)": navfw.create("world", "hw0", cell_size=1.0, inflation=0.0),
            "hw0 fine-a": navfw.create("world", "hw0"),
            "door scene": navfw.create("world", "scene", file=DOOR)}


CASES = [("hw0 coarse (guarded)", "car", CAR), ("hw0 coarse (guarded)", "L", L),
         ("hw0 fine-a", "car", CAR), ("hw0 fine-a", "L", L),
         ("door scene", "bar", BAR), ("door scene", "L", L)]


def check_for(world, footprint) -> curve_check.CurveCheck:
    b = world.bounds
    problem = Problem(world, (b.xmin, b.ymin), (b.xmax, b.ymax), footprint=footprint)
    return curve_check.CurveCheck(problem, "reeds-shepp", RADIUS, oriented_check_step(problem, None))


def motions(world, count: int, seed: int) -> list[tuple[tuple, tuple]]:
    b, rng = world.bounds, np.random.default_rng(seed)
    out = []
    for _ in range(count):
        a = (rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax), rng.uniform(-3, 3))
        z = (a[0] + rng.uniform(-1.5, 1.5), a[1] + rng.uniform(-1.5, 1.5), rng.uniform(-3, 3))
        out.append((a, z))
    return out


def per_motion(args, all_worlds) -> None:
    print(f"Part 1: {args.motions} random Reeds-Shepp motions per case (r_min {RADIUS} m), "
          "us per motion check")
    print(f"{'world':<22} {'footprint':<9} {'free':>5} {'reference':>10} {'compiled':>9} "
          f"{'ratio':>7}  equal")
    for world_name, label, footprint in CASES:
        world = all_worlds[world_name]
        check = check_for(world, footprint)
        assert check.compiled, f"{world_name} {label}: the compiled check is not used"
        pairs = motions(world, args.motions, 7)
        check.motion_free(*pairs[0][0], *pairs[0][1])     # loads the kernel (not timed)
        slow_t = fast_t = 0.0
        equal, free = True, 0
        for a, z in pairs:
            best_fast = best_slow = math.inf
            for _ in range(args.repeat):       # the fastest of each: a load burst falls on one
                t = time.perf_counter()
                fast = check.motion_free(*a, *z)
                best_fast = min(best_fast, time.perf_counter() - t)
                t = time.perf_counter()
                slow = ref.motion_free(check.kind, a, z, check.radius, check.step, check.reach,
                                       check.grown_free, check.bounds)
                best_slow = min(best_slow, time.perf_counter() - t)
            fast_t += best_fast
            slow_t += best_slow
            equal &= fast == slow
            free += bool(fast[0])
        n = len(pairs)
        print(f"{world_name:<22} {label:<9} {free:>5} {1e6 * slow_t / n:>10.1f} "
              f"{1e6 * fast_t / n:>9.1f} {slow_t / fast_t:>6.1f}x  {'yes' if equal else 'NO'}")


@contextmanager
def reference_only():
    """curve_check's compiled path off (every CurveCheck built meanwhile runs the reference)."""
    original = curve_check._compiled
    curve_check._compiled = lambda *args: None
    try:
        yield
    finally:
        curve_check._compiled = original


def per_plan(args, all_worlds) -> None:
    print(f"\nPart 2: rrtstar on se2, {args.iterations} "
          f"iterations, seeds 0-{args.seeds - 1}, median over seeds")
    print(f"{'world':<22} {'footprint':<9} {'solved':>6} {'plan ref':>9} {'plan comp':>9} "
          f"{'ratio':>6} {'coll ref':>9} {'coll comp':>9}")
    for world_name, label, footprint in CASES:
        world = all_worlds[world_name]
        start, goal = _ends(world, footprint)
        times = {"ref": [], "comp": []}
        colls = {"ref": [], "comp": []}
        solved = 0
        for seed in range(args.seeds):
            for side in ("comp", "ref"):
                planner = navfw.create("planner", "rrtstar", space="se2",
                                       iterations=args.iterations, time_limit=120.0)
                t = time.perf_counter()
                if side == "ref":
                    with reference_only():
                        plan = planner.plan(world, start, goal, footprint=footprint, seed=seed)
                else:
                    plan = planner.plan(world, start, goal, footprint=footprint, seed=seed)
                times[side].append(time.perf_counter() - t)
                colls[side].append(plan.stats.collision_time_s or 0.0)
                solved += side == "comp" and plan.solved
        med = {k: statistics.median(v) for k, v in times.items()}
        cmed = {k: statistics.median(v) for k, v in colls.items()}
        print(f"{world_name:<22} {label:<9} {solved:>3}/{args.seeds:<2} {1e3 * med['ref']:>7.0f}ms "
              f"{1e3 * med['comp']:>7.0f}ms {med['ref'] / med['comp']:>5.1f}x "
              f"{1e3 * cmed['ref']:>7.0f}ms {1e3 * cmed['comp']:>7.0f}ms")


def world_queries(args, all_worlds) -> None:
    print(f"\nPart 3: the world's queries of the L (`World.queries(L)`), {args.motions * 10} random "
          "poses and straight motions (SE(2)), us per call: its pieces' compiled queries "
          "combined in Python (compat.PieceQueries) against what `World.queries` gives")
    print(f"{'world':<22} {'query':<7} {'pieces':>8} {'queries':>8} {'ratio':>6}  {'given':<14} equal")
    for world_name in ("hw0 fine-a", "door scene"):
        world = all_worlds[world_name]
        given = world.queries(L)
        pieces = PieceQueries(tuple(world.queries(p) for p in L.pieces))
        b, rng = world.bounds, np.random.default_rng(3)
        n = args.motions * 10
        xs = rng.uniform(b.xmin, b.xmax, (n, 2))
        ys = rng.uniform(b.ymin, b.ymax, (n, 2))
        ts = rng.uniform(-3, 3, (n, 2))
        poses = [(xs[i, 0], ys[i, 0], ts[i, 0]) for i in range(n)]
        moves = [(xs[i, 0], ys[i, 0], ts[i, 0], xs[i, 0] + (xs[i, 1] - xs[i, 0]) * 0.1,
                  ys[i, 0] + (ys[i, 1] - ys[i, 0]) * 0.1, ts[i, 1]) for i in range(n)]
        for label, calls, name in (("pose", poses, "pose_free"), ("motion", moves, "motion_free")):
            times = {"pieces": 0.0, "given": 0.0}
            answers = {"pieces": [], "given": []}
            for k in range(0, n, 100):         # chunks of 100 calls, each side --repeat times
                chunk = calls[k:k + 100]
                for side, q in (("pieces", pieces), ("given", given)):
                    f, best = getattr(q, name), math.inf
                    for _ in range(args.repeat):
                        t = time.perf_counter()
                        got = [f(*c) for c in chunk]
                        best = min(best, time.perf_counter() - t)
                    times[side] += best
                    answers[side] += got
            print(f"{world_name:<22} {label:<7} {1e6 * times['pieces'] / n:>8.2f} "
                  f"{1e6 * times['given'] / n:>8.2f} {times['pieces'] / times['given']:>5.1f}x  "
                  f"{type(given).__name__:<14} {'yes' if answers['pieces'] == answers['given'] else 'NO'}")


def _ends(world, footprint) -> tuple[tuple, tuple]:
    """A start and goal both free for the footprint: hw0's fine-a case, corner to corner of
    the door scene's west room (past the pillar)."""
    if "door" in str(getattr(world.params, "file", "")):
        return (1.0, 1.0, 0.0), (3.5, 6.5, math.pi / 2)
    return (2.45, -3.55, -math.pi / 2), (0.95, -1.55, math.pi)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--motions", type=int, default=300)
    parser.add_argument("--repeat", type=int, default=3, help="timings per motion (part 1)")
    parser.add_argument("--iterations", type=int, default=1500)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--parts", default="1,2,3", help="which parts to run, e.g. 1,3")
    args = parser.parse_args()
    all_worlds = worlds()
    parts = {int(p) for p in args.parts.split(",")}
    if 1 in parts:
        per_motion(args, all_worlds)
    if 3 in parts:
        world_queries(args, all_worlds)
    if 2 in parts:
        per_plan(args, all_worlds)


if __name__ == "__main__":
    main()
