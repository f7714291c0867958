"""The five plugin kinds, in the one order every listing uses (no imports: the CLI parser
reads this before anything heavy is loaded)."""

KINDS: tuple[str, ...] = ("world", "planner", "robot", "controller", "estimator")


def group(kind: str) -> str:
    """The entry-point group of a kind, e.g. 'navfw.planners'."""
    return f"navfw.{kind}s"
