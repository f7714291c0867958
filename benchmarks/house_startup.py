"""`navfw --help` and the headline run, this tree against another checkout, side by side.

The 0.3 house moves modules around (smaller rooms, engines out of the plugin folders, layers);
this checks that nothing got slower. Each trial runs both trees back to back in fresh
processes, alternating which goes first, so the machine's load cancels in the ratios:

    python benchmarks/house_startup.py --base /path/to/other/checkout [--repeat 9]

The base checkout is put first on PYTHONPATH (a navfw 0.2 checkout finds its plugin folders
itself); this tree is the installed navfw. Both run from a scratch directory.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

HELP = ["--help"]
HEADLINE = ["run", "--planner", "astar-online", "--controller", "p", "--world", "hw0"]


def wall(args: list[str], base: str | None, cwd: str) -> float:
    """Seconds for one `navfw ARGS` in a fresh interpreter (the base tree when given)."""
    env = dict(os.environ)
    if base:
        env["PYTHONPATH"] = base
    else:
        env.pop("PYTHONPATH", None)
    started = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import sys; from navfw.cli import main; sys.exit(main())",
                    *args, "--out", os.path.join(cwd, "out")] if args[0] == "run" else
                   [sys.executable, "-c", "import sys; from navfw.cli import main; sys.exit(main())",
                    *args], cwd=cwd, env=env, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    return time.perf_counter() - started


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", required=True, help="the checkout to compare against")
    parser.add_argument("--repeat", type=int, default=9)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as cwd:
        for tree in (args.base, None):            # warm the OS cache and each tree's numba cache
            wall(HEADLINE, tree, cwd)
        for name, command in (("navfw --help", HELP), ("headline run", HEADLINE)):
            times: dict[str, list[float]] = {"base": [], "this": []}
            for k in range(args.repeat):
                order = [("base", args.base), ("this", None)]
                for label, tree in (order if k % 2 == 0 else order[::-1]):
                    times[label].append(wall(command, tree, cwd))
            base, this = statistics.median(times["base"]), statistics.median(times["this"])
            print(f"{name:14s} base {base * 1000:7.1f} ms   this {this * 1000:7.1f} ms   "
                  f"this/base {this / base:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
