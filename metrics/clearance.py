"""Clearance metrics: the robot's footprint to the nearest obstacle along the interpolated
path, by the world's exact distance query (World.clearance)."""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from navfw.interfaces import Metric
from navfw.pathmetrics import benchmr
from navfw.pose import Pose
from navfw.types import FinishedRun, Problem


def clearances(run: FinishedRun) -> np.ndarray:
    """World.clearance at every interpolated row: the footprint at the row's heading, or, for a
    path without headings, the footprint's bounding disc (what such paths are planned for)."""
    def measure() -> np.ndarray:
        rows = benchmr.interpolated(run.path)
        if rows.shape[1] == 3:
            fp = run.footprint
            return np.array([run.world.clearance(Pose(r[0], r[1], r[2]), fp) for r in rows])
        fp = Problem(run.world, Pose(0.0, 0.0), Pose(0.0, 0.0), footprint=run.footprint).planar_footprint
        return np.array([run.world.clearance(Pose(r[0], r[1]), fp) for r in rows])
    return run.memo("clearances", measure)


class MeanClearance(Metric):
    """Mean clearance (m): the footprint's mean distance to the nearest obstacle along the path."""

    unit: ClassVar[str] = "m"

    def compute(self, run: FinishedRun) -> float | None:
        value = float(np.mean(clearances(run)))
        return value if math.isfinite(value) else None      # no obstacle at all: no clearance


class MinClearance(Metric):
    """Minimum clearance (m): the footprint's closest approach to an obstacle along the path."""

    unit: ClassVar[str] = "m"

    def compute(self, run: FinishedRun) -> float | None:
        value = float(np.min(clearances(run)))
        return value if math.isfinite(value) else None
