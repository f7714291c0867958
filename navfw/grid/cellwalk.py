"""The exact walk of a straight segment across grid cells, and the line integral of a cell cost.

One walk serves Theta*'s cost between cell centres (navfw.grid.lineofsight) and the exact
terrain integral of any segment (navfw.terrain_integral); its compiled twin is
navfw.grid.cellwalk_kernel.walk_integral, step for step the same float arithmetic.

Coordinates are in cell units: cell (i, j) is the half-open square [i, i+1) x [j, j+1), so a
point on a cell line belongs to the cell above / to the right (`OccupancyGrid.cells_of`'s
rounding, once the caller adds its 1e-9 shift). The segment starts in the cell holding its
first point; the k-th vertical line it crosses is X, met at t = (X - u0) / (u1 - u0), and the
same for horizontal lines; a crossing at t = 1 (ending on a line) is not made. When the two
crossings coincide the segment goes through a corner straight into the diagonal cell. A
segment lying exactly on a cell line therefore costs as the cell above / to the right of it.

For cell centres (u = i + 0.5) every t is (2k-1) / (2n) rounded once, and two crossings
compare in floats exactly as their integers (2k-1)m and (2j-1)n do (their real difference is
at least 1/(2nm), far above rounding), so Theta*'s integer walk is reproduced bit for bit.
"""

from __future__ import annotations

import math
from typing import Any


def walk_integral(u0: float, v0: float, u1: float, v1: float, length: float,
                  cost: Any, nx: int, ny: int, blocked: Any = None,
                  corner_cutting: bool = True) -> float:
    """The integral of `cost` (indexed [iy][ix]) along (u0, v0) -> (u1, v1), in the units of
    `length` (the segment's length): the sum over the cells crossed of the fraction of the
    segment inside each times its cost. Cells off the grid cost as the nearest grid cell.

    With `blocked` (indexed [iy][ix]) the walk stops with math.inf on entering a blocked cell,
    and with `corner_cutting=False` also on going through a corner beside a blocked cell (the
    caller keeps such walks inside the grid: Theta* checks its endpoints).
    """
    du, dv = u1 - u0, v1 - v0
    if du == 0.0 and dv == 0.0:
        return 0.0
    x, y = math.floor(u0), math.floor(v0)
    sx = 1 if du > 0 else -1
    sy = 1 if dv > 0 else -1
    # the next vertical / horizontal line: right of the cell going right, its left edge going left
    line_x = x + 1 if du > 0 else x
    line_y = y + 1 if dv > 0 else y
    tx = (line_x - u0) / du if du != 0.0 else math.inf
    ty = (line_y - v0) / dv if dv != 0.0 else math.inf
    weighted = 0.0
    t_prev = 0.0
    while tx < 1.0 or ty < 1.0:
        if tx < ty:
            t = tx
            nxt_x, nxt_y = x + sx, y
            line_x += sx
            tx = (line_x - u0) / du
        elif ty < tx:
            t = ty
            nxt_x, nxt_y = x, y + sy
            line_y += sy
            ty = (line_y - v0) / dv
        else:   # through a corner: straight into the diagonal cell
            if blocked is not None and not corner_cutting and (blocked[y][x + sx] or blocked[y + sy][x]):
                return math.inf
            t = tx
            nxt_x, nxt_y = x + sx, y + sy
            line_x += sx
            line_y += sy
            tx = (line_x - u0) / du
            ty = (line_y - v0) / dv
        if blocked is not None and blocked[nxt_y][nxt_x]:
            return math.inf
        weighted += (t - t_prev) * cost[min(max(y, 0), ny - 1)][min(max(x, 0), nx - 1)]
        t_prev = t
        x, y = nxt_x, nxt_y
    return (weighted + (1.0 - t_prev) * cost[min(max(y, 0), ny - 1)][min(max(x, 0), nx - 1)]) * length
