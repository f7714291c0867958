"""MovingAI grid benchmark map files (.map): reading and parsing them into a blocked[y, x] array.

`.`, `G` and `S` are passable; `@`, `O`, `T` and `W` are blocked (N. Sturtevant, "Benchmarks
for Grid-Based Pathfinding", IEEE TCIAIG 4(2), 2012). The world `movingai`
(navfw.worlds.movingai) registers the class.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

from navfw.errors import BadInput
from navfw.files import read_text

PASSABLE = frozenset(".GS")
BLOCKED = frozenset("@OTW")
_BLOCKED_CODE = np.zeros(256, dtype=bool)
_BLOCKED_CODE[[ord(c) for c in BLOCKED]] = True
_INVALID = np.ones(256, dtype=bool)
_INVALID[[ord(c) for c in PASSABLE | BLOCKED]] = False


@functools.lru_cache(maxsize=16)
def _read_cached(path: str, mtime_ns: int) -> np.ndarray:
    return parse_map(read_text(path, "map"), path)


def read_map(path: str | Path) -> np.ndarray:
    """The boolean `blocked[y, x]` array of a MovingAI .map file (read once per file version)."""
    path = Path(path)
    try:
        version = path.stat().st_mtime_ns
    except OSError:
        version = 0        # read_text names the problem
    return _read_cached(str(path), version)


def parse_map(text: str, name: str = "<map>") -> np.ndarray:
    """Parse .map text: the header (type, height, width, map) then `height` lines of `width` cells."""
    lines = text.splitlines()
    header: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip().lower() != "map":
        parts = lines[i].split()
        if len(parts) == 2:
            header[parts[0].lower()] = parts[1]
        elif parts:
            raise BadInput(f"{name}: line {i + 1}: expected 'key value' in the header, got {lines[i]!r}")
        i += 1
    if i == len(lines):
        raise BadInput(f"{name}: no 'map' line: not a MovingAI .map file")
    try:
        height, width = int(header["height"]), int(header["width"])
    except KeyError as exc:
        raise BadInput(f"{name}: header lacks {exc.args[0]!r}") from None
    except ValueError:
        raise BadInput(f"{name}: height/width must be integers") from None
    if height < 1 or width < 1:
        raise BadInput(f"{name}: height and width must be at least 1, got height {height}, width {width}")
    rows = lines[i + 1:i + 1 + height]
    if len(rows) != height:
        raise BadInput(f"{name}: header says height {height} but the map has {len(rows)} lines")
    # One byte per cell, classified by table lookup (vectorised: ~0.1 s for 16 M cells).
    # Non-ASCII characters become '?' (one byte each), short lines are padded with '?'.
    data = "".join(r[:width].ljust(width, "?") for r in rows).encode("ascii", "replace")
    codes = np.frombuffer(data, dtype=np.uint8).reshape(height, width)
    bad = _INVALID[codes]
    if bad.any():
        y, x = map(int, np.argwhere(bad)[0])
        _raise_bad_cell(name, rows, i + 1, x, y, width)
    return _BLOCKED_CODE[codes]


def _raise_bad_cell(name: str, rows: list[str], first_line: int, x: int, y: int, width: int) -> None:
    """The message for the first bad cell: a short line, or a character that is not a terrain."""
    line = first_line + y + 1
    if x >= len(rows[y]):
        raise BadInput(f"{name}: line {line} (map row {y}) has {len(rows[y])} cells, fewer than "
                       f"the header's width {width}")
    raise BadInput(f"{name}: line {line}: cell ({x}, {y}) is {str(rows[y][x])!r}, not one of "
                   f"{''.join(sorted(PASSABLE | BLOCKED))}")
