"""The outcome of a conformance check: one line per check, and the error that lists failures."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class CheckOutcome:
    """One named check of one plugin: passed, failed (with what was wrong) or skipped (why)."""

    name: str
    status: str            # "pass", "fail" or "skip"
    detail: str = ""
    #: The check's stable id: what `navfw check --skip SLUG` and `CheckOptions.skip` name.
    slug: str = ""

    @property
    def failed(self) -> bool:
        return self.status == "fail"

    def line(self) -> str:
        """E.g. 'FAIL  solves the wall with a gap [solves-wall-gap]: ended at (3, 4), not the
        goal (8.75, 2.25)'."""
        text = f"{self.status.upper():<4}  {self.name}"
        if self.slug:
            text += f" [{self.slug}]"
        return f"{text}: {self.detail}" if self.detail else text


@dataclass
class Report:
    """Every check run on one plugin, in order."""

    label: str                     # e.g. "planner 'astar'"
    outcomes: list[CheckOutcome] = field(default_factory=list)

    @property
    def failures(self) -> list[CheckOutcome]:
        return [o for o in self.outcomes if o.failed]

    @property
    def ok(self) -> bool:
        return not self.failures

    def lines(self) -> list[str]:
        return [o.line() for o in self.outcomes]

    def raise_for_failures(self) -> "Report":
        """Return self when every check passed, else raise ConformanceError listing the failures."""
        if self.failures:
            raise ConformanceError(self)
        return self


class ConformanceError(AssertionError):
    """A plugin broke part of the contract navfw relies on; the message lists each failed check."""

    def __init__(self, report: Report) -> None:
        self.report = report
        failed = report.failures
        lines = [f"{report.label} failed {len(failed)} of {len(report.outcomes)} conformance checks:"]
        lines += [f"  - {o.name} [{o.slug}]: {o.detail}" if o.slug else f"  - {o.name}: {o.detail}"
                  for o in failed]
        super().__init__("\n".join(lines))


class CheckFailed(Exception):
    """Raised inside one check to fail it with a message (the runner records it)."""
