"""The steps a fused grid plan call takes around its search (numba helpers, inlined).

A fused call (navfw.grid.astar_plan_kernel, jps_plan_kernel, theta_plan_kernel) is a whole grid
plan in one entry from Python: the endpoint check, the search, the path trace and the path's
world points. Its settings come in two small arrays made once per planner, world and footprint
(navfw.grid.fused): `ints` (slots I_*, then the family's own) and `floats` (slots F_*, then the
family's own). What it found goes into the search's state array `st` beside the resumable
search's slots (navfw.grid.resumable): S_PLAN, the search status or NOT_FREE, and S_GOAL, the
goal's flat cell (its g is the path's cost). Imported only by compiled kernels.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.jit import import_numba
from navfw.grid.resumable import STATE_SLOTS

numba = import_numba()

#: `ints` slots: the grid's columns and rows.
I_NX, I_NY = 0, 1
#: The first `ints` slot a family uses for its own settings.
I_FAMILY = 2
#: `floats` slots: the grid's origin and cell size, then the world bounds both endpoints must lie in.
F_XMIN, F_YMIN, F_RES, F_BXMIN, F_BXMAX, F_BYMIN, F_BYMAX = range(7)
#: The first `floats` slot a family uses for its own settings.
F_FAMILY = 7
#: `st` slots the fused call writes: its outcome and the goal's flat cell.
S_PLAN, S_GOAL = STATE_SLOTS, STATE_SLOTS + 1
#: S_PLAN when an endpoint is outside the bounds or in a blocked cell: the caller asks the
#: world (navfw.defaults.validate_endpoints), which words the message.
NOT_FREE = -1


@numba.njit(inline="always")
def cell_at(x, y, nx, ny, floats):
    """The flat index of the grid cell holding (x, y), clamped into the grid: the arithmetic
    of OccupancyGrid.clamped_cell_of."""
    res = floats[F_RES]
    ix = math.floor((x - floats[F_XMIN]) / res + 1e-9)
    iy = math.floor((y - floats[F_YMIN]) / res + 1e-9)
    ix = 0 if ix < 0 else nx - 1 if ix >= nx else ix
    iy = 0 if iy < 0 else ny - 1 if iy >= ny else iy
    return iy * nx + ix


@numba.njit(inline="always")
def free_endpoints(blocked, nx, ny, floats, x, y, u, v):
    """(both free, start cell, goal cell): (x, y) and (u, v) inside the bounds and in free
    cells, as navfw.grid.planner.native_endpoints decides."""
    bxmin, bxmax, bymin, bymax = floats[F_BXMIN], floats[F_BXMAX], floats[F_BYMIN], floats[F_BYMAX]
    if not (bxmin <= x <= bxmax and bymin <= y <= bymax and bxmin <= u <= bxmax
            and bymin <= v <= bymax):
        return False, 0, 0
    s = cell_at(x, y, nx, ny, floats)
    t = cell_at(u, v, nx, ny, floats)
    return not (blocked[s] or blocked[t]), s, t


@numba.njit(inline="always")
def begin(blocked, nx, ny, floats, x, y, u, v, resume, st):
    """(search, start cell, goal cell) of a fused call: a fresh plan checks its endpoints
    (`free_endpoints`; not free: S_PLAN = NOT_FREE and no search) and keeps the goal in
    st[S_GOAL], where a resumed one finds it."""
    if resume:
        return True, 0, st[S_GOAL]
    free, s, t = free_endpoints(blocked, nx, ny, floats, x, y, u, v)
    if not free:
        st[S_PLAN] = NOT_FREE
        return False, s, t
    st[S_GOAL] = t
    return True, s, t


@numba.njit(inline="always")
def no_points():
    """The world points of a plan without a path."""
    return np.empty((0, 2), dtype=np.float64)
