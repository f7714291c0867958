"""Swept masks: every cell a motion primitive's checked sub-steps may test, as one set of row
runs, so that the search checks a whole primitive with one prefix-sum test per row.

Why: the lattice's primitives for a 4 m turning radius are 2-4 m long, 40-75 sub-steps each,
10 per heading: about 440 pose tests (each a mask of ~50 row runs for the suite's car) per
expansion, 0.3-0.7 ms. The union of those masks is a few hundred row runs per primitive.

Exactness: from a node whose heading is the primitive's nominal start heading plus some delta
within HEADING_TOLERANCE, sub-step j lies at the node's pose displaced by (dx_j, dy_j) turned
by delta, which does not depend on where the node is and moves at most |(dx_j, dy_j)| x
HEADING_TOLERANCE from the nominal displacement; its cell is the node's cell plus
floor(frac + dx_j / res) within that slack, one of at most two (three at a boundary) values
per axis, and its mask is that of any heading bin within the tolerance of its heading. The swept mask is the union of those masks at every such
shift, so a primitive whose swept mask is free passes every sub-step's own test: a superset,
never a different answer. Where it is not free the search checks the sub-steps one by one (and
asks the world's exact test where a mask refuses, navfw.se2.kernel.checked_pose_free).
"""

from __future__ import annotations

import math

import numpy as np

from navfw.se2.cells import row_runs

from navfw.se2.kernel import SWEPT_HEADING_TOLERANCE as HEADING_TOLERANCE

#: Slack (cells) in the sub-steps' cell shifts for rounding, on top of the displacement's turn
#: by up to HEADING_TOLERANCE (added per sub-step).
SHIFT_SLACK = 1e-4


def _mask_images(runs: np.ndarray, mask_start: np.ndarray) -> tuple[np.ndarray, int]:
    """Each mask bin's cells as a boolean image (bins, 2R + 1, 2R + 1) centred on offset 0."""
    reach = int(np.abs(runs).max()) if len(runs) else 0
    bins = len(mask_start) - 1
    images = np.zeros((bins, 2 * reach + 1, 2 * reach + 1), dtype=bool)
    for b in range(bins):
        for dy, x0, x1 in runs[mask_start[b]:mask_start[b + 1]]:
            images[b, dy + reach, x0 + reach:x1 + reach + 1] = True
    return images, reach


def _fine_bin(theta: float, fine: int) -> int:
    """navfw.se2.kernel._fine_bin."""
    return int(math.floor(theta / (2.0 * math.pi) * fine + 0.5)) % fine


def _mask_bins_near(theta: float, mask_of_fine: np.ndarray, fine: int) -> set[int]:
    """Every mask bin of a heading within twice HEADING_TOLERANCE of `theta` (all the fine
    bins between the interval's ends)."""
    lo = _fine_bin(theta - 2.0 * HEADING_TOLERANCE, fine)
    hi = _fine_bin(theta + 2.0 * HEADING_TOLERANCE, fine)
    span = (hi - lo) % fine
    return {int(mask_of_fine[(lo + i) % fine]) for i in range(span + 1)}


def swept_masks(steer: np.ndarray, lengths: np.ndarray, headings: np.ndarray, radius: float,
                step: float, resolution: float, runs: np.ndarray, mask_start: np.ndarray,
                mask_of_fine: np.ndarray, fine: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Row runs (R, 3) of every primitive's swept mask, the primitives' start indices (P + 1,)
    and each one's largest Chebyshev norm (P,). Primitive p is steer[p] / lengths[p] (metres)
    driven from heading headings[p], sub-stepped as navfw.se2.kernel._segments_free does."""
    from navfw.se2.curves import advance
    images, reach = _mask_images(runs, mask_start)
    size = 2 * reach + 1
    # each mask at the four shifts (0 or 1 cell per axis) a sub-step's cell takes, as one image
    pairs = np.zeros((len(images), size + 1, size + 1), dtype=bool)
    for sy in (0, 1):
        for sx in (0, 1):
            pairs[:, sy:sy + size, sx:sx + size] |= images
    offsets, starts, far = [], [0], []
    for p in range(len(steer)):
        x = y = 0.0
        th = float(headings[p])
        shifts, slack, bins = [], [], []
        for k in range(steer.shape[1]):
            seg = float(lengths[p, k])
            if seg == 0.0:
                continue
            n = max(1, int(math.ceil(abs(seg) / step)))
            for j in range(1, n + 1):
                px, py, pt = advance(x, y, th, int(steer[p, k]), seg * j / n, radius)
                shifts.append((px / resolution, py / resolution))
                # the node's heading off by <= the tolerance turns the displacement with it
                slack.append(SHIFT_SLACK + math.hypot(px, py) * HEADING_TOLERANCE / resolution)
                bins.append(_mask_bins_near(pt, mask_of_fine, fine))
            x, y, th = advance(x, y, th, int(steer[p, k]), seg, radius)
        if not shifts:
            starts.append(starts[-1])
            far.append(0)
            continue
        u = np.array(shifts)
        du = np.array(slack)[:, None]
        lo = np.floor(u - du).astype(int)
        hi = np.floor(u + 1.0 + du).astype(int)
        base = lo.min(axis=0)
        extent = hi.max(axis=0) - base
        canvas = np.zeros((extent[1] + size, extent[0] + size), dtype=bool)
        for (x0, y0), (x1, y1), bin_set in zip(lo, hi, bins):
            for b in bin_set:
                if x1 == x0 + 1 and y1 == y0 + 1:       # the usual case: one pair image
                    oy, ox = y0 - base[1], x0 - base[0]
                    canvas[oy:oy + size + 1, ox:ox + size + 1] |= pairs[b]
                    continue
                for sy in range(y0, y1 + 1):
                    for sx in range(x0, x1 + 1):
                        oy, ox = sy - base[1], sx - base[0]
                        canvas[oy:oy + size, ox:ox + size] |= images[b]
        cy, cx = np.nonzero(canvas)
        cells = np.column_stack((cx + base[0] - reach, cy + base[1] - reach)).astype(np.int64)
        offsets.append(cells)
        starts.append(starts[-1] + len(cells))
        far.append(int(np.abs(cells).max()) if len(cells) else 0)
    cells = np.concatenate(offsets) if offsets else np.zeros((0, 2), dtype=np.int64)
    swept_runs, run_starts = row_runs(cells, np.asarray(starts, dtype=np.int64))
    return swept_runs, run_starts, np.asarray(far, dtype=np.int64)
