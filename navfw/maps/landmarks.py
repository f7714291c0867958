"""The hw0 landmark table (UTIAS MR.CLAM Dataset 1 ground truth), shipped as package data."""

from __future__ import annotations

import functools
from importlib import resources

import numpy as np

#: The homework's task space: x in [-2, 5], y in [-6, 6] (metres).
HW0_BOUNDS = (-2.0, 5.0, -6.0, 6.0)


@functools.lru_cache(maxsize=1)
def mrclam_landmarks() -> tuple[tuple[int, ...], np.ndarray]:
    """(subject ids, (15, 2) array of x, y) of the 15 landmarks."""
    text = resources.files("navfw.maps").joinpath("data/mrclam_ds1_landmarks.csv").read_text()
    rows = [line.split(",") for line in text.splitlines() if line and not line.startswith("#")]
    ids = tuple(int(r[0]) for r in rows)
    xy = np.array([[float(r[1]), float(r[2])] for r in rows])
    xy.setflags(write=False)
    return ids, xy
