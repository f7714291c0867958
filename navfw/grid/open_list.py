"""The open list of every compiled grid core: one binary heap, in a lazy and an indexed flavour.

Entries are (f, h, counter, cell), four float64 each in one flat array (exact for counters and
cells below 2**53), ordered by f, then h, then counter (`before`), as the readable references'
heapq and navfw.grid.frontier.Frontier order them. Counters are unique, so the order is strict
and every correct heap pops the same entries in the same order: the kernels expand exactly the
nodes of their references whichever flavour they use.

* Lazy (`push`, `pop`; jps, theta-star, dstar-lite): improving a node pushes a new entry; the
  old one stays and is skipped when popped (the kernel tests it as Frontier.pop does).
* Indexed (`sift_up`, `sift_hole`, `pop_indexed`; astar): `pos[cell]` tracks where each cell's
  single entry is, so a cheaper path lowers the key in place (`sift_up` from `pos[cell]`), and
  an expansion's best new entry and the next pop are one walk down the heap (`sift_hole`).
  Measured on the MovingAI maps: the lazy flavour is slower for A*, whose ~0.5-1 re-parentings
  per expansion become extra pushes and pops.

Both flavours are the same two walks (`_operations`): a hole rising to its place, and a hole
sunk to a leaf along the smaller children (chosen without branches) before the moved entry
rises from there - new entries on a grid mostly belong near the bottom, so this beats a
top-down sift with an early exit. The flavour is a compile-time constant of the walks, so the
lazy one carries no position writes. Imported only by compiled kernels (numba inline="always").
"""

from __future__ import annotations

import numpy as np

from navfw.grid.jit import import_numba

numba = import_numba()


@numba.njit(inline="always")
def before(fa, ha, ca, fb, hb, cb):
    """Open-list order: lower f, then lower h, then earlier insertion (counter)."""
    return fa < fb or (fa == fb and (ha < hb or (ha == hb and ca < cb)))


def _operations(track_positions: bool):
    """The heap's two walks, recording each moved entry's place in `pos` when `track_positions`."""

    @numba.njit(inline="always")
    def rise(heap, pos, i, f, h, c, cell):
        """Put entry (f, h, c, cell) in the hole at `i` and move it up to its place."""
        while i > 0:
            p = (i - 1) >> 1
            if not before(f, h, c, heap[4 * p], heap[4 * p + 1], heap[4 * p + 2]):
                break
            heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = \
                heap[4 * p], heap[4 * p + 1], heap[4 * p + 2], heap[4 * p + 3]
            if track_positions:
                pos[np.int64(heap[4 * i + 3])] = i
            i = p
        heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = f, h, c, cell
        if track_positions:
            pos[np.int64(cell)] = i

    @numba.njit(inline="always")
    def sink(heap, pos, size, f, h, c, cell):
        """With a hole at the root of `size` entries (the hole not counted), sink the hole to a
        leaf along the smaller children, then let entry (f, h, c, cell) rise from there."""
        i = 0
        while True:
            child = 2 * i + 1
            if child >= size:
                break
            right = child + 1
            fr, fc = heap[4 * right], heap[4 * child]
            hr, hc = heap[4 * right + 1], heap[4 * child + 1]
            take = (right < size) & ((fr < fc) | ((fr == fc) & (
                (hr < hc) | ((hr == hc) & (heap[4 * right + 2] < heap[4 * child + 2])))))
            child += np.int64(take)
            heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = \
                heap[4 * child], heap[4 * child + 1], heap[4 * child + 2], heap[4 * child + 3]
            if track_positions:
                pos[np.int64(heap[4 * i + 3])] = i
            i = child
        rise(heap, pos, i, f, h, c, cell)

    return rise, sink


sift_up, sift_hole = _operations(True)
_rise, _sink = _operations(False)
#: The lazy flavour's stand-in for `pos` (never read or written).
_NO_POSITIONS = np.empty(0, dtype=np.int32)


@numba.njit(inline="always")
def pop_indexed(heap, pos, size):
    """Remove the first of `size` > 0 entries of an indexed heap: the last entry fills the hole."""
    size -= 1
    if size > 0:
        last = 4 * size
        sift_hole(heap, pos, size, heap[last], heap[last + 1], heap[last + 2], heap[last + 3])


@numba.njit(inline="always")
def push(heap, size, f, h, c, cell):
    """Insert (f, h, c, cell) into the lazy heap of `size` entries (room for one more is required)."""
    _rise(heap, _NO_POSITIONS, size, f, h, c, cell)


@numba.njit(inline="always")
def pop(heap, size):
    """Remove the first of `size` > 0 entries of a lazy heap (read heap[0:4] before calling)."""
    size -= 1
    if size > 0:
        last = 4 * size
        _sink(heap, _NO_POSITIONS, size, heap[last], heap[last + 1], heap[last + 2], heap[last + 3])
