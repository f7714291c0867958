"""What one benchmark run does: warm a process for a task, then run the task into a RunRecord.

The supervision of runs (one forked child per run, killed at its limit) is navfw.bench.supervise;
the executors that schedule them (local processes, Dask) are navfw.bench.executors. This
module only runs a task in the current process.
"""

from __future__ import annotations

import json
import time
from typing import Any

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


def compiled_grid_cores() -> None:
    """A bench times the compiled grid planners, never their readable Python references (which
    `navfw run` picks on small grids to skip loading numba): NAVFW_GRID_CORE=compiled for this
    process and its children, unless the user asked for python explicitly."""
    from navfw.grid import core_choice

    if core_choice.mode() == "auto":
        core_choice.set_mode("compiled")


def run_task(task: dict[str, Any]) -> RunRecord:
    """Run one task in this process and return its record (no isolation: call it in a child)."""
    from navfw.bench import metrics
    from navfw.runner import PluginChoice, RunConfig, build, run_pipeline
    from navfw.types import Problem

    compiled_grid_cores()
    world = cached_world(task["world"]["name"], task["world"]["params"])
    p = task["planner"]
    q = task["query"]
    start, goal = Pose.of(q["start"]), Pose.of(q["goal"])   # [x, y] or [x, y, theta]
    pipeline = None
    if task["mode"] == "plan":
        planner = registry.create("planner", p["name"], **p["params"])
        plan_robot = task.get("plan_robot")
        if plan_robot and hasattr(planner, "use_robot"):
            # As `navfw run --mode plan` does (runner.build): a kinematic planner plans for the
            # robot its record is judged against (a control planner without it planned for its
            # default unicycle: max curvature 41.9 against the bicycle's 3.42 in `navfw compare`).
            planner.use_robot(registry.create("robot", plan_robot["name"], **plan_robot["params"]))
    else:
        # The same build() as `navfw run` (validation, robot-aware planners), on this process's
        # cached world; the query is the task's explicit start and goal.
        r, c = task["robot"], task["controller"]
        smoother = p.get("smoother")
        config = RunConfig(world=PluginChoice(task["world"]["name"], task["world"]["params"]),
                           planner=PluginChoice(p["name"], p["params"]),
                           smoother=None if smoother is None else PluginChoice(smoother["name"], smoother["params"]),
                           metric_params=dict(task.get("metrics") or {}),
                           robot=PluginChoice(r["name"], r["params"]),
                           controller=PluginChoice(c["name"], c["params"]),
                           estimator=PluginChoice(DEFAULT_PLUGINS["estimator"]),
                           start=start, goal=goal, mode=task["mode"], seed=int(task["seed"]))
        pipeline = build(config, world=world)
        planner = pipeline.planner
    planner.warm_up(world)      # outside the timed run (a no-op after the parent's warm-up)
    started = time.perf_counter()
    drive: dict[str, Any] | None = None
    if pipeline is None:
        problem = Problem(world, start, goal, float(task.get("radius") or 0.0), int(task["seed"]))
        plan = planner.plan_problem(problem)
        values, raw_values, smoothing, plan = plan_metrics(task, world, problem, plan, planner)
        status = plan.status.value
        message = plan.message
        plans = [plan]
    else:
        result = run_pipeline(pipeline)
        plan = result.plan
        values, raw_values, smoothing = result.metrics, result.raw_metrics, result.smoothing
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
    record = RunRecord(
        status=status, solved=bool(solved), message=message,
        time_s=float(stats.time_s), wall_s=wall,
        path_length=values.get("length", metrics.path_length(path)) if solved else None,
        path_cost=values.get("cost", metrics.terrain_path_cost(world, path)) if solved else None,
        planner_cost=float(plan.cost) if solved and plan.cost != float("inf") else None,
        smoothness=metrics.smoothness(path) if solved else None,
        clearance=metrics.clearance(world, path) if solved else None,
        clearance_min=metrics.clearance_min(world, path) if solved else None,
        waypoints=int(len(path)),
        expanded=int(sum(pl.stats.expanded for pl in plans)),
        graph_states=int(stats.graph_states), iterations=int(stats.iterations),
        collision_checks=int(stats.collision_checks), motion_checks=int(stats.motion_checks),
        path=[[float(v) for v in row] for row in path] if len(path) else [],   # [x, y(, theta)]
        stopped_by=stopped_by(plan), drive=drive,
        metrics=values, raw_metrics=raw_values, smoothing=smoothing,
        cost_curve=[[float(t), float(c)] for t, c in stats.cost_curve])
    kinematic_robot = task.get("robot") or task.get("plan_robot")
    if kinematic_robot or start.theta is not None or goal.theta is not None:
        record.set_kinematics(**kinematic_fields(kinematic_robot, path if solved else [], goal))
    return record


def plan_metrics(task: dict[str, Any], world: Any, problem: Any, plan: Any, planner: Any) -> tuple:
    """A plan-mode run's (metrics, raw metrics or None, smoothing or None, plan used): the
    entry's smoother applied as `navfw run --smoother` applies it, then every metric."""
    from navfw.pathmetrics.compute import compute_metrics
    from navfw.runner import PluginChoice, build_smoother
    from navfw.types import FinishedRun

    robot = task.get("plan_robot")
    turning = float(getattr(planner.params, "turning_radius", 0.0) or 0.0)
    if turning <= 0.0 and robot:
        turning = float(registry.create("robot", robot["name"], **robot["params"]).turning_radius)
    raw_plan, smoothing = plan, None
    choice = task["planner"].get("smoother")
    if choice is not None:
        from navfw.smoothing.apply import smooth_plan
        smoother = build_smoother(PluginChoice(choice["name"], choice["params"]), turning)
        plan, outcome = smooth_plan(smoother, plan, problem, turning)
        smoothing = outcome.as_dict()
        del smoothing["raw_path"]

    def measure(which: Any) -> dict[str, Any]:
        return compute_metrics(FinishedRun(world=world, path=which.path, plan=which,
                                           footprint=problem.footprint, plans=[which],
                                           goal=problem.goal, turning_radius=turning),
                               task.get("metrics"))
    values = measure(plan)
    raw = measure(raw_plan) if smoothing is not None and smoothing["applied"] else None
    return values, raw, smoothing, plan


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
