"""Misbehaving plugins for the reliability tests, registered in-process (forked runs inherit them)."""

from __future__ import annotations

import math
import time

from navfw import registry
from navfw.controllers.p import PController
from navfw.interfaces import POINT
from navfw.interfaces import Planner
from navfw.types import Command, Plan, PlanStatus
from tests.bench_helpers import Crashing, Hanging
from navfw.worlds.hw0 import Hw0World


class BrokenSensorWorld(Hw0World):
    """hw0 whose collision queries raise (the planner calling them is not to blame)."""

    def is_free(self, pose, footprint=POINT):
        raise RuntimeError("collision sensor cable unplugged")

    def motion_free(self, a, b, footprint=POINT):
        raise RuntimeError("collision sensor cable unplugged")


class QueryingPlanner(Planner):
    """Asks the world whether its straight segment is free (so the world's bug surfaces here)."""

    def solve(self, problem):
        import numpy as np

        if not problem.world.motion_free(problem.start, problem.goal, problem.footprint):
            return Plan(PlanStatus.NO_PATH, message="blocked")
        return Plan(PlanStatus.SOLVED, np.array([problem.start, problem.goal], dtype=float),
                    math.dist(problem.start, problem.goal))


class RaisingController(PController):
    """A controller with a bug."""

    def command(self, state, target, dt):
        raise ZeroDivisionError("gain schedule divided by zero")


class NanController(PController):
    """A controller whose commands are NaN (its state diverges)."""

    def command(self, state, target, dt):
        return Command(float("nan"), float("nan"))


class Sleeper(Planner):
    """Never returns (sleeps in Python)."""

    def solve(self, problem):
        while True:
            time.sleep(0.02)


EXTRA = {
    ("world", "test-broken-sensor"): BrokenSensorWorld,
    ("planner", "test-querying"): QueryingPlanner,
    ("planner", "test-sleeper"): Sleeper,
    ("planner", "test-crash"): Crashing,
    ("planner", "test-hang"): Hanging,
    ("controller", "test-raising"): RaisingController,
    ("controller", "test-nan"): NanController,
}


def install(register=registry.register) -> None:
    """Register the plugins above (the `register` fixture unregisters them after the test;
    forked runs inherit them)."""
    for (kind, name), cls in EXTRA.items():
        register(kind, name, cls)
