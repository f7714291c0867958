"""Size limits checked before a grid is allocated, so a hostile or mistyped input fails at once
with one line naming the file and the limit instead of exhausting memory.

A world parameter `max_cells` (default DEFAULT_MAX_CELLS) raises the limit for a world whose
map really is that large: `--set world.max_cells=200000000`.
"""

from __future__ import annotations

from pathlib import Path

from navfw.errors import BadInput

#: Cells a grid world may have by default: 50 million (a 7000 x 7000 map). A grid of that size
#: takes about 0.5-1 GB with its planning layers (cost, inflation, distance fields).
DEFAULT_MAX_CELLS = 50_000_000


def check_cells(width: int, height: int, limit: int | None, what: str) -> None:
    """BadInput when a width x height grid has more than `limit` cells (None: the default)."""
    limit = DEFAULT_MAX_CELLS if limit is None else int(limit)
    cells = int(width) * int(height)
    if cells > limit:
        raise BadInput(f"{what}: {width} x {height} = {cells:,} cells is more than the limit of "
                       f"{limit:,} cells (raise it with --set world.max_cells=N if the map really "
                       "is that large)")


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
