"""Planner checks on the kit's worlds: paths that start at the start, end at the goal and are
free under the world's own motion query; costs that match the path; statuses for invalid and
unreachable queries; the same path for the same seed, in this process and in two fresh ones."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw.footprint import Disc
from navfw.pose import Pose
from navfw.testing.fresh import check_fresh_processes
from navfw.testing.runner import Checks, close, fmt, require
from navfw.testing.worlds import INVALID, SOLVABLE, UNREACHABLE, Query, kit_world
from navfw.types import Plan, PlanStatus

#: Endpoint tolerance in metres (kit starts and goals lie on grid-cell centres).
ENDPOINT_TOL = 1e-6


def check_planner(checks: Checks, planner: Any) -> None:
    for query in SOLVABLE:
        checks.run(f"solves {query.title}", lambda q=query: _solves(planner, q), f"solves-{query.slug}")
    checks.run(f"reports {UNREACHABLE.title} as unsolved", lambda: _unreachable(planner),
               f"unsolved-{UNREACHABLE.slug}")
    for query in INVALID:
        checks.run(f"reports {query.expect} for {query.title}", lambda q=query: _invalid(planner, q),
                   f"refuses-{query.slug}")
    checks.run("start equal to goal is the one-point plan", lambda: _stay_put(planner), "start-is-goal")
    checks.run("same seed, same plan", lambda: _deterministic(planner), "same-seed-same-plan")
    checks.run("same seed, same plans in two fresh processes",
               lambda: check_fresh_processes(type(planner), planner.get_params()),
               "same-plans-fresh-processes")


def plan_for(planner: Any, query: Query, seed: int = 1) -> tuple[Any, Plan]:
    world = kit_world(query.layout)
    plan = planner.plan(world, query.start, query.goal, radius=query.radius, seed=seed,
                        footprint=query.footprint)
    require(isinstance(plan, Plan), f"plan() returned {type(plan).__name__}, not navfw.Plan")
    require(isinstance(plan.status, PlanStatus), f"plan.status is {plan.status!r}, not a PlanStatus")
    return world, plan


def _solves(planner: Any, query: Query) -> str:
    world, plan = plan_for(planner, query)
    require(plan.status is PlanStatus.SOLVED, f"status {plan.status.value}: {plan.message}")
    path = np.asarray(plan.path, dtype=float)
    require(path.ndim == 2 and path.shape[1] in (2, 3) and len(path) >= 2,
            f"path has shape {path.shape}, expected (K >= 2, 2) or (K >= 2, 3) with headings")
    require(bool(np.isfinite(path).all()), "path has non-finite coordinates")
    footprint = query.footprint if query.footprint is not None else Disc(query.radius)
    poses = [Pose(*row) for row in path]
    path = path[:, :2]
    require(math.dist(path[0], query.start) <= ENDPOINT_TOL,
            f"path starts at {fmt(path[0])}, not the start {fmt(query.start)}")
    require(math.dist(path[-1], query.goal) <= ENDPOINT_TOL,
            f"path ends at {fmt(path[-1])}, not the goal {fmt(query.goal)}")
    for i, pose in enumerate(poses):
        hit = world.collision(pose, footprint)
        require(hit is None, f"waypoint {i} {fmt(pose)} collides: {hit}")
    for i in range(len(poses) - 1):
        contact = world.motion_contact(poses[i], poses[i + 1], footprint)
        require(contact is None, f"segment {i} {fmt(poses[i])} -> {fmt(poses[i + 1])} is not free "
                f"under the world's motion query: {contact.obstacle if contact else ''}")
    _check_cost(planner, plan, path)
    return f"{len(path)} waypoints, cost {plan.cost:.4g}"


def _check_cost(planner: Any, plan: Plan, path: np.ndarray) -> None:
    """The reported cost is the path's length (Euclidean, or the grid metric of diagonal_cost)."""
    require(isinstance(plan.cost, (int, float)) and math.isfinite(plan.cost),
            f"a solved plan's cost is {plan.cost!r}, not a finite number")
    steps = np.abs(np.diff(path, axis=0))
    euclidean = float(np.hypot(steps[:, 0], steps[:, 1]).sum())
    candidates = {"the path length": euclidean}
    diagonal = getattr(getattr(planner, "params", None), "diagonal_cost", None)
    if isinstance(diagonal, (int, float)):
        big, small = steps.max(axis=1), steps.min(axis=1)
        candidates[f"the grid length with diagonal_cost {diagonal:g}"] = float(
            (big + (diagonal - 1.0) * small).sum())
    require(any(close(plan.cost, v) for v in candidates.values()),
            f"cost {plan.cost:.6g} matches none of " + ", ".join(
                f"{name} {value:.6g}" for name, value in candidates.items()))


def _unreachable(planner: Any) -> str:
    _, plan = plan_for(planner, UNREACHABLE)
    allowed = (PlanStatus.NO_PATH, PlanStatus.TIMEOUT, PlanStatus.APPROXIMATE, PlanStatus.STUCK)
    require(plan.status in allowed, f"status {plan.status.value} for a goal no path reaches "
            f"(expected no_path, timeout, approximate or stuck): {plan.message}")
    return plan.status.value


def _invalid(planner: Any, query: Query) -> None:
    _, plan = plan_for(planner, query)
    require(plan.status.value == query.expect, f"status {plan.status.value}, expected {query.expect}")
    require(bool(plan.message), "no message says what is wrong with the endpoint")


def _stay_put(planner: Any) -> None:
    point = SOLVABLE[1].start
    _, plan = plan_for(planner, Query("start = goal", "wall-gap", point, point, "solved"))
    require(plan.status is PlanStatus.SOLVED, f"status {plan.status.value}: {plan.message}")
    path = np.asarray(plan.path, dtype=float)
    require(path.shape == (1, 2) and tuple(path[0]) == point and plan.cost == 0.0,
            f"path {path.tolist()} with cost {plan.cost!r}, expected [{list(point)}] with cost 0")


def _deterministic(planner: Any) -> None:
    query = SOLVABLE[1]
    _, first = plan_for(planner, query, seed=7)
    _, second = plan_for(planner, query, seed=7)
    require(first.status is second.status, f"status {first.status.value}, then {second.status.value}")
    a, b = np.asarray(first.path, float), np.asarray(second.path, float)
    require(a.shape == b.shape and bool(np.array_equal(a, b)),
            f"two plans with seed 7 differ ({len(a)} vs {len(b)} waypoints)")
    require(first.cost == second.cost or (math.isinf(first.cost) and math.isinf(second.cost)),
            f"cost {first.cost!r}, then {second.cost!r}")
