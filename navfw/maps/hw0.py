"""The homework's (hw0) queries: its six cases on the landmark map and the robot's start heading.

The coarse cases use the homework's 1.0 m grid (no inflation, a 0.08 m arrival threshold), the
fine cases the 0.1 m grid. The world `hw0` (navfw.worlds.hw0) registers the class.
"""

from __future__ import annotations

import math

from navfw.pose import Pose
from navfw.types import Case

#: World parameters of the coarse (1.0 m) and fine (0.1 m) cases.
COARSE = {"cell_size": 1.0, "inflation": 0.0, "arrival_threshold": 0.08}
FINE = {"cell_size": 0.1}
#: The homework's robot starts every case facing -y (its initial heading -pi/2); goal headings
#: are free (the homework only asks to reach the goal point).
START_HEADING = -math.pi / 2


def start_pose(x: float, y: float) -> Pose:
    """A case's start: (x, y) at the homework's start heading."""
    return Pose(x, y, START_HEADING)


#: The six homework cases by name.
CASES: dict[str, Case] = {
    "coarse-a": Case(start_pose(0.5, -1.5), (0.5, 1.5), COARSE, "1.0 m grid"),
    "coarse-b": Case(start_pose(4.5, 3.5), (4.5, -1.5), COARSE, "1.0 m grid"),
    "coarse-c": Case(start_pose(-0.5, 5.5), (1.5, -3.5), COARSE, "1.0 m grid"),
    "fine-a": Case(start_pose(2.45, -3.55), (0.95, -1.55), FINE, "0.1 m grid"),
    "fine-b": Case(start_pose(4.95, -0.05), (2.45, 0.25), FINE, "0.1 m grid"),
    "fine-c": Case(start_pose(-0.55, 1.45), (1.95, 3.95), FINE, "0.1 m grid"),
}
