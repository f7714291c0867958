"""OMPL's PRM and PRM* driven from the calling thread: no helper thread, so no deadlock, and a
budget of polls or milestones that reproduces a run from its seed.

`PRM::solve` in the `ompl` 2.0.1 wheel starts a solution-checking thread. With a goal of several
states (an SE(2) goal without a heading is 16 of them) that thread adds the goal states it has not
yet added as milestones, making motion checks - Python calls - while it holds the roadmap's mutex,
and the calling thread waits for that mutex while it holds the Python lock: both wait for good
(raw OMPL with a 16-state `GoalStates` hangs the same way). And a Python termination condition
polled from that thread would deadlock when `solve` joins it, so the family could only stop on a
C++ time limit and no run was reproducible.

What the binding exposes avoids the thread entirely:

- `solve` with a condition that is already true adds the start states and one goal state as
  milestones from the calling thread, and its helper thread ends before doing anything; called
  once per goal state it puts every (valid) goal state into the roadmap ("priming").
- `growRoadmapPtc` / `expandRoadmapPtc` grow the roadmap in the calling thread under any
  condition, Python ones included. They run in rounds of two parts growing to one part expanding,
  PRM's own 2:1 ratio, measured in polls of the condition instead of seconds.
- After each round the roadmap (`getPlannerData`: its start and goal vertices carry their
  connected component as tag) says whether a start and a goal are connected; when they are, the
  cheapest path between them (Dijkstra on the objective's motion costs) is the solution, handed
  to the problem definition as PRM's would be. Like OMPL's own loop, both PRM and PRM* go on
  until the budget ends (or a solution meets the objective's cost threshold), and every
  improvement is recorded (the anytime curve).
"""

from __future__ import annotations

import heapq
import time
from dataclasses import dataclass, field
from typing import Any, Callable

from navfw.ompl.discovery import modules

#: The smallest round unit: a round grows for two units and expands for one.
MIN_ROUND = 32
#: A round's unit is this fraction of the polls made so far (at least MIN_ROUND), so the
#: solution checks between rounds cost a bounded share of the work.
ROUND_FRACTION = 8


@dataclass
class RoadmapRun:
    """What driving the roadmap produced: OMPL's status name, the solution's cost (None when
    none), the rounds and solution checks made, and (seconds, cost) at each improvement."""

    status: str
    cost: float | None = None
    rounds: int = 0
    checks: int = 0
    check_s: float = 0.0
    cost_curve: list[tuple[float, float]] = field(default_factory=list)


class _Chunk:
    """A termination condition for one part of a round: `polls` polls of the run's budget, or
    the budget's own stop, or the milestone budget reached."""

    def __init__(self, budget: Any, polls: int, milestones: int | None,
                 count: Callable[[], int]) -> None:
        self.budget = budget
        self.left = polls
        self.milestones = milestones
        self.count = count
        self.stopped = False

    def __call__(self) -> bool:
        try:
            if self.stopped:
                return True
            if self.left <= 0:
                return True
            if self.milestones is not None and self.count() >= self.milestones:
                self.budget.stopped_by = "milestones"
                self.stopped = True
                return True
            if self.budget():
                self.stopped = True
                return True
            self.left -= 1
            return False
        except BaseException as exc:  # noqa: BLE001 - never let an exception cross into C++
            self.budget.counters.record(exc)
            self.budget.stopped_by = "interrupted" if isinstance(exc, KeyboardInterrupt) else "error"
            self.stopped = True
            return True


def drive(planner: Any, query: Any, budget: Any, *,
          milestones: int | None = None, started: float | None = None,
          read: Callable[[Any], tuple[float, ...]] | None = None) -> RoadmapRun:
    """Grow `planner`'s roadmap (PRM or PRMstar, set up on query.pdef) in this thread until
    `budget` (navfw.ompl.query.Budget) or the milestone budget ends it, or a solution satisfies
    the objective (OMPL's own stop: never, for path length without a cost threshold); the best
    solution found is added to query.pdef."""
    ob, _, _ = modules()
    started = time.perf_counter() if started is None else started
    status = _prime(planner, query, ob)
    if status is not None:
        return RoadmapRun(status)
    run = RoadmapRun("TIMEOUT")
    best: float | None = None
    cache: dict[tuple[Any, Any], float] = {}
    count = planner.milestoneCount
    while True:
        grow = max(MIN_ROUND, budget.calls // ROUND_FRACTION)
        first = _Chunk(budget, 2 * grow, milestones, count)
        planner.growRoadmapPtc(ob.PlannerTerminationCondition(first))
        second = _Chunk(budget, grow, milestones, count)
        if not first.stopped:
            planner.expandRoadmapPtc(ob.PlannerTerminationCondition(second))
        run.rounds += 1
        if budget.counters.error is not None:
            break
        check_started = time.perf_counter()
        found = _best_path(planner, query, ob, cache, read)
        run.checks += 1
        run.check_s += time.perf_counter() - check_started
        if found is not None and (best is None or found[0] < best - 1e-12):
            best = found[0]
            query.pdef.clearSolutionPaths()
            query.pdef.addSolutionPath(found[1], False, 0.0, planner.getName())
            run.cost_curve.append((time.perf_counter() - started, best))
            if query.objective.isSatisfied(ob.Cost(best)):
                budget.stopped_by = "solution"
                break
        if first.stopped or second.stopped:
            break
    if best is not None:
        run.status, run.cost = "EXACT_SOLUTION", best
    return run


def _prime(planner: Any, query: Any, ob: Any) -> str | None:
    """Put the start states and every goal state into the roadmap from this thread (see the
    module docstring); the status name when no valid start or goal exists, else None."""
    goal = query.pdef.getGoal()
    samples = int(goal.maxSampleCount()) if hasattr(goal, "maxSampleCount") else 1
    done = ob.timedPlannerTerminationCondition(0.0)
    status = "TIMEOUT"
    for _ in range(max(1, samples)):
        status = planner.solve(done).getStatus().name
        if status in ("INVALID_START", "UNRECOGNIZED_GOAL_TYPE"):
            break
    query.pdef.clearSolutionPaths()
    data = ob.PlannerData(query.si)
    planner.getPlannerData(data)
    if data.numStartVertices() == 0:
        return "INVALID_START"
    if data.numGoalVertices() == 0:
        return "INVALID_GOAL" if status != "UNRECOGNIZED_GOAL_TYPE" else status
    return None


def _best_path(planner: Any, query: Any, ob: Any, cache: dict[tuple[Any, Any], float],
               read: Callable[[Any], tuple[float, ...]] | None) -> tuple[float, Any] | None:
    """(cost, PathGeometric) of the cheapest roadmap path from a start to a goal vertex, or None
    when no start shares a connected component with a goal. Edge costs are the objective's
    motion costs, cached by the vertices' coordinates across checks."""
    data = ob.PlannerData(query.si)
    planner.getPlannerData(data)
    vertex = data.getVertex
    starts = [data.getStartIndex(i) for i in range(data.numStartVertices())]
    goals = {data.getGoalIndex(i) for i in range(data.numGoalVertices())}
    start_tags = {vertex(i).getTag() for i in starts}
    if not any(vertex(g).getTag() in start_tags for g in goals):
        return None
    value = query.si.getStateSpace().getValueAddressAtIndex
    n = data.numVertices()
    states = [vertex(i).getState() for i in range(n)]
    keys = [read(s) if read is not None else (value(s, 0), value(s, 1)) for s in states]
    motion_cost = query.objective.motionCost
    get_edges = data.getEdges
    dist = {i: 0.0 for i in starts}
    prev: dict[int, int] = {}
    heap = [(0.0, i) for i in starts]
    heapq.heapify(heap)
    done: set[int] = set()
    while heap:
        d, u = heapq.heappop(heap)
        if u in done:
            continue
        done.add(u)
        if u in goals:
            return d, _path(query.si, states, prev, u)
        for v in get_edges(u):
            key = (keys[u], keys[v])
            w = cache.get(key)
            if w is None:
                w = cache[key] = float(motion_cost(states[u], states[v]).value())
            nd = d + w
            if nd < dist.get(v, float("inf")):
                dist[v] = nd
                prev[v] = u
                heapq.heappush(heap, (nd, v))
    return None


def _path(si: Any, states: list[Any], prev: dict[int, int], end: int) -> Any:
    """The PathGeometric through the roadmap vertices from a start to `end`."""
    from ompl import geometric as og

    chain = [end]
    while chain[-1] in prev:
        chain.append(prev[chain[-1]])
    path = og.PathGeometric(si)
    for i in reversed(chain):
        path.append(states[i])
    return path
