"""SE(2) planning on grids: Dubins and Reeds-Shepp curves, footprint cell masks, and the compiled
search core shared by the `hybrid-astar` and `lattice` planners."""

from navfw.lazy import exports as _exports

#: The public base classes (the SE(2) grid planner base class),
#: loaded on first use so that importing the package stays cheap:
#: `from navfw.se2 import SE2GridPlanner`.
_BASES = {
    "SE2GridPlanner": "navfw.se2.planning",
    "SE2GridParams": "navfw.se2.planning",
}


__getattr__ = _exports(__name__, _BASES)
