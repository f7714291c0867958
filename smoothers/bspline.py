"""B-spline smoothing as OMPL's PathSimplifier::smoothBSpline does it: subdivide the path, then
move every interior row halfway towards the midpoint of its neighbours (one corner-cutting
step of a uniform B-spline), keeping a move only where both motions it changes are free."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from navfw.interfaces import Smoother
from navfw.params import param
from navfw.smoothing.bspline import smooth_bspline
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
        p = self.params
        return smooth_bspline(rows, PathChecker(problem, rows.shape[1]), p.steps, p.min_change, p.max_rows)
