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

__version__ = "0.2.0"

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
    "parse_footprint": "navfw.footprint",
    "GridPlanner": "navfw.grid.planner",
    "GridPlannerParams": "navfw.grid.planner",
    "DEFAULT_PLUGINS": "navfw.kinds",
}

__all__ = sorted(_LAZY) + ["__version__"]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'navfw' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def _source_checkout_plugins() -> None:
    """Run from a source checkout, find navfw.planners etc. in the top-level plugin folders.

    The wheel installs planners/, worlds/, ... as navfw.planners, navfw.worlds, ... (a package-dir
    mapping in pyproject.toml). When this navfw/ is the checkout's own folder (e.g. `python -m
    pytest` from the repository root puts it first on sys.path), those folders sit beside it, so
    the repository root joins this package's search path.
    """
    import os

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if (os.path.isfile(os.path.join(root, "pyproject.toml"))
            and os.path.isfile(os.path.join(root, "planners", "__init__.py"))
            and root not in __path__):
        __path__.append(root)


_source_checkout_plugins()

from navfw import moved as _moved  # noqa: E402  (old 0.2 import paths, warned once)

_moved.install()
