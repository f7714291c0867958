"""Hybrid-A* and the lattice with a non-convex car: masks only (as before) against the world's exact test.

    python benchmarks/se2_nonconvex_exact.py [--planners hybrid-astar,lattice] [--time-limit 15]

Why: issue 20 item 1 asks for compiled exact tests of non-convex footprints. Hybrid-A* and the
lattice ask the world's exact pose test where a footprint mask refuses a pose
(navfw.se2.kernel.checked_pose_free); that test was convex-only, so a non-convex car planned on
its masks alone, whose slack (a cell, a heading bin's turn, the sub-step) closes passages the
car passes. Now every convex piece is tested in the one compiled call, as for a convex car.

The car: examples/svg/car-mirrors.svg at 0.01 m per unit, a 4.2 x 1.8 m body with a wing mirror
on each side (2.16 m over the mirrors, 4 convex pieces, reference point on the rear axle),
turning radius 4 m, on every case of the `trust` suite's parking-rows and warehouse scenes.
Each query is planned through `Planner.plan` on two fresh copies of the world: "masks only"
with the exact test switched off for non-convex footprints (what navfw did before this
change), and "exact" as navfw plans now, alternately. Prints per query the status, path
length and plan time of each, whether each solved path is valid for the true footprint
(`navfw.validity.check_path`), and the totals.
"""

from __future__ import annotations

import argparse
import time
from contextlib import contextmanager
from pathlib import Path

import navfw
from navfw.footprint import NonConvexPolygon, parse_footprint
from navfw.se2 import planning
from navfw.validity import check_path

ROOT = Path(__file__).resolve().parent.parent
SUITE = ROOT / "navfw" / "suites" / "trust"
CAR = parse_footprint(f"svg:{ROOT / 'examples' / 'svg' / 'car-mirrors.svg'}@0.01")
TURNING_RADIUS = 4.0


@contextmanager
def masks_only():
    """The exact pose test off for non-convex footprints (navfw before this change)."""
    original = planning.exact_pose_test

    def convex_only(world, footprint, step, radius):
        return {} if isinstance(footprint, NonConvexPolygon) else original(world, footprint, step,
                                                                           radius)

    planning.exact_pose_test = convex_only
    try:
        yield
    finally:
        planning.exact_pose_test = original


def plan_once(name: str, world, start, goal, time_limit: float, exact: bool):
    planner = navfw.create("planner", name, turning_radius=TURNING_RADIUS, time_limit=time_limit)
    t = time.perf_counter()
    if exact:
        plan = planner.plan(world, start, goal, footprint=CAR)
    else:
        with masks_only():
            plan = planner.plan(world, start, goal, footprint=CAR)
    elapsed = time.perf_counter() - t
    valid = check_path(world, plan.path, CAR).valid if plan.solved else None
    return plan, elapsed, valid


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--planners", default="hybrid-astar,lattice")
    parser.add_argument("--time-limit", type=float, default=15.0)
    args = parser.parse_args()
    assert isinstance(CAR, NonConvexPolygon)
    print(f"car-mirrors.svg@0.01: {len(CAR.pieces)} convex pieces, bounding radius "
          f"{CAR.bounding_radius:.2f} m; r_min {TURNING_RADIUS} m; time limit {args.time_limit} s")
    print(f"{'planner':<13} {'query':<28} {'masks only':>24} {'exact':>24}")
    for name in args.planners.split(","):
        totals = {False: [0, 0.0, 0], True: [0, 0.0, 0]}    # solved, seconds, invalid
        for scene in ("parking-rows", "warehouse"):
            worlds = {side: navfw.create("world", "scene", file=str(SUITE / f"{scene}.toml"))
                      for side in (False, True)}
            for case, c in worlds[True].cases.items():
                cells = []
                for exact in (False, True):
                    plan, elapsed, valid = plan_once(name, worlds[exact], c.start, c.goal,
                                                     args.time_limit, exact)
                    totals[exact][0] += plan.solved
                    totals[exact][1] += elapsed
                    totals[exact][2] += valid is False
                    length = f"{plan.length:6.1f} m" if plan.solved else "       "
                    mark = "" if valid is not False else " INVALID"
                    cells.append(f"{plan.status.value[:8]:<8} {length} {elapsed * 1e3:6.0f} ms{mark}")
                print(f"{name:<13} {scene + '/' + case:<28} {cells[0]:>24} {cells[1]:>24}")
        for exact in (False, True):
            solved, seconds, invalid = totals[exact]
            print(f"{name:<13} {'total (' + ('exact' if exact else 'masks only') + ')':<28} "
                  f"{solved} solved, {invalid} invalid, {seconds:.1f} s")


if __name__ == "__main__":
    main()
