"""How long the headline run's animation takes at the default settings (the budget is 30 s).

Measures, in one process: the run itself, the GIF at default settings, and the same GIF
drawn without blitting (a full figure redraw per frame), and prints the ratios.
Usage: python benchmarks/animation_time.py
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from navfw.viz import animation
from navfw.viz.animation import AnimationOptions, animate, view_of_result
from navfw.runner import Perturb, PluginChoice, RunConfig, run


def full_redraw(view, path, options):
    """The same frames with canvas.draw() per frame: the naive way, for comparison."""
    canvas = animation._Canvas(view, options)
    frames = animation.schedule(view, options)
    for artist in (canvas.tree, canvas.plan, canvas.traj, canvas.replans, canvas.waypoint,
                   canvas.robot, canvas.heading, canvas.status):
        artist.set_animated(False)
    images = []
    for frame in frames:
        canvas.render(frame)
        canvas.fig.canvas.draw()
        images.append(np.asarray(canvas.fig.canvas.buffer_rgba())[:, :, :3].copy())
    canvas.close()
    animation._write_gif(images, [0.07] * len(images), path)
    return len(images)


def main() -> None:
    t0 = time.perf_counter()
    result = run(RunConfig(planner=PluginChoice("astar-online"), controller=PluginChoice("p"),
                           perturb=Perturb(15, 0.0, -1.2)))
    t_run = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        view = view_of_result(result)
        t0 = time.perf_counter()
        info = animate(view, Path(tmp) / "a.gif", progress=False)
        t_anim = time.perf_counter() - t0
        size = (Path(tmp) / "a.gif").stat().st_size
        t0 = time.perf_counter()
        full_redraw(view, Path(tmp) / "b.gif", AnimationOptions())
        t_full = time.perf_counter() - t0
    print(f"run (simulate {len(result.trajectory)} steps)   {t_run:6.2f} s")
    print(f"animation, default settings       {t_anim:6.2f} s  ({len(info.frames)} frames, "
          f"{info.size[0]}x{info.size[1]} px, {size / 1e6:.2f} MB)  budget 30 s: {t_anim / 30:.1%} of it")
    print(f"same frames, full redraw          {t_full:6.2f} s  (blitting is {t_full / t_anim:.1f}x faster)")


if __name__ == "__main__":
    main()
