"""Runs named checks one after another, recording each outcome instead of stopping at the first."""

from __future__ import annotations

import math
import re
from typing import Any, Callable, Mapping

from navfw.testing.report import CheckFailed, CheckOutcome, Report


def slugify(name: str) -> str:
    """A check's name as an id: 'same seed, same plan' -> 'same-seed-same-plan'."""
    return re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")


class Checks:
    """Collects the outcome of each check of one plugin (a check fails by raising).

    Every check has a stable slug (given, or made from its name); `skip` maps slugs (or, as
    in navfw 0.2, names) to the reason the check does not apply."""

    def __init__(self, label: str, skip: Mapping[str, str], *, dry: bool = False) -> None:
        self.report = Report(label)
        self.skip = dict(skip)
        self.used: set[str] = set()
        #: List the checks without running them (what `slugs` needs).
        self.dry = dry

    def _skipped(self, name: str, slug: str) -> str | None:
        for key in (slug, name):
            if key in self.skip:
                self.used.add(key)
                return self.skip[key]
        return None

    def run(self, name: str, check: Callable[[], Any], slug: str | None = None) -> bool:
        """Run `check`; a CheckFailed/AssertionError fails it, any other exception too (named).

        A check may return a string (shown as its detail) or a `Skipped` (it does not apply)."""
        slug = slug or slugify(name)
        reason = self._skipped(name, slug)
        if reason is not None:
            self.report.outcomes.append(CheckOutcome(name, "skip", reason, slug))
            return True
        if self.dry:
            self.report.outcomes.append(CheckOutcome(name, "pass", "not run", slug))
            return True
        try:
            detail = check()
        except (CheckFailed, AssertionError) as exc:
            self.report.outcomes.append(CheckOutcome(name, "fail", str(exc) or type(exc).__name__, slug))
            return False
        except Exception as exc:  # the plugin raised: that is the finding
            self.report.outcomes.append(CheckOutcome(name, "fail", f"raised {type(exc).__name__}: {exc}",
                                                     slug))
            return False
        if isinstance(detail, Skipped):
            self.report.outcomes.append(CheckOutcome(name, "skip", detail.reason, slug))
            return True
        self.report.outcomes.append(CheckOutcome(name, "pass", detail if isinstance(detail, str) else "",
                                                 slug))
        return True

    def not_run(self, name: str, reason: str, slug: str | None = None) -> None:
        """Record a check that could not run because an earlier one failed."""
        slug = slug or slugify(name)
        if self._skipped(name, slug) is None:
            self.report.outcomes.append(CheckOutcome(name, "fail", f"not run: {reason}", slug))


class Skipped(str):
    """What a check returns when it cannot apply to this plugin (the text says why)."""

    @property
    def reason(self) -> str:
        return str(self)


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
