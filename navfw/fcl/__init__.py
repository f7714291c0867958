"""FCL-backed geometric worlds: the shared engine behind scene and hw0-fcl."""

from navfw.lazy import exports as _exports

#: The public base classes (the FCL world base class),
#: loaded on first use so that importing the package stays cheap:
#: `from navfw.fcl import FclWorld`.
_BASES = {
    "FclWorld": "navfw.fcl.world",
    "FclWorldParams": "navfw.fcl.world",
}


__getattr__ = _exports(__name__, _BASES)
