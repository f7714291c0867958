"""Reading OMPL's answers back: path states, the planner's graph, releasing what it holds."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Callable

from navfw.ompl.discovery import modules
from navfw.ompl.query import OmplQuery

if TYPE_CHECKING:
    from navfw.ompl.curve_check import CurveCheck


def path_points(path: Any, space: Any) -> list[tuple[float, float]]:
    """The states of an OMPL PathGeometric in `space` as (x, y) tuples (read through the space:
    navfw.ompl.spaces.reader says why)."""
    value = space.getValueAddressAtIndex
    out = []
    for i in range(path.getStateCount()):
        s = path.getState(i)
        out.append((float(value(s, 0)), float(value(s, 1))))
    return out


def pose_rows(path: Any, space: Any, read: Callable[[Any], tuple[float, float, float]],
              curve: "CurveCheck") -> Any:
    """(N, 3) rows [x, y, theta] along an oriented OMPL path: for each motion the sample poses
    its motion check tested (curve.poses: every cusp and junction of the curve's pieces among
    them, so consecutive rows lie on one arc or line)."""
    import numpy as np

    rows = [np.asarray([read(path.getState(0))], dtype=float)]
    for i in range(path.getStateCount() - 1):
        rows.append(curve.poses(read(path.getState(i)), read(path.getState(i + 1)))[1:])
    return _without_repeats(np.concatenate(rows).reshape(-1, 3))


def _without_repeats(rows: Any, tol: float = 1e-9) -> Any:
    """`rows` without a row that repeats its predecessor's pose to `tol` (RRT-Connect joins its
    two trees with a state repeated, or a motion ~1e-17 m long): the last row stays the path's
    last state."""
    import numpy as np

    if len(rows) < 2:
        return rows
    step = np.hypot(*np.diff(rows[:, :2], axis=0).T)
    turn = np.abs((np.diff(rows[:, 2]) + math.pi) % (2.0 * math.pi) - math.pi)
    keep = np.concatenate(([True], (step > tol) | (turn > tol)))
    if not keep[-1]:
        last = np.flatnonzero(keep)[-1]
        keep[last], keep[-1] = last == 0, True
    return rows[keep]


def planner_graph(si: Any, planner: Any,
                  read: Callable[[Any], tuple[float, float, float]] | None = None,
                  curve_step: float = 0.0) -> tuple[Any, ...]:
    """(vertices (N, 2), edges (E, 2) index pairs, each undirected edge once) of the planner's
    tree or roadmap, read from OMPL's PlannerData. With `curve_step` > 0 (Dubins / Reeds-Shepp
    spaces), also (S, 2, 2) segments tracing each edge along the curve the planner connected
    it by (the space's interpolate, pieces at most `curve_step` metres of curve long)."""
    import numpy as np

    ob, _, _ = modules()
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    n = data.numVertices()
    coords: list[float] = []
    src: list[int] = []
    dst: list[int] = []
    get_vertex, get_edges = data.getVertex, data.getEdges
    value = si.getStateSpace().getValueAddressAtIndex
    for i in range(n):
        s = get_vertex(i).getState()
        if read is None:
            coords += (value(s, 0), value(s, 1))
        else:
            coords += read(s)[:2]
        out = get_edges(i)
        if out:
            dst += out
            src += [i] * len(out)
    vertices = np.array(coords, dtype=float).reshape(-1, 2)
    if not src:
        empty = np.empty((0, 2), dtype=np.int64)
        return (vertices, empty, np.empty((0, 2, 2))) if curve_step > 0 else (vertices, empty)
    a, b = np.array(src, dtype=np.int64), np.array(dst, dtype=np.int64)
    keys = np.unique(np.minimum(a, b) * n + np.maximum(a, b))
    edges = np.stack([keys // n, keys % n], axis=1)
    if curve_step <= 0:
        return vertices, edges
    return vertices, edges, edge_curves(si.getStateSpace(), data, a, b, read, curve_step)


def edge_curves(space: Any, data: Any, src: Any, dst: Any,
                read: Callable[[Any], tuple[float, float, float]] | None, step: float) -> Any:
    """(S, 2, 2) segments along each directed edge src -> dst of PlannerData `data` (each
    undirected pair once, in the direction the planner stored it: a Dubins curve is one-way)."""
    import numpy as np

    if read is None:
        value = space.getValueAddressAtIndex
        read = lambda s: (value(s, 0), value(s, 1), 0.0)   # noqa: E731
    work = space.allocState()          # never freed: freeState on an allocState() state crashes
    seen: set[tuple[int, int]] = set()
    segments: list[Any] = []
    for i, j in zip(src.tolist(), dst.tolist()):
        key = (min(i, j), max(i, j))
        if key in seen:
            continue
        seen.add(key)
        sa, sb = data.getVertex(i).getState(), data.getVertex(j).getState()
        pieces = max(1, min(64, int(math.ceil(space.distance(sa, sb) / step))))
        points = [read(sa)[:2]]
        for k in range(1, pieces):
            space.interpolate(sa, sb, k / pieces, work)
            points.append(read(work)[:2])
        points.append(read(sb)[:2])
        p = np.asarray(points, dtype=float)
        segments.append(np.stack([p[:-1], p[1:]], axis=1))
    return np.concatenate(segments) if segments else np.empty((0, 2, 2))


def release(query: OmplQuery, planner: Any) -> None:
    """Drop what OMPL holds of this query (solutions, tree) so no C++ <-> Python reference
    cycle survives the plan; nanobind would report such objects as leaked at exit."""
    planner.clear()
    query.pdef.clearSolutionPaths()
    query.pdef.clearStartStates()
    query.pdef.clearGoal()
