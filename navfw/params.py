"""Parameter declarations for plugins: one dataclass per plugin, one `param()` per field.

A plugin's parameters are a dataclass whose fields are made with `param()`. From it navfw
derives everything a tool needs: the list shown by `navfw show`, validation and conversion
of values that arrive as strings from the CLI or a file, and error messages that name the
valid choices.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from navfw.errors import ParameterError, PluginContractError

_META_KEY = "navfw"
_TYPES = (float, int, bool, str)
_NONE_WORDS = ("none", "null", "")
_TRUE_WORDS = ("1", "true", "yes", "on")
_FALSE_WORDS = ("0", "false", "no", "off")
_FLOAT_WORDS = {"sqrt2": math.sqrt(2.0), "sqrt(2)": math.sqrt(2.0), "pi": math.pi}


@dataclass(frozen=True)
class ParamSpec:
    """What a plugin declares about one parameter."""

    name: str
    type: type
    default: Any
    help: str
    low: float | None = None
    high: float | None = None
    choices: tuple[Any, ...] | None = None
    optional: bool = False

    def describe_type(self) -> str:
        """A short human description of the accepted values, e.g. 'float in [0, 1]'."""
        if self.choices is not None:
            text = " | ".join(_show(c) for c in self.choices)
        else:
            text = self.type.__name__
            if self.low is not None or self.high is not None:
                low = "-inf" if self.low is None else _fmt(self.low)
                high = "inf" if self.high is None else _fmt(self.high)
                text += f" in [{low}, {high}]"
        return text + (" or none" if self.optional else "")

    def convert(self, value: Any, owner: str = "") -> Any:
        """Validate `value` (a string from the CLI, or a Python value) and return it typed."""
        where = f"{owner}.{self.name}" if owner else self.name
        if value is None or (isinstance(value, str) and value.strip().lower() in _NONE_WORDS):
            if self.optional:
                return None
            raise ParameterError(f"{where}: a value is required ({self.describe_type()})")
        try:
            typed = self._coerce(value)
        except _NotFinite:
            raise ParameterError(
                f"{where}: {value!r} is not a finite number (every float parameter must be finite"
                + ("; `none` means no limit here)" if self.optional else ")")) from None
        except (TypeError, ValueError):
            raise ParameterError(
                f"{where}: {value!r} is not a valid {self.describe_type()}") from None
        if self.choices is not None and typed not in self.choices:
            hint = suggest(str(typed), [str(c) for c in self.choices])
            shown = repr(typed) if isinstance(typed, str) else _show(typed)
            raise ParameterError(
                f"{where}: {shown} is not one of {self.describe_type()}{hint}")
        if self.low is not None and typed < self.low or self.high is not None and typed > self.high:
            raise ParameterError(f"{where}: {typed!r} is out of range ({self.describe_type()})")
        return typed

    def _coerce(self, value: Any) -> Any:
        if self.type is bool:
            if isinstance(value, bool):
                return value
            word = str(value).strip().lower()
            if word in _TRUE_WORDS:
                return True
            if word in _FALSE_WORDS:
                return False
            raise ValueError(value)
        if self.type is float:
            if isinstance(value, bool):
                raise TypeError(value)
            if isinstance(value, str) and value.strip().lower() in _FLOAT_WORDS:
                return _FLOAT_WORDS[value.strip().lower()]
            number = float(value)
            if not math.isfinite(number):   # inf and nan make no physical sense in any plugin
                raise _NotFinite(value)
            return number
        if self.type is int:
            if isinstance(value, bool):
                raise TypeError(value)
            if isinstance(value, float):
                if not value.is_integer():
                    raise ValueError(value)
                return int(value)
            return int(str(value).strip())
        if not isinstance(value, str):
            raise TypeError(value)
        return value


class _NotFinite(ValueError):
    """A float parameter given as inf or nan."""


def param(default: Any, help: str, *, low: float | None = None, high: float | None = None,
          choices: Sequence[Any] | None = None, type: type | None = None,
          optional: bool = False) -> Any:
    """Declare a plugin parameter as a dataclass field (type inferred from the default)."""
    kind = type or _infer_type(default, choices)
    if kind not in _TYPES:
        raise TypeError(f"parameter type must be one of {_TYPES}, not {kind}")
    info = dict(help=help, low=low, high=high, type=kind, optional=optional or default is None,
                choices=tuple(choices) if choices is not None else None)
    return dataclasses.field(default=default, metadata={_META_KEY: info})


def specs(params_cls: type) -> tuple[ParamSpec, ...]:
    """The declared parameters of a parameter dataclass, in declaration order."""
    result = []
    for field in dataclasses.fields(params_cls):
        info = field.metadata.get(_META_KEY)
        if info is None:
            raise TypeError(f"{params_cls.__name__}.{field.name} is not declared with param()")
        result.append(ParamSpec(name=field.name, default=field.default, **info))
    return tuple(result)


def build(params_cls: type, values: Mapping[str, Any], owner: str = "") -> Any:
    """Make a parameter dataclass from raw values, validating names, types and ranges."""
    check_params_class(params_cls, owner)           # a plugin author's mistake: exit 3
    declared = {s.name: s for s in specs(params_cls)}
    unknown = [k for k in values if k not in declared]
    if unknown:
        raise ParameterError(unknown_message(owner, unknown[0], declared.values()))
    typed = {name: declared[name].convert(value, owner) for name, value in values.items()}
    return params_cls(**typed)


def unknown_message(owner: str, name: str, declared: Sequence[ParamSpec] | Any) -> str:
    """The error text for an unknown parameter: suggestion plus the full valid list."""
    declared = list(declared)
    hint = suggest(name, [s.name for s in declared])
    if not declared:
        return f"{owner} has no parameters (got {name!r})"
    valid = ", ".join(f"{s.name} ({s.describe_type()})" for s in declared)
    return f"{owner} has no parameter {name!r}{hint}{' ' if hint else '. '}Valid: {valid}"


def as_dict(params: Any) -> dict[str, Any]:
    """Parameter values as a plain dict (for result files and `show`)."""
    return dataclasses.asdict(params)


@dataclass(frozen=True)
class NoParams:
    """Parameters of a plugin that has none."""


def _infer_type(default: Any, choices: Sequence[Any] | None) -> type:
    sample = default if default is not None else (choices[0] if choices else None)
    if sample is None:
        raise TypeError("cannot infer the type of a parameter whose default is None; pass type=")
    return bool if isinstance(sample, bool) else type(sample)


def suggest(word: str, candidates: Sequence[str]) -> str:
    close = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def _fmt(x: float) -> str:
    return f"{x:g}"


def _show(value: Any) -> str:
    """A choice as the user would type it: sqrt2 rather than 1.4142135623730951, true not True."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        for word, number in _FLOAT_WORDS.items():
            if "(" not in word and value == number:
                return word
        return _fmt(value)
    return str(value)


@functools.lru_cache(maxsize=None)
def check_params_class(params_cls: type, owner: str = "") -> None:
    """Raise PluginContractError unless `params_cls` is a frozen dataclass of param() fields."""
    who = owner or getattr(params_cls, "__name__", repr(params_cls))
    name = getattr(params_cls, "__name__", repr(params_cls))
    if not dataclasses.is_dataclass(params_cls) or not isinstance(params_cls, type):
        raise PluginContractError(
            f"{who}: Params ({name}) is not a dataclass: decorate it with @dataclass(frozen=True) "
            "and declare each field with navfw.param(default, \"help\")")
    if not params_cls.__dataclass_params__.frozen:
        raise PluginContractError(
            f"{who}: Params ({name}) is not frozen: use @dataclass(frozen=True) (parameters "
            "must not change after construction; result.json records them)")
    for field in dataclasses.fields(params_cls):
        if _META_KEY not in field.metadata:
            example = field.default if field.default is not dataclasses.MISSING else 1.0
            raise PluginContractError(
                f"{who}: {name}.{field.name} is not declared with param(): write "
                f"`{field.name}: {_annotation(field)} = param({example!r}, \"what it does\")`")


def _annotation(field: dataclasses.Field) -> str:
    kind = field.type
    return kind if isinstance(kind, str) else getattr(kind, "__name__", "float")
