"""Weighted A*: f = g + epsilon * h, trading optimality for fewer expansions.

With a consistent heuristic (every `heuristic` here that is admissible for the chosen
`diagonal_cost`, and terrain costs >= 1) the path found costs at most epsilon times the
optimum, even without reopening closed nodes. The bound is reported in the plan's stats
(`suboptimality_bound`) and message; it is omitted, with a warning in the message, when the
heuristic is not admissible, because then no bound holds.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from navfw.grid import OccupancyGrid
from navfw.grid.search import SearchResult, astar, heuristic_is_admissible
from navfw.params import param
from navfw.types import Plan
from navfw.grid.planner import GridPlanner, GridPlannerParams


@dataclass(frozen=True)
class WeightedAStarParams(GridPlannerParams):
    epsilon: float = param(2.0, "heuristic weight: f = g + epsilon*h; the cost is at most epsilon x "
                           "optimal (1 = plain A*)", low=1.0, high=1e6)


class WeightedAStar(GridPlanner):
    """Weighted A* (f = g + epsilon*h): fewer expansions, cost within epsilon x optimal."""

    Params: ClassVar[type] = WeightedAStarParams
    fused_core: ClassVar[str | None] = "astar"

    def option_fields(self) -> dict[str, float]:
        return {"weight": self.params.epsilon}

    def warm_up(self, world) -> None:
        """Load the compiled A* kernel (and size its buffers) before the timed plan."""
        self.warm_up_compiled_astar(world)

    def search(self, grid: OccupancyGrid, start: tuple[int, int], goal: tuple[int, int]) -> SearchResult:
        return astar(grid.blocked, start, goal, self.options(), grid.cost)

    def annotate(self, plan: Plan, grid: OccupancyGrid) -> None:
        """The suboptimality bound in the stats and the message (or why none holds)."""
        eps = self.params.epsilon
        head, tail = self._notes_on(grid)
        extra = plan.stats.extra
        if tail is None:                      # no bound: the message is fixed
            extra["suboptimality_bound"] = None
            plan.message = head
            return
        at_least = plan.cost / eps
        extra["suboptimality_bound"] = eps
        extra["optimal_cost_at_least"] = at_least
        plan.message = f"{head}{plan.cost:.4g}{tail}{at_least:.4g})"

    def _notes_on(self, grid: OccupancyGrid) -> tuple[str, str | None]:
        """What a solved plan's message says on `grid` with these parameters: (the text before
        the cost, the text between the cost and the optimum's lower bound) when the bound
        holds, else (the whole message saying why not, None); decided once per parameters and
        grid (the last pair asked)."""
        last = self.__dict__.get("_last_notes")
        if last is not None and last[0] is self.params and last[1] is grid:
            return last[2]
        p = self.params
        cheap_terrain = grid.cost is not None and float(grid.cost.min()) < 1.0
        head = f"weighted A* (epsilon={p.epsilon:g}): "
        if heuristic_is_admissible(p.heuristic, p.diagonal_cost) and not cheap_terrain:
            notes = (f"{head}cost ", f" is within {p.epsilon:g}x the optimum (optimum >= ")
        else:
            why = ("terrain costs below 1 make the heuristic overestimate" if cheap_terrain else
                   f"heuristic {p.heuristic!r} is not admissible with diagonal_cost={p.diagonal_cost:g}")
            notes = (f"{head}no suboptimality bound, {why}", None)
        self.__dict__["_last_notes"] = (p, grid, notes)
        return notes
