"""A lazy-deletion binary heap for numba kernels: the open list of navfw.grid.frontier.Frontier.

Entries are (f, h, counter, cell), four float64 each in one flat array (exact for counters and
cells below 2**53), ordered by f, then h, then counter, as Frontier orders them. Improving a
node pushes a new entry; the old one stays and is skipped when popped (the kernels test it the
way Frontier.pop does), so the kernels expand exactly the nodes of their Python references.
Imported only by compiled kernels.
"""

from __future__ import annotations

from navfw.grid.jit import import_numba

numba = import_numba()


@numba.njit(inline="always")
def before(fa, ha, ca, fb, hb, cb):
    """Open-list order: lower f, then lower h, then earlier insertion (counter)."""
    return fa < fb or (fa == fb and (ha < hb or (ha == hb and ca < cb)))


@numba.njit(inline="always")
def push(heap, size, f, h, c, cell):
    """Insert (f, h, c, cell) into the heap of `size` entries (room for one more is required)."""
    i = size
    while i > 0:
        p = (i - 1) >> 1
        if not before(f, h, c, heap[4 * p], heap[4 * p + 1], heap[4 * p + 2]):
            break
        heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = \
            heap[4 * p], heap[4 * p + 1], heap[4 * p + 2], heap[4 * p + 3]
        i = p
    heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = f, h, c, cell


@numba.njit(inline="always")
def pop(heap, size):
    """Remove the first of `size` > 0 entries (read heap[0:4] before calling)."""
    size -= 1
    if size == 0:
        return
    last = 4 * size
    f, h, c, cell = heap[last], heap[last + 1], heap[last + 2], heap[last + 3]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        right = child + 1
        if right < size and before(heap[4 * right], heap[4 * right + 1], heap[4 * right + 2],
                                   heap[4 * child], heap[4 * child + 1], heap[4 * child + 2]):
            child = right
        if not before(heap[4 * child], heap[4 * child + 1], heap[4 * child + 2], f, h, c):
            break
        heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = \
            heap[4 * child], heap[4 * child + 1], heap[4 * child + 2], heap[4 * child + 3]
        i = child
    heap[4 * i], heap[4 * i + 1], heap[4 * i + 2], heap[4 * i + 3] = f, h, c, cell
