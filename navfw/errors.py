"""Typed errors raised inside navfw, and the CLI exit code each one maps to.

Exit codes (documented in docs/cli.md):
    0  success (planned, or goal reached)
    1  the run failed (no path, stuck, timeout, collision, a plugin raised while running)
    2  bad input (unknown plugin, parameter or case; malformed value or file; invalid start/goal)
    3  a plugin could not be loaded (import error, not a subclass of its kind)
"""

from __future__ import annotations

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_PLUGIN_BROKEN = 3


class NavfwError(Exception):
    """Base class of every error navfw raises on purpose; carries its CLI exit code."""

    exit_code = EXIT_FAILED


class BadInput(NavfwError):
    """The user asked for something malformed or impossible (exit 2)."""

    exit_code = EXIT_BAD_INPUT


class ParameterError(BadInput):
    """A plugin parameter is unknown or its value is invalid."""


class UnknownPlugin(BadInput):
    """No plugin of that kind has that name."""


class UnknownCase(BadInput):
    """The world has no built-in query of that name."""


class InvalidStart(BadInput):
    """The start lies outside the world or inside an obstacle."""


class InvalidGoal(BadInput):
    """The goal lies outside the world or inside an obstacle."""


class PluginLoadError(NavfwError):
    """A plugin's entry point exists but could not be loaded (exit 3)."""

    exit_code = EXIT_PLUGIN_BROKEN


class PluginContractError(PluginLoadError):
    """A plugin is written against the contract in a way its author must fix: a Params field
    without param(), a non-frozen Params, solve() returning something that is not a Plan, ...
    (exit 3, one line saying what to change)."""


class PlanningFailed(NavfwError):
    """Planning ended without a usable path (exit 1)."""


class NoPathFound(PlanningFailed):
    """The planner proved, or concluded, that no path exists."""


class PlannerTimedOut(PlanningFailed):
    """The planner used up its time or iteration budget."""


class PlannerStuck(PlanningFailed):
    """An online planner walked into a dead end."""


class PluginCrashed(NavfwError):
    """A plugin raised an unexpected exception while running (exit 1)."""


class OutputFailed(NavfwError):
    """An output file could not be written during the work: disk full, file-size limit (exit 1)."""


class RunTimedOut(NavfwError):
    """`navfw run` used up its wall-clock limit (--timeout); the run status is `timeout` (exit 1)."""
