"""Tracking error: how far a drive strayed from the path(s) it followed."""

from __future__ import annotations

import numpy as np

from navfw.geometry import path_points


def tracking_error(trajectory: np.ndarray, paths: list[np.ndarray]) -> tuple[float, float] | None:
    """(mean, max) distance of driven positions to the nearest point of the planned path(s)."""
    traj = np.asarray(trajectory, dtype=float)
    segs = [path_points(p) for p in paths if len(p) >= 1]
    if len(traj) == 0 or not segs:
        return None
    pts = traj[:, 1:3] if traj.shape[1] >= 3 else traj
    with np.errstate(over="ignore", invalid="ignore"):   # a diverged drive: inf, written as null
        return _tracking_error(pts, segs)


def _tracking_error(pts: np.ndarray, segs: list[np.ndarray]) -> tuple[float, float]:
    best = np.full(len(pts), np.inf)
    for path in segs:
        if len(path) == 1:
            best = np.minimum(best, np.hypot(*(pts - path[0]).T))
            continue
        a, b = path[:-1], path[1:]
        ab = b - a
        denom = np.maximum(np.sum(ab * ab, axis=1), 1e-300)
        for k in range(len(a)):
            t = np.clip(((pts - a[k]) @ ab[k]) / denom[k], 0.0, 1.0)
            proj = a[k] + t[:, None] * ab[k]
            best = np.minimum(best, np.hypot(*(pts - proj).T))
    return float(np.mean(best)), float(np.max(best))
