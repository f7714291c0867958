"""Lazy re-exports: a package's module-level __getattr__ that imports a name's module on first use.

navfw's engine packages (navfw.grid, navfw.ompl, ...) export their public base classes this way,
so `from navfw.grid import GridPlanner` works while importing the package stays cheap.
"""

from __future__ import annotations

import importlib
from typing import Any, Callable


def exports(package: str, names: dict[str, str]) -> Callable[[str], Any]:
    """The __getattr__ of `package` for `names` (exported name -> the module defining it)."""

    def __getattr__(name: str) -> Any:
        module = names.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(module), name)

    return __getattr__
