"""Stable Sparse RRT (Li, Littlefield & Bekris, IJRR 2016) over a navfw robot model.

The tree grows by propagating a node's full robot state (pose, velocities, steering) through
the robot's own noise-free `step` under a random command (v, w) held for a random number of
time steps, exactly as the OMPL control planners' propagator does. SST's two radii keep it
sparse and let it improve its solution:

- **Best-near selection** (delta_bn): of the active nodes within delta_bn of a random sample,
  extend the one with the lowest cost from the root (the nearest one when none is that close).
- **Witnesses** (delta_s): every node is represented by its nearest witness; a new node closer
  than delta_s to a witness is kept only if it is cheaper than the witness's representative,
  which then turns inactive (never selected again); an inactive leaf is removed from the tree,
  and so on up its branch while the parents are inactive leaves too.

Distances are on (x, y) plus the heading counted as the chord `heading_weight * 2 sin(|dtheta|/2)`
(points [x, y, h cos theta, h sin theta], so the distance is Euclidean in R^4); velocities and
steering are not part of the metric. The cost is the path length in the plane (what every navfw
planner reports). Additions of ours, both conservative: a propagation stops at the first step
that reaches the goal region (the control's duration is cut there), and a new node whose cost
plus its straight-line distance to the goal region cannot beat the best solution is dropped
(branch and bound; path length is never shorter than that distance). The best solution is kept
as its control sequence when found, so pruning cannot lose it; its cost never increases.

The hot loop is one Python `robot.step`, one world collision query and one motion query (the
step's straight motion, so it cannot cut an obstacle between two free states) per time step; the
nearest-node and nearest-witness searches are numpy over preallocated arrays (inactive nodes
are moved far away instead of masked), and the random numbers come in seeded blocks.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from navfw.types import Command, RobotState
from navfw.compile_clock import planning_clock

#: Where an inactive node's metric point is moved to: no sample is ever near it.
_FAR = 1e100
#: Random numbers are drawn in blocks of this many iterations (one draw per block).
_BLOCK = 256


@dataclass(frozen=True)
class SSTSettings:
    """SST's radii and budget, the command box and the goal region."""

    delta_bn: float
    delta_s: float
    goal_bias: float
    iterations: int | None
    time_limit: float
    v_min: float
    v_max: float
    w_max: float
    min_steps: int
    max_steps: int
    goal_tolerance: float
    heading_tolerance: float
    heading_weight: float = 0.5


@dataclass
class SSTResult:
    """What the search found: the best solution's controls (empty if none) and its cost,
    else the control sequence to the node nearest the goal; counts and the improving costs."""

    controls: list[list[float]]
    cost: float
    solved: bool
    goal_gap: float
    iterations: int
    stopped_by: str
    collision_checks: int
    motion_checks: int
    nodes_added: int
    nodes_pruned: int
    witnesses: int
    #: [iteration, cost] every time the best solution improved (non-increasing costs).
    cost_history: list[list[float]] = field(default_factory=list)
    #: (seconds since the search started, cost) at the same improvements.
    cost_curve: list[tuple[float, float]] = field(default_factory=list)
    #: Alive nodes' (x, y) and their (parent, child) index pairs into that array, for drawing.
    vertices: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))
    edges: np.ndarray = field(default_factory=lambda: np.empty((0, 2), dtype=int))


class _Points:
    """A growable (n, 4) array of metric points [x, y, h cos theta, h sin theta]."""

    def __init__(self, capacity: int = 1024) -> None:
        self.data = np.empty((capacity, 4))
        self.n = 0

    def add(self, point: np.ndarray) -> int:
        if self.n == len(self.data):
            grown = np.empty((2 * len(self.data), 4))
            grown[:self.n] = self.data[:self.n]
            self.data = grown
        self.data[self.n] = point
        self.n += 1
        return self.n - 1

    def sq_distances(self, point: np.ndarray) -> np.ndarray:
        diff = self.data[:self.n] - point
        return np.einsum("ij,ij->i", diff, diff)


def search(start: RobotState, step: Callable[[RobotState, Command], RobotState],
           collides: Callable[[float, float, float], Any], bounds: Any,
           goal: tuple[float, float, float | None], settings: SSTSettings,
           rng: np.random.Generator,
           blocked: Callable[[RobotState, RobotState], bool] | None = None) -> SSTResult:
    """Grow an SST tree from `start` until the budget ends; see the module docstring.

    `step(state, command)` is the noise-free robot step, `collides(x, y, theta)` the world's
    footprint query (None when free), `blocked(a, b)` whether the motion of one step from a to
    b touches an obstacle (the world's motion query; None: states only), `goal` is
    (x, y, theta or None).
    """
    s = settings
    h = s.heading_weight
    gx, gy, gtheta = goal
    r_bn2, r_s2 = s.delta_bn ** 2, s.delta_s ** 2
    tol2 = s.goal_tolerance ** 2 * (1.0 + 1e-12)       # the cheap test before goal_gap's exact one

    def metric(x: float, y: float, theta: float) -> np.ndarray:
        return np.array((x, y, h * math.cos(theta), h * math.sin(theta)))

    def goal_gap(x: float, y: float, theta: float) -> float:
        """0 inside the goal region, else how far outside (metres; heading scaled onto metres)."""
        gap = math.hypot(x - gx, y - gy) - s.goal_tolerance
        if gtheta is not None:
            err = abs((theta - gtheta + math.pi) % (2.0 * math.pi) - math.pi)
            gap = max(gap, (err - s.heading_tolerance) * s.goal_tolerance / s.heading_tolerance)
        return max(gap, 0.0)

    # The tree: per node its robot state, parent, control [v, w, steps], child count, cost.
    points = _Points()
    states: list[RobotState] = [start]
    parents: list[int] = [-1]
    controls: list[tuple[float, float, int]] = [(0.0, 0.0, 0)]
    children: list[int] = [0]
    alive: list[bool] = [True]
    active: list[bool] = [True]
    cost = np.zeros(1024)
    points.add(metric(start.x, start.y, start.theta))
    witnesses = _Points()
    witnesses.add(points.data[0])
    representative: list[int] = [0]

    best_cost = math.inf
    best_controls: list[list[float]] = []
    history: list[list[float]] = []
    curve: list[tuple[float, float]] = []
    nearest_gap, nearest_node = goal_gap(start.x, start.y, start.theta), 0
    checks = motions = added = pruned = 0
    started = time.perf_counter()

    def chain(node: int) -> list[list[float]]:
        out = []
        while parents[node] >= 0:
            v, w, k = controls[node]
            out.append([v, w, k])
            node = parents[node]
        return out[::-1]

    deadline = planning_clock() + s.time_limit
    stopped_by = "iterations"
    width, height = bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin
    span_v, span_w = s.v_max - s.v_min, 2.0 * s.w_max
    span_k = s.max_steps - s.min_steps + 1
    iteration = 0
    block = np.empty((0, 7))
    while True:
        if s.iterations is not None and iteration >= s.iterations:
            break
        if planning_clock() >= deadline:
            stopped_by = "time_limit"
            break
        row = iteration % _BLOCK
        if row == 0:
            block = rng.random((_BLOCK, 7))
        u = block[row]
        iteration += 1
        # 1. sample (the goal with probability goal_bias) and select the best node near it
        if u[0] < s.goal_bias:
            target = metric(gx, gy, gtheta if gtheta is not None else 2.0 * math.pi * u[3])
        else:
            target = metric(bounds.xmin + width * u[1], bounds.ymin + height * u[2],
                            -math.pi + 2.0 * math.pi * u[3])
        d2 = points.sq_distances(target)
        near_cost = np.where(d2 <= r_bn2, cost[:points.n], np.inf)
        selected = int(near_cost.argmin())
        if not near_cost[selected] < np.inf:
            selected = int(d2.argmin())
        # 2. propagate a random command for a random duration, while valid
        command = Command(s.v_min + span_v * u[4], -s.w_max + span_w * u[5])
        steps = s.min_steps + min(int(span_k * u[6]), span_k - 1)
        rs = states[selected]
        new_cost = float(cost[selected])
        taken = 0
        in_goal = False
        for _ in range(steps):
            nxt = step(rs, command)
            checks += 1
            if collides(nxt.x, nxt.y, nxt.theta) is not None:
                break
            if blocked is not None:
                motions += 1
                if blocked(rs, nxt):
                    break
            new_cost += math.hypot(nxt.x - rs.x, nxt.y - rs.y)
            rs = nxt
            taken += 1
            dx, dy = rs.x - gx, rs.y - gy
            if dx * dx + dy * dy <= tol2 and goal_gap(rs.x, rs.y, rs.theta) == 0.0:
                in_goal = True
                break
        if taken < s.min_steps and not in_goal:
            continue
        # Branch and bound on the straight-line distance to the goal region only: the heading
        # part of goal_gap is no lower bound on length (a unicycle turns on the spot).
        bound = 0.0 if in_goal else max(math.hypot(rs.x - gx, rs.y - gy) - s.goal_tolerance, 0.0)
        if new_cost + bound >= best_cost:        # cannot beat the solution in hand
            continue
        if in_goal:                              # a better solution, kept whatever SST keeps
            best_cost = new_cost
            best_controls = chain(selected) + [[command.v, command.w, taken]]
            history.append([iteration, new_cost])
            curve.append((time.perf_counter() - started, new_cost))
        # 3. is it locally the best? (its witness's representative is costlier, or none)
        point = metric(rs.x, rs.y, rs.theta)
        wd2 = witnesses.sq_distances(point)
        witness = int(wd2.argmin())
        if wd2[witness] > r_s2:
            witness = witnesses.add(point)
            representative.append(-1)
        peer = representative[witness]
        if peer >= 0 and cost[peer] <= new_cost:
            continue
        # 4. add the node; the dominated peer turns inactive and dead branches are removed
        node = points.add(point)
        if node == len(cost):
            cost = np.concatenate([cost, np.zeros(len(cost))])
        cost[node] = new_cost
        states.append(rs)
        parents.append(selected)
        controls.append((command.v, command.w, taken))
        children.append(0)
        alive.append(True)
        active.append(True)
        children[selected] += 1
        added += 1
        representative[witness] = node
        if peer >= 0:
            active[peer] = False
            points.data[peer] = _FAR
            while peer >= 0 and not active[peer] and children[peer] == 0 and alive[peer]:
                alive[peer] = False
                pruned += 1
                parent = parents[peer]
                children[parent] -= 1
                peer = parent
        if not in_goal:
            gap = goal_gap(rs.x, rs.y, rs.theta)
            if gap < nearest_gap:
                nearest_gap, nearest_node = gap, node
    solved = best_cost < math.inf
    kept = [i for i in range(len(states)) if alive[i]]
    index = {node: k for k, node in enumerate(kept)}
    vertices = np.array([(states[i].x, states[i].y) for i in kept], dtype=float).reshape(-1, 2)
    edges = np.array([(index[parents[i]], index[i]) for i in kept if parents[i] >= 0
                      and parents[i] in index], dtype=int).reshape(-1, 2)
    return SSTResult(
        controls=best_controls if solved else chain(nearest_node),
        cost=best_cost if solved else math.inf, solved=solved,
        goal_gap=0.0 if solved else nearest_gap, iterations=iteration, stopped_by=stopped_by,
        collision_checks=checks, motion_checks=motions, cost_curve=curve, nodes_added=added, nodes_pruned=pruned, witnesses=witnesses.n,
        cost_history=history, vertices=vertices, edges=edges)
