"""Bench-MR's path-shape metrics: length, maximum and normalized curvature, AOL and cusps
(definitions in navfw.pathmetrics.benchmr and docs/metrics.md)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from navfw.interfaces import Metric
from navfw.params import param
from navfw.pathmetrics import benchmr
from navfw.pathmetrics.shared import benchmr_points as points
from navfw.types import FinishedRun


class Length(Metric):
    """Path length (m): the sum of the segment lengths of the interpolated path."""

    unit: ClassVar[str] = "m"

    def compute(self, run: FinishedRun) -> float | None:
        return benchmr.length(points(run))


class MaxCurvature(Metric):
    """Maximum curvature (1/m): the largest 1/R of the circle through Bench-MR's point triples."""

    unit: ClassVar[str] = "1/m"

    def compute(self, run: FinishedRun) -> float | None:
        return benchmr.max_curvature(points(run))


class NormalizedCurvature(Metric):
    """Normalized curvature: the triples' curvature times their length, summed along the path."""

    def compute(self, run: FinishedRun) -> float | None:
        return benchmr.normalized_curvature(points(run))


class AngleOverLength(Metric):
    """Angle over length (rad/m): total absolute yaw change divided by the path length."""

    unit: ClassVar[str] = "rad/m"

    def compute(self, run: FinishedRun) -> float | None:
        return benchmr.aol(points(run))


@dataclass(frozen=True)
class CuspParams:
    """Bench-MR's cusp threshold."""

    angle: float = param(60.0, "a yaw change larger than this (degrees) is a cusp", low=0.0, high=180.0)


class Cusps(Metric):
    """Cusps: how many times the path's direction of travel changes by more than 60 degrees."""

    Params: ClassVar[type] = CuspParams
    integer: ClassVar[bool] = True

    def compute(self, run: FinishedRun) -> float | None:
        return float(benchmr.cusps(points(run), math.radians(self.params.angle)))
