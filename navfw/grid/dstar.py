"""The D* Lite search core (Koenig and Likhachev, 2002, fig. 4) on an 8-connected grid.

Readable pure-Python reference; the planner `dstar-lite` (navfw.planners.dstar_lite) drives it
through a Navigator that senses obstacles. Keys are compared exactly: every key component is
snapped to a multiple of 2**-20 (`snap`) before it is stored or compared. Costs on a uniform
grid are sums a + b*sqrt2 whose floating-point evaluation depends on the order of the
additions, so keys that are equal in exact arithmetic came out about 2e-14 apart, a repair
stopped one expansion early and the robot left the shortest path (issue 13: den312d). Snapped,
equal keys are equal bit for bit, while distinct keys of maps up to ~10^5 cells a side still
differ by far more than the snap step.
"""

from __future__ import annotations

import heapq
import math

import numpy as np

from navfw.errors import PlannerTimedOut
from navfw.grid.search import NEIGHBOURS, SearchOptions
from navfw.compile_clock import planning_clock

_INF = math.inf
#: Keys are multiples of 1 / SNAP_SCALE.
SNAP_SCALE = float(2**20)


def snap(value: float) -> float:
    """`value` rounded to the nearest multiple of 2**-20 (inf stays inf), exactly representable."""
    if value == _INF:
        return _INF
    return math.floor(value * SNAP_SCALE + 0.5) / SNAP_SCALE


class DStarLiteCore:
    """The optimized D* Lite of Koenig and Likhachev (2002, fig. 4) on an 8-connected grid.

    Searches from the goal; g/rhs are goal distances. Moves and costs are the grid core's
    (orthogonal 1, diagonal `diagonal_cost`, times the destination cell's terrain cost; no
    corner cutting when disabled); cells become blocked through `add_obstacles`. Cells are
    stored by flat index iy*nx + ix in plain lists, which is what makes pure Python fast.
    """

    def __init__(self, nx: int, ny: int, start: tuple[int, int], goal: tuple[int, int],
                 options: SearchOptions, cost: np.ndarray | None = None) -> None:
        self.nx, self.ny = nx, ny
        n = nx * ny
        self.blocked = bytearray(n)
        self.cost = cost.ravel().astype(float).tolist() if cost is not None else None
        self.corner_cutting = options.corner_cutting
        self.moves = [(dx, dy, dy * nx + dx, options.diagonal_cost if dx and dy else 1.0)
                      for dx, dy in NEIGHBOURS]
        self.h2 = options.heuristic_fn()
        self.max_expansions = options.max_expansions
        self.deadline = options.deadline
        self.g = [_INF] * n
        self.rhs = [_INF] * n
        self.open: dict[int, tuple[float, float]] = {}
        self.heap: list[tuple[float, float, int]] = []
        self.km = 0.0
        self.goal = goal
        self.goal_index = goal[1] * nx + goal[0]
        self.start = start[1] * nx + start[0]
        self.expanded = 0
        self.touched = bytearray(n)
        self.rhs[self.goal_index] = 0.0
        self._push(self.goal_index)

    @property
    def start_cell(self) -> tuple[int, int]:
        return (self.start % self.nx, self.start // self.nx)

    # -- graph -------------------------------------------------------------------------------
    def _h(self, a: int, b: int) -> float:
        nx = self.nx
        return self.h2(abs(a % nx - b % nx), abs(a // nx - b // nx))

    def _neighbours(self, u: int, into: bool):
        """(v, cost) over the edges u->v (into=False) or v->u (into=True) of the known map."""
        blocked, nx = self.blocked, self.nx
        if blocked[u]:
            return
        ux, uy = u % nx, u // nx
        cost = self.cost
        for dx, dy, di, base in self.moves:
            x, y = ux + dx, uy + dy
            if not (0 <= x < nx and 0 <= y < self.ny):
                continue
            v = u + di
            if blocked[v]:
                continue
            if dx and dy and not self.corner_cutting and (blocked[u + dx] or blocked[u + dy * nx]):
                continue
            if cost is None:
                yield v, base
            else:
                yield v, base * cost[u if into else v]

    def step_cost(self, a: tuple[int, int], b: tuple[int, int]) -> float:
        """Cost of the move from cell a to neighbouring cell b on the known map."""
        u, v = a[1] * self.nx + a[0], b[1] * self.nx + b[0]
        for w, c in self._neighbours(u, into=False):
            if w == v:
                return c
        return _INF

    # -- queue -------------------------------------------------------------------------------
    def _key(self, s: int) -> tuple[float, float]:
        m = min(self.g[s], self.rhs[s])
        if m == _INF:
            return (_INF, _INF)
        return (snap(m + self._h(self.start, s) + self.km), snap(m))

    def _push(self, s: int) -> None:
        key = self._key(s)
        self.open[s] = key
        heapq.heappush(self.heap, (key[0], key[1], s))

    def _update(self, s: int) -> None:
        if snap(self.g[s]) != snap(self.rhs[s]):
            self._push(s)
        else:
            self.open.pop(s, None)

    def _top(self) -> tuple[float, float, int] | None:
        heap, open_ = self.heap, self.open
        while heap:
            k0, k1, s = heap[0]
            if open_.get(s) == (k0, k1):
                return heap[0]
            heapq.heappop(heap)
        return None

    def _best_rhs(self, s: int) -> float:
        g = self.g
        return min((c + g[v] for v, c in self._neighbours(s, into=False)), default=_INF)

    # -- D* Lite -----------------------------------------------------------------------------
    def move_start(self, cell: tuple[int, int]) -> None:
        """The robot is now at `cell`: keep old keys valid as lower bounds through km."""
        s = cell[1] * self.nx + cell[0]
        if s != self.start:
            self.km += self._h(self.start, s)
            self.start = s

    def add_obstacles(self, cells: list[tuple[int, int]], expand: bool = True) -> None:
        """Mark cells blocked and repair every vertex whose outgoing edges changed."""
        nx, ny = self.nx, self.ny
        affected = set()
        for x, y in cells:
            self.blocked[y * nx + x] = 1
        if not expand:
            return
        for x, y in cells:
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    if 0 <= x + dx < nx and 0 <= y + dy < ny:
                        affected.add((y + dy) * nx + x + dx)
        for s in affected:
            if s != self.goal_index:
                self.rhs[s] = self._best_rhs(s)
            self._update(s)

    def compute(self) -> None:
        """ComputeShortestPath: expand until the start is consistent and its key is lowest."""
        g, rhs, heap, open_ = self.g, self.rhs, self.heap, self.open
        goal, touched = self.goal_index, self.touched
        while True:
            top = self._top()
            start = self.start
            if top is None:
                return
            k_start = self._key(start)
            if not ((top[0], top[1]) < k_start or snap(rhs[start]) > snap(g[start])):
                return
            heapq.heappop(heap)
            u = top[2]
            k_new = self._key(u)
            if (top[0], top[1]) < k_new:
                self.open[u] = k_new
                heapq.heappush(heap, (k_new[0], k_new[1], u))
                continue
            self.expanded += 1
            touched[u] = 1
            if self.max_expansions and self.expanded >= self.max_expansions:
                raise PlannerTimedOut(f"D* Lite used up max_expansions={self.max_expansions}")
            if self.expanded & 1023 == 0 and planning_clock() > self.deadline:
                raise PlannerTimedOut("D* Lite used up its time budget")
            if g[u] > rhs[u]:
                g[u] = rhs[u]
                del open_[u]
                gu = g[u]
                for w, c in self._neighbours(u, into=True):
                    if w != goal and c + gu < rhs[w]:
                        rhs[w] = c + gu
                        self._update(w)
            else:
                g_old = g[u]
                g[u] = _INF
                preds = list(self._neighbours(u, into=True))
                for w, c in preds:
                    if w != goal and rhs[w] >= c + g_old - 1e-9:
                        rhs[w] = self._best_rhs(w)
                        self._update(w)
                if u != goal:
                    rhs[u] = self._best_rhs(u)
                self._update(u)

    def best_successor(self) -> tuple[int, int] | None:
        """The neighbour of the start minimising c + g (None when the goal is unreachable)."""
        s = self.start
        if self.rhs[s] == _INF and self.g[s] == _INF:
            return None
        best, best_v = _INF, None
        for v, c in self._neighbours(s, into=False):
            if c + self.g[v] < best:
                best, best_v = c + self.g[v], v
        if best_v is None:
            return None
        return (best_v % self.nx, best_v // self.nx)

    def greedy_path(self) -> list[tuple[int, int]]:
        """The currently intended path from the start: follow argmin c + g to the goal."""
        path = [self.start_cell]
        seen = {self.start}
        s = self.start
        while s != self.goal_index:
            best, best_v = _INF, None
            for v, c in self._neighbours(s, into=False):
                if c + self.g[v] < best:
                    best, best_v = c + self.g[v], v
            if best_v is None or best_v in seen:
                break
            seen.add(best_v)
            s = best_v
            path.append((s % self.nx, s // self.nx))
        return path

    def expanded_cells(self) -> np.ndarray:
        flat = np.flatnonzero(np.frombuffer(bytes(self.touched), dtype=np.uint8))
        return np.column_stack((flat % self.nx, flat // self.nx)).astype(np.int64)


class CompiledDStarLiteCore:
    """DStarLiteCore's interface and search, run by the compiled kernel navfw.grid.dstar_kernel.

    Same expansions, g and rhs values, bit for bit (tests compare them on random walks).
    Memory per cell: g, rhs and the open key (float64, 32 bytes), blocked/open/touched flags
    (3 bytes) and a repair stamp (int32, 4 bytes): 39 bytes, plus 32 per heap entry.
    """

    def __init__(self, nx: int, ny: int, start: tuple[int, int], goal: tuple[int, int],
                 options: SearchOptions, cost: np.ndarray | None = None, kernel=None) -> None:
        from navfw.grid.search import _heuristic_code

        self.k = kernel
        self.nx, self.ny = nx, ny
        n = nx * ny
        self.blocked = np.zeros(n, dtype=np.uint8)
        self.cost = (np.empty(0) if cost is None else
                     np.ascontiguousarray(cost, dtype=np.float64).reshape(-1))
        self.corner_cutting = bool(options.corner_cutting)
        self.diag = float(options.diagonal_cost)
        self.hcode, self.d2 = _heuristic_code(options.heuristic, options.diagonal_cost)
        self.max_expansions = options.max_expansions
        self.deadline = options.deadline
        self.g = np.full(n, _INF)
        self.rhs = np.full(n, _INF)
        self.ok0 = np.empty(n)
        self.ok1 = np.empty(n)
        self.inopen = np.zeros(n, dtype=np.uint8)
        self.touched = np.zeros(n, dtype=np.uint8)
        self.seen = np.zeros(n, dtype=np.int32)
        self.heap = np.empty(4 * 1024)
        self.st = np.zeros(4, dtype=np.int64)
        self.fst = np.zeros(1)
        self.goal = goal
        self.goal_index = goal[1] * nx + goal[0]
        self.st[0] = start[1] * nx + start[0]
        self.h2 = options.heuristic_fn()
        self.rhs[self.goal_index] = 0.0
        self._push_goal()

    def _args(self):
        return (self.blocked, self.cost, self.nx, self.ny, self.diag, self.corner_cutting,
                self.hcode, self.d2, self.goal_index, self.g, self.rhs, self.ok0, self.ok1,
                self.inopen, self.heap, self.st, self.fst)

    def _push_goal(self) -> None:
        s = self.goal_index
        k0 = snap(0.0 + self._h(self.start, s) + self.km)
        self.ok0[s], self.ok1[s], self.inopen[s] = k0, 0.0, 1
        self.heap[0:4] = (k0, 0.0, s, s)
        self.st[1] = 1

    def _h(self, a: int, b: int) -> float:
        return self.h2(abs(a % self.nx - b % self.nx), abs(a // self.nx - b // self.nx))

    def _add(self, cells: np.ndarray, expand: bool) -> None:
        if expand:
            self._room(9 * len(cells) + 16)
        self.k.add_obstacles(*self._args(), cells, self.seen, expand)

    def _room(self, entries: int) -> None:
        while self.st[1] + entries > len(self.heap) // 4:
            bigger = np.empty(2 * len(self.heap))
            bigger[:len(self.heap)] = self.heap
            self.heap = bigger

    @property
    def start(self) -> int:
        return int(self.st[0])

    @property
    def km(self) -> float:
        return float(self.fst[0])

    @property
    def expanded(self) -> int:
        return int(self.st[2])

    @property
    def start_cell(self) -> tuple[int, int]:
        return (self.start % self.nx, self.start // self.nx)

    def move_start(self, cell: tuple[int, int]) -> None:
        s = cell[1] * self.nx + cell[0]
        if s != self.start:
            self.fst[0] += self._h(self.start, s)
            self.st[0] = s

    def add_obstacles(self, cells: list[tuple[int, int]], expand: bool = True) -> None:
        flat = np.array([y * self.nx + x for x, y in cells], dtype=np.int64)
        self._add(flat, expand)

    def compute(self) -> None:
        from navfw.grid.compiled_search import CHUNK, NO_STOP
        timed = self.deadline != _INF
        stop_at = self.expanded + CHUNK if timed else NO_STOP
        while True:
            status = self.k.compute(*self._args(), self.touched, int(self.max_expansions), stop_at)
            if status == self.k.DONE:
                return
            if status == self.k.BUDGET:
                raise PlannerTimedOut(f"D* Lite used up max_expansions={self.max_expansions}")
            if status == self.k.FULL:
                self._room(64)
                self._room(len(self.heap) // 4)     # double
            elif planning_clock() > self.deadline:
                raise PlannerTimedOut("D* Lite used up its time budget")
            else:
                stop_at += CHUNK

    def step_cost(self, a: tuple[int, int], b: tuple[int, int]) -> float:
        return self.k.step_cost(self.blocked, self.cost, self.nx, self.ny, self.diag,
                                self.corner_cutting, a[1] * self.nx + a[0], b[1] * self.nx + b[0])

    def _successor(self, s: int) -> int:
        return self.k.argmin_successor(self.blocked, self.cost, self.nx, self.ny, self.diag,
                                       self.corner_cutting, self.g, s)

    def best_successor(self) -> tuple[int, int] | None:
        s = self.start
        if self.rhs[s] == _INF and self.g[s] == _INF:
            return None
        v = self._successor(s)
        return None if v < 0 else (v % self.nx, v // self.nx)

    def greedy_path(self) -> list[tuple[int, int]]:
        path = [self.start_cell]
        seen = {self.start}
        s = self.start
        while s != self.goal_index:
            v = self._successor(s)
            if v < 0 or v in seen:
                break
            seen.add(v)
            s = v
            path.append((s % self.nx, s // self.nx))
        return path

    def expanded_cells(self) -> np.ndarray:
        flat = np.flatnonzero(self.touched)
        return np.column_stack((flat % self.nx, flat // self.nx)).astype(np.int64)


def make_core(nx: int, ny: int, start: tuple[int, int], goal: tuple[int, int],
              options: SearchOptions, cost: np.ndarray | None = None):
    """The compiled D* Lite core when numba is available (and NAVFW_PURE_PYTHON unset), else
    the readable DStarLiteCore; both behave identically."""
    from navfw.grid import compiled_search

    kernel = compiled_search.load("dstar_kernel", nx * ny)
    if kernel is None:
        return DStarLiteCore(nx, ny, start, goal, options, cost)
    return CompiledDStarLiteCore(nx, ny, start, goal, options, cost, kernel)
