"""The five plugin kinds, in the one order every listing uses (no imports: the CLI parser
reads this before anything heavy is loaded)."""

KINDS: tuple[str, ...] = ("world", "planner", "robot", "controller", "estimator")


def group(kind: str) -> str:
    """The entry-point group of a kind, e.g. 'navfw.planners'."""
    return f"navfw.{kind}s"

#: The plugin each kind defaults to, the one table every default is read from (the runner,
#: the CLI's help, scenario files, bench configs and tasks, `navfw compare`).
DEFAULT_PLUGINS: dict[str, str] = {"world": "hw0", "planner": "astar", "robot": "unicycle",
                                   "controller": "p", "estimator": "truth"}
