"""Metric and smoother checks on recorded runs of the kit's worlds: a metric computes a finite
number or None on solved, unsolved and driven runs, the same on the same run, and reads only
what its `needs` declares; a smoother returns free paths between the same endpoints, the same
path for the same seed, and leaves nothing for navfw's re-check to refuse."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw.footprint import Disc
from navfw.testing.runner import Checks, require, slugify
from navfw.testing.worlds import SOLVABLE, UNREACHABLE, Query, kit_world
from navfw.types import FinishedRun, Plan, Problem

#: What a metric may declare it reads (Metric.needs).
NEEDS = ("path", "drive", "run")


def recorded_runs() -> list[tuple[str, FinishedRun]]:
    """(title, run) for the kit's queries planned by the built-in A*, plus one unsolved run and
    one driven run (its trajectory: the plan sampled every 5 cm, as a perfect drive)."""
    from navfw import registry

    runs = []
    for query in (*SOLVABLE, UNREACHABLE):
        world, problem = _problem(query)
        plan = registry.create("planner", "astar").plan_problem(problem)
        runs.append((query.title, FinishedRun(world=world, path=np.asarray(plan.path, dtype=float), plan=plan,
                                              footprint=problem.footprint, plans=[plan], goal=problem.goal)))
    title, solved = runs[1]
    runs.append((f"{title}, driven", FinishedRun(
        world=solved.world, path=solved.path, plan=solved.plan, footprint=solved.footprint,
        plans=[solved.plan], trajectory=_drive(solved.path), goal=solved.goal)))
    return runs


def _problem(query: Query) -> tuple[Any, Problem]:
    world = kit_world(query.layout)
    footprint = query.footprint if query.footprint is not None else Disc(query.radius)
    return world, Problem(world, query.start, query.goal, footprint=footprint, seed=1)


def _drive(path: np.ndarray) -> np.ndarray:
    """Rows [t, x, y, theta] along the path, 5 cm apart."""
    rows = []
    for a, b in zip(path[:-1, :2], path[1:, :2]):
        n = max(1, int(math.ceil(math.dist(a, b) / 0.05)))
        heading = math.atan2(b[1] - a[1], b[0] - a[0])
        rows += [(0.0, *(a + (b - a) * k / n), heading) for k in range(n)]
    rows.append((0.0, *path[-1, :2], rows[-1][3] if rows else 0.0))
    out = np.array(rows, dtype=float)
    out[:, 0] = np.arange(len(out)) * 0.1
    return out


def check_metric(checks: Checks, metric: Any) -> None:
    from navfw.pathmetrics.compute import applies

    def declared() -> str:
        require(getattr(metric, "needs", None) in NEEDS,
                f"needs = {getattr(metric, 'needs', None)!r}: declare what it reads, one of {', '.join(NEEDS)}")
        require(isinstance(metric.unit, str), f"unit = {metric.unit!r} is not a string")
        return f"needs {metric.needs}"

    if not checks.run("declares what it reads (needs) and its unit", declared, "declares-needs-unit"):
        return
    runs = recorded_runs()
    for title, run in runs:
        checks.run(f"computes a finite number or None on {title}",
                   lambda r=run: _value(metric, r, applies(metric, r)), "computes-" + slugify(title))
    applicable = [(t, r) for t, r in runs if applies(metric, r)]

    def some_value() -> None:
        values = [metric.compute(r) for _, r in applicable]
        require(any(v is not None for v in values),
                f"None on every run it applies to ({len(applicable)} runs): a metric must measure something")

    checks.run("has a value on some recorded run", some_value, "has-a-value")

    def deterministic() -> None:
        again = type(metric)(**metric.get_params())
        for title, run in applicable:
            fresh = FinishedRun(world=run.world, path=run.path, plan=run.plan, footprint=run.footprint,
                                plans=run.plans, trajectory=run.trajectory, goal=run.goal)
            a, b = metric.compute(run), again.compute(fresh)
            require(a == b or (a is not None and b is not None and math.isclose(a, b, rel_tol=1e-12)),
                    f"{title}: {a!r} then {b!r} on the same run")

    checks.run("same run, same value", deterministic, "same-run-same-value")


def _value(metric: Any, run: FinishedRun, applicable: bool) -> str:
    if not applicable:
        return f"not applicable (needs {metric.needs}): navfw records None"
    value = metric.compute(run)
    if value is None:
        return "None"
    require(not isinstance(value, bool) and isinstance(value, (int, float, np.floating, np.integer)),
            f"returned {value!r} ({type(value).__name__}), not a number or None")
    require(math.isfinite(float(value)), f"returned {value!r}: not finite (return None where it does not apply)")
    return f"{float(value):.6g}"


def check_smoother(checks: Checks, smoother: Any) -> None:
    from navfw import registry
    from navfw.smoothing.apply import reject_reason
    from navfw.smoothing.checks import PathChecker

    for query in SOLVABLE:
        def smooths(q: Query = query) -> str:
            world, problem = _problem(q)
            plan = registry.create("planner", "astar").plan_problem(problem)
            raw = np.asarray(plan.path, dtype=float)
            out = smoother.smooth(raw.copy(), problem, np.random.default_rng(1))
            why = reject_reason(out, raw, PathChecker(problem, raw.shape[1]), 0.0)
            require(why is None, f"the smoothed path {why}")
            again = smoother.smooth(raw.copy(), problem, np.random.default_rng(1))
            require(np.array_equal(np.asarray(out), np.asarray(again)), "same seed, different paths")
            return f"{len(raw)} -> {len(out)} rows"
        checks.run(f"returns a free path between the endpoints, the same for the same seed, on {query.title}",
                   smooths, f"smooths-{query.slug}")
