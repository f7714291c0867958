"""Plan sessions: how a planner hands out waypoints while the robot drives (interleave mode).

`PlanSession` is what `Planner.session` returns; `PathSession`, the default, follows the
initial path and replans from the robot's position when it has been displaced.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import replace
from typing import Any, Protocol

import numpy as np

from navfw import errors
from navfw.pose import Pose
from navfw.types import Plan, PlanStatus, Point, Problem


class Replanner(Protocol):
    """What a session asks of its planner (every navfw.interfaces.Planner answers it)."""

    params: Any

    def plan_problem(self, problem: Problem) -> Plan: ...


class PlanSession(ABC):
    """One interleaved run: asked for the next waypoint each time the robot reaches one."""

    def __init__(self, planner: Replanner, problem: Problem, initial: Plan) -> None:
        self.planner = planner
        self.problem = problem
        self.replans = 0
        self.expanded = initial.stats.expanded
        #: Every plan made after the initial one (replans), for the result and the plot.
        self.plans: list[Plan] = []

    @abstractmethod
    def next_waypoint(self, position: Point) -> Point | None:
        """The next point to drive to from `position`, or None when the goal has been reached.

        Raises a PlanningFailed subclass when it cannot continue (dead end, no path).
        """

    def remaining_path(self) -> np.ndarray | None:
        """The planned path from the waypoint last returned to the goal, (K, 2), when known.

        Path-tracking controllers look ahead along it; None (the default) when the session
        only knows the next waypoint (e.g. online A*).
        """
        return None


class PathSession(PlanSession):
    """Follow a planned path; replan from the robot's position when it has been displaced."""

    def __init__(self, planner: Replanner, problem: Problem, initial: Plan,
                 tolerance: float | None = None) -> None:
        super().__init__(planner, problem, initial)
        self.path = initial.path
        self.index = 1
        self.tolerance = tolerance if tolerance is not None else problem.world.default_resolution / 2

    def displaced(self, position: Point, expected: Point) -> bool:
        """Whether the robot is not where the last waypoint was (so the plan is stale)."""
        return math.dist(tuple(position)[:2], tuple(expected)[:2]) > self.tolerance  # SE(2) rows: x, y

    def next_waypoint(self, position: Point) -> Point | None:
        if self.index >= len(self.path):
            return None
        if self.displaced(position, tuple(self.path[self.index - 1])):
            self.replan(position)
            if self.index >= len(self.path):
                return None
        waypoint = tuple(float(c) for c in self.path[self.index])
        self.index += 1
        return waypoint  # type: ignore[return-value]

    def remaining_path(self) -> np.ndarray | None:
        if not 0 < self.index <= len(self.path):
            return None
        return self.path[self.index - 1:]

    def replan(self, position: Point) -> None:
        problem = replace(self.problem, start=Pose.of(position),
                          seed=self.problem.seed + self.replans + 1)
        plan = self.planner.plan_problem(problem)
        self.replans += 1
        self.plans.append(plan)
        self.expanded += plan.stats.expanded
        if plan.status is PlanStatus.INVALID_START:
            # The robot was displaced somewhere unplannable: the run fails, the input was fine.
            raise errors.NoPathFound(f"cannot replan from the robot's position: {plan.message}")
        plan.raise_for_status()
        self.path = plan.path
        self.index = 1
