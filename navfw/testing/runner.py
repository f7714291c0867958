"""Runs named checks one after another, recording each outcome instead of stopping at the first."""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping

from navfw.testing.report import CheckFailed, CheckOutcome, Report


class Checks:
    """Collects the outcome of each check of one plugin (a check fails by raising)."""

    def __init__(self, label: str, skip: Mapping[str, str]) -> None:
        self.report = Report(label)
        self.skip = dict(skip)

    def run(self, name: str, check: Callable[[], Any]) -> bool:
        """Run `check`; a CheckFailed/AssertionError fails it, any other exception too (named)."""
        if name in self.skip:
            self.report.outcomes.append(CheckOutcome(name, "skip", self.skip[name]))
            return True
        try:
            detail = check()
        except (CheckFailed, AssertionError) as exc:
            self.report.outcomes.append(CheckOutcome(name, "fail", str(exc) or type(exc).__name__))
            return False
        except Exception as exc:  # the plugin raised: that is the finding
            self.report.outcomes.append(CheckOutcome(name, "fail", f"raised {type(exc).__name__}: {exc}"))
            return False
        self.report.outcomes.append(CheckOutcome(name, "pass", detail if isinstance(detail, str) else ""))
        return True

    def not_run(self, name: str, reason: str) -> None:
        """Record a check that could not run because an earlier one failed."""
        if name not in self.skip:
            self.report.outcomes.append(CheckOutcome(name, "fail", f"not run: {reason}"))


def require(condition: bool, message: str) -> None:
    """Fail the current check with `message` unless `condition` holds."""
    if not condition:
        raise CheckFailed(message)


def fmt(point: Any) -> str:
    """A point as '(1.25, 2)', a pose with a heading as '(1.25, 2, theta 0.5)', for messages."""
    theta = getattr(point, "theta", None)
    try:
        text = ", ".join(f"{float(c):.6g}" for c in point)
        return f"({text}, theta {theta:.4g})" if theta is not None else f"({text})"
    except (TypeError, ValueError):
        return repr(point)


def close(a: float, b: float, rel: float = 1e-6, abs_tol: float = 1e-9) -> bool:
    return math.isclose(a, b, rel_tol=rel, abs_tol=abs_tol)
