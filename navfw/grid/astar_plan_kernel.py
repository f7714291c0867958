"""A whole grid A* plan in one compiled call (numba): endpoint check, search, trace, world points.

What `GridPlanner.plan` of astar, dijkstra and weighted-astar runs (navfw.grid.fused), so a plan
enters compiled code once: each array argument of a numba call costs about 0.1-0.2 us to unbox,
and a plan used to make three calls (search, trace, centres) of up to 18 arguments. The search
is navfw.grid.astar_kernel.search itself and the path its `trace` converted by
navfw.grid.path_kernel.centers, so every plan is the one those give. Imported only when a
fused A* plan runs.
"""

from __future__ import annotations

# The statuses (compiled_search.drive reads BUDGET, FULL, PAUSED off this module too).
from navfw.grid.astar_kernel import BUDGET, FULL, NO_PATH, PAUSED, SOLVED, search, trace  # noqa: F401
from navfw.grid.jit import cache_enabled, import_numba
from navfw.grid.path_kernel import centers
from navfw.grid.plan_steps import (F_FAMILY, F_RES, F_XMIN, F_YMIN, I_FAMILY, I_NX, I_NY, S_PLAN,
                                   begin, no_points)

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

#: The family's `ints` slots (heuristic code, corner rule, expansion budget) and `floats` slots
#: (diagonal cost, the heuristic's D2, the heuristic weight): navfw.grid.search._astar_settings.
I_HCODE, I_CORNER, I_MAX_EXPANSIONS = I_FAMILY, I_FAMILY + 1, I_FAMILY + 2
F_DIAG, F_D2, F_WEIGHT = F_FAMILY, F_FAMILY + 1, F_FAMILY + 2

_SIG = ("float64[:, ::1](boolean[::1], float64[::1], int64[::1], float64[::1], float64, float64, "
        "float64, float64, int64, boolean, int32[::1], float64[::1], float64[::1], int64[::1])")


@numba.njit(_SIG, **_JIT)
def plan(blocked, cost, ints, floats, x, y, u, v, stop_at, resume, ibuf, g, heap, st):
    """Plan from world point (x, y) to (u, v): the path's world points when solved, else none.

    st[S_PLAN] says how it ended: NOT_FREE (an endpoint outside the bounds or blocked: nothing
    searched), or astar_kernel's status (PAUSED or FULL: call again with `resume`, a later
    `stop_at`, and after FULL a bigger heap). The workspace arrays are astar_kernel.search's."""
    nx, ny = ints[I_NX], ints[I_NY]
    go, s, t = begin(blocked, nx, ny, floats, x, y, u, v, resume, st)
    if not go:
        return no_points()
    status = search(blocked, cost, nx, ny, s, t, floats[F_DIAG], ints[I_HCODE], floats[F_D2],
                    floats[F_WEIGHT], ints[I_CORNER] != 0, ints[I_MAX_EXPANSIONS], stop_at, resume,
                    ibuf, g, heap, st)
    st[S_PLAN] = status
    if status != SOLVED:
        return no_points()
    n = ibuf.shape[0] // 4
    return centers(trace(ibuf[n:2 * n], t, nx), floats[F_XMIN], floats[F_YMIN], floats[F_RES])
