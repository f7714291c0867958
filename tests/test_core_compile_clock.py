"""Compiling kernels is not planning: the planning clock, the runner's deadline and the recorded
planning time leave numba's compile time out (a first run on a fresh install is no timeout)."""

from __future__ import annotations

import time

import numpy as np
import pytest

from navfw import compile_clock
from navfw.deadline import DeadlinePassed, deadline
from navfw.grid.jit import import_numba
from navfw.interfaces import Planner
from navfw.types import Plan, PlanStatus


def fake_compile(seconds: float) -> None:
    compile_clock.compile_started()
    compile_clock.compile_started()          # a nested compilation counts once
    time.sleep(seconds)
    compile_clock.compile_ended()
    compile_clock.compile_ended()


def test_the_planning_clock_stands_still_while_a_kernel_compiles():
    before_clock, before_total = compile_clock.planning_clock(), compile_clock.compile_seconds()
    fake_compile(0.2)
    assert compile_clock.compile_seconds() - before_total == pytest.approx(0.2, abs=0.05)
    assert compile_clock.planning_clock() - before_clock < 0.05
    assert not compile_clock.compiling()


def test_the_deadline_waits_for_compilation_and_still_stops_a_runaway():
    started = time.perf_counter()
    with deadline(0.1):
        fake_compile(0.3)               # past the bound, but compiling: not stopped
    assert time.perf_counter() - started >= 0.3
    with pytest.raises(DeadlinePassed):
        with deadline(0.1):
            fake_compile(0.15)
            time.sleep(1.0)             # real work past bound + compile time: stopped
    assert time.perf_counter() - started < 1.2


def test_a_plan_that_compiles_records_its_compile_time_apart():
    numba = import_numba()

    @numba.njit(cache=False)
    def total(values):              # a new function: compiled in the plan
        out = 0.0
        for v in values:
            out += v
        return out

    class Compiling(Planner):
        def solve(self, problem):
            total(np.ones(3))
            return Plan(PlanStatus.SOLVED, np.array([problem.start[:2], problem.goal[:2]]), 1.0)


    from navfw.grid.world import GridLayers, GridWorld
    from navfw.occupancy import OccupancyGrid

    class Empty(GridWorld):
        def build_layers(self):
            grid = OccupancyGrid(np.zeros((10, 10), dtype=bool), 0.0, 0.0, 0.1)
            return GridLayers(grid, grid)

    started = time.perf_counter()
    plan = Compiling().plan(Empty(), (0.1, 0.1), (0.8, 0.8))
    wall = time.perf_counter() - started
    assert plan.solved
    assert plan.stats.extra["compile_s"] > 0.01
    assert plan.stats.time_s + plan.stats.extra["compile_s"] <= wall + 1e-3
    assert plan.stats.time_s < plan.stats.extra["compile_s"]


def test_the_run_summary_says_how_long_kernels_compiled(monkeypatch):
    from navfw.commands import run as run_command

    monkeypatch.setattr(compile_clock, "compile_seconds", lambda: 0.0)
    assert run_command._compiled_line() == []
    monkeypatch.setattr(compile_clock, "compile_seconds", lambda: 12.34)
    (line,) = run_command._compiled_line()
    assert line.startswith("compiled      12.3 s of navfw kernels") and "not planning time" in line
