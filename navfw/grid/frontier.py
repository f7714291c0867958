"""The open list of navfw's best-first grid searches, with the grid planners' tie-breaking.

Lowest f first, ties by lowest h, then by insertion order. Improving a node's g pushes a new
entry; entries left behind are recognised as stale when popped and skipped (lazy deletion).
Grid planners written in Python (JPS, Theta*, third-party ones) share it so that they all
order their expansions the same way as the A* core.
"""

from __future__ import annotations

import heapq
import math
from typing import Generic, Hashable, TypeVar

import numpy as np

Node = TypeVar("Node", bound=Hashable)

_EPS = 1e-12


class Frontier(Generic[Node]):
    """Best-first frontier: `g`, `parent` and the closed set of one search."""

    def __init__(self, start: Node, h0: float, start_parent: Node | None = None, weight: float = 1.0) -> None:
        self.weight = weight
        self.g: dict[Node, float] = {start: 0.0}
        self.parent: dict[Node, Node | None] = {start: start_parent}
        self.closed: set[Node] = set()
        self.expanded = 0
        self._heap: list[tuple[float, float, int, Node]] = [(weight * h0, h0, 0, start)]
        self._count = 0

    def pop(self) -> tuple[Node, float] | None:
        """Close and return the best open node and its g, or None when the frontier is empty."""
        heap = self._heap
        while heap:
            f, h, _, node = heapq.heappop(heap)
            if node in self.closed:
                continue
            g = self.g[node]
            if f > g + self.weight * h + _EPS:      # stale: the node was improved since
                continue
            self.closed.add(node)
            self.expanded += 1
            return node, g
        return None

    def improve(self, node: Node, g: float, h: float, parent: Node) -> bool:
        """Record a path to `node` of cost `g` through `parent` if it beats the known one."""
        if g < self.g.get(node, math.inf) - _EPS:
            self.g[node] = g
            self.parent[node] = parent
            self._count += 1
            heapq.heappush(self._heap, (g + self.weight * h, h, self._count, node))
            return True
        return False

    def closed_cells(self) -> np.ndarray:
        """The closed (ix, iy) cells, sorted, as an (N, 2) int array (for plots)."""
        if not self.closed:
            return np.empty((0, 2), dtype=np.int64)
        return np.array(sorted(self.closed), dtype=np.int64)
