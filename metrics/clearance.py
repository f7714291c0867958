"""Clearance metrics: the robot's footprint to the nearest obstacle along the interpolated
path, by the world's exact distance query (World.clearance)."""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from navfw.interfaces import Metric
from navfw.pathmetrics.shared import clearances
from navfw.types import FinishedRun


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
