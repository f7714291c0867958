"""The kit catches contract bugs that matter (tests/kit_bad_plugins.py): a planner whose ties
follow hash(), a world whose polygon check ignores the heading, a world whose motion check
reports contacts on free motions; `navfw check` fails each with a clear line and its slug;
plugin-author mistakes are one-line exit-3 errors; the docs' example plugins pass the kit."""

from __future__ import annotations

import re
import sys
import textwrap
from pathlib import Path

import pytest

from navfw.testing import run_checks
from tests import kit_bad_plugins as bad
from tests.cli_helpers import navfw as navfw_cli
from tests.doc_examples import ROOT, blocks


def outcomes(cls, **params) -> dict[str, tuple[str, str]]:
    return {o.slug: (o.status, o.detail) for o in run_checks(cls, params).outcomes}


def test_hash_tie_breaking_fails_only_the_fresh_process_check():
    found = outcomes(bad.HashTiePlanner)
    failed = {slug for slug, (status, _) in found.items() if status == "fail"}
    assert failed == {"same-plans-fresh-processes"}
    assert "PYTHONHASHSEED" in found["same-plans-fresh-processes"][1]
    assert found["same-seed-same-plan"][0] == "pass"        # one process cannot see it


def test_the_right_stripes_world_passes_and_each_broken_one_fails_its_check():
    good = outcomes(bad.StripesWorld)
    assert all(status != "fail" for status, _ in good.values()), good
    for slug in ("polygon-heading", "contact-pose-collides", "contact-is-first", "contact-not-stricter"):
        assert good[slug][0] == "pass", (slug, good[slug])
    blind = outcomes(bad.HeadingBlindWorld)
    assert blind["polygon-heading"][0] == "fail"
    assert "ignore or misapply the heading" in blind["polygon-heading"][1]
    strict = outcomes(bad.StrictMotionWorld)
    assert strict["contact-not-stricter"][0] == "fail"
    assert "stricter than the poses" in strict["contact-not-stricter"][1]
    assert strict["contact-pose-collides"][0] == "fail"


class LateContactWorld(bad.StripesWorld):
    """Reports the right obstacle but the fraction where the motion leaves it (too late)."""

    def motion_contact(self, a, b, footprint=bad.Disc(0.0)):
        contact = super().motion_contact(a, b, footprint)
        if contact is None or contact.t >= 1.0:
            return contact
        return type(contact)(min(1.0, contact.t + 0.5 * (1.0 - contact.t)), contact.obstacle)


def test_a_contact_reported_too_late_fails_contact_is_first():
    found = outcomes(LateContactWorld)
    assert found["contact-is-first"][0] == "fail"
    assert "already collides" in found["contact-is-first"][1]


def installed(tmp_path: Path, entries: str) -> dict[str, str]:
    """An env whose PYTHONPATH holds a fake distribution with `entries` (entry_points.txt)."""
    site = tmp_path / "site"
    info = site / "navfw_kit_bad-1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: navfw_kit_bad\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(entries)
    return {"PYTHONPATH": f"{site}:{ROOT}"}


BAD_ENTRIES = """[navfw.planners]
hash-tie = tests.kit_bad_plugins:HashTiePlanner
[navfw.worlds]
heading-blind = tests.kit_bad_plugins:HeadingBlindWorld
strict-motion = tests.kit_bad_plugins:StrictMotionWorld
"""


@pytest.mark.parametrize("kind, name, slug, needle", [
    ("planner", "hash-tie", "same-plans-fresh-processes", "different plans in two fresh processes"),
    ("world", "heading-blind", "polygon-heading", "ignore or misapply the heading"),
    ("world", "strict-motion", "contact-not-stricter", "stricter than the poses"),
])
def test_navfw_check_fails_each_bad_plugin_with_one_clear_line(tmp_path, kind, name, slug, needle):
    env = installed(tmp_path, BAD_ENTRIES)
    proc = navfw_cli("check", kind, name, env=env)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    lines = proc.stdout.splitlines()
    line = [x for x in lines if f"[{slug}]" in x]
    assert len(line) == 1 and line[0].startswith("FAIL  ") and needle in line[0], lines
    assert re.fullmatch(rf"{kind} '{name}': \d+ of \d+ checks failed", lines[-1])
    if name == "hash-tie":                     # what --skip does (once: each run is seconds)
        skipped = navfw_cli("check", kind, name, "--skip", slug, env=env)
        assert f"SKIP  " in skipped.stdout and f"[{slug}]: skipped with --skip" in skipped.stdout
        assert skipped.returncode == 0, skipped.stdout


def test_an_unknown_skip_slug_is_one_line_exit_2():
    proc = navfw_cli("check", "planner", "astar", "--skip", "no-such-check")
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "no check of planner 'astar' is called 'no-such-check'" in proc.stderr
    assert "same-plans-fresh-processes" in proc.stderr          # lists the slugs


MISTAKES = '''
from dataclasses import dataclass
import numpy as np
from navfw import Controller, Plan, PlanStatus, Planner, param


@dataclass(frozen=True)
class UndeclaredParams:
    speed: float = 1.0


class Undeclared(Planner):
    """A Params field without param()."""
    Params = UndeclaredParams

    def solve(self, problem):
        return Plan(PlanStatus.NO_PATH)


@dataclass
class ThawedParams:
    speed: float = param(1.0, "speed")


class Thawed(Planner):
    """A Params dataclass that is not frozen."""
    Params = ThawedParams

    def solve(self, problem):
        return Plan(PlanStatus.NO_PATH)


class ArrayOut(Planner):
    """solve() returns the waypoints, not a Plan."""

    def solve(self, problem):
        return np.array([problem.start, problem.goal])


class TupleOut(Controller):
    """command() returns a tuple, not a Command."""

    def command(self, state, target, dt):
        return (0.1, 0.0)
'''


@pytest.mark.parametrize("args, needle", [
    (("check", "planner", "undeclared"),
     "UndeclaredParams.speed is not declared with param(): write `speed: float = param(1.0"),
    (("run", "--planner", "undeclared", "--case", "coarse-a", "--no-save"), "is not declared with param()"),
    (("show", "planner", "thawed"), "Params (ThawedParams) is not frozen: use @dataclass(frozen=True)"),
    (("run", "--planner", "array-out", "--case", "coarse-a", "--no-save"),
     "planner 'array-out': solve() returned ndarray, not a navfw.Plan"),
    (("run", "--controller", "tuple-out", "--case", "coarse-a", "--no-save"),
     "controller 'tuple-out': command() returned tuple, not a navfw.Command: return Command(v, w)"),
])
def test_plugin_author_mistakes_are_one_line_exit_3(tmp_path, args, needle):
    module = tmp_path / "mods"
    module.mkdir()
    (module / "navfw_mistakes.py").write_text(MISTAKES)
    env = installed(tmp_path, "[navfw.planners]\nundeclared = navfw_mistakes:Undeclared\n"
                              "thawed = navfw_mistakes:Thawed\narray-out = navfw_mistakes:ArrayOut\n"
                              "[navfw.controllers]\ntuple-out = navfw_mistakes:TupleOut\n")
    env["PYTHONPATH"] += f":{module}"
    proc = navfw_cli(*args, env=env)
    assert proc.returncode == 3, proc.stdout + proc.stderr
    assert needle in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "Traceback" not in proc.stderr and "internal error" not in proc.stderr


def _doc_plugins(tmp_path: Path, monkeypatch, page: str) -> list[type]:
    """The plugin classes a docs page defines, as one importable module (the fresh-process
    check imports it again in another interpreter)."""
    import importlib

    from navfw.interfaces import Plugin

    code = "\n\n".join(b.code for b in blocks(ROOT / page, language="python") if b.runnable)
    name = "doc_plugins_" + Path(page).stem.replace("-", "_")
    (tmp_path / f"{name}.py").write_text(code)
    monkeypatch.syspath_prepend(str(tmp_path))
    module = importlib.import_module(name)
    monkeypatch.setitem(sys.modules, name, module)           # forgotten after the test
    return [v for v in vars(module).values()
            if isinstance(v, type) and issubclass(v, Plugin) and v.__module__ == name]


@pytest.mark.slow
def test_the_docs_example_plugins_pass_the_kit(tmp_path, monkeypatch):
    found = _doc_plugins(tmp_path, monkeypatch, "docs/plugin-examples.md")
    assert {c.__name__ for c in found} == {"StraightLine", "BoxWorld", "PointRobot", "Bang", "Odometry"}
    for cls in found:
        report = run_checks(cls)
        assert report.ok, "\n".join(report.lines())
        fresh = [o for o in report.outcomes if o.slug == "same-plans-fresh-processes"]
        assert all(o.status == "pass" for o in fresh)         # really ran in fresh processes


def test_the_plugin_guide_shows_what_check_prints_today():
    """The guide's `navfw check planner demo` transcript counts the checks a planner gets."""
    text = (ROOT / "docs/plugin-guide.md").read_text()
    count = len(run_checks(bad.HashTiePlanner).outcomes)
    assert f"planner 'demo': all {count} checks passed" in text
    assert "PASS  same seed, same plans in two fresh processes [same-plans-fresh-processes]" in text
    assert textwrap.dedent("--skip SLUG") in text
