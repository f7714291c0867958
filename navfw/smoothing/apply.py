"""Apply a smoother to a solved plan and check what it returns.

A smoothed path is used only when it starts and ends where the plan does, is free for the
robot's footprint under the world's own pose and motion checks (the same queries planning
uses, so the planning margin holds), and, for a path with headings planned for a turning
radius, stays within that radius's curvature (navfw.pathmetrics.curvature, the curvature the
kinematic records report). Otherwise the planner's path is kept and the outcome says why.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from navfw import errors
from navfw.smoothing.checks import PathChecker, polyline_length
from navfw.types import Plan, Problem


@dataclass
class SmoothingOutcome:
    """What smoothing did to one plan (result.json's `smoothing`, a bench record's fields)."""

    smoother: str
    params: dict[str, Any]
    applied: bool
    message: str
    raw_path: np.ndarray = field(repr=False)
    time_s: float = 0.0
    collision_time_s: float = 0.0

    def as_dict(self) -> dict[str, Any]:
        """The JSON form (result.json `smoothing`)."""
        return {"smoother": self.smoother, "params": self.params, "applied": self.applied,
                "message": self.message, "time_s": self.time_s,
                "collision_time_s": self.collision_time_s,
                "raw_path": [[float(v) for v in row] for row in self.raw_path]}


def smooth_plan(smoother: Any, plan: Plan, problem: Problem, turning_radius: float = 0.0) -> tuple[Plan, SmoothingOutcome]:
    """(the plan to use, what happened): the smoothed plan when its path passes every check,
    else `plan` itself. `turning_radius` bounds the curvature of paths with headings (0: none)."""
    raw = np.asarray(plan.path, dtype=float)
    outcome = SmoothingOutcome(smoother.name, smoother.get_params(), False, "", raw)
    if not plan.solved or len(raw) < 3:
        outcome.message = (f"kept the planner's path: nothing to smooth ({len(raw)} rows)" if plan.solved
                           else "not smoothed: the plan is not solved")
        return plan, outcome
    started = time.perf_counter()
    checker = PathChecker(problem, raw.shape[1])
    rng = np.random.default_rng(problem.seed)
    try:
        new = smoother.smooth(raw.copy(), problem, rng)
    except errors.NavfwError:
        raise
    except Exception as exc:
        raise errors.PluginCrashed(f"{smoother.label()} raised {type(exc).__name__}: {exc}") from exc
    outcome.time_s = time.perf_counter() - started
    why = reject_reason(new, raw, checker, turning_radius)
    outcome.collision_time_s = checker.collision_time_s
    if why is not None:
        outcome.message = f"kept the planner's path: the smoothed path {why}"
        return plan, outcome
    new = np.asarray(new, dtype=float)
    outcome.applied = True
    outcome.message = (f"{len(raw)} -> {len(new)} rows, length {polyline_length(raw):.3f} -> "
                       f"{polyline_length(new):.3f} m")
    return replace(plan, path=new, cost=path_cost(problem.world, new)), outcome


def path_cost(world: Any, path: np.ndarray) -> float:
    """The terrain cost of a path (its length on worlds without terrain)."""
    p = np.asarray(path, dtype=float)[:, :2]
    if not world.has_terrain:
        return polyline_length(p)
    from navfw.terrain_integral import path_terrain_cost
    return float(path_terrain_cost(world.terrain_segment_cost, p))


def reject_reason(new: Any, raw: np.ndarray, checker: PathChecker, turning_radius: float) -> str | None:
    """Why a smoothed path cannot replace `raw`, or None when it can."""
    try:
        new = np.asarray(new, dtype=float)
    except (TypeError, ValueError):
        return "is not an array of rows"
    if new.ndim != 2 or new.shape[1] != raw.shape[1] or len(new) < 2:
        return f"has shape {new.shape}, not rows like the plan's (N, {raw.shape[1]})"
    if not np.all(np.isfinite(new)):
        return "has non-finite rows"
    for which, i in (("start", 0), ("end", -1)):
        if not np.allclose(new[i, :2], raw[i, :2], atol=1e-9) or (
                raw.shape[1] == 3 and abs(np.angle(np.exp(1j * (new[i, 2] - raw[i, 2])))) > 1e-9):
            return f"moves the path's {which} from {raw[i].round(6).tolist()} to {new[i].round(6).tolist()}"
    hit = checker.first_hit(new)
    if hit is not None:
        return f"hits {hit[1]} at row {hit[0]}"
    if raw.shape[1] == 3 and turning_radius > 0.0:
        from navfw.pathmetrics.curvature import max_curvature, respects_turning_radius
        if not respects_turning_radius(new, turning_radius):
            return (f"turns tighter than the turning radius {turning_radius:g} m "
                    f"(curvature {max_curvature(new):.3g} > {1.0 / turning_radius:.3g} 1/m)")
    return None
