"""A whole jump point search plan in one compiled call (numba): endpoint check, search, the
path's cells and its world points.

What `GridPlanner.plan` of jps runs (navfw.grid.fused); see navfw.grid.astar_plan_kernel for why
one call. The search is navfw.grid.jps_kernel.search itself and the path its `fill_path`
converted by navfw.grid.path_kernel.centers, so every plan is the one those give. Imported only
when a fused JPS plan runs.
"""

from __future__ import annotations

from navfw.grid.jit import cache_enabled, import_numba
# The statuses (compiled_search.drive reads BUDGET, FULL, PAUSED off this module too).
from navfw.grid.jps_kernel import BUDGET, FULL, NO_PATH, PAUSED, SOLVED, fill_path, search  # noqa: F401
from navfw.grid.path_kernel import centers
from navfw.grid.plan_steps import (F_FAMILY, F_RES, F_XMIN, F_YMIN, I_FAMILY, I_NX, I_NY, S_PLAN,
                                   begin, no_points)

numba = import_numba()
_JIT = dict(cache=cache_enabled(), nogil=True, boundscheck=False, error_model="numpy")

#: The family's `ints` slots (heuristic code, expansion budget) and `floats` slot (the
#: heuristic's D2).
I_HCODE, I_MAX_EXPANSIONS = I_FAMILY, I_FAMILY + 1
F_D2 = F_FAMILY

_SIG = ("float64[:, ::1](boolean[::1], int32[::1], int64[::1], float64[::1], float64, float64, "
        "float64, float64, int64, boolean, int32[::1], float64[::1], float64[::1], int64[::1])")


@numba.njit(_SIG, **_JIT)
def plan(blocked, tables, ints, floats, x, y, u, v, stop_at, resume, ibuf, g, heap, st):
    """Plan from world point (x, y) to (u, v) as navfw.grid.astar_plan_kernel.plan does, with
    JPS: `tables` holds the four next-stop tables (east, west, north, south) one after the
    other (navfw.grid.jps.CompiledTables), `ibuf` the workspace's mark, parent and order."""
    nx, ny = ints[I_NX], ints[I_NY]
    cells = nx * ny
    go, s, t = begin(blocked, nx, ny, floats, x, y, u, v, resume, st)
    if not go:
        return no_points()
    n = ibuf.shape[0] // 3
    parent = ibuf[n:2 * n]
    status = search(blocked, nx, ny, tables[0:cells], tables[cells:2 * cells],
                    tables[2 * cells:3 * cells], tables[3 * cells:4 * cells], s, t, ints[I_HCODE],
                    floats[F_D2], ints[I_MAX_EXPANSIONS], stop_at, resume, ibuf[0:n], parent, g,
                    ibuf[2 * n:3 * n], heap, st)
    st[S_PLAN] = status
    if status != SOLVED:
        return no_points()
    return centers(fill_path(parent, t, nx), floats[F_XMIN], floats[F_YMIN], floats[F_RES])
