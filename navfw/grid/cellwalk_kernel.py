"""Compiled (numba) twin of navfw.grid.cellwalk.walk_integral: the same walk, the same floats.

Used by Theta*'s compiled core (navfw.grid.theta_kernel.segment_cost) and by the compiled
terrain integral (navfw.grid.terrain_kernel). Grids are flat row-major arrays (iy * nx + ix);
an empty `blocked` means no blocked cells to check.
"""

from __future__ import annotations

import math

from navfw.grid.jit import cache_enabled, import_numba

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")


@numba.njit(inline="always")
def _at(cost, nx, ny, x, y, offset):
    return cost[offset + min(max(y, 0), ny - 1) * nx + min(max(x, 0), nx - 1)]


@numba.njit(**_JIT)
def walk_integral(u0, v0, u1, v1, length, cost, offset, nx, ny, blocked, corner_cutting):
    """cellwalk.walk_integral: the integral of the cost layer cost[offset:offset + nx*ny]
    along (u0, v0) -> (u1, v1) in cell units, times `length`; inf on entering a blocked cell."""
    du = u1 - u0
    dv = v1 - v0
    if du == 0.0 and dv == 0.0:
        return 0.0
    check = blocked.shape[0] > 0
    x = int(math.floor(u0))
    y = int(math.floor(v0))
    sx = 1 if du > 0 else -1
    sy = 1 if dv > 0 else -1
    line_x = x + 1 if du > 0 else x
    line_y = y + 1 if dv > 0 else y
    tx = (line_x - u0) / du if du != 0.0 else math.inf
    ty = (line_y - v0) / dv if dv != 0.0 else math.inf
    weighted = 0.0
    t_prev = 0.0
    while tx < 1.0 or ty < 1.0:
        if tx < ty:
            t = tx
            nxt_x = x + sx
            nxt_y = y
            line_x += sx
            tx = (line_x - u0) / du
        elif ty < tx:
            t = ty
            nxt_x = x
            nxt_y = y + sy
            line_y += sy
            ty = (line_y - v0) / dv
        else:
            if check and not corner_cutting and (blocked[y * nx + x + sx] or blocked[(y + sy) * nx + x]):
                return math.inf
            t = tx
            nxt_x = x + sx
            nxt_y = y + sy
            line_x += sx
            line_y += sy
            tx = (line_x - u0) / du
            ty = (line_y - v0) / dv
        if check and blocked[nxt_y * nx + nxt_x]:
            return math.inf
        weighted += (t - t_prev) * _at(cost, nx, ny, x, y, offset)
        t_prev = t
        x = nxt_x
        y = nxt_y
    return (weighted + (1.0 - t_prev) * _at(cost, nx, ny, x, y, offset)) * length
