"""Anytime progress of an OMPL planner: its best cost against time, read while it plans.

The `ompl` 2.0.1 wheel cannot take a Python intermediate-solution callback
(`ProblemDefinition.setIntermediateSolutionCallback` accepts no Python callable: its
`std::function` over `Planner const*` has no type caster) and cannot convert
`getPlannerProgressProperties()`'s map of functions. What it binds is `bestCost()` on the
anytime planners (RRT*, Informed RRT*, SORRT*, BIT*, AORRTC), so navfw reads that at every poll
of the termination condition, i.e. once per planner iteration: one C++ call of about 1 us
against an iteration of tens of microseconds or more (benchmarks/anytime_overhead.py measures
both, and the whole plan with and without the curve), and a curve exact to the iteration. PRM and PRM* record theirs as navfw's roadmap driver
finds each better path (navfw.ompl.roadmap).
"""

from __future__ import annotations

import math
import time
from typing import Any


def has_best_cost(planner: Any) -> bool:
    """Whether the OMPL planner binds `bestCost()` (the anytime ones)."""
    return callable(getattr(planner, "bestCost", None))


class CostCurve:
    """(seconds since `started`, best cost) at each improvement of `planner.bestCost()`."""

    __slots__ = ("best_cost", "started", "points", "last")

    def __init__(self, planner: Any, started: float) -> None:
        self.best_cost = planner.bestCost
        self.started = started
        self.points: list[tuple[float, float]] = []
        self.last = math.inf

    def __call__(self) -> None:
        value = self.best_cost().value()
        if value < self.last and math.isfinite(value):
            self.last = value
            self.points.append((time.perf_counter() - self.started, float(value)))

    def finish(self) -> list[tuple[float, float]]:
        """The curve, after one last reading (the final iteration's improvement)."""
        self()
        return self.points
