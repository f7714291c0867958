"""The compiled inner loop of lattice primitive generation: for one start heading and one
target heading, the shortest one-way-turning Dubins path to any lattice cell in reach."""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.jit import cache_enabled, import_numba
from navfw.se2 import curves

numba = import_numba()


@numba.njit(cache=cache_enabled())
def best_turn(th, th_goal, ax, ay, reach, resolution, radius, turn):
    """(found, steer (3,), lengths (3,) metres) of the shortest Dubins path from (0, 0, th) to
    a cell (dx, dy) ahead of direction (ax, ay) at heading th_goal, turning one way by at most
    |turn| in total."""
    steer = np.zeros(5, dtype=np.int64)
    lengths = np.zeros(5)
    best = math.inf
    best_s = np.zeros(3, dtype=np.int64)
    best_l = np.zeros(3)
    for dx in range(-reach, reach + 1):
        for dy in range(-reach, reach + 1):
            if dx * ax + dy * ay <= 0:
                continue
            x, y, phi = curves.relative(0.0, 0.0, th, dx * resolution, dy * resolution,
                                        th_goal, radius)
            total = curves.dubins(x, y, phi, steer, lengths) * radius
            if total >= best:
                continue
            turned = 0.0
            sign = 0
            mixed = False
            for i in range(3):
                if steer[i] != 0 and lengths[i] > 1e-9:
                    turned += lengths[i]
                    if sign != 0 and steer[i] != sign:
                        mixed = True
                    sign = steer[i]
            if mixed or sign == 0 or turned > abs(turn) + 1e-6:
                continue
            best = total
            for i in range(3):
                best_s[i] = steer[i]
                best_l[i] = lengths[i] * radius
    return best < math.inf, best_s, best_l
