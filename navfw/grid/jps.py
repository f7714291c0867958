"""Jump point search (Harabor and Grastien, 2011): the next-stop tables, the compiled search and
its readable reference.

`jump_point_search` runs the compiled core (navfw.grid.jps_kernel), which expands exactly the
jump points of `jump_point_search_reference`. The planner `jps` (navfw.planners.jps) registers
the class and documents the algorithm's requirements.
"""

from __future__ import annotations

import weakref

import numpy as np

from navfw.grid import OccupancyGrid, compiled_search, core_choice, search
from navfw.grid.frontier import Frontier
from navfw.grid.search import SQRT2, SearchOptions, SearchResult, _heuristic_code
from navfw.compile_clock import planning_clock

_ALL_DIRECTIONS = ((1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1))


class JumpTables:
    """Per grid: for each straight direction, the next cell at which a straight scan stops.

    stop_e[iy, ix] is the smallest ix' >= ix whose cell (ix', iy) is blocked or has a forced
    neighbour when entered moving east (nx when none); likewise west (largest, -1 when none),
    north and south along columns.
    """

    def __init__(self, blocked: np.ndarray) -> None:
        self.blocked = blocked
        ny, nx = blocked.shape
        pad = np.ones((ny + 2, nx + 2), dtype=bool)
        pad[1:-1, 1:-1] = blocked
        free = ~pad

        def at(ddx: int, ddy: int) -> np.ndarray:      # pad shifted: value at (ix+ddx, iy+ddy)
            return pad[1 + ddy:ny + 1 + ddy, 1 + ddx:nx + 1 + ddx]

        def free_at(ddx: int, ddy: int) -> np.ndarray:
            return free[1 + ddy:ny + 1 + ddy, 1 + ddx:nx + 1 + ddx]

        def forced_straight(dx: int, dy: int) -> np.ndarray:
            # Entering (x, y) moving (dx, dy): a side cell is forced when the cell behind it is blocked.
            px, py = -dy, dx                      # one perpendicular; the other is its negative
            return ((at(px - dx, py - dy) & free_at(px, py))
                    | (at(-px - dx, -py - dy) & free_at(-px, -py)))

        cols = np.arange(nx)[None, :].repeat(ny, axis=0)
        rows = np.arange(ny)[:, None].repeat(nx, axis=1)
        stop = blocked | forced_straight(1, 0)
        self.stop_e = np.minimum.accumulate(np.where(stop, cols, nx)[:, ::-1], axis=1)[:, ::-1]
        stop = blocked | forced_straight(-1, 0)
        self.stop_w = np.maximum.accumulate(np.where(stop, cols, -1), axis=1)
        stop = blocked | forced_straight(0, 1)
        self.stop_n = np.minimum.accumulate(np.where(stop, rows, ny)[::-1, :], axis=0)[::-1, :]
        stop = blocked | forced_straight(0, -1)
        self.stop_s = np.maximum.accumulate(np.where(stop, rows, -1), axis=0)
        self.rows = blocked.tolist()
        self.e, self.w = self.stop_e.tolist(), self.stop_w.tolist()
        self.n, self.s = self.stop_n.tolist(), self.stop_s.tolist()


_TABLES: "weakref.WeakKeyDictionary[OccupancyGrid, JumpTables]" = weakref.WeakKeyDictionary()


def tables_for(grid: OccupancyGrid) -> JumpTables:
    """The jump tables of a grid, built on first use and kept while the grid lives."""
    tables = _TABLES.get(grid)
    if tables is None:
        tables = _TABLES[grid] = JumpTables(grid.blocked)
    return tables


class CompiledTables:
    """JumpTables' four next-stop tables as flat int32 arrays, for the compiled core: views of
    one buffer (east, west, north, south one after the other), which a fused plan call takes
    as one argument (navfw.grid.jps_plan_kernel)."""

    def __init__(self, blocked: np.ndarray, kernel) -> None:
        ny, nx = blocked.shape
        n = nx * ny
        self.blocked = np.ascontiguousarray(blocked, dtype=np.bool_).reshape(-1)
        self.buffer = np.empty(4 * n, dtype=np.int32)
        self.tables = tuple(self.buffer[k * n:(k + 1) * n] for k in range(4))
        kernel.build_tables(self.blocked, nx, ny, *self.tables)


_COMPILED: "weakref.WeakKeyDictionary[OccupancyGrid, CompiledTables]" = weakref.WeakKeyDictionary()


def compiled_tables(grid: OccupancyGrid, kernel) -> CompiledTables:
    """The compiled jump tables of a grid, built on first use and kept while the grid lives."""
    compiled = _COMPILED.get(grid)
    if compiled is None:
        compiled = _COMPILED[grid] = CompiledTables(grid.blocked, kernel)
    return compiled


def jump_point_search(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int],
                      options: SearchOptions = SearchOptions(diagonal_cost=SQRT2, corner_cutting=False),
                      tables: JumpTables | None = None, grid: OccupancyGrid | None = None) -> SearchResult:
    """JPS between two free cells of a uniform-cost grid (no corner cutting, diagonals sqrt2),
    in the compiled core: the expansions, path and cost of `jump_point_search_reference`.
    `grid`, when given, keeps the compiled tables for later queries on it."""
    kernel = compiled_search.load("jps_kernel", blocked.size)
    if kernel is None:
        if tables is None and grid is not None:
            tables = tables_for(grid)
        return core_choice.timed_reference(
            lambda: jump_point_search_reference(blocked, start, goal, options, tables))
    ny, nx = blocked.shape
    if not (0 <= start[0] < nx and 0 <= start[1] < ny and 0 <= goal[0] < nx and 0 <= goal[1] < ny):
        raise ValueError(f"start {start} or goal {goal} is outside the {nx}x{ny} grid")
    compiled = compiled_tables(grid, kernel) if grid is not None else CompiledTables(blocked, kernel)
    code, d2 = _heuristic_code(options.heuristic, options.diagonal_cost)
    ws = compiled_search.workspace("jps", nx * ny)
    s, t = int(start[1]) * nx + int(start[0]), int(goal[1]) * nx + int(goal[0])

    def call(stop_at: int, resume: bool) -> int:
        return kernel.search(compiled.blocked, nx, ny, *compiled.tables, s, t, code, d2,
                             int(options.max_expansions), stop_at, resume, ws.mark, ws.parent,
                             ws.g, ws.order, ws.heap, ws.st)

    status = compiled_search.drive(kernel, call, ws, options.deadline)
    expanded = ws.st.item(kernel.S_EXPANDED)
    order = ws.order[:expanded].copy()
    if status == kernel.SOLVED:
        return search.SortedClosedResult.solved(kernel.fill_path(ws.parent, t, nx), ws.g.item(t),
                                                expanded, order, nx)
    if status == kernel.BUDGET:
        return search.SortedClosedResult("timeout", expanded=expanded, order=order, nx=nx)
    return search.SortedClosedResult("no_path", expanded=expanded, order=order, nx=nx)


def jump_point_search_reference(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int],
                                options: SearchOptions = SearchOptions(diagonal_cost=SQRT2,
                                                                       corner_cutting=False),
                                tables: JumpTables | None = None) -> SearchResult:
    """JPS between two free cells of a uniform-cost grid (no corner cutting, diagonals sqrt2).

    `path` is every cell of the path (jump points joined by straight/diagonal runs);
    `expanded` counts expanded jump points, `closed` lists them.
    """
    if tables is None:
        tables = JumpTables(blocked)
    ny, nx = blocked.shape
    rows = tables.rows
    E, W, N, S = tables.e, tables.w, tables.n, tables.s
    gx, gy = goal
    h = options.heuristic_fn()

    def free(x: int, y: int) -> bool:
        return 0 <= x < nx and 0 <= y < ny and not rows[y][x]

    def jump_straight(x: int, y: int, dx: int, dy: int) -> tuple[int, int] | None:
        """First jump point scanning from (x, y) (exclusive) in a straight direction."""
        if dx == 1:
            if x + 1 >= nx:
                return None
            s = E[y][x + 1]
            if gy == y and x < gx <= s:
                return goal
            return (s, y) if s < nx and not rows[y][s] else None
        if dx == -1:
            if x - 1 < 0:
                return None
            s = W[y][x - 1]
            if gy == y and s <= gx < x:
                return goal
            return (s, y) if s >= 0 and not rows[y][s] else None
        if dy == 1:
            if y + 1 >= ny:
                return None
            s = N[y + 1][x]
            if gx == x and y < gy <= s:
                return goal
            return (x, s) if s < ny and not rows[s][x] else None
        if y - 1 < 0:
            return None
        s = S[y - 1][x]
        if gx == x and s <= gy < y:
            return goal
        return (x, s) if s >= 0 and not rows[s][x] else None

    def jump_diagonal(x: int, y: int, dx: int, dy: int) -> tuple[int, int] | None:
        while True:
            if not (free(x + dx, y) and free(x, y + dy) and free(x + dx, y + dy)):
                return None
            x += dx
            y += dy
            if (x, y) == goal:
                return goal
            if jump_straight(x, y, dx, 0) is not None or jump_straight(x, y, 0, dy) is not None:
                return (x, y)

    def directions(x: int, y: int, px: int, py: int):
        """The pruned set of directions to scan from (x, y), reached from (px, py)."""
        dx = (x > px) - (x < px)
        dy = (y > py) - (y < py)
        if dx and dy:
            return ((dx, 0), (0, dy), (dx, dy))
        out = [(dx, dy)]
        for side in (1, -1):
            sx, sy = (0, side) if dx else (side, 0)          # a perpendicular
            if not free(x - dx + sx, y - dy + sy) and free(x + sx, y + sy):
                out.append((sx, sy))
                out.append((dx + sx, dy + sy))
        return out

    frontier = Frontier(start, h(abs(start[0] - gx), abs(start[1] - gy)))
    while (popped := frontier.pop()) is not None:
        cell, g_cur = popped
        expanded = frontier.expanded
        if cell == goal:
            return SearchResult("solved", _fill(frontier.parent, goal), g_cur, expanded,
                                frontier.closed_cells())
        if (options.max_expansions and expanded >= options.max_expansions) or \
                (expanded & 255 == 0 and planning_clock() > options.deadline):
            return SearchResult("timeout", expanded=expanded, closed=frontier.closed_cells())
        x, y = cell
        up = frontier.parent[cell]
        dirs = _ALL_DIRECTIONS if up is None else directions(x, y, up[0], up[1])
        for dx, dy in dirs:
            j = jump_diagonal(x, y, dx, dy) if dx and dy else jump_straight(x, y, dx, dy)
            if j is None or j in frontier.closed:
                continue
            ax, ay = abs(j[0] - x), abs(j[1] - y)
            g_new = g_cur + (SQRT2 * ax if dx and dy else float(ax + ay))
            frontier.improve(j, g_new, h(abs(j[0] - gx), abs(j[1] - gy)), cell)
    return SearchResult("no_path", expanded=frontier.expanded, closed=frontier.closed_cells())


def _fill(parent: dict, goal: tuple[int, int]) -> np.ndarray:
    """Every cell of the path: the straight or diagonal runs between consecutive jump points."""
    points = []
    node = goal
    while node is not None:
        points.append(node)
        node = parent[node]
    points.reverse()
    return _fill_points(points)


def _fill_points(points: list[tuple[int, int]]) -> np.ndarray:
    cells = [points[0]]
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        sx, sy = (x1 > x0) - (x1 < x0), (y1 > y0) - (y1 < y0)
        for k in range(1, max(abs(x1 - x0), abs(y1 - y0)) + 1):
            cells.append((x0 + k * sx, y0 + k * sy))
    return np.array(cells, dtype=np.int64)
