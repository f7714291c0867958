"""A navfw Problem as an OMPL query (space, SpaceInformation, ProblemDefinition) and its budget."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from navfw.planners.ompl.callbacks import (Counters, motion_validator_class,
                                           terrain_objective_class, validity_checker)
from navfw.planners.ompl.discovery import modules
from navfw.types import Problem


@dataclass
class OmplQuery:
    """A navfw Problem expressed in OMPL: R^2 over the world's bounds, checkers, objective."""

    si: Any
    pdef: Any
    objective: Any
    counters: Counters
    motion_check: str          # "world" or "discretised"
    objective_name: str        # "path_length" or "terrain_integral"

    def checked_motions(self) -> int:
        """Motion checks made (ours when the world answers them, else OMPL's count)."""
        if self.motion_check == "world":
            return self.counters.motions
        return int(self.si.getCheckedMotionCount())


def build_query(problem: Problem, resolution: float | None) -> OmplQuery:
    """Space, SpaceInformation and ProblemDefinition for `problem` (after seed_rng)."""
    ob, _, _ = modules()
    world = problem.world
    b = world.bounds
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, b.xmin)
    bounds.setHigh(0, b.xmax)
    bounds.setLow(1, b.ymin)
    bounds.setHigh(1, b.ymax)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    counters = Counters()
    si.setStateValidityChecker(validity_checker(problem, counters))
    if world.has_motion_query:
        si.setMotionValidator(motion_validator_class()(si, problem, counters))
        motion_check = "world"
    else:
        step = resolution if resolution is not None else world.default_resolution / 2
        si.setStateValidityCheckingResolution(min(1.0, step / space.getMaximumExtent()))
        motion_check = "discretised"
    si.setup()
    pdef = ob.ProblemDefinition(si)
    start, goal = space.allocState(), space.allocState()
    start[0], start[1] = problem.start
    goal[0], goal[1] = problem.goal
    pdef.setStartAndGoalStates(start, goal, _goal_tolerance(world))
    if world.has_terrain:
        step = world.default_resolution / 2
        objective = terrain_objective_class()(si, world.terrain_cost, step,
                                               getattr(world, "terrain_costs", None))
        objective_name = "terrain_integral"
    else:
        objective = ob.PathLengthOptimizationObjective(si)
        objective_name = "path_length"
    pdef.setOptimizationObjective(objective)
    return OmplQuery(si, pdef, objective, counters, motion_check, objective_name)


def _goal_tolerance(world: Any) -> float:
    """How close a state must come to the goal to count (a small fraction of a cell)."""
    return max(1e-9, 1e-3 * world.default_resolution)


class Budget:
    """OMPL's termination condition: a time limit and an optional count of polls.

    Every planner polls its condition once per iteration of its main loop, so a count of
    polls stops it after the same work in every run (time limits do not).
    """

    def __init__(self, time_limit: float, iterations: int | None, counters: Counters) -> None:
        self.deadline = time.perf_counter() + time_limit
        self.iterations = iterations
        self.counters = counters
        self.calls = 0
        #: Polls answered "go on" (planners poll again after a stop; those are not counted).
        self.iterations_run = 0
        self.stopped_by = "planner"

    def __call__(self) -> bool:
        self.calls += 1
        if self.counters.error is not None:
            self.stopped_by = "error"
            return True
        if self.iterations is not None and self.calls > self.iterations:
            self.stopped_by = "iterations"
            return True
        if time.perf_counter() >= self.deadline:
            self.stopped_by = "time_limit"
            return True
        self.iterations_run += 1
        return False
