"""Reliability of `navfw bench`: one writer per folder, --resume of the same experiment only,
records counted once, crashes blamed and counted, exit codes, OMPL log names and limits,
huge experiments refused."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import tomllib

import pytest

from navfw.bench import config, ompl_log, report, store
from navfw.bench.driver import run_benchmark
from navfw.cli import main
from navfw.errors import BadInput
from tests import reliab_plugins

QUIET = dict(write_plots=False, progress_stream=open(os.devnull, "w"))


def _exp(planners=("astar",), seeds=1, cases=("fine-a",), world="hw0", **budget):
    return config.parse({
        "name": "t", "seeds": seeds, "budget": {"planner_time": 1.0, "run_timeout": 20.0, **budget},
        "worlds": [{"name": world, "queries": [{"cases": list(cases)}]}],
        "planners": [{"name": p} for p in planners]})


def _write_cfg(path, planners=("astar",), seeds=1, name="t"):
    plist = "".join(f'[[planners]]\nname = "{p}"\n' for p in planners)
    path.write_text(f'name = "{name}"\nseeds = {seeds}\n[budget]\nplanner_time = 1.0\nrun_timeout = 20.0\n'
                    f'[[worlds]]\nname = "hw0"\nqueries = [{{ cases = ["fine-a"] }}]\n' + plist)
    return path


def test_a_second_writer_is_refused_with_one_line_and_exit_2(tmp_path, capsys):
    cfg = _write_cfg(tmp_path / "e.toml")
    out = tmp_path / "b"
    out.mkdir()
    holder = store.FolderLock(out)                 # another process writing (same semantics)
    try:
        assert main(["bench", str(cfg), "--out", str(out), "--no-plots"]) == 2
        err = capsys.readouterr().err.strip()
        assert err.count("\n") == 0 and "another navfw process is writing" in err
        assert main(["bench", str(cfg), "--out", str(out), "--resume", "--no-plots"]) == 2
        assert main(["bench", "--report-only", "--out", str(out), "--no-plots"]) == 2
    finally:
        holder.release()
    assert not (out / "runs.jsonl").exists() or store.read_runs(out) == []


def test_a_lock_left_by_a_killed_process_does_not_block(tmp_path):
    out = tmp_path / "b"
    out.mkdir()
    proc = subprocess.Popen([sys.executable, "-c", "import sys, time; from navfw.bench import store; "
                             f"store.FolderLock({str(out)!r}); print('locked', flush=True); time.sleep(60)"],
                            stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "locked"
    with pytest.raises(BadInput, match="another navfw process"):
        store.FolderLock(out)
    proc.kill()
    proc.wait()
    assert (out / store.LOCK).exists()             # the file stays, the kernel dropped the lock
    store.FolderLock(out).release()
    run_benchmark(_exp(), out, **QUIET)


def test_the_report_counts_each_run_id_once(tmp_path):
    run_benchmark(_exp(seeds=2), tmp_path, **QUIET)
    path = tmp_path / "runs.jsonl"
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines + lines))        # as two concurrent writers used to leave it
    records = store.read_runs(tmp_path)
    assert len(records) == 2 and report.summarize(records)["runs"] == 2


def test_resume_refuses_another_experiment(tmp_path, capsys):
    out = tmp_path / "b"
    assert main(["bench", str(_write_cfg(tmp_path / "a.toml")), "--out", str(out), "--no-plots"]) == 0
    before = (out / "experiment.json").read_text()
    other = _write_cfg(tmp_path / "b.toml", planners=("astar", "dijkstra"))
    capsys.readouterr()
    assert main(["bench", str(other), "--out", str(out), "--resume", "--no-plots"]) == 2
    assert "another experiment" in capsys.readouterr().err
    assert (out / "experiment.json").read_text() == before and len(store.read_runs(out)) == 1
    # the same experiment resumes
    assert main(["bench", str(_write_cfg(tmp_path / "a.toml")), "--out", str(out), "--resume",
                 "--no-plots"]) == 0


def test_a_world_raising_in_a_planners_collision_query_is_a_crash_record_blaming_the_world(tmp_path, monkeypatch, register):
    reliab_plugins.install(register)
    exp = config.parse({
        "seeds": 1, "budget": {"planner_time": 1.0, "run_timeout": 20.0},
        "worlds": [{"name": "test-broken-sensor", "queries": [{"cases": ["fine-a"]}]},
                   {"name": "hw0", "queries": [{"cases": ["fine-a"]}]}],
        "planners": [{"name": "test-querying"}]})
    out = run_benchmark(exp, tmp_path, **QUIET)
    by = {r["world"]: r for r in out.records}
    broken = by["test-broken-sensor"]
    assert broken["status"] == "crash" and broken["culprit"] == "world 'test-broken-sensor'"
    assert "world 'test-broken-sensor' raised RuntimeError: collision sensor cable unplugged" in broken["message"]
    assert by["hw0"]["status"] in ("solved", "no_path")        # the benchmark went on


def test_bench_exits_1_and_counts_crashes_and_kills(tmp_path, monkeypatch, capsys, register):
    reliab_plugins.install(register)
    cfg = tmp_path / "e.toml"
    cfg.write_text('seeds = 1\n[budget]\nplanner_time = 0.2\nrun_timeout = 1.0\n'
                   '[[worlds]]\nname = "hw0"\nqueries = [{ cases = ["fine-a"] }]\n'
                   '[[planners]]\nname = "astar"\n[[planners]]\nname = "test-crash"\n'
                   '[[planners]]\nname = "test-hang"\n')
    assert main(["bench", str(cfg), "--out", str(tmp_path / "b"), "--no-plots", "-j", "2"]) == 1
    out = capsys.readouterr().out
    assert "FAILED RUNS: 1 crashed, 1 killed at the run timeout" in out
    killed = [r for r in store.read_runs(tmp_path / "b") if r["planner"] == "test-hang"][0]
    assert killed["stopped_by"] == "run_timeout"
    assert "run_timeout 1" in out                  # the "stopped by" column
    assert main(["bench", "--report-only", "--out", str(tmp_path / "b"), "--no-plots"]) == 1


def test_overhead_is_reported_next_to_planning_time(tmp_path):
    out = run_benchmark(_exp(seeds=2), tmp_path, **QUIET)
    group = out.summary["groups"][0]
    walls = [r["wall_s"] - r["time_s"] for r in out.records]
    assert group["overhead_median"] == pytest.approx(sorted(walls)[0] + (sorted(walls)[1] - sorted(walls)[0]) / 2)
    assert "overhead ms" in report.format_summary(out.summary)


def test_ompl_log_names_are_one_token_and_timelimit_is_the_planners(tmp_path, capsys):
    exp = config.parse({
        "name": "two words", "seeds": 1, "budget": {"planner_time": 0.75, "run_timeout": 20.0},
        "worlds": [{"name": "hw0", "queries": [{"cases": ["fine-a"]}]},
                   {"label": "hw0 fcl", "name": "hw0-fcl", "queries": [{"cases": ["fine-a"]}]}],
        "planners": [{"name": "astar"}]})
    out = tmp_path / "b"
    run_benchmark(exp, out, ompl_log_path=str(tmp_path / "logs") + "/", **QUIET)
    logs = sorted((tmp_path / "logs").iterdir())
    assert len(logs) == 2
    names = [next(l for l in p.read_text().splitlines() if l.startswith("Experiment ")) for p in logs]
    assert all(len(n.split()) == 2 for n in names) and len(set(names)) == 2
    assert all("0.75 seconds per run" in p.read_text() for p in logs)     # not the run timeout 20
    # --report-only honours the folder form too
    assert main(["bench", "--report-only", "--out", str(out), "--no-plots",
                 "--ompl-log", str(tmp_path / "again") + "/"]) == 0
    assert len(list((tmp_path / "again").iterdir())) == 2


def test_an_unwritable_ompl_log_fails_before_any_run(tmp_path, capsys):
    cfg = _write_cfg(tmp_path / "e.toml")
    (tmp_path / "log.txt").mkdir()
    blocker = tmp_path / "f"
    blocker.write_text("")
    assert main(["bench", str(cfg), "--out", str(tmp_path / "b"), "--ompl-log", str(blocker / "x.log")]) == 2
    assert "--ompl-log" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()          # no runs, and no empty folder left


def test_huge_seed_counts_are_refused_at_once(tmp_path, capsys):
    started = time.monotonic()
    cfg = _write_cfg(tmp_path / "e.toml", seeds=100000000)
    assert main(["bench", str(cfg), "--out", str(tmp_path / "b")]) == 2
    assert "at most" in capsys.readouterr().err and time.monotonic() - started < 5
    assert not (tmp_path / "b").exists()


def test_the_example_compares_grid_and_sampling_planners():
    data = tomllib.loads(config.EXAMPLE)
    assert data["name"] == "grid-vs-sampling"
    names = {p["name"] for p in data["planners"]}
    assert {"astar", "rrtstar", "prm"} <= names


def _hanging_bench(tmp_path, seeds: int, extra: list[str], stderr) -> subprocess.Popen:
    """`navfw bench` of the hanging test planner on hw0 fine-a, `seeds` runs, in a child process
    with the reliability test plugins installed (run_timeout 600 s: only a signal ends it)."""
    script = (
        "import sys; import pytest\n"
        "from tests import reliab_plugins\n"
        "reliab_plugins.install()\n"
        "from navfw.cli import main\n"
        "sys.exit(main(sys.argv[1:]))\n")
    cfg = tmp_path / "e.toml"
    cfg.write_text(f'seeds = {seeds}\n[budget]\nplanner_time = 1\nrun_timeout = 600\n'
                   '[[worlds]]\nname = "hw0"\nqueries = [{ cases = ["fine-a"] }]\n'
                   '[[planners]]\nname = "test-hang"\n')
    return subprocess.Popen([sys.executable, "-c", script, "bench", str(cfg), "--out", str(tmp_path / "b"),
                             *extra, "--no-plots"], cwd=os.path.dirname(os.path.dirname(__file__)),
                            stdout=subprocess.DEVNULL, stderr=stderr, text=True)


def test_children_die_with_the_bench_parent(tmp_path):
    """SIGKILL the parent: its forked runs (hanging planners with a long run_timeout) die too."""
    proc = _hanging_bench(tmp_path, seeds=2, extra=["-j", "2"], stderr=subprocess.DEVNULL)
    children = _wait_for_children(proc.pid, 2)
    proc.kill()
    proc.wait()
    assert _all_gone(children), children


def test_sigterm_acts_like_ctrl_c(tmp_path):
    proc = _hanging_bench(tmp_path, seeds=1, extra=[], stderr=subprocess.PIPE)
    children = _wait_for_children(proc.pid, 1)
    proc.terminate()
    assert proc.wait(timeout=90) == 130           # generous: the CI machine may be loaded
    assert "interrupted" in proc.stderr.read()
    assert _all_gone(children)


def _wait_for_children(pid: int, n: int, timeout: float = 60.0) -> list[int]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            kids = [int(k) for k in open(f"/proc/{pid}/task/{pid}/children").read().split()]
        except OSError:
            kids = []
        if len(kids) >= n:
            return kids
        time.sleep(0.1)
    raise AssertionError(f"the bench never forked {n} runs")


def _all_gone(pids: list[int], timeout: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        alive = []
        for pid in pids:
            try:
                state = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[0]
            except OSError:
                continue
            if state != "Z":
                alive.append(pid)
        if not alive:
            return True
        time.sleep(0.1)
    return False


def _limit_file_size():
    import resource
    import signal

    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (6_000, 6_000))


def test_a_full_disk_during_a_benchmark_is_one_line_and_keeps_whole_records(tmp_path):
    cfg = _write_cfg(tmp_path / "e.toml", planners=("astar", "dijkstra"), seeds=10)
    out = tmp_path / "b"
    proc = subprocess.run([sys.executable, "-m", "navfw.cli", "bench", str(cfg), "--out", str(out), "-j", "1",
                           "--no-plots"], capture_output=True, text=True, timeout=300,
                          preexec_fn=_limit_file_size, env={**os.environ, "MPLBACKEND": "Agg"})
    err = [line for line in proc.stderr.splitlines() if not line.startswith("[")]
    assert proc.returncode == 1 and len(err) == 1, err
    assert "runs.jsonl" in err[0] and "EFBIG" in err[0] and "--resume" in err[0]
    kept = store.read_runs(out)
    assert 0 < len(kept) < 20 and (out / "runs.jsonl").read_bytes().endswith(b"\n")


def test_the_gap_table_says_crashed_not_unsolved(tmp_path, monkeypatch, register):
    reliab_plugins.install(register)
    out = run_benchmark(_exp(planners=("astar", "test-crash")), tmp_path, **QUIET)
    rows = [line for line in report.format_summary(out.summary).splitlines() if line.startswith("hw0   fine-a")]
    assert rows and "crashed" in rows[-1] and "unsolved" not in rows[-1]
