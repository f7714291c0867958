"""Simulation-loop speed per robot/controller/estimator, and the particle filter's batch step.

Prints robot steps per second of `Simulation` for each combination (the unicycle + truth line
must stay >= 100,000 steps/s) with its ratio to that baseline, and the particle filter's
vectorised prediction against calling `Robot.step` per particle, measured in the same run.

    python benchmarks/bench_motion.py [--steps 50000]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from navfw.noise import Noise
from navfw.runner import PluginChoice, RunConfig, build, run_pipeline
from navfw.types import Command, RobotState

#: Gains so small the robot never arrives: every run lasts exactly the requested steps.
SLOW = {"p": {"pv": 1e-5}, "pid": {"kp_distance": 1e-5, "ki_distance": 0.0, "creep": 0.0},
        "pure-pursuit": {"speed": 1e-5}}


def loop_rate(robot: str, controller: str, estimator: str, steps: int) -> float:
    config = RunConfig(case="fine-c", mode="follow", robot=PluginChoice(robot),
                       controller=PluginChoice(controller, SLOW[controller]),
                       estimator=PluginChoice(estimator, {"particles": 100} if estimator != "truth" else {}),
                       max_time=steps * 0.1, stall_time=1e9)
    p = build(config)
    started = time.perf_counter()
    result = run_pipeline(p)
    return result.steps / (time.perf_counter() - started)


def prediction_rate(n: int, repeats: int) -> tuple[float, float]:
    import navfw

    robot = navfw.create("robot", "diffdrive")
    rng = np.random.default_rng(0)
    states = {k: np.zeros(n) for k in ("x", "y", "theta", "v", "w")}
    command = Command(0.2, 0.5)
    started = time.perf_counter()
    for _ in range(repeats):
        states = robot.step_batch(states, command, rng.standard_normal((n, 2)))
    batch = repeats / (time.perf_counter() - started)
    noise = Noise(rng)
    particles = [RobotState(0.0, 0.0, 0.0) for _ in range(n)]
    started = time.perf_counter()
    for _ in range(max(1, repeats // 20)):
        particles = [robot.step(s, command, noise) for s in particles]
    loop = max(1, repeats // 20) / (time.perf_counter() - started)
    return batch, loop


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50000)
    args = parser.parse_args()
    combos = [("unicycle", "p", "truth"), ("diffdrive", "p", "truth"), ("bicycle", "p", "truth"),
              ("unicycle", "pid", "truth"), ("unicycle", "pure-pursuit", "truth"),
              ("unicycle", "p", "particle-filter")]
    base = None
    print(f"{'robot':<10} {'controller':<13} {'estimator':<16} {'steps/s':>10}  ratio to unicycle+p+truth")
    for robot, controller, estimator in combos:
        steps = args.steps if estimator == "truth" else max(1000, args.steps // 50)
        rate = loop_rate(robot, controller, estimator, steps)
        base = base or rate
        print(f"{robot:<10} {controller:<13} {estimator:<16} {rate:>10.0f}  {rate / base:.2f}")
    print(f"unicycle + truth >= 100,000 steps/s: {'yes' if base >= 1e5 else 'NO'} ({base:.0f})")
    batch, loop = prediction_rate(300, 400)
    print(f"particle prediction, 300 particles: step_batch {batch:.0f} updates/s, step per particle "
          f"{loop:.0f} updates/s, ratio {batch / loop:.1f}x")


if __name__ == "__main__":
    main()
