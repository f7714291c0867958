"""A seeded warehouse-like occupancy array (racks, aisles, cross-aisles, pallets) for the SE(2)
benchmark and tests: the kind of map nav2's Smac Hybrid-A* timings are quoted on."""

from __future__ import annotations

import numpy as np


def warehouse(size_m: float = 75.0, resolution: float = 0.05, seed: int = 0) -> np.ndarray:
    """blocked[iy, ix] for a size_m x size_m warehouse: walls, blocks of racks 1 m deep with
    2.6-3.4 m aisles, 4 m cross-aisles between blocks, scattered pallets; seeded."""
    rng = np.random.default_rng(seed)
    n = int(round(size_m / resolution))
    blocked = np.zeros((n, n), dtype=bool)
    cells = lambda metres: max(1, int(round(metres / resolution)))  # noqa: E731
    wall = cells(0.3)
    blocked[:wall, :] = blocked[-wall:, :] = True
    blocked[:, :wall] = blocked[:, -wall:] = True
    margin = cells(4.0)
    x = margin
    while x < n - margin:
        block_w = cells(rng.uniform(12.0, 20.0))
        x_end = min(x + block_w, n - margin)
        y = margin
        while y < n - margin - cells(1.0):
            rack = cells(1.0)
            blocked[y:y + rack, x:x_end] = True
            y += rack + cells(rng.uniform(2.6, 3.4))
        x = x_end + cells(4.0)
    # Pallets: small boxes in the open areas (never closing an aisle: at most 0.8 m).
    for _ in range(int(size_m * size_m / 60)):
        px, py = rng.integers(wall, n - wall, 2)
        w, h = cells(rng.uniform(0.4, 0.8)), cells(rng.uniform(0.4, 0.8))
        blocked[py:py + h, px:px + w] = True
    return blocked
