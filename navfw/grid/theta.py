"""Theta* (Nash, Daniel, Koenig and Felner, 2007): the compiled search and its readable reference.

`theta_star` runs the compiled core (navfw.grid.theta_kernel): the expansions, path and cost of
`theta_star_reference`, the readable version (used with NAVFW_PURE_PYTHON=1). The planner
`theta-star` (navfw.planners.theta_star) registers the class.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid import compiled_search, core_choice, search
from navfw.grid.frontier import Frontier
from navfw.grid.lineofsight import SightChecker
from navfw.grid.search import NEIGHBOURS, SQRT2, SearchResult
from navfw.compile_clock import planning_clock

_EMPTY = np.empty(0, dtype=np.float64)


def theta_star(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int],
               cost: np.ndarray | None = None, *, corner_cutting: bool = True,
               euclidean: bool = True, max_expansions: int = 0,
               deadline: float = math.inf) -> SearchResult:
    """Basic Theta* between two free cells in the compiled core (`theta_star_reference`'s
    expansions, path and cost); `path` holds the turning cells, cost in cell units."""
    kernel = compiled_search.load("theta_kernel", blocked.size)
    if kernel is None:
        return core_choice.timed_reference(lambda: theta_star_reference(
            blocked, start, goal, cost, corner_cutting=corner_cutting, euclidean=euclidean,
            max_expansions=max_expansions, deadline=deadline))
    ny, nx = blocked.shape
    for name, (x, y) in (("start", start), ("goal", goal)):
        if not (0 <= x < nx and 0 <= y < ny):
            raise ValueError(f"{name} cell ({x}, {y}) is outside the {nx}x{ny} grid")
    flat = compiled_search.flat_blocked(blocked)
    flat_cost = _EMPTY if cost is None else np.ascontiguousarray(cost, dtype=np.float64).reshape(-1)
    ws = compiled_search.workspace("theta", nx * ny)
    s, t = int(start[1]) * nx + int(start[0]), int(goal[1]) * nx + int(goal[0])

    def call(stop_at: int, resume: bool) -> int:
        return kernel.search(flat, flat_cost, nx, ny, s, t, bool(corner_cutting), bool(euclidean),
                             int(max_expansions), stop_at, resume, ws.mark, ws.parent, ws.g,
                             ws.order, ws.heap, ws.st)

    status = compiled_search.drive(kernel, call, ws, deadline)
    expanded = ws.st.item(kernel.S_EXPANDED)
    order = ws.order[:expanded].copy()
    if status == kernel.SOLVED:
        path = np.array(compiled_search.trace(ws.parent, t, nx, stop=-2), dtype=np.int64)
        return search.SortedClosedResult.solved(path, ws.g.item(t), expanded, order, nx)
    if status == kernel.BUDGET:
        return search.SortedClosedResult("timeout", expanded=expanded, order=order, nx=nx)
    return search.SortedClosedResult("no_path", expanded=expanded, order=order, nx=nx)


def theta_star_reference(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int],
                         cost: np.ndarray | None = None, *, corner_cutting: bool = True,
                         euclidean: bool = True, max_expansions: int = 0,
                         deadline: float = math.inf) -> SearchResult:
    """Basic Theta* between two free cells; `path` holds the turning cells, cost in cell units."""
    ny, nx = blocked.shape
    sight = SightChecker(blocked, cost, corner_cutting)
    rows, costs = sight.rows, sight.costs
    gx, gy = goal

    def h(x: int, y: int) -> float:
        return math.sqrt((x - gx) ** 2 + (y - gy) ** 2) if euclidean else 0.0

    def step(c: tuple[int, int], x: int, y: int, diagonal: bool) -> float:
        base = SQRT2 if diagonal else 1.0
        if costs is None:
            return base
        return base * 0.5 * (costs[c[1]][c[0]] + costs[y][x])

    frontier = Frontier(start, h(*start), start_parent=start)
    g, parent, closed = frontier.g, frontier.parent, frontier.closed
    while (popped := frontier.pop()) is not None:
        cell, g_cur = popped
        expanded = frontier.expanded
        if cell == goal:
            path = [goal]
            while path[-1] != start:
                path.append(parent[path[-1]])
            return SearchResult("solved", np.array(path[::-1], dtype=np.int64), g_cur, expanded,
                                frontier.closed_cells())
        if (max_expansions and expanded >= max_expansions) or \
                (expanded & 1023 == 0 and planning_clock() > deadline):
            return SearchResult("timeout", expanded=expanded, closed=frontier.closed_cells())
        cx, cy = cell
        up = parent[cell]
        g_up = g[up]
        for dx, dy in NEIGHBOURS:
            x, y = cx + dx, cy + dy
            if not (0 <= x < nx and 0 <= y < ny) or rows[y][x] or (x, y) in closed:
                continue
            diagonal = bool(dx and dy)
            if diagonal and not corner_cutting and (rows[cy][x] or rows[y][cx]):
                continue
            best = g_cur + step(cell, x, y, diagonal)
            best_parent = cell
            nxt = (x, y)
            known = g.get(nxt, math.inf)
            # The shortcut from the parent costs at least its length (terrain costs are >= 1):
            # look for it only when that could beat both the grid step and nxt's current g.
            if up != cell and g_up + math.sqrt((x - up[0]) ** 2 + (y - up[1]) ** 2) < min(best, known) - 1e-12:
                through = sight.cost(up, nxt)
                if g_up + through < best - 1e-12:
                    best, best_parent = g_up + through, up
            frontier.improve(nxt, best, h(x, y), best_parent)
    return SearchResult("no_path", expanded=frontier.expanded, closed=frontier.closed_cells())
