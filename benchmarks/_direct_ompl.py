"""Direct-OMPL RRT* set up the same way by the benchmarks that compare navfw against it."""

from __future__ import annotations

import time
from typing import Any, Callable


def rrtstar(si: Any, start: tuple[float, float], goal: tuple[float, float],
            tolerance: float, objective: Callable[[Any], Any] | None = None) -> tuple[Any, Any]:
    """(planner, problem definition): OMPL's RRT* on a set-up R^2 SpaceInformation, minimising
    path length from `start` to `goal` (or `objective(si)`, an OMPL optimization objective)."""
    from ompl import base as ob, geometric as og

    pdef = ob.ProblemDefinition(si)
    space = si.getStateSpace()
    s, g = space.allocState(), space.allocState()
    s[0], s[1] = start
    g[0], g[1] = goal
    pdef.setStartAndGoalStates(s, g, tolerance)
    pdef.setOptimizationObjective(objective(si) if objective is not None
                                  else ob.PathLengthOptimizationObjective(si))
    planner = og.RRTstar(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    return planner, pdef


def solve_iterations(planner: Any, iterations: int) -> float:
    """Run `planner` for exactly `iterations` termination-condition polls; returns seconds."""
    from ompl import base as ob

    count = [0]

    def stop() -> bool:
        count[0] += 1
        return count[0] > iterations

    started = time.perf_counter()
    planner.solve(ob.PlannerTerminationCondition(stop))
    return time.perf_counter() - started
