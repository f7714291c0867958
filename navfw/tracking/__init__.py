"""Path-tracking engines shared by the SE(2) controller plugins."""

import importlib as _importlib
from typing import Any as _Any

#: The public base classes (the SE(2) path-tracking controller base class),
#: loaded on first use so that importing the package stays cheap:
#: `from navfw.tracking import SE2Tracker`.
_BASES = {
    "SE2Tracker": "navfw.tracking.tracker",
    "TrackerParams": "navfw.tracking.tracker",
}


def __getattr__(name: str) -> _Any:
    module = _BASES.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(_importlib.import_module(module), name)
