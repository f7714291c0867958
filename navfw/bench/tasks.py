"""Expand an experiment into tasks: one JSON-able dict per (world, query, planner, seed) run.

A task holds everything that determines its run, and its id is a hash of exactly that, so the
id is stable across processes, machines and orderings (what --resume keys on).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Any

from navfw import registry
from navfw.bench import queries as queries_mod
from navfw.bench.config import Experiment
from navfw.errors import BadInput
from navfw.kinds import DEFAULT_PLUGINS
from navfw.params import as_dict, build
from navfw.pose import Pose


@dataclass
class Plan:
    """The expanded experiment: the tasks in run order, and the queries of each world label."""

    tasks: list[dict[str, Any]]
    queries: dict[str, list[queries_mod.Query]]


def expand(exp: Experiment) -> Plan:
    """Every task of the experiment, after checking every plugin name and parameter."""
    from navfw.bench.execute import cached_world

    planners = []
    for spec in exp.planners:
        cls = registry.load("planner", spec.name)
        params = dict(spec.params)
        declared = {s.name for s in cls.param_specs()}
        if "time_limit" in declared and "time_limit" not in params:
            params["time_limit"] = exp.budget.planner_time
        # Validate names and values now, not in a child.
        values = as_dict(build(cls.Params, params, owner=cls.label()))
        # The planner's own checks too (e.g. OMPL's PRM family has no iteration budget): a bad
        # combination is one error before the first run, not a crash record in every run.
        # Constructing a planner creates no OMPL object (OMPL planners only look their class
        # up), so OMPL's seed still takes effect in every forked run.
        cls(**values)
        values = with_turning_radius(values, declared, exp.robot)
        entry = {"label": spec.label, "name": spec.name, "params": values}
        if spec.smoother is not None:
            entry["smoother"] = checked_smoother(spec.smoother, spec.label)
        planners.append(entry)
    metric_params = {}
    for metric, values in exp.metric_params.items():     # unknown names and values: one line now
        cls = registry.load("metric", metric)
        metric_params[metric] = as_dict(build(cls.Params, dict(values), owner=f"metrics.{metric}: {cls.label()}"))
    for kind, choice in (("robot", exp.robot), ("controller", exp.controller)):
        if choice is not None:
            plugin = registry.load(kind, choice["name"])
            build(plugin.Params, choice["params"], owner=plugin.label())
    if exp.mode != "plan" and exp.robot is None:
        robot = {"name": DEFAULT_PLUGINS["robot"], "params": {}}
    else:
        robot = exp.robot
    radius = exp.radius if exp.radius is not None else 0.0
    # Random pairs must be free for what is planned: the robot's footprint at any heading.
    pair_radius = radius if robot is None else float(
        registry.create("robot", robot["name"], **robot["params"]).footprint.bounding_radius)
    per_world: dict[str, list[queries_mod.Query]] = {}
    world_entries = []
    for w in exp.worlds:
        cls = registry.load("world", w.name)
        base_world = cached_world(w.name, w.params)
        _ = base_world.bounds                 # build it now: a bad parameter or file fails here
        found: list[queries_mod.Query] = []
        for spec in w.queries:
            found += queries_mod.expand(spec, cls, base_world, pair_radius)
        seen: set[str] = set()
        for q in found:
            if q.name in seen:
                raise BadInput(f"world {w.label!r}: two queries are named {q.name!r}")
            seen.add(q.name)
        per_world[w.label] = found
        for q in found:
            params = {**q.world_params, **w.params}
            world_entries.append(({"label": w.label, "name": w.name, "params": params}, q))
    from navfw.bench.config import MAX_RUNS

    total = len(exp.seeds) * len(world_entries) * len(planners)
    if total > MAX_RUNS:
        raise BadInput(f"the experiment has {total} runs ({len(exp.seeds)} seeds x "
                       f"{len(world_entries)} queries x {len(planners)} planners): at most "
                       f"{MAX_RUNS} in one experiment; split it (see docs/reliability.md)")
    tasks = []
    for seed in exp.seeds:
        for world, q in world_entries:
            for planner in planners:
                task = {
                    "world": world,
                    "query": {"name": q.name, "case": q.case, "start": Pose.of(q.start).as_list(),
                              "goal": Pose.of(q.goal).as_list(), "optimal": q.optimal},
                    "planner": planner,
                    "seed": int(seed),
                    "mode": exp.mode,
                    "robot": robot if exp.mode != "plan" else None,
                    "controller": exp.controller if exp.mode != "plan" else None,
                    "radius": radius,
                }
                if exp.mode == "plan" and exp.robot is not None:   # kinematic metrics need it
                    task["plan_robot"] = exp.robot
                if metric_params:
                    task["metrics"] = metric_params
                task["id"] = run_id(task)
                task["budget"] = {"run_timeout": exp.budget.run_timeout,
                                  "memory_mb": exp.budget.memory_mb}
                tasks.append(task)
    return Plan(tasks, per_world)


def checked_smoother(choice: dict[str, Any], label: str) -> dict[str, Any]:
    """A [[planners]] entry's smoother with its parameters validated (defaults filled in)."""
    cls = registry.load("smoother", choice["name"])
    values = as_dict(build(cls.Params, dict(choice["params"]), owner=f"planners {label!r}: {cls.label()}"))
    return {"name": choice["name"], "params": values}


def with_turning_radius(values: dict[str, Any], declared: set[str],
                        robot: dict[str, Any] | None) -> dict[str, Any]:
    """A planner's parameters with `turning_radius` taken from the robot when the planner
    declares one and leaves it at 0 (= "the robot's")."""
    if robot is None or "turning_radius" not in declared or values.get("turning_radius"):
        return values
    radius = float(registry.create("robot", robot["name"], **robot["params"]).turning_radius)
    return {**values, "turning_radius": radius} if radius > 0 else values


def run_id(task: dict[str, Any]) -> str:
    """A stable id from what determines the run (budget and id excluded)."""
    key = {k: v for k, v in task.items() if k not in ("id", "budget")}
    text = json.dumps(key, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]
