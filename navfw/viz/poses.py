"""Pose drawings for run plots: the robot's footprint at intervals along a path, goal arrows.

matplotlib is imported only when drawing (by the caller's axes).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

#: How many footprints a plot draws along the plan and along the drive.
FOOTPRINTS_ALONG = 10
GOAL_ARROW_COLOUR = "#000000"


def footprint_of_robot(robot: Any) -> Any:
    """A live robot's footprint (the contract's `footprint`, else a disc of its radius), or None."""
    if robot is None:
        return None
    from navfw.footprint import Disc

    found = getattr(robot, "footprint", None)
    return found if found is not None else Disc(float(getattr(robot, "radius", 0.0) or 0.0))


def footprint_of_inputs(inputs: dict[str, Any]) -> Any:
    """The footprint a recorded run's robot had: its `footprint` parameter, else its radius."""
    from navfw.errors import BadInput
    from navfw.footprint import Disc, parse_footprint

    params = ((inputs.get("robot") or {}).get("params") or {})
    text = params.get("footprint")
    if isinstance(text, str) and text:
        try:
            return parse_footprint(text)
        except BadInput:
            pass
    return Disc(float(params.get("radius", 0.0) or 0.0))


def outline(footprint: Any, x: float, y: float, theta: float) -> np.ndarray:
    """The footprint's outline at pose (x, y, theta) as a closed (N, 2) polygon (discs: 24-gon)."""
    at = getattr(footprint, "at", None)
    if callable(at):
        pts = np.asarray(at(x, y, theta), dtype=float)
    else:
        r = float(getattr(footprint, "radius", 0.0))
        a = np.linspace(0.0, 2.0 * math.pi, 25)[:-1]
        pts = np.column_stack([x + r * np.cos(a), y + r * np.sin(a)])
    return np.vstack([pts, pts[:1]])


def sample_poses(poses: np.ndarray, count: int = FOOTPRINTS_ALONG) -> np.ndarray:
    """`count` poses spread evenly by distance along (N, 3) poses, first and last included."""
    poses = np.asarray(poses, dtype=float)
    if len(poses) <= count:
        return poses
    along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(poses[:, :2], axis=0).T))])
    if along[-1] <= 0.0:
        return poses[[0, -1]]
    marks = np.linspace(0.0, along[-1], count)
    return poses[np.unique(np.searchsorted(along, marks).clip(0, len(poses) - 1))]


def has_extent(footprint: Any) -> bool:
    """True for a footprint with an area (a disc of radius > 0, a polygon); False for a point
    robot (a disc of radius 0) or no footprint at all."""
    return footprint is not None and float(getattr(footprint, "bounding_radius", 0.0) or 0.0) > 0.0


def draw_footprints(ax: Any, poses: np.ndarray, footprint: Any, *, colour: str, label: str,
                    count: int = FOOTPRINTS_ALONG, zorder: float = 6.2) -> None:
    """The footprint outline with a heading tick (as long as its bounding radius) at `count`
    poses along (N, 3) `poses`. A point robot has no footprint to draw: nothing is drawn."""
    from matplotlib.collections import LineCollection

    poses = np.asarray(poses, dtype=float)
    if len(poses) == 0 or not has_extent(footprint):
        return
    shown = sample_poses(poses, count)
    size = float(footprint.bounding_radius)
    ticks = [[(x, y), (x + size * math.cos(t), y + size * math.sin(t))] for x, y, t in shown]
    lines = [outline(footprint, x, y, t) for x, y, t in shown]
    ax.add_collection(LineCollection(lines + ticks, colors=colour, linewidths=0.8, alpha=0.8,
                                     zorder=zorder, label=label))


def draw_headings(ax: Any, poses: np.ndarray, *, colour: str, label: str, span: float,
                  count: int = FOOTPRINTS_ALONG) -> None:
    """Heading arrows (4 % of the view's `span` long, with heads) at `count` poses along (N, 3)
    `poses`: the headings a plan of a point robot chose (an SE(2) plan's own, not its direction
    of travel)."""
    from navfw.viz.arrows import draw_arrows

    poses = np.asarray(poses, dtype=float)
    if len(poses) == 0:
        return
    draw_arrows(ax, sample_poses(poses, count), length=0.04 * span, colour=colour, label=label,
                zorder=4.5, linewidth=1.0)


def draw_pose_arrow(ax: Any, pose: Any, *, span: float, label: str | None,
                    colour: str = GOAL_ARROW_COLOUR) -> None:
    """An arrow at a pose that has a heading (a goal pose), 8 % of the map's `span` long."""
    theta = getattr(pose, "theta", None)
    if theta is None:
        return
    length = 0.08 * span
    ax.annotate("", xy=(pose[0] + length * math.cos(theta), pose[1] + length * math.sin(theta)),
                xytext=(pose[0], pose[1]), zorder=8,
                # matplotlib hides an annotation whose tip is off the axes: a goal near the
                # map's edge facing out (the U-turn scene's, 0.3 m from x = 0) lost its arrow
                annotation_clip=False,
                arrowprops={"arrowstyle": "-|>,head_width=0.35,head_length=0.7", "color": colour,
                            "linewidth": 2.2, "shrinkA": 0, "shrinkB": 0})
    if label:   # annotations do not enter the legend: a proxy line does
        ax.plot([], [], color=colour, linewidth=2.2, marker=">", label=label)


def pose_of(value: Any) -> Any:
    """A Pose from a Pose, an (x, y) point or a recorded [x, y, theta] list."""
    from navfw.pose import Pose

    return Pose.of(tuple(value)[:3]) if not hasattr(value, "theta") else value


def plan_poses(path: np.ndarray) -> np.ndarray:
    """(N, 3) poses of a plan: its own headings, or for a polyline the direction of travel."""
    from navfw.tracking.errors import path_headings

    path = np.asarray(path, dtype=float)
    if len(path) == 0:
        return np.empty((0, 3))
    return np.column_stack([path[:, :2], path_headings(path)])
