"""The record of one benchmark run (one line of runs.jsonl): one dataclass for every outcome.

A solved run, an unsolved one, a crash and a run killed at its timeout all produce a RunRecord;
`as_dict()` adds the identifying fields of the task (`identity`) and, for driving runs, the
driving metrics; kinematic runs (a robot, or a query with headings) also carry the kinematic
path metrics (navfw.bench.kinematics). The report, --resume and OMPL's log read the dict form.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

#: Record fields that measure the machine rather than the run (excluded when comparing).
VOLATILE = ("time_s", "wall_s", "memory_mb", "collision_time_s", "smoothing_time_s")


@dataclass
class RunRecord:
    """What one run measured (identity and machine fields are added around it)."""

    status: str
    solved: bool = False
    message: str = ""
    time_s: float = 0.0                 # the planner's own planning time
    wall_s: float = 0.0                 # fork to reap, measured by the supervisor
    path_length: float | None = None
    path_cost: float | None = None
    planner_cost: float | None = None
    smoothness: float | None = None
    clearance: float | None = None
    clearance_min: float | None = None
    waypoints: int = 0
    expanded: int = 0
    graph_states: int = 0
    iterations: int = 0
    collision_checks: int = 0
    motion_checks: int = 0
    path: list[list[float]] = field(default_factory=list)
    #: Whether the returned path is free for the run's true footprint by the world's own
    #: trajectory check (navfw.validity; no planning inflation): None when there is no path.
    valid: bool | None = None
    #: Where an invalid path first collides: {"waypoint": index into path, "obstacle": name}.
    invalid_at: dict[str, Any] | None = None
    #: Which budget ended the run, when one did: the planner's own ("time_limit", "iterations",
    #: as OMPL planners report it), or the supervisor's ("run_timeout", "memory_mb").
    stopped_by: str | None = None
    #: The plugin a crash is blamed on, e.g. "world hw0" or "planner rrt" (None otherwise).
    culprit: str | None = None
    #: Driving metrics (robot runs only): run_status, reached, distance_driven, sim_time,
    #: goal_error, final_heading, final_heading_error, ...
    drive: dict[str, Any] | None = None
    #: Kinematic fields (runs with a robot or with headings in the query; see
    #: navfw.bench.kinematics.path_metrics). turning_radius None means a plain point-robot run:
    #: its dict form has none of these keys, which is how the report tells kinematic groups apart.
    turning_radius: float | None = None
    #: navfw's step curvature (navfw.bench.kinematics; 1/m; None for no path or an unbounded
    #: one: a polyline's corner), what respects_turning_radius is judged on. Bench-MR's
    #: max_curvature is a metric (navfw.metrics).
    kinematic_max_curvature: float | None = None
    respects_turning_radius: bool | None = None
    direction_changes: int | None = None
    se2_path: bool | None = None                # the path carries headings [x, y, theta]
    plan_heading_error: float | None = None     # rad, plan's last heading vs the goal's
    #: Every installed metric's value, by name (navfw.pathmetrics.compute): flattened into the
    #: dict form, one key per metric.
    metrics: dict[str, float | None] = field(default_factory=dict)
    #: The path metrics of the planner's own path when a smoother replaced it (key "raw").
    raw_metrics: dict[str, float | None] | None = None
    #: The entry's smoother and what it did: {"smoother", "applied", "message", "time_s", ...}.
    smoothing: dict[str, Any] | None = None
    #: Anytime progress of the (first) plan: [seconds since it started, best cost] at each
    #: improvement (PlanStats.cost_curve); empty for planners that return one path.
    cost_curve: list[list[float]] = field(default_factory=list)

    def set_kinematics(self, turning_radius: float, max_curvature: float | None,
                       respects_turning_radius: bool | None, direction_changes: int | None,
                       se2_path: bool | None, plan_heading_error: float | None) -> None:
        """Mark this a kinematic run and record its kinematic path metrics."""
        self.turning_radius = float(turning_radius)
        self.kinematic_max_curvature = max_curvature
        self.respects_turning_radius = respects_turning_radius
        self.direction_changes = direction_changes
        self.se2_path = se2_path
        self.plan_heading_error = plan_heading_error

    @classmethod
    def failure(cls, status: str, message: str, wall: float, stopped_by: str | None = None,
                culprit: str | None = None) -> "RunRecord":
        """The record of a run that crashed or was killed (its whole wall time counts as time)."""
        return cls(status, False, message, wall, wall, stopped_by=stopped_by, culprit=culprit)

    def as_dict(self) -> dict[str, Any]:
        """The runs.jsonl form: flat, without the None-valued optional fields."""
        d = asdict(self)
        drive = d.pop("drive")
        metrics = d.pop("metrics")
        raw = d.pop("raw_metrics")
        smoothing = d.pop("smoothing")
        for key in ("stopped_by", "culprit", "invalid_at"):
            if d[key] is None:
                del d[key]
        if self.turning_radius is None:         # not a kinematic run
            for key in KINEMATIC_FIELDS:
                del d[key]
        if drive:
            d.update(drive)
        if smoothing is not None:
            d["smoother"] = smoothing["smoother"]
            d["smoothed"] = bool(smoothing["applied"])
            d["smoothing_message"] = smoothing["message"]
            d["smoothing_time_s"] = smoothing["time_s"]
        if raw is not None:
            d["raw"] = raw
        for name, value in metrics.items():
            if name in d:
                from navfw.errors import PluginLoadError
                raise PluginLoadError(f"metric {name!r} has the name of a bench record field; "
                                      "rename its entry point")
            d[name] = value
        return d


#: The RunRecord fields only kinematic runs carry in their dict form.
KINEMATIC_FIELDS = ("turning_radius", "kinematic_max_curvature", "respects_turning_radius",
                    "direction_changes", "se2_path", "plan_heading_error")


def identity(task: dict[str, Any]) -> dict[str, Any]:
    """The identifying fields every record starts with (from its task)."""
    q = task["query"]
    return {"id": task["id"], "world": task["world"]["label"], "query": q["name"],
            "planner": task["planner"]["label"], "seed": task["seed"],
            "world_plugin": task["world"]["name"], "world_params": task["world"]["params"],
            "planner_plugin": task["planner"]["name"], "planner_params": task["planner"]["params"],
            "start": q["start"], "goal": q["goal"], "case": q.get("case"), "optimal": q.get("optimal"),
            "mode": task["mode"]}


def comparable(record: dict[str, Any]) -> dict[str, Any]:
    """A record without its machine-dependent fields (what must match across executors): the
    anytime curve keeps its costs, not their times."""
    out = {k: v for k, v in record.items() if k not in VOLATILE}
    if out.get("cost_curve"):
        out["cost_curve"] = [cost for _, cost in out["cost_curve"]]
    return out
