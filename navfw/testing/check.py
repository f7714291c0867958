"""check_plugin: every check of a plugin's kind, run on instances built from its parameters."""

from __future__ import annotations

from typing import Any, Mapping

from navfw.interfaces import KINDS
from navfw.testing.common import check_class, check_constructor, check_round_trip
from navfw.testing.metric_checks import check_metric, check_smoother
from navfw.testing.motion import check_controller, check_estimator, check_robot
from navfw.testing.options import options_for
from navfw.testing.planners import check_planner
from navfw.testing.report import Report
from navfw.testing.runner import Checks
from navfw.testing.world_checks import check_cases, check_world

_KIND_CHECKS = {"planner": check_planner, "robot": check_robot, "controller": check_controller,
                "estimator": check_estimator, "world": check_world, "metric": check_metric,
                "smoother": check_smoother}


def kind_of(cls: type) -> str:
    """The plugin kind whose base class `cls` derives from ('planner', 'world', ...)."""
    for kind, base in KINDS.items():
        if isinstance(cls, type) and issubclass(cls, base):
            return kind
    raise TypeError(f"{cls!r} is not a navfw plugin class (subclass one of "
                    f"{', '.join('navfw.' + b.__name__ for b in KINDS.values())})")


def run_checks(cls: type, params: Mapping[str, Any] | None = None, *,
               skip: Mapping[str, str] | None = None) -> Report:
    """Run every check for `cls`'s kind and return the report (nothing raised for failures).

    `params` are given to each instance (on top of the plugin's own `conformance()` options);
    `skip` maps check names to the reason they do not apply.
    """
    kind = kind_of(cls)
    options = options_for(cls, params, skip)
    checks = Checks(cls.label(), options.skip)
    if not check_class(checks, cls, KINDS[kind]):
        return checks.report
    instance = check_constructor(checks, cls, dict(options.params))
    if instance is None:
        checks.not_run(f"{kind} checks", "the plugin could not be constructed")
        return checks.report
    check_round_trip(checks, cls, instance)
    _KIND_CHECKS[kind](checks, instance)
    if kind == "world":
        check_cases(checks, cls, dict(options.params))
    return checks.report


def check_plugin(cls: type, params: Mapping[str, Any] | None = None, *,
                 skip: Mapping[str, str] | None = None) -> Report:
    """Check `cls` against what navfw relies on; raise ConformanceError listing every failure.

    Returns the report (every check's outcome) when all pass.
    """
    return run_checks(cls, params, skip=skip).raise_for_failures()
