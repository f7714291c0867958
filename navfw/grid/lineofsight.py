"""Exact line of sight between cell centres on an occupancy grid, and the cost along it.

The segment between two cell centres is walked cell by cell with integer arithmetic, so a
crossing through a grid corner is detected exactly (no floating tolerance). A cell counts as
crossed when the segment passes through its interior, the rule of
navfw.grid.world.first_blocked_on_segment; touching only a corner does not cross a cell. With
`corner_cutting=False` a corner crossing is also blocked when either cell beside the corner
is blocked, which is the grid A* rule for diagonal moves without corner cutting.
"""

from __future__ import annotations

import math

import numpy as np

from navfw.grid.cellwalk import walk_integral


def segment_cost(blocked: np.ndarray, a: tuple[int, int], b: tuple[int, int],
                 cost: np.ndarray | None = None, corner_cutting: bool = True) -> float:
    """Cost in cell units of the straight segment between the centres of cells a and b.

    Without a cost layer it is the Euclidean length; with one, the integral of the cell cost
    along the segment (length inside each cell times its cost, by the exact walk of
    navfw.grid.cellwalk that the terrain integral of sampling planners and bench records
    uses too). math.inf when the segment crosses a blocked cell or leaves the grid.
    """
    ny, nx = blocked.shape
    return float(rows_segment_cost(blocked, nx, ny, a, b, cost, corner_cutting))


def rows_segment_cost(blocked, nx: int, ny: int, a: tuple[int, int], b: tuple[int, int],
                      cost=None, corner_cutting: bool = True) -> float:
    """`segment_cost` on grids given as anything indexed [iy][ix] (nested lists are fastest)."""
    x, y = a
    x1, y1 = b
    if not (0 <= x < nx and 0 <= y < ny and 0 <= x1 < nx and 0 <= y1 < ny):
        return math.inf
    if blocked[y][x] or blocked[y1][x1]:
        return math.inf
    dx, dy = x1 - x, y1 - y
    n, m = abs(dx), abs(dy)
    length = math.sqrt(dx * dx + dy * dy)     # correctly rounded, as in the compiled core
    if n == 0 and m == 0:
        return 0.0
    if cost is not None:     # the shared exact walk (navfw.grid.cellwalk), from centre to centre
        return walk_integral(x + 0.5, y + 0.5, x1 + 0.5, y1 + 0.5, length, cost, nx, ny,
                             blocked, corner_cutting)
    sx = 1 if dx > 0 else -1
    sy = 1 if dy > 0 else -1
    # Sight only: the same walk in integers. The k-th vertical grid line is crossed at
    # t = (2k-1)/(2n), the j-th horizontal one at t = (2j-1)/(2m); comparing (2k-1)*m with
    # (2j-1)*n decides which comes first, exactly (cellwalk's float t compare the same way).
    k = j = 1
    while k <= n or j <= m:
        ax = (2 * k - 1) * m if k <= n else None
        ay = (2 * j - 1) * n if j <= m else None
        if ay is None or (ax is not None and ax < ay):
            nxt_x, nxt_y = x + sx, y
            k += 1
        elif ax is None or ay < ax:
            nxt_x, nxt_y = x, y + sy
            j += 1
        else:   # through a corner: straight into the diagonal cell
            if not corner_cutting and (blocked[y][x + sx] or blocked[y + sy][x]):
                return math.inf
            nxt_x, nxt_y = x + sx, y + sy
            k += 1
            j += 1
        if blocked[nxt_y][nxt_x]:
            return math.inf
        x, y = nxt_x, nxt_y
    return length


def line_of_sight(blocked: np.ndarray, a: tuple[int, int], b: tuple[int, int],
                  corner_cutting: bool = True) -> bool:
    """Whether the segment between the centres of cells a and b crosses no blocked cell."""
    return math.isfinite(segment_cost(blocked, a, b, None, corner_cutting))


class SightChecker:
    """Line-of-sight queries on one grid, fast for long segments.

    Short segments are walked cell by cell; long ones are checked per column (or row) at
    once with numpy: the segment's exact span of rows in each column (integer arithmetic),
    tested against column-wise prefix counts of blocked cells. Both give `segment_cost`'s
    answer.
    """

    #: Segments spanning more cells than this along their main axis use the numpy check.
    LONG = 48

    def __init__(self, blocked: np.ndarray, cost: np.ndarray | None = None,
                 corner_cutting: bool = True) -> None:
        self.ny, self.nx = blocked.shape
        self.rows = blocked.tolist()
        self.costs = cost.tolist() if cost is not None else None
        self.corner_cutting = corner_cutting
        b = blocked.astype(np.int32)
        self.down_cols = np.zeros((self.ny + 1, self.nx), dtype=np.int32)   # per column, rows < iy
        self.down_cols[1:] = np.cumsum(b, axis=0)
        self.along_rows = np.zeros((self.nx + 1, self.ny), dtype=np.int32)  # per row, columns < ix
        self.along_rows[1:] = np.cumsum(b, axis=1).T

    def cost(self, a: tuple[int, int], b: tuple[int, int]) -> float:
        """Segment cost between the centres of cells a and b (inf when blocked)."""
        if self.costs is None and max(abs(b[0] - a[0]), abs(b[1] - a[1])) > self.LONG:
            return math.sqrt((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2) if self._clear_long(a, b) else math.inf
        return rows_segment_cost(self.rows, self.nx, self.ny, a, b, self.costs, self.corner_cutting)

    def _clear_long(self, a: tuple[int, int], b: tuple[int, int]) -> bool:
        (x0, y0), (x1, y1) = a, b
        if abs(x1 - x0) >= abs(y1 - y0):
            counts = self.down_cols
        else:                      # walk rows instead: swap the roles of x and y
            x0, y0, x1, y1 = y0, x0, y1, x1
            counts = self.along_rows
        if x1 < x0:
            x0, y0, x1, y1 = x1, y1, x0, y0
        dx, dy = x1 - x0, y1 - y0
        denom = 2 * dx
        # The segment's y at the column boundaries X = x0+1 .. x1, times 2*dx (exact integers),
        # bracketed by its y at the two centres.
        boundaries = np.arange(x0 + 1, x1 + 1, dtype=np.int64)
        ys = np.empty(dx + 2, dtype=np.int64)
        ys[0] = (2 * y0 + 1) * dx
        ys[1:-1] = (2 * y0 + 1) * dx + (2 * boundaries - 2 * x0 - 1) * dy
        ys[-1] = (2 * y1 + 1) * dx
        low = np.minimum(ys[:-1], ys[1:])
        high = np.maximum(ys[:-1], ys[1:])
        if self.corner_cutting:    # rows whose interior the segment crosses in each column
            first = low // denom
            last = -((-high) // denom) - 1
        else:                      # rows it touches, corners included
            first = -((-low) // denom) - 1
            last = high // denom
        columns = np.arange(x0, x1 + 1)
        blocked_between = counts[last + 1, columns] - counts[first, columns]
        return not bool(blocked_between.any())
