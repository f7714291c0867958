"""Random shortcutting: join two random rows of the path directly where the world's motion
check allows, dropping the rows between (SE(2) paths: by the shortest Dubins / Reeds-Shepp
curve of the turning radius, so the shortcut stays drivable)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from navfw.interfaces import Smoother
from navfw.params import param
from navfw.smoothing.checks import PathChecker, curve_between, polyline_length, reverses
from navfw.types import Problem


@dataclass(frozen=True)
class ShortcutParams:
    """How many shortcuts to try, and the curve radius for paths with headings."""

    iterations: int = param(200, "shortcut attempts (pairs of rows drawn at random)", low=1)
    turning_radius: float = param(0.0, "curve radius for paths with headings (m; 0 = the robot's, "
                                  "else straight shortcuts)", low=0.0)
    step: float = param(0.05, "spacing of the rows of a curved shortcut (m)", low=1e-4)


class Shortcut(Smoother):
    """Random shortcutting (seeded): replace a piece of the path by a direct, collision-free connection."""

    Params: ClassVar[type] = ShortcutParams

    def smooth(self, path: np.ndarray, problem: Problem, rng: np.random.Generator) -> np.ndarray:
        rows = np.asarray(path, dtype=float)
        checker = PathChecker(problem, rows.shape[1])
        radius = float(self.params.turning_radius)
        reverse = reverses(rows)
        for _ in range(self.params.iterations):
            if len(rows) < 3:
                break
            i, j = sorted(rng.choice(len(rows), size=2, replace=False))
            if j - i < 2:
                continue
            link = self.connection(rows[i], rows[j], radius, reverse)
            if len(link) < 2 or polyline_length(link) >= polyline_length(rows[i:j + 1]) - 1e-9:
                continue
            if not checker.rows_free(link):
                continue
            rows = np.vstack((rows[:i], link, rows[j + 1:]))
        return rows

    def connection(self, a: np.ndarray, b: np.ndarray, radius: float, reverse: bool) -> np.ndarray:
        """Rows joining a to b: a straight pair, or an SE(2) curve of `radius`."""
        if len(a) == 3 and radius > 0.0:
            return curve_between(a, b, radius, reverse, self.params.step)
        return np.vstack((a, b))
