"""What a plugin's `conformance()` hook returns: how `navfw check` should check it.

A plugin class may define a classmethod `conformance()` returning a `CheckOptions`, e.g. an
anytime planner that is only reproducible with an iteration budget:

    @classmethod
    def conformance(cls):
        return CheckOptions(params={"iterations": 2000})

It lives beside the interfaces (not in the kit, navfw.testing, which re-exports it) because the
hook is part of the plugin contract: engines declare it without importing the kit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping


@dataclass(frozen=True)
class CheckOptions:
    """Parameters for the checked instances, and skipped check names with the reason for each."""

    params: Mapping[str, Any] = field(default_factory=dict)
    skip: Mapping[str, str] = field(default_factory=dict)
