"""Figures in the homework's style: grid, expanded nodes, path, start/goal, robot trajectory.

matplotlib is imported here only, and only when a figure is drawn.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from navfw.types import Plan, WorldDrawing

FREE_COLOUR = "#cfe3f7"
OBSTACLE_COLOUR = "#8b5a2b"
PATH_COLOUR = "#7b2cbf"
TRAJ_COLOUR = "#d62828"
ARROW_COLOUR = "#2a9d43"
ESTIMATE_COLOUR = "#1d3557"


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def draw_world(ax: Any, drawing: WorldDrawing, *, footprint: float = 0.0) -> None:
    """Grid cells (obstacles and free), true shapes and landmarks."""
    from matplotlib import colormaps
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Circle, Polygon

    grid = drawing.grid
    if grid is not None:
        b = grid.bounds
        shown, k = reduce_any(grid.blocked)      # big maps: one pixel per k x k cells
        # Colours looked up here, as bytes: matplotlib then only resamples an RGBA image
        # (no float conversion and colour mapping of every pixel in each of savefig's draws).
        colours = np.array([_rgba8(FREE_COLOUR), _rgba8(OBSTACLE_COLOUR)], dtype=np.uint8)
        ax.imshow(colours[shown.view(np.uint8)],
                  origin="lower",
                  extent=(b.xmin, b.xmin + shown.shape[1] * k * grid.resolution,
                          b.ymin, b.ymin + shown.shape[0] * k * grid.resolution),
                  interpolation="nearest", zorder=0)
        if grid.cost is not None and np.any(grid.cost != 1.0):
            shown = np.ma.masked_where((grid.cost == 1.0) | grid.blocked, grid.cost)
            # Greys from light to dark (not brown: that is the obstacle colour), 1 = lightest.
            greys = ListedColormap(colormaps["Greys"](np.linspace(0.2, 0.75, 256)))
            im = ax.imshow(shown, origin="lower", extent=(b.xmin, b.xmax, b.ymin, b.ymax),
                           cmap=greys, alpha=0.7, interpolation="nearest", zorder=0.5,
                           vmin=1.0, vmax=max(float(grid.cost.max()), 1.0 + 1e-9))
            ax.figure.colorbar(im, ax=ax, location="bottom", fraction=0.035, pad=0.1,
                               label="terrain cost")  # the legend is on the right
    grown_label = "obstacles grown by the robot's (bounding) radius"
    for shape in drawing.shapes:
        if shape["shape"] == "outline":          # a non-convex obstacle (holes included)
            grown_label = draw_outline(ax, shape, footprint, grown_label)
            continue
        if shape["shape"] == "circle":
            patch = Circle(shape["center"], shape["radius"])
        else:
            patch = Polygon(np.asarray(shape["points"]), closed=True)
        patch.set(facecolor=OBSTACLE_COLOUR, edgecolor="black", linewidth=0.6, zorder=1)
        ax.add_patch(patch)
        grow = footprint + float(shape.get("clearance", 0.0))
        if grow > 0 and shape["shape"] == "circle":
            ax.add_patch(Circle(shape["center"], shape["radius"] + grow, fill=False,
                                linestyle="--", edgecolor=OBSTACLE_COLOUR, linewidth=0.6, zorder=1,
                                label=grown_label))
            grown_label = None             # one legend entry for all the dashed outlines
        elif grow > 0:
            ax.add_patch(Polygon(grown_outline(np.asarray(shape["points"], dtype=float), grow),
                                 closed=True, fill=False, linestyle="--", edgecolor=OBSTACLE_COLOUR,
                                 linewidth=0.6, zorder=1, label=grown_label))
            grown_label = None
    if len(drawing.landmarks):
        ax.plot(drawing.landmarks[:, 0], drawing.landmarks[:, 1], "o", color="black", markersize=4,
                label="landmarks (truth)", zorder=6)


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


def draw_plan(ax: Any, plan: Plan, *, label: str = "planned path", colour: str = PATH_COLOUR,
              show_search: bool = True, grid: Any = None) -> None:
    """Expanded nodes or the tree/roadmap, then the path. With the world's `grid` (the map
    draw_world drew), a raster of expanded cells on that grid shares its pixels."""
    from matplotlib.collections import LineCollection

    d = plan.drawing
    if show_search and len(d.edges):
        ax.add_collection(LineCollection(d.edges, colors="#888888", linewidths=0.4, alpha=0.6, zorder=2,
                                         label=f"search tree / roadmap ({len(d.edges)} edges)"))
    if show_search and len(d.expanded) > RASTER_ABOVE:
        draw_expanded_raster(ax, d.expanded, label=f"expanded ({len(d.expanded)})", grid=grid)
    elif show_search and len(d.expanded):
        ax.plot(d.expanded[:, 0], d.expanded[:, 1], "*", color="black", markersize=2.5, alpha=0.5,
                label=f"expanded ({len(d.expanded)})", zorder=3)
    if len(plan.path):
        ax.plot(plan.path[:, 0], plan.path[:, 1], ".-", color=colour, linewidth=1.6, markersize=4,
                label=label, zorder=4)


def draw_trajectory(ax: Any, trajectory: np.ndarray, *, arrows: int = 40,
                    jumps: tuple[float, ...] = ()) -> None:
    """The driven trajectory, with heading arrows at regular intervals.

    `jumps` are times at which the robot was displaced (perturbations): the line breaks there
    and a dotted line shows the displacement.
    """
    if len(trajectory) < 2:
        return
    # A displacement is recorded as a second sample at the same time: cut before it.
    cuts = [int(np.searchsorted(trajectory[:, 0], t, side="right")) - 1 for t in jumps]
    pieces = np.split(trajectory, [c for c in cuts if 0 < c < len(trajectory)])
    for k, piece in enumerate(pieces):
        ax.plot(piece[:, 1], piece[:, 2], "-", color=TRAJ_COLOUR, linewidth=1.1,
                label="robot trajectory" if k == 0 else None, zorder=5)
        if k:
            before = pieces[k - 1][-1]
            ax.plot([before[1], piece[0, 1]], [before[2], piece[0, 2]], ":", color=TRAJ_COLOUR,
                    linewidth=1.0, label="perturbation" if k == 1 else None, zorder=5)
    idx = np.unique(np.linspace(0, len(trajectory) - 1, min(arrows, len(trajectory))).astype(int))
    span = max(np.ptp(trajectory[:, 1]), np.ptp(trajectory[:, 2]), 0.2)
    u, v = np.cos(trajectory[idx, 3]), np.sin(trajectory[idx, 3])
    if not span < 1e12:                    # a diverged drive spans ~1e308 m: no arrows to see
        return
    ax.quiver(trajectory[idx, 1], trajectory[idx, 2], u, v, color=ARROW_COLOUR, angles="xy",
              scale_units="xy", scale=1.0 / (0.04 * span), width=0.004, zorder=6,
              label="heading along the drive")


def draw_estimates(ax: Any, estimates: np.ndarray | None, snapshots: Any = ()) -> None:
    """The estimated trajectory (dashed) and the estimator's snapshots (particle clouds),
    coloured from early (dark) to late (light)."""
    if estimates is not None and len(estimates) > 1:
        ax.plot(estimates[:, 1], estimates[:, 2], "--", color=ESTIMATE_COLOUR, linewidth=1.0,
                label="estimated trajectory", zorder=5)
    snapshots = [(t, np.asarray(pts)) for t, pts in snapshots if len(pts)]
    if not snapshots:
        return
    import matplotlib

    cmap = matplotlib.colormaps["viridis"]
    last = max(t for t, _ in snapshots) or 1.0
    for k, (t, pts) in enumerate(snapshots):
        ax.scatter(pts[:, 0], pts[:, 1], s=3, color=cmap(0.85 * t / last), alpha=0.5,
                   linewidths=0, zorder=6.5,
                   label=f"particles ({len(snapshots)} snapshots)" if k == 0 else None)


#: Above this many expanded cells they are drawn as one raster image instead of markers
#: (a million markers took 6.7 s and 1 GB to draw on a 4000 x 4000 map).
RASTER_ABOVE = 20_000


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


#: The expanded-cells raster: black at this opacity over the map.
EXPANDED_ALPHA = 0.35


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
        step = max(step, span / RASTER_PIXELS, cell, 1e-12)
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
    rgba[mask, 3] = round(EXPANDED_ALPHA * 255)
    step *= k
    ax.imshow(rgba, origin="lower", interpolation="nearest", aspect="auto", zorder=3,
              extent=(x0, x0 + rgba.shape[1] * step, y0, y0 + rgba.shape[0] * step))
    ax.plot([], [], "s", color="black", alpha=EXPANDED_ALPHA, markersize=5, label=label)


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


def draw_frame(ax: Any, start: Any, goal: Any, bounds: Any, title: str) -> None:
    """Start (circle) and goal (diamond), the map's extent (when known), equal axes in metres.

    `start` and `goal` are points or poses ([x, y, theta] lists too); a goal heading is drawn
    as an arrow."""
    from navfw.viz.poses import draw_pose_arrow, pose_of

    ax.plot(start[0], start[1], "o", color="#1b9e3e", markersize=10, markeredgecolor="black",
            label="start", zorder=7)
    ax.plot(goal[0], goal[1], "D", color="#1b9e3e", markersize=9, markeredgecolor="black",
            label="goal", zorder=7)
    if bounds is not None:
        span = max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin)
        draw_pose_arrow(ax, pose_of(goal), span=span, label="goal heading")
    if bounds is not None:
        ax.set_xlim(bounds.xmin, bounds.xmax)
        ax.set_ylim(bounds.ymin, bounds.ymax)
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
             raw_path: np.ndarray | None = None, smoother: str = "") -> Any:
    """Draw one run and save it to `out` (PNG) if given; returns the figure.

    A `raw_path` (the planner's path a smoother replaced) is drawn thin and dashed beneath.

    With a `robot_footprint` (a navfw.footprint value), the footprint is drawn at intervals
    along the plan and the drive; a goal with a heading is drawn as an arrow. A `collision`
    ({"x", "y", "t", ...}) is marked where the run ended."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=_figure_size(world_drawing), dpi=PLOT_DPI)
    draw_world(ax, world_drawing, footprint=footprint)
    draw_plan(ax, plan, grid=world_drawing.grid,
              **({"label": f"planned path, smoothed ({smoother})"} if raw_path is not None else {}))
    if raw_path is not None and len(raw_path):
        ax.plot(raw_path[:, 0], raw_path[:, 1], "--", color="0.35", linewidth=1.0, zorder=4,
                label="planner's path before smoothing")
    for k, replan in enumerate(replans):
        draw_plan(ax, replan, label="replanned path" if k == 0 else None, colour="#f77f00", show_search=False)
    if trajectory is not None:
        draw_trajectory(ax, trajectory, jumps=jumps)
    draw_estimates(ax, estimates, snapshots)
    grid = world_drawing.grid
    draw_poses(ax, plan, trajectory, robot_footprint, grid.bounds if grid is not None else None)
    if collision:
        draw_collision(ax, collision)
    draw_frame(ax, start, goal, grid.bounds if grid is not None else None, title)
    # Outside the map, so it never hides the goal, the path or an obstacle.
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, framealpha=0.85,
              borderaxespad=0.0)
    fig.tight_layout()
    if out is not None:
        from navfw.files import save_figure
        try:
            save_figure(fig, out, "plot", dpi=PLOT_DPI, bbox_inches=tight_bbox(fig))
        finally:
            plt.close(fig)
    return fig


#: plot.png's resolution (the figure is made at it, so its layout is measured as saved).
PLOT_DPI = 130


def tight_bbox(fig: Any, pad: float = 0.1) -> Any:
    """What savefig's bbox_inches="tight" crops to (the drawn artists plus `pad` inches), measured
    without drawing. "tight" would draw the whole figure once to measure it and again to save
    it, resampling every image twice; the extents need no pixels."""
    fig.set_layout_engine(None)        # tight_layout leaves a placeholder that forces that draw too
    return fig.get_tightbbox(fig.canvas.get_renderer()).padded(pad)


def draw_poses(ax: Any, plan: Plan, trajectory: np.ndarray | None, footprint: Any,
               bounds: Any) -> None:
    """Footprints along the plan and the drive (navfw.viz.poses), for a robot with an extent.

    A point robot has no footprint to draw; a plan of it that chose its own headings (an SE(2)
    plan: (x, y, theta) rows) gets heading ticks, labelled so. The drive's headings are the
    trajectory's arrows (draw_trajectory)."""
    from navfw.viz import poses

    if footprint is None:
        return
    if not poses.has_extent(footprint):
        path = np.asarray(plan.path)
        if path.ndim == 2 and path.shape[1] >= 3 and len(path):
            poses.draw_headings(ax, path[:, :3], colour=PATH_COLOUR, label="heading along the plan",
                                span=_span(bounds, path))
        return
    if len(plan.path):
        poses.draw_footprints(ax, poses.plan_poses(plan.path), footprint, colour=PATH_COLOUR,
                              label="footprint along the plan")
    if trajectory is not None and len(trajectory) > 1:
        poses.draw_footprints(ax, np.asarray(trajectory)[:, 1:4], footprint, colour=TRAJ_COLOUR,
                              label="footprint along the drive")


def _span(bounds: Any, path: np.ndarray) -> float:
    """The map's larger side (or the path's extent without a map), to size marks by."""
    if bounds is not None:
        return max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin)
    return float(np.ptp(path[:, :2])) if len(path) else 1.0


def draw_collision(ax: Any, collision: dict[str, Any]) -> None:
    """A red cross where the robot hit an obstacle (where a collision run ended)."""
    ax.plot([collision["x"]], [collision["y"]], marker="X", markersize=11, color="#d00000",
            markeredgecolor="white", linestyle="none", zorder=9,
            label=f"collision (t={float(collision.get('t', 0.0)):.1f} s)")


def _figure_size(world_drawing: WorldDrawing) -> tuple[float, float]:
    """Inches for a map of this shape (about 7.5 in on its long side) plus room for the legend."""
    grid = world_drawing.grid
    if grid is None:
        return (8.4, 8.4)
    b = grid.bounds
    w, h = b.xmax - b.xmin, b.ymax - b.ymin
    scale = 7.5 / max(w, h, 1e-9)
    return (max(3.0, w * scale) + 2.0, max(2.5, h * scale) + 0.8)


def plot_view(view: Any, out: str | Path) -> Path:
    """Draw a RunView (navfw.viz.view) to `out`: the one picture of a live or saved run."""
    from navfw.types import Plan, PlanDrawing, PlanStatus

    plan = view.plan if view.plan is not None else Plan(
        PlanStatus.SOLVED, view.plan_path, drawing=PlanDrawing(view.expanded, view.tree_edges))
    traj = view.trajectory if len(view.trajectory) > 1 else None
    plot_run(view.world, plan, view.start, view.goal, trajectory=traj, replans=view.replans,
             title=view.title, out=out, footprint=view.footprint, jumps=view.jumps,
             estimates=view.estimates, snapshots=view.snapshots,
             robot_footprint=view.robot_footprint, collision=view.collision,
             raw_path=view.raw_path, smoother=view.smoother)
    return Path(out)


def plot_result(result: Any, out: str | Path) -> Path:
    """plot.png of a RunResult, drawn from its result.json form (the same path as `navfw plot`)."""
    from navfw.viz.view import view_of

    return plot_view(view_of(result.to_dict()), out)
