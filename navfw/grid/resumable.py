"""The resumable-search state the compiled grid cores share (numba helpers, inlined).

A core (navfw.grid.astar_kernel, jps_kernel, theta_kernel) runs until solved, exhausted or out of
budget, or pauses and is called again with `resume` to go on. What it carries between calls
lives in a small int64 array `st` (slots S_*): the query's stamp, the open list's size, the
insertion counter, the expansions so far. Per-cell entries are valid where `mark` holds the
stamp (qid: seen, qid + 1: closed), so a query never clears whole-grid arrays; the stamp
persists across queries and the marks are cleared once when it wraps. These helpers are the
start, resume and pause of that state, inlined into each core (numba inline="always"): they
run once per call, outside the expansion loop. Imported only by compiled kernels.
"""

from __future__ import annotations

from navfw.grid.jit import import_numba

numba = import_numba()

# State slots carried between calls; the stamp persists across queries.
S_QID, S_SIZE, S_COUNTER, S_EXPANDED = range(4)
STATE_SLOTS = 4
#: Stamps stay below this (int32 marks); on wrap-around the marks are cleared once.
QID_LIMIT = 2**31 - 2


@numba.njit(inline="always")
def start_query(st, mark, g, parent, heap, start, start_parent, f0, h0):
    """A fresh query: the next stamp (clearing `mark` when stamps wrap), `start` seen with
    g = 0 and parent `start_parent`, the open list holding only start's entry (f0, h0, 0)."""
    qid = st[S_QID] + 2
    if qid >= QID_LIMIT:
        mark[:] = 0
        qid = 2
    st[S_QID] = qid
    mark[start] = qid
    g[start] = 0.0
    parent[start] = start_parent
    heap[0], heap[1], heap[2], heap[3] = f0, h0, 0.0, float(start)
    st[S_SIZE] = 1
    st[S_COUNTER] = 0
    st[S_EXPANDED] = 0


@numba.njit(inline="always")
def resume_query(st, heap):
    """(stamp, open-list size, insertion counter, expansions, heap capacity in entries) of the
    query in `st`, to go on from."""
    return st[S_QID], st[S_SIZE], st[S_COUNTER], st[S_EXPANDED], heap.shape[0] // 4


@numba.njit(inline="always")
def pause_query(st, size, counter, expanded):
    """Keep the query's open-list size, counter and expansions for the next call."""
    st[S_SIZE] = size
    st[S_COUNTER] = counter
    st[S_EXPANDED] = expanded
