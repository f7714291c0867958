"""The grid search core shared by the grid planners: offline A* and the online A* step.

Semantics (the homework's, kept exactly): 8-connected grid; f = g + weight * h (weight 1:
plain A*); the open node with
the lowest f is expanded first, ties broken by the lowest h, then by insertion order; a
neighbour that is closed or blocked is skipped; an open neighbour is re-parented when the
new g is lower. Orthogonal moves cost 1, diagonal moves `diagonal_cost`, both multiplied by
the destination cell's terrain cost when a cost layer is given. Without corner cutting a
diagonal move needs both orthogonal neighbours free. Cells are (ix, iy); grids `blocked[iy, ix]`.

`astar` runs a compiled kernel (navfw.grid.astar_kernel, numba, imported on first use) that
expands exactly the nodes `astar_reference`, the readable pure-Python version, expands.
Set NAVFW_PURE_PYTHON=1 to use the reference instead (also the fallback without numba).
"""

from __future__ import annotations

import functools
import heapq
import math
from dataclasses import dataclass, field

import numpy as np

from navfw.grid import compiled_search, core_choice
from navfw.grid.buffers import LARGE_GRID_CELLS
from navfw.compile_clock import planning_clock

HEURISTICS = ("auto", "octile", "chebyshev", "manhattan", "euclidean", "zero")
SQRT2 = math.sqrt(2.0)

#: Neighbour order (fixed, so that ties resolve the same way every time): E N W S, then diagonals.
NEIGHBOURS = ((1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1))


@dataclass(frozen=True)
class SearchOptions:
    """How to search: move costs, heuristic, corner rule and budgets."""

    diagonal_cost: float = 1.0
    heuristic: str = "auto"
    corner_cutting: bool = True
    max_expansions: int = 0          # 0: unlimited
    deadline: float = math.inf       # navfw.compile_clock.planning_clock() value after which it stops
    weight: float = 1.0              # f = g + weight * h (> 1: weighted A*, bounded suboptimal)

    def heuristic_fn(self):
        """h(dx, dy) for absolute cell offsets, in cell-cost units."""
        name = self.heuristic
        if name == "auto":
            d2 = self.diagonal_cost
        elif name == "octile":
            d2 = SQRT2
        elif name == "chebyshev":
            d2 = 1.0
        elif name == "manhattan":
            return lambda dx, dy: float(dx + dy)
        elif name == "euclidean":
            return lambda dx, dy: math.sqrt(dx * dx + dy * dy)
        elif name == "zero":
            return lambda dx, dy: 0.0
        else:
            raise ValueError(f"unknown heuristic {name!r}")
        return lambda dx, dy: (dx + dy) + (d2 - 2.0) * min(dx, dy)

    def heuristic_code(self) -> tuple[int, float]:
        """(kernel heuristic code, D2) for the compiled core (codes of navfw.grid.astar_kernel)."""
        d2 = {"auto": self.diagonal_cost, "octile": SQRT2, "chebyshev": 1.0}.get(self.heuristic)
        if d2 is not None:
            return 0, float(d2)
        codes = {"manhattan": 1, "euclidean": 2, "zero": 3}
        if self.heuristic not in codes:
            raise ValueError(f"unknown heuristic {self.heuristic!r}")
        return codes[self.heuristic], 0.0


@dataclass
class SearchResult:
    """Outcome of a grid search. `cost` is in cell units (multiply by the resolution)."""

    status: str                                   # "solved" | "no_path" | "timeout"
    path: np.ndarray = field(default_factory=lambda: np.empty((0, 2), dtype=np.int64))
    cost: float = math.inf
    expanded: int = 0
    #: The expanded (closed) cells as (ix, iy) rows, in expansion order.
    closed: np.ndarray = field(default_factory=lambda: np.empty((0, 2), dtype=np.int64))


def astar(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int],
          options: SearchOptions = SearchOptions(), cost: np.ndarray | None = None) -> SearchResult:
    """Offline A* from start to goal cell. Start and goal must be free cells of the grid.

    Same expansions, path and cost as `astar_reference`, from the compiled core.
    """
    kernel = _kernel(blocked.size)
    if kernel is None:
        return core_choice.timed_reference(lambda: astar_reference(blocked, start, goal, options, cost))
    ny, nx = blocked.shape
    sx, sy = int(start[0]), int(start[1])
    tx, ty = int(goal[0]), int(goal[1])
    if not (0 <= sx < nx and 0 <= sy < ny and 0 <= tx < nx and 0 <= ty < ny):
        for name, (x, y) in (("start", start), ("goal", goal)):
            if not (0 <= x < nx and 0 <= y < ny):
                raise ValueError(f"{name} cell ({x}, {y}) is outside the {nx}x{ny} grid")
    flat = compiled_search.flat_blocked(blocked)
    flat_cost = _EMPTY_COST if cost is None else np.ascontiguousarray(cost, dtype=np.float64).reshape(-1)
    ws = compiled_search.workspace("astar", nx * ny, indexed=True)
    t = ty * nx + tx
    args = (flat, flat_cost, nx, ny, sy * nx + sx, t) + _astar_settings(options)
    deadline = options.deadline
    # The first stretch called directly (most searches end in it); drive() resumes the rest.
    status = kernel.search(*args, _CHUNK if deadline != math.inf else compiled_search.NO_STOP,
                           False, ws.ibuf, ws.g, ws.heap, ws.st)
    if status >= kernel.PAUSED:
        status = compiled_search.drive(
            kernel, lambda stop_at, resume: kernel.search(*args, stop_at, resume, ws.ibuf, ws.g,
                                                          ws.heap, ws.st),
            ws, deadline, _CHUNK, status)
    expanded = ws.st.item(kernel.S_EXPANDED)
    order = ws.order[:expanded].copy()
    if status == kernel.SOLVED:
        return LazyClosedResult.solved(kernel.trace(ws.parent, t, nx), ws.g.item(t), expanded,
                                       order, nx)
    if status == kernel.BUDGET:
        return LazyClosedResult("timeout", expanded=expanded, order=order, nx=nx)
    return LazyClosedResult("no_path", expanded=expanded, order=order, nx=nx)


def astar_reference(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int],
          options: SearchOptions = SearchOptions(), cost: np.ndarray | None = None) -> SearchResult:
    """The pure-Python A* that defines the semantics; the compiled core must match it exactly."""
    ny, nx = blocked.shape
    h = options.heuristic_fn()
    gx, gy = goal
    diag = options.diagonal_cost
    g = {start: 0.0}
    parent: dict[tuple[int, int], tuple[int, int] | None] = {start: None}
    w = options.weight
    closed: set[tuple[int, int]] = set()
    order: list[tuple[int, int]] = []
    counter = 0
    h0 = h(abs(start[0] - gx), abs(start[1] - gy))
    open_heap = [(0.0 + w * h0, h0, counter, start)]
    expanded = 0
    while open_heap:
        f_cur, h_cur, _, cell = heapq.heappop(open_heap)
        if cell in closed:
            continue
        g_cur = g[cell]
        if f_cur > g_cur + w * h_cur + 1e-12:   # stale entry: the node was re-parented since
            continue
        closed.add(cell)
        order.append(cell)
        expanded += 1
        if cell == goal:
            return SearchResult("solved", _trace(parent, goal), g_cur, expanded, _cells(order))
        if options.max_expansions and expanded >= options.max_expansions:
            return SearchResult("timeout", expanded=expanded, closed=_cells(order))
        if expanded & 1023 == 0 and planning_clock() > options.deadline:
            return SearchResult("timeout", expanded=expanded, closed=_cells(order))
        cx, cy = cell
        for dx, dy in NEIGHBOURS:
            x, y = cx + dx, cy + dy
            if not (0 <= x < nx and 0 <= y < ny) or blocked[y, x] or (x, y) in closed:
                continue
            if dx and dy and not options.corner_cutting and (blocked[cy, x] or blocked[y, cx]):
                continue
            step = diag if dx and dy else 1.0
            if cost is not None:
                step *= float(cost[y, x])
            g_new = g_cur + step
            nxt = (x, y)
            if g_new < g.get(nxt, math.inf):
                g[nxt] = g_new
                parent[nxt] = cell
                h_new = h(abs(x - gx), abs(y - gy))
                counter += 1
                heapq.heappush(open_heap, (g_new + w * h_new, h_new, counter, nxt))
    return SearchResult("no_path", expanded=expanded, closed=_cells(order))


def online_step(blocked: np.ndarray, current: tuple[int, int], goal: tuple[int, int],
                closed: np.ndarray, g_current: float, options: SearchOptions = SearchOptions(),
                cost: np.ndarray | None = None) -> tuple[tuple[int, int], float] | None:
    """One step of the homework's online A*: close `current`, then of its free, unclosed
    neighbours return the one with the lowest f (then lowest h) and its g; None at a dead end.

    `closed` (bool, grid-shaped) is updated in place and persists across steps. It stays in
    Python: one call per robot step is cheap, and the headline run then never imports numba.
    f = g + options.weight * h, as in `astar`.
    """
    ny, nx = blocked.shape
    h = options.heuristic_fn()
    gx, gy = goal
    cx, cy = current
    closed[cy, cx] = True
    best: tuple[float, float, tuple[int, int], float] | None = None
    for dx, dy in NEIGHBOURS:
        x, y = cx + dx, cy + dy
        if not (0 <= x < nx and 0 <= y < ny) or blocked[y, x] or closed[y, x]:
            continue
        if dx and dy and not options.corner_cutting and (blocked[cy, x] or blocked[y, cx]):
            continue
        step = options.diagonal_cost if dx and dy else 1.0
        if cost is not None:
            step *= float(cost[y, x])
        g_new = g_current + step
        h_new = h(abs(x - gx), abs(y - gy))
        key = (g_new + options.weight * h_new, h_new)
        if best is None or key < best[:2]:
            best = (key[0], key[1], (x, y), g_new)
    if best is None:
        return None
    return best[2], best[3]


def path_cost(path: np.ndarray, diagonal_cost: float, cost: np.ndarray | None = None) -> float:
    """Cost in cell units of a cell path (each step is one 8-connected move)."""
    if len(path) < 2:
        return 0.0
    steps = np.abs(np.diff(path, axis=0))
    moves = np.where(steps.sum(axis=1) == 2, diagonal_cost, 1.0)
    if cost is not None:
        moves = moves * cost[path[1:, 1], path[1:, 0]]
    return float(moves.sum())


def _trace(parent: dict, goal: tuple[int, int]) -> np.ndarray:
    path = []
    node = goal
    while node is not None:
        path.append(node)
        node = parent[node]
    return np.array(path[::-1], dtype=np.int64)


def _cells(cells: list[tuple[int, int]]) -> np.ndarray:
    if not cells:
        return np.empty((0, 2), dtype=np.int64)
    return np.array(cells, dtype=np.int64)


# ------------------------------------------------------------------ the compiled core's plumbing

_EMPTY_COST = np.empty(0, dtype=np.float64)
_CHUNK = 1 << 16          # expansions between deadline checks (a few ms)
_KERNEL = "astar_kernel"


def load_kernel(cells: int | None = None) -> bool:
    """Load the compiled core now (from the disk cache, or compile it), so that timing a
    search afterwards measures the search only. False when the pure-Python core will run (for
    grids of `cells` cells: see navfw.grid.core_choice)."""
    return _kernel(cells) is not None


def _path_kernel():
    """navfw.grid.path_kernel (only results of compiled cores call it: numba is loaded)."""
    global _PATH_KERNEL
    if _PATH_KERNEL is None:
        from navfw.grid import path_kernel
        _PATH_KERNEL = path_kernel
    return _PATH_KERNEL


def warm_up_path() -> None:
    """Load the compiled path conversion and make its first call (compiled planners' `warm_up`:
    a timed plan then pays neither)."""
    _path_kernel().centers(np.zeros((1, 2), dtype=np.int64), 0.0, 0.0, 1.0)


_PATH_KERNEL = None


def _kernel(cells: int | None = None):
    """navfw.grid.astar_kernel, or None when the reference should run (compiled_search.load)."""
    return compiled_search.load(_KERNEL, cells)


class LazyClosedResult(SearchResult):
    """A SearchResult of a compiled core: `closed` is built from the kernel's flat expansion
    order on first access (by `to_cells`), so a caller that never reads it does not pay for the
    conversion.

    It sets SearchResult's fields directly (half a microsecond less per query than the
    dataclass __init__); a new SearchResult field must be added here too (tests check).
    """

    def __init__(self, status: str, path: np.ndarray | None = None, cost: float = math.inf,
                 expanded: int = 0, closed: np.ndarray | None = None, *,
                 order: np.ndarray | None = None, nx: int = 1) -> None:
        self.status = status
        self.path = np.empty((0, 2), dtype=np.int64) if path is None else path
        self.cost = cost
        self.expanded = expanded
        self._closed = closed
        self._order, self._nx = order, nx

    @classmethod
    def solved(cls, path: np.ndarray, cost: float, expanded: int, order: np.ndarray,
               nx: int) -> "LazyClosedResult":
        """A solved result, its fields written straight into a new instance (every plan)."""
        self = object.__new__(cls)
        self.__dict__.update(status="solved", path=path, cost=cost, expanded=expanded,
                             _closed=None, _order=order, _nx=nx)
        return self

    def to_cells(self, order: np.ndarray, nx: int) -> np.ndarray:
        """(ix, iy) rows of the flat cells in `order`, in expansion order."""
        return _kernel().cells(order, nx)

    def world_path(self, grid) -> np.ndarray:
        """The path's cells as world points at their centres on `grid`: `grid.centers(path)`
        in one compiled call (navfw.grid.path_kernel, the same bits)."""
        try:
            return _path_kernel().centers(self.path, grid.xmin, grid.ymin, grid.resolution)
        except TypeError:                    # not a C-contiguous (N, 2) int64 array
            return grid.centers(self.path)

    @property
    def closed(self) -> np.ndarray:             # type: ignore[override]
        if self._closed is None:
            if self._order is None:
                self._closed = np.empty((0, 2), dtype=np.int64)
            else:
                self._closed = self.to_cells(self._order, self._nx)
                self._order = None
        return self._closed

    @closed.setter
    def closed(self, value: np.ndarray | None) -> None:
        self._closed = value


class SortedClosedResult(LazyClosedResult):
    """A LazyClosedResult whose `closed` is sorted as Frontier.closed_cells sorts the
    expanded cells (the order the readable references report; jps, theta-star)."""

    def to_cells(self, order: np.ndarray, nx: int) -> np.ndarray:
        return sorted_cells(order, nx)


def sorted_cells(order: np.ndarray, nx: int) -> np.ndarray:
    """(ix, iy) rows of flat cells, sorted as Python sorts (ix, iy) tuples (Frontier.closed_cells)."""
    flat = order.astype(np.int64)
    x, y = flat % nx, flat // nx
    idx = np.lexsort((y, x))
    return np.column_stack((x[idx], y[idx])).astype(np.int64).reshape(-1, 2)


#: The key, in a SearchOptions' __dict__, of a dict shared by every options object made from one
#: set of planner parameters (GridPlanner.options): what the cores derive from those fields.
SHARED = "_shared"


def _astar_settings(options: SearchOptions) -> tuple:
    """The A* kernel's arguments from `options` (diagonal cost, heuristic code and D2, weight,
    corner rule, expansion budget), kept in the options' shared dict when they have one."""
    shared = options.__dict__.get(SHARED)
    if shared is not None:
        found = shared.get("astar")
        if found is not None:
            return found
    code, d2 = _heuristic_code(options.heuristic, options.diagonal_cost)
    found = (float(options.diagonal_cost), code, d2, float(options.weight),
             bool(options.corner_cutting), int(options.max_expansions))
    if shared is not None:
        shared["astar"] = found
    return found


@functools.lru_cache(maxsize=64)
def _heuristic_code(heuristic: str, diagonal_cost: float) -> tuple[int, float]:
    """SearchOptions.heuristic_code, memoised (it runs once per query)."""
    return SearchOptions(diagonal_cost=diagonal_cost, heuristic=heuristic).heuristic_code()


def warm_up(cells: int) -> None:
    """Load the compiled kernel and size this thread's search buffers for grids of `cells`
    cells, so a first search costs what any other does (planners call it in `warm_up`).

    On grids up to LARGE_GRID_CELLS every page of the buffers is written now (fresh memory
    faults on its first write). Larger grids' buffers are only reserved: a search maps just the
    pages it reaches (navfw.grid.buffers), which for a single query on a huge grid saves the
    time and memory of the pages it never reaches (16 M cells: ~400 MB and ~0.6 s touched for
    a corner-to-corner search that wrote ~80 MB of them).
    """
    if load_kernel(cells):
        ws = compiled_search.workspace("astar", int(cells), indexed=True)
        if cells <= LARGE_GRID_CELLS:
            # Entries are valid only under the current stamp: the values written do not matter.
            ws.ibuf[:] = 0
            ws.g.fill(0.0)
            ws.heap.fill(0.0)
        # One tiny search with and without terrain: the dispatcher's first-call work, and the
        # path and expansion readouts, happen here rather than in the first timed plan.
        tiny = np.zeros((2, 2), dtype=bool)
        for cost in (None, np.ones((2, 2))):
            result = astar(tiny, (0, 0), (1, 1), SearchOptions(), cost)
            _ = result.closed, result.path
        warm_up_path()


def heuristic_is_admissible(heuristic: str, diagonal_cost: float) -> bool:
    """Whether `heuristic` never overestimates on an 8-connected grid with this diagonal cost
    (terrain costs are >= 1, so they only make it more so)."""
    if heuristic in ("auto", "zero", "chebyshev"):
        return True
    if heuristic in ("octile", "euclidean"):
        return diagonal_cost >= SQRT2 - 1e-12
    return False          # manhattan: a diagonal move costs less than 2
