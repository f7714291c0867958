"""Check one installed plugin against what navfw relies on (the conformance kit, navfw.testing).

Prints one line per check (PASS, FAIL with what was wrong, SKIP with why) and exits 0 when
every check passes, 1 when one fails, 2 for an unknown kind or name or unusable parameters.
"""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from navfw.kinds import KINDS

    parser.add_argument("kind", help=", ".join(KINDS))
    parser.add_argument("name", help="the plugin's registered name")
    parser.add_argument("--set", dest="sets", action="append", metavar="NAME=VALUE", default=[],
                        help="a parameter of the checked plugin (repeatable), e.g. file=map.map")
    parser.add_argument("--skip", dest="skips", action="append", metavar="SLUG", default=[],
                        help="skip the check with this id (the [slug] after its name; repeatable), "
                             "e.g. --skip same-plans-fresh-processes")


def main(args: argparse.Namespace) -> int:
    from navfw import errors, registry

    kind = registry.check_kind(args.kind)
    cls = registry.load(kind, args.name)
    params = parse_params(args.sets, kind)

    from navfw.testing.check import run_checks
    from navfw.testing.options import options_for

    usable(cls, kind, dict(options_for(cls, params, None).params))
    report = run_checks(cls, params, skip={slug: "skipped with --skip" for slug in args.skips})
    for line in report.lines():
        print(line)
    failed = len(report.failures)
    total = len(report.outcomes)
    if failed:
        print(f"{report.label}: {failed} of {total} checks failed")
        return errors.EXIT_FAILED
    print(f"{report.label}: all {total} checks passed")
    return errors.EXIT_OK


def parse_params(items: list[str], kind: str) -> dict[str, str]:
    """['file=m.map', 'world.inflation=0.2'] -> {'file': 'm.map', 'inflation': '0.2'}."""
    from navfw.errors import BadInput

    params: dict[str, str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        key = key.strip().removeprefix(f"{kind}.")
        if not sep or not key:
            raise BadInput(f"--set {item!r}: expected NAME=VALUE, e.g. --set time_limit=2")
        params[key] = value.strip()
    return params


def usable(cls: type, kind: str, params: dict) -> None:
    """Raise BadInput (exit 2) when the plugin cannot even be set up with these parameters,
    e.g. a world that needs a file: that is a missing input, not a broken contract."""
    from navfw.errors import BadInput

    try:
        instance = cls(**params)
        if kind == "world":
            _ = instance.bounds
    except BadInput as exc:
        hint = "" if params else " (give its parameters with --set NAME=VALUE)"
        raise BadInput(f"cannot set up {cls.label()} to check it: {exc}{hint}") from None
    except Exception:
        return                  # a crash is a finding: the checks report it
