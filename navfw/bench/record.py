"""The record of one benchmark run (one line of runs.jsonl): one dataclass for every outcome.

A solved run, an unsolved one, a crash and a run killed at its timeout all produce a RunRecord;
`as_dict()` adds the identifying fields of the task (`identity`) and, for driving runs, the
driving metrics. The report, --resume and OMPL's log read the dict form.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

#: Record fields that measure the machine rather than the run (excluded when comparing).
VOLATILE = ("time_s", "wall_s", "memory_mb")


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
    #: Which budget ended the run, when one did: the planner's own ("time_limit", "iterations",
    #: as OMPL planners report it), or the supervisor's ("run_timeout", "memory_mb").
    stopped_by: str | None = None
    #: The plugin a crash is blamed on, e.g. "world hw0" or "planner rrt" (None otherwise).
    culprit: str | None = None
    #: Driving metrics (robot runs only): run_status, reached, distance_driven, sim_time, ...
    drive: dict[str, Any] | None = None

    @classmethod
    def failure(cls, status: str, message: str, wall: float, stopped_by: str | None = None,
                culprit: str | None = None) -> "RunRecord":
        """The record of a run that crashed or was killed (its whole wall time counts as time)."""
        return cls(status, False, message, wall, wall, stopped_by=stopped_by, culprit=culprit)

    def as_dict(self) -> dict[str, Any]:
        """The runs.jsonl form: flat, without the None-valued optional fields."""
        d = asdict(self)
        drive = d.pop("drive")
        for key in ("stopped_by", "culprit"):
            if d[key] is None:
                del d[key]
        if drive:
            d.update(drive)
        return d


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
    """A record without its machine-dependent fields (what must match across executors)."""
    return {k: v for k, v in record.items() if k not in VOLATILE}
