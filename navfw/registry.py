"""Find plugins through entry points, load only the ones asked for, report broken ones.

Built-in plugins are found exactly like third-party ones: through the `navfw.*` entry-point
groups of installed distributions. Listing names reads metadata only; a plugin's module is
imported when it is selected (or when `navfw list` asks for its description).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from importlib import metadata
from typing import Any

from navfw import errors
from navfw.kinds import KINDS, group
from navfw.params import suggest

GROUPS: dict[str, str] = {kind: group(kind) for kind in KINDS}


@dataclass(frozen=True)
class PluginInfo:
    """What `navfw list` shows for one plugin."""

    kind: str
    name: str
    target: str
    distribution: str
    summary: str = ""
    error: str | None = None

    @property
    def broken(self) -> bool:
        return self.error is not None


def check_kind(kind: str) -> str:
    """Return `kind` if it is a plugin kind, else raise BadInput naming the kinds."""
    if kind not in GROUPS:
        raise errors.BadInput(f"unknown plugin kind {kind!r}{suggest(kind, list(GROUPS))} "
                              f"(kinds: {', '.join(GROUPS)})")
    return kind


@functools.lru_cache(maxsize=None)
def entry_points(kind: str) -> dict[str, metadata.EntryPoint]:
    """Registered entry points of a kind by name (first distribution wins on a clash)."""
    found: dict[str, metadata.EntryPoint] = {}
    for ep in metadata.entry_points(group=GROUPS[check_kind(kind)]):
        found.setdefault(ep.name, ep)
    return found


def names(kind: str) -> list[str]:
    """Sorted plugin names of a kind, without importing any plugin."""
    return sorted(entry_points(kind))


@functools.lru_cache(maxsize=None)
def load(kind: str, name: str) -> type:
    """The plugin class registered as `name`; imports its module only now."""
    from navfw.interfaces import KINDS

    eps = entry_points(kind)
    if name not in eps:
        available = ", ".join(sorted(eps)) or "none installed"
        raise errors.UnknownPlugin(
            f"unknown {kind} {name!r}{suggest(name, list(eps))} (available: {available})")
    ep = eps[name]
    try:
        cls = ep.load()
    except Exception as exc:  # a broken plugin must not take navfw down with it
        raise errors.PluginLoadError(
            f"{kind} {name!r} ({ep.value}, from {_dist_name(ep)}) failed to load: "
            f"{type(exc).__name__}: {exc}") from exc
    base = KINDS[kind]
    if not (isinstance(cls, type) and issubclass(cls, base)):
        raise errors.PluginLoadError(
            f"{kind} {name!r} ({ep.value}, from {_dist_name(ep)}) is not a subclass of "
            f"navfw.{base.__name__}")
    cls.name = name
    return cls


def create(kind: str, name: str, **params: Any) -> Any:
    """A configured instance of plugin `name` of `kind` (parameters validated)."""
    return load(kind, name)(**params)


def describe(kind: str, name: str) -> PluginInfo:
    """Load one plugin to describe it; a failure is reported in the info, not raised."""
    ep = entry_points(kind)[name]
    try:
        cls = load(kind, name)
    except errors.PluginLoadError as exc:
        return PluginInfo(kind, name, ep.value, _dist_name(ep), error=_cause(exc))
    return PluginInfo(kind, name, ep.value, _dist_name(ep), summary=cls.summary())


def describe_all() -> list[PluginInfo]:
    """Every plugin of every kind, broken ones included."""
    return [describe(kind, name) for kind in GROUPS for name in names(kind)]


def _dist_name(ep: metadata.EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    if dist is None:
        return "unknown distribution"
    return f"{dist.metadata['Name']} {dist.version}"


def _cause(exc: BaseException) -> str:
    cause = exc.__cause__
    if cause is None:
        return str(exc)
    return f"{type(cause).__name__}: {cause}"
