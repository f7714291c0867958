"""Where along a Dubins / Reeds-Shepp / SE(2) motion navfw checks and reports poses.

One function decides both, so every pose a plan returns is a pose its motion check tested:
the motion's parameters t in [0, 1] at most `step` metres apart, and for Reeds-Shepp every cusp
(a direction reversal is the tip of the motion, exactly where a sampled check would miss an
obstacle). OMPL interpolates these curves by arc length, so an interval whose chord is shorter
than the shortest chord an arc of that length can have (radius r) contains a cusp; it is halved
until the cusp is bracketed to 2^-34 of the motion, and the cusp's own parameter is then solved
from that bracket (see cusp_apex). Only the cusp is added, never the bisection's intermediate
parameters: a row just before and a row just after a cusp, joined by one "step", would not be
an arc a car drives (the step reverses inside), and every measure of the path would see a
heading change over a near-zero chord there.

For the rows of a plan (`curve_radius`, Dubins and Reeds-Shepp) every junction between two of
the curve's pieces (arc to straight, left to right) is located too (split_junctions), so that
consecutive rows always lie on one arc or one straight line: the step a car drives, and what
the path's curvature measure (navfw.bench.kinematics) and the tests' feasibility checker assume.
"""

from __future__ import annotations

import math
from typing import Any, Callable


def motion_params(space: Any, read: Callable[[Any], tuple[float, float, float]], a: Any, b: Any,
                  step: float, turning_radius: float, work: Any, curve_radius: float = 0.0,
                  poses: dict[float, tuple[float, float, float]] | None = None) -> list[float]:
    """The parameters t (0 first, 1 last) of the poses to check / report on the motion a -> b:
    cusps split when `turning_radius` > 0 (Reeds-Shepp); with `curve_radius` > 0 (the radius
    of a Dubins / Reeds-Shepp curve's arcs), also where the curve switches pieces (a plan's rows).

    Each parameter's pose is interpolated once (OMPL recomputes the whole curve per call) and
    kept in `poses` (t -> (x, y, theta)) when given, for the motion check to reuse."""
    seen: dict[float, tuple[float, float, float]] = {} if poses is None else poses

    def at(t: float) -> tuple[float, float, float]:
        pose = seen.get(t)
        if pose is None:
            space.interpolate(a, b, t, work)
            pose = seen[t] = read(work)
        return pose

    length = space.distance(a, b)   # >= the xy distance in SE(2), the arc length on curves
    ts = segment_params(at, step, max(1, int(math.ceil(length / step))))
    if turning_radius > 0.0:
        ts = split_cusps(at, ts, length, turning_radius)
    if curve_radius > 0.0:
        ts = split_junctions(at, ts, length, curve_radius)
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
    """`ts` with the parameter of every cusp inside one of its intervals added (an interval
    holds a cusp when its chord is shorter than any cusp-free motion of that arc length could
    make it)."""
    def shortest_chord(arc: float) -> float:
        return 2.0 * r * math.sin(min(arc / (2.0 * r), math.pi / 2))

    def has_cusp(t0: float, t1: float, p0: Any, p1: Any) -> bool:
        arc = (t1 - t0) * length
        return math.dist(p0[:2], p1[:2]) < shortest_chord(arc) * (1 - 1e-9) - 1e-12

    def cusps(t0: float, t1: float, p0: Any, p1: Any, depth: int) -> list[float]:
        if not has_cusp(t0, t1, p0, p1):
            return []
        if depth >= 34:
            return [cusp_apex(at, t0, t1, p0, p1, length)]
        tm = 0.5 * (t0 + t1)
        pm = at(tm)
        # neither half shows it: the cusp is at the halving point (to 1e-12 m)
        return cusps(t0, tm, p0, pm, depth + 1) + cusps(tm, t1, pm, p1, depth + 1) or [tm]

    pts = [at(t) for t in ts]
    maybe = _maybe_cusps(ts, pts, length, r)
    out = [ts[0]]
    for k in range(len(ts) - 1):
        if maybe[k]:
            out += [t for t in cusps(ts[k], ts[k + 1], pts[k], pts[k + 1], 0) if ts[k] < t < ts[k + 1]]
        out.append(ts[k + 1])
    return out


def _maybe_cusps(ts: list[float], pts: list[Any], length: float, r: float) -> Any:
    """Per interval, False where has_cusp is surely False (its chord is longer than the cusp
    bound by a margin far above rounding), so only the others are tested one by one: the same
    parameters as testing every interval, in a fraction of the time (numpy over the intervals)."""
    import numpy as np

    t = np.asarray(ts)
    p = np.asarray(pts)
    arc = np.diff(t) * length
    chord = np.hypot(p[1:, 0] - p[:-1, 0], p[1:, 1] - p[:-1, 1])
    bound = 2.0 * r * np.sin(np.minimum(arc / (2.0 * r), math.pi / 2))
    return ~(chord >= bound * (1 - 1e-9) - 1e-12 + 1e-11 * (1.0 + bound))


def cusp_apex(at: Callable[[float], tuple[float, float, float]], t0: float, t1: float,
              p0: Any, p1: Any, length: float) -> float:
    """The parameter of the cusp inside a tiny bracket [t0, t1] of a motion of arc length `length`.

    Over the bracket (~1e-10 m) the pose moves in a straight line at speed `length` along the
    heading, out and back: its offset f(t) along the heading at t0 grows as length * (t - t0) up
    to the cusp t_c and then shrinks, so f(t1) = +-length * (2 t_c - t0 - t1). Of the two
    solutions the cusp is the one farther out (|f| is largest at the apex)."""
    ux, uy = math.cos(p0[2]), math.sin(p0[2])

    def offset(p: Any) -> float:
        return (p[0] - p0[0]) * ux + (p[1] - p0[1]) * uy

    half = offset(p1) / (2.0 * length)
    mid = 0.5 * (t0 + t1)
    candidates = [min(max(mid + half, t0), t1), min(max(mid - half, t0), t1)]
    return max(candidates, key=lambda t: abs(offset(at(t))))


def off_arc(p0: Any, p1: Any) -> float:
    """How far (radians) pose p1 is from the arc or line leaving p0 tangentially through p1's
    position: the chord's bearing against theta0 + dtheta / 2, forwards or reversing (0 when
    the poses share a place)."""
    chord = math.dist(p0[:2], p1[:2])
    if chord < 1e-12:
        return 0.0
    dth = _wrap(p1[2] - p0[2])
    ahead = abs(_wrap(math.atan2(p1[1] - p0[1], p1[0] - p0[0]) - p0[2] - dth / 2.0))
    return min(ahead, math.pi - ahead)


def split_junctions(at: Callable[[float], tuple[float, float, float]], ts: list[float],
                    length: float, r: float) -> list[float]:
    """`ts` with a parameter added at every junction of two curve pieces inside an interval.

    An interval holds a junction when its end pose is off the arc from its start pose (by more
    than 1e-7 rad, plus the rounding of a tiny chord), or when that arc is neither a line nor of
    the curves' radius r (a symmetric left-straight-left has the right bearing); it is halved until the junction is
    bracketed to 1e-9 m of the motion's length, and the bracket's middle is the junction: the
    steps either side then stay within ~1e-9 rad of one arc or line."""
    def bent(p0: Any, p1: Any) -> bool:
        chord = math.dist(p0[:2], p1[:2])
        if chord < 1e-12:
            return False
        rounding = 1e-13 / chord
        if off_arc(p0, p1) > 1e-7 + rounding:
            return True
        dth = abs(_wrap(p1[2] - p0[2]))              # one piece: a line (dth 0) or an arc of r
        return dth > 1e-9 + rounding and abs(2.0 * r * math.sin(dth / 2.0) / chord - 1.0) > 1e-7 + rounding

    def junctions(t0: float, t1: float, p0: Any, p1: Any, depth: int) -> list[float]:
        if not bent(p0, p1):
            return []
        tm = 0.5 * (t0 + t1)
        if depth >= 60 or (t1 - t0) * length <= 1e-9:
            return [tm]
        pm = at(tm)
        return junctions(t0, tm, p0, pm, depth + 1) + junctions(tm, t1, pm, p1, depth + 1) or [tm]

    for _ in range(4):     # a junction at a halving point hides from both halves: look again
        pts = [at(t) for t in ts]
        maybe = _maybe_bent(pts, r)
        out = [ts[0]]
        for k in range(len(ts) - 1):
            if maybe[k]:
                out += junctions(ts[k], ts[k + 1], pts[k], pts[k + 1], 0)
            out.append(ts[k + 1])
        if len(out) == len(ts):
            return out
        ts = out
    return ts


def _maybe_bent(pts: list[Any], r: float) -> Any:
    """Per interval of consecutive poses, False where split_junctions' `bent` is surely False
    (every test below half its threshold, far above rounding), so only the others are tested
    one by one: the same junctions as testing every interval (numpy over the intervals)."""
    import numpy as np

    p = np.asarray(pts)
    dx, dy = p[1:, 0] - p[:-1, 0], p[1:, 1] - p[:-1, 1]
    chord = np.hypot(dx, dy)
    dth = np.mod(p[1:, 2] - p[:-1, 2] + math.pi, 2.0 * math.pi) - math.pi
    ahead = np.abs(np.mod(np.arctan2(dy, dx) - p[:-1, 2] - dth / 2.0 + math.pi, 2.0 * math.pi)
                   - math.pi)
    off = np.minimum(ahead, math.pi - ahead)
    with np.errstate(divide="ignore", invalid="ignore"):
        radius_off = np.abs(2.0 * r * np.sin(np.abs(dth) / 2.0) / chord - 1.0)
    straight_or_arc = (np.abs(dth) <= 0.5e-9) | (radius_off <= 0.5e-7)
    clear = (chord < 1e-12) | ((off <= 0.5e-7) & straight_or_arc)
    return ~clear


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi
