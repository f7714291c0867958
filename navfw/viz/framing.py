"""Which part of the world a picture shows: the run (plan, drive, start, goal) with a margin
when it uses a small part of the world, else the whole world. Shared by plots, animations and
the report's path pictures, so that all three frame a run the same way."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable

import numpy as np

#: A run is framed (zoomed in on) when its frame would cover less than this share of the world.
ZOOM_BELOW = 0.5
#: The margin around what is framed, as a share of its larger side.
MARGIN = 0.2
#: A frame is never smaller than this share of the world's larger side (context stays visible).
MIN_SIDE = 0.45
#: A frame is never more elongated than this (a straight corridor still shows its sides).
MAX_ASPECT = 1.8

VIEWS = ("auto", "whole")


@dataclass(frozen=True)
class Limits:
    """The axes' extent (metres), the tight box of what was framed, and whether it is zoomed."""

    xmin: float
    xmax: float
    ymin: float
    ymax: float
    zoomed: bool = False
    focus: tuple[float, float, float, float] | None = None   # xmin, xmax, ymin, ymax of the run

    @property
    def width(self) -> float:
        return self.xmax - self.xmin

    @property
    def height(self) -> float:
        return self.ymax - self.ymin

    @property
    def span(self) -> float:
        """The larger side, to size marks by (arrows, ticks)."""
        return max(self.width, self.height)


def focus_points(*arrays: Any) -> np.ndarray:
    """(N, 2) of every array's first two columns (empty and None arrays skipped)."""
    parts = []
    for a in arrays:
        if a is None:
            continue
        a = np.asarray(a, dtype=float)
        if a.size == 0:
            continue
        parts.append(a.reshape(-1, a.shape[-1])[:, :2])
    return np.vstack(parts) if parts else np.empty((0, 2))


def frame(bounds: Any, points: np.ndarray, *, view: str = "auto", pad: float = 0.0) -> Limits:
    """The axes' limits for `points` (what must be seen) in a world of `bounds` (None: unknown).

    view "whole" (or a run spread over most of the world) shows the world; "auto" frames the
    points with a margin of MARGIN of their extent plus `pad` metres (a footprint's radius)."""
    if view not in VIEWS:
        raise ValueError(f"view must be one of {VIEWS}, not {view!r}")
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    pts = pts[np.isfinite(pts).all(axis=1)]
    if bounds is None:
        if not len(pts):
            return Limits(-1.0, 1.0, -1.0, 1.0)
        return _padded(pts, pad, MARGIN, None)
    whole = Limits(bounds.xmin, bounds.xmax, bounds.ymin, bounds.ymax)
    if view == "whole" or not len(pts):
        return whole
    world_span = max(whole.width, whole.height)
    limits = _padded(pts, pad, MARGIN, world_span)
    box = _clamped(limits, whole)
    if box.width * box.height >= ZOOM_BELOW * whole.width * whole.height:
        return whole
    return box


def _padded(pts: np.ndarray, pad: float, margin: float, world_span: float | None) -> Limits:
    x0, y0 = (float(v) for v in pts.min(axis=0))
    x1, y1 = (float(v) for v in pts.max(axis=0))
    focus = (x0, x1, y0, y1)
    side = max(x1 - x0, y1 - y0)
    m = margin * side + pad
    if world_span is not None:
        m = max(m, 0.03 * world_span)
    x0, x1, y0, y1 = x0 - m, x1 + m, y0 - m, y1 + m
    least = max(MIN_SIDE * (world_span or 0.0), 1e-6 if world_span else 1.0)
    w, h = max(x1 - x0, least), max(y1 - y0, least)
    w, h = max(w, h / MAX_ASPECT), max(h, w / MAX_ASPECT)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return Limits(cx - w / 2, cx + w / 2, cy - h / 2, cy + h / 2, zoomed=True, focus=focus)


def _clamped(box: Limits, whole: Limits) -> Limits:
    """`box` moved inside `whole` where it sticks out (and cut to it where it is larger)."""
    def fit(lo: float, hi: float, wlo: float, whi: float) -> tuple[float, float]:
        size = min(hi - lo, whi - wlo)
        lo = min(max(lo, wlo), whi - size)
        return lo, lo + size

    x0, x1 = fit(box.xmin, box.xmax, whole.xmin, whole.xmax)
    y0, y1 = fit(box.ymin, box.ymax, whole.ymin, whole.ymax)
    return Limits(x0, x1, y0, y1, zoomed=True, focus=box.focus)


def run_points(plan_path: Any, trajectory: Any = None, replans: Iterable[Any] = (),
               start: Any = None, goal: Any = None, collision: dict[str, float] | None = None) -> np.ndarray:
    """The points a picture of a run must show: plan, drive (t, x, y, ... rows), replans,
    start, goal and a collision."""
    traj = None if trajectory is None or len(trajectory) == 0 else np.asarray(trajectory)[:, 1:3]
    ends = [p for p in (start, goal) if p is not None]
    ends = [np.asarray(tuple(p)[:2], dtype=float) for p in ends]
    hit = [(collision["x"], collision["y"])] if collision else None
    return focus_points(plan_path, traj, *list(replans), np.array(ends) if ends else None, hit)
