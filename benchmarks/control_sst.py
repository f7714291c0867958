"""control-sst's hot loop against OMPL's control RRT on the same robot-model propagator.

Both planners run a fixed iteration budget on hw0 towards a goal inside an obstacle's shadow
that neither reaches quickly (so the OMPL planner does not stop at a first solution), with the
same robot; printed per robot: microseconds per propagated, collision-checked step, the cost of
the world's `collision` query alone (timed on the same poses) and the ratio SST / OMPL.

    python benchmarks/control_sst.py [--iterations 3000] [--robots unicycle,bicycle,diffdrive]
"""

from __future__ import annotations

import argparse
import math
import time

import navfw
from navfw.pose import Pose
from navfw.types import Problem


def per_step_us(name: str, robot_name: str, iterations: int) -> tuple[float, int]:
    world = navfw.create("world", "hw0")
    robot = navfw.create("robot", robot_name, noise=0.0)
    planner = navfw.create("planner", name, iterations=iterations, time_limit=600.0,
                           goal_tolerance=0.05, heading_tolerance=0.05)
    planner.use_robot(robot)
    problem = Problem(world, Pose(2.45, -3.55, math.pi / 2), Pose(-1.5, 5.5, 0.0), 0.0, 1)
    started = time.perf_counter()
    plan = planner.plan_problem(problem)
    elapsed = time.perf_counter() - started
    checks = max(1, plan.stats.collision_checks)
    return elapsed / checks * 1e6, checks


def collision_us(n: int = 20000) -> float:
    world = navfw.create("world", "hw0")
    poses = [Pose(2.0 + 0.0001 * i, -3.0, 0.3) for i in range(n)]
    started = time.perf_counter()
    for pose in poses:
        world.collision(pose)
    return (time.perf_counter() - started) / n * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=3000)
    parser.add_argument("--robots", default="unicycle,bicycle,diffdrive")
    args = parser.parse_args()
    print(f"world collision query alone: {collision_us():.1f} us")
    print(f"{'robot':<10} {'control-sst us/step':>20} {'control-rrt us/step':>20} {'ratio':>6}")
    for robot_name in args.robots.split(","):
        sst, sst_checks = per_step_us("control-sst", robot_name, args.iterations)
        rrt, rrt_checks = per_step_us("control-rrt", robot_name, args.iterations)
        print(f"{robot_name:<10} {sst:>14.1f} ({sst_checks:>6}) {rrt:>13.1f} ({rrt_checks:>6}) "
              f"{sst / rrt:>6.2f}")


if __name__ == "__main__":
    main()
