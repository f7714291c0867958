"""The examples of README.md and docs/*.md run as written, and say what they claim.

Every block marked `<!-- runnable -->` runs (tests/doc_examples.py); the pages whose examples
make claims beyond "it runs" (the plugin examples, the Python API, the FCL worlds) are run by
the tests below that check those claims, the others by test_runnable_examples.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import navfw

from tests.doc_examples import ROOT, doc_files, run_page, runnable_blocks

#: Pages whose runnable blocks a dedicated test runs and checks (here or in test_fcl_readme.py).
CHECKED_BY_OWN_TEST = {"docs/plugin-examples.md", "docs/python-api.md", "docs/worlds.md"}


def _pages_with_examples() -> list[str]:
    return [str(p.relative_to(ROOT)) for p in doc_files() if runnable_blocks(p)]


def test_the_documentation_has_runnable_examples():
    """The marker is in use where it matters (so the tests below cannot pass on nothing)."""
    pages = set(_pages_with_examples())
    assert CHECKED_BY_OWN_TEST <= pages
    assert {"docs/running.md", "docs/planners.md"} <= pages


#: Pages whose examples take over 5 s to run on 2 cores: checked in the slow run.
SLOW_PAGES = {"docs/running.md"}


@pytest.mark.parametrize("page", [pytest.param(p, marks=pytest.mark.slow) if p in SLOW_PAGES else p
                                  for p in _pages_with_examples() if p not in CHECKED_BY_OWN_TEST])
def test_runnable_examples(page, tmp_path, monkeypatch):
    run_page(ROOT / page, tmp_path, monkeypatch)


def test_plugin_examples_work_together(tmp_path, monkeypatch):
    import navfw
    from navfw.noise import streams
    from navfw.types import PlanStatus, Target

    ns = run_page(ROOT / "docs/plugin-examples.md", tmp_path, monkeypatch)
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


def test_api_example_runs_and_its_run_reaches_the_goal(tmp_path, monkeypatch, capsys):
    try:
        ns = run_page(ROOT / "docs/python-api.md", tmp_path, monkeypatch)
        assert navfw.load("planner", "beeline") is ns["Beeline"]      # registered by the page
    finally:
        navfw.unregister("planner", "beeline")
    printed = capsys.readouterr().out
    assert "planned\n{'name': 'beeline', 'params': {'time_limit': 2.0}}" in printed
    assert "from this process (navfw.register)" in printed
    assert ns["plan"].solved and ns["plan"].cost > 0
    saved = json.loads((tmp_path / "result.json").read_text())
    assert ns["result"].status == "reached"
    assert saved["status"] == "reached" and saved["replans"] == ns["result"].replans >= 1
    assert saved["inputs"]["case"] == "fine-b" and saved["inputs"]["seed"] == 3


def test_results_page_lists_exactly_the_keys_a_run_writes():
    """docs/results.md's table of result.json keys matches what a run writes."""
    import re

    from navfw.runner import PluginChoice, RunConfig, run

    written = set(run(RunConfig(planner=PluginChoice("astar"), case="coarse-a")).to_dict())
    table = (ROOT / "docs/results.md").read_text().split("| key | meaning |", 1)[1]
    documented = {key for row in table.splitlines() if row.startswith("| `")
                  for key in re.findall(r"`(\w+)`", row.split("|")[1])}
    assert written - documented == set(), (
        f"result.json has keys docs/results.md does not describe: {sorted(written - documented)}; "
        "add a row for each to its table")
    assert documented - written == set(), (
        f"docs/results.md describes keys a run no longer writes: {sorted(documented - written)}")


def _slug(heading: str) -> str:
    """Python-Markdown's default heading id (what mkdocs and the links use)."""
    import re
    import unicodedata

    text = unicodedata.normalize("NFKD", heading).encode("ascii", "ignore").decode()
    text = re.sub(r"[^\w\s-]", "", text).strip().lower()
    return re.sub(r"[-\s]+", "-", text)


def test_readme_links_point_at_existing_pages_and_headings():
    """The README is not part of the strict site build, so its links are checked here."""
    import re

    text = (ROOT / "README.md").read_text()
    links = re.findall(r"\]\(([^)\s]+)\)", text)
    local = [link for link in links if not re.match(r"[a-z]+:", link)]
    assert len(local) >= 10
    for link in local:
        target, _, anchor = link.partition("#")
        path = ROOT / target
        assert path.is_file(), f"README links to {link}, which does not exist"
        if anchor:
            headings = re.findall(r"^#+ (.+?)\s*$", path.read_text(), re.M)
            assert anchor in {_slug(h) for h in headings}, f"README links to {link}: no such heading"


def test_ci_runs_the_readme_set_up_commands():
    """README's two set-up commands are the ones .ci/run runs (CI adds only an --out folder)."""
    from tests.doc_examples import blocks

    install, tests = [b.code.strip() for b in blocks(ROOT / "README.md", section="Install and run",
                                                     language="bash")]
    ci = [line.strip() for line in (ROOT / ".ci/run").read_text().splitlines()]
    assert install + " --out .ci-out" in ci
    assert tests in ci


def test_readme_plugin_table_lists_every_built_in_plugin():
    """README's table of plugins names exactly the entry points navfw's pyproject.toml declares."""
    import re
    import tomllib

    groups = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["entry-points"]
    declared = {(group.removeprefix("navfw.").removesuffix("s"), name)
                for group, names in groups.items() if group.startswith("navfw.") for name in names}
    section = (ROOT / "README.md").read_text().split("## Built-in plugins\n", 1)[1].split("\n## ", 1)[0]
    listed = {(row.split("|")[1].strip(), name) for row in section.splitlines()
              if re.match(r"\| (world|planner|robot|controller|estimator|metric|smoother) \|", row)
              for name in re.findall(r"`([\w-]+)`", row.split("|")[2])}
    assert declared - listed == set(), (
        f"README.md's 'Built-in plugins' table lacks {sorted(declared - listed)}: add them (one line "
        "per plugin or family)")
    assert listed - declared == set(), (
        f"README.md's 'Built-in plugins' table lists plugins pyproject.toml does not declare: "
        f"{sorted(listed - declared)}")


@pytest.mark.slow
def test_the_readme_rrtstar_run_replays_exactly(tmp_path):
    """The README's everyday commands record an rrtstar run and replay it: as written there
    (an iteration budget, so not machine speed), the replay matches exactly (exit 0)."""
    from tests.doc_examples import Block, blocks, run_shell, workspace

    (commands,) = [b for b in blocks(ROOT / "README.md", section="Everyday commands")
                   if b.language == "bash"]
    lines = commands.code.splitlines()
    record = [line.split("#")[0].strip() for line in lines if "--planner rrtstar" in line]
    again = [line.split("#")[0].strip() for line in lines if "--replay runs/rrt/" in line]
    assert len(record) == 1 and "planner.iterations=" in record[0] and len(again) == 1
    workspace(tmp_path)
    script = f"{record[0]} > record.txt\n{again[0]} > replay.txt\n"
    run_shell(Block(commands.path, commands.line, "bash", script, True), tmp_path)
    replayed = (tmp_path / "replay.txt").read_text()
    assert "the outcome matched runs/rrt/result.json exactly" in replayed
