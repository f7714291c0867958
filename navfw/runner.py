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
from navfw.simulation import (MAX_SNAPSHOTS, Simulation, _target, call_plugin,  # noqa: F401
                              crash_text)

_call_plugin, _crash_text = call_plugin, crash_text     # their navfw 0.2 names


def run(config: RunConfig) -> RunResult:
    """Build the pipeline from `config` and run it."""
    return run_pipeline(build(config))


def run_pipeline(p: Pipeline) -> RunResult:
    """Plan, and unless the mode is `plan`, drive the robot; never raises for a failed run.

    The planner's `warm_up(world)` runs first, outside the timed plan (compiled kernels load
    there, so the plan's time is the search's).
    """
    wall = time.perf_counter()
    problem = call_plugin(p.robot, lambda: problem_of(p)) if p.robot is not None else problem_of(p)
    call_plugin(p.planner, lambda: p.planner.warm_up(p.world))
    plan = call_plugin(p.planner, lambda: p.planner.plan_problem(problem))
    result = RunResult(inputs=p.inputs(), plan=plan,
                       world_drawing=call_plugin(p.world, p.world.drawing),
                       footprint=problem.footprint.describe())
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
