"""Whole-grid search buffers that cost memory only where a search reaches them.

numpy asks the kernel for transparent huge pages on every large array (madvise), so the first
write anywhere in a 2 MiB stretch maps and zeroes all of it. A search on a huge grid reaches a
fraction of the cells, scattered over most rows: on a 4000 x 4000 map one corner-to-corner A*
mapped 229 MB of huge pages for ~80 MB of 4 KiB pages actually written, and the first search
spent about a second zeroing them. `lazy_zeros` maps anonymous memory directly instead
(zero-filled, 4 KiB pages mapped on first write, never madvised), for grids above
LARGE_GRID_CELLS; smaller grids keep numpy's allocation (their buffers are touched in warm-up).
"""

from __future__ import annotations

import mmap

import numpy as np

#: Grids above this many cells are "large": their search buffers come from `lazy_zeros`, and
#: warm-ups neither touch those buffers nor run a whole search across the grid.
LARGE_GRID_CELLS = 1_000_000


def lazy_zeros(n: int, dtype: type | np.dtype) -> np.ndarray:
    """A zeroed 1-D array of n items whose memory is mapped page by page on first write."""
    dtype = np.dtype(dtype)
    nbytes = max(1, n * dtype.itemsize)
    return np.frombuffer(mmap.mmap(-1, nbytes), dtype=dtype, count=n)


def grid_buffer(n: int, dtype: type | np.dtype, cells: int) -> np.ndarray:
    """A zeroed 1-D buffer of n items for a grid of `cells` cells: `lazy_zeros` on large grids,
    numpy's allocation otherwise."""
    if cells > LARGE_GRID_CELLS:
        return lazy_zeros(n, dtype)
    return np.zeros(n, dtype=dtype)


def is_lazy(a: np.ndarray) -> bool:
    """Whether `a` is (a view of) a `lazy_zeros` buffer (memory tracemalloc does not see)."""
    base = a
    while isinstance(base, np.ndarray):
        base = base.base
    return isinstance(base, memoryview) and isinstance(base.obj, mmap.mmap)
