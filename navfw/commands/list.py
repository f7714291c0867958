"""List every installed plugin of every kind, with its distribution; broken ones say why."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("kind", nargs="?", help="only this kind (world, planner, robot, controller, estimator)")


def main(args: argparse.Namespace) -> int:
    from navfw import registry

    kinds = [registry.check_kind(args.kind)] if args.kind else list(registry.GROUPS)
    broken = 0
    for kind in kinds:
        infos = [registry.describe(kind, name) for name in registry.names(kind)]
        print(f"{kind}s ({registry.GROUPS[kind]}):")
        if not infos:
            print("  (none installed)")
        width = max((len(i.name) for i in infos), default=0)
        for info in infos:
            if info.broken:
                broken += 1
                print(f"  {info.name:<{width}}  BROKEN: {info.error}  [{info.distribution}]")
            else:
                print(f"  {info.name:<{width}}  {info.summary}  [{info.distribution}]")
    if broken:
        print(f"\n{broken} plugin(s) failed to load; the others work.")
    return 0
