"""navfw 0.2 import paths of modules that moved in 0.3 still work, warn once, and name the new path."""

from __future__ import annotations

import subprocess
import sys

import pytest

from navfw.moved import MOVED


@pytest.mark.parametrize("old", sorted(MOVED))
def test_old_path_forwards_to_the_same_objects_and_warns_once(old: str) -> None:
    code = f"""
import importlib, warnings
warnings.simplefilter("always")
with warnings.catch_warnings(record=True) as seen:
    old = importlib.import_module({old!r})
    importlib.import_module({old!r})
targets = [importlib.import_module(t) for t in {MOVED[old]!r}]
names = [n for t in targets for n in vars(t) if not n.startswith("_")][:20]
assert all(getattr(old, n) is next(getattr(t, n) for t in targets if hasattr(t, n)) for n in names)
moved = [w for w in seen if issubclass(w.category, FutureWarning) and {old!r} in str(w.message)]
assert len(moved) == 1, [str(w.message) for w in seen]
assert {MOVED[old][0]!r} in str(moved[0].message)
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_a_0_2_subclass_of_an_old_path_is_the_new_class() -> None:
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)
        from navfw.planners.grid import GridPlanner as Old
        from navfw.planners.ompl_planners import OmplPlanner as OldOmpl, RRTstar
    from navfw.grid.planner import GridPlanner
    from navfw.ompl.planner import OmplPlanner

    assert Old is GridPlanner and OldOmpl is OmplPlanner and issubclass(RRTstar, OmplPlanner)
