"""The grid search core shared by the grid planners: offline A* and the online A* step.

Semantics (the homework's, kept exactly): 8-connected grid; f = g + h; the open node with
the lowest f is expanded first, ties broken by the lowest h, then by insertion order; a
neighbour that is closed or blocked is skipped; an open neighbour is re-parented when the
new g is lower. Orthogonal moves cost 1, diagonal moves `diagonal_cost`, both multiplied by
the destination cell's terrain cost when a cost layer is given. Without corner cutting a
diagonal move needs both orthogonal neighbours free. Cells are (ix, iy); grids `blocked[iy, ix]`.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field

import numpy as np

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
    deadline: float = math.inf       # time.perf_counter() value after which the search stops
    weight: float = 1.0              # weighted A*: f = g + weight * h (ties still by lowest h)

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
            return lambda dx, dy: math.hypot(dx, dy)
        elif name == "zero":
            return lambda dx, dy: 0.0
        else:
            raise ValueError(f"unknown heuristic {name!r}")
        return lambda dx, dy: (dx + dy) + (d2 - 2.0) * min(dx, dy)


@dataclass
class SearchResult:
    """Outcome of a grid search. `cost` is in cell units (multiply by the resolution)."""

    status: str                                   # "solved" | "no_path" | "timeout"
    path: np.ndarray = field(default_factory=lambda: np.empty((0, 2), dtype=np.int64))
    cost: float = math.inf
    expanded: int = 0
    closed: np.ndarray = field(default_factory=lambda: np.empty((0, 2), dtype=np.int64))


def astar(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int],
          options: SearchOptions = SearchOptions(), cost: np.ndarray | None = None) -> SearchResult:
    """Offline A* from start to goal cell. Start and goal must be free cells of the grid."""
    ny, nx = blocked.shape
    h = options.heuristic_fn()
    gx, gy = goal
    diag = options.diagonal_cost
    w = options.weight
    g = {start: 0.0}
    parent: dict[tuple[int, int], tuple[int, int] | None] = {start: None}
    closed: set[tuple[int, int]] = set()
    counter = 0
    h0 = h(abs(start[0] - gx), abs(start[1] - gy))
    open_heap = [(w * h0, h0, counter, start)]
    expanded = 0
    while open_heap:
        f_cur, h_cur, _, cell = heapq.heappop(open_heap)
        if cell in closed:
            continue
        g_cur = g[cell]
        if f_cur > g_cur + w * h_cur + 1e-12:   # stale entry: the node was re-parented since
            continue
        closed.add(cell)
        expanded += 1
        if cell == goal:
            return SearchResult("solved", _trace(parent, goal), g_cur, expanded, _cells(closed))
        if options.max_expansions and expanded >= options.max_expansions:
            return SearchResult("timeout", expanded=expanded, closed=_cells(closed))
        if expanded & 1023 == 0 and time.perf_counter() > options.deadline:
            return SearchResult("timeout", expanded=expanded, closed=_cells(closed))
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
    return SearchResult("no_path", expanded=expanded, closed=_cells(closed))


def online_step(blocked: np.ndarray, current: tuple[int, int], goal: tuple[int, int],
                closed: np.ndarray, g_current: float, options: SearchOptions = SearchOptions(),
                cost: np.ndarray | None = None) -> tuple[tuple[int, int], float] | None:
    """One step of the homework's online A*: close `current`, then of its free, unclosed
    neighbours return the one with the lowest f (then lowest h) and its g; None at a dead end.

    `closed` (bool, grid-shaped) is updated in place and persists across steps.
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
        key = (g_new + h_new, h_new)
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


def _cells(cells: set[tuple[int, int]]) -> np.ndarray:
    if not cells:
        return np.empty((0, 2), dtype=np.int64)
    return np.array(sorted(cells), dtype=np.int64)
