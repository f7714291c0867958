"""navfw 0.1 worlds under the 0.2 contract: the signature adapter and argument normalisation.

navfw 0.1 world queries took a point and a disc radius (`collision(point, radius)`); 0.2 ones
take a `Pose` and a footprint (`collision(pose, footprint)`). `adapt_world_class`, called by
`World.__init_subclass__`, looks at each query a class defines:

- a 0.1 signature (the footprint's slot is a parameter named `radius`) is wrapped so a 0.2
  call with `(pose, Disc(r))` reaches it as `(pose, r)` (a Pose is an (x, y) tuple, so 0.1 code
  indexing or unpacking it keeps working). A `Polygon` footprint cannot be expressed as a
  radius: it raises BadInput with the one-line `migration_message`. The first adapted call
  warns once per class (DeprecationWarning naming the plugin).
- a 0.2 signature is wrapped so calls written for 0.1 keep working on it: a plain (x, y) is
  made a Pose (`Pose.of`) and a number given as the footprint (or as `radius=`) becomes a Disc
  (`as_footprint`).

Every query (the base World's included, see `adapt_world_class`) also sees a
`NonConvexPolygon` footprint piece by piece: the wrapper asks the world's own query once per
convex piece and combines the answers (`over_pieces`: the first hit, the earliest contact, the
smallest clearance, all pieces free), so a world only ever checks discs and convex polygons.
The one exception is a world's own compiled queries: `queries` first asks
`World._compiled_outline_queries` (built-in worlds answer with queries that test every piece
inside one compiled call), and combines the pieces' queries only when it has none.
"""

from __future__ import annotations

import functools
import inspect
import warnings
from typing import Any, Callable

from navfw import errors
from navfw.footprint import Disc, NonConvexPolygon, Polygon, as_footprint
from navfw.pose import Pose

#: World queries: name -> (positions of their pose arguments, position of the footprint),
#: positions counted after `self`.
WORLD_QUERIES: dict[str, tuple[tuple[int, ...], int]] = {
    "collision": ((0,), 1),
    "is_free": ((0,), 1),
    "motion_contact": ((0, 1), 2),
    "motion_free": ((0, 1), 2),
    "occupancy": ((), 1),
    "trajectory_collision": ((), 1),
    "clearance": ((0,), 1),
    "clearances": ((), 1),
    "queries": ((), 0),
}

#: Footprints a world's own query receives (a NonConvexPolygon is split into Polygons first).
_FOOTPRINT_TYPES = (Disc, Polygon)
_WARNED: set[type] = set()


def adapt_world_class(cls: type) -> None:
    """Wrap the world queries `cls` itself defines (0.1 signatures adapted, 0.2 normalised)."""
    for name, (pose_slots, slot) in WORLD_QUERIES.items():
        method = cls.__dict__.get(name)
        if not callable(method) or getattr(method, "_navfw_wrapped", False):
            continue
        if is_legacy_signature(method, slot):
            wrapped = _legacy(method, name, slot)
        else:
            wrapped = _normalised(method, name, pose_slots, slot)
        wrapped._navfw_wrapped = True  # type: ignore[attr-defined]
        setattr(cls, name, wrapped)


def is_legacy_signature(method: Callable[..., Any], slot: int) -> bool:
    """Whether `method`'s footprint slot (after self) is a navfw 0.1 `radius` parameter."""
    try:
        params = list(inspect.signature(method).parameters.values())[1:]
    except (TypeError, ValueError):
        return False
    return len(params) > slot and params[slot].name == "radius"


def plugin_label(cls: type) -> str:
    """E.g. "world 'office'": the registered name when this very class was registered, else
    the class name (a subclass does not inherit its base's registered name here)."""
    return f"{getattr(cls, 'kind', 'plugin')} {cls.__dict__.get('name') or cls.__qualname__!r}"


def migration_message(world: Any, query: str) -> str:
    """The one line a 0.1 world gives when it is handed a polygon footprint."""
    return (f"{plugin_label(type(world))} implements the navfw 0.1 query {query}(..., radius) and cannot check "
            f"a polygon footprint; rename its radius parameter to footprint and accept "
            f"navfw.footprint.Disc/Polygon (see docs/plugin-contract.md), or give the robot a "
            f"disc footprint")


def normalise_pose(value: Any) -> Any:
    """A Pose from a 0.1 point (or an (x, y, theta) triple); a Pose is returned as it is."""
    return value if type(value) is Pose else Pose.of(value)


def _take_footprint(args: tuple, kwargs: dict, slot: int) -> tuple[list, dict, Any]:
    """Split the footprint (positional at `slot`, or `footprint=` / `radius=`) from the rest."""
    args_list = list(args)
    footprint = None
    if len(args_list) > slot:
        footprint = args_list.pop(slot)
    for key in ("footprint", "radius"):
        if key in kwargs:
            footprint = kwargs.pop(key)
    return args_list, kwargs, footprint


def _legacy(method: Callable[..., Any], name: str, slot: int) -> Callable[..., Any]:
    @functools.wraps(method)
    def adapted(self: Any, *args: Any, **kwargs: Any) -> Any:
        rest, kwargs, footprint = _take_footprint(args, kwargs, slot)
        if footprint is None:
            radius = 0.0
        else:
            footprint = as_footprint(footprint)
            if not isinstance(footprint, Disc):
                raise errors.BadInput(migration_message(self, name))
            radius = footprint.radius
        cls = type(self)
        if cls not in _WARNED:
            _WARNED.add(cls)
            warnings.warn(f"{plugin_label(cls)} uses navfw 0.1 world signatures ({name}(..., radius)); "
                          "navfw adapts them for disc footprints: migrate to (pose, footprint), "
                          "see docs/plugin-contract.md", DeprecationWarning, stacklevel=2)
        rest.insert(slot, radius)
        return method(self, *rest, **kwargs)

    return adapted


def _normalised(method: Callable[..., Any], name: str, pose_slots: tuple[int, ...],
                slot: int) -> Callable[..., Any]:
    need = max(pose_slots, default=-1) + 1

    @functools.wraps(method)
    def normalised(self: Any, *args: Any, **kwargs: Any) -> Any:
        n = len(args)
        # Already 0.2 arguments (Poses and a footprint, no keywords): straight through. Written
        # out for the one- and two-pose queries: every planner's endpoint check and every
        # session step passes here (a generator over the slots cost ~1 us a call).
        if not kwargs and n >= need and (n <= slot or type(args[slot]) in _FOOTPRINT_TYPES):
            if need == 0 or (type(args[0]) is Pose and (need == 1 or type(args[1]) is Pose)):
                return method(self, *args)
        args = tuple(normalise_pose(a) if i in pose_slots else
                     (a if i != slot or isinstance(a, _FOOTPRINT_TYPES) else as_footprint(a))
                     for i, a in enumerate(args))
        if "radius" in kwargs:
            kwargs["footprint"] = as_footprint(kwargs.pop("radius"))
        elif "footprint" in kwargs and not isinstance(kwargs["footprint"], _FOOTPRINT_TYPES):
            kwargs["footprint"] = as_footprint(kwargs["footprint"])
        for i, key in zip(pose_slots, ("a", "b") if len(pose_slots) == 2 else ("pose",)):
            if i >= n and key in kwargs:
                kwargs[key] = normalise_pose(kwargs[key])
        rest, kwargs, footprint = _take_footprint(args, kwargs, slot)
        if isinstance(footprint, NonConvexPolygon):
            if name == "queries":
                whole = self._compiled_outline_queries(footprint)
                if whole is not None:
                    return whole
            if len(rest) >= slot:
                return over_pieces(name, footprint, lambda piece: method(
                    self, *rest[:slot], piece, *rest[slot:], **kwargs))
            return over_pieces(name, footprint, lambda piece: method(self, *rest, footprint=piece, **kwargs))
        if footprint is not None:
            if len(rest) >= slot:
                rest.insert(slot, footprint)
            else:
                kwargs["footprint"] = footprint
        return method(self, *rest, **kwargs)

    return normalised


def over_pieces(query: str, footprint: NonConvexPolygon, ask: Callable[[Any], Any]) -> Any:
    """A world query's answer for a non-convex footprint from `ask(piece)` per convex piece:
    the union of the pieces collides where any piece does, first where the first one does."""
    pieces = footprint.pieces
    if query == "collision":
        return next((hit for hit in map(ask, pieces) if hit is not None), None)
    if query in ("is_free", "motion_free"):
        return all(map(ask, pieces))
    if query == "motion_contact":
        return min((c for c in map(ask, pieces) if c is not None), key=lambda c: c.t, default=None)
    if query == "trajectory_collision":
        return min((h for h in map(ask, pieces) if h is not None), key=lambda h: h[0], default=None)
    if query == "clearance":
        return min(map(ask, pieces))
    if query == "clearances":
        import numpy as np
        return np.minimum.reduce([np.asarray(ask(piece), dtype=float) for piece in pieces])
    if query == "occupancy":            # a polygon counts as its bounding disc there
        return ask(Disc(footprint.bounding_radius))
    if query == "queries":
        return PieceQueries(tuple(map(ask, pieces)))
    raise TypeError(f"no union rule for the world query {query!r}")


class PieceQueries:
    """World.queries for a non-convex footprint: each piece's compiled pose and motion queries,
    free where every piece is free."""

    def __init__(self, per_piece: tuple[Any, ...]) -> None:
        poses = tuple(q.pose_free for q in per_piece)
        motions = tuple(q.motion_free for q in per_piece)

        def pose_free(x: float, y: float, theta: float | None = None) -> bool:
            return all(free(x, y, theta) for free in poses)

        def motion_free(ax: float, ay: float, at: float | None, bx: float, by: float,
                        bt: float | None) -> bool:
            return all(free(ax, ay, at, bx, by, bt) for free in motions)

        self.pieces = per_piece
        self.pose_free = pose_free
        self.motion_free = motion_free
