"""The text forms of points, poses and perturbations (X,Y / X,Y,THETA / N:DX,DY) and of recorded
start and goal poses, shared by the CLI, scenario files and result readers."""

from __future__ import annotations

import math
from typing import Any

from navfw.errors import BadInput


def parse_point(text: str, what: str) -> tuple[float, float]:
    """'X,Y' -> (x, y); anything else is a one-line BadInput naming the option."""
    parts = text.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        x, y = float(parts[0]), float(parts[1])
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ValueError
    except ValueError:
        raise BadInput(f"{what}: {text!r} is not a point X,Y (two finite numbers, e.g. 2.45,-3.55)") from None
    return x, y


def parse_pose(text: str, what: str):
    """'X,Y' or 'X,Y,THETA' (radians) -> a Pose (heading None when omitted, else wrapped into
    [-pi, pi)); anything else is a one-line BadInput naming the option."""
    from navfw.pose import Pose

    parts = text.split(",")
    try:
        if len(parts) not in (2, 3):
            raise ValueError
        values = [float(part) for part in parts]
        if not all(math.isfinite(v) for v in values):
            raise ValueError
    except ValueError:
        raise BadInput(f"{what}: {text!r} is not a point X,Y or a pose X,Y,THETA (finite numbers, THETA in "
                       "radians, e.g. 2.45,-3.55,-1.5708)") from None
    return Pose(*values)


def parse_perturb(text: str) -> tuple[int, float, float]:
    """'N:DX,DY' -> (N, dx, dy)."""
    n, sep, rest = text.partition(":")
    try:
        if not sep:
            raise ValueError
        after = int(n)
        if after < 1:
            raise ValueError
    except ValueError:
        raise BadInput(f"--perturb: {text!r} is not N:DX,DY with N >= 1 (e.g. 15:0,-1.2)") from None
    dx, dy = parse_point(rest, "--perturb")
    return after, dx, dy


def recorded_pose(value: Any):
    """The Pose of a recorded start or goal: [x, y] (schema 1, or any heading) or [x, y, theta]."""
    from navfw.pose import Pose

    items = [float(c) for c in value]
    if len(items) not in (2, 3) or not all(map(math.isfinite, items)):
        raise ValueError(f"a start or goal must be [x, y] or [x, y, theta], got {value!r}")
    return Pose(*items)
