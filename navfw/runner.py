"""The runner: wires a world, planner, robot, controller and estimator, and simulates.

Modes:
    plan        plan only
    follow      plan the whole path, then drive its waypoints in turn
    interleave  the homework's simultaneous planning and moving: the planner's session gives
                the next waypoint from the robot's actual position each time one is reached

Configuration and building live in navfw.pipeline (RunConfig, PluginChoice, build), the drive
in navfw.simulation (Simulation); their names stay importable from here, as in navfw 0.2.
"""

from __future__ import annotations

import time

from navfw import errors
from navfw.pipeline import (MODES, Perturb, Pipeline, PluginChoice, RunConfig,  # noqa: F401
                            build, problem_of, thresholds)
from navfw.results import RunResult, run_status
from navfw.types import Plan, Problem
from navfw.validity import NO_PATH, PathCheck, check_path
from navfw.simulation import (MAX_SNAPSHOTS, Simulation, _target, call_plugin,  # noqa: F401
                              crash_text)

_call_plugin, _crash_text = call_plugin, crash_text     # their navfw 0.2 names


def run(config: RunConfig) -> RunResult:
    """Build the pipeline from `config` and run it."""
    return run_pipeline(build(config))


def plan_pipeline(p: Pipeline) -> tuple[Problem, Plan]:
    """The planning half of a run: the problem for the run's footprint (problem_of), the
    planner's `warm_up(world)` outside the timed plan (compiled kernels load there, so the
    plan's time is the search's), then the plan. Bench, compare and suites plan through here."""
    problem = call_plugin(p.robot, lambda: problem_of(p)) if p.robot is not None else problem_of(p)
    call_plugin(p.planner, lambda: p.planner.warm_up(p.world))
    plan = call_plugin(p.planner, lambda: p.planner.plan_problem(problem))
    return problem, plan


def plan_check(p: Pipeline, problem: Problem, plan: Plan) -> PathCheck:
    """Whether the plan's path is valid for the run's true footprint (navfw.validity), by the
    world's own trajectory check; PathCheck(None) when the plan has no path."""
    if not plan.solved or plan.path is None or len(plan.path) == 0:
        return NO_PATH
    return call_plugin(p.world, lambda: check_path(p.world, plan.path, problem.footprint))


def record_check(result: RunResult, check: PathCheck) -> None:
    """Put a plan's PathCheck into the result (plan_valid, plan_collision)."""
    result.plan_valid = check.valid
    result.plan_collision = (None if check.valid is not False else
                             {"waypoint": check.first_waypoint, "obstacle": check.obstacle})


def run_pipeline(p: Pipeline) -> RunResult:
    """Plan, and unless the mode is `plan`, drive the robot; never raises for a failed run."""
    wall = time.perf_counter()
    problem, plan = plan_pipeline(p)
    result = RunResult(inputs=p.inputs(), plan=plan,
                       world_drawing=call_plugin(p.world, p.world.drawing),
                       footprint=problem.footprint.describe())
    record_check(result, plan_check(p, problem, plan))
    if not plan.solved or p.mode == "plan":
        result.status = run_status(plan.status, p.mode)
        result.message = plan.message
    else:
        try:
            Simulation(p, problem, plan, result).drive()
        except errors.NavfwError:
            raise
        except Exception as exc:   # a robot, controller, estimator or world bug: name it
            raise errors.PluginCrashed(crash_text(exc, p.controller)) from exc
    result.wall_time_s = time.perf_counter() - wall
    return result
