"""Old import paths of modules that moved in navfw 0.3, kept working with a one-time warning.

navfw 0.2 kept engines (the OMPL bridge, FCL worlds, scene geometry, ...) inside the plugin
folders; 0.3 moves them into navfw's own packages. Importing an old name gives a module that
forwards every attribute to its new home (the very same classes, so isinstance and subclassing
keep working) and warns once, naming the new path.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import sys
import types
import warnings
from typing import Any

# old module -> its new home(s), looked up in order (a split module has two).
MOVED: dict[str, tuple[str, ...]] = {
    "navfw.planners.grid": ("navfw.grid.planner",),
    "navfw.planners.lineofsight": ("navfw.grid.lineofsight",),
    "navfw.planners.sst_search": ("navfw.control.sst",),
    "navfw.planners.ompl": ("navfw.ompl",),
    **{f"navfw.planners.ompl.{name}": (f"navfw.ompl.{name}",) for name in (
        "callbacks", "control", "discovery", "logbridge", "query", "readout",
        "seeding", "spaces")},
    # where a curve motion is sampled: now exact, its readable form (motion_params is gone)
    "navfw.planners.ompl.curves": ("navfw.ompl.curve_reference",),
    "navfw.planners.ompl_planners": ("navfw.planners.ompl_geometric", "navfw.ompl.planner"),
    "navfw.planners.ompl_control": ("navfw.planners.ompl_kinodynamic", "navfw.ompl.control_planner"),
    "navfw.worlds.fcl_world": ("navfw.fcl.world",),
    "navfw.worlds.fcl_index": ("navfw.fcl.index",),
    "navfw.worlds.fcl_raster": ("navfw.fcl.raster",),
    "navfw.worlds.footprint_geometry": ("navfw.scene.contact",),
    "navfw.worlds.shapes": ("navfw.scene.shapes",),
    "navfw.worlds.scene": ("navfw.scene.scenefile",),
    "navfw.worlds.terrain": ("navfw.scene.terrain",),
    "navfw.worlds.imagefile": ("navfw.maps.imagefile",),
    "navfw.worlds.landmarks": ("navfw.maps.landmarks",),
    "navfw.robots.kinematics": ("navfw.motion.kinematics",),
    "navfw.controllers.se2_route": ("navfw.tracking.route",),
    "navfw.controllers.se2_tracker": ("navfw.tracking.tracker",),
    # Grid search modules renamed for what they hold (one search core, issue 18 item 6).
    "navfw.grid.kernels": ("navfw.grid.astar_kernel",),
    "navfw.grid.anysearch": ("navfw.grid.compiled_search", "navfw.grid.search"),
    "navfw.grid.lazyheap": ("navfw.grid.open_list",),
}


class MovedModule(types.ModuleType):
    """Stands at an old path and forwards attribute look-ups to the module(s) now holding them."""

    def __init__(self, name: str, targets: tuple[str, ...]) -> None:
        super().__init__(name, f"moved to {' and '.join(targets)} in navfw 0.3")
        self.__moved_to__ = targets

    def __getattr__(self, attr: str) -> Any:
        if attr.startswith("__"):
            raise AttributeError(attr)
        for target in self.__moved_to__:
            module = importlib.import_module(target)
            if hasattr(module, attr):
                return getattr(module, attr)
        raise AttributeError(f"module {self.__name__!r} (moved to {' and '.join(self.__moved_to__)}) "
                             f"has no attribute {attr!r}")

    def __dir__(self) -> list[str]:
        names: set[str] = set()
        for target in self.__moved_to__:
            names.update(dir(importlib.import_module(target)))
        return sorted(names)


class _MovedLoader:
    """The loader of MOVED names (duck-typed: importing importlib.abc costs 20 ms of start-up)."""

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> types.ModuleType:
        targets = MOVED[spec.name]
        warnings.warn(f"{spec.name} moved to {' and '.join(targets)} in navfw 0.3; import it "
                      f"from there (the old path will be removed in a later release)",
                      FutureWarning, stacklevel=2)
        module = MovedModule(spec.name, targets)
        if spec.submodule_search_locations is not None:
            module.__path__ = []
        return module

    def exec_module(self, module: types.ModuleType) -> None:
        return None


class MovedFinder:
    """Finds the old names in MOVED before the path finder (which no longer has their files)."""

    def find_spec(self, fullname: str, path: Any = None, target: Any = None
                  ) -> importlib.machinery.ModuleSpec | None:
        if fullname not in MOVED:
            return None
        is_package = any(other.startswith(fullname + ".") for other in MOVED)
        return importlib.machinery.ModuleSpec(fullname, _MovedLoader(), is_package=is_package)


def install() -> None:
    """Put the finder first on sys.meta_path (once)."""
    if not any(isinstance(finder, MovedFinder) for finder in sys.meta_path):
        sys.meta_path.insert(0, MovedFinder())
