"""Small worlds the conformance kit builds itself: an open square, a wall with a gap, a
walled-off goal and a square with landmarks, each 10 m x 10 m on a 0.5 m grid.

Obstacles are whole grid cells, so every query (point, exact segment, grid) answers from one
layer and a planner's path can be judged by the world's own motion query without doubt.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from navfw.footprint import Footprint, Polygon
from navfw.grid import OccupancyGrid
from navfw.grid.world import GridLayers, GridWorld
from navfw.params import param

SIZE = 10.0
CELL = 0.5
_N = int(SIZE / CELL)
LAYOUTS = ("open", "wall-gap", "walled-goal", "landmarks")
#: Landmark cells of the "landmarks" layout (ix, iy).
_LANDMARK_CELLS = ((4, 4), (15, 4), (4, 15), (15, 15), (9, 12), (12, 7))


@dataclass(frozen=True)
class KitWorldParams:
    layout: str = param("open", "which test world: open square, wall with a gap, walled-off goal, "
                        "square with landmarks", choices=LAYOUTS)


class KitWorld(GridWorld):
    """A 10 m test square on a 0.5 m grid: open, a wall with a gap, a walled-off goal, landmarks."""

    Params = KitWorldParams

    def build_layers(self) -> GridLayers:
        blocked = np.zeros((_N, _N), dtype=bool)      # [iy, ix]
        landmarks = np.empty((0, 2))
        layout = self.params.layout
        if layout == "wall-gap":
            blocked[:, 9:11] = True                    # x in [4.5, 5.5] ...
            blocked[13:18, 9:11] = False               # ... except y in [6.5, 9]
        elif layout == "walled-goal":
            blocked[13:19, 13:19] = True               # a ring x, y in [6.5, 9.5], 0.5 m thick
            blocked[14:18, 14:18] = False
        elif layout == "landmarks":
            for ix, iy in _LANDMARK_CELLS:
                blocked[iy, ix] = True
            landmarks = np.array([((ix + 0.5) * CELL, (iy + 0.5) * CELL) for ix, iy in _LANDMARK_CELLS])
        grid = OccupancyGrid(blocked, 0.0, 0.0, CELL)
        names: tuple[str, ...] = ()
        labels = None
        if layout == "landmarks":
            labels = np.full(blocked.shape, -1, dtype=np.int32)
            for k, (ix, iy) in enumerate(_LANDMARK_CELLS):
                labels[iy, ix] = k
            names = tuple(f"landmark {k}" for k in range(len(_LANDMARK_CELLS)))
        return GridLayers(grid, grid, labels, names, landmarks)


@dataclass(frozen=True)
class Query:
    """One planning query on a kit world, and what a correct planner must answer."""

    title: str
    layout: str
    start: tuple[float, float]
    goal: tuple[float, float]
    expect: str            # "solved", "unreachable", "invalid_start" or "invalid_goal"
    radius: float = 0.0
    footprint: Footprint | None = None
    #: The query's part of check slugs, e.g. 'wall-gap-box' in 'solves-wall-gap-box'.
    slug: str = ""


#: Start and goal sit on cell centres, so grid planners end exactly on them too.
SOLVABLE = (
    Query("the open square", "open", (1.25, 1.25), (8.75, 8.75), "solved", slug="open"),
    Query("the wall with a gap", "wall-gap", (2.25, 2.25), (7.75, 2.25), "solved", slug="wall-gap"),
    Query("the wall with a gap, robot radius 0.3", "wall-gap", (2.25, 2.25), (7.75, 2.25),
          "solved", radius=0.3, slug="wall-gap-disc"),
    Query("the wall with a gap, a 0.8 x 0.4 m box robot", "wall-gap", (2.25, 2.25), (7.75, 2.25),
          "solved", footprint=Polygon.box(0.8, 0.4), slug="wall-gap-box"),
)
UNREACHABLE = Query("the walled-off goal", "walled-goal", (1.25, 1.25), (8.25, 8.25), "unreachable",
                    slug="walled-goal")
INVALID = (
    Query("a start inside the wall", "wall-gap", (4.75, 4.75), (7.75, 2.25), "invalid_start",
          slug="start-in-wall"),
    Query("a start outside the bounds", "wall-gap", (-1.0, 5.0), (7.75, 2.25), "invalid_start",
          slug="start-outside"),
    Query("a goal inside the wall", "wall-gap", (2.25, 2.25), (5.25, 3.25), "invalid_goal",
          slug="goal-in-wall"),
)


def kit_world(layout: str) -> KitWorld:
    """A fresh kit world of `layout` (registered under the name 'kit')."""
    world = KitWorld(layout=layout)
    return world
