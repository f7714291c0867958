"""Figures in the homework's style: grid, expanded nodes, path, start/goal, robot trajectory.

A plot frames the run (navfw.viz.framing) unless asked for the whole world, and draws its
layers bottom to top: the map, the search (a translucent raster of expanded cells, the tree),
the plan and its heading marks, the drive's heading arrows, the driven trajectory, start and
goal. Every layer drawn has a legend entry. Figures are drawn on an Agg canvas without pyplot,
one collection per layer. matplotlib is imported here only, and only when a figure is drawn.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from navfw.types import Plan, WorldDrawing
from navfw.viz.arrows import arrow_segments, draw_arrows  # noqa: F401  (public here too)
from navfw.viz.framing import Limits, frame, run_points

FREE_COLOUR = "#cfe3f7"
OBSTACLE_COLOUR = "#8b5a2b"
PATH_COLOUR = "#7b2cbf"
TRAJ_COLOUR = "#d62828"
ARROW_COLOUR = "#2a9d43"
ESTIMATE_COLOUR = "#1d3557"
PARTICLE_LATE_COLOUR = "#00a6d6"     # the last particle snapshot's (the first: ESTIMATE_COLOUR)
EXPANDED_COLOUR = "#ffcc00"          # yellow: far from the obstacles' brown, translucent over the map
TREE_COLOUR = "#6c6c6c"
REPLAN_COLOUR = "#f77f00"
START_COLOUR = "#1b9e3e"
#: How strongly the world outside the framed run is faded (white at this opacity over it).
FADE_ALPHA = 0.5


def new_figure(figsize: tuple[float, float], dpi: float = 100) -> Any:
    """A Figure on its own Agg canvas: no pyplot (its state machine and backend switching cost
    import time, and a figure it does not know needs no closing)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def draw_world(ax: Any, drawing: WorldDrawing, *, footprint: float = 0.0,
               limits: Limits | None = None, expanded: np.ndarray | None = None) -> bool:
    """Grid cells (obstacles and free, terrain), true shapes and landmarks, each with a legend
    entry. The cells are one RGBA image composed here: with `limits` only the cells inside them
    (a zoomed view stays sharp) and, for a zoomed view, the world faded away from the run; with
    `expanded` points on the grid's cells, those cells tinted translucent yellow. Returns whether
    `expanded` was drawn (points off the grid are left to draw_plan)."""
    from matplotlib.collections import LineCollection, PolyCollection

    grid = drawing.grid
    drew_expanded = False
    if grid is not None:
        drew_expanded = _draw_cells(ax, drawing, limits, expanded)
    grown_label: str | None = "obstacles grown by the robot's (bounding) radius"
    shapes = [s for s in drawing.shapes if s["shape"] != "outline"]
    for shape in drawing.shapes:
        if shape["shape"] == "outline":          # a non-convex obstacle (holes included)
            grown_label = draw_outline(ax, shape, footprint, grown_label)
    if drawing.shapes:
        ax.plot([], [], "s", color=OBSTACLE_COLOUR, markeredgecolor="black", markersize=7,
                label="obstacles (true shapes)")      # legend only: one entry for every shape
    if shapes:
        outlines = [_shape_outline(shape) for shape in shapes]
        ax.add_collection(PolyCollection(outlines, facecolors=OBSTACLE_COLOUR, edgecolors="black",
                                         linewidths=0.6, zorder=1))
        grown = []
        for shape, ring in zip(shapes, outlines):
            grow = footprint + float(shape.get("clearance", 0.0))
            if grow > 0 and shape["shape"] == "circle":
                grown.append(_circle(shape["center"], shape["radius"] + grow))
            elif grow > 0:
                grown.append(grown_outline(np.asarray(shape["points"], dtype=float), grow))
        if grown:   # one legend entry for all the dashed outlines
            ax.add_collection(LineCollection([np.vstack([g, g[:1]]) for g in grown],
                                             linestyles="--", colors=OBSTACLE_COLOUR, linewidths=0.6,
                                             zorder=1, label=grown_label))
    if len(drawing.landmarks):
        ax.plot(drawing.landmarks[:, 0], drawing.landmarks[:, 1], "o", color="black", markersize=4,
                label="landmarks (truth)", zorder=6.8, linestyle="none")
    return drew_expanded


#: A faded (zoomed) map image is upsampled to about this many pixels a side (a smooth fade).
FADE_PIXELS = 160


def _draw_cells(ax: Any, drawing: WorldDrawing, limits: Limits | None,
                expanded: np.ndarray | None) -> bool:
    """The map's cells as one image: free/blocked colours, terrain greys, expanded cells and
    the fade, blended here in numpy so that savefig resamples one image, not four."""
    grid = drawing.grid
    zoomed = limits is not None and limits.zoomed
    blocked, (x0, y0), res = _cells_in(grid, grid.blocked, limits if zoomed else None)
    shown, k = reduce_any(blocked)      # big maps: one pixel per k x k cells
    # Colours looked up as bytes: matplotlib then only resamples an RGBA image
    # (no float conversion and colour mapping of every pixel in each of savefig's draws).
    colours = np.array([_rgba8(FREE_COLOUR), _rgba8(OBSTACLE_COLOUR)], dtype=np.uint8)
    rgb = colours[shown.view(np.uint8)][..., :3].astype(np.float32)
    if shown.any():
        inflated = len(drawing.landmarks) and not drawing.shapes
        what = ("blocked cells (the landmarks inflated)" if inflated
                else "blocked cells (what the planner avoids)")
        ax.plot([], [], "s", color=OBSTACLE_COLOUR, markersize=7, label=what)   # legend only
    if grid.cost is not None and np.any(grid.cost != 1.0):
        rgb = _blend_terrain(ax, grid, rgb, limits if zoomed else None, k)
    drew = False
    if expanded is not None and len(expanded):
        mask = _expanded_mask(grid, expanded, blocked.shape, (x0, y0))
        if mask is not None:
            mask, _ = reduce_any(mask) if k > 1 else (mask, 1)
            mask = mask[:rgb.shape[0], :rgb.shape[1]]
            rgb[mask] += EXPANDED_ALPHA * (np.array(_rgba8(EXPANDED_COLOUR)[:3], np.float32) - rgb[mask])
            ax.plot([], [], "s", color=EXPANDED_COLOUR, alpha=EXPANDED_ALPHA, markersize=7,
                    label=f"expanded cells ({len(expanded)})")
            drew = True
    step = k * res
    extent = (x0, x0 + rgb.shape[1] * step, y0, y0 + rgb.shape[0] * step)
    if zoomed and limits.focus is not None:
        u = max(1, min(16, FADE_PIXELS // max(rgb.shape[:2])))
        if u > 1:
            rgb = np.repeat(np.repeat(rgb, u, axis=0), u, axis=1)
        rgb = _faded(rgb, extent, limits)
    ax.imshow(np.rint(rgb).astype(np.uint8), origin="lower", extent=extent, interpolation="nearest",
              zorder=0, aspect="auto")
    return drew


def _expanded_mask(grid: Any, points: np.ndarray, shape: tuple[int, int],
                   corner: tuple[float, float]) -> np.ndarray | None:
    """Which cells of the (cropped) block of `shape` at `corner` the expanded `points` are
    centres of; None when they are not on the grid's cells (another resolution)."""
    res = float(grid.resolution)
    f = (points - (grid.xmin, grid.ymin)) / res - 0.5
    i = np.rint(f)
    ny, nx = grid.blocked.shape
    # Centres are stored as float32: allow a thousandth of a cell.
    if np.abs(f - i).max() > 1e-3 or i.min() < 0 or i[:, 0].max() >= nx or i[:, 1].max() >= ny:
        return None
    ix = i[:, 0].astype(np.int64) - int(round((corner[0] - grid.xmin) / res))
    iy = i[:, 1].astype(np.int64) - int(round((corner[1] - grid.ymin) / res))
    inside = (ix >= 0) & (iy >= 0) & (ix < shape[1]) & (iy < shape[0])
    mask = np.zeros(shape, dtype=bool)
    mask[iy[inside], ix[inside]] = True
    return mask


def _blend_terrain(ax: Any, grid: Any, rgb: np.ndarray, limits: Limits | None, k: int) -> np.ndarray:
    """Terrain cost as greys (not brown: that is the obstacle colour) at 70 % over the free
    cells, and a colour bar for plot_run to place below the map."""
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import ListedColormap, Normalize

    cost, _, _ = _cells_in(grid, grid.cost, limits)
    blocked, _, _ = _cells_in(grid, grid.blocked, limits)
    if k > 1:
        ny, nx = rgb.shape[:2]
        padded = np.ones((ny * k, nx * k), dtype=np.float32)
        padded[:cost.shape[0], :cost.shape[1]] = cost
        cost = padded.reshape(ny, k, nx, k).max(axis=(1, 3))
        pb = np.zeros((ny * k, nx * k), dtype=bool)
        pb[:blocked.shape[0], :blocked.shape[1]] = blocked
        blocked = pb.reshape(ny, k, nx, k).any(axis=(1, 3))
    greys = ListedColormap(colormaps["Greys"](np.linspace(0.2, 0.75, 256)))   # 1 = lightest
    norm = Normalize(1.0, max(float(grid.cost.max()), 1.0 + 1e-9))
    where = (cost != 1.0) & ~blocked
    tone = greys(norm(cost[where]))[:, :3] * 255.0
    rgb[where] += 0.7 * (tone.astype(np.float32) - rgb[where])
    ax._navfw_colour_bar = ScalarMappable(norm=norm, cmap=greys)   # placed by plot_run
    return rgb


def _faded(rgb: np.ndarray, extent: tuple[float, float, float, float], limits: Limits) -> np.ndarray:
    """`rgb` whitened away from the framed run: clear up to 4 % of the view beyond the run's
    box, then fading to FADE_ALPHA white over the next 16 %."""
    ny, nx = rgb.shape[:2]
    fx0, fx1, fy0, fy1 = limits.focus
    xs = extent[0] + (np.arange(nx) + 0.5) * (extent[1] - extent[0]) / nx
    ys = extent[2] + (np.arange(ny) + 0.5) * (extent[3] - extent[2]) / ny
    dx = np.maximum(np.maximum(fx0 - xs, xs - fx1), 0.0)
    dy = np.maximum(np.maximum(fy0 - ys, ys - fy1), 0.0)
    span = limits.span
    alpha = np.clip((np.hypot(dx[None, :], dy[:, None]) - 0.04 * span) / (0.16 * span), 0.0, 1.0)
    alpha = (FADE_ALPHA * alpha).astype(np.float32)[..., None]
    return rgb + alpha * (255.0 - rgb)


def _cells_in(grid: Any, cells: np.ndarray, limits: Limits | None) -> tuple[np.ndarray, tuple[float, float], float]:
    """The block of `cells` (a grid-shaped array) inside `limits` (with a cell to spare), and
    the world coordinates of its lower-left corner."""
    res = float(grid.resolution)
    ny, nx = cells.shape[:2]
    if limits is None:
        return cells, (float(grid.xmin), float(grid.ymin)), res
    i0 = max(0, int(math.floor((limits.xmin - grid.xmin) / res)) - 1)
    i1 = min(nx, int(math.ceil((limits.xmax - grid.xmin) / res)) + 1)
    j0 = max(0, int(math.floor((limits.ymin - grid.ymin) / res)) - 1)
    j1 = min(ny, int(math.ceil((limits.ymax - grid.ymin) / res)) + 1)
    if i1 <= i0 or j1 <= j0:
        return cells[:1, :1], (float(grid.xmin), float(grid.ymin)), res
    return cells[j0:j1, i0:i1], (float(grid.xmin) + i0 * res, float(grid.ymin) + j0 * res), res


def _shape_outline(shape: dict[str, Any]) -> np.ndarray:
    """A scene shape as a polygon (a circle as a 64-gon)."""
    if shape["shape"] == "circle":
        return _circle(shape["center"], shape["radius"])
    return np.asarray(shape["points"], dtype=float)


def _circle(center: Any, radius: float, n: int = 64) -> np.ndarray:
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.column_stack([center[0] + radius * np.cos(a), center[1] + radius * np.sin(a)])


def draw_outline(ax: Any, shape: dict[str, Any], footprint: float, grown_label: str | None) -> str | None:
    """A polygon with holes ({"rings": [outer, hole, ...]}), and its dashed outline grown by the
    clearance plus the footprint (a level line of the distance to it); the legend label left."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    rings = [np.asarray(r, dtype=float) for r in shape["rings"]]
    vertices = np.concatenate([np.vstack((r, r[:1])) for r in rings])
    codes = np.concatenate([[Path.MOVETO] + [Path.LINETO] * (len(r) - 1) + [Path.CLOSEPOLY]
                            for r in rings])
    ax.add_patch(PathPatch(Path(vertices, codes), facecolor=OBSTACLE_COLOUR, edgecolor="black",
                           linewidth=0.6, zorder=1))
    grow = footprint + float(shape.get("clearance", 0.0))
    if grow <= 0:
        return grown_label
    lo, hi = rings[0].min(axis=0) - 1.5 * grow, rings[0].max(axis=0) + 1.5 * grow
    step = max(float((hi - lo).max()) / 400.0, grow / 8.0)
    xs, ys = np.arange(lo[0], hi[0] + step, step), np.arange(lo[1], hi[1] + step, step)
    gx, gy = np.meshgrid(xs, ys)
    distance = _ring_distance(np.column_stack((gx.ravel(), gy.ravel())), rings).reshape(gx.shape)
    ax.contour(gx, gy, distance, levels=[grow], colors=[OBSTACLE_COLOUR], linewidths=0.6,
               linestyles="--", zorder=1)
    if grown_label:                      # contour sets carry no legend label: a stand-in line
        ax.plot([], [], "--", color=OBSTACLE_COLOUR, linewidth=0.6, label=grown_label)
    return None


def _ring_distance(points: np.ndarray, rings: list[np.ndarray]) -> np.ndarray:
    """Distance from each point to the region bounded by the rings (0 inside, even-odd)."""
    a = np.concatenate(rings)
    b = np.concatenate([np.roll(r, -1, axis=0) for r in rings])
    best = np.full(len(points), np.inf)
    inside = np.zeros(len(points), dtype=bool)
    for k in range(0, len(a), 64):
        sa, sb = a[k:k + 64], b[k:k + 64]
        ab = sb - sa
        ap = points[:, None, :] - sa[None]
        t = np.clip(np.sum(ap * ab, axis=2) / np.maximum(np.sum(ab * ab, axis=1), 1e-300), 0, 1)
        best = np.minimum(best, np.hypot(*(ap - t[..., None] * ab).transpose(2, 0, 1)).min(axis=1))
        y = points[:, 1:2]
        cross = (sa[None, :, 1] > y) != (sb[None, :, 1] > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = sa[None, :, 0] + (y - sa[None, :, 1]) * ab[None, :, 0] / ab[None, :, 1]
        inside ^= (np.count_nonzero(cross & (x > points[:, :1]), axis=1) % 2).astype(bool)
    return np.where(inside, 0.0, best)


def grown_outline(points: np.ndarray, grow: float, arc_points: int = 8) -> np.ndarray:
    """Outline of a convex CCW polygon grown by a disc of `grow`: offset edges, rounded corners."""
    n = len(points)
    out = []
    for i in range(n):
        prev_e = points[i] - points[i - 1]
        next_e = points[(i + 1) % n] - points[i]
        a0 = np.arctan2(-prev_e[0], prev_e[1])      # outward normal of the incoming edge
        a1 = np.arctan2(-next_e[0], next_e[1])      # outward normal of the outgoing edge
        a1 = a0 + (a1 - a0) % (2 * np.pi)
        for a in np.linspace(a0, a1, arc_points):
            out.append(points[i] + grow * np.array([np.cos(a), np.sin(a)]))
    return np.array(out)


def draw_plan(ax: Any, plan: Plan, *, label: str | None = "planned path", colour: str = PATH_COLOUR,
              show_search: bool = True, grid: Any = None, zorder: float = 4.0,
              show_expanded: bool = True) -> None:
    """The search (expanded cells as a translucent raster, or the tree/roadmap), then the path.
    With the world's `grid` (the map draw_world drew), the expanded cells land on its pixels."""
    from matplotlib.collections import LineCollection

    d = plan.drawing
    if show_search and len(d.edges):
        states = len(d.vertices) if len(d.vertices) else len(d.edges)
        what = "states" if len(d.vertices) else "edges"
        ax.add_collection(LineCollection(d.edges, colors=TREE_COLOUR, linewidths=0.45, alpha=0.6, zorder=2,
                                         label=f"search tree / roadmap ({states} {what})"))
    if show_search and show_expanded and len(d.expanded):
        on_grid = _grid_lattice(d.expanded, grid) is not None
        label_e = f"expanded {'cells' if on_grid else 'nodes'} ({len(d.expanded)})"
        if on_grid or len(d.expanded) > RASTER_ABOVE:
            draw_expanded_raster(ax, d.expanded, label=label_e, grid=grid)
        else:   # points off any grid (few): small translucent marks
            ax.plot(d.expanded[:, 0], d.expanded[:, 1], ".", color=EXPANDED_COLOUR, markersize=3,
                    alpha=0.7, label=label_e, zorder=3, linestyle="none")
    if len(plan.path):   # waypoints marked where they are few enough to be told apart
        style = ".-" if len(plan.path) <= 80 else "-"
        ax.plot(plan.path[:, 0], plan.path[:, 1], style, color=colour, linewidth=1.6, markersize=3.5,
                label=label, zorder=zorder)


#: A replanned path's band: this wide (points) under the driven trajectory's line, which drives
#: along it (a path as thin as the trajectory would vanish under it).
REPLAN_WIDTH = 5.0


def draw_replan(ax: Any, plan: Plan, *, label: str | None) -> None:
    """A replanned path as a wide translucent band with its waypoints, under the trajectory
    (zorder 6) that follows it, so both stay visible where they coincide."""
    if not len(plan.path):
        return
    ax.plot(plan.path[:, 0], plan.path[:, 1], "-", color=REPLAN_COLOUR, linewidth=REPLAN_WIDTH,
            alpha=0.55, solid_capstyle="round", zorder=4.2, label=label)


#: Heading arrows along a drive: about one per this share of the view's larger side driven.
ARROW_EVERY = 0.05
ARROW_LENGTH = 0.03


def draw_trajectory(ax: Any, trajectory: np.ndarray, *, arrows: int = 40,
                    jumps: tuple[float, ...] = (), span: float | None = None) -> None:
    """The driven trajectory (above the plan), with heading arrows spread along it.

    `jumps` are times at which the robot was displaced (perturbations): the line breaks there
    and a dotted line shows the displacement. `span` is the view's larger side (sizes arrows)."""
    from navfw.viz.poses import sample_poses

    if len(trajectory) < 2:
        return
    # A displacement is recorded as a second sample at the same time: cut before it.
    cuts = [int(np.searchsorted(trajectory[:, 0], t, side="right")) - 1 for t in jumps]
    pieces = np.split(trajectory, [c for c in cuts if 0 < c < len(trajectory)])
    for k, piece in enumerate(pieces):
        ax.plot(piece[:, 1], piece[:, 2], "-", color=TRAJ_COLOUR, linewidth=1.3,
                label="robot trajectory" if k == 0 else None, zorder=6)
        if k:
            before = pieces[k - 1][-1]
            ax.plot([before[1], piece[0, 1]], [before[2], piece[0, 2]], ":", color=TRAJ_COLOUR,
                    linewidth=1.0, label="perturbation" if k == 1 else None, zorder=6)
    if span is None:
        span = max(np.ptp(trajectory[:, 1]), np.ptp(trajectory[:, 2]), 0.2)
    driven = float(np.hypot(*np.diff(trajectory[:, 1:3], axis=0).T).sum())
    if not driven < 1e12:                  # a diverged drive spans ~1e308 m: no arrows to see
        return
    count = int(min(arrows, max(2, round(driven / (ARROW_EVERY * span)))))
    draw_arrows(ax, sample_poses(trajectory[:, 1:4], count), length=ARROW_LENGTH * span,
                colour=ARROW_COLOUR, label="heading along the drive", zorder=5.5)


def draw_estimates(ax: Any, estimates: np.ndarray | None, snapshots: Any = ()) -> None:
    """The estimated trajectory (dashed) and the estimator's snapshots (particle clouds),
    coloured from early (dark) to late (light)."""
    if estimates is not None and len(estimates) > 1:
        ax.plot(estimates[:, 1], estimates[:, 2], "--", color=ESTIMATE_COLOUR, linewidth=1.0,
                label="estimated trajectory", zorder=6.2)
    snapshots = [(t, np.asarray(pts)) for t, pts in snapshots if len(pts)]
    if not snapshots:
        return
    last = max(t for t, _ in snapshots) or 1.0
    for k, (t, pts) in enumerate(snapshots):
        ax.scatter(pts[:, 0], pts[:, 1], s=PARTICLE_SIZE, color=particle_colour(t / last),
                   alpha=PARTICLE_ALPHA, linewidths=0, zorder=6.3,
                   label=(f"particles ({len(snapshots)} snapshots of {len(pts)}; "
                          "navy early, cyan late)") if k == 0 else None)


#: Particle marks: area in points^2 and opacity (a cloud of 3 pt^2 dots at 50 % was invisible
#: on the 0.1 m cells; these stay see-through where a cloud is dense).
PARTICLE_SIZE = 9.0
PARTICLE_ALPHA = 0.6


def particle_colour(share: float) -> tuple[float, float, float]:
    """A particle snapshot's colour at `share` (0 early .. 1 late) of the drive: navy (the
    estimate's colour) to cyan, a hue no other layer uses and darker than the free cells."""
    from matplotlib.colors import to_rgb

    share = min(max(share, 0.0), 1.0)
    early, late = np.array(to_rgb(ESTIMATE_COLOUR)), np.array(to_rgb(PARTICLE_LATE_COLOUR))
    return tuple(float(c) for c in early + share * (late - early))


#: Above this many expanded nodes off the map's cells (an SE(2) search's poses) they are binned
#: into one translucent raster instead of drawn as markers: 5,155 Hybrid-A* markers on the
#: U-turn scene piled into an opaque yellow blob over the lane (and a million took 6.7 s and
#: 1 GB to draw). Expanded grid cells are always a raster.
RASTER_ABOVE = 500


#: Rasters wider or taller than this are reduced (a run figure is about 1000 pixels wide at 130 dpi).
RASTER_PIXELS = 1000


def reduce_any(mask: np.ndarray, limit: int = RASTER_PIXELS) -> tuple[np.ndarray, int]:
    """`mask` reduced to at most `limit` pixels a side: a pixel is set when any of its k x k
    cells is (so thin walls stay visible), padded at the top/right; returns (mask, k)."""
    k = reduction(mask.shape, limit)
    if k == 1:
        return mask, 1
    ny, nx = -(-mask.shape[0] // k), -(-mask.shape[1] // k)
    if mask.shape != (ny * k, nx * k):
        padded = np.zeros((ny * k, nx * k), dtype=bool)
        padded[:mask.shape[0], :mask.shape[1]] = mask
        mask = padded
    # Rows first (k whole rows OR-ed, contiguous), then columns of the k-times smaller result:
    # 4x faster than one any() over both block axes.
    return mask.reshape(ny, k, nx * k).any(axis=1).reshape(ny, nx, k).any(axis=2), k


def reduction(shape: tuple[int, ...], limit: int = RASTER_PIXELS) -> int:
    """k of `reduce_any`: cells per pixel side so that a raster of `shape` fits `limit` pixels."""
    return max(1, -(-max(shape) // limit))


#: The expanded-cells raster: EXPANDED_COLOUR at this opacity over the map (never hides it).
EXPANDED_ALPHA = 0.4


def draw_expanded_raster(ax: Any, points: np.ndarray, *, label: str, grid: Any = None) -> None:
    """Expanded cell centres (on a regular grid) as a translucent raster, one pixel per cell
    (per k x k cells on big maps). Cells of `grid` (the drawn map) land on the map's own
    pixels; other points find their lattice from their coordinates."""
    lattice = _grid_lattice(points, grid)
    if lattice is None:
        xs, ys = np.unique(points[:, 0]), np.unique(points[:, 1])
        steps = np.concatenate((np.diff(xs), np.diff(ys)))
        step = float(steps.min()) if len(steps) else 1.0
        # Off-lattice points (an SE(2) search's continuous poses) have no cell: bin them at the
        # drawn map's resolution, and never finer than RASTER_PIXELS per side of their extent
        # (their tiniest gap could be 1e-7 m: a 1e16-pixel raster).
        span = max(float(np.ptp(points[:, 0])), float(np.ptp(points[:, 1])))
        cell = float(grid.resolution) if grid is not None else 0.0
        step = max(step, span / (RASTER_PIXELS - 1), cell, 1e-12)   # fits RASTER_PIXELS: no reduction
        ix = np.rint((points[:, 0] - xs[0]) / step).astype(np.int64)
        iy = np.rint((points[:, 1] - ys[0]) / step).astype(np.int64)
        mask = np.zeros((int(iy.max()) + 1, int(ix.max()) + 1), dtype=bool)
        mask[iy, ix] = True
        mask, k = reduce_any(mask)
        x0, y0 = xs[0] - step / 2, ys[0] - step / 2
    else:
        # Straight onto the map's k x k pixels (no cell-sized mask, no sorting of the points).
        ix, iy, step, k = lattice
        px, py = ix // k, iy // k
        (left, bottom), (right, top) = (px.min(), py.min()), (px.max(), py.max())
        mask = np.zeros((top - bottom + 1, right - left + 1), dtype=bool)
        mask[py - bottom, px - left] = True
        x0, y0 = grid.xmin + left * k * step, grid.ymin + bottom * k * step
    rgba = np.zeros(mask.shape + (4,), dtype=np.uint8)
    rgba[mask] = _rgba8(EXPANDED_COLOUR)[:3] + (round(EXPANDED_ALPHA * 255),)
    step *= k
    ax.imshow(rgba, origin="lower", interpolation="nearest", aspect="auto", zorder=1.5,
              extent=(x0, x0 + rgba.shape[1] * step, y0, y0 + rgba.shape[0] * step))
    ax.plot([], [], "s", color=EXPANDED_COLOUR, alpha=EXPANDED_ALPHA, markersize=7, label=label)


def _grid_lattice(points: np.ndarray, grid: Any) -> tuple[np.ndarray, np.ndarray, float, int] | None:
    """(ix, iy, resolution, k of the map's reduction) when every point is a centre of a cell
    of `grid`, else None (e.g. a planner searched at another resolution)."""
    if grid is None or not len(points):
        return None
    res = float(grid.resolution)
    f = points - (grid.xmin, grid.ymin)      # in place from here: 1 M points, few temporaries
    f /= res
    f -= 0.5
    i = np.rint(f)
    f -= i
    np.abs(f, out=f)
    ny, nx = grid.blocked.shape
    # Centres are stored as float32: allow a thousandth of a cell.
    if f.max() > 1e-3 or i.min() < 0 or i[:, 0].max() >= nx or i[:, 1].max() >= ny:
        return None
    cells = i.astype(np.int64)
    return cells[:, 0], cells[:, 1], res, reduction(grid.blocked.shape)


def _rgba8(colour: str) -> tuple[int, int, int, int]:
    """A matplotlib colour as RGBA bytes."""
    from matplotlib.colors import to_rgba

    return tuple(round(255 * c) for c in to_rgba(colour))


def draw_frame(ax: Any, start: Any, goal: Any, bounds: Any, title: str,
               limits: Limits | None = None) -> None:
    """Start (circle) and goal (diamond), never clipped at the view's edge; a goal heading as an
    arrow; the view's limits (`limits`, else the map's extent when known); equal axes in metres."""
    from navfw.viz.poses import draw_pose_arrow, pose_of

    ax.plot(start[0], start[1], "o", color=START_COLOUR, markersize=10, markeredgecolor="black",
            label="start", zorder=7, clip_on=False)
    ax.plot(goal[0], goal[1], "D", color=START_COLOUR, markersize=9, markeredgecolor="black",
            label="goal", zorder=7, clip_on=False)
    if limits is None and bounds is not None:
        limits = Limits(bounds.xmin, bounds.xmax, bounds.ymin, bounds.ymax)
    if limits is not None:
        draw_pose_arrow(ax, pose_of(goal), span=limits.span, label="goal heading")
        ax.set_xlim(limits.xmin, limits.xmax)
        ax.set_ylim(limits.ymin, limits.ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)


def plot_run(world_drawing: WorldDrawing, plan: Plan, start: Any, goal: Any, *,
             trajectory: np.ndarray | None = None, replans: list[Plan] = (), title: str = "",
             out: str | Path | None = None, footprint: float = 0.0,
             jumps: tuple[float, ...] = (),
             estimates: np.ndarray | None = None, snapshots: Any = (),
             robot_footprint: Any = None, collision: dict[str, Any] | None = None,
             raw_path: np.ndarray | None = None, smoother: str = "", view: str = "auto") -> Any:
    """Draw one run and save it to `out` (PNG) if given; returns the figure.

    `view` "auto" frames the run when it uses a small part of the world (navfw.viz.framing),
    "whole" shows the whole world. A `raw_path` (the planner's path a smoother replaced) is
    drawn thin and dashed beneath. With a `robot_footprint` (a navfw.footprint value), the
    footprint is drawn at intervals along the plan and the drive; a goal with a heading is drawn
    as an arrow. A `collision` ({"x", "y", "t", ...}) is marked where the run ended."""
    grid = world_drawing.grid
    bounds = grid.bounds if grid is not None else None
    pad = max(footprint, float(getattr(robot_footprint, "bounding_radius", 0.0) or 0.0))
    limits = frame(bounds, run_points(plan.path, trajectory, [r.path for r in replans], start, goal,
                                      collision), view=view, pad=pad)
    fig, ax = _run_axes(limits, terrain=grid is not None and grid.cost is not None
                        and bool(np.any(grid.cost != 1.0)))
    drew = draw_world(ax, world_drawing, footprint=footprint, limits=limits,
                      expanded=plan.drawing.expanded)
    draw_plan(ax, plan, grid=grid, show_expanded=not drew,
              **({"label": f"planned path, smoothed ({smoother})"} if raw_path is not None else {}))
    if raw_path is not None and len(raw_path):
        ax.plot(raw_path[:, 0], raw_path[:, 1], "--", color="0.35", linewidth=1.0, zorder=3.9,
                label="planner's path before smoothing")
    for k, replan in enumerate(replans):
        draw_replan(ax, replan, label="replanned path" if k == 0 else None)
    if trajectory is not None:
        draw_trajectory(ax, trajectory, jumps=jumps, span=limits.span)
    draw_estimates(ax, estimates, snapshots)
    draw_poses(ax, plan, trajectory, robot_footprint, limits)
    if collision:
        draw_collision(ax, collision)
    draw_frame(ax, start, goal, bounds, title, limits)
    _place_colour_bar(fig, ax)
    # Outside the map, so it never hides the goal, the path or an obstacle.
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, framealpha=0.85,
              borderaxespad=0.0, title="zoomed on the run (--view whole: the world)"
              if limits.zoomed else None, title_fontsize=6.5)
    fit_legend(fig, ax)
    if out is not None:
        from navfw.files import save_figure
        save_figure(fig, out, "plot", dpi=PLOT_DPI, **png_speed(out))
    return fig


def fit_legend(fig: Any, ax: Any, pad: float = 0.12) -> None:
    """Resize the figure so that the legend beside the map fits exactly (width, and height when
    it is taller than the map), keeping the axes' size and place in inches. Only the legend is
    measured: savefig's bbox_inches="tight" would lay out every tick label an extra time."""
    left, bottom, aw, ah, fw, fh = ax._navfw_inches
    legend = ax.get_legend()
    box = legend.get_window_extent(fig.canvas.get_renderer())
    lw, lh = box.width / fig.dpi, box.height / fig.dpi
    gap = 0.02 * aw
    width = left + aw + gap + lw + pad
    top = fh - bottom - ah
    height = max(fh, bottom + max(0.0, lh - ah) + ah + top)
    fig.set_size_inches(width, height)
    ax.set_position((left / width, bottom / height, aw / width, ah / height))
    for cax in fig.axes[1:]:        # the terrain colour bar, in inches below the map
        x0, y0, w, h = cax.get_position().bounds
        cax.set_position((left / width, y0 * fh / height, aw / width, h * fh / height))


#: plot.png's resolution (the figure is made at it, so its layout is measured as saved).
PLOT_DPI = 130
#: Inches around the map: left (y labels), bottom (x labels), top (title), right (the legend).
_MARGINS = (0.75, 0.6, 0.4, 2.6)
_BAR = 0.75   # inches below the map for a terrain colour bar


def _run_axes(limits: Limits, terrain: bool = False) -> tuple[Any, Any]:
    """A figure sized to the view's shape (about 7.5 in on its long side) with the axes placed
    by hand (no tight_layout passes): room for labels, the title and the legend on the right."""
    w, h = limits.width, limits.height
    scale = 7.5 / max(w, h, 1e-9)
    aw, ah = max(2.0, w * scale), max(2.0, h * scale)
    aw, ah = (aw, aw * h / w) if w >= h else (ah * w / h, ah)
    left, bottom, top, right = _MARGINS
    bottom += _BAR if terrain else 0.0
    fw, fh = left + aw + right, bottom + ah + top
    fig = new_figure((fw, fh), dpi=PLOT_DPI)
    ax = fig.add_axes((left / fw, bottom / fh, aw / fw, ah / fh))
    ax._navfw_inches = (left, bottom, aw, ah, fw, fh)
    return fig, ax


def _place_colour_bar(fig: Any, ax: Any) -> None:
    """The terrain colour bar (if draw_world drew terrain) below the map; the legend is right."""
    im = getattr(ax, "_navfw_colour_bar", None)
    if im is None:
        return
    left, bottom, aw, ah, fw, fh = ax._navfw_inches
    cax = fig.add_axes((left / fw, (bottom - _BAR + 0.05) / fh, aw / fw, 0.14 / fh))
    fig.colorbar(im, cax=cax, orientation="horizontal", label="terrain cost")


def png_speed(out: str | Path) -> dict[str, Any]:
    """savefig arguments that write a PNG fast: zlib level 1 instead of 6 (measured on the
    headline plot: 4x faster to encode for a 25 % larger file)."""
    return {"pil_kwargs": {"compress_level": 1}} if str(out).lower().endswith(".png") else {}


def tight_bbox(fig: Any, pad: float = 0.1) -> Any:
    """What savefig's bbox_inches="tight" crops to (the drawn artists plus `pad` inches), measured
    without drawing. "tight" would draw the whole figure once to measure it and again to save
    it, resampling every image twice; the extents need no pixels."""
    fig.set_layout_engine(None)
    return fig.get_tightbbox(fig.canvas.get_renderer()).padded(pad)


def draw_poses(ax: Any, plan: Plan, trajectory: np.ndarray | None, footprint: Any,
               limits: Any) -> None:
    """Footprints along the plan and the drive (navfw.viz.poses), for a robot with an extent.

    A point robot has no footprint to draw; a plan of it that chose its own headings (an SE(2)
    plan: (x, y, theta) rows) gets heading arrows, labelled so. The drive's headings are the
    trajectory's arrows (draw_trajectory). `limits` (a Limits or world Bounds) sizes the marks."""
    from navfw.viz import poses

    if footprint is None:
        return
    if not poses.has_extent(footprint):
        path = np.asarray(plan.path)
        if path.ndim == 2 and path.shape[1] >= 3 and len(path):
            poses.draw_headings(ax, path[:, :3], colour=PATH_COLOUR, label="heading along the plan",
                                span=_span(limits, path))
        return
    if len(plan.path):
        poses.draw_footprints(ax, poses.plan_poses(plan.path), footprint, colour=PATH_COLOUR,
                              label="footprint along the plan", zorder=4.8)
    if trajectory is not None and len(trajectory) > 1:
        poses.draw_footprints(ax, np.asarray(trajectory)[:, 1:4], footprint, colour=TRAJ_COLOUR,
                              label="footprint along the drive", zorder=5.8)


def _span(bounds: Any, path: np.ndarray) -> float:
    """The view's (or map's) larger side (or the path's extent without one), to size marks by."""
    if bounds is not None:
        return max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin)
    return float(np.ptp(path[:, :2])) if len(path) else 1.0


def draw_collision(ax: Any, collision: dict[str, Any]) -> None:
    """A red cross where the robot hit an obstacle (where a collision run ended)."""
    ax.plot([collision["x"]], [collision["y"]], marker="X", markersize=11, color="#d00000",
            markeredgecolor="white", linestyle="none", zorder=9, clip_on=False,
            label=f"collision (t={float(collision.get('t', 0.0)):.1f} s)")


def plot_view(view: Any, out: str | Path, options: Any = None) -> Path:
    """Draw a RunView (navfw.viz.view) to `out`: the one picture of a live or saved run.
    `options` is a navfw.viz.plot_options.PlotOptions (default: framed on the run)."""
    from navfw.types import Plan, PlanDrawing, PlanStatus

    plan = view.plan if view.plan is not None else Plan(
        PlanStatus.SOLVED, view.plan_path, drawing=PlanDrawing(view.expanded, view.tree_edges))
    traj = view.trajectory if len(view.trajectory) > 1 else None
    plot_run(view.world, plan, view.start, view.goal, trajectory=traj, replans=view.replans,
             title=view.title, out=out, footprint=view.footprint, jumps=view.jumps,
             estimates=view.estimates, snapshots=view.snapshots,
             robot_footprint=view.robot_footprint, collision=view.collision,
             raw_path=view.raw_path, smoother=view.smoother, view=getattr(options, "view", "auto"))
    return Path(out)


def plot_result(result: Any, out: str | Path, options: Any = None) -> Path:
    """plot.png of a RunResult, drawn from its result.json form (the same path as `navfw plot`)."""
    from navfw.viz.view import view_of

    return plot_view(view_of(result.to_dict()), out, options)
