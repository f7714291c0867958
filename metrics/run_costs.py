"""Metrics of the run rather than the path's shape: the path's cost, the time planning spent
in world queries and how closely the drive followed the plan."""

from __future__ import annotations

from typing import ClassVar

from navfw.geometry import path_points
from navfw.interfaces import Metric
from navfw.pathmetrics.shared import finite_or_none, tracking
from navfw.types import FinishedRun


class Cost(Metric):
    """Path cost: the world's terrain cost integrated along the path (its length without terrain)."""

    unit: ClassVar[str] = "m"

    def compute(self, run: FinishedRun) -> float | None:
        world, p = run.world, path_points(run.path)
        if not world.has_terrain:
            from navfw.pathmetrics.benchmr import length
            return length(p)
        from navfw.terrain_integral import path_terrain_cost
        return float(path_terrain_cost(world.terrain_segment_cost, p))


class CollisionTime(Metric):
    """Collision-checking time (s): planning time spent in world queries, over every plan of the run."""

    unit: ClassVar[str] = "s"
    needs: ClassVar[str] = "run"

    def compute(self, run: FinishedRun) -> float | None:
        return float(sum(plan.stats.collision_time_s for plan in (run.plans or [run.plan])))


class TrackingErrorMean(Metric):
    """Mean tracking error (m): the driven positions' mean distance to the planned path(s)."""

    unit: ClassVar[str] = "m"
    needs: ClassVar[str] = "drive"

    def compute(self, run: FinishedRun) -> float | None:
        found = tracking(run)
        return finite_or_none(None if found is None else found[0])


class TrackingErrorMax(Metric):
    """Maximum tracking error (m): the driven positions' largest distance to the planned path(s)."""

    unit: ClassVar[str] = "m"
    needs: ClassVar[str] = "drive"

    def compute(self, run: FinishedRun) -> float | None:
        found = tracking(run)
        return finite_or_none(None if found is None else found[1])
