"""Animated runs (GIF, or MP4 through ffmpeg): the robot driving, the current plan, replans as
they happen and, for sampling planners, the tree growing edge by edge.

Frames are drawn with matplotlib's Agg canvas, blitting the changing artists over a static
background, and written with Pillow (GIF, one shared palette) or piped to ffmpeg (MP4).
The size is bounded by default (at most `max_frames` frames, `dpi` dots per inch).
matplotlib is imported only when an animation is made.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from navfw.viz.animation_options import AnimationOptions
from navfw.viz.poses import has_extent, outline
from navfw.viz.view import RunView, title_of, view_of  # noqa: F401  (RunView, title_of: public here)
from navfw.errors import BadInput

ROBOT_COLOUR = (230, 0, 126)          # a magenta used by nothing else: tests find the robot by it
ROBOT_HEX = "#%02x%02x%02x" % ROBOT_COLOUR
REPLAN_COLOUR = "#f77f00"
FORMATS = (".gif", ".mp4")
#: Inches added to the frame's width for the legend beside the map (its longest label fits).
LEGEND_INCHES = 1.9


@dataclass
class Frame:
    """One frame: which trajectory index the robot is at, and how much of the tree is shown."""

    step: int | None               # None: before driving (tree growth / plan reveal)
    edges: int = 0
    path: bool = True
    duration: float = 0.0          # seconds; 0 = 1 / fps


@dataclass
class AnimationInfo:
    """What was written, and how to find things in it (used by tests and the CLI)."""

    path: Path
    frames: list[Frame]
    size: tuple[int, int]          # (width, height) in pixels
    to_pixel: Callable[[np.ndarray], np.ndarray]  # world (N, 2) -> pixel (N, 2), row 0 at the top
    legend: tuple[int, int, int, int] | None = None  # its pixel box (x0, y0, x1, y1), row 0 at the top


def check_target(path: str | Path) -> None:
    """BadInput unless `path` is a .gif, or an .mp4 with ffmpeg available."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise BadInput(f"--animate {str(path)!r}: the file must end in .gif or .mp4")
    if suffix == ".mp4" and ffmpeg_path() is None:
        raise BadInput(f"--animate {str(path)!r}: MP4 needs ffmpeg, which was not found on PATH "
                       "(install it, or `pip install imageio-ffmpeg`); use a .gif instead")


def ffmpeg_path() -> str | None:
    """The ffmpeg executable: on PATH, else the one bundled by imageio-ffmpeg if installed."""
    found = shutil.which("ffmpeg")
    if found:
        return found
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    try:
        return imageio_ffmpeg.get_ffmpeg_exe()
    except Exception:
        return None


# ------------------------------------------------------------------------------ building views

def view_of_result(result: Any) -> RunView:
    """The view of a live RunResult: exactly the view of its result.json (one path for both)."""
    return view_of(result.to_dict())


# ------------------------------------------------------------------------------ frame schedule

def schedule(view: RunView, options: AnimationOptions) -> list[Frame]:
    """Which frames to draw: tree growth (if any), then the drive sampled every `stride` steps,
    always including each replan's step and the last step."""
    frames: list[Frame] = []
    n_edges = len(view.tree_edges)
    n = len(view.trajectory)
    if n_edges and options.tree_frames > 0:
        k = min(options.tree_frames, n_edges)
        for i in range(1, k + 1):
            frames.append(Frame(None, edges=int(math.ceil(n_edges * i / k)), path=False))
        frames.append(Frame(None, edges=n_edges, path=True, duration=0.6))
    elif n < 2 and len(view.plan_path) > 1:
        frames.append(Frame(None, path=False, duration=0.4))
        frames.append(Frame(None, path=True))
    if n >= 2:
        stride = options.stride or max(1, int(math.ceil((n - 1) / max(1, options.max_frames - 1))))
        steps = set(range(0, n, stride)) | {n - 1}
        steps |= {int(e["step"]) for e in view.replan_log if 0 <= int(e["step"]) < n}
        replan_steps = {int(e["step"]) for e in view.replan_log}
        frames += [Frame(s, edges=n_edges, duration=0.5 if s in replan_steps else 0.0)
                   for s in sorted(steps)]
    if not frames:
        frames.append(Frame(None))
    frames[-1].duration = max(frames[-1].duration, options.hold)
    return frames


def current_path(view: RunView, step: int) -> tuple[np.ndarray, int, int | None]:
    """The plan being followed at trajectory index `step`, how many replans came before, and
    the index of the replan plan in use (None: the initial plan, or a replan without one)."""
    path, count, index = view.plan_path, 0, None
    for k, event in enumerate(view.replan_log):
        if int(event["step"]) > step:
            break
        count = k + 1
        plan = event.get("plan")
        if plan is not None and plan < len(view.replan_paths):
            path, index = view.replan_paths[plan], plan
        else:   # a replan without a full plan (online search): the waypoints it drove to next
            path = np.array([w[1:] for w in view.waypoint_log if w[0] >= int(event["step"])]
                            or np.empty((0, 2))).reshape(-1, 2)
            index = None
    return path, count, index


def current_waypoint(view: RunView, step: int) -> tuple[float, float] | None:
    point = None
    for w in view.waypoint_log:
        if w[0] > step:
            break
        point = (w[1], w[2])
    return point


# ------------------------------------------------------------------------------------ drawing

def animate(view: RunView, path: str | Path, options: AnimationOptions | None = None, *,
            progress: bool = True) -> AnimationInfo:
    """Render `view` to `path` (.gif or .mp4) and return where things are in the frames."""
    options = options or AnimationOptions()
    path = Path(path)
    check_target(path)
    frames = schedule(view, options)
    canvas = _Canvas(view, options)
    bar = Progress(len(frames), f"animating {path.name}") if progress else None
    images = []
    try:
        for k, frame in enumerate(frames):
            images.append(canvas.render(frame))
            if bar:
                bar.update(k + 1)
    finally:
        if bar:
            bar.close()
        canvas.close()
    path.parent.mkdir(parents=True, exist_ok=True)
    durations = [f.duration or 1.0 / options.fps for f in frames]
    if path.suffix.lower() == ".gif":
        _write_gif(images, durations, path)
    else:
        _write_mp4(images, durations, options.fps, path)
    return AnimationInfo(path, frames, (images[0].shape[1], images[0].shape[0]), canvas.to_pixel,
                         canvas.legend_box)


class _Canvas:
    """A figure with a static background and the artists that change from frame to frame."""

    def __init__(self, view: RunView, options: AnimationOptions) -> None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.collections import LineCollection
        from matplotlib.patches import Circle

        from navfw.viz.plotting import (ESTIMATE_COLOUR, PARTICLE_ALPHA, PARTICLE_SIZE, PATH_COLOUR,
                                        TRAJ_COLOUR, draw_world, particle_colour)

        self.view = view
        self.plt = plt
        from navfw.viz.framing import frame, run_points

        grid = view.world.grid
        bounds = grid.bounds if grid is not None else None
        pad = max(view.footprint, float(getattr(view.robot_footprint, "bounding_radius", 0.0) or 0.0))
        # framed as plot.png is (navfw.viz.framing): the run with a margin, or the whole world
        self.limits = limits = frame(bounds, run_points(view.plan_path, view.trajectory, view.replan_paths,
                                                        view.start, view.goal, view.collision),
                                     view=options.view, pad=pad)
        xlim, ylim = (limits.xmin, limits.xmax), (limits.ymin, limits.ymax)
        w, h = xlim[1] - xlim[0], ylim[1] - ylim[0]
        scale = 6.0 / max(w, h)
        # + LEGEND_INCHES on the right: the legend sits beside the map, never over it
        figsize = (max(2.5, w * scale + 0.9) + LEGEND_INCHES, max(2.5, h * scale + 0.8))
        self.fig, ax = plt.subplots(figsize=figsize, dpi=options.dpi)
        self.ax = ax
        draw_world(ax, view.world, footprint=view.footprint, limits=limits)
        ax.plot(*view.start[:2], "o", color="#1b9e3e", markersize=8, markeredgecolor="black", zorder=7,
                clip_on=False)
        ax.plot(*view.goal[:2], "D", color="#1b9e3e", markersize=7, markeredgecolor="black", zorder=7,
                clip_on=False)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
        ax.set_xlabel("x (m)", fontsize=7)
        ax.set_ylabel("y (m)", fontsize=7)
        # the title names the run; how it ended is the last frame's status, not every frame's
        title = view.title
        if view.status and title.endswith(f" - {view.status}"):
            title = title[:-len(f" - {view.status}")]
        ax.set_title(title + ("  (zoomed on the run)" if limits.zoomed else ""), fontsize=8)
        self.fig.tight_layout()
        # The changing artists (animated=True keeps them out of the background).
        self.tree = LineCollection([], colors="#888888", linewidths=0.4, alpha=0.7, zorder=2, animated=True)
        ax.add_collection(self.tree)
        (self.plan,) = ax.plot([], [], ".-", color=PATH_COLOUR, linewidth=1.4, markersize=3, zorder=4,
                               animated=True)
        (self.traj,) = ax.plot([], [], "-", color=TRAJ_COLOUR, linewidth=1.1, zorder=5, animated=True)
        # a perturbation moves the robot without driving: its trail breaks there, dotted across
        (self.jumped,) = ax.plot([], [], ":", color=TRAJ_COLOUR, linewidth=1.0, zorder=5, animated=True)
        self.cuts = jump_cuts(view.trajectory, view.jumps)
        (self.replans,) = ax.plot([], [], "x", color=REPLAN_COLOUR, markersize=7, mew=2, zorder=8,
                                  animated=True)
        (self.waypoint,) = ax.plot([], [], "+", color="black", markersize=8, zorder=8, animated=True)
        (self.estimate,) = ax.plot([], [], "--", color=ESTIMATE_COLOUR, linewidth=1.0, zorder=5.2,
                                   animated=True)
        self.particles = ax.scatter([], [], s=PARTICLE_SIZE, color=particle_colour(1.0),
                                    alpha=PARTICLE_ALPHA, linewidths=0, zorder=9.5, animated=True)
        # The robot: its own outline when it has one big enough to see (a box turns with the
        # heading), else a disc of its radius, at least 1.3 % of the map (a point robot's marker).
        marker = 0.013 * max(w, h)
        footprint = view.robot_footprint
        self.robot_outline = footprint if (has_extent(footprint) and hasattr(footprint, "at")
                                           and footprint.bounding_radius >= marker) else None
        if self.robot_outline is not None:
            from matplotlib.patches import Polygon

            size = float(footprint.bounding_radius)
            self.robot = Polygon(outline(footprint, 0.0, 0.0, 0.0), closed=True, facecolor=ROBOT_HEX,
                                 edgecolor="none", zorder=9, animated=True)
        else:
            size = max(view.footprint, marker)
            self.robot = Circle((0, 0), size, facecolor=ROBOT_HEX, edgecolor="none", zorder=9,
                                animated=True)
        ax.add_patch(self.robot)
        self.robot_size = size
        (self.heading,) = ax.plot([], [], "-", color="black", linewidth=1.0, zorder=10, animated=True)
        self.status = ax.text(0.01, 0.99, "", transform=ax.transAxes, ha="left", va="top", fontsize=7,
                              zorder=11, animated=True,
                              bbox=dict(facecolor="white", alpha=0.8, edgecolor="none", pad=1.5))
        from matplotlib.lines import Line2D
        # the world's own entries (blocked cells, shapes, landmarks) first, as in plot.png
        legend = list(ax.get_legend_handles_labels()[0])
        legend += [Line2D([], [], color=PATH_COLOUR, marker=".", label="current plan"),
                   Line2D([], [], color=TRAJ_COLOUR, label="driven")]
        if len(view.trajectory):
            legend.append(Line2D([], [], color=ROBOT_HEX, marker="s" if self.robot_outline is not None
                                 else "o", markersize=6, linestyle="none",
                                 label="robot (its footprint)" if self.robot_outline is not None
                                 else "robot"))
            legend.append(Line2D([], [], color="black", linewidth=1.0, label="robot heading"))
        if len(self.cuts):
            legend.append(Line2D([], [], color=TRAJ_COLOUR, linestyle=":", label="perturbation"))
        if view.estimates is not None and len(view.estimates) > 1:
            legend.append(Line2D([], [], color=ESTIMATE_COLOUR, linestyle="--", label="estimate"))
        if any(len(points) for _, points in view.snapshots):
            legend.append(Line2D([], [], color=particle_colour(1.0), marker="o", markersize=4,
                                 linestyle="none", alpha=PARTICLE_ALPHA, label="particles (latest)"))
        if len(view.replan_log):      # a run that never replanned shows no replan marker
            legend.append(Line2D([], [], color=REPLAN_COLOUR, marker="x", linestyle="none",
                                 label="replan"))
        if len(view.tree_edges):
            legend.append(Line2D([], [], color="#888888", label="tree"))
        legend += [Line2D([], [], color="#1b9e3e", marker="o", markeredgecolor="black", markersize=6,
                          linestyle="none", label="start"),
                   Line2D([], [], color="#1b9e3e", marker="D", markeredgecolor="black", markersize=5,
                          linestyle="none", label="goal")]
        ax.legend(handles=legend, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                  fontsize=6, framealpha=0.85)
        _fit_legend(self.fig, ax)
        self.fig.canvas.draw()
        self.background = self.fig.canvas.copy_from_bbox(self.fig.bbox)
        box = ax.get_legend().get_window_extent()
        self.height = int(self.fig.bbox.height)
        # Crop the frames to what is drawn (equal aspect leaves empty bands otherwise).
        tight = self.fig.get_tightbbox(self.fig.canvas.get_renderer())
        pad = 4
        width = int(self.fig.bbox.width)
        self.crop = (max(0, int(tight.x0 * self.fig.dpi) - pad),
                     max(0, self.height - int(math.ceil(tight.y1 * self.fig.dpi)) - pad),
                     min(width, int(math.ceil(tight.x1 * self.fig.dpi)) + pad),
                     min(self.height, self.height - int(tight.y0 * self.fig.dpi) + pad))
        # the legend's box in the cropped frames (row 0 at the top), for finding the robot
        self.legend_box = (int(box.x0) - self.crop[0] - 1, self.height - int(math.ceil(box.y1)) - self.crop[1] - 1,
                           int(math.ceil(box.x1)) - self.crop[0] + 1, self.height - int(box.y0) - self.crop[1] + 1)

    def state_at(self, step: int, replanning: bool) -> str:
        """What the run is doing at trajectory index `step`: driving (replanning at a replan),
        and at the last step how it ended (reached, stuck, collision...)."""
        if replanning:
            return "REPLANNING"
        if step >= len(self.view.trajectory) - 1:
            return self.view.status or "ended"
        return "driving"

    def to_pixel(self, points: np.ndarray) -> np.ndarray:
        """World points -> pixel (column, row) in the rendered frames, row 0 at the top."""
        display = self.ax.transData.transform(np.asarray(points, dtype=float).reshape(-1, 2))
        return np.column_stack((display[:, 0] - self.crop[0], self.height - display[:, 1] - self.crop[1]))

    def render(self, frame: Frame) -> np.ndarray:
        v = self.view
        canvas = self.fig.canvas
        canvas.restore_region(self.background)
        self.tree.set_segments(v.tree_edges[:frame.edges])
        artists: list[Any] = [self.tree]
        if frame.step is None:
            path, replans = (v.plan_path if frame.path else np.empty((0, 2))), 0
            if not frame.path and frame.edges:
                text = f"planning: the tree at {frame.edges} edges"
            elif len(v.trajectory) < 2:     # a plan-only run: the plan is how it ended
                text = f"plan: {v.status}" if v.status else "plan"
            else:
                text = "planned: about to drive"
            self.plan.set_data(path[:, 0], path[:, 1])
            artists.append(self.plan)
        else:
            s = frame.step
            path, replans, index = current_path(v, s)
            if index is not None and index < len(v.replan_trees) and len(v.replan_trees[index]):
                self.tree.set_segments(v.replan_trees[index])   # the tree of the plan in use
            self.plan.set_data(path[:, 0], path[:, 1])
            trail, jumped = trail_until(v.trajectory, self.cuts, s)
            self.traj.set_data(trail[:, 0], trail[:, 1])
            self.jumped.set_data(jumped[:, 0], jumped[:, 1])
            done = [e for e in v.replan_log if int(e["step"]) <= s]
            spots = v.trajectory[[int(e["step"]) for e in done], 1:3] if done else np.empty((0, 2))
            self.replans.set_data(spots[:, 0], spots[:, 1])
            wp = current_waypoint(v, s)
            self.waypoint.set_data(*(([wp[0]], [wp[1]]) if wp else ([], [])))
            t, x, y, theta = v.trajectory[s]
            if self.robot_outline is not None:
                self.robot.set_xy(outline(self.robot_outline, x, y, theta))
            else:
                self.robot.center = (x, y)
            r = self.robot_size
            self.heading.set_data([x, x + 1.6 * r * math.cos(theta)], [y, y + 1.6 * r * math.sin(theta)])
            self._show_estimate(t)
            just = any(int(e["step"]) == s for e in v.replan_log)
            text = f"t = {t:.1f} s   {self.state_at(s, just)}   replans {replans}"
            # the particles above the robot: the cloud sits where the robot is, and is smaller
            artists += [self.plan, self.traj, self.jumped, self.estimate, self.replans, self.waypoint, self.robot,
                        self.particles, self.heading]
        self.status.set_text(text)
        artists.append(self.status)
        for artist in artists:
            self.ax.draw_artist(artist)
        canvas.blit(self.fig.bbox)
        x0, y0, x1, y1 = self.crop
        return np.asarray(canvas.buffer_rgba())[y0:y1, x0:x1, :3].copy()

    def _show_estimate(self, t: float) -> None:
        """The estimate driven so far and the particle cloud of the last snapshot at or before
        time `t` (none before the first)."""
        v = self.view
        if v.estimates is not None and len(v.estimates):
            shown = v.estimates[v.estimates[:, 0] <= t + 1e-9]
            self.estimate.set_data(shown[:, 1], shown[:, 2])
        cloud = np.empty((0, 2))
        for when, points in v.snapshots:
            if when <= t + 1e-9 and len(points):
                cloud = points
        self.particles.set_offsets(cloud)

    def close(self) -> None:
        self.plt.close(self.fig)


def jump_cuts(trajectory: np.ndarray, jumps: tuple[float, ...]) -> list[int]:
    """Trajectory indices where a perturbation put the robot (its second sample at the jump's
    time: the drive before it ends at the index before)."""
    if len(trajectory) < 2:
        return []
    cuts = [int(np.searchsorted(trajectory[:, 0], t, side="right")) - 1 for t in jumps]
    return sorted(c for c in set(cuts) if 0 < c < len(trajectory))


def trail_until(trajectory: np.ndarray, cuts: list[int], step: int) -> tuple[np.ndarray, np.ndarray]:
    """The driven trail (x, y) up to `step`, broken (a NaN row) at each perturbation reached,
    and the perturbations' displacements as NaN-separated segments."""
    trail = trajectory[:step + 1, 1:3]
    reached = [c for c in cuts if c <= step]
    if not reached:
        return trail, np.empty((0, 2))
    gap = np.full((1, 2), np.nan)
    pieces, jumped, start = [], [], 0
    for c in reached:
        pieces += [trail[start:c], gap]
        jumped += [trajectory[c - 1:c + 1, 1:3], gap]
        start = c
    pieces.append(trail[start:])
    return np.vstack(pieces), np.vstack(jumped)


def _fit_legend(fig: Any, ax: Any, pad: float = 0.06) -> None:
    """Widen (or narrow) the figure so that the legend beside the map ends `pad` inches inside
    its right edge, the axes keeping their size and place in inches (tight_layout leaves an
    equal-aspect map's legend cut off)."""
    renderer = fig.canvas.get_renderer()
    box = ax.get_legend().get_window_extent(renderer)
    old_w, h = fig.get_figwidth(), fig.get_figheight()
    x0, y0, w, hh = ax.get_position().bounds
    width = box.x1 / fig.dpi + pad
    fig.set_size_inches(width, h)
    ax.set_position((x0 * old_w / width, y0, w * old_w / width, hh))


def _write_gif(images: list[np.ndarray], durations: list[float], path: Path) -> None:
    """One palette for all frames: built from the last frame, with the robot's colour and every
    layer's own colour forced in (small marks such as the start and goal lost their green)."""
    from PIL import Image

    from navfw.viz import plotting

    last = images[-1]
    band = max(8, last.shape[0] // 16)     # big enough to win a palette entry, small enough to leave
    # the map's fade its shades (at // 8 and 160 colours the fade quantized into grey boxes)
    swatches = [np.broadcast_to(np.array(c, dtype=np.uint8), (band, last.shape[1], 3))
                for c in [ROBOT_COLOUR] + [plotting._rgba8(h)[:3] for h in (
                    plotting.START_COLOUR, plotting.PATH_COLOUR, plotting.TRAJ_COLOUR, REPLAN_COLOUR,
                    plotting.TREE_COLOUR, plotting.OBSTACLE_COLOUR, plotting.PARTICLE_LATE_COLOUR,
                    plotting.ESTIMATE_COLOUR, plotting.FREE_COLOUR)]]
    palette = Image.fromarray(np.vstack([last, *swatches])).quantize(colors=256,
                                                                     method=Image.Quantize.MEDIANCUT)
    frames = [Image.fromarray(im).quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    from navfw.files import atomic_output

    with atomic_output(path, "animation") as tmp:
        frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:], loop=0,
                       duration=[max(20, int(round(d * 1000))) for d in durations], optimize=False)


def _write_mp4(images: list[np.ndarray], durations: list[float], fps: int, path: Path) -> None:
    """Pipe raw RGB frames to ffmpeg (each repeated to last its duration at `fps`)."""
    exe = ffmpeg_path()
    if exe is None:
        raise BadInput("MP4 needs ffmpeg, which was not found")
    from navfw.files import atomic_output

    with atomic_output(path, "animation") as tmp:
        _pipe_to_ffmpeg(exe, images, durations, fps, tmp, path)


def _pipe_to_ffmpeg(exe: str, images: list[np.ndarray], durations: list[float], fps: int, tmp: Path,
                    path: Path) -> None:
    h, w = images[0].shape[:2]
    cmd = [exe, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{w}x{h}",
           "-r", str(fps), "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
           "-c:v", "libx264", "-f", "mp4", str(tmp)]
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdin is not None
    try:
        for image, duration in zip(images, durations):
            data = np.ascontiguousarray(image).tobytes()
            for _ in range(max(1, int(round(duration * fps)))):
                proc.stdin.write(data)
        proc.stdin.close()
    except BrokenPipeError:
        pass
    err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
    if proc.wait() != 0:
        raise BadInput(f"ffmpeg could not write {path}: {err.strip().splitlines()[-1] if err.strip() else 'failed'}")


class Progress:
    """A progress bar on stderr; on a non-terminal, a plain line every 10 %."""

    def __init__(self, total: int, label: str, stream: Any = None) -> None:
        self.total, self.label = max(1, total), label
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.shown = -1

    def update(self, done: int) -> None:
        fraction = done / self.total
        if self.tty:
            filled = int(fraction * 30)
            self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (30 - filled)}] {done}/{self.total} frames")
            self.stream.flush()
        else:
            tenth = int(fraction * 10)
            if tenth > self.shown:
                self.shown = tenth
                self.stream.write(f"{self.label}: {done}/{self.total} frames ({tenth * 10}%)\n")
                self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()
