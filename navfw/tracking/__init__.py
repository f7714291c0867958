"""Path-tracking engines shared by the SE(2) controller plugins."""

from navfw.lazy import exports as _exports

#: The public base classes (the SE(2) path-tracking controller base class),
#: loaded on first use so that importing the package stays cheap:
#: `from navfw.tracking import SE2Tracker`.
_BASES = {
    "SE2Tracker": "navfw.tracking.tracker",
    "TrackerParams": "navfw.tracking.tracker",
}


__getattr__ = _exports(__name__, _BASES)
