"""Every built-in plugin passes the conformance kit (navfw.testing), the checks third-party
plugins are held to; worlds that need a file are checked on small files made here."""

from __future__ import annotations

from pathlib import Path

import pytest

import navfw
from navfw.testing import check_plugin, plugin_params

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

MOVINGAI = """type octile
height 8
width 10
map
..........
..........
....@@....
....@@....
..........
.@@.......
..........
..........
"""


def world_params(name: str, tmp_path: Path) -> dict:
    """Parameters a world needs before it can be checked (its map file)."""
    if name == "movingai":
        path = tmp_path / "small.map"
        path.write_text(MOVINGAI)
        return {"file": str(path)}
    if name == "rosmap":
        return {"yaml": str(EXAMPLES / "office" / "office.yaml")}
    if name == "image":
        return {"file": str(EXAMPLES / "office" / "office.pgm"), "resolution": 0.05}
    if name == "scene":
        return {"file": str(EXAMPLES / "scenes" / "door.toml")}
    if name == "svg":
        return {"file": str(EXAMPLES / "svg" / "parking.svg"), "scale": 0.05}
    return {}


#: Planners whose fresh-process check (two interpreters each, ~2 s) runs in the default test run;
#: the slow run checks every other planner so.
FRESH_IN_DEFAULT_RUN = {"astar"}
FRESH = "same-plans-fresh-processes"
#: Plugins whose whole conformance check takes over 5 s on 2 cores: checked in the slow run.
SLOW_CONFORMANCE = {("planner", "lattice")}


def conformance_params() -> list:
    """plugin_params("navfw"), those in SLOW_CONFORMANCE marked slow."""
    return [pytest.param(*p.values, id=p.id, marks=pytest.mark.slow)
            if tuple(p.values) in SLOW_CONFORMANCE else p for p in plugin_params("navfw")]


@pytest.mark.parametrize("kind, name", conformance_params())
def test_builtin_plugin_passes_the_conformance_kit(kind, name, tmp_path):
    params = world_params(name, tmp_path) if kind == "world" else {}
    skip = None
    if kind == "planner" and name not in FRESH_IN_DEFAULT_RUN:
        skip = {FRESH: "checked in the slow run (test_every_builtin_planner_plans_alike_in_fresh_processes)"}
    report = check_plugin(navfw.load(kind, name), params, skip=skip)
    assert report.ok and len(report.outcomes) >= 9


@pytest.mark.slow
@pytest.mark.parametrize("kind, name", [p for p in plugin_params("navfw") if p.values[0] == "planner"
                                        and p.values[1] not in FRESH_IN_DEFAULT_RUN])
def test_every_builtin_planner_plans_alike_in_fresh_processes(kind, name):
    """`navfw check`'s fresh-process check for every other built-in planner (two interpreters
    per planner, with different PYTHONHASHSEED)."""
    from navfw.testing.check import slugs

    cls = navfw.load(kind, name)
    # every other check is the default run's; construction stays, the fresh-process check needs it
    skip = {slug: "the default run checks it" for slug in slugs(cls)
            if slug not in (FRESH, "concrete-subclass", "params-only-constructor", "constructs")}
    report = check_plugin(cls, skip=skip)
    fresh = [o for o in report.outcomes if o.slug == FRESH]
    assert len(fresh) == 1 and fresh[0].status in ("pass", "skip"), report.lines()


def test_every_builtin_kind_is_in_the_parametrized_list():
    kinds = {p.values[0] for p in plugin_params("navfw")}
    assert kinds == {"world", "planner", "robot", "controller", "estimator", "metric", "smoother"}
    with pytest.raises(LookupError, match="not installed"):
        plugin_params("no-such-distribution-xyz")


def test_the_kit_ships_in_the_wheel():
    import tomllib

    root = Path(__file__).resolve().parent.parent
    packages = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    inside = {"navfw." + p.parent.name for p in (root / "navfw").glob("*/__init__.py")}
    assert "navfw.testing" in packages and inside <= set(packages), sorted(inside - set(packages))
