"""Figures in the homework's style: grid, expanded nodes, path, start/goal, robot trajectory.

matplotlib is imported here only, and only when a figure is drawn.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from navfw.types import Plan, WorldDrawing
from navfw.viz.poses import footprint_of_robot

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
        ax.imshow(grid.blocked.astype(np.uint8), origin="lower", extent=(b.xmin, b.xmax, b.ymin, b.ymax),
                  cmap=ListedColormap([FREE_COLOUR, OBSTACLE_COLOUR]), vmin=0, vmax=1,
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
    for shape in drawing.shapes:
        if shape["shape"] == "circle":
            patch = Circle(shape["center"], shape["radius"])
        else:
            patch = Polygon(np.asarray(shape["points"]), closed=True)
        patch.set(facecolor=OBSTACLE_COLOUR, edgecolor="black", linewidth=0.6, zorder=1)
        ax.add_patch(patch)
        grow = footprint + float(shape.get("clearance", 0.0))
        if grow > 0 and shape["shape"] == "circle":
            ax.add_patch(Circle(shape["center"], shape["radius"] + grow, fill=False,
                                linestyle="--", edgecolor=OBSTACLE_COLOUR, linewidth=0.6, zorder=1))
        elif grow > 0:
            ax.add_patch(Polygon(grown_outline(np.asarray(shape["points"], dtype=float), grow),
                                 closed=True, fill=False, linestyle="--", edgecolor=OBSTACLE_COLOUR,
                                 linewidth=0.6, zorder=1))
    if len(drawing.landmarks):
        ax.plot(drawing.landmarks[:, 0], drawing.landmarks[:, 1], "o", color="black", markersize=4,
                label="landmarks (truth)", zorder=6)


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
              show_search: bool = True) -> None:
    """Expanded nodes or the tree/roadmap, then the path."""
    from matplotlib.collections import LineCollection

    d = plan.drawing
    if show_search and len(d.edges):
        ax.add_collection(LineCollection(d.edges, colors="#888888", linewidths=0.4, alpha=0.6, zorder=2,
                                         label=f"search tree / roadmap ({len(d.edges)} edges)"))
    if show_search and len(d.expanded):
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
    ax.quiver(trajectory[idx, 1], trajectory[idx, 2], u, v, color=ARROW_COLOUR, angles="xy",
              scale_units="xy", scale=1.0 / (0.04 * span), width=0.004, zorder=6, label="heading")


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
             robot_footprint: Any = None) -> Any:
    """Draw one run and save it to `out` (PNG) if given; returns the figure.

    With a `robot_footprint` (a navfw.footprint value), the footprint is drawn at intervals
    along the plan and the drive; a goal with a heading is drawn as an arrow."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=_figure_size(world_drawing))
    draw_world(ax, world_drawing, footprint=footprint)
    draw_plan(ax, plan)
    for k, replan in enumerate(replans):
        draw_plan(ax, replan, label="replanned path" if k == 0 else None, colour="#f77f00", show_search=False)
    if trajectory is not None:
        draw_trajectory(ax, trajectory, jumps=jumps)
    draw_estimates(ax, estimates, snapshots)
    grid = world_drawing.grid
    draw_poses(ax, plan, trajectory, robot_footprint, grid.bounds if grid is not None else None)
    draw_frame(ax, start, goal, grid.bounds if grid is not None else None, title)
    # Outside the map, so it never hides the goal, the path or an obstacle.
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, framealpha=0.85,
              borderaxespad=0.0)
    fig.tight_layout()
    if out is not None:
        fig.savefig(out, dpi=130, bbox_inches="tight")
        plt.close(fig)
    return fig


def draw_poses(ax: Any, plan: Plan, trajectory: np.ndarray | None, footprint: Any,
               bounds: Any) -> None:
    """Footprints along the plan and the drive (navfw.viz.poses)."""
    from navfw.viz import poses

    if bounds is not None:
        span = max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin)
    else:
        span = float(np.ptp(np.asarray(plan.path)[:, :2])) if len(plan.path) else 1.0
    if footprint is not None and len(plan.path):
        poses.draw_footprints(ax, poses.plan_poses(plan.path), footprint, colour=PATH_COLOUR,
                              label="footprint along the plan", span=span)
    if footprint is not None and trajectory is not None and len(trajectory) > 1:
        poses.draw_footprints(ax, np.asarray(trajectory)[:, 1:4], footprint, colour=TRAJ_COLOUR,
                              label="footprint along the drive", span=span)


def _figure_size(world_drawing: WorldDrawing) -> tuple[float, float]:
    """Inches for a map of this shape (about 7.5 in on its long side) plus room for the legend."""
    grid = world_drawing.grid
    if grid is None:
        return (8.4, 8.4)
    b = grid.bounds
    w, h = b.xmax - b.xmin, b.ymax - b.ymin
    scale = 7.5 / max(w, h, 1e-9)
    return (max(3.0, w * scale) + 2.0, max(2.5, h * scale) + 0.8)


def plot_result(result: Any, out: str | Path) -> Path:
    """plot.png for a RunResult that still holds its pipeline."""
    p = result.pipeline
    inputs = result.inputs
    title = (f"{inputs['planner']['name']} on {inputs['world']['name']}"
             + (f" ({inputs['case']})" if inputs.get("case") else "")
             + f" - {result.status}")
    traj = result.trajectory if len(result.trajectory) > 1 else None
    plot_run(p.world.drawing(), result.plan, p.start, p.goal, trajectory=traj,
             replans=result.replan_plans, title=title, out=out,
             footprint=p.robot.radius if p.robot is not None else 0.0,
             jumps=tuple(e["t"] for e in result.events if e["kind"] == "perturb"),
             estimates=getattr(result, "estimates", None), snapshots=getattr(result, "snapshots", ()),
             robot_footprint=footprint_of_robot(p.robot))
    return Path(out)
