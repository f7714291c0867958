"""Hybrid-A* on the world's grid (Dolgov et al.; nav2 Smac Hybrid-A*): (x, y, heading bin)
search with minimum-turning-radius primitives and an analytic Dubins / Reeds-Shepp shot."""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from navfw.se2.planning import Primitives, SE2GridPlanner


def hybrid_primitives(radius: float, resolution: float, bins: int, reverse: bool) -> Primitives:
    """Straight, left and right arcs (and their reverses) turning by a whole number of heading
    bins, the smallest such arc whose chord is at least one cell diagonal (as nav2 does)."""
    bin_size = 2.0 * math.pi / bins
    chord = math.sqrt(2.0) * resolution
    angle = 2.0 * math.asin(min(1.0, chord / (2.0 * radius)))
    increments = max(1, math.ceil(angle / bin_size - 1e-9))
    arc = increments * bin_size * radius
    steer, lengths = [], []
    for direction in ((1.0, -1.0) if reverse else (1.0,)):
        for s in (0, 1, -1):
            steer.append([s])
            lengths.append([direction * arc])
    table_steer = np.array(steer * bins, dtype=np.int64)
    table_len = np.array(lengths * bins, dtype=float)
    start = np.arange(bins + 1, dtype=np.int64) * len(steer)
    return Primitives(start, table_steer, table_len, np.arange(bins, dtype=np.int64), bins)


class HybridAStar(SE2GridPlanner):
    """Hybrid-A*: kinematically feasible SE(2) paths on the grid (forward, or with reverse)."""

    mask_bins: ClassVar[int] = 72

    def primitives(self, radius: float, resolution: float, reverse: bool) -> Primitives:
        key = ("prims", radius, resolution, reverse)
        if key not in self._cache:
            self._cache[key] = hybrid_primitives(radius, resolution, self.mask_bins, reverse)
        return self._cache[key]

    def default_state_cell(self, prims: Primitives, resolution: float) -> float:
        """The primitives' length: every expansion then leaves its node's cell, and poses the
        search reaches along different routes merge. With the grid's own cells (a primitive
        is 2.5 of them on the 0.05 m warehouse at r_min 0.73 m) they almost never did, and a
        start or goal facing the wrong way in an aisle, where every heading of a multi-point
        turn has f below the turned-around path's, expanded 20-47k nodes (0.3-1.8 s) instead
        of 5-9k."""
        return float(np.abs(prims.lengths[:, 0]).max())
