"""The plugin kinds, in the one order every listing uses (no imports: the CLI parser
reads this before anything heavy is loaded)."""

#: The kinds a run is built from (one instance of each per run, --set KIND.KEY=VALUE).
RUN_KINDS: tuple[str, ...] = ("world", "planner", "robot", "controller", "estimator")
#: Every plugin kind: the run's, the metrics computed on every finished run, and the path
#: smoothers a run or bench entry may apply after planning.
KINDS: tuple[str, ...] = RUN_KINDS + ("metric", "smoother")


def group(kind: str) -> str:
    """The entry-point group of a kind, e.g. 'navfw.planners'."""
    return f"navfw.{kind}s"

#: The plugin each kind defaults to, the one table every default is read from (the runner,
#: the CLI's help, scenario files, bench configs and tasks, `navfw compare`).
DEFAULT_PLUGINS: dict[str, str] = {"world": "hw0", "planner": "astar", "robot": "unicycle",
                                   "controller": "p", "estimator": "truth"}
