"""navfw: a plugin framework for 2D robot navigation.

The public API is imported lazily so that `navfw --help` stays fast:

    import navfw
    world = navfw.create("world", "hw0", cell_size=0.1)
    plan = navfw.create("planner", "astar").plan(world, (2.45, -3.55), (0.95, -1.55))
    result = navfw.run(navfw.RunConfig(controller=navfw.PluginChoice("p")))
    navfw.register("planner", "mine", MyPlanner)   # usable by name in this process
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.3.0"

_LAZY = {
    "create": "navfw.registry",
    "load": "navfw.registry",
    "register": "navfw.registry",
    "unregister": "navfw.registry",
    "run": "navfw.runner",
    "build": "navfw.runner",
    "RunConfig": "navfw.runner",
    "PluginChoice": "navfw.runner",
    "Perturb": "navfw.runner",
    "RunResult": "navfw.results",
    "World": "navfw.interfaces",
    "Planner": "navfw.interfaces",
    "Robot": "navfw.interfaces",
    "Controller": "navfw.interfaces",
    "Estimator": "navfw.interfaces",
    "PlanSession": "navfw.interfaces",
    "Metric": "navfw.interfaces",
    "Smoother": "navfw.interfaces",
    "FinishedRun": "navfw.types",
    "Plan": "navfw.types",
    "PlanStatus": "navfw.types",
    "Problem": "navfw.types",
    "RobotState": "navfw.types",
    "Command": "navfw.types",
    "Target": "navfw.types",
    "param": "navfw.params",
    "Pose": "navfw.pose",
    "Disc": "navfw.footprint",
    "Polygon": "navfw.footprint",
    "NonConvexPolygon": "navfw.footprint",
    "parse_footprint": "navfw.footprint",
    "GridPlanner": "navfw.grid.planner",
    "GridPlannerParams": "navfw.grid.planner",
    "DEFAULT_PLUGINS": "navfw.kinds",
    "check_path": "navfw.validity",
}

__all__ = sorted(_LAZY) + ["__version__"]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'navfw' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


from navfw import moved as _moved  # noqa: E402  (old 0.2 import paths, warned once)

_moved.install()
