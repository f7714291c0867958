"""`navfw suite`: list names the shipped suites, run writes one bench folder per part and a
suite report with every column, --quick cuts parts, bad names are one line and exit 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from navfw.bench import suite as suites
from navfw.cli import main

TESTS = Path(__file__).resolve().parent
HEADINGS = ["planner", "runs", "success", "valid", "time ms", "collision ms", "other ms",
            "length m", "max curv 1/m", "norm curv", "AOL", "cusps", "clearance min m",
            "clearance mean m"]


@pytest.fixture
def tiny(monkeypatch):
    monkeypatch.setattr(suites, "suites_root", lambda: TESTS / "data" / "suites")


def test_suite_list_names_the_shipped_suites_and_their_parts(capsys):
    assert main(["suite", "list"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("trust  ")
    for part in ("car", "city", "hw0", "movingai-shared"):
        assert f"  {part} " in out


def test_bad_suite_names_are_one_line_and_exit_2(capsys, tmp_path):
    assert main(["suite", "run", "trsut", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "navfw: error: no suite 'trsut' (did you mean 'trust'?) (suites: trust)" or \
        (err.count("\n") == 0 and "no suite 'trsut'" in err and "trust" in err)
    assert main(["suite", "run"]) == 2
    assert "needs a suite name" in capsys.readouterr().err


def test_the_shipped_suite_parses_full_and_quick():
    s = suites.load("trust")
    for part in s.parts:
        if not suites.available(part):
            continue
        full, quick = suites.experiment(part, False), suites.experiment(part, True)
        assert len(quick.seeds) <= len(full.seeds) and len(quick.planners) <= len(full.planners)
    car = next(p for p in s.parts if p.name == "car")
    exp = suites.experiment(car, True)
    assert exp.robot["params"]["footprint"].startswith("polygon:")
    assert [q.cases for w in exp.worlds for q in w.queries] == [("entry-to-A4", "entry-to-B7"),
                                                                 ("aisle-2-to-aisle-5", "u-turn")]


def test_suite_run_quick_writes_every_column_and_a_bench_folder_per_part(tiny, tmp_path, capsys):
    out = tmp_path / "s"
    assert main(["suite", "run", "tiny", "--quick", "--out", str(out), "--no-plots", "-j", "1"]) == 0
    text = (out / "suite.md").read_text()
    for heading in HEADINGS:
        assert f"| {heading} |" in text or f"| {heading}" in text
    assert "## hw0 / hw0" in text and "## car / parking" in text
    assert "Skipped: absent (needs /nonexistent/navfw-test/x.scen)" in text
    hw0_runs = (out / "hw0" / "runs.jsonl").read_text().splitlines()
    assert len(hw0_runs) == 1                       # quick: 1 seed, 1 case, astar only
    rows = {(s["part"], r["planner"]): r for s in __import__("json").loads(
        (out / "suite.json").read_text())["scenarios"] for r in s["rows"]}
    assert rows[("car", "hybrid-astar")]["valid"] == 1.0
    assert rows[("car", "hybrid-astar")]["max curv 1/m"] is not None
    assert rows[("hw0", "astar")]["success"] == 1.0
    summary = __import__("json").loads((out / "suite.json").read_text())
    assert set(summary["seconds"]) == {"car", "hw0"}        # each part's wall time
    page = (out / "index.html").read_text()                  # the suite's page (tests/test_suite_html_report.py)
    assert "<h2>car / parking</h2>" in page and "<h2>hw0 / hw0</h2>" in page
