"""Hybrid-A*'s motion primitives: straight, left and right arcs turning by whole heading bins.
The planner `hybrid-astar` (navfw.planners.hybrid_astar) registers the class.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.se2.planning import Primitives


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
    return Primitives(start, table_steer, table_len, np.arange(bins, dtype=np.int64), bins,
                      np.arange(bins) * bin_size)
