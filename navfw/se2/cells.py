"""Which grid cells a footprint may overlap, per heading bin: the collision masks of the SE(2)
grid planners.

Why: a rotated polygon must be checked exactly against blocked cells, without sampling its
area. For heading bin b (centre theta_b) and a robot whose reference point lies anywhere in a
cell (or within `slack` metres of it), the footprint at any heading within `heading_slack` of
theta_b overlaps only cells in the mask. The test per candidate cell is exact convex geometry:
the distance between the footprint polygon at theta_b and the cell's square grown by the
positional slack must be below the rotation allowance (bounding radius x heading slack, an
upper bound on how far any footprint point moves when the heading turns that much).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from navfw.footprint import Polygon


def _segment_distances(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances from points (..., 2) to the segments a->b (broadcast, (..., 2))."""
    ab = b - a
    denom = np.maximum(np.sum(ab * ab, axis=-1), 1e-300)
    t = np.clip(np.sum((points - a) * ab, axis=-1) / denom, 0.0, 1.0)
    closest = a + t[..., None] * ab
    return np.hypot(*(points - closest).transpose(-1, *range(points.ndim - 1)))


def polygon_square_distances(poly: np.ndarray, centers: np.ndarray, half: float) -> np.ndarray:
    """Exact distances between convex polygon `poly` (K, 2) and axis-aligned squares of
    half-side `half` centred at `centers` (N, 2); 0 where they overlap."""
    corners = np.array([[-half, -half], [half, -half], [half, half], [-half, half]])
    squares = centers[:, None, :] + corners[None, :, :]                      # (N, 4, 2)
    # Separating-axis test: polygon edge normals and the two coordinate axes.
    edges = np.roll(poly, -1, axis=0) - poly
    normals = np.column_stack((edges[:, 1], -edges[:, 0]))                    # outward (CCW)
    sq_proj = np.einsum("nkc,ac->nak", squares, normals)                       # (N, K, 4)
    poly_proj = poly @ normals.T                                               # (K_vert, K_axes)
    sep_poly = (sq_proj.min(axis=2) > poly_proj.max(axis=0)[None, :]).any(axis=1)
    sep_x = (centers[:, 0] - half > poly[:, 0].max()) | (centers[:, 0] + half < poly[:, 0].min())
    sep_y = (centers[:, 1] - half > poly[:, 1].max()) | (centers[:, 1] + half < poly[:, 1].min())
    separated = sep_poly | sep_x | sep_y
    # Separated convex sets: the distance is attained between a vertex of one and an edge of the other.
    k = len(poly)
    pa, pb = poly, np.roll(poly, -1, axis=0)
    d1 = _segment_distances(squares[:, :, None, :], pa[None, None], pb[None, None]).min(axis=(1, 2))
    sa, sb = squares, np.roll(squares, -1, axis=1)
    d2 = _segment_distances(poly[None, :, None, :], sa[:, None, :, :], sb[:, None, :, :])
    d2 = d2.reshape(len(centers), -1).min(axis=1) if k else d1
    return np.where(separated, np.minimum(d1, d2), 0.0)


@lru_cache(maxsize=16)
def polygon_masks(polygon: Polygon, resolution: float, bins: int, slack: float,
                  heading_slack: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell offsets (M, 2) int64 (dx, dy) per heading bin and the bins' start indices (bins + 1).

    Bin b covers headings b * 2pi / bins +- pi / bins; the robot's reference point may be anywhere
    in its cell and up to `slack` metres outside it; headings may be `heading_slack` beyond the
    bin's half width. Cached per process (the masks depend on nothing else, no world): the
    arrays returned are read-only.
    """
    rho = polygon.bounding_radius
    turn = math.pi / bins + heading_slack
    allowance = rho * min(turn, math.pi)
    reach = int(math.ceil((rho + allowance + slack) / resolution)) + 1
    dx, dy = np.meshgrid(np.arange(-reach, reach + 1), np.arange(-reach, reach + 1))
    offsets = np.column_stack((dx.ravel(), dy.ravel())).astype(np.int64)
    centers = offsets * resolution
    # The reference point ranges over a square of half-side res/2 + slack: equivalently the
    # obstacle cell's square grows by that much around the fixed reference point.
    half = resolution / 2.0 + resolution / 2.0 + slack
    chunks, starts = [], [0]
    for b in range(bins):
        poly = polygon.at(0.0, 0.0, b * 2.0 * math.pi / bins)
        near = polygon_square_distances(poly, centers, half) <= allowance
        chunks.append(offsets[near])
        starts.append(starts[-1] + int(near.sum()))
    offsets, starts = np.concatenate(chunks), np.asarray(starts, dtype=np.int64)
    offsets.flags.writeable = starts.flags.writeable = False
    return offsets, starts


def footprint_masks(pieces: tuple[Polygon, ...], resolution: float, bins: int, slack: float,
                    heading_slack: float) -> tuple[np.ndarray, np.ndarray]:
    """`polygon_masks` of a footprint made of convex pieces (a NonConvexPolygon's): per heading
    bin the union of the pieces' cells, so a non-convex robot is masked as itself, not its hull."""
    if len(pieces) == 1:
        return polygon_masks(pieces[0], resolution, bins, slack, heading_slack)
    masks = [polygon_masks(piece, resolution, bins, slack, heading_slack) for piece in pieces]
    chunks, starts = [], [0]
    for b in range(bins):
        cells = np.unique(np.concatenate([o[s[b]:s[b + 1]] for o, s in masks]), axis=0)
        chunks.append(cells)
        starts.append(starts[-1] + len(cells))
    offsets = np.concatenate(chunks).astype(np.int64)
    return offsets, np.asarray(starts, dtype=np.int64)


def row_runs(offsets: np.ndarray, starts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The masks as row runs: per bin, (dy, dx0, dx1) for every maximal run of consecutive
    offsets dx0..dx1 in row dy (any mask shape, convex or not), and the bins' start indices."""
    runs, run_starts = [], [0]
    for b in range(len(starts) - 1):
        cells = np.asarray(offsets[starts[b]:starts[b + 1]])
        if len(cells):
            order = np.lexsort((cells[:, 0], cells[:, 1]))
            dx, dy = cells[order, 0], cells[order, 1]
            breaks = np.flatnonzero((np.diff(dy) != 0) | (np.diff(dx) != 1)) + 1
            first = np.concatenate(([0], breaks))
            last = np.concatenate((breaks - 1, [len(dx) - 1]))
            runs.append(np.column_stack((dy[first], dx[first], dx[last])))
        run_starts.append(run_starts[-1] + (len(first) if len(cells) else 0))
    out = np.concatenate(runs).astype(np.int64) if runs else np.zeros((0, 3), dtype=np.int64)
    return np.ascontiguousarray(out), np.asarray(run_starts, dtype=np.int64)
