"""A navfw Problem as an OMPL query (space, SpaceInformation, ProblemDefinition) and its budget."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from navfw.ompl import spaces
from navfw.ompl.callbacks import (CompiledTerrain, Counters,
                                           curve_motion_validator_class, motion_validator_class,
                                           pose_validity_checker, terrain_objective_class,
                                           validity_checker)
from navfw.ompl.curve_check import CurveCheck
from navfw.ompl.discovery import modules
from navfw.types import Problem
from navfw.compile_clock import planning_clock


@dataclass
class OmplQuery:
    """A navfw Problem expressed in OMPL: the space over the world's bounds, checkers, objective."""

    si: Any
    pdef: Any
    objective: Any
    counters: Counters
    motion_check: str          # "world" (exact), "discretised" (OMPL) or "poses" (SE(2), navfw)
    objective_name: str        # "path_length" or "terrain_integral"
    choice: spaces.SpaceChoice = spaces.SpaceChoice()
    #: The largest motion-check step in metres (oriented spaces: the path readout step too).
    check_step: float = 0.0
    #: Python callbacks OMPL holds (kept alive with the query).
    keep: tuple[Any, ...] = ()
    #: Oriented spaces: the curve motion check, whose samples are the plan's rows too.
    curve: CurveCheck | None = None

    def checked_motions(self) -> int:
        """Motion checks made (ours when the world answers them, else OMPL's count)."""
        if self.motion_check in ("world", "poses"):
            return self.counters.motions
        return int(self.si.getCheckedMotionCount())


def build_query(problem: Problem, resolution: float | None,
                choice: spaces.SpaceChoice = spaces.SpaceChoice(),
                start_heading: float | None = None) -> OmplQuery:
    """Space, SpaceInformation and ProblemDefinition for `problem` (after seed_rng).

    `start_heading` stands in for a start pose without a heading (the robot's initial one);
    a start or goal still without one gets every heading of spaces.headings(None).
    """
    if choice.oriented:
        return _oriented_query(problem, resolution, choice, start_heading)
    ob, _, _ = modules()
    world = problem.world
    space = spaces.make_space(choice, world.bounds)
    si = ob.SpaceInformation(space)
    counters = Counters()
    si.setStateValidityChecker(validity_checker(problem, counters, space))
    step = resolution if resolution is not None else world.motion_resolution
    if world.has_exact_motion:
        si.setMotionValidator(motion_validator_class()(si, problem, counters))
        motion_check = "world"
    else:
        si.setStateValidityCheckingResolution(min(1.0, step / space.getMaximumExtent()))
        motion_check = "discretised"
    si.setup()
    pdef = ob.ProblemDefinition(si)
    start, goal = spaces.alloc_state(space), spaces.alloc_state(space)
    start[0], start[1] = problem.start
    goal[0], goal[1] = problem.goal
    pdef.setStartAndGoalStates(start, goal, _goal_tolerance(world))
    if world.has_terrain:
        objective = terrain_objective_class()(si, world, CompiledTerrain.of(world))
        objective_name = "terrain_integral"
    else:
        objective = ob.PathLengthOptimizationObjective(si)
        objective_name = "path_length"
    pdef.setOptimizationObjective(objective)
    return OmplQuery(si, pdef, objective, counters, motion_check, objective_name, choice, step)


def oriented_check_step(problem: Problem, resolution: float | None) -> float:
    """Motion-check step in metres on SE(2): the resolution (planner.resolution, else the
    world's motion_resolution), and at most 1/10 of the footprint's smallest dimension (so a sampled check cannot step over a thin obstacle
    corner by more than a tenth of the robot)."""
    world = problem.world
    step = resolution if resolution is not None else world.motion_resolution
    smallest = float(problem.footprint.smallest_dimension)
    if smallest > 0.0:
        step = min(step, smallest / 10.0)
    return step


def _oriented_query(problem: Problem, resolution: float | None, choice: spaces.SpaceChoice,
                    start_heading: float | None) -> OmplQuery:
    ob, _, _ = modules()
    world = problem.world
    space = spaces.make_space(choice, world.bounds)
    si = ob.SpaceInformation(space)
    counters = Counters()
    read = spaces.reader(choice, space)
    si.setStateValidityChecker(pose_validity_checker(problem, counters, read, space))
    step = oriented_check_step(problem, resolution)
    # OMPL counts the resolution as a fraction of the space's extent, which for SE(2) includes
    # the heading's share; the xy extent is what the step is about.
    b = world.bounds
    xy_extent = ((b.xmax - b.xmin) ** 2 + (b.ymax - b.ymin) ** 2) ** 0.5
    si.setStateValidityCheckingResolution(min(1.0, step / max(space.getMaximumExtent(), xy_extent)))
    # navfw's validator checks the very poses the plan's rows are read at (curve_check)
    curve = CurveCheck(problem, choice.kind, choice.turning_radius, step)
    validator = curve_motion_validator_class()(
        si, curve, world.queries(problem.footprint).pose_free, counters)
    si.setMotionValidator(validator)
    si.setup()
    pdef = ob.ProblemDefinition(si)
    theta0 = problem.start.theta
    if theta0 is None:
        theta0 = start_heading
    for theta in spaces.headings(theta0):
        state = spaces.alloc_state(space)
        spaces.write_state(space, state, problem.start[0], problem.start[1], theta)
        pdef.addStartState(state)
    goal = ob.GoalStates(si)
    for theta in spaces.headings(problem.goal.theta):
        state = spaces.alloc_state(space)
        spaces.write_state(space, state, problem.goal[0], problem.goal[1], theta)
        goal.addState(state)
    goal.setThreshold(_goal_tolerance(world))
    pdef.setGoal(goal)
    objective = ob.PathLengthOptimizationObjective(si)
    pdef.setOptimizationObjective(objective)
    return OmplQuery(si, pdef, objective, counters, "poses", "path_length", choice, step,
                     (validator,), curve)


def _goal_tolerance(world: Any) -> float:
    """How close a state must come to the goal to count (a small fraction of a cell)."""
    return max(1e-9, 1e-3 * world.default_resolution)


class Budget:
    """OMPL's termination condition: a time limit and an optional count of polls.

    Every planner polls its condition once per iteration of its main loop, so a count of
    polls stops it after the same work in every run (time limits do not).
    """

    def __init__(self, time_limit: float, iterations: int | None, counters: Counters) -> None:
        self.deadline = planning_clock() + time_limit
        self.iterations = iterations
        self.counters = counters
        self.calls = 0
        #: Polls answered "go on" (planners poll again after a stop; those are not counted).
        self.iterations_run = 0
        self.stopped_by = "planner"
        #: Called at every poll that lets the planner go on (navfw.ompl.progress.CostCurve).
        self.progress: Any = None

    def __call__(self) -> bool:
        self.calls += 1
        if self.counters.error is not None:
            self.stopped_by = "interrupted" if isinstance(self.counters.error, KeyboardInterrupt) \
                else "error"
            return True
        if self.iterations is not None and self.calls > self.iterations:
            self.stopped_by = "iterations"
            return True
        if planning_clock() >= self.deadline:
            self.stopped_by = "time_limit"
            return True
        self.iterations_run += 1
        if self.progress is not None:
            try:
                self.progress()
            except BaseException as exc:  # noqa: BLE001 - never across the C++ boundary
                self.counters.record(exc)
        return False
