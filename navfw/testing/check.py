"""check_plugin: every check of a plugin's kind, run on instances built from its parameters."""

from __future__ import annotations

from typing import Any, Callable, Mapping

from navfw import errors

from navfw.interfaces import KINDS
from navfw.testing.common import check_class, check_constructor, check_round_trip
from navfw.testing.metric_checks import check_metric, check_smoother
from navfw.testing.motion import check_controller, check_estimator, check_robot
from navfw.testing.options import options_for
from navfw.testing.planners import check_planner
from navfw.testing.report import Report
from navfw.testing.runner import Checks
from navfw.testing.world_checks import check_cases, check_world

#: The checks of each kind, run after the checks every kind shares (class, constructor,
#: parameters). A new plugin kind plugs in here, as metric and smoother do: `KIND_CHECKS[kind] =
#: check_fn`, where `check_fn(checks, instance)` calls `checks.run(name, check, slug)` once per check (a check
#: fails by raising CheckFailed/AssertionError, returns a detail string, or a Skipped reason).
KIND_CHECKS: dict[str, Callable[[Checks, Any], None]] = {
    "planner": check_planner, "robot": check_robot, "controller": check_controller,
    "estimator": check_estimator, "world": check_world, "metric": check_metric,
    "smoother": check_smoother}
#: Checks that also need the class and the parameters (a world's built-in cases).
CLASS_CHECKS: dict[str, Callable[[Checks, type, dict], None]] = {"world": check_cases}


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
    `skip` maps check slugs (or names) to the reason they do not apply; one that names no check
    is a BadInput listing the slugs.
    """
    kind = kind_of(cls)
    options = options_for(cls, params, None)
    if skip:
        unknown = sorted(set(skip) - set(slugs(cls, options.params)))
        if unknown:
            raise errors.BadInput(f"no check of {cls.label()} is called "
                                  f"{', '.join(map(repr, unknown))} (its checks: "
                                  f"{', '.join(slugs(cls, options.params))})")
        options = options_for(cls, params, skip)
    checks = Checks(cls.label(), options.skip)
    if not check_class(checks, cls, KINDS[kind]):
        return checks.report
    instance = check_constructor(checks, cls, dict(options.params))
    if instance is None:
        checks.not_run(f"{kind} checks", "the plugin could not be constructed", f"{kind}-checks")
        return checks.report
    check_round_trip(checks, cls, instance)
    KIND_CHECKS[kind](checks, instance)
    if kind in CLASS_CHECKS:
        CLASS_CHECKS[kind](checks, cls, dict(options.params))
    return checks.report


def slugs(cls: type, params: Mapping[str, Any] | None = None) -> list[str]:
    """The ids of every check `cls` gets, without running any (the instance is constructed)."""
    kind = kind_of(cls)
    checks = Checks(cls.label(), {}, dry=True)
    check_class(checks, cls, KINDS[kind])
    check_constructor(checks, cls, {})
    check_round_trip(checks, cls, None)
    try:
        instance = cls(**dict(params or {}))
    except Exception:         # cannot be built: the kind's checks are reported as not run
        return [o.slug for o in checks.report.outcomes] + [f"{kind}-checks"]
    KIND_CHECKS[kind](checks, instance)
    if kind in CLASS_CHECKS:
        CLASS_CHECKS[kind](checks, cls, dict(params or {}))
    return [o.slug for o in checks.report.outcomes]


def check_plugin(cls: type, params: Mapping[str, Any] | None = None, *,
                 skip: Mapping[str, str] | None = None) -> Report:
    """Check `cls` against what navfw relies on; raise ConformanceError listing every failure.

    Returns the report (every check's outcome) when all pass.
    """
    return run_checks(cls, params, skip=skip).raise_for_failures()
