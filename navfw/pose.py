"""Poses in the plane: a point with an optional heading (None = any heading).

A `Pose` unpacks and indexes as the point (x, y), so code written for navfw 0.1 points keeps
working when it is handed a pose; the heading is `pose.theta`.
"""

from __future__ import annotations

import math
from typing import Sequence

from navfw import errors


def wrap_angle(theta: float) -> float:
    """`theta` wrapped into [-pi, pi) (OMPL's SO(2) bounds; 3.1416 becomes about -3.1416)."""
    wrapped = math.fmod(theta + math.pi, 2.0 * math.pi)
    if wrapped < 0.0:
        wrapped += 2.0 * math.pi
    result = wrapped - math.pi
    return -math.pi if result >= math.pi else result


class Pose(tuple):
    """(x, y) with an optional heading `theta` in radians, wrapped into [-pi, pi).

    It is a 2-tuple (x, y) for indexing, unpacking and `math.dist`; two poses are equal when
    their points and headings are.
    """

    #: The heading, set once in __new__ when there is one (a tuple subclass with an instance
    #: dict); a pose without one reads this class default and needs no dict.
    _theta: float | None = None

    def __new__(cls, x: float, y: float, theta: float | None = None) -> "Pose":
        values = (float(x), float(y))
        if not (math.isfinite(values[0]) and math.isfinite(values[1])):
            raise errors.BadInput(f"a pose needs finite coordinates, got ({x}, {y})")
        if theta is not None:
            theta = float(theta)
            if not math.isfinite(theta):
                raise errors.BadInput(f"a heading must be a finite number of radians, got {theta}")
            theta = wrap_angle(theta)
        self = super().__new__(cls, values)
        if theta is not None:
            self._theta = theta
        return self

    @property
    def x(self) -> float:
        return self[0]

    @property
    def y(self) -> float:
        return self[1]

    @property
    def theta(self) -> float | None:
        return self._theta

    @property
    def point(self) -> tuple[float, float]:
        return (self[0], self[1])

    def heading_or(self, default: float) -> float:
        """The heading, or `default` when the pose leaves it free."""
        theta = self.theta
        return default if theta is None else theta

    def with_theta(self, theta: float | None) -> "Pose":
        return Pose(self[0], self[1], theta)

    def as_list(self) -> list[float | None]:
        """[x, y] or [x, y, theta] (the form results record)."""
        theta = self.theta
        return [self[0], self[1]] if theta is None else [self[0], self[1], theta]

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Pose):
            return tuple.__eq__(self, other) and self.theta == other.theta
        return tuple.__eq__(self, other)

    def __ne__(self, other: object) -> bool:
        return not self.__eq__(other)

    def __hash__(self) -> int:
        return hash((self[0], self[1], self.theta))

    def __repr__(self) -> str:
        theta = self.theta
        return (f"Pose({self[0]!r}, {self[1]!r})" if theta is None
                else f"Pose({self[0]!r}, {self[1]!r}, {theta!r})")

    def __reduce__(self):  # pickling (bench children, multiprocessing)
        return (Pose, (self[0], self[1], self.theta))

    @classmethod
    def _finite_point(cls, x: float, y: float) -> "Pose":
        """Pose(x, y) for two floats already known to be finite (no conversions or checks:
        Planner.plan's endpoints, checked by bad_endpoint just before)."""
        return tuple.__new__(cls, (x, y))

    @classmethod
    def of(cls, value: "Pose | Sequence[float]") -> "Pose":
        """A Pose from a Pose, an (x, y) point or an (x, y, theta) triple (theta may be None)."""
        if isinstance(value, Pose):
            return value
        items = tuple(value)
        if len(items) not in (2, 3):
            raise errors.BadInput(f"a pose is (x, y) or (x, y, theta), got {items}")
        return cls(*items)

