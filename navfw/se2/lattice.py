"""State-lattice motion primitives: the 16 lattice headings, primitive sets generated with the
Dubins solver (navfw.se2.lattice_gen) or loaded from / saved to JSON, and the search core's
tables built from them. The planner `lattice` (navfw.planners.lattice) registers the class.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Any, Callable

import numpy as np

from navfw import errors
from navfw.se2.planning import CollisionModel, Primitives, SearchEnds

#: The 16 lattice headings: directions of these cell vectors (and their mirror images).
_DIRECTIONS = [(1, 0), (2, 1), (1, 1), (1, 2), (0, 1), (-1, 2), (-1, 1), (-2, 1),
               (-1, 0), (-2, -1), (-1, -1), (-1, -2), (0, -1), (1, -2), (1, -1), (2, -1)]
HEADINGS = np.array([math.atan2(dy, dx) for dx, dy in _DIRECTIONS])
#: Fine heading bins mapping continuous headings onto the lattice's (0.5 degree each).
FINE_BINS = 720
#: Lattice steps of the long straight primitive generated beside the one-step straight. Why:
#: the planner keys its closed set on blocks of this many cells (planners/lattice.py), and a
#: one-step straight from a node stays in the node's block 3 times in 4, where it is pruned;
#: the long one always leaves it (straight through a narrow gap needs that).
LONG_STRAIGHT = 4


@dataclass(frozen=True)
class PrimitiveSet:
    """Primitives per lattice heading, lengths in metres (negative = reverse)."""

    turning_radius: float
    resolution: float
    headings: tuple[float, ...]
    rows: tuple[tuple[int, tuple[int, ...], tuple[float, ...]], ...]   # (heading, steer, length)

    def as_json(self) -> dict[str, Any]:
        return {"format": "navfw-lattice-primitives/1", "turning_radius": self.turning_radius,
                "resolution": self.resolution, "headings": list(self.headings),
                "primitives": [{"heading": k, "steer": list(s), "length": list(l)}
                               for k, s, l in self.rows]}


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


@lru_cache(maxsize=32)
def generate(turning_radius: float, resolution: float, reverse: bool,
             turns: int = 2, long_straight: int = LONG_STRAIGHT) -> PrimitiveSet:
    """For every heading: the straight moves to the next lattice point along it and to the
    `long_straight`-th (1 = only the next), and for each
    heading 1..`turns` bins to either side the shortest Dubins path to a lattice pose at that
    heading that turns only one way (no S-bends or loops); reverse copies when asked. Cached
    per process (a set for a 4 m radius on 0.1 m cells takes seconds to generate): every
    planner, and every bench run forked after the parent's warm-up, reuses it."""
    from navfw.se2.lattice_gen import best_turn
    reach = int(math.ceil(2.5 * turning_radius / resolution)) + 2
    rows: list[tuple[int, tuple[int, ...], tuple[float, ...]]] = []
    forward: dict[int, list[tuple[tuple[int, ...], tuple[float, ...]]]] = {}
    for k, (ax, ay) in enumerate(_DIRECTIONS):
        th = HEADINGS[k]
        step = math.hypot(ax, ay) * resolution
        prims = [((0,), (n * step,)) for n in sorted({1, max(1, long_straight)})]
        for dj in [d for t in range(1, turns + 1) for d in (t, -t)]:
            j = (k + dj) % 16
            found, steer, lengths = best_turn(th, HEADINGS[j], ax, ay, reach, resolution,
                                              turning_radius, _wrap(HEADINGS[j] - th))
            keep = [i for i in range(3) if lengths[i] > 1e-12]
            best = (0.0, tuple(int(steer[i]) for i in keep),
                    tuple(float(lengths[i]) for i in keep)) if found else None
            if best is not None:
                prims.append(best[1:])
        forward[k] = prims
        rows.extend((k, s, l) for s, l in prims)
    if reverse:
        # Reversing at heading k traces heading k+8's forward primitive with steering flipped.
        for k in range(16):
            for s, l in forward[(k + 8) % 16]:
                rows.append((k, tuple(-v for v in s), tuple(-v for v in l)))
    return PrimitiveSet(turning_radius, resolution, tuple(float(h) for h in HEADINGS), tuple(rows))


def save(primitives: PrimitiveSet, path: str) -> None:
    """Write a primitive set as JSON (temp file, then rename)."""
    folder = os.path.dirname(os.path.abspath(path))
    with tempfile.NamedTemporaryFile("w", dir=folder, delete=False, suffix=".tmp") as handle:
        json.dump(primitives.as_json(), handle, indent=1)
    os.replace(handle.name, path)


def load(path: str, turning_radius: float, resolution: float) -> PrimitiveSet:
    """A primitive set from JSON, checked: its radius no tighter than the robot's, its grid
    the planner's, steering -1/0/1, every primitive ending on a lattice pose."""
    from navfw.se2.curves import advance
    try:
        with open(path) as handle:
            data = json.load(handle)
        r, res = float(data["turning_radius"]), float(data["resolution"])
        headings = tuple(float(h) for h in data["headings"])
        rows = tuple((int(p["heading"]), tuple(int(s) for s in p["steer"]),
                      tuple(float(v) for v in p["length"])) for p in data["primitives"])
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise errors.BadInput(f"lattice primitives file {path!r}: {exc}") from None
    if headings != tuple(float(h) for h in HEADINGS):
        raise errors.BadInput(f"lattice primitives file {path!r}: headings are not navfw's 16")
    if r < turning_radius - 1e-9:
        raise errors.BadInput(f"lattice primitives file {path!r} turns at {r:g} m, tighter than "
                              f"the robot's {turning_radius:g} m")
    if abs(res - resolution) > 1e-12:
        raise errors.BadInput(f"lattice primitives file {path!r} is for {res:g} m cells, the "
                              f"planner's grid has {resolution:g} m")
    for k, steer, lengths in rows:
        if not 0 <= k < 16 or len(steer) != len(lengths) or not 1 <= len(steer) <= 5 \
                or any(s not in (-1, 0, 1) for s in steer):
            raise errors.BadInput(f"lattice primitives file {path!r}: bad primitive "
                                  f"{k, steer, lengths}")
        x, y, th = 0.0, 0.0, HEADINGS[k]
        for s, l in zip(steer, lengths):
            x, y, th = advance(x, y, th, s, l, r)
        off = max(abs(x / res - round(x / res)), abs(y / res - round(y / res)))
        if off > 1e-6 or min(abs(_wrap(th - h)) for h in HEADINGS) > 1e-6:
            raise errors.BadInput(f"lattice primitives file {path!r}: primitive {k, steer, lengths}"
                                  " does not end on a lattice pose")
    return PrimitiveSet(r, res, headings, rows)


def straight_reach(tables: Primitives) -> float:
    """The distance (m) along x or y that every start heading's longest straight primitive
    covers (0 when a heading has none): a closed-set cell no larger is always left by it."""
    straight = np.all(tables.steer == 0, axis=1) & np.all(tables.lengths[:, 1:] == 0.0, axis=1)
    heads = tables.row_headings
    cover = np.abs(tables.lengths[:, 0]) * np.maximum(np.abs(np.cos(heads)), np.abs(np.sin(heads)))
    reach = [cover[a:b][straight[a:b]].max(initial=0.0)
             for a, b in zip(tables.start[:-1], tables.start[1:])]
    return float(min(reach))


def to_tables(primitives: PrimitiveSet) -> Primitives:
    """The core's arrays: rows grouped by start heading, segments padded to 5."""
    order = sorted(range(len(primitives.rows)), key=lambda i: primitives.rows[i][0])
    steer = np.zeros((len(order), 5), dtype=np.int64)
    lengths = np.zeros((len(order), 5))
    counts = np.zeros(17, dtype=np.int64)
    for row, i in enumerate(order):
        k, s, l = primitives.rows[i]
        steer[row, :len(s)] = s
        lengths[row, :len(l)] = l
        counts[k + 1] += 1
    fine = np.arange(FINE_BINS) * 2 * math.pi / FINE_BINS
    diff = np.abs((fine[:, None] - HEADINGS[None, :] + math.pi) % (2 * math.pi) - math.pi)
    return Primitives(np.cumsum(counts), steer, lengths, diff.argmin(axis=1).astype(np.int64), 16,
                      HEADINGS.copy())


def onto_lattice(pose: tuple[float, float, float], radius: float, step: float, reverse: bool,
                 arc_free: Callable[[int, float], bool], tolerance: float
                 ) -> list[tuple[int, float, tuple[float, float, float], np.ndarray]]:
    """Full-lock arcs from `pose` that end exactly on one of the two lattice headings either
    side of its heading (forward, and reverse when allowed), each (steer, signed length m,
    end pose, dense poses at most `step` apart) that `arc_free(steer, length)` accepts; []
    when the heading is already within `tolerance` of a lattice heading. Why: primitives applied from a heading delta off
    the lattice keep every descendant delta off, where no swept mask applies (they hold within
    SWEPT_HEADING_TOLERANCE of a primitive's heading) and every one of a primitive's 40-75
    sub-steps is tested on its own: a random start heading cost the held-out lots 3-10x the
    time per expansion (docs/se2.md, *Speed*)."""
    from navfw.se2.curves import walk
    x, y, th = pose
    offsets = [_wrap(h - th) for h in HEADINGS]
    if min(abs(d) for d in offsets) <= tolerance:
        return []
    below = max((d for d in offsets if d < 0), default=None)
    above = min((d for d in offsets if d > 0), default=None)
    arcs = []
    for turn in (below, above):
        if turn is None:
            continue
        for direction in ((1.0, -1.0) if reverse else (1.0,)):
            length = direction * abs(turn) * radius
            steer = int(math.copysign(1.0, turn * direction))
            if arc_free(steer, length):
                poses = walk(x, y, th, np.array([steer], dtype=np.int64),
                             np.array([length / radius]), radius, step)
                arcs.append((steer, length, tuple(float(v) for v in poses[-1]), poses))
    return arcs


def lattice_roots(ends: SearchEnds, model: CollisionModel, radius: float, reverse: bool,
                  penalties: tuple[float, float], change_penalty: float) -> SearchEnds:
    """`ends` with every root whose heading is off the lattice replaced by the ends of its
    onto_lattice arcs (the arc appended to the root's move out of the start, at the search's
    cost of driving it); a root with no free arc is kept as it is."""
    from navfw.se2 import kernel
    from navfw.se2.endpoints import EndMove
    args = model.pose_args
    reverse_penalty, turn_penalty = penalties
    roots, root_g, root_dir, leave = [], [], [], []
    for i, root in enumerate(ends.roots):
        pose = (float(root[0]), float(root[1]), float(root[2]))

        def arc_free(steer: int, length: float, pose=pose) -> bool:
            # the sub-steps the search checks a primitive at, with its checks
            return bool(kernel._segments_free(*pose, np.array([steer], dtype=np.int64),
                                              np.array([length]), radius, model.step, *args)[0])

        arcs = onto_lattice(pose, radius, model.step, reverse, arc_free,
                            kernel.SWEPT_HEADING_TOLERANCE / 2.0)
        if not arcs:
            roots.append(pose)
            root_g.append(float(ends.root_g[i]))
            root_dir.append(int(ends.root_dir[i]))
            leave.append(ends.leave[i])
            continue
        before = ends.leave[i]
        for steer, length, end, poses in arcs:
            direction = 1 if length > 0 else -1
            cost = abs(length) * (reverse_penalty if length < 0 else 1.0) * turn_penalty
            if ends.root_dir[i] != 0 and direction != ends.root_dir[i]:
                cost += change_penalty
            dense = poses if before is None else np.concatenate((before.poses, poses[1:]))
            g = float(ends.root_g[i]) + cost
            roots.append(end)
            root_g.append(g)
            root_dir.append(direction)
            leave.append(EndMove(steer, length, end, g, dense, loose=before is None))
    return replace(ends, roots=np.array(roots, dtype=float), root_g=np.array(root_g, dtype=float),
                   root_dir=np.array(root_dir, dtype=np.int8), leave=leave)
