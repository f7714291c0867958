"""Plugins with the contract bugs `navfw check` must catch (fixtures of tests/test_kit_catches.py),
each otherwise well-formed: a planner whose tie-breaking follows hash() of strings, a world whose
polygon check ignores the heading, a world whose motion check reports contacts on free motions.

They live in a module (not in the test) so that the kit's fresh processes can import them.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from navfw import Plan, PlanStatus, Planner, param
from navfw.footprint import Disc, Polygon
from navfw.grid import OccupancyGrid
from navfw.grid.world import GridLayers, GridWorld
from navfw.interfaces import interpolate_pose
from navfw.pose import Pose
from navfw.types import Contact

#: 8-connected moves by name; HashTiePlanner visits them in hash() order of these names.
MOVES = {"east": (1, 0), "north-east": (1, 1), "north": (0, 1), "north-west": (-1, 1),
         "west": (-1, 0), "south-west": (-1, -1), "south": (0, -1), "south-east": (1, -1)}


class HashTiePlanner(Planner):
    """Dijkstra on the occupancy grid whose equal-cost ties follow hash() of the move names."""

    def solve(self, problem):
        grid = problem.world.occupancy(None, problem.footprint)
        start = grid.cell_of(problem.start[0], problem.start[1])
        goal = grid.cell_of(problem.goal[0], problem.goal[1])
        order = sorted(MOVES, key=hash)                 # differs from process to process
        best = {start: 0.0}
        parent: dict = {start: None}
        frontier = [(0.0, 0, start)]                    # equal costs pop in push order
        pushed = 0
        while frontier:
            cost, _, cell = heapq.heappop(frontier)
            if cell == goal:
                break
            if cost > best[cell]:
                continue
            for move in order:
                dx, dy = MOVES[move]
                nx, ny = cell[0] + dx, cell[1] + dy
                if not grid.in_grid(nx, ny) or grid.blocked[ny, nx]:
                    continue
                if dx and dy and (grid.blocked[cell[1], nx] or grid.blocked[ny, cell[0]]):
                    continue
                new = cost + grid.resolution       # every move costs one step: many equal paths
                if new < best.get((nx, ny), math.inf) - 1e-12:
                    best[(nx, ny)] = new
                    parent[(nx, ny)] = cell
                    pushed += 1
                    heapq.heappush(frontier, (new, pushed, (nx, ny)))
        if goal not in parent:
            return Plan(PlanStatus.NO_PATH, message="the goal's cell is not reachable")
        cells = [goal]
        while parent[cells[-1]] is not None:
            cells.append(parent[cells[-1]])
        path = np.array([grid.center(ix, iy) for ix, iy in reversed(cells)], dtype=float)
        path[0], path[-1] = problem.start[:2], problem.goal[:2]
        return Plan(PlanStatus.SOLVED, path, float(np.hypot(*np.diff(path, axis=0).T).sum()))


@dataclass(frozen=True)
class StripesParams:
    spacing: float = param(0.5, "metres between the 0.1 m thick horizontal walls", low=0.2)


class StripesWorld(GridWorld):
    """A 10 m square, 0.1 m cells, crossed by thin horizontal walls (a world that gets it right)."""

    Params = StripesParams

    def build_layers(self) -> GridLayers:
        n = 100
        blocked = np.zeros((n, n), dtype=bool)
        every = int(round(self.params.spacing / 0.1))
        blocked[every // 2::every, 10:90] = True        # walls leave a 1 m margin on each side
        grid = OccupancyGrid(blocked, 0.0, 0.0, 0.1)
        return GridLayers(grid, grid)


class HeadingBlindWorld(StripesWorld):
    """The stripes, but a polygon footprint is checked as if the robot faced +x (heading 0)."""

    def collision(self, pose, footprint=Disc(0.0)):
        if isinstance(footprint, Polygon):
            pose = Pose(pose[0], pose[1], 0.0)
        return super().collision(pose, footprint)


class StrictMotionWorld(StripesWorld):
    """The stripes, but a motion 'touches' a wall when it passes within 0.3 m of one."""

    def motion_contact(self, a, b, footprint=Disc(0.0)):
        margin = Disc(footprint.bounding_radius + 0.3)
        steps = max(2, int(math.dist(a, b) / 0.02) + 1)
        for k in range(steps + 1):
            t = k / steps
            hit = super().collision(interpolate_pose(Pose.of(a), Pose.of(b), t), margin)
            if hit is not None:
                return Contact(t, hit)
        return None
