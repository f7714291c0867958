"""The bare compiled calls a grid plan cannot avoid, for the benchmarks that measure what a plan
costs beyond them (grid_plan_steps.py, grid_api_overhead.py).

For a query on a grid: the family's compiled search (navfw.grid.astar_kernel, jps_kernel or
theta_kernel `search`, with every array passed as its own argument, as `search()` calls it, to
the end with no deadline stretches) and its compiled path trace (A*'s `trace`, JPS's
`fill_path`, Theta*'s `rooted_trace`). No endpoint check, no world points, no Plan.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from navfw.grid import compiled_search, search
from navfw.grid.jps import compiled_tables


def kernel_call(planner: Any, grid: Any, s: tuple[int, int], g: tuple[int, int]) -> Callable[[], None]:
    """A call running the planner's compiled search from cell `s` to cell `g` and its trace
    (the family is the planner's `fused_core`: astar, jps or theta)."""
    family = type(planner).fused_core
    nx, ny = grid.nx, grid.ny
    flat = grid.blocked.reshape(-1)
    start, goal = s[1] * nx + s[0], g[1] * nx + g[0]
    o = planner.options()
    no_stop = compiled_search.NO_STOP
    cost = np.empty(0, dtype=np.float64) if grid.cost is None else grid.cost.reshape(-1)
    if family == "astar":
        kernel = compiled_search.load("astar_kernel")
        ws = compiled_search.workspace("astar", nx * ny, indexed=True)
        diag, code, d2, weight, corner, budget = search._astar_settings(o)

        def call() -> None:
            kernel.search(flat, cost, nx, ny, start, goal, diag, code, d2, weight, corner, budget,
                          no_stop, False, ws.ibuf, ws.g, ws.heap, ws.st)
            kernel.trace(ws.parent, goal, nx)
        return call
    if family == "jps":
        kernel = compiled_search.load("jps_kernel")
        ws = compiled_search.workspace("jps", nx * ny)
        tables = compiled_tables(grid, kernel).tables
        code, d2 = search._heuristic_code(o.heuristic, o.diagonal_cost)

        def call() -> None:
            kernel.search(flat, nx, ny, *tables, start, goal, code, d2, int(o.max_expansions),
                          no_stop, False, ws.mark, ws.parent, ws.g, ws.order, ws.heap, ws.st)
            kernel.fill_path(ws.parent, goal, nx)
        return call
    if family == "theta":
        kernel = compiled_search.load("theta_kernel")
        trace = compiled_search.load("theta_plan_kernel").rooted_trace
        ws = compiled_search.workspace("theta", nx * ny)
        euclidean = o.heuristic == "euclidean"

        def call() -> None:
            kernel.search(flat, cost, nx, ny, start, goal, bool(o.corner_cutting), euclidean,
                          int(o.max_expansions), no_stop, False, ws.mark, ws.parent, ws.g,
                          ws.order, ws.heap, ws.st)
            trace(ws.parent, goal, nx)
        return call
    raise SystemExit(f"{type(planner).__name__} has no fused compiled core")
