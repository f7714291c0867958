"""Hybrid-A* on the world's grid (Dolgov et al.; nav2 Smac Hybrid-A*): (x, y, heading bin)
search with minimum-turning-radius primitives and an analytic Dubins / Reeds-Shepp shot."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from navfw.se2.planning import Primitives, SE2GridPlanner
# Moved in navfw 0.3; re-exported so that 0.2 imports keep working.
from navfw.se2.hybrid import hybrid_primitives  # noqa: F401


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
