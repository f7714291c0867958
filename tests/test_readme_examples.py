"""The README's Python examples run as written (plugin guide and API)."""

from __future__ import annotations

import json
import re

import numpy as np

from tests.cli_helpers import ROOT


def _blocks(section: str) -> list[str]:
    text = (ROOT / "README.md").read_text()
    body = text.split(f"## {section}\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", body, flags=re.S)


def test_plugin_guide_examples_work_together(tmp_path, monkeypatch):
    import navfw
    from navfw.noise import streams
    from navfw.types import PlanStatus, Target

    planner_src, others_src = _blocks("Writing a plugin")
    ns: dict = {}
    exec(compile(planner_src, "README planner", "exec"), ns)
    exec(compile(others_src, "README others", "exec"), ns)
    world = navfw.create("world", "hw0")
    straight = ns["StraightLine"]()
    assert straight.plan(world, (2.45, -3.55), (2.45, -4.05)).status is PlanStatus.SOLVED
    assert straight.plan(world, (2.45, -3.55), (0.95, -1.55)).status is PlanStatus.NO_PATH

    box = ns["BoxWorld"](size=20)
    plan = navfw.create("planner", "astar").plan(box, (0.25, 0.25), (1.75, 0.25))
    assert plan.solved and plan.length > 1.5   # it must go round the wall
    robot, controller, est = ns["PointRobot"](), ns["Bang"](), ns["Odometry"]()
    noise = streams(0, ("r",))["r"]
    state = robot.initial_state((0.25, 0.25), heading=0.0)
    estimate = est.reset(box, robot, state, noise)
    for _ in range(40):
        command = controller.command(estimate, Target((1.0, 1.5)), robot.dt)
        state = robot.step(state, command, noise)
        estimate = est.update(state, command, noise)
    assert np.hypot(state.x - 1.0, state.y - 1.5) < 0.05


def test_api_example_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (api,) = _blocks("Python API")
    ns: dict = {}
    exec(compile(api, "README api", "exec"), ns)
    # The example's run must succeed, not merely leave a file behind.
    assert ns["plan"].solved and ns["result"].status == "reached"
    saved = json.loads((tmp_path / "result.json").read_text())
    assert saved["status"] == "reached" and saved["replans"] >= 1
