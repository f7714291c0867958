"""The bench and compare commands: example, bad input, kill mid-way then --resume."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest

from navfw.bench import config, record, store
from navfw.cli import main

NAVFW = [sys.executable, "-m", "navfw.cli"]


def test_example_is_a_valid_experiment(capsys):
    assert main(["bench", "--example"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("#") and "[[planners]]" in text
    config.parse(tomllib.loads(text))


def test_bad_config_is_one_line_and_exit_2(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text('seeds = 2\n[[worlds]]\nname = "hw0"\n[[planners]]\nname = "astar"\nparms = {}\n')
    assert main(["bench", str(cfg), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "planners[0].parms: unknown key" in err and "params" in err
    cfg.write_text('[[worlds]]\nname = "hw1"\n[[planners]]\nname = "astar"\n')
    assert main(["bench", str(cfg), "--out", str(tmp_path / "o")]) == 2
    assert "unknown world 'hw1'" in capsys.readouterr().err


@pytest.mark.slow
def test_compare_runs_the_installed_planners_on_every_case(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["compare", "--world", "hw0", "--seeds", "1", "--planners", "astar,astar-online",
                 "--out", str(out), "-j", "2", "--no-plots"]) == 0
    text = capsys.readouterr().out
    for case in ("coarse-a", "coarse-b", "coarse-c", "fine-a", "fine-b", "fine-c"):
        assert case in text
    assert len(store.read_runs(out)) == 12
    assert main(["bench", "--report-only", "--out", str(out), "--no-plots"]) == 0
    again = capsys.readouterr().out
    table = text[text.index("12 runs"):text.index("\n12 runs in")]
    assert again.strip() == table.strip()


#: Few runs (each forked child may load the compiled search kernel, ~1 s on a busy machine):
#: enough that the kill lands mid-way, few enough that all three benchmarks stay well in budget.
SEEDS = 12
CONFIG = f"""
name = "killme"
seeds = {SEEDS}
[budget]
planner_time = 2.0
run_timeout = 10.0
[[worlds]]
name = "hw0"
queries = [{{ cases = ["fine-a", "fine-b"] }}]
[[planners]]
name = "astar"
[[planners]]
name = "astar-online"
"""


def _lines(path: Path) -> int:
    try:
        return path.read_bytes().count(b"\n")
    except FileNotFoundError:
        return 0


@pytest.mark.slow
def test_kill_mid_way_then_resume_adds_only_the_missing_runs(tmp_path):
    cfg = tmp_path / "k.toml"
    cfg.write_text(CONFIG)
    out = tmp_path / "out"
    runs = out / "runs.jsonl"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(NAVFW + ["bench", str(cfg), "--out", str(out), "-j", "2", "--no-plots"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True, env=env, cwd=tmp_path)
    deadline = time.monotonic() + 300
    while _lines(runs) < 6 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.005)
    assert proc.poll() is None, "the benchmark ended before the kill"
    os.killpg(proc.pid, signal.SIGKILL)      # the benchmark and its children, at once
    proc.wait()
    before = store.read_runs(out)
    total = SEEDS * 2 * 2
    assert 6 <= len(before) < total, "the kill came too late to test anything"
    done = proc.returncode
    assert done == -signal.SIGKILL
    res = subprocess.run(NAVFW + ["bench", str(cfg), "--out", str(out), "-j", "2", "--no-plots",
                                  "--resume"], capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert res.returncode == 0, res.stderr
    after = store.read_runs(out)
    ids = [r["id"] for r in after]
    assert len(ids) == len(set(ids)) == total                 # no duplicates, no gaps
    assert [r["id"] for r in after[:len(before)]] == [r["id"] for r in before]   # only appended
    assert f"({len(before)} already done)" in res.stdout
    # every record, resumed or not, is what an uninterrupted benchmark gives
    fresh = tmp_path / "fresh"
    assert main(["bench", str(cfg), "--out", str(fresh), "-j", "2", "--no-plots"]) == 0
    a = {r["id"]: record.comparable(r) for r in after}
    b = {r["id"]: record.comparable(r) for r in store.read_runs(fresh)}
    assert a == b


def test_progress_bar_on_a_terminal_and_plain_lines_otherwise():
    import io
    from navfw.bench.progress import Progress

    rec = {"world": "hw0", "query": "fine-a", "planner": "astar", "seed": 0, "status": "solved",
           "solved": True, "time_s": 0.002}
    plain = io.StringIO()
    p = Progress(4, done=1, stream=plain, live=False)
    p.update(rec)
    assert plain.getvalue() == "[2/4] hw0 fine-a astar seed 0: solved (2.0 ms)\n"
    live = io.StringIO()
    p = Progress(4, done=1, stream=live, live=True)
    p.update(rec)
    p.close()
    text = live.getvalue()
    assert text.startswith("\r[") and "2/4" in text and "ETA" in text and text.endswith("\n")
    assert p.eta() is not None and p.eta() >= 0


def test_help_imports_no_heavy_library():
    code = ("import sys, navfw.cli; navfw.cli.make_parser(); "
            "print([m for m in ('matplotlib', 'ompl', 'distributed', 'dask', 'fcl', 'numba') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_compare_gives_counting_planners_an_iteration_budget_prm_included():
    from navfw.commands.compare import _planner_entry

    entry, words = _planner_entry("astar", 1.0, 2000)
    assert entry == {"name": "astar"} and "time limit" in words
    entry, words = _planner_entry("rrtstar", 1.0, 2000)
    assert entry["params"]["iterations"] == 2000 and entry["params"]["time_limit"] >= 10
    assert "reproducible" in words
    entry, words = _planner_entry("prm", 0.5, 2000)      # navfw drives PRM's roadmap: it counts
    assert entry["params"] == {"iterations": 2000, "time_limit": 10.0} and "reproducible" in words
    entry, words = _planner_entry("rrtstar", 1.0, 0)     # --iterations 0: the time limit only
    assert entry["params"] == {"iterations": "none"} and "not bit-reproducible" in words
