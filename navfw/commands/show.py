"""Show one plugin: what it is, its parameters (type, default, help) and, for worlds, its cases."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("kind", help="world, planner, robot, controller or estimator")
    parser.add_argument("name", help="the plugin's registered name")


def main(args: argparse.Namespace) -> int:
    from navfw import registry

    cls = registry.load(registry.check_kind(args.kind), args.name)
    info = registry.describe(args.kind, args.name)
    print(f"{args.kind} {args.name}: {cls.summary()}")
    print(f"  from {info.distribution} ({info.target})")
    specs = cls.param_specs()
    prefix = f"metric.{args.name}" if args.kind == "metric" else args.kind
    print(f"parameters (set with --set {prefix}.NAME=VALUE):" if specs else "parameters: none")
    rows = [(s.name, s.describe_type(), _default(s.default), s.help) for s in specs]
    widths = [max((len(r[i]) for r in rows), default=0) for i in range(3)]
    for name, kind, default, text in rows:
        print(f"  {name:<{widths[0]}}  {kind:<{widths[1]}}  default {default:<{widths[2]}}  {text}")
    cases = getattr(cls, "cases", None)
    if cases:
        print("cases (--case NAME):")
        for name, case in cases.items():
            extra = ", ".join(f"{k}={v}" for k, v in case.world_params.items())
            mark = " (default)" if name == getattr(cls, "default_case", None) else ""
            print(f"  {name:<10} start {_pose(case.start)} goal {_pose(case.goal)}  {extra}{mark}")
    return 0


def _pose(pose) -> str:
    """(x, y) or (x, y, theta) as the run summary prints it, not Pose's repr (17 digits)."""
    values = list(pose)[:2]
    theta = getattr(pose, "theta", None)
    if theta is None and len(pose) > 2:
        theta = pose[2]
    if theta is not None:
        values.append(theta)
    return "(" + ", ".join(f"{float(v):g}" for v in values) + ")"


def _default(value: object) -> str:
    if value == "":
        return '""'  # an empty string (e.g. a file the user must give) would print as nothing
    return "none" if value is None else f"{value:g}" if isinstance(value, float) else str(value)
