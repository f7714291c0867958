"""Simulation-loop speed per robot/controller/estimator, and the particle filter's batch step.

Prints robot steps per second of `Simulation` for each combination (the unicycle + truth line
must stay >= 100,000 steps/s) with its ratio to that baseline, and the particle filter's
vectorised prediction against calling `Robot.step` per particle, measured in the same run.

    python benchmarks/bench_motion.py [--steps 50000] [--baseline DIR]

--baseline DIR also times the unicycle + p + truth loop of another checkout of navfw (e.g. one
made with `git worktree add /tmp/base <commit>`) in a subprocess, alternating with this one,
and prints the ratio (the hot loop must not get slower).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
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


_BASE_SNIPPET = """
import sys, time
sys.path.insert(0, sys.argv[1])
from navfw.runner import PluginChoice, RunConfig, build, run_pipeline
p = build(RunConfig(case="fine-c", mode="follow", controller=PluginChoice("p", {"pv": 1e-5}),
                    max_time=int(sys.argv[2]) * 0.1, stall_time=1e9))
t = time.perf_counter(); r = run_pipeline(p); print(r.steps / (time.perf_counter() - t))
"""


def subprocess_rate(root: str, steps: int) -> float:
    """Steps/s of the unicycle + p + truth loop of the checkout at `root`, in a fresh interpreter."""
    env = dict(os.environ, PYTHONPATH=root)
    out = subprocess.run([sys.executable, "-c", _BASE_SNIPPET, root, str(steps)], env=env, cwd=root,
                         capture_output=True, text=True, check=True)
    return float(out.stdout.strip())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50000)
    parser.add_argument("--baseline", metavar="DIR", help="another navfw checkout to compare the hot loop with")
    args = parser.parse_args()
    if args.baseline:
        here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        mine, base = [], []
        for _ in range(3):
            mine.append(subprocess_rate(here, args.steps))
            base.append(subprocess_rate(os.path.abspath(args.baseline), args.steps))
        print(f"hot loop (unicycle + p + truth), best of 3: this checkout {max(mine):.0f} steps/s, "
              f"baseline {max(base):.0f} steps/s, ratio {max(mine) / max(base):.2f}")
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
