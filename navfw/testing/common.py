"""Checks every plugin kind shares: declared parameters, constructors taking parameters only,
parameter values surviving a round trip through `get_params` (what result.json records)."""

from __future__ import annotations

import inspect
import json
from typing import Any, Mapping

from navfw import errors
from navfw.contract import check_params_class
from navfw.params import specs
from navfw.testing.runner import Checks, require


def check_class(checks: Checks, cls: type, base: type) -> bool:
    """The class shape navfw relies on; False when nothing else can be checked."""
    def subclass() -> None:
        require(isinstance(cls, type) and issubclass(cls, base),
                f"{cls!r} is not a subclass of navfw.{base.__name__}")
        require(not inspect.isabstract(cls), "abstract methods left unimplemented: "
                + ", ".join(sorted(getattr(cls, "__abstractmethods__", ()))))

    if not checks.run("is a concrete subclass of its kind", subclass, "concrete-subclass"):
        return False

    def described() -> None:
        require(bool(cls.summary()), "no docstring: `navfw list` shows its first line")

    checks.run("has a one-line description", described, "description")

    def declared() -> str:
        check_params_class(cls.Params, cls.label())   # names what to change (navfw.contract)
        found = specs(cls.Params)
        missing = [s.name for s in found if not s.help]
        require(not missing, f"parameters without help text: {', '.join(missing)}")
        return f"{len(found)} declared"

    checks.run("declares its parameters with param()", declared, "declared-params")
    return True


def check_constructor(checks: Checks, cls: type, params: Mapping[str, Any]) -> Any | None:
    """Construct with `params` only; check unknown names are refused; return the instance."""
    def signature() -> None:
        sig = inspect.signature(cls.__init__)
        required = [p.name for p in list(sig.parameters.values())[1:]
                    if p.default is p.empty and p.kind not in (p.VAR_KEYWORD, p.VAR_POSITIONAL)]
        require(not required, f"__init__ requires {', '.join(required)}: navfw constructs "
                "plugins from parameters only (world and robot come with each call)")

    checks.run("constructor takes parameters only", signature, "params-only-constructor")
    made: list[Any] = []

    def construct() -> None:
        made.append(cls(**params))

    if not checks.run("constructs from its parameters", construct, "constructs"):
        return None

    def unknown() -> None:
        try:
            cls(**params, no_such_parameter_xyz=1)
        except errors.ParameterError:
            return
        raise AssertionError("an unknown parameter was accepted (expected navfw.errors.ParameterError)")

    checks.run("refuses an unknown parameter", unknown, "refuses-unknown-param")
    return made[0] if made else None


def check_round_trip(checks: Checks, cls: type, instance: Any) -> None:
    """get_params() -> constructor -> the same get_params(), and JSON-serialisable."""
    def round_trip() -> None:
        values = instance.get_params()
        require(isinstance(values, dict), f"get_params() returned {type(values).__name__}, not a dict")
        json.dumps(values)                          # result.json records them
        again = cls(**values).get_params()
        changed = {k: (values.get(k), again.get(k)) for k in set(values) | set(again)
                   if values.get(k) != again.get(k)}
        require(not changed, "constructing with get_params() changed: " + ", ".join(
            f"{k} {a!r} -> {b!r}" for k, (a, b) in sorted(changed.items())))

    checks.run("parameters round-trip through get_params", round_trip, "params-round-trip")
