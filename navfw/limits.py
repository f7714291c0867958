"""Size limits checked before a grid is allocated, so a hostile or mistyped input fails at once
with one line naming the file and the limit instead of exhausting memory.

A world parameter `max_cells` (default DEFAULT_MAX_CELLS) raises the limit for a world whose
map really is that large: `--set world.max_cells=200000000`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from navfw.errors import BadInput

#: Cells a grid world may have by default: 50 million (a 7000 x 7000 map). A grid of that size
#: takes about 0.5-1 GB with its planning layers (cost, inflation, distance fields).
DEFAULT_MAX_CELLS = 50_000_000


def check_cells(width: int, height: int, limit: int | None, what: str,
                raise_hint: str = "raise it with --set world.max_cells=N if the map really is "
                                  "that large") -> None:
    """BadInput when a width x height grid has more than `limit` cells (None: the default)."""
    limit = DEFAULT_MAX_CELLS if limit is None else int(limit)
    cells = int(width) * int(height)
    if cells > limit:
        raise BadInput(f"{what}: {width:,} x {height:,} = {cells:,} cells is more than the limit "
                       f"of {limit:,} cells ({raise_hint})")


def check_resolution(world: Any, resolution: float) -> None:
    """BadInput, before anything is allocated, when a grid over `world`'s bounds at
    `resolution` (what a planner's `resolution` asks of `occupancy`) has more cells than the
    world's `max_cells` (the same limit as its map files; the default where it declares none)."""
    b = world.bounds
    nx = max(1, int(math.ceil(b.width / resolution - 1e-9)))
    ny = max(1, int(math.ceil(b.height / resolution - 1e-9)))
    limit = getattr(getattr(world, "params", None), "max_cells", None)
    if "max_cells" in {s.name for s in world.param_specs()}:
        hint = "use a coarser planner.resolution, or raise the limit with --set world.max_cells=N"
    else:
        hint = (f"use a coarser planner.resolution; {world.label()} declares no max_cells "
                "parameter to raise the limit with")
    check_cells(nx, ny, limit, f"{world.label()} ({b.width:g} m x {b.height:g} m) at grid "
                f"resolution {resolution:g} m", hint)


def check_movingai_header(path: str | Path, limit: int | None = None) -> None:
    """Before reading a MovingAI .map: it is a regular file, and its header's height x width
    fits both the file's size (each cell is one byte) and the cell limit."""
    from navfw.files import check_regular_file

    path = check_regular_file(path, "map")
    size = path.stat().st_size
    with open(path, "rb") as f:
        head = f.read(4096).decode("utf-8", errors="replace").splitlines()
    dims: dict[str, int] = {}
    for line in head[:8]:
        parts = line.split()
        if len(parts) == 2 and parts[0].lower() in ("height", "width"):
            try:
                dims[parts[0].lower()] = int(parts[1])
            except ValueError:
                return                   # parse_map names the malformed header
    if "height" not in dims or "width" not in dims or dims["height"] < 1 or dims["width"] < 1:
        return
    height, width = dims["height"], dims["width"]
    if height * width > size:
        raise BadInput(f"map {str(path)!r}: the header says {width} x {height} = "
                       f"{width * height:,} cells but the file has only {size:,} bytes "
                       "(a truncated or malformed .map file)")
    check_cells(width, height, limit, f"map {str(path)!r}")
