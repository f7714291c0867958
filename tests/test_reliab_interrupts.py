"""Ctrl-C at any moment ends a run with exit 130: held through native imports, never lost, never
reported as "killed by SIGINT" (navfw.interrupts, navfw.cli)."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap

import pytest

from navfw.interrupts import held_interrupts
from tests.cli_helpers import ROOT


def test_a_ctrl_c_inside_the_hold_is_delivered_when_it_ends():
    reached_the_end = False
    with pytest.raises(KeyboardInterrupt), held_interrupts():
        signal.raise_signal(signal.SIGINT)
        reached_the_end = True              # not raised in the middle of the held code
    assert reached_the_end
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_the_hold_leaves_an_ignored_signal_ignored_and_nests():
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with held_interrupts():
            with held_interrupts():
                assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
            signal.raise_signal(signal.SIGINT)      # ignored, as before the hold
    finally:
        signal.signal(signal.SIGINT, previous)


def test_a_recorded_ctrl_c_reaches_the_handler_in_place_after_the_hold():
    seen = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: seen.append(signum))
    try:
        with held_interrupts():
            signal.raise_signal(signal.SIGINT)
            assert seen == []
        assert seen == [signal.SIGINT]
    finally:
        signal.signal(signal.SIGINT, previous)


_DURING_IMPORT = """
import importlib.abc, signal, sys
sys.path.insert(0, {root!r})
TARGET = {target!r}

class CtrlCDuringImport(importlib.abc.MetaPathFinder):
    # a Ctrl-C arriving while `TARGET` (a module the native import loads) is being imported
    def find_spec(self, name, path=None, target=None):
        if name == TARGET:
            sys.meta_path.remove(self)
            signal.raise_signal(signal.SIGINT)
        return None

sys.meta_path.insert(0, CtrlCDuringImport())
{importer}
try:
    load()
except KeyboardInterrupt:
    print("interrupted after the import" if {module!r} in sys.modules else "interrupted mid-import")
"""


@pytest.mark.parametrize("module, target, importer", [
    ("ompl", "ompl.control", "from navfw.ompl.discovery import modules as load"),
    ("numba", "numba.core", "from navfw.grid.jit import import_numba as load"),
    ("fcl", "fcl.fcl", "from navfw.fcl.index import FclIndex\nload = lambda: FclIndex(())"),
])
def test_navfw_holds_a_ctrl_c_through_the_native_imports(module, target, importer):
    # Unheld, a Ctrl-C inside these imports aborted the process (ompl: nanobind's module set-up)
    # or was lost (numba: numpy.random's Cython set-up) in 1 run of 25-50.
    script = _DURING_IMPORT.format(root=str(ROOT), target=target, module=module, importer=importer)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120, cwd=ROOT, check=False)
    assert done.stdout.strip() == "interrupted after the import", done.stderr[-600:]


def test_a_ctrl_c_caught_inside_a_string_eval_still_exits_130(tmp_path):
    # CPython kills the process with SIGINT at exit after a KeyboardInterrupt left a string
    # eval (namedtuple's class building, while numba imports), although navfw handled it. Run
    # with -m, as the `navfw` script and `python -m navfw.cli` run (an exit through -c differs).
    (tmp_path / "interrupted_in_an_eval.py").write_text(textwrap.dedent(f"""
        import importlib, sys
        sys.path.insert(0, {str(ROOT)!r})
        import navfw.cli
        listing = importlib.import_module("navfw.commands.list")

        def interrupted_in_an_eval(args):
            eval("(_ for _ in ()).throw(KeyboardInterrupt)")

        listing.main = interrupted_in_an_eval
        sys.exit(navfw.cli.main(["list"]))
    """))
    done = subprocess.run([sys.executable, "-m", "interrupted_in_an_eval"], capture_output=True,
                          text=True, timeout=60, cwd=tmp_path, check=False)
    assert done.returncode == 130, (done.returncode, done.stderr[-400:])
    assert done.stderr.strip() == "navfw: interrupted"


def _swallowed_ctrl_c() -> None:
    """A Ctrl-C raised inside a ctypes callback, which Python drops ("Exception ignored on calling
    ctypes callback function"), as it did inside llvmlite while numba loaded a cached kernel."""
    import ctypes

    ctypes.CFUNCTYPE(None)(lambda: signal.raise_signal(signal.SIGINT))()


@pytest.fixture
def cli_handlers():
    from navfw import interrupts

    previous = interrupts.install()
    yield interrupts
    interrupts.restore(previous)
    assert not interrupts.pending()     # the command is over: its interrupt is forgotten


def test_an_interrupt_native_code_swallowed_is_raised_at_the_next_checkpoint(cli_handlers):
    _swallowed_ctrl_c()                                   # lost: the code after it runs on
    assert cli_handlers.pending()
    with pytest.raises(KeyboardInterrupt):
        cli_handlers.raise_if_pending()


def test_a_run_whose_warm_up_swallowed_a_ctrl_c_stops_before_planning(cli_handlers, monkeypatch):
    from navfw.pipeline import PluginChoice, RunConfig
    from navfw.runner import build, run_pipeline

    pipeline = build(RunConfig(world=PluginChoice("hw0"), planner=PluginChoice("astar"),
                               case="fine-a", mode="plan"))
    planned = []
    monkeypatch.setattr(pipeline.planner, "warm_up", lambda world: _swallowed_ctrl_c())
    monkeypatch.setattr(pipeline.planner, "plan_problem", lambda problem: planned.append(problem))
    with pytest.raises(KeyboardInterrupt):
        run_pipeline(pipeline)
    assert planned == []


def test_a_ctrl_c_swallowed_after_the_last_checkpoint_still_ends_the_command_with_130(
        monkeypatch, capsys):
    import importlib

    import navfw.cli

    listing = importlib.import_module("navfw.commands.list")

    def swallows_one_and_finishes(args):
        _swallowed_ctrl_c()
        return 0

    monkeypatch.setattr(listing, "main", swallows_one_and_finishes)
    assert navfw.cli.main(["list"]) == 130
    assert capsys.readouterr().err.strip() == "navfw: interrupted"
