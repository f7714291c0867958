"""Heading arrows with arrowheads, drawn as one LineCollection (plots and pose drawings share
them). matplotlib is imported only when drawing."""

from __future__ import annotations

from typing import Any

import numpy as np


def arrow_segments(x: np.ndarray, y: np.ndarray, theta: np.ndarray, length: float,
                   head: float = 0.4, spread: float = 0.45) -> np.ndarray:
    """(N, 5, 2) open arrows drawn as one polyline each: tail, tip, one barb, tip, other barb;
    the head is `head` of the arrow's `length`, its barbs `spread` radians off the shaft."""
    x, y, theta = (np.asarray(v, dtype=float) for v in (x, y, theta))
    tip = np.column_stack([x + length * np.cos(theta), y + length * np.sin(theta)])
    tail = np.column_stack([x, y])
    barbs = [np.column_stack([tip[:, 0] - head * length * np.cos(theta + s),
                              tip[:, 1] - head * length * np.sin(theta + s)]) for s in (spread, -spread)]
    return np.stack([tail, tip, barbs[0], tip, barbs[1]], axis=1)


def draw_arrows(ax: Any, poses: np.ndarray, *, length: float, colour: str, label: str,
                zorder: float, linewidth: float = 0.9) -> None:
    """Heading arrows (with arrowheads) at (N, 3) `poses`, one LineCollection."""
    from matplotlib.collections import LineCollection

    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    if not len(poses):
        return
    ax.add_collection(LineCollection(arrow_segments(poses[:, 0], poses[:, 1], poses[:, 2], length),
                                     colors=colour, linewidths=linewidth, zorder=zorder, label=label,
                                     capstyle="round", joinstyle="round"))
