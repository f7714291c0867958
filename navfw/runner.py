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

from navfw import errors, interrupts
from navfw.pipeline import (MODES, Perturb, Pipeline, PluginChoice, RunConfig,  # noqa: F401
                            build, build_smoother, problem_of, thresholds)
from navfw.pose import Pose
from navfw.interfaces import Planner
from navfw.types import FinishedRun, Plan, Problem

import numpy as np
from navfw.results import RunResult, run_status
from navfw.validity import NO_PATH, PathCheck, check_path
from navfw.simulation import (MAX_SNAPSHOTS, Simulation, _target, call_plugin,  # noqa: F401
                              crash_text)

_call_plugin, _crash_text = call_plugin, crash_text     # their navfw 0.2 names


#: Seconds a planner may run past its own `time_limit` before the runner stops it (status
#: timeout): a planner checks its clock only now and then, and may tidy up its answer.
PLAN_GRACE_S = 5.0


def bounded_plan(planner: Planner, problem: Problem) -> Plan:
    """`planner.plan_problem(problem)`, stopped PLAN_GRACE_S after the planner's own
    `time_limit` (when it declares one) with status timeout: a planner that ignores its budget
    does not run until `--timeout`."""
    from navfw.deadline import DeadlinePassed, deadline
    from navfw.types import PlanStatus

    limit = getattr(getattr(planner, "params", None), "time_limit", None)
    if not isinstance(limit, (int, float)) or isinstance(limit, bool) or not limit > 0:
        return planner.plan_problem(problem)
    started = time.perf_counter()
    try:
        with deadline(float(limit) + PLAN_GRACE_S):
            return planner.plan_problem(problem)
    except DeadlinePassed:
        plan = Plan(PlanStatus.TIMEOUT, message=(
            f"{planner.label()} ignored its time_limit of {limit:g} s: stopped after "
            f"{limit:g} + {PLAN_GRACE_S:g} s grace"))
        plan.stats.time_s = time.perf_counter() - started
        return plan


def run(config: RunConfig) -> RunResult:
    """Build the pipeline from `config` and run it."""
    return run_pipeline(build(config))


def run_pipeline(p: Pipeline) -> RunResult:
    """Plan, and unless the mode is `plan`, drive the robot; never raises for a failed run.

    The planner's `warm_up(world)` and `warm_up_problem(problem)` run first, outside the timed
    plan (compiled kernels load and SE(2) footprint masks are built there, as the bench's parent
    does before forking its runs), so the plan's time is the search's in run and bench alike.
    """
    wall = time.perf_counter()
    problem = call_plugin(p.robot, lambda: problem_of(p)) if p.robot is not None else problem_of(p)
    call_plugin(p.planner, lambda: p.planner.warm_up(p.world))
    call_plugin(p.planner, lambda: p.planner.warm_up_problem(problem))   # as the bench's parent
    interrupts.raise_if_pending()      # a Ctrl-C that loading a compiled kernel swallowed
    plan = call_plugin(p.planner, lambda: bounded_plan(p.planner, problem))
    interrupts.raise_if_pending()
    raw_plan = plan
    outcome = None
    if p.smoother is not None:
        from navfw.smoothing.apply import smooth_plan
        plan, outcome = smooth_plan(p.smoother, plan, problem, p.turning_radius)
    result = RunResult(inputs=p.inputs(), plan=plan,
                       world_drawing=call_plugin(p.world, p.world.drawing),
                       footprint=problem.footprint.describe())
    if outcome is not None:
        result.smoothing = outcome.as_dict()
    record_check(result, plan_check(p, problem, plan))     # the plan as returned (smoothed)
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
    record_metrics(result, p, problem, raw_plan if outcome is not None and outcome.applied else None)
    result.wall_time_s = time.perf_counter() - wall
    return result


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


def finished_run(result: RunResult, p: Pipeline, problem: Problem, plan: Plan | None = None) -> FinishedRun:
    """What metrics read of a finished run (`plan`: another plan than the result's, e.g. the
    raw plan a smoother replaced)."""
    plan = plan or result.plan
    driven = result.trajectory if p.mode != "plan" and len(result.trajectory) else None
    return FinishedRun(world=p.world, path=np.asarray(plan.path, dtype=float), plan=plan,
                       footprint=problem.footprint, plans=[plan, *result.replan_plans],
                       trajectory=driven, goal=Pose.of(p.goal), turning_radius=p.turning_radius)


def record_metrics(result: RunResult, p: Pipeline, problem: Problem, raw_plan: Plan | None) -> None:
    """Every installed metric of the run into `result.metrics` (and of the planner's own path
    into `result.raw_metrics` when a smoother replaced it); tracking_error from them."""
    from navfw.pathmetrics.compute import compute_metrics

    params = p.config.metric_params
    result.metrics = compute_metrics(finished_run(result, p, problem), params)
    if raw_plan is not None:
        raw = compute_metrics(finished_run(result, p, problem, raw_plan), params)
        result.raw_metrics = {k: v for k, v in raw.items() if k not in _DRIVE_METRICS}
    mean, peak = result.metrics.get("tracking_error_mean"), result.metrics.get("tracking_error_max")
    driven = p.mode != "plan" and len(result.trajectory) > 0 and result.plan.solved
    result.tracking_error = {"mean": mean, "max": peak} if driven else None   # null: overflowed


#: Metrics of the drive, not of a path (a raw path that was never driven has none).
_DRIVE_METRICS = ("tracking_error_mean", "tracking_error_max")
