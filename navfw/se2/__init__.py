"""SE(2) planning on grids: Dubins and Reeds-Shepp curves, footprint cell masks, and the compiled
search core shared by the `hybrid-astar` and `lattice` planners."""

import importlib as _importlib
from typing import Any as _Any

#: The public base classes (the SE(2) grid planner base class),
#: loaded on first use so that importing the package stays cheap:
#: `from navfw.se2 import SE2GridPlanner`.
_BASES = {
    "SE2GridPlanner": "navfw.se2.planning",
    "SE2GridParams": "navfw.se2.planning",
}


def __getattr__(name: str) -> _Any:
    module = _BASES.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(_importlib.import_module(module), name)
