"""Importing OMPL and finding its planner classes and their scalar setters by introspection."""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from typing import Any

from navfw import errors
from navfw.interrupts import held_interrupts
from navfw.params import ParamSpec

_SCALAR_TYPES = {"bool": bool, "int": int, "float": float}
_GETTER_RETURN = re.compile(r"->\s*(bool|int|float)\s*$")


def modules() -> tuple[Any, Any, Any]:
    """(ompl.base, ompl.geometric, ompl.util), imported now; PluginLoadError when OMPL is missing."""
    try:
        with held_interrupts():        # a Ctrl-C inside nanobind's module set-up aborts
            from ompl import base as ob, geometric as og, util as ou
    except ImportError as exc:
        raise errors.PluginLoadError(
            f"the OMPL planners need the 'ompl' package (pip install 'ompl>=2.0,<2.1'): {exc}") from exc
    from navfw.ompl.logbridge import install

    install(ou)
    return ob, og, ou


@functools.lru_cache(maxsize=None)
def geometric_planners() -> dict[str, type]:
    """Every geometric planner class the installed OMPL exposes, by OMPL class name.

    Found by introspection (subclasses of ob.Planner in ompl.geometric), so a newer wheel's
    planners appear without a code change.
    """
    ob, og, _ = modules()
    found = {}
    for name in dir(og):
        obj = getattr(og, name)
        if isinstance(obj, type) and issubclass(obj, ob.Planner) and obj is not ob.Planner:
            found[name] = obj
    return dict(sorted(found.items()))


#: OMPL planners whose solve() checks for solutions from a helper thread. The binding keeps the
#: GIL during solve(), so Python callbacks from that thread deadlock (a multi-state goal's motion
#: checks under the roadmap mutex; a Python stop condition at the join): navfw never calls their
#: solve() to plan but drives their roadmap from the calling thread (navfw.ompl.roadmap).
_THREADED_BASES = ("PRM",)


def polls_from_helper_thread(ompl_cls: type) -> bool:
    """Whether `ompl_cls` checks for solutions on a second thread in solve() (PRM family)."""
    return any(base.__name__ in _THREADED_BASES for base in ompl_cls.__mro__)


def planner_class(ompl_name: str, owner: str) -> type:
    """The OMPL class `ompl_name`, or a PluginLoadError naming what the installed OMPL offers."""
    classes = geometric_planners()
    if ompl_name not in classes:
        from navfw.params import suggest

        raise errors.PluginLoadError(
            f"{owner}: the installed OMPL has no geometric planner {ompl_name!r}"
            f"{suggest(ompl_name, list(classes))} (it offers: {', '.join(classes)})")
    return classes[ompl_name]


@dataclass(frozen=True)
class Tunable:
    """One OMPL planner parameter, reached through its setX/getX methods."""

    name: str        # navfw spelling: goal_bias
    setter: str      # setGoalBias
    getter: str      # getGoalBias
    type: type

    def spec(self, help_text: str | None = None) -> ParamSpec:
        """The ParamSpec `navfw show` lists (default none = OMPL's own default)."""
        text = help_text or f"OMPL {self.setter}() (none = OMPL's default)"
        low = 0.0 if self.type in (int, float) else None
        return ParamSpec(self.name, self.type, None, text, low=low, optional=True)


@functools.lru_cache(maxsize=None)
def tunables(ompl_cls: type) -> dict[str, Tunable]:
    """The scalar parameters of an OMPL planner class: every setX with a getX returning
    bool/int/float that the class adds to ob.Planner. Read from nanobind's signatures, so no
    planner (and no SpaceInformation, which would spoil seeding) is created."""
    ob, _, _ = modules()
    base = set(dir(ob.Planner))
    found: dict[str, Tunable] = {}
    for attr in dir(ompl_cls):
        if not attr.startswith("set") or attr in base or len(attr) < 4:
            continue
        getter = "get" + attr[3:]
        doc = (getattr(getattr(ompl_cls, getter, None), "__doc__", None) or "").strip()
        match = _GETTER_RETURN.search(doc.splitlines()[0]) if doc else None
        if match is None:
            continue
        name = _snake(attr[3:])
        found[name] = Tunable(name, attr, getter, _SCALAR_TYPES[match.group(1)])
    return dict(sorted(found.items()))


def _snake(camel: str) -> str:
    """GoalBias -> goal_bias, KNearest -> k_nearest, CacheCC -> cache_cc."""
    s = re.sub(r"([A-Z]+)([A-Z][a-z])", r"\1_\2", camel)
    return re.sub(r"([a-z0-9])([A-Z])", r"\1_\2", s).lower()
