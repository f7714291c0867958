"""What one benchmark run does: warm a process for a task, then run the task into a RunRecord.

The supervision of runs (one forked child per run, killed at its limit) is navfw.bench.supervise;
the executors that schedule them (local processes, Dask) are navfw.bench.executors. This
module only runs a task in the current process.
"""

from __future__ import annotations

import json
import time
from typing import Any

import numpy as np

from navfw import registry
from navfw.footprint import Disc
from navfw.kinds import DEFAULT_PLUGINS
from navfw.pose import Pose
from navfw.bench.record import RunRecord, comparable, identity  # noqa: F401  (re-exported)

_WORLDS: dict[str, Any] = {}
_WARMED: set[str] = set()


def cached_world(name: str, params: dict[str, Any]) -> Any:
    """The world `name` with `params`, built once per process (children inherit it)."""
    key = name + json.dumps(params, sort_keys=True, default=str)
    world = _WORLDS.get(key)
    if world is None:
        world = registry.create("world", name, **params)
        _WORLDS[key] = world
    return world


def prepare(task: dict[str, Any]) -> None:
    """Warm the process for a task: load its plugin classes, build its world and grids, and let
    its planner load what it needs once (`Planner.warm_up(world)`, e.g. compiled kernels), so
    the forked children inherit all of it instead of paying for it in every run."""
    world = cached_world(task["world"]["name"], task["world"]["params"])
    world.occupancy(None, Disc(0.0))
    world.occupancy(None, Disc(float(task.get("radius") or 0.0)))
    p = task["planner"]
    cls = registry.load("planner", p["name"])
    key = p["name"] + json.dumps(p["params"], sort_keys=True, default=str) + str(id(world))
    if key not in _WARMED:
        _WARMED.add(key)
        warm_up(cls, p["params"], world)
    # The world's compiled pose and motion queries for the task's footprints (endpoint checks
    # ask them in every run; a car's on a parking scene took 0.9 s to build), its clearance
    # query (the clearance metrics'), and for planners with warm_up_problem their grids and
    # masks: cached on the world, built or loaded once here, not in every forked run (as the
    # world's occupancy grids are)
    from navfw.runner import build, problem_of
    shape = key + json.dumps([task.get("robot") or task.get("plan_robot"), task.get("radius"),
                              task["query"]], sort_keys=True, default=str)
    if shape not in _WARMED:
        _WARMED.add(shape)
        try:
            pipeline = build(task_config(task), world=world)
            problem = problem_of(pipeline)
            for footprint in dict.fromkeys((problem.footprint, problem.planar_footprint)):
                world.queries(footprint)
            start = problem.start
            world.clearances(np.array([[start[0], start[1], start.theta or 0.0]]), problem.footprint)
            if hasattr(cls, "warm_up_problem"):
                pipeline.planner.warm_up_problem(problem)
        except Exception:   # noqa: BLE001  the run itself reports the same error, as its record
            pass
    if task.get("robot"):
        registry.load("robot", task["robot"]["name"])
        registry.load("controller", task["controller"]["name"])
        registry.load("estimator", DEFAULT_PLUGINS["estimator"])
    import navfw.bench.metrics  # noqa: F401  (imported once here, not in every child)
    import navfw.runner  # noqa: F401


def warm_up(cls: type, params: dict[str, Any], world: Any) -> None:
    """Call the planner's warm_up(world) (a Planner method: grid planners load their compiled
    kernels there; constructing a planner creates no OMPL object, so OMPL's seed still applies
    in every child)."""
    compiled_grid_cores()
    cls(**params).warm_up(world)


def task_config(task: dict[str, Any]) -> Any:
    """The RunConfig of a task: what `navfw run` would be given for the same run (the robot, for
    its footprint and kinematics, in every mode; a plan-only run without one plans for the
    experiment's disc)."""
    from navfw.runner import PluginChoice, RunConfig

    p, q = task["planner"], task["query"]
    robot = task.get("robot") or task.get("plan_robot")
    controller = task.get("controller")
    drives = task["mode"] != "plan"
    smoother = p.get("smoother")
    return RunConfig(world=PluginChoice(task["world"]["name"], task["world"]["params"]),
                     planner=PluginChoice(p["name"], p["params"]),
                     smoother=None if smoother is None else PluginChoice(smoother["name"], smoother["params"]),
                     metric_params=dict(task.get("metrics") or {}),
                     robot=None if robot is None else PluginChoice(robot["name"], robot["params"]),
                     controller=PluginChoice(controller["name"], controller["params"]) if drives else None,
                     estimator=PluginChoice(DEFAULT_PLUGINS["estimator"]) if drives else None,
                     start=Pose.of(q["start"]), goal=Pose.of(q["goal"]),   # [x, y(, theta)]
                     mode=task["mode"], seed=int(task["seed"]),
                     radius=0.0 if robot is not None else float(task.get("radius") or 0.0))


def compiled_grid_cores() -> None:
    """A bench times the compiled grid planners, never their readable Python references (which
    `navfw run` picks on small grids to skip loading numba): NAVFW_GRID_CORE=compiled for this
    process and its children, unless the user asked for python explicitly."""
    from navfw.grid import core_choice

    if core_choice.mode() == "auto":
        core_choice.set_mode("compiled")


def run_task(task: dict[str, Any]) -> RunRecord:
    """Run one task in this process and return its record (no isolation: call it in a child).

    Every mode runs through the runner's own build() and run_pipeline(), as `navfw run` does:
    validation, robot-aware planners, the robot's footprint (navfw.pipeline.problem_of), the
    entry's smoother, every metric, and the plan's validity for the true footprint."""
    from navfw.bench import metrics
    from navfw.runner import build, run_pipeline

    compiled_grid_cores()
    world = cached_world(task["world"]["name"], task["world"]["params"])
    robot = task.get("robot") or task.get("plan_robot")
    pipeline = build(task_config(task), world=world)
    pipeline.planner.warm_up(world)      # outside the timed run (a no-op after the parent's warm-up)
    started = time.perf_counter()
    drive: dict[str, Any] | None = None
    result = run_pipeline(pipeline)
    plan = result.plan
    values, raw_values, smoothing = result.metrics, result.raw_metrics, result.smoothing
    if smoothing is not None and task["mode"] == "plan":
        smoothing = {k: v for k, v in smoothing.items() if k != "raw_path"}
    if task["mode"] == "plan":
        status = plan.status.value
        message = plan.message
        plans = [plan]
    else:
        status = plan.status.value if not plan.solved else result.status
        message = result.message or plan.message
        plans = [plan] + list(result.replan_plans)
        drive = {
            "run_status": result.status,
            "reached": result.status == "reached",
            "distance_driven": result.distance_driven,
            "sim_time": float(result.sim_time),
            "collisions": 1 if result.collision else 0,
            "collision": result.collision,
            "replans": result.replans,
            "goal_error": result.goal_error,
            "final_heading": result.final_heading,
            "final_heading_error": result.heading_error,
        }
    wall = time.perf_counter() - started
    path, solved, stats = plan.path, plan.solved, plan.stats
    clearance = metrics.clearance_pair(world, path) if solved else (None, None)
    record = RunRecord(
        status=status, solved=bool(solved), message=message,
        time_s=float(stats.time_s), wall_s=wall,
        path_length=values.get("length", metrics.path_length(path)) if solved else None,
        path_cost=values.get("cost", metrics.terrain_path_cost(world, path)) if solved else None,
        planner_cost=float(plan.cost) if solved and plan.cost != float("inf") else None,
        smoothness=metrics.smoothness(path) if solved else None,
        clearance=clearance[0], clearance_min=clearance[1],
        waypoints=int(len(path)),
        expanded=int(sum(pl.stats.expanded for pl in plans)),
        graph_states=int(stats.graph_states), iterations=int(stats.iterations),
        collision_checks=int(stats.collision_checks), motion_checks=int(stats.motion_checks),
        path=[[float(v) for v in row] for row in path] if len(path) else [],   # [x, y(, theta)]
        stopped_by=stopped_by(plan), drive=drive,
        valid=result.plan_valid, invalid_at=result.plan_collision,
        metrics=values, raw_metrics=raw_values, smoothing=smoothing,
        cost_curve=[[float(t), float(c)] for t, c in stats.cost_curve])
    start, goal = pipeline.start, pipeline.goal
    if robot or start.theta is not None or goal.theta is not None:
        record.set_kinematics(**kinematic_fields(robot, path if solved else [], goal))
    return record


def kinematic_fields(robot: dict[str, Any] | None, path: Any, goal: Any) -> dict[str, Any]:
    """A record's kinematic fields: the robot's turning radius, the path's maximum curvature,
    whether it respects the radius, its direction changes and the plan's final heading error."""
    from navfw.bench import kinematics

    turning_radius = 0.0
    if robot:
        turning_radius = float(registry.create("robot", robot["name"], **robot["params"]).turning_radius)
    fields = {"turning_radius": turning_radius, **kinematics.path_metrics(path, turning_radius)}
    end = kinematics.as_path(path)
    fields["plan_heading_error"] = (kinematics.heading_error(end[-1, 2], getattr(goal, "theta", None))
                                    if len(end) and end.shape[1] == 3 else None)
    return fields


def stopped_by(plan: Any) -> str | None:
    """The budget the planner says ended its search (OMPL planners report it), if any."""
    value = getattr(plan, "stopped_by", None) or getattr(plan.stats, "stopped_by", None)
    if value is None:
        value = (plan.stats.extra or {}).get("stopped_by")
    return None if value is None else str(value)
