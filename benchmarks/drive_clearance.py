"""Do the README's and the examples' driven runs reach their goal without collision, seed after seed?

Runs each command below (the README's commands with a controller, each example scene's and
scenario's own command, the door scene with rrtstar) as a user would, `navfw run ... --seed S`
in a fresh process per run (OMPL seeds once per process), with the robot's default noise, and
prints per command how many seeds reached the goal, collided, or ended otherwise:

    python benchmarks/drive_clearance.py [--seeds 8] [--only door] [--extra world.inflation=0.1]

`--extra` appends `--set` values to the scene/svg commands (to measure a candidate default;
a later `--set` wins, so `--extra world.inflation=0` measures the SVG commands without theirs).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOOR = ["--world", "scene", "--set", "world.file=examples/scenes/door.toml", "--start", "1,1",
        "--goal", "9,7"]
SVG = ["--world", "svg", "--set", "world.file=examples/svg/parking.svg", "--set", "world.scale=0.05",
       "--set", "world.clearance=0.1", "--start", "1,3.2", "--goal", "9.4,7"]
ROOMS = ["--world", "svg", "--set", "world.file=examples/svg/rooms.svg", "--set", "world.scale=0.01",
         "--set", "world.clearance=0.1", "--start", "1,1", "--goal", "11,7"]

#: Sampling planners stop on an iteration count, not the 1 s default, so that a loaded machine
#: measures the same plans (the README's rrtstar command on hw0 keeps its defaults).
ITERATIONS = ["--set", "planner.iterations=1500", "--set", "planner.time_limit=120"]

#: (label, navfw run arguments, is it a geometric-world command --extra applies to). The rows
#: whose label starts with "probe" are not commands the docs give: the P controller following
#: RRT-Connect's sharp corners (it turns at full speed, so it swings wide even without noise)
#: or a 0.15 m robot through the 0.6 m door, measured and reported (docs/worlds.md,
#: "Inflation") but not claimed collision-free.
COMMANDS = [
    ("readme headline", ["--planner", "astar-online", "--controller", "p", "--world", "hw0"], False),
    ("readme rrtstar fine-c", ["--planner", "rrtstar", "--controller", "p", "--case", "fine-c"], False),
    ("readme perturb fine-b", ["--planner", "astar", "--controller", "p", "--case", "fine-b",
                               "--perturb", "15:0,-1.2"], False),
    ("readme hybrid fine-c", ["--planner", "hybrid-astar", "--robot", "bicycle", "--controller",
                              "pure-pursuit", "--case", "fine-c"], False),
    ("readme door astar", DOOR + ["--planner", "astar", "--controller", "p", "--set",
                                  "robot.radius=0.15"], True),
    ("probe door rrtstar r=0.15", DOOR + ["--planner", "rrtstar", "--controller", "p", "--set",
                                    "robot.radius=0.15"] + ITERATIONS, True),
    ("door rrtstar p", DOOR + ["--planner", "rrtstar", "--controller", "p"] + ITERATIONS, True),
    ("door rrtstar pure-pursuit", DOOR + ["--planner", "rrtstar", "--controller", "pure-pursuit"]
     + ITERATIONS, True),
    ("door rrtconnect pure-pursuit", DOOR + ["--planner", "rrtconnect", "--controller",
                                             "pure-pursuit"] + ITERATIONS, True),
    ("door astar pure-pursuit", DOOR + ["--planner", "astar", "--controller", "pure-pursuit"], True),
    ("probe door rrtconnect p", DOOR + ["--planner", "rrtconnect", "--controller", "p"] + ITERATIONS,
     True),
    ("readme office scenario", ["examples/office/office.toml"], False),
    ("worlds hw0-fcl fine-b", ["--world", "hw0-fcl", "--planner", "astar", "--controller", "p",
                               "--case", "fine-b"], False),
    ("scene parking", ["--world", "scene", "--set", "world.file=examples/scenes/parking.toml",
                       "--case", "park", "--planner", "hybrid-astar", "--robot", "bicycle",
                       "--controller", "pure-pursuit"], True),
    ("scene uturn", ["--world", "scene", "--set", "world.file=examples/scenes/uturn.toml",
                     "--case", "uturn", "--planner", "hybrid-astar", "--robot", "bicycle",
                     "--controller", "pure-pursuit"], True),
    ("svg parking astar", SVG + ["--planner", "astar", "--controller", "p", "--set",
                                 "robot.radius=0.2"], True),
    ("probe svg parking rrtstar", SVG + ["--planner", "rrtstar", "--controller", "p", "--set",
                                         "robot.radius=0.2"] + ITERATIONS, True),
    ("svg rooms astar", ROOMS + ["--planner", "astar", "--controller", "p", "--set",
                                 "robot.radius=0.2"], True),
]


def run_once(args: list[str], seed: int) -> tuple[str, str]:
    """(status, detail) of one `navfw run` with `seed` (its summary's status line)."""
    proc = subprocess.run([sys.executable, "-m", "navfw.cli", "run", *args, "--seed", str(seed),
                           "--no-save"], cwd=ROOT, capture_output=True, text=True,
                          env={**os.environ, "MPLBACKEND": "Agg"})
    for line in proc.stdout.splitlines():
        if line.startswith("status"):
            words = line.split(None, 2)
            return words[1], (words[2] if len(words) > 2 else "")
    lines = proc.stderr.strip().splitlines()
    return f"exit-{proc.returncode}", lines[-1] if lines else ""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--only", default="", help="run only the commands whose label has this")
    parser.add_argument("--extra", action="append", default=[], help="--set KEY=VALUE for scene/svg commands")
    opts = parser.parse_args()
    print(f"{'command':28s} {'reached':>7s} {'collision':>9s} {'other':>5s}  collided seeds / other statuses")
    total_collisions = 0
    for label, args, geometric in COMMANDS:
        if opts.only and opts.only not in label:
            continue
        if geometric:
            for item in opts.extra:
                args = args + ["--set", item]
        outcomes = [run_once(args, seed) for seed in range(opts.seeds)]
        reached = sum(s == "reached" for s, _ in outcomes)
        hits = [seed for seed, (s, _) in enumerate(outcomes) if s == "collision"]
        other = sorted({s for s, _ in outcomes if s not in ("reached", "collision")})
        total_collisions += len(hits)
        print(f"{label:28s} {reached:7d} {len(hits):9d} {opts.seeds - reached - len(hits):5d}  "
              f"{hits or ''} {other or ''}", flush=True)
    print(f"collisions in total: {total_collisions}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
