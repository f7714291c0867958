"""Which plugin an unexpected exception came from, so every plugin failure names its plugin.

A planner calls the world's collision queries, a runner calls every plugin: the exception's
traceback says whose code raised. The innermost frame that runs a method of one of the run's
plugin objects (its `self`) is the culprit, so a world raising inside a planner's collision
query is blamed on the world, not on the planner that called it.
"""

from __future__ import annotations

from typing import Any

#: The hint every "a plugin raised" message ends with.
DEBUG_HINT = "rerun with --debug for the traceback"


def culprit(exc: BaseException, default: Any = None) -> Any:
    """The plugin object whose method raised `exc` (the innermost one), else `default`."""
    from navfw.interfaces import Plugin

    found = default
    tb = exc.__traceback__
    while tb is not None:                # outermost to innermost: the last match wins
        owner = tb.tb_frame.f_locals.get("self")
        if isinstance(owner, Plugin):
            found = owner
        elif owner is not None:          # a plugin's helper object (e.g. a planning session)
            inner = getattr(owner, "planner", None)
            if isinstance(inner, Plugin):
                found = inner
        tb = tb.tb_next
    return found


def label_of(plugin: Any) -> str:
    """E.g. "world 'hw0'" (the plugin's own label, or its class name)."""
    label = getattr(plugin, "label", None)
    return label() if callable(label) else type(plugin).__name__


def crash_message(exc: BaseException, default: Any = None) -> tuple[str, str | None]:
    """("world 'hw0' raised ValueError: ...", "world 'hw0'") for an exception out of a run."""
    who = culprit(exc, default)
    name = label_of(who) if who is not None else None
    text = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    return (f"{name} raised {text}" if name else text), name
