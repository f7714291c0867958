"""The result of a run, its JSON form (result.json) and its exit code."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from navfw import errors
from navfw.types import Plan, PlanStatus, WorldDrawing

#: 2 (navfw 0.2): `plan.path` / `replan_plans[*].path` rows are [x, y, theta] for SE(2) plans
#: ([x, y] otherwise); `inputs.start` / `inputs.goal` are [x, y, theta] when the pose has a
#: heading; new fields `final_heading`, `heading_error` (to the goal's heading, or null) and
#: `tracking_error` {mean, max}. Schema-1 files (all rows [x, y]) still load, plot and replay.
#: Also in 2: `world_drawing` (the world's grid, shapes and landmarks), each plan's `drawing`
#: (expanded nodes, tree edges; packed arrays, navfw.arrays) and the robot's `footprint`
#: (text form), so a saved result redraws without its plugins.
SCHEMA_VERSION = 2

#: Run statuses, and the CLI exit code of each.
STATUS_EXIT = {
    "planned": errors.EXIT_OK,
    "reached": errors.EXIT_OK,
    "no_path": errors.EXIT_FAILED,
    "timeout": errors.EXIT_FAILED,
    "stuck": errors.EXIT_FAILED,
    "collision": errors.EXIT_FAILED,
    "diverged": errors.EXIT_FAILED,
    "invalid_start": errors.EXIT_BAD_INPUT,
    "invalid_goal": errors.EXIT_BAD_INPUT,
}


def run_status(plan_status: PlanStatus, mode: str) -> str:
    """The run status for a run that ended at planning (or plan-only runs)."""
    if plan_status is PlanStatus.SOLVED:
        return "planned"
    if plan_status is PlanStatus.APPROXIMATE:  # the budget ended short of the goal, as timeout:
        return "timeout"                        # a sampling planner proves no "no_path"
    return plan_status.value


@dataclass
class RunResult:
    """What happened in a run. `to_dict()` is exactly what result.json holds."""

    inputs: dict[str, Any]
    plan: Plan
    status: str = "planned"
    message: str = ""
    replans: int = 0
    replan_plans: list[Plan] = field(default_factory=list)
    total_expanded: int | None = None
    trajectory: np.ndarray = field(default_factory=lambda: np.empty((0, 4)))
    estimates: np.ndarray | None = None
    events: list[dict[str, Any]] = field(default_factory=list)
    #: When each replan happened: {"step": trajectory index, "t": s, "plan": index into
    #: replan_plans, or None for a planner that replans without a new full plan}.
    replan_log: list[dict[str, Any]] = field(default_factory=list)
    #: The waypoints driven to, in order: [trajectory index where the leg starts, x, y].
    waypoint_log: list[list[float]] = field(default_factory=list)
    #: Distance between estimated and true positions over the run: mean, max, final (m).
    estimation_error: dict[str, float] | None = None
    #: (t, points) the estimator drew at intervals, e.g. (N, 2) particle positions.
    snapshots: list[tuple[float, np.ndarray]] = field(default_factory=list)
    collision: dict[str, Any] | None = None
    goal_error: float | None = None
    #: The robot's heading at the end of the drive, and its error to the goal's heading (rad).
    final_heading: float | None = None
    heading_error: float | None = None
    #: Distance of the driven positions to the plan(s): {"mean": m, "max": m}.
    tracking_error: dict[str, float] | None = None
    waypoints_reached: int = 0
    sim_time: float = 0.0
    steps: int = 0
    wall_time_s: float = 0.0
    #: What plots draw of the world (recorded, so the result needs no live world to redraw).
    world_drawing: WorldDrawing | None = field(default=None, repr=False)
    #: The footprint planned and checked for, in its text form (e.g. "disc:0.2").
    footprint: str | None = None
    #: Whether the (initial) plan's path is free for the true footprint by the world's own
    #: trajectory check (navfw.validity); None without a path. Where it first collides:
    #: {"waypoint": index into plan.path, "obstacle": what it hit}.
    plan_valid: bool | None = None
    plan_collision: dict[str, Any] | None = None
    #: Every installed metric's value for this run, by name (navfw.pathmetrics.compute).
    metrics: dict[str, float | None] = field(default_factory=dict)
    #: The path metrics of the planner's own path when a smoother replaced it, else None.
    raw_metrics: dict[str, float | None] | None = None
    #: What the run's smoother did (navfw.smoothing.apply.SmoothingOutcome.as_dict), or None.
    smoothing: dict[str, Any] | None = None

    @property
    def ok(self) -> bool:
        return STATUS_EXIT.get(self.status, errors.EXIT_FAILED) == errors.EXIT_OK

    @property
    def exit_code(self) -> int:
        return STATUS_EXIT.get(self.status, errors.EXIT_FAILED)

    @property
    def distance_driven(self) -> float:
        if len(self.trajectory) < 2:
            return 0.0
        return float(np.sum(np.hypot(*np.diff(self.trajectory[:, 1:3], axis=0).T)))

    def to_dict(self) -> dict[str, Any]:
        from navfw import __version__

        d: dict[str, Any] = {
            "schema_version": SCHEMA_VERSION,
            "navfw_version": __version__,
            "inputs": self.inputs,
            "status": self.status,
            "message": self.message,
            "plan": self.plan.as_dict(include_drawing=True),
            "replans": self.replans,
            "replan_plans": [p.as_dict(include_drawing=True) for p in self.replan_plans],
            "expanded_total": self.total_expanded if self.total_expanded is not None
            else self.plan.stats.expanded,
            "trajectory": [[float(v) for v in row] for row in self.trajectory],
            "estimates": None if self.estimates is None
            else [[float(v) for v in row] for row in self.estimates],
            "estimation_error": self.estimation_error,
            "snapshots": [{"t": float(t), "points": np.asarray(pts, dtype=float).round(5).tolist()}
                          for t, pts in self.snapshots],
            "events": self.events,
            "replan_log": self.replan_log,
            "waypoint_log": [[int(k), float(x), float(y)] for k, x, y in self.waypoint_log],
            "collision": self.collision,
            "goal_error": None if self.goal_error is None else float(self.goal_error),
            "final_heading": None if self.final_heading is None else float(self.final_heading),
            "heading_error": None if self.heading_error is None else float(self.heading_error),
            "tracking_error": self.tracking_error,
            "waypoints_reached": self.waypoints_reached,
            "sim_time": float(self.sim_time),
            "steps": self.steps,
            "distance_driven": self.distance_driven,
            "wall_time_s": self.wall_time_s,
            "footprint": self.footprint,
            "plan_valid": self.plan_valid,
            "plan_collision": self.plan_collision,
            "metrics": self.metrics,
            "raw_metrics": self.raw_metrics,
            "smoothing": self.smoothing,
            "world_drawing": None if self.world_drawing is None else self.world_drawing.as_dict(),
        }
        return d

    def save(self, path: str | Path, data: dict[str, Any] | None = None) -> Path:
        """Write result.json (atomically: a partial file never replaces a good one); `data` is
        this result's `to_dict()` when the caller has it already (it packs large drawings)."""
        from navfw.files import json_safe, write_text_atomic

        data = self.to_dict() if data is None else data
        # A diverged run's numbers may overflow (a mean of 1e308s): they are written as null.
        return write_text_atomic(path, json.dumps(json_safe(data), indent=1, allow_nan=False),
                                 "result")

    def summary_lines(self) -> list[str]:
        """The console summary."""
        p = self.plan
        inp = self.inputs
        lines = [
            f"status        {self.status}" + (f"  ({self.message})" if self.message else ""),
            f"world         {inp['world']['name']}" + (f"  case {inp['case']}" if inp.get("case") else ""),
            f"planner       {inp['planner']['name']}  mode {inp['mode']}  seed {inp['seed']}",
            f"start, goal   {_pose_text(inp['start'])} -> {_pose_text(inp['goal'])}",
            f"plan          {p.status.value}, cost {_num(p.cost)}, length {p.length:.3f} m, "
            f"{len(p.path)} waypoints",
            f"expanded      {self.plan.stats.expanded}"
            + (f" (initial plan), {self.total_expanded} in total" if self.total_expanded is not None else ""),
            f"planning time {p.stats.time_s * 1000:.1f} ms"
            + (f" (and {p.stats.extra['compile_s']:.1f} s compiling kernels: first use)"
               if p.stats.extra.get("compile_s") else ""),
        ]
        if self.plan_valid is False:     # said only when it matters: the plan is not drivable
            where = self.plan_collision or {}
            lines.append(f"plan check    INVALID: the footprint along the plan hits "
                         f"{where.get('obstacle')} at waypoint {where.get('waypoint')}")
        if self.smoothing is not None:
            lines.append(f"smoothing     {self.smoothing['smoother']}: {self.smoothing['message']}")
        if not inp.get("controller") and inp.get("robot"):  # plan mode: the footprint only
            lines.append(f"robot         {inp['robot']['name']} (not driven in plan mode"
                         + (f"; footprint {_footprint_text(self.footprint)})" if self.footprint else ")"))
        elif len(self.trajectory) > 1 or inp.get("controller"):
            lines += [
                f"robot         {inp['robot']['name']} + {inp['controller']['name']}",
                f"simulated     {self.sim_time:.1f} s, {self.steps} steps, driven {_num(self.distance_driven)} m",
                f"replans       {self.replans}",
                f"goal error    {_num(self.goal_error, 4)} m"
                + (f", heading {_num(self.heading_error, 4)} rad" if self.heading_error is not None else ""),
            ]
            if self.tracking_error is not None:
                lines.append(f"tracking      error mean {_num(self.tracking_error['mean'], 4)} m, "
                             f"max {_num(self.tracking_error['max'], 4)} m")
            if self.estimation_error is not None:
                e = self.estimation_error
                lines.append(f"estimation    error mean {_num(e['mean'], 4)} m, max {_num(e['max'], 4)} m, "
                             f"final {_num(e['final'], 4)} m ({inp['estimator']['name']})")
        lines += metric_lines(self.metrics)
        return lines


def metric_lines(metrics: dict[str, float | None]) -> list[str]:
    """'metrics       aol 0.5236, cusps 2, ...': every metric with a value, wrapped at ~96 columns."""
    items = [f"{name} {_num(value, 4) if not float(value).is_integer() or abs(value) >= 1e6 else int(value)}"
             for name, value in metrics.items() if value is not None]
    lines: list[str] = []
    for item in items:
        if lines and len(lines[-1]) + len(item) + 2 <= 96:
            lines[-1] += ", " + item
        else:
            lines.append(("metrics       " if not lines else "              ") + item)
    return lines


def load_result(path: str | Path) -> dict[str, Any]:
    """Read a result.json, checking it is one."""
    from navfw.files import read_text

    path = Path(path)
    try:
        data = json.loads(read_text(path, "result file"))
    except json.JSONDecodeError as exc:
        raise errors.BadInput(f"{path}: not a result.json: malformed JSON ({exc})") from None
    if not isinstance(data, dict) or "schema_version" not in data:
        raise errors.BadInput(f"{path}: not a navfw result.json (no schema_version)")
    if not isinstance(data["schema_version"], int) or isinstance(data["schema_version"], bool):
        raise errors.BadInput(f"{path}: not a navfw result.json (schema_version "
                              f"{data['schema_version']!r} is not an integer)")
    if data["schema_version"] > SCHEMA_VERSION:
        raise errors.BadInput(f"{path}: schema_version {data['schema_version']} is newer than "
                              f"this navfw understands ({SCHEMA_VERSION})")
    return data


def _pose_text(pose: list[float]) -> str:
    """(x, y) or (x, y, theta) for the summary."""
    return "(" + ", ".join(f"{float(v):g}" for v in pose) + ")"


def _num(x: float | None, digits: int = 3) -> str:
    if x is None or not math.isfinite(x):
        return "-"
    if abs(x) >= 1e6:                        # e.g. a diverged drive: 4.968e+307, not 308 digits
        return f"{x:.4g}"
    return f"{x:.{digits}f}"


def _footprint_text(footprint: str) -> str:
    """A footprint's text form for the summary, `disc:0` read as what it is: a point."""
    return "a point" if footprint in ("disc:0", "disc:0.0") else footprint
