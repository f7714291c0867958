"""How many navfw callback objects (validity checkers, motion validators, objectives) OMPL still
holds: the callbacks count themselves here, and the log bridge hides nanobind's exit-time leak
report while any remain (a module of its own so neither imports the other)."""

from __future__ import annotations

#: The live count, in a list so the callbacks' __init__/__del__ update it in place.
LIVE_CALLBACKS = [0]


def live_callbacks() -> int:
    """How many navfw callback objects OMPL still holds (the leak report hides when > 0)."""
    return LIVE_CALLBACKS[0]
