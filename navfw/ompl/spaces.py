"""The state spaces a geometric OMPL planner can search: R^2, SE(2), Dubins and Reeds-Shepp.

`r2` is navfw's original point/disc planning. `se2` adds a free heading (straight-line
interpolation, turning on the spot allowed). `dubins` (forward only) and `reeds-shepp`
(forward and reverse) restrict motions to arcs of the turning radius and straight segments,
so every returned path is drivable by a car-like robot. Dubins distances are asymmetric
(d(a, b) != d(b, a)); planners that assume a symmetric metric (the asymptotically optimal
and roadmap ones) are refused on it with one line that names the alternatives (see
`DUBINS_REFUSED`; measured on OMPL 2.0.1: RRT*, Informed RRT*, SORRT* warn, AORRTC crashes with
a segmentation fault, FMT*/BFMT* never connect, PRM's undirected roadmap edges would be
driven backwards, and BKPIECE1/LBKPIECE1 check their goal tree's motions in the direction
they are not driven: LBKPIECE1 returned a path through an obstacle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

from navfw import errors

SPACES = ("r2", "se2", "dubins", "reeds-shepp")
#: Spaces whose states carry a heading.
ORIENTED = ("se2", "dubins", "reeds-shepp")
#: Spaces whose motions are arcs of a minimum turning radius.
CURVED = ("dubins", "reeds-shepp")

#: OMPL geometric planners that need a symmetric distance, so they cannot search Dubins paths.
DUBINS_REFUSED = frozenset({"RRTstar", "InformedRRTstar", "SORRTstar", "AORRTC", "PRM", "PRMstar",
                            "FMT", "BFMT", "BKPIECE1", "LBKPIECE1", "LazyPRM", "LazyPRMstar",
                            "SPARS", "SPARStwo"})

#: How many headings stand for "any heading" at a start or goal given without one.
ANY_HEADING_SAMPLES = 16


@dataclass(frozen=True)
class SpaceChoice:
    """Which space to search and, for the curved ones, the turning radius in metres."""

    kind: str = "r2"
    turning_radius: float = 0.0

    @property
    def oriented(self) -> bool:
        return self.kind in ORIENTED


def check_planner_fits(choice: SpaceChoice, ompl_name: str, owner: str) -> None:
    """BadInput (one line) when `ompl_name` cannot search `choice`'s space."""
    if choice.kind == "dubins" and ompl_name in DUBINS_REFUSED:
        raise errors.BadInput(
            f"{owner}: OMPL {ompl_name} needs a symmetric distance and Dubins paths are one-way "
            "(forward only); use planner.space=reeds-shepp, or rrt, rrtconnect, kpiece1 or bitstar "
            "on dubins")


def resolve_turning_radius(kind: str, given: float | None, robot: Any, owner: str) -> float:
    """The turning radius for `kind`: the planner parameter, else the robot's; BadInput if none."""
    if kind not in CURVED:
        return 0.0
    if given is not None:
        if not given > 0.0:
            raise errors.BadInput(f"{owner}.turning_radius: must be > 0 m, got {given}")
        return float(given)
    refusal = turning_radius_refusal(kind, given, robot)
    if refusal is not None:
        raise errors.BadInput(f"{owner}: {refusal}; set planner.turning_radius=R (metres) or use "
                              "--robot bicycle")
    return float(robot.turning_radius)


def turning_radius_refusal(kind: str, given: float | None, robot: Any) -> str | None:
    """Why `kind` has no turning radius to plan with (None: the parameter or `robot` gives one)."""
    if kind not in CURVED or given is not None:
        return None
    if robot is not None and float(robot.turning_radius) > 0.0:
        return None
    who = f"the robot {getattr(robot, 'name', '') or type(robot).__name__!r} turns on the spot" \
        if robot is not None else "no robot is given"
    return f"planner.space={kind} needs a turning radius and {who}"


def make_space(choice: SpaceChoice, bounds: Any) -> Any:
    """The OMPL state space for `choice` over the world's bounds."""
    from ompl import base as ob

    if choice.kind == "r2":
        space = ob.RealVectorStateSpace(2)
    elif choice.kind == "se2":
        space = ob.SE2StateSpace()
    elif choice.kind == "dubins":
        space = ob.DubinsStateSpace(choice.turning_radius, False)
    elif choice.kind == "reeds-shepp":
        space = ob.ReedsSheppStateSpace(choice.turning_radius)
    else:  # guarded by the parameter's choices
        raise errors.BadInput(f"unknown state space {choice.kind!r} (one of {', '.join(SPACES)})")
    rv = ob.RealVectorBounds(2)
    rv.setLow(0, bounds.xmin)
    rv.setHigh(0, bounds.xmax)
    rv.setLow(1, bounds.ymin)
    rv.setHigh(1, bounds.ymax)
    space.setBounds(rv)
    return space


def reader(choice: SpaceChoice, space: Any) -> Callable[[Any], tuple[float, float, float]]:
    """state -> (x, y, theta) for the space (theta 0.0 in R^2).

    The values are read through the space (`getValueAddressAtIndex`), never through the state's
    Python wrapper type: the nanobind binding can hand a callback a stale wrapper of another
    state type when OMPL reuses the memory of a state whose wrapper was leaked (seen after many
    plans in one process: "'RealVectorStateType' object has no attribute 'getX'")."""
    value = space.getValueAddressAtIndex
    if choice.oriented:
        return lambda s: (value(s, 0), value(s, 1), value(s, 2))
    return lambda s: (value(s, 0), value(s, 1), 0.0)


#: States whose Python wrapper came back of the wrong type, kept so their memory is not reused.
_MISWRAPPED: list[Any] = []


def alloc_state(space: Any) -> Any:
    """A new state of `space` whose Python wrapper has the space's state type.

    The nanobind binding may wrap a fresh state in a stale wrapper of another type (see
    `reader`); such a state is set aside (never freed, so its address is not handed out
    again) and another one allocated."""
    oriented = space.getDimension() == 3      # SE(2), Dubins, Reeds-Shepp (make_space's spaces)
    for _ in range(16):
        state = space.allocState()
        if hasattr(state, "setXY") == oriented:
            return state
        _MISWRAPPED.append(state)
    raise RuntimeError("the OMPL binding keeps returning states of the wrong type")


def write_state(space: Any, state: Any, x: float, y: float, theta: float) -> None:
    """Set a state just allocated from `space` to (x, y, theta) (theta ignored in R^2)."""
    if space.getDimension() == 3:   # SE(2), Dubins, Reeds-Shepp
        state.setXY(x, y)
        state.setYaw(theta)
    else:
        state[0], state[1] = x, y


def headings(theta: float | None) -> list[float]:
    """The heading itself, or ANY_HEADING_SAMPLES evenly spread ones for "any heading"."""
    if theta is not None:
        return [float(theta)]
    return [-math.pi + 2.0 * math.pi * k / ANY_HEADING_SAMPLES for k in range(ANY_HEADING_SAMPLES)]
