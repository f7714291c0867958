"""Angle wrapping for controllers and estimators: the modulo form, scalar and element-wise.

`wrap_angle` is the homework P controller's formula (one modulo, fast in the simulation's hot
loop); navfw.pose.wrap_angle is the exact [-pi, pi) form poses and OMPL's SO(2) bounds use.
"""

from __future__ import annotations

import math

import numpy as np


def wrap_angle(angle: float) -> float:
    """`angle` wrapped into [-pi, pi) (without this the robot loops on sharp turns)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def wrap_angles(angle: np.ndarray) -> np.ndarray:
    """`wrap_angle` element-wise (a particle filter's headings and bearings)."""
    return (angle + np.pi) % (2.0 * np.pi) - np.pi
