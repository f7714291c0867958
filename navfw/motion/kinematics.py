"""What every robot model shares: the acceleration/speed limit rule and exact arc integration.

Scalar versions serve `Robot.step` (the simulation's hot loop, plain floats are fastest there);
the array versions serve `Robot.step_batch` (particle filters) and compute the same formulas
element-wise, so a batch step is the scalar step applied to each particle.
"""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi
#: Below this |w*dt/2| the chord factor sin(s)/s uses its Taylor series (no 0/0).
_SMALL_ARC = 1e-4


def limit(target: float, previous: float, rate: float, dt: float, cap: float | None) -> float:
    """The homework's rule: change at most rate*dt per step towards `target`, then cap |value|."""
    if (target - previous) / dt > rate:
        target = previous + rate * dt
    elif (target - previous) / dt < -rate:
        target = previous - rate * dt
    if cap is not None:
        target = max(-cap, min(cap, target))
    return target


def limit_array(target: np.ndarray | float, previous: np.ndarray, rate: float, dt: float,
                cap: float | None) -> np.ndarray:
    """`limit` element-wise."""
    step = rate * dt
    out = np.where((target - previous) / dt > rate, previous + step,
                   np.where((target - previous) / dt < -rate, previous - step, target))
    if cap is not None:
        out = np.clip(out, -cap, cap)
    return out


def wrap(angle: float) -> float:
    """`angle` wrapped into [-pi, pi)."""
    return (angle + math.pi) % TWO_PI - math.pi


def arc_step(x: float, y: float, theta: float, v: float, w: float,
             dt: float) -> tuple[float, float, float]:
    """The pose after moving at constant (v, w) for dt: exactly on the circular arc.

    The chord has length v*dt*sin(s)/s with s = w*dt/2 and points along theta + s, which is the
    closed-form arc and tends to the straight line as w -> 0 without a special case.
    """
    s = 0.5 * w * dt
    chord = v * dt * (math.sin(s) / s if abs(s) > _SMALL_ARC else 1.0 - s * s / 6.0)
    heading = theta + s
    return (x + chord * math.cos(heading), y + chord * math.sin(heading),
            (theta + 2.0 * s + math.pi) % TWO_PI - math.pi)


def arc_step_array(x: np.ndarray, y: np.ndarray, theta: np.ndarray, v: np.ndarray,
                   w: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`arc_step` element-wise."""
    s = 0.5 * np.asarray(w, dtype=float) * dt
    small = np.abs(s) <= _SMALL_ARC
    safe = np.where(small, 1.0, s)
    factor = np.where(small, 1.0 - s * s / 6.0, np.sin(safe) / safe)
    chord = v * dt * factor
    heading = theta + s
    return (x + chord * np.cos(heading), y + chord * np.sin(heading),
            (theta + 2.0 * s + math.pi) % TWO_PI - math.pi)
