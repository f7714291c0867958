"""What several metric plugins read of one run, computed once per run (FinishedRun.memo)."""

from __future__ import annotations

import math

import numpy as np

from navfw.pathmetrics import benchmr
from navfw.pose import Pose
from navfw.types import FinishedRun, Problem


def benchmr_rows(run: FinishedRun) -> np.ndarray:
    """The run's path rows interpolated as Bench-MR does (headings kept)."""
    return run.memo("benchmr_rows", lambda: benchmr.interpolated(run.path))


def benchmr_points(run: FinishedRun) -> np.ndarray:
    """The run's path interpolated as Bench-MR does, (x, y) only."""
    return benchmr_rows(run)[:, :2]


def clearances(run: FinishedRun) -> np.ndarray:
    """World.clearance at every interpolated row: the footprint at the row's heading, or, for a
    path without headings, the footprint's bounding disc (what such paths are planned for)."""
    def measure() -> np.ndarray:
        rows = benchmr_rows(run)
        fp = run.footprint if rows.shape[1] == 3 else Problem(
            run.world, Pose(0.0, 0.0), Pose(0.0, 0.0), footprint=run.footprint).planar_footprint
        return np.asarray(run.world.clearances(rows, fp), dtype=float)
    return run.memo("clearances", measure)


def tracking(run: FinishedRun) -> tuple[float, float] | None:
    """(mean, max) distance of the driven positions to the solved plans' paths."""
    from navfw.pathmetrics.tracking import tracking_error

    def measure():
        found = tracking_error(run.trajectory, [plan.path for plan in (run.plans or [run.plan]) if plan.solved])
        # a drive that overflowed (diverged) has no finite distance to its plan: no value
        if found is None:
            return None
        return tuple(float(v) if np.isfinite(v) else None for v in found)
    return run.memo("tracking", measure)


def finite_or_none(value: float | None) -> float | None:
    """None for a value a diverged drive overflowed (the mean of 1e308s is inf): not defined."""
    return value if value is not None and math.isfinite(value) else None
