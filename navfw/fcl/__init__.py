"""FCL-backed geometric worlds: the shared engine behind scene and hw0-fcl."""

import importlib as _importlib
from typing import Any as _Any

#: The public base classes (the FCL world base class),
#: loaded on first use so that importing the package stays cheap:
#: `from navfw.fcl import FclWorld`.
_BASES = {
    "FclWorld": "navfw.fcl.world",
    "FclWorldParams": "navfw.fcl.world",
}


def __getattr__(name: str) -> _Any:
    module = _BASES.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(_importlib.import_module(module), name)
