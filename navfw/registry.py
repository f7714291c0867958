"""Find plugins through entry points, load only the ones asked for, report broken ones.

Built-in plugins are found exactly like third-party ones: through the `navfw.*` entry-point
groups of installed distributions. Listing names reads metadata only; a plugin's module is
imported when it is selected (or when `navfw list` asks for its description).

`register(kind, name, cls)` adds a class in this process only (a script, a notebook, a test):
it is then found by name exactly like an installed plugin, by the runner, `navfw.create`, the
bench (its forked runs inherit it; Dask workers receive it with each task) and the kit.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from importlib import metadata
from typing import Any, Mapping

from navfw import errors
from navfw.contract import check_params_class
from navfw.kinds import KINDS, group
from navfw.params import suggest

GROUPS: dict[str, str] = {kind: group(kind) for kind in KINDS}
#: What `describe` names as the distribution of a class registered in this process.
IN_PROCESS = "this process (navfw.register)"
_NAME = re.compile(r"[a-z0-9][a-z0-9._-]*")
#: Classes registered with `register`, by kind and name (they win over entry points).
_REGISTERED: dict[str, dict[str, type]] = {}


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
    """Sorted plugin names of a kind (installed and registered), without importing any plugin."""
    return sorted(set(entry_points(kind)) | set(_REGISTERED.get(kind, ())))


def register(kind: str, name: str, cls: type | None = None, *,
             replace: bool = False) -> Any:
    """Make `cls` usable by `name` as a plugin of `kind` in this process; returns `cls`.

    Without `cls` it returns a class decorator. A name an installed plugin already has is
    refused unless `replace=True` (then the registered class wins in this process).
    """
    check_kind(kind)
    if cls is None:
        return lambda c: register(kind, name, c, replace=replace)
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise errors.BadInput(f"cannot register {kind} {name!r}: a plugin name is lower-case "
                              "letters, digits, '-', '_' and '.', starting with a letter or digit")
    _check_class(kind, name, cls, f"{cls!r}")
    taken = _REGISTERED.get(kind, {}).get(name)
    if not replace and taken is not None and taken is not cls:
        raise errors.BadInput(f"{kind} {name!r} is already registered in this process "
                              f"({_target(taken)}); pass replace=True to replace it")
    if not replace and taken is None and name in entry_points(kind):
        raise errors.BadInput(f"{kind} {name!r} is already installed "
                              f"({entry_points(kind)[name].value}); pick another name or pass "
                              "replace=True to use this class instead in this process")
    _REGISTERED.setdefault(kind, {})[name] = cls
    cls.name = name
    return cls


def unregister(kind: str, name: str) -> None:
    """Forget a class `register` added (installed plugins are not affected)."""
    _REGISTERED.get(check_kind(kind), {}).pop(name, None)


def registered() -> dict[str, dict[str, type]]:
    """A copy of the classes registered in this process, by kind and name."""
    return {kind: dict(found) for kind, found in _REGISTERED.items() if found}


def restore(classes: Mapping[str, Mapping[str, type]]) -> None:
    """Register `classes` (what `registered()` returned in another process), replacing any."""
    for kind, found in classes.items():
        for name, cls in found.items():
            register(kind, name, cls, replace=True)


def name_of(kind: str, plugin: Any) -> str:
    """The name to record for `plugin` (a name, a plugin class or instance); a class no name
    refers to yet is registered under its own `name`, or its class name in kebab case."""
    if isinstance(plugin, str):
        return plugin
    cls = plugin if isinstance(plugin, type) else type(plugin)
    _check_class(kind, cls.__name__, cls, f"{plugin!r}")
    own = _REGISTERED.get(kind, {})
    for name, found in own.items():
        if found is cls:
            return name
    given = cls.__dict__.get("name") or ""
    if given and _loads_as(kind, given, cls):
        return given
    name = given or re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "-", cls.__name__).lower().lstrip("_")
    register(kind, name, cls)
    return name


def _loads_as(kind: str, name: str, cls: type) -> bool:
    try:
        return load(kind, name) is cls
    except errors.NavfwError:
        return False


def load(kind: str, name: str) -> type:
    """The plugin class registered or installed as `name`; imports its module only now."""
    found = _REGISTERED.get(kind, {}).get(name)
    if found is not None:
        return found
    return _load_installed(kind, name)


#: Cleared by tests that change what is installed (kept as load.cache_clear for them).
load.cache_clear = lambda: _load_installed.cache_clear()   # type: ignore[attr-defined]


def create(kind: str, name: str | type, **params: Any) -> Any:
    """A configured instance of plugin `name` (or plugin class) of `kind`, parameters validated."""
    if isinstance(name, type):
        _check_class(kind, name.__name__, name, f"{name!r}")
        return name(**params)
    return load(kind, name)(**params)


def _check_class(kind: str, name: str, cls: Any, what: str) -> None:
    from navfw.interfaces import KINDS as BASES

    base = BASES[kind]
    if not (isinstance(cls, type) and issubclass(cls, base)):
        raise errors.PluginLoadError(f"{kind} {name!r}: {what} is not a subclass of "
                                     f"navfw.{base.__name__}")
    check_params_class(cls.Params, f"{kind} {name!r}")


@functools.lru_cache(maxsize=None)
def _load_installed(kind: str, name: str) -> type:
    from navfw.interfaces import KINDS

    eps = entry_points(kind)
    if name not in eps:
        known = names(kind)
        available = ", ".join(known) or "none installed"
        raise errors.UnknownPlugin(
            f"unknown {kind} {name!r}{suggest(name, known)} (available: {available})")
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
    check_params_class(cls.Params, f"{kind} {name!r} ({ep.value})")
    cls.name = name
    return cls


def describe(kind: str, name: str) -> PluginInfo:
    """Load one plugin to describe it; a failure is reported in the info, not raised."""
    own = _REGISTERED.get(kind, {}).get(name)
    if own is not None:
        return PluginInfo(kind, name, _target(own), IN_PROCESS, summary=own.summary())
    ep = entry_points(kind)[name]
    try:
        cls = load(kind, name)
    except errors.PluginLoadError as exc:
        return PluginInfo(kind, name, ep.value, _dist_name(ep), error=_cause(exc))
    return PluginInfo(kind, name, ep.value, _dist_name(ep), summary=cls.summary())


def describe_all() -> list[PluginInfo]:
    """Every plugin of every kind, broken ones included."""
    return [describe(kind, name) for kind in GROUPS for name in names(kind)]


def _target(cls: type) -> str:
    return f"{cls.__module__}:{cls.__qualname__}"


def _dist_name(ep: metadata.EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    if dist is None:
        return "unknown distribution"
    return _dist_label(dist)


@functools.lru_cache(maxsize=None)
def _dist_label(dist: metadata.Distribution) -> str:
    """"NAME VERSION" of a distribution, read once: every entry point of a distribution shares
    its Distribution, and reading `metadata` parses the METADATA file again each time (that
    was a sixth of `navfw list`)."""
    meta = dist.metadata
    return f"{meta['Name']} {meta['Version']}"


def _cause(exc: BaseException) -> str:
    cause = exc.__cause__
    if cause is None:
        return str(exc)
    return f"{type(cause).__name__}: {cause}"
