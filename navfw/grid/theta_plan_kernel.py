"""A whole Theta* plan in one compiled call (numba): endpoint check, search, the turning cells
and their world points.

What `GridPlanner.plan` of theta-star runs (navfw.grid.fused); see navfw.grid.astar_plan_kernel
for why one call. The search is navfw.grid.theta_kernel.search itself, the path the cells
navfw.grid.compiled_search.trace(parent, goal, nx, stop=-2) lists (`rooted_trace`), converted by
navfw.grid.path_kernel.centers, so every plan is the one theta_star gives. Imported only when a
fused Theta* plan runs.
"""

from __future__ import annotations

from navfw.grid.jit import cache_enabled, import_numba
from navfw.grid.path_kernel import centers, chain
from navfw.grid.plan_steps import (F_RES, F_XMIN, F_YMIN, I_FAMILY, I_NX, I_NY, S_PLAN, begin,
                                   no_points)
# The statuses (compiled_search.drive reads BUDGET, FULL, PAUSED off this module too).
from navfw.grid.theta_kernel import BUDGET, FULL, NO_PATH, PAUSED, SOLVED, search  # noqa: F401

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

#: The family's `ints` slots: the corner rule, the heuristic (1: Euclidean, 0: zero) and the
#: expansion budget.
I_CORNER, I_EUCLIDEAN, I_MAX_EXPANSIONS = I_FAMILY, I_FAMILY + 1, I_FAMILY + 2

_SIG = ("float64[:, ::1](boolean[::1], float64[::1], int64[::1], float64[::1], float64, float64, "
        "float64, float64, int64, boolean, int32[::1], float64[::1], float64[::1], int64[::1])")


@numba.njit("int64[:, ::1](int32[::1], int64, int64)", **_JIT)
def rooted_trace(parent, goal, nx):
    """The (ix, iy) cells from the start to `goal` along `parent` links, where the start is its
    own parent (Theta*'s): compiled_search.trace(parent, goal, nx, stop=-2)."""
    return chain(parent, goal, nx, True)


@numba.njit(_SIG, **_JIT)
def plan(blocked, cost, ints, floats, x, y, u, v, stop_at, resume, ibuf, g, heap, st):
    """Plan from world point (x, y) to (u, v) as navfw.grid.astar_plan_kernel.plan does, with
    Theta*: `ibuf` holds the workspace's mark, parent and order."""
    nx, ny = ints[I_NX], ints[I_NY]
    go, s, t = begin(blocked, nx, ny, floats, x, y, u, v, resume, st)
    if not go:
        return no_points()
    n = ibuf.shape[0] // 3
    parent = ibuf[n:2 * n]
    status = search(blocked, cost, nx, ny, s, t, ints[I_CORNER] != 0, ints[I_EUCLIDEAN] != 0,
                    ints[I_MAX_EXPANSIONS], stop_at, resume, ibuf[0:n], parent, g,
                    ibuf[2 * n:3 * n], heap, st)
    st[S_PLAN] = status
    if status != SOLVED:
        return no_points()
    return centers(rooted_trace(parent, t, nx), floats[F_XMIN], floats[F_YMIN], floats[F_RES])
