"""Where along a Dubins / Reeds-Shepp / SE(2) motion navfw checks and reports poses.

One function decides both, so every pose a plan returns is a pose its motion check tested:
the motion's parameters t in [0, 1] at most `step` metres apart, and for Reeds-Shepp every cusp
(a direction reversal is the tip of the motion, exactly where a sampled check would miss an
obstacle). OMPL interpolates these curves by arc length, so an interval whose chord is shorter
than the shortest chord an arc of that length can have (radius r) contains a cusp; it is split
until none does, locating the cusp to 2^-34 of the motion.
"""

from __future__ import annotations

import math
from typing import Any, Callable


def motion_params(space: Any, read: Callable[[Any], tuple[float, float, float]], a: Any, b: Any,
                  step: float, turning_radius: float, work: Any) -> list[float]:
    """The parameters t (0 first, 1 last) of the poses to check / report on the motion a -> b."""
    def at(t: float) -> tuple[float, float, float]:
        space.interpolate(a, b, t, work)
        return read(work)

    length = space.distance(a, b)   # >= the xy distance in SE(2), the arc length on curves
    ts = segment_params(at, step, max(1, int(math.ceil(length / step))))
    if turning_radius > 0.0:
        ts = split_cusps(at, ts, length, turning_radius)
    return ts


def segment_params(at: Callable[[float], tuple[float, float, float]], step: float,
                    checked: int) -> list[float]:
    """Parameters 0 = t0 < ... < 1 whose poses are at most `step` apart: t = j / checked, or
    j / (k * checked) for the smallest whole k that brings them close enough."""
    n = checked
    ts = [0.0, 1.0]
    for multiple in range(1, 64):
        n = checked * multiple
        ts = [k / n for k in range(n + 1)]
        pts = [at(t) for t in ts]
        widest = max(math.dist(p[:2], q[:2]) for p, q in zip(pts, pts[1:]))
        if widest <= step:
            return ts
    return ts


def split_cusps(at: Callable[[float], tuple[float, float, float]], ts: list[float],
                 length: float, r: float) -> list[float]:
    """`ts` refined wherever an interval's chord is shorter than any cusp-free motion of that
    arc length could make it (down to 1e-10 of the segment: the cusp to that precision)."""
    def shortest_chord(arc: float) -> float:
        return 2.0 * r * math.sin(min(arc / (2.0 * r), math.pi / 2))

    out = [ts[0]]

    def refine(t0: float, t1: float, p0: Any, p1: Any, depth: int) -> None:
        arc = (t1 - t0) * length
        if depth >= 34 or math.dist(p0[:2], p1[:2]) >= shortest_chord(arc) * (1 - 1e-9) - 1e-12:
            out.append(t1)
            return
        tm = 0.5 * (t0 + t1)
        pm = at(tm)
        refine(t0, tm, p0, pm, depth + 1)
        refine(tm, t1, pm, p1, depth + 1)

    pts = [at(t) for t in ts]
    for k in range(len(ts) - 1):
        refine(ts[k], ts[k + 1], pts[k], pts[k + 1], 0)
    return out


