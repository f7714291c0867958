"""How a plugin asks to be checked: parameters to check it with, and checks that cannot apply.

A plugin class may define a classmethod `conformance()` returning a `CheckOptions`, e.g. an
anytime planner that is only reproducible with an iteration budget:

    @classmethod
    def conformance(cls):
        return CheckOptions(params={"iterations": 2000})

Parameters given to `check_plugin` (or `navfw check --set`) override these. CheckOptions is
navfw.conformance's (the hook is part of the plugin contract).
"""

from __future__ import annotations

from typing import Any, Mapping

from navfw.conformance import CheckOptions


def options_for(cls: type, params: Mapping[str, Any] | None,
                skip: Mapping[str, str] | None) -> CheckOptions:
    """The plugin's own `conformance()` options with the caller's params and skips on top."""
    hook = getattr(cls, "conformance", None)
    own = hook() if callable(hook) else CheckOptions()
    if isinstance(own, Mapping):
        own = CheckOptions(**own)
    return CheckOptions({**own.params, **(params or {})}, {**own.skip, **(skip or {})})
