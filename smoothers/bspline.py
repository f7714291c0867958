"""B-spline smoothing as OMPL's PathSimplifier::smoothBSpline does it: subdivide the path, then
move every interior row halfway towards the midpoint of its neighbours (one corner-cutting
step of a uniform B-spline), keeping a move only where both motions it changes are free."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from navfw.interfaces import Smoother
from navfw.params import param
from navfw.smoothing.checks import PathChecker
from navfw.types import Problem


@dataclass(frozen=True)
class BSplineParams:
    """OMPL's smoothBSpline(maxSteps, minChange)."""

    steps: int = param(5, "smoothing rounds (OMPL's maxSteps)", low=1, high=50)
    min_change: float = param(1e-4, "stop when no row moves more than this (m)", low=0.0)
    max_rows: int = param(5000, "stop subdividing beyond this many rows", low=3)


class BSpline(Smoother):
    """B-spline smoothing (OMPL's smoothBSpline): rounded corners, every changed segment re-checked."""

    Params: ClassVar[type] = BSplineParams

    def smooth(self, path: np.ndarray, problem: Problem, rng: np.random.Generator) -> np.ndarray:
        rows = np.asarray(path, dtype=float)
        checker = PathChecker(problem, rows.shape[1])
        for _ in range(self.params.steps):
            if 2 * len(rows) - 1 <= self.params.max_rows:
                rows = subdivide(rows, checker)
            moved = 0.0
            for i in range(1, len(rows) - 1):
                target = blend(rows[i], blend(rows[i - 1], rows[i + 1], 0.5), 0.5)
                if (checker.pose_hit(target) is None and checker.motion_hit(rows[i - 1], target) is None
                        and checker.motion_hit(target, rows[i + 1]) is None):
                    moved = max(moved, math.dist(rows[i][:2], target[:2]))
                    rows[i] = target
            if moved <= self.params.min_change:
                break
        return rows


def blend(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    """The row at fraction t from a to b (a heading turns the short way)."""
    out = a + (b - a) * t
    if len(a) == 3:
        turn = math.atan2(math.sin(b[2] - a[2]), math.cos(b[2] - a[2]))
        out[2] = math.atan2(math.sin(a[2] + turn * t), math.cos(a[2] + turn * t))
    return out


def subdivide(rows: np.ndarray, checker: PathChecker) -> np.ndarray:
    """The rows with the midpoint of every segment inserted (OMPL's PathGeometric::subdivide),
    except a midpoint the world calls blocked (a grid path's diagonal step through the corner
    of two blocked cells: free as a motion, its midpoint on the blocked corner)."""
    out = [rows[0]]
    for a, b in zip(rows[:-1], rows[1:]):
        mid = blend(a, b, 0.5)
        if checker.pose_hit(mid) is None:
            out.append(mid)
        out.append(b)
    return np.asarray(out)
