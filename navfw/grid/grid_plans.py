"""A grid search's answer as a navfw Plan: world points at cell centres, cost in metres, and a
drawing whose expanded cells become world points only when read.

`to_plan` converts a SearchResult (what `GridPlanner.search` returns); navfw.grid.fused builds the
same Plan from its one compiled call's outputs with the same pieces (`plan_of`, `STATUSES`,
`MESSAGES`, `ExpandedCellsDrawing`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from navfw.grid.search import LazyClosedResult, SearchResult
from navfw.occupancy import OccupancyGrid
from navfw.types import Plan, PlanDrawing, PlanStats, PlanStatus


class ExpandedCellsDrawing(PlanDrawing):
    """A grid plan's drawing whose expanded cells become world points only when first read.

    Most plans (bench runs, API loops) are never drawn; converting a search's closed cells to
    sorted world points cost more than a fast search itself (JPS on den520d: ~60 us of ~35 us).
    `result` is anything with a `closed` array of (ix, iy) cells: a SearchResult, or the fused
    call's `ExpandedOrder`.
    """

    __slots__ = ("_source", "_expanded")

    def __init__(self, result: Any, grid: OccupancyGrid) -> None:
        self._source: tuple[Any, OccupancyGrid] | None = (result, grid)
        self._expanded: np.ndarray | None = None
        self.edges = _NO_EDGES          # shared and read-only: a grid search draws no tree
        self.vertices = _NO_VERTICES

    @property
    def expanded(self) -> np.ndarray:              # type: ignore[override]
        if self._source is not None:
            result, grid = self._source
            self._expanded = grid.centers(result.closed)
            self._source = None
        return self._expanded

    @expanded.setter
    def expanded(self, value: np.ndarray) -> None:
        self._expanded = value
        self._source = None


def to_plan(result: SearchResult, grid: OccupancyGrid, status: PlanStatus | None = None) -> Plan:
    """A navfw Plan (world coordinates at cell centres, cost in metres) from a SearchResult."""
    status = status or STATUSES[result.status]
    cost = result.cost * grid.resolution if math.isfinite(result.cost) else math.inf
    stats = PlanStats(expanded=result.expanded, collision_checks=result.expanded * 8)
    # A compiled core's result converts its path in one compiled call (same bits as centers)
    path = result.world_path(grid) if isinstance(result, LazyClosedResult) else grid.centers(result.path)
    return Plan(status, path, cost, stats, ExpandedCellsDrawing(result, grid),
                MESSAGES.get(result.status, ""))


def plan_of(status: PlanStatus, path: np.ndarray, cost: float, expanded: int, drawing: PlanDrawing,
            message: str, time_s: float, collision_time_s: float) -> Plan:
    """The Plan `to_plan` makes, with its timings, from values already converted (the fused
    call's): its PlanStats and Plan written straight into new instances, half the time of their
    dataclass __init__s on every plan (tests compare the two, field by field)."""
    stats = _new(PlanStats)
    stats.__dict__ = {"expanded": expanded, "time_s": time_s, "collision_checks": expanded * 8,
                      "motion_checks": 0, "graph_states": 0, "iterations": 0,
                      "collision_time_s": collision_time_s, "cost_curve": [], "extra": {}}
    plan = _new(Plan)
    plan.__dict__ = {"status": status, "path": path, "cost": cost, "stats": stats,
                     "drawing": drawing, "message": message}
    return plan


_new = object.__new__
#: A search's status words (SearchResult.status) as PlanStatus members.
STATUSES = {s.value: s for s in PlanStatus}
#: The message of a plan that ended with that status (none when solved).
MESSAGES = {"no_path": "the search exhausted every reachable cell without reaching the goal",
             "timeout": "the search used up its time or expansion budget"}
_NO_EDGES = np.empty((0, 2, 2))
_NO_VERTICES = np.empty((0, 2))
_NO_EDGES.flags.writeable = _NO_VERTICES.flags.writeable = False
